// Safe stop after a fault the controller cannot compensate (not in the paper; config section "safe_stop").
//
// While walking, the controller stops (WalkingController::stop: the swing in progress lands where it was planned,
// the feet come side by side and the robot stands in double support, servos on, the DCM and ZMP-CoM loops still
// closed) when
//   - a foot's force/torque sensor has been faulty (estimation/sensor_monitor.hpp: frozen, loaded in swing,
//     unloaded in stance) for ft_fault_s without a break: the ZMP feedback of that foot is gone and whenever the
//     other foot swings the ZMP-CoM loop runs open (no measured ZMP), i.e. the robot walks on blind.
// A fault shorter than ft_fault_s is ridden out (the walk goes on with the ZMP of the other foot). The stop is
// latched until reset(); a command given after it is refused (PlanError naming safe_stop). With enabled = false
// the controller walks on whatever the sensors say (the behaviour before issue 12).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::controller {

struct SafeStopParams {
  bool enabled = true;
  /// How the walk stops: "velocity" (WalkingController::stop, a zero-velocity command: the planner brings the
  /// feet side by side at the unicycle's position, which can take a step forward and one back) or "beside" (a
  /// goal: the feet side by side at the front foot, besideGoal below: the back foot steps up to it, one step).
  /// Measured (2 m at 0.2 m/s, nominal, seeds 0-1, the 64 F/T walks of the README fault table, reaction estimate,
  /// lip, 0.05 s): both stop all 64 safely; with beside the plan walks 3.9 s after the stop (median; velocity 4.6)
  /// and the feet lift off 3 times (median of the true contacts; velocity 5). On an earlier tree with the stop after
  /// 0.1 s, velocity stepped forward and back (instantaneous+position, the lasting left dropout: the right foot a
  /// full step ahead, then the left, then the right 6 cm back) and fell backwards in 4 of 4 such walks.
  std::string gait = "beside";
  /// [s] a F/T fault this long stops the walk. Measured (2 m at 0.2 m/s, nominal, seeds 0-1, the right F/T stuck
  /// or reading zero from 4 s on, hold reaction): stopped 1 s after the detection, all 8 walks of the position
  /// architectures fell while stopping (6.6-7.3 s); stopped 0.01 s after it, mpc+position stood in all 4 and
  /// instantaneous+position in 1 of 4. 0.1 s rides out the sensor monitor's one-tick false alarms (a foot that
  /// lands late: 0.01 s after the 2 deg IMU bias step) and stops 0.1 s after a real detection.
  /// Re-measured with the reaction estimate and the beside stop (15 Dec 2026, the same F/T walks, 16 per
  /// architecture): 0.1 s toppled 4 of the position architectures' 32 (mpc+position, the lasting left faults: the
  /// right foot already lifting, a full step on the faulty foot before the stop step), 0.05 s none, and no stop in
  /// the non-F/T faults (QP, encoder, IMU bias, late ticks: the IMU bias step's one-tick alarm is 0.01 s). The
  /// velocity presets keep 0.1 s: 0.05 s toppled instantaneous+velocity twice on an earlier tree (none on the last).
  double ft_fault_s = 0.05;
  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "Stop walking (finish the step, stand in double support) after a fault the "
                               "controller cannot compensate");
    v.choice("gait", gait, {"velocity", "beside"},
             "How the safe stop stops: a zero-velocity command (velocity) or the back foot stepping up beside the "
             "front one (beside)");
    v.num("ft_fault_s", ft_fault_s, "s", ge(0.0),
          "A foot force/torque sensor faulty this long while walking stops the walk (0: at the detection)");
  }
};

/// gait = beside: the goal (x, y, yaw) [m, m, rad] of the middle of the feet for a stop with the back foot beside
/// the front one. p_a, p_b: the two soles' positions once the step in progress has landed (W, ground plane),
/// yaw_a, yaw_b their yaws, heading the walk's [rad]. The front foot is the one further along the heading; the
/// goal is its position moved sideways (along its own lateral axis) by half its lateral distance to the other,
/// with its yaw.
inline Eigen::Vector3d besideGoal(const Eigen::Vector2d& p_a, double yaw_a, const Eigen::Vector2d& p_b, double yaw_b,
                                  double heading) {
  const Eigen::Vector2d fwd(std::cos(heading), std::sin(heading));
  const bool a_front = fwd.dot(p_a - p_b) >= 0.0;
  const Eigen::Vector2d& pf = a_front ? p_a : p_b;
  const Eigen::Vector2d& pk = a_front ? p_b : p_a;
  const double yaw = a_front ? yaw_a : yaw_b;
  const Eigen::Vector2d lat(-std::sin(yaw), std::cos(yaw));
  const Eigen::Vector2d g = pf + 0.5 * lat.dot(pk - pf) * lat;
  return {g.x(), g.y(), yaw};
}

/// Whether to stop now: faulty_s[f] [s] is how long foot f's sensor has been faulty without a break (0: trusted).
inline bool safeStopDue(const SafeStopParams& p, const double faulty_s[2]) {
  if (!p.enabled) return false;
  const auto due = [&p](double s) { return s > 0.0 && s > p.ft_fault_s - 1e-9; };
  return due(faulty_s[0]) || due(faulty_s[1]);
}

}  // namespace dcmwalk::controller
