#include "dcmwalk/app/config.hpp"

namespace dcmwalk::app {

Config loadConfig(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  ConfigTree tree;
  for (const auto& f : files) tree.merge(ConfigTree::fromFile(f));
  for (const auto& o : overrides) tree.applyOverride(o);
  Config c;
  readParams(c, tree, "");
  c.robot_config = model::RobotConfig::load(c.robot);
  return c;
}

std::string dumpConfig(const Config& c) {
  return "# dcmwalk configuration. Units in brackets, admissible ranges in parentheses.\n" + dumpParams(c);
}

std::string defaultConfigYaml() { return dumpConfig(Config{}); }

std::string resolveConfigYaml(const std::vector<std::string>& files, const std::vector<std::string>& overrides) {
  return dumpConfig(loadConfig(files, overrides));
}

}  // namespace dcmwalk::app
