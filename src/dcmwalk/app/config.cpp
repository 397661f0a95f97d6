#include "dcmwalk/app/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "dcmwalk/app/walk_runner.hpp"
#include "dcmwalk/simplified/dcm_instantaneous.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"

namespace dcmwalk::app {

namespace fs = std::filesystem;

std::string dataDir() {
  const char* env = std::getenv("DCMWALK_DATA_DIR");
  return (env && *env) ? env : std::string(DCMWALK_SOURCE_DIR) + "/python/dcmwalk/data";
}

std::string architecturePresetPath(const std::string& dcm_controller, const std::string& wholebody) {
  return dataDir() + "/architectures/" + dcm_controller + "_" + wholebody + ".yaml";
}

namespace {

/// Sorted file stems of <data>/<folder>/*.yaml.
std::vector<std::string> yamlNames(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dataDir() + "/" + folder, ec))
    if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::vector<std::string> fieldKeys() {
  std::vector<std::string> keys;
  for (const auto& f : listFields(Config{})) keys.push_back(f.key);
  return keys;
}

struct Layer {
  std::string origin;  ///< "command default", "architecture preset NAME", a file path, "command line"
  ConfigTree tree;
  std::string path{};     ///< the config file the layer was read from ("" if none): its leaves carry their line
  std::string section{};  ///< for an `architectures:` section of a robot or config file: its architecture, else ""
  ConfigTree architectures{};  ///< that file's whole `architectures:` map (every architecture's section), if section
  bool perArchitecture() const { return !section.empty(); }  ///< follows the architecture
};

/// The architectures <dcm_controller.type>_<wholebody.mode>, from the schema's choices of the two fields.
std::vector<std::string> architectureNames() {
  std::vector<std::string> types, modes;
  for (const auto& f : listFields(Config{})) {
    if (f.key == "dcm_controller.type") types = f.choices;
    if (f.key == "wholebody.mode") modes = f.choices;
  }
  std::vector<std::string> names;
  for (const auto& type : types)
    for (const auto& mode : modes) names.push_back(type + "_" + mode);
  return names;
}

/// The layer of the architecture `arch` from the `architectures:` map of a robot file or a config file
/// (<type>_<mode>: config sections), which goes right above that file's own sections. Every key of the map must
/// name an architecture and every section hold known fields (all of them, not only the one in force: a typo in
/// another architecture's section is refused too), and none may set a field that chooses the layers
/// (robot, dcm_controller.type, wholebody.mode). `origin` names the file, `path` is its path if it was read from
/// one (its leaves then carry their line).
Layer architectureLayer(const ConfigTree& archs, const std::string& arch, const std::string& origin,
                        const std::string& path, const std::vector<std::string>& known) {
  const std::vector<std::string> names = architectureNames();
  for (const auto& key : archs.keys()) {
    if (std::find(names.begin(), names.end(), key) == names.end())
      throw ConfigError(origin + ": architectures." + key + ": unknown architecture; expected one of " +
                        joined(names) + " (<dcm_controller.type>_<wholebody.mode>)");
    const std::string where = origin + " (architectures." + key + ")";
    const ConfigTree section = archs.child(key);
    section.checkKnownFields(known, where, !path.empty());
    for (const auto& leaf : section.leaves())
      if (leaf.key == "robot" || leaf.key == "dcm_controller.type" || leaf.key == "wholebody.mode")
        throw ConfigError(where + ": " + leaf.key + ": chooses the architecture's layers, cannot be set for one "
                          "architecture (set it outside architectures:)");
  }
  return Layer{origin + " (architectures." + arch + ")", archs.child(arch), path, arch, archs};
}

/// The layers of a config, lowest first (see loadConfig), each checked for unknown fields on its own.
std::vector<Layer> layersOf(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                            const std::vector<std::string>& defaults) {
  const std::vector<std::string> known = fieldKeys();
  Layer cmd_defaults{"command default", ConfigTree{}};
  for (const auto& d : defaults) cmd_defaults.tree.applyOverride(d);
  cmd_defaults.tree.checkKnownFields(known, "command default", false);
  // Config files (presets included): their sections, and their `architectures:` maps (architectureLayer).
  std::vector<Layer> file_layers;
  std::vector<ConfigTree> file_archs;
  for (const auto& f : files) {
    const std::string path = configFilePath(f);
    const ConfigTree whole = ConfigTree::fromFile(path);
    Layer l{path, whole.without("architectures"), path};
    l.tree.checkKnownFields(known, path);
    file_layers.push_back(l);
    try {
      file_archs.push_back(whole.child("architectures"));
    } catch (const ConfigError&) {
      throw ConfigError(path + ": architectures: expected a map <type>_<mode>: sections");
    }
  }
  Layer cmd{"command line", ConfigTree{}};
  for (const auto& o : overrides) {
    ConfigTree one;
    one.applyOverride(o);
    one.checkKnownFields(known, "--set " + o, false);
    cmd.tree.merge(one);
  }
  // The architecture the user chose (files, command line) selects its gain preset, which goes below them.
  ConfigTree probe_tree;
  probe_tree.merge(cmd_defaults.tree);
  for (const auto& l : file_layers) probe_tree.merge(l.tree);
  probe_tree.merge(cmd.tree);
  // Only the three fields that choose the lower layers, without the sections' cross-field checks: those need the
  // robot file's values (checked on the built-in defaults, `--robot talos --set planner.step_duration_min=0.85`
  // was refused against the default step_duration_max of 0.75 s, Talos's being 1.0 s). readLayers checks it all.
  Config probe;
  ParamReader(probe_tree, "").text("robot", probe.robot, "");
  ParamReader(probe_tree.child("dcm_controller"), "dcm_controller").text("type", probe.dcm_controller.type, "");
  ParamReader(probe_tree.child("wholebody"), "wholebody").text("mode", probe.wholebody.mode, "");
  std::vector<Layer> layers{cmd_defaults};
  // The robot file's config sections (its CoM height, gait limits, push body, ...) go below the presets, its
  // per-architecture sections above the architecture's preset (RobotConfig::load checks the required ones).
  const model::RobotConfig robot = model::RobotConfig::load(probe.robot);
  const std::string arch = probe.dcm_controller.type + "_" + probe.wholebody.mode;
  Layer robot_layer{"robot file " + robot.file, ConfigTree::fromString(robot.config_yaml, robot.file)};
  robot_layer.tree.checkKnownFields(known, robot.file);
  layers.push_back(robot_layer);
  const std::string preset = architecturePresetPath(probe.dcm_controller.type, probe.wholebody.mode);
  if (fs::exists(preset)) {
    Layer p{"architecture preset " + probe.dcm_controller.type + "_" + probe.wholebody.mode, ConfigTree::fromFile(preset)};
    p.tree.checkKnownFields(known, preset);
    layers.push_back(p);
  }
  layers.push_back(architectureLayer(ConfigTree::fromString(robot.architectures_yaml, robot.file), arch,
                                     "robot file " + robot.file, "", known));
  // Each config file's architecture section right above the file's own sections, then the next file.
  for (size_t i = 0; i < file_layers.size(); ++i) {
    layers.push_back(file_layers[i]);
    layers.push_back(architectureLayer(file_archs[i], arch, file_layers[i].path, file_layers[i].path, known));
  }
  layers.push_back(cmd);
  return layers;
}

Config readLayers(const std::vector<Layer>& layers) {
  ConfigTree tree;
  for (const auto& l : layers) tree.merge(l.tree);
  Config c;
  readParams(c, tree, "");
  return c;
}

/// scenario.<prefix>speed and scenario.<prefix>yaw_rate_deg against the gait limits, in the fields' own units.
void checkCommandLimits(const Config& c, double speed, double yaw_rate_deg, const std::string& field_prefix) {
  const auto& p = c.planner;
  if (speed > p.maxSpeed()) {
    // Name the presets whose gait limits admit this speed (merged over the config in force).
    std::string admit;
    for (const auto& name : yamlNames("presets")) {
      try {
        ConfigTree t = ConfigTree::fromString(dumpParams(c));
        const ConfigTree preset = ConfigTree::fromFile(dataDir() + "/presets/" + name + ".yaml");
        t.merge(preset.without("architectures"));  // and its section for this architecture (architectureLayer)
        t.merge(preset.child("architectures").child(c.dcm_controller.type + "_" + c.wholebody.mode));
        Config trial;
        readParams(trial, t, "");
        if (trial.planner.maxSpeed() >= speed) {
          std::ostringstream os;
          os << "--preset " << name << " (up to " << trial.planner.maxSpeed() << " m/s)";
          admit += (admit.empty() ? "" : ", ") + os.str();
        }
      } catch (const std::exception&) {
        // a preset that does not combine with this config admits nothing
      }
    }
    std::ostringstream what;
    what << "<= " << p.maxSpeed()
         << " m/s, the limit of the gait (sqrt(planner.step_length_max^2 - planner.step_width_nominal^2) / "
            "planner.step_duration_min)";
    if (!admit.empty()) what << "; a preset admits it: " << admit;
    throw PlanError(expectedGot(field_prefix + "speed (--speed)", what.str(), speed));
  }
  const double wmax_deg = p.stepYawMax() / p.step_duration_min * 180.0 / M_PI;
  if (std::abs(yaw_rate_deg) > wmax_deg) {
    std::ostringstream what;
    what << "|yaw rate| <= planner.step_yaw_max_deg / planner.step_duration_min = " << wmax_deg << " deg/s";
    throw PlanError(expectedGot(field_prefix + "yaw_rate_deg (--yaw-rate)", what.str(), yaw_rate_deg));
  }
  // Turning while walking: the outer foot's step on the unicycle's circle (planner_params.hpp turnAdmissible); a
  // speed the gait cannot walk straight is the speed checks' to refuse (here, or the planner's backward limit).
  if (yaw_rate_deg != 0.0 && p.turnAdmissible(speed, 0.0) && !p.turnAdmissible(speed, yaw_rate_deg * M_PI / 180.0)) {
    std::ostringstream what;
    what << "|yaw rate| <= " << p.maxYawRate(speed) * 180.0 / M_PI << " deg/s at " << field_prefix << "speed = "
         << speed << " m/s (turning at " << std::abs(yaw_rate_deg) << " deg/s, the step of the foot on the outside "
         << "of the turn at planner.step_duration_min would land closer than planner.step_width_min sideways or "
            "farther than planner.step_length_max)";
    throw PlanError(expectedGot(field_prefix + "yaw_rate_deg (--yaw-rate)", what.str(), yaw_rate_deg));
  }
}

}  // namespace

std::string configFilePath(const std::string& name_or_path) {
  std::error_code ec;  // non-throwing: a name too long for a path is just not found (found by the fuzz test)
  if (fs::is_directory(name_or_path, ec))  // it would read as an empty config (found by the fuzz test)
    throw ConfigError(expectedGot("--config", "a config file or a preset name", "'" + name_or_path + "' (a folder)"));
  if (fs::exists(name_or_path, ec)) return name_or_path;
  const std::string stem = fs::path(name_or_path).extension() == ".yaml" ? fs::path(name_or_path).stem().string()
                                                                          : name_or_path;
  if (name_or_path.find('/') == std::string::npos) {
    const std::string preset = dataDir() + "/presets/" + stem + ".yaml";
    if (fs::exists(preset, ec)) return preset;
  }
  throw ConfigError(expectedGot("--config", "an existing file or a preset name (" + joined(yamlNames("presets")) +
                                               "; `dcmwalk config --list-presets`)",
                                "'" + name_or_path + "' (cannot open the config file)"));
}

void checkConfig(const Config& c) {
  const auto& s = c.scenario;
  if (s.mode == "velocity") checkCommandLimits(c, s.speed, s.yaw_rate_deg, "scenario.");
  if (s.change_time >= 0) checkCommandLimits(c, s.change_speed, s.change_yaw_rate_deg, "scenario.change_");
  scenarioCommand(c);  // the walk's own checks of the command (finite values, durations)
  const double omega = c.planner.omega();
  simplified::ZmpCom zc;
  zc.initialize(c.zmp_com, omega);
  simplified::DcmInstantaneous inst;
  inst.initialize(c.dcm_controller.instantaneous, omega);
  if (c.dcm_controller.type == "mpc") {
    simplified::DcmMpc mpc;
    mpc.initialize(c.dcm_controller.mpc);
  }
}

Config loadConfig(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& defaults) {
  Config c = readLayers(layersOf(files, overrides, defaults));
  checkConfig(c);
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

std::string resolveConfigYaml(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                              const std::vector<std::string>& defaults) {
  const std::vector<Layer> layers = layersOf(files, overrides, defaults);
  Config c = readLayers(layers);
  checkConfig(c);
  c.robot_config = model::RobotConfig::load(c.robot);
  // Where each value comes from: the last layer that sets it.
  std::map<std::string, std::pair<std::string, bool>> origin;  // key -> (origin text, set by a file or the user)
  for (const auto& l : layers)
    for (const auto& leaf : l.tree.leaves())
      if (!leaf.empty) {
        // "file:line", or for a file's architecture section "file:line (architectures.<arch>)"
        std::string where = l.origin;
        if (!l.path.empty() && leaf.line > 0)
          where = l.path + ":" + std::to_string(leaf.line) +
                  (l.perArchitecture() ? " (architectures." + l.section + ")" : "");
        origin[leaf.key] = {where, (!l.path.empty() && !l.perArchitecture()) || l.origin == "command line"};
      }
  // Fields that follow the architecture (some architecture preset, or the robot file's architecture sections, sets
  // them) or the robot (its file's config sections set them), and what sets them.
  std::map<std::string, std::string> preset_owned;
  for (const auto& name : yamlNames("architectures"))
    for (const auto& leaf : ConfigTree::fromFile(dataDir() + "/architectures/" + name + ".yaml").leaves())
      preset_owned[leaf.key] += (preset_owned[leaf.key].empty() ? "" : ", ") + name;
  // Robot files: the bundled ones and the one in force (a dump made for one robot must not impose its values on
  // another): their config sections, and their per-architecture ones ("architectures.<arch>.<section>.<field>").
  std::vector<std::string> robot_files;
  for (const auto& name : yamlNames("robots")) robot_files.push_back(dataDir() + "/robots/" + name + ".yaml");
  robot_files.push_back(c.robot_config.file);
  const std::vector<std::string> known = fieldKeys();
  std::map<std::string, bool> robot_owned;
  for (const auto& file : robot_files) {
    if (!fs::exists(file)) continue;
    for (const auto& leaf : ConfigTree::fromFile(file).leaves()) {
      if (leaf.key.rfind("architectures.", 0) == 0) {
        const std::string rest = leaf.key.substr(std::string("architectures.").size());
        const auto dot = rest.find('.');
        if (dot == std::string::npos) continue;
        const std::string key = rest.substr(dot + 1);
        const std::string who = fs::path(file).stem().string() + " " + rest.substr(0, dot);
        if (preset_owned[key].find(who) == std::string::npos)
          preset_owned[key] += (preset_owned[key].empty() ? "" : ", ") + who;
      } else if (std::find(known.begin(), known.end(), leaf.key) != known.end() && leaf.key != "robot") {
        robot_owned[leaf.key] = true;
      }
    }
  }
  // Config files' per-architecture sections (a preset's for one architecture must not follow another's dump).
  for (const auto& l : layers) {
    if (!l.perArchitecture() || l.path.empty()) continue;
    for (const auto& a : l.architectures.keys())
      for (const auto& leaf : l.architectures.child(a).leaves()) {
        const std::string who = fs::path(l.path).stem().string() + " " + a;
        if (preset_owned[leaf.key].find(who) == std::string::npos)
          preset_owned[leaf.key] += (preset_owned[leaf.key].empty() ? "" : ", ") + who;
      }
  }
  auto annotate = [&](const std::string& key) {
    ParamWriter::Note n;
    const auto o = origin.find(key);
    const bool by_user = o != origin.end() && o->second.second;
    n.text = "from: " + (o == origin.end() ? std::string("default") : o->second.first);
    const auto p = preset_owned.find(key);
    if (p != preset_owned.end() && !by_user) {
      n.commented = true;
      n.text += "; follows the architecture (set by the presets " + p->second + ")";
    } else if (robot_owned.count(key) && !by_user) {
      n.commented = true;
      n.text += "; follows the robot (set by its robot file)";
    }
    return n;
  };
  return "# dcmwalk configuration in force. Units in brackets, admissible ranges in parentheses, then where the\n"
         "# value comes from: default < command default < architecture preset (data/architectures/<type>_<mode>.yaml)\n"
         "# < config files < command line (a robot file's config sections go below the presets, its per-architecture\n"
         "# ones above them; a config file's `architectures:` section right above that file's own sections). Fields an\n"
         "# architecture preset, the robot file or an `architectures:` section sets are commented out unless a file or\n"
         "# the command line sets them: read back with --config, this file keeps each architecture's and robot's values.\n" +
         dumpParams(c, annotate);
}

std::string configFieldsJson() {
  auto esc = [](const std::string& s) {
    std::string o;
    for (char ch : s) {
      if (ch == '"' || ch == '\\') o += '\\';
      o += ch;
    }
    return o;
  };
  std::string js = "[";
  for (const auto& f : listFields(Config{})) {
    js += (js.size() > 1 ? ", " : "") + std::string("{\"key\": \"") + esc(f.key) + "\", \"unit\": \"" + esc(f.unit) +
          "\", \"range\": \"" + esc(f.range) + "\", \"doc\": \"" + esc(f.doc) + "\", \"default\": \"" +
          esc(f.value) + "\"}";
  }
  return js + "]";
}

}  // namespace dcmwalk::app
