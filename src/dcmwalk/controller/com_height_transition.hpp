// Transition of the CoM height reference from the height the robot stands at when the controller starts (its
// home posture: 0.530 m for iCub) to the plan's constant height z0 = planner.com_height (not in the paper, whose
// LIP height is constant, eq. 1). Without it the reference jumps by z0 - z_start at the first tick, and the
// whole-body QP's CoM task (wholebody.com_kp) turns the jump into a vertical CoM velocity command of
// com_kp (z0 - z_start): 0.9 m/s for a 3 cm change, a kick that tipped iCub over before its first step
// (`--set planner.com_height=0.50`, mpc+position, nominal).
//
// Law: a minimum-jerk (quintic) blend over T = 1.875 |z0 - z_start| / v_max, which peaks at the vertical speed
// v_max = planner.com_height_speed (the quintic's peak speed is 15/8 of the mean one), with zero velocity and
// acceleration at both ends:
//   z(t)  = z0 + (z_start - z0) (1 - s(tau)),   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5,   tau = (t - t0) / T,
//   dz(t) = -(z_start - z0) s'(tau) / T,         s'(tau) = 30 tau^2 (1 - tau)^2,
// z = z0 and dz = 0 for tau >= 1. The controller starts it at its first tick (t0), runs it while standing and
// plans the first lift-off no earlier than its end (the initial double support is lengthened if needed).
// v_max = 0 (or |z0 - z_start| below 0.1 mm) turns it off: the reference is z0 from the first tick.
// Inputs: heights [m] in the estimator's world W (flat feet at z = 0), times [s] on the controller's clock.
#pragma once

#include <algorithm>
#include <cmath>

namespace dcmwalk::controller {

class ComHeightTransition {
 public:
  /// Starts a transition at time t0 from z_start towards z0 at peak speed v_max [m/s] (0: no transition).
  void start(double t0, double z_start, double z0, double v_max) {
    t0_ = t0;
    dz_ = z_start - z0;
    T_ = (v_max > 0.0 && std::abs(dz_) > 1e-4) ? 1.875 * std::abs(dz_) / v_max : 0.0;
  }
  /// The time at which the reference reaches z0 (t0 when there is no transition).
  double endTime() const { return t0_ + T_; }
  double duration() const { return T_; }
  /// Replaces z0 + offset: the plan's height z_plan and vertical velocity v_plan by the blended ones at time t.
  void apply(double t, double& z_plan, double& v_plan) const {
    if (!(T_ > 0.0) || t >= t0_ + T_) return;
    const double tau = std::clamp((t - t0_) / T_, 0.0, 1.0);
    const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    const double ds = 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau);
    z_plan += dz_ * (1.0 - s);
    v_plan -= dz_ * ds / T_;
  }

 private:
  double t0_ = 0.0, dz_ = 0.0, T_ = 0.0;
};

}  // namespace dcmwalk::controller
