// Faults injected into a closed-loop walk (config section scenario.faults), for testing what the controller does
// when a sensor, the solver or the control thread misbehaves. Each fault is off while its time is < 0; times are
// the run's clock [s]. They act between the plant and the controller (sensor faults on the readings the
// controller gets, a late tick on the command the plant gets) or through the controller's test hook (the QP).
//   ik_fail:       the whole-body QP fails on ik_fail_ticks consecutive ticks from ik_fail_time
//   ft:            the foot force/torque sensor of ft_foot drops out (reads zero) or sticks (keeps the value it had
//                  when the fault started) over [ft_time, ft_time + ft_duration)
//   encoder_spike: one tick at encoder_spike_time, joint encoder_spike_joint reads encoder_spike_rad too much
//   imu_bias_step: from imu_bias_step_time on, the IMU orientation is off by the rotation imu_bias_step_deg
//                  (rotation vector in the IMU frame, degrees)
//   late_tick:     from late_tick_time, the controller does not run for late_tick_count ticks and the plant keeps
//                  the previous command (a control thread that overran its period)
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dcmwalk/app/run_log.hpp"
#include "dcmwalk/common/params.hpp"
#include "dcmwalk/controller/walking_controller.hpp"

namespace dcmwalk::app {

struct FaultParams {
  double ik_fail_time = -1.0;
  int ik_fail_ticks = 1;
  double ft_time = -1.0;
  double ft_duration = 0.5;
  std::string ft_foot = "left";
  std::string ft_mode = "dropout";
  double encoder_spike_time = -1.0;
  std::string encoder_spike_joint = "";
  double encoder_spike_rad = 0.2;
  double imu_bias_step_time = -1.0;
  Eigen::Vector3d imu_bias_step_deg{2.0, 0.0, 0.0};
  double late_tick_time = -1.0;
  int late_tick_count = 2;

  template <class V>
  void visit(V& v) {
    v.num("ik_fail_time", ik_fail_time, "s", anyValue(), "Time the whole-body QP starts failing (< 0: never)");
    v.num("ik_fail_ticks", ik_fail_ticks, "ticks", closed(1, 100000), "Consecutive ticks on which the QP fails");
    v.num("ft_time", ft_time, "s", anyValue(), "Time a foot force/torque sensor fault starts (< 0: never)");
    v.num("ft_duration", ft_duration, "s", ge(0.0), "Duration of the force/torque sensor fault");
    v.choice("ft_foot", ft_foot, {"left", "right"}, "Foot whose force/torque sensor fails");
    v.choice("ft_mode", ft_mode, {"dropout", "stuck"},
             "dropout: the sensor reads zero; stuck: it keeps the value it had when the fault started");
    v.num("encoder_spike_time", encoder_spike_time, "s", anyValue(), "Time of a one-tick encoder spike (< 0: never)");
    v.text("encoder_spike_joint", encoder_spike_joint,
           "Controlled joint whose encoder spikes (empty: the first controlled joint)");
    v.num("encoder_spike_rad", encoder_spike_rad, "rad", anyValue(), "Size of the encoder spike");
    v.num("imu_bias_step_time", imu_bias_step_time, "s", anyValue(),
          "Time from which the IMU orientation has an extra bias (< 0: never)");
    v.vec("imu_bias_step_deg", imu_bias_step_deg, "deg", anyValue(),
          "The IMU orientation bias step, a rotation vector in the IMU frame");
    v.num("late_tick_time", late_tick_time, "s", anyValue(), "Time of a late controller tick (< 0: never)");
    v.num("late_tick_count", late_tick_count, "ticks", closed(1, 100), "Ticks the command is held by the late tick");
  }
};

/// Applies the configured faults tick by tick and records what was injected and how the controller reacted.
class FaultInjector {
 public:
  /// Resolves the joint name (ConfigError "scenario.faults.encoder_spike_joint: ..." when unknown).
  FaultInjector(const FaultParams& p, const std::vector<std::string>& joints, double dt);
  bool any() const { return any_; }
  /// Before the controller's tick at time t: sensor faults on `in`, the QP failure through `ctrl`.
  /// Returns false when the controller must not run this tick (a late tick: the plant keeps its command).
  bool beforeTick(double t, estimation::SensorInput& in, controller::WalkingController& ctrl);
  /// After the tick: counts the controller's reactions (IK fallbacks, held ticks, a safe hold, the F/T faults its
  /// sensor monitor caught and when it trusted them again, a safe stop). Called whether faults are injected or not.
  void afterTick(const controller::ControllerOutput& o, bool ran);
  /// The "faults" object of summary.json: what was injected (and when), the reaction, the outcome.
  Json json(bool fell) const;
  /// The F/T faults the controller detected and its reactions, "; "-separated ("" when none): summary.json's
  /// "sensor_faults", with or without injected faults (a detection without an injected fault is a false alarm).
  std::string sensorFaults() const;

 private:
  FaultParams p_;
  double dt_;
  int joint_ = 0;
  bool any_ = false;
  bool ik_done_ = false, spike_done_ = false;
  int late_left_ = -1;
  bool stuck_init_ = false;
  model::Vector6d stuck_ = model::Vector6d::Zero();
  std::vector<std::string> events_;
  int ik_warning_ticks_ = 0, skipped_ticks_ = 0, rejected_ticks_ = 0;
  bool safe_hold_ = false;
  std::string safe_hold_what_;
  double safe_hold_t_ = NAN;
  estimation::FtFault ft_state_[2] = {estimation::FtFault::none, estimation::FtFault::none};
  double ft_since_[2] = {NAN, NAN};
  std::vector<std::string> sensor_events_;
  bool safe_stop_ = false;
  double safe_stop_t_ = NAN;
};

}  // namespace dcmwalk::app
