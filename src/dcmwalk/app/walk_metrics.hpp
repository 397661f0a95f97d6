// Metrics of a closed-loop walk, accumulated tick by tick and written into summary.json.
//
// Two frames (see README "Where the figures and numbers come from"):
//  - estimator frame (`*_error_*`): what the controller sees, its estimate against its plan (the paper's figures):
//    DCM |xi_est - xi_ref| (ground plane), CoM |p_com_est - p_com_ref| (3-D), ZMP |r_meas - r_des|, feet
//    |p_sole_est - p_sole_ref|;
//  - ground truth (`*_true_*`), the simulator's state in its world frame (the estimator's world is anchored on the
//    true left sole at the start, so both frames coincide at t = 0 and drift apart by the odometry error):
//    DCM xi_true = p_com,xy + v_com,xy / omega from MuJoCo's CoM and CoM velocity, against xi_ref; CoM 3-D;
//    foot placement: each footstep's true sole position (xy) once it has landed and taken weight (at the middle
//    of the double support after its touchdown, at most 0.1 s after it) against the planned footstep;
//    drift: the true middle of the feet at the end against the plan's final middle of the feet;
//    stance-frame tracking (`*_error_stance_true_*`): the true DCM (ground plane) and CoM (3-D) in the frame of
//    the true stance sole (the odometry anchor: the single-support stance foot, in double support the foot that
//    was it) against the planned DCM and CoM in the frame of that foot's planned pose (both frames flat, yaw
//    only). It is the tracking error without the drift of the whole robot from the plan (odometry error, slip),
//    which the world-frame `*_error_true_*` include;
//    goal (goal mode): the true middle of the feet and heading at the end against the goal pose.
// Errors are RMS and max over the ticks of the run [m]; cycle times are per-tick wall-clock statistics [us], kept
// apart in timing.json so that summary.json is the same bytes for the same config, seed and version.
#pragma once

#include <string>
#include <vector>

#include "dcmwalk/app/run_log.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/model/robot_config.hpp"
#include "dcmwalk/sim/plant.hpp"

namespace dcmwalk::app {

class WalkMetrics {
 public:
  /// `ticks`: expected number of ticks (storage is reserved for them). `omega` [1/s] of the DCM definition.
  WalkMetrics(const model::RobotConfig& robot, double omega, int ticks);
  /// One tick: the controller's output, the plant's state and readings at the same instant, and the footsteps
  /// executed and planned so far (caller's time).
  void add(const controller::ControllerOutput& o, const sim::Plant& plant, const sim::SensorReadings& sr,
           const std::vector<planner::Footstep>& footsteps);
  /// A goal pose in W (goal mode): the summary then has the final error against it.
  void setGoal(double x, double y, double yaw);
  /// The metric fields of summary.json; `last` is the output of the last tick.
  void write(Json& j, const controller::ControllerOutput& last, const sim::Plant& plant) const;
  /// The wall-clock fields of timing.json: cycle_time_us.{estimation,planner,dcm_controller,zmp_com,wholebody,
  /// total}.{median,p99,mean,max} [us].
  void writeTiming(Json& j) const;

 private:
  const model::RobotConfig& robot_;
  double omega_;
  std::vector<double> e_dcm_, e_com_, e_zmp_, e_foot_, e_dcm_true_, e_com_true_, e_place_true_;
  std::vector<double> e_dcm_stance_true_, e_com_stance_true_;
  std::vector<double> tt_est_, tt_plan_, tt_dcm_, tt_zc_, tt_ik_, tt_tot_;
  int in_polygon_ = 0, polygon_samples_ = 0, ik_warnings_ = 0, dcm_fallbacks_ = 0;
  size_t steps_evaluated_ = 0;
  bool has_goal_ = false;
  double goal_x_ = 0, goal_y_ = 0, goal_yaw_ = 0;
};

}  // namespace dcmwalk::app
