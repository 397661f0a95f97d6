#include "dcmwalk/model/robot_config.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace dcmwalk::model {

namespace fs = std::filesystem;

namespace {

std::string envOr(const char* var, const std::string& fallback) {
  const char* v = std::getenv(var);
  return (v && *v) ? std::string(v) : fallback;
}

std::vector<std::string> splitPath(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string p; std::getline(ss, p, ':');)
    if (!p.empty()) out.push_back(p);
  return out;
}

std::string dataDir() {
  return envOr("DCMWALK_DATA_DIR", std::string(DCMWALK_SOURCE_DIR) + "/python/dcmwalk/data");
}

std::string shareDir() { return envOr("DCMWALK_SHARE", DCMWALK_SHARE_DIR); }

// The config sections a robot file may carry (merged below the user's config by the app layer).
const std::set<std::string>& configSections() {
  static const std::set<std::string> s{"planner", "dcm_controller", "zmp_com", "wholebody",
                                       "estimation", "foot_cop", "sim", "scenario"};
  return s;
}

std::string emit(const YAML::Node& n) {
  if (!n || n.size() == 0) return "";
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

Eigen::Vector3d vec3(const YAML::Node& n, const std::string& field) {
  if (!n) return Eigen::Vector3d::Zero();
  if (!n.IsSequence() || n.size() != 3) throw ConfigError(field + ": expected 3 numbers, got " + emit(n));
  Eigen::Vector3d v;
  try {
    for (int k = 0; k < 3; ++k) v[k] = n[k].as<double>();
  } catch (const YAML::Exception&) {
    throw ConfigError(field + ": expected 3 numbers, got " + emit(n));
  }
  if (!v.allFinite()) throw ConfigError(field + ": expected finite values, got a NaN or an infinity");
  return v;
}

std::vector<FrameDef> readFrames(const YAML::Node& n) {
  std::vector<FrameDef> out;
  if (!n || n.IsNull()) return out;
  if (!n.IsMap()) throw ConfigError("robot.frames: expected a map name: {parent, xyz, rpy_deg}, got " + emit(n));
  for (auto it = n.begin(); it != n.end(); ++it) {
    FrameDef f;
    f.name = it->first.as<std::string>();
    const std::string field = "robot.frames." + f.name;
    const YAML::Node& d = it->second;
    if (!d.IsMap()) throw ConfigError(field + ": expected {parent, xyz, rpy_deg}, got " + emit(d));
    for (auto k = d.begin(); k != d.end(); ++k) {
      const std::string key = k->first.as<std::string>();
      if (key != "parent" && key != "xyz" && key != "rpy_deg")
        throw ConfigError(field + "." + key + ": unknown field (known here: parent, xyz, rpy_deg)");
    }
    if (!d["parent"] || !d["parent"].IsScalar())
      throw ConfigError(field + ".parent: required (the link the frame is fixed to), missing");
    f.parent = d["parent"].as<std::string>();
    f.xyz = vec3(d["xyz"], field + ".xyz");
    f.rpy_deg = vec3(d["rpy_deg"], field + ".rpy_deg");
    out.push_back(f);
  }
  return out;
}

}  // namespace

Eigen::Matrix3d FrameDef::rotation() const {
  const Eigen::Vector3d r = rpy_deg * M_PI / 180.0;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void RobotConfig::check() const {
  auto required = [](const std::string& v, const char* field) {
    if (v.empty()) throw ConfigError(std::string("robot.") + field + ": expected a name, got an empty one");
  };
  required(description, "description");
  required(base_frame, "base_frame");
  required(left_sole_frame, "left_sole_frame");
  required(right_sole_frame, "right_sole_frame");
  required(torso_frame, "torso_frame");
  required(imu_frame, "imu_frame");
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

std::vector<std::string> RobotConfig::packageRoots() {
  std::vector<std::string> roots = splitPath(envOr("DCMWALK_PACKAGE_PATH", ""));
  for (const auto& r : splitPath(envOr("ROS_PACKAGE_PATH", ""))) roots.push_back(r);
  for (const auto& r : splitPath(envOr("AMENT_PREFIX_PATH", ""))) roots.push_back((fs::path(r) / "share").string());
  const fs::path share = shareDir();
  roots.push_back(share.string());
  // cmeel wheels install their data under site-packages/cmeel.prefix/share (share/../lib/python3.X/...).
  const fs::path lib = share.parent_path() / "lib";
  std::error_code ec;
  if (fs::is_directory(lib, ec)) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(lib, ec)) {
      const fs::path c = e.path() / "site-packages" / "cmeel.prefix" / "share";
      if (e.path().filename().string().rfind("python", 0) == 0 && fs::is_directory(c, ec)) found.push_back(c.string());
    }
    std::sort(found.begin(), found.end());
    roots.insert(roots.end(), found.begin(), found.end());
  }
  return roots;
}

std::string RobotConfig::resolvePath(const std::string& path, const std::string& field, const std::string& base_dir) {
  if (path.rfind("package://", 0) == 0) {
    std::string rest = path.substr(10);
    while (!rest.empty() && rest[0] == '/') rest.erase(0, 1);  // package:///PKG/... (three slashes)
    const std::string pkg = rest.substr(0, rest.find('/'));
    const std::string inside = rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/') + 1);
    const auto roots = packageRoots();
    std::error_code ec;
    for (const auto& r : roots)
      if (fs::is_directory(fs::path(r) / pkg, ec)) return (fs::path(r) / pkg / inside).string();
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "" : ", ") + r;
    throw ConfigError(field + ": expected an installed package, got '" + path + "' (package '" + pkg +
                      "' is in none of: " + list + "; add its parent folder to DCMWALK_PACKAGE_PATH)");
  }
  if (path.rfind("share://", 0) == 0) return (fs::path(shareDir()) / path.substr(8)).string();
  if (path.rfind("file://", 0) == 0) return path.substr(7);
  if (path.rfind("~/", 0) == 0) return (fs::path(envOr("HOME", "/")) / path.substr(2)).string();
  if (!base_dir.empty() && !path.empty() && fs::path(path).is_relative()) return (fs::path(base_dir) / path).string();
  return path;
}

std::string RobotConfig::descriptionPath() const {
  return resolvePath(description, "robot.description", file.empty() ? "" : fs::path(file).parent_path().string());
}

const std::vector<std::string>& RobotConfig::requiredFields() {
  static const std::vector<std::string> f{"name",          "description",      "base_frame",
                                          "left_sole_frame", "right_sole_frame", "torso_frame",
                                          "imu_frame",     "foot_length",      "foot_width",
                                          "foot_offset_x", "ft_sensors",       "controlled_joints",
                                          "home_posture_deg"};
  return f;
}

const std::vector<std::string>& RobotConfig::requiredConfigFields() {
  static const std::vector<std::string> f{
      "planner.com_height",         "planner.step_length_max",   "planner.step_length_backward_max",   "planner.step_width_min",
      "planner.step_width_nominal", "planner.step_yaw_max_deg",  "planner.step_duration_min",
      "planner.step_duration_max",  "planner.step_duration_nominal", "planner.swing_height",
      "scenario.push_body"};
  return f;
}

std::vector<std::string> RobotConfig::bundledRobots() {
  std::vector<std::string> out;
  const fs::path dir = fs::path(dataDir()) / "robots";
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  std::sort(out.begin(), out.end());
  return out;
}

namespace {
/// The robot config of a parsed robot file (file: for messages). Throws ConfigError, or YAML::Exception on a
/// conversion the checks miss.
RobotConfig robotFromYaml(const YAML::Node& root, const std::string& file);
}  // namespace

RobotConfig RobotConfig::load(const std::string& name_or_path) {
  std::string file = name_or_path;
  const bool is_name = name_or_path.find('/') == std::string::npos &&
                       name_or_path.find(".yaml") == std::string::npos;
  if (is_name) {
    file = (fs::path(dataDir()) / "robots" / (name_or_path + ".yaml")).string();
    std::error_code ec;  // the non-throwing overloads: a name too long for a path is just not found (fuzz test)
    if (!fs::exists(file, ec)) {
      std::string known;
      for (const auto& r : bundledRobots()) known += (known.empty() ? "" : ", ") + r;
      throw ConfigError("robot: unknown robot '" + abbreviated(name_or_path) + "' (known: " + known + ")");
    }
  }
  std::error_code ec;
  if (!fs::exists(file, ec)) throw ConfigError("robot: expected a robot file or a bundled robot name, got '" + file + "'");
  // A folder or a device: reading it throws std::ios_base::failure (found by the fuzz test: --robot DIR).
  if (!fs::is_regular_file(file, ec))
    throw ConfigError("robot: expected a robot file or a bundled robot name, got '" + file + "' (not a file)");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ConfigError("robot: " + file + ": invalid YAML: " + e.what());
  }
  try {
    return robotFromYaml(root, file);
  } catch (const YAML::Exception& e) {  // a conversion the checks above let through (e.g. a list as a key)
    throw ConfigError("robot: " + file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

namespace {
RobotConfig robotFromYaml(const YAML::Node& root, const std::string& file) {
  if (!root.IsMap()) throw ConfigError("robot: " + file + ": expected a YAML map at the top level");
  // Split: robot fields, config sections, per-architecture sections, frames.
  YAML::Node robot(YAML::NodeType::Map), config(YAML::NodeType::Map), archs;
  YAML::Node frames;
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (configSections().count(key)) config[key] = it->second;
    else if (key == "architectures") archs = it->second;
    else if (key == "frames") frames = it->second;
    else robot[key] = it->second;
  }
  for (const auto& f : RobotConfig::requiredFields())
    if (!robot[f]) throw ConfigError("robot." + f + ": required in a robot file, missing in " + file);
  for (const auto& f : RobotConfig::requiredConfigFields()) {
    const std::string sec = f.substr(0, f.find('.')), key = f.substr(f.find('.') + 1);
    if (!config[sec] || !config[sec].IsMap() || !config[sec][key])
      throw ConfigError(f + ": required in a robot file (a robot-specific value), missing in " + file);
  }
  if (archs && !archs.IsNull() && !archs.IsMap())
    throw ConfigError("robot.architectures: expected a map <type>_<mode>: sections, got " + emit(archs));
  RobotConfig c;
  readParams(c, ConfigTree::fromString(emit(robot), file), "robot");
  c.frames = readFrames(frames);
  c.config_yaml = emit(config);
  c.architectures_yaml = archs && archs.IsMap() ? emit(archs) : "";
  c.file = fs::absolute(file).lexically_normal().string();
  return c;
}
}  // namespace

}  // namespace dcmwalk::model
