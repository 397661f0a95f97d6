// The closed loop of the paper's architecture (Fig. 2) around the simulated robot, and the commands built on it.
//
// runWalk is the loop   plant -> sensors -> controller -> command -> plant   around controller::WalkingController
// (estimation, coordinator, layer 2: instantaneous eq. 7 | MPC eqs. 9-12 and ZMP-CoM eq. 13, layer 3: QP-IK
// eqs. 14-19; see walking_controller.hpp), with the scenario's commands given when their time comes, the injected
// faults (faults.hpp), a per-tick log (walk_log.hpp: log.csv, timing.csv) and the metrics (walk_metrics.hpp:
// summary.json; the wall-clock statistics in timing.json). The command is held over the tick by the plant. Logs are flushed on a fall, on an interrupt and
// at the end.
#pragma once

#include <cmath>
#include <functional>
#include <string>

#include "dcmwalk/app/config.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/estimation/state_estimator.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "dcmwalk/sim/plant.hpp"

namespace dcmwalk::app {

/// Called every few simulated tenths of a second with (simulated time, total time); returning false stops the
/// run (an interrupt): the log and summary written so far are kept.
using Progress = std::function<bool(double, double)>;

struct WalkResult {
  bool fell = false;
  bool interrupted = false;
  std::string fall_reason;
  std::string failure;       ///< why the run failed without a fall (a replan the planner refused), "" if it did not
  std::string summary_json;  ///< the text of summary.json (the same bytes for the same config, seed and version)
  std::string timing_json;   ///< the text of timing.json (wall clock: cycle_time_us, real_time_factor, wall_time_s)
};

/// The robot's readings as the estimator takes them (encoders, IMU, foot wrenches in the sole frames). No allocation
/// once `in` has the robot's sizes.
void readSensors(const sim::SensorReadings& sr, estimation::SensorInput& in);

/// The controller's parameters from a resolved config (its sections planner, dcm_controller, zmp_com, wholebody,
/// estimation, sim.control_dt and scenario.feedforward_only).
controller::ControllerParams controllerParams(const Config& c);

/// The walking command of the scenario (checked: finite, reachable within the planner limits).
planner::WalkCommand scenarioCommand(const Config& c);

/// `dcmwalk plan`: plans from the robot's home stance, writes footsteps.csv and trajectory.csv (100 Hz) in
/// out_dir; returns a JSON text with n_steps, duration_s, plan_time_us, foot_geometry.
std::string runPlan(const Config& c, const std::string& out_dir);

/// `dcmwalk pushes`' LIP capture bound (simplified/capture_bound.hpp) of a push of push_duration [s] at walk (plan)
/// time t [s] of the scenario's plan (phase "single_support" / "double_support"; "standing": the plan's initial
/// double support at rest, recovery steps of either foot), direction_rad [rad] in the heading frame of the plan at
/// t. Returns JSON: omega, mass_kg, kappa_m_per_Ns, the state and step times, and steps_0 / steps_1 / steps_2
/// (J_max_Ns with exactly n steps, J_at_most_Ns the best up to n, binding, the strategy), planned_1 / planned_2
/// (walking: the plan's own steps). What-ifs beyond the config: cop_margin [m] (the CoP that far inside the feet),
/// width_min [m] (NaN: step_adjustment.width_min; below 0: crossing steps).
std::string runCaptureBound(const Config& c, const std::string& phase, double t, double direction_rad,
                            double push_duration, double cop_margin = 0.0, double width_min = NAN);

/// `dcmwalk sim --stand T`: the plant alone in its home posture; returns the summary JSON text.
std::string runStand(const Config& c, double duration_s, const std::string& servo, const std::string& out_dir,
                     const Progress& progress);

/// `dcmwalk walk`: one closed-loop walk. Throws ConfigError/PlanError before anything runs on bad input.
WalkResult runWalk(const Config& c, const std::string& out_dir, const Progress& progress);

}  // namespace dcmwalk::app
