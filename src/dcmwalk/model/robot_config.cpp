#include "dcmwalk/model/robot_config.hpp"

#include <cstdlib>
#include <filesystem>

namespace dcmwalk::model {

namespace {
std::string envOr(const char* var, const std::string& fallback) {
  const char* v = std::getenv(var);
  return (v && *v) ? std::string(v) : fallback;
}
}  // namespace

void RobotConfig::check() const {
  const size_t n = controlled_joints.size();
  if (n == 0) throw ConfigError("robot.controlled_joints: expected at least one joint, got an empty list");
  auto sized = [n](const std::vector<double>& v, const char* field, bool allow_empty) {
    if ((allow_empty && v.empty()) || v.size() == n) return;
    throw ConfigError(expectedGot(std::string("robot.") + field,
                                  std::to_string(n) + " values (one per controlled joint)" +
                                      (allow_empty ? " or none" : ""),
                                  std::to_string(v.size()) + " values"));
  };
  sized(home_posture_deg, "home_posture_deg", false);
  sized(position_kp, "position_kp", true);
  sized(position_ki, "position_ki", true);
  sized(position_kd, "position_kd", true);
  sized(velocity_kp, "velocity_kp", true);
  sized(velocity_ki, "velocity_ki", true);
  sized(torque_limits, "torque_limits", true);
  sized(posture_weights, "posture_weights", true);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if (controlled_joints[i] == controlled_joints[j])
        throw ConfigError("robot.controlled_joints: expected distinct names, got '" + controlled_joints[i] +
                          "' twice");
}

std::string RobotConfig::resolvePath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.rfind("share://", 0) == 0) return (fs::path(envOr("DCMWALK_SHARE", DCMWALK_SHARE_DIR)) / path.substr(8)).string();
  if (path.rfind("~/", 0) == 0) return (fs::path(envOr("HOME", "/")) / path.substr(2)).string();
  return path;
}

RobotConfig RobotConfig::load(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  std::string file = name_or_path;
  const bool is_name = name_or_path.find('/') == std::string::npos &&
                       name_or_path.find(".yaml") == std::string::npos;
  if (is_name) {
    const fs::path dir = fs::path(envOr("DCMWALK_DATA_DIR", std::string(DCMWALK_SOURCE_DIR) + "/python/dcmwalk/data")) / "robots";
    file = (dir / (name_or_path + ".yaml")).string();
    if (!fs::exists(file)) {
      std::string known;
      if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir))
          if (e.path().extension() == ".yaml") known += (known.empty() ? "" : ", ") + e.path().stem().string();
      throw ConfigError("robot: unknown robot '" + name_or_path + "' (known: " + known + ")");
    }
  }
  RobotConfig c;
  readParams(c, ConfigTree::fromFile(file), "robot");
  return c;
}

}  // namespace dcmwalk::model
