// The time step that the integrators of one controller tick use (not in the paper; config section
// "controller"). The plan is sampled at the caller's clock, so after a late tick (the control thread overran and
// the servos held the command for k periods) the references have moved on by (k + 1) dt. With integration =
// elapsed, the integrated states move by the time that really passed since the last tick that ran:
//   h = clamp(t - t_last, dt / 2, max_late_ticks * dt),   h = dt when |t - t_last - dt| <= 1e-6 dt,
// used by the ZMP-CoM controller's desired CoM (x_des += xdot* h), the instantaneous DCM controller's integral
// and the whole-body IK (its task integrals, the position-mode integration of the desired state, the step of the
// joint position limits (18)). With integration = nominal, h = dt always (every tick assumed on time).
// With integration = pause, h = dt and the plan's clock waits for the robot: the servos held the robot for the
// k lost periods, so the plan time is delayed by them (lateTickPause: min(t - t_last - dt, (max_late_ticks - 1)
// dt)) and the references carry on from where the robot was stopped, instead of k dt ahead of it.
// The snap to dt keeps an on-time tick bit-identical to the nominal step (t_k = k dt is rounded).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::controller {

struct TickPeriodParams {
  /// elapsed | nominal | pause. Measured (mpc+position, 2 m at 0.2 m/s, nominal, seed 0, the command held
  /// 3 ticks at 4 s): both walk, but elapsed makes the position command jump by the 4 ticks' worth and the servos'
  /// kick shows as a 20.0 cm spike of the estimated DCM for 3 ticks (estimator-frame DCM error max 19.95 cm,
  /// ground truth 3.57 cm); nominal: 3.40 cm (ground truth 3.57 cm). Default pause, measured (2 m at 0.2 m/s,
  /// nominal, seeds 0-1, the command held 2 and 3 ticks at 4 s, all four architectures; README fault table):
  /// with nominal the instantaneous architectures fell in 6 of 8 walks (the references ran 2-3 ticks ahead of
  /// the held robot and the sagittal ZMP went into a heel-toe limit cycle), with pause 1 of 8; an on-time tick
  /// is the same in all three.
  std::string integration = "pause";
  double max_late_ticks = 5.0;          ///< bound of h [control periods]
  template <class V>
  void visit(V& v) {
    v.choice("integration", integration, {"elapsed", "nominal", "pause"},
             "Time step of the integrators after a late tick: the time elapsed since the last tick that ran, "
             "or the control period (pause: also the plan's clock delayed by the lost periods)");
    v.num("max_late_ticks", max_late_ticks, "ticks", closed(1.0, 100.0),
          "Upper bound of the elapsed-time step, in control periods");
  }
};

/// integration = pause: the time [s] by which the plan's clock is delayed at this tick (0 when on time or
/// otherwise); t_last NaN: 0.
inline double lateTickPause(const TickPeriodParams& p, double dt, double t, double t_last) {
  const double e = t - t_last;
  if (p.integration != "pause" || !std::isfinite(e) || e <= dt * (1.0 + 1e-6)) return 0.0;
  return std::min(e - dt, (p.max_late_ticks - 1.0) * dt);
}

/// h [s] above; t_last NaN (no tick ran yet): dt.
inline double tickPeriod(const TickPeriodParams& p, double dt, double t, double t_last) {
  const double e = t - t_last;
  if (p.integration != "elapsed" || !std::isfinite(e) || std::abs(e - dt) <= 1e-6 * dt) return dt;
  return std::clamp(e, 0.5 * dt, p.max_late_ticks * dt);
}

}  // namespace dcmwalk::controller
