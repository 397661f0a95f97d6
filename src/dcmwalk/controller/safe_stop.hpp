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

#include <cmath>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::controller {

struct SafeStopParams {
  bool enabled = true;
  /// [s] a F/T fault this long stops the walk. Measured (2 m at 0.2 m/s, nominal, seeds 0-1, the right F/T stuck
  /// or reading zero from 4 s on, hold reaction): stopped 1 s after the detection, all 8 walks of the position
  /// architectures fell while stopping (6.6-7.3 s); stopped 0.01 s after it, mpc+position stood in all 4 and
  /// instantaneous+position in 1 of 4. 0.1 s rides out the sensor monitor's one-tick false alarms (a foot that
  /// lands late: 0.01 s after the 2 deg IMU bias step) and stops 0.1 s after a real detection.
  double ft_fault_s = 0.1;
  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "Stop walking (finish the step, stand in double support) after a fault the "
                               "controller cannot compensate");
    v.num("ft_fault_s", ft_fault_s, "s", ge(0.0),
          "A foot force/torque sensor faulty this long while walking stops the walk (0: at the detection)");
  }
};

/// Whether to stop now: faulty_s[f] [s] is how long foot f's sensor has been faulty without a break (0: trusted).
inline bool safeStopDue(const SafeStopParams& p, const double faulty_s[2]) {
  if (!p.enabled) return false;
  const auto due = [&p](double s) { return s > 0.0 && s > p.ft_fault_s - 1e-9; };
  return due(faulty_s[0]) || due(faulty_s[1]);
}

}  // namespace dcmwalk::controller
