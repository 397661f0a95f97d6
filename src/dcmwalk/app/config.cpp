#include "dcmwalk/app/config.hpp"

#include <cstdlib>
#include <filesystem>

namespace dcmwalk::app {

std::string architecturePresetPath(const std::string& dcm_controller, const std::string& wholebody) {
  const char* env = std::getenv("DCMWALK_DATA_DIR");
  const std::string data = (env && *env) ? env : std::string(DCMWALK_SOURCE_DIR) + "/python/dcmwalk/data";
  return data + "/architectures/" + dcm_controller + "_" + wholebody + ".yaml";
}

Config loadConfig(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  ConfigTree user;
  for (const auto& f : files) user.merge(ConfigTree::fromFile(f));
  for (const auto& o : overrides) user.applyOverride(o);
  // The user's choice of architecture selects its gain preset, which goes below the user's own values.
  Config probe;
  readParams(probe, user, "");
  ConfigTree tree;
  // The robot file's config sections (its CoM height, gait limits, push body, ...) go below the presets, its
  // per-architecture sections above the architecture's preset (RobotConfig::load checks the required ones).
  const model::RobotConfig robot = model::RobotConfig::load(probe.robot);
  tree.merge(ConfigTree::fromString(robot.config_yaml, robot.file));
  const std::string preset = architecturePresetPath(probe.dcm_controller.type, probe.wholebody.mode);
  if (std::filesystem::exists(preset)) tree.merge(ConfigTree::fromFile(preset));
  tree.merge(ConfigTree::fromString(robot.architectures_yaml, robot.file)
                 .child(probe.dcm_controller.type + "_" + probe.wholebody.mode));
  tree.merge(user);
  Config c;
  readParams(c, tree, "");
  c.robot_config = model::RobotConfig::load(c.robot);
  return c;
}

std::string dumpConfig(const Config& c) {
  return "# dcmwalk configuration. Units in brackets, admissible ranges in parentheses.\n"
         "# Built-in defaults; the gain preset of the chosen architecture (data/architectures/<type>_<mode>.yaml)\n"
         "# goes on top of them, then config files, then --set overrides.\n" +
         dumpParams(c);
}

std::string defaultConfigYaml() { return dumpConfig(Config{}); }

std::string resolveConfigYaml(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  return dumpConfig(loadConfig(files, overrides));
}

}  // namespace dcmwalk::app
