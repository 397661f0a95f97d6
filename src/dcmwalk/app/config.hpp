// The whole configuration of a run: one YAML file whose sections mirror the source folders.
//   robot: <name or file>   planner   dcm_controller   zmp_com   wholebody   estimation   sim   scenario
// Fields absent from the file keep their defaults; `dcmwalk config --dump` prints them all with units,
// ranges and one-line descriptions (generated from the same schema that validates them).
#pragma once

#include <string>
#include <vector>

#include "dcmwalk/app/faults.hpp"
#include "dcmwalk/common/params.hpp"
#include "dcmwalk/controller/swing_zmp.hpp"
#include "dcmwalk/controller/tick_period.hpp"
#include "dcmwalk/controller/tip_hold.hpp"
#include "dcmwalk/estimation/state_estimator.hpp"
#include "dcmwalk/model/robot_config.hpp"
#include "dcmwalk/planner/planner_params.hpp"
#include "dcmwalk/sim/sim_params.hpp"
#include "dcmwalk/simplified/dcm_params.hpp"
#include "dcmwalk/simplified/step_adapter.hpp"
#include "dcmwalk/simplified/zmp_com.hpp"
#include "dcmwalk/wholebody/foot_cop.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"

namespace dcmwalk::app {

/// What to do in a run (section "scenario").
struct ScenarioParams {
  std::string mode = "velocity";  ///< velocity | goal
  double speed = 0.2;             ///< forward speed command [m/s] (velocity mode; < 0 backward)
  double yaw_rate_deg = 0.0;      ///< yaw rate command [deg/s] (velocity mode)
  double distance = 2.0;          ///< walk length [m]: duration = distance / speed (velocity mode, when > 0)
  double duration = 10.0;         ///< duration of the velocity command [s] when distance = 0
  double goal_x = 1.0, goal_y = 0.0, goal_yaw_deg = 0.0;  ///< goal pose (goal mode) [m, m, deg]
  double stand_before = 1.0;      ///< standing before the walk starts [s]
  double stand_after = 1.5;       ///< standing after the plan ends [s]
  int seed = 0;                   ///< seed of every random draw of the plant
  bool log_joints = true;         ///< log desired and measured joint positions
  bool save_replay = false;       ///< write model.mjb and qpos.csv (for a video or a viewer replay)
  double push_time = -1.0;        ///< time of a push [s] (< 0: none)
  Eigen::Vector3d push_force{0.0, 40.0, 0.0};  ///< push force, world frame [N]
  double push_duration = 0.2;     ///< [s]
  std::string push_body = "chest";  ///< link the push is applied to
  double change_time = -1.0;      ///< time after the walk start of a new velocity command [s] (< 0: none)
  double change_speed = 0.2;      ///< forward speed of the new command [m/s]
  double change_yaw_rate_deg = 0.0;  ///< yaw rate of the new command [deg/s]
  double change_duration = 5.0;   ///< duration of the new command [s]
  bool feedforward_only = false;  ///< ablation: layer 2 bypassed, the IK tracks the planned CoM (no DCM feedback)
  FaultParams faults;             ///< injected faults (section scenario.faults, see faults.hpp)

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, {"velocity", "goal"}, "Walk by a velocity command or to a goal pose");
    v.num("speed", speed, "m/s", closed(-1.0, 2.0),
          "Forward speed command (velocity mode); < 0 walks backward, down to -planner.backward_speed_max");
    v.num("yaw_rate_deg", yaw_rate_deg, "deg/s", anyValue(), "Yaw rate command (velocity mode)");
    v.num("distance", distance, "m", ge(0.0), "Walk length; sets the command duration (0: use duration)");
    v.num("duration", duration, "s", gt(0.0), "Command duration when distance is 0");
    v.num("goal_x", goal_x, "m", anyValue(), "Goal x (goal mode)");
    v.num("goal_y", goal_y, "m", anyValue(), "Goal y (goal mode)");
    v.num("goal_yaw_deg", goal_yaw_deg, "deg", anyValue(), "Goal yaw (goal mode)");
    v.num("stand_before", stand_before, "s", ge(0.0), "Standing time before walking");
    v.num("stand_after", stand_after, "s", ge(0.0), "Standing time after the plan ends");
    v.num("seed", seed, "-", ge(0), "Seed of every random draw of the plant");
    v.flag("log_joints", log_joints, "Log desired and measured joint positions");
    v.flag("save_replay", save_replay,
           "Write model.mjb and qpos.csv into the run folder (for a video or a viewer replay; about 50 MB)");
    v.num("push_time", push_time, "s", anyValue(), "Time of a push (< 0: no push)");
    v.vec("push_force", push_force, "N", anyValue(), "Push force in the world frame");
    v.num("push_duration", push_duration, "s", ge(0.0), "Push duration");
    v.text("push_body", push_body, "Link the push is applied to");
    v.num("change_time", change_time, "s", anyValue(),
          "Time after the walk starts at which a new velocity command is merged by replanning (< 0: none)");
    v.num("change_speed", change_speed, "m/s", closed(-1.0, 2.0), "Forward speed of the new command (< 0: backward)");
    v.num("change_yaw_rate_deg", change_yaw_rate_deg, "deg/s", anyValue(), "Yaw rate of the new command");
    v.num("change_duration", change_duration, "s", gt(0.0), "Duration of the new command");
    v.flag("feedforward_only", feedforward_only,
           "Ablation: bypass layer 2 (the IK tracks the planned CoM, no DCM/ZMP feedback)");
    v.section("faults", faults);
  }
};

/// Top-level config.
struct Config {
  std::string robot = "icub_v2_5";
  planner::PlannerParams planner;
  simplified::DcmControllerParams dcm_controller;
  simplified::ZmpComParams zmp_com;
  wholebody::WholeBodyParams wholebody;
  estimation::EstimatorParams estimation;
  simplified::StepAdjustmentParams step_adjustment;
  simplified::StepTimingParams step_timing;  ///< the next lift-off delayed in double support
  wholebody::FootCopParams foot_cop;
  controller::TipHoldParams tip_hold;  ///< standing: the desired CoM held while a foot is unloaded
  controller::SwingZmpParams swing_zmp;     ///< swing-leg ZMP compensation (controller/swing_zmp.hpp)
  controller::TickPeriodParams controller;  ///< section "controller": the integrators' step after a late tick
  controller::SafeStopParams safe_stop;     ///< section "safe_stop": stopping after a fault (safe_stop.hpp)
  sim::SimParams sim;
  ScenarioParams scenario;
  model::RobotConfig robot_config;  ///< loaded from `robot` (not a YAML section of its own)

  template <class V>
  void visit(V& v) {
    v.text("robot", robot, "Robot config: a name under data/robots (icub_v2_5) or a path to a YAML file");
    v.section("planner", planner);
    v.section("dcm_controller", dcm_controller);
    v.section("zmp_com", zmp_com);
    v.section("wholebody", wholebody);
    v.section("estimation", estimation);
    v.section("step_adjustment", step_adjustment);
    v.section("step_timing", step_timing);
    v.section("foot_cop", foot_cop);
    v.section("tip_hold", tip_hold);
    v.section("swing_zmp", swing_zmp);
    v.section("controller", controller);
    v.section("safe_stop", safe_stop);
    v.section("sim", sim);
    v.section("scenario", scenario);
  }
};

/// The data folder: $DCMWALK_DATA_DIR (set by the Python package), else python/dcmwalk/data of the source tree.
std::string dataDir();

/// Path of the gain preset of an architecture: <data>/architectures/<dcm_controller>_<wholebody>.yaml.
std::string architecturePresetPath(const std::string& dcm_controller, const std::string& wholebody);

/// A config file argument: an existing path, or the name of a preset under <data>/presets (with or without
/// .yaml, e.g. fast_gait). Throws ConfigError naming the presets when it is neither.
std::string configFilePath(const std::string& name_or_path);

/// Where each layer of a config comes from, lowest first:
///   default (the Params structs) < command default (`defaults`, the command line's own defaults such as
///   sim.profile=nominal) < robot file < architecture preset < robot file `architectures.<type>_<mode>` < config
///   files in order, each followed by its own `architectures.<type>_<mode>` section < command line (`overrides`:
///   --set and the options that stand for fields).
/// Reads and validates (unknown fields name the file and line and the nearest valid field; every range and the
/// cross-field checks of checkConfig), loads the robot config.
Config loadConfig(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                  const std::vector<std::string>& defaults = {});

/// Cross-field conditions a run needs beyond the per-section checks, so that `dcmwalk config` refuses what
/// `dcmwalk walk` would: the scenario's command within the planner's limits (in the units of the field the user
/// set, naming a preset that admits a speed the gait limits refuse), the ZMP-CoM gains against omega
/// (zmp_com.*.k_zmp < omega < zmp_com.*.k_com), the DCM controllers' own parameter checks. Throws
/// ConfigError/PlanError.
void checkConfig(const Config& c);

/// The resolved config as documented YAML, each field with where its value came from ("from: default",
/// "architecture preset mpc_position", "FILE:LINE", "command line", "command default"). Fields that an
/// architecture preset sets are written commented out unless a file or the command line sets them: they follow
/// the architecture chosen when the file is read back, so the output read back with --config behaves the same
/// for every architecture (it never shadows a preset).
std::string resolveConfigYaml(const std::vector<std::string>& files, const std::vector<std::string>& overrides,
                              const std::vector<std::string>& defaults = {});
/// The built-in defaults (the Params structs alone, no preset), documented.
std::string defaultConfigYaml();
std::string dumpConfig(const Config& c);
/// Every field as JSON [{"key", "unit", "range", "doc", "default"}], defaults of the Params structs (the source
/// of the command-line help texts).
std::string configFieldsJson();

}  // namespace dcmwalk::app
