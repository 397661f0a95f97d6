// The whole configuration of a run: one YAML file whose sections mirror the source folders.
//   robot: <name or file>    planner: ...   dcm_controller: ...   zmp_com: ...   wholebody: ...   sim: ...
//   scenario: ...
// Fields absent from the file keep their defaults; `dcmwalk config --dump` prints them all with units,
// ranges and one-line descriptions (generated from the same schema that validates them).
#pragma once

#include <string>
#include <vector>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/model/robot_config.hpp"

namespace dcmwalk::app {

/// Top-level config. Sections are added here as the layers provide their Params structs.
struct Config {
  std::string robot = "icub_v2_5";
  model::RobotConfig robot_config;  ///< loaded from `robot` (not a YAML section of its own)

  template <class V>
  void visit(V& v) {
    v.text("robot", robot, "Robot config: a name under data/robots (icub_v2_5) or a path to a YAML file");
  }
};

/// Reads files in order (later ones override), then KEY=VALUE overrides, validates, loads the robot config.
Config loadConfig(const std::vector<std::string>& files, const std::vector<std::string>& overrides);
std::string defaultConfigYaml();
std::string resolveConfigYaml(const std::vector<std::string>& files, const std::vector<std::string>& overrides);
std::string dumpConfig(const Config& c);

}  // namespace dcmwalk::app
