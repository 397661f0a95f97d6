#include "dcmwalk/simplified/liftoff_timing.hpp"

#include <cmath>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::simplified {

LiftoffTimingOut liftoffTiming(const StepTimingParams& p, double omega, const LiftoffTimingIn& in) {
  // Both come from a checked config and plan (omega from planner.com_height, T from a touchdown after the
  // lift-off): a violation is a bug, not bad input.
  DCMWALK_CHECK(omega > 0.0 && std::isfinite(omega), "omega " << omega << " 1/s");
  DCMWALK_CHECK(in.T > 0.0 && std::isfinite(in.T), "time from the lift-off to the touchdown " << in.T << " s");
  LiftoffTimingOut o;
  const double tau = std::exp(omega * in.T);
  o.W_r_req = (tau * in.W_xi - in.W_xi_td_nom) / (tau - 1.0);
  planner::HalfPlanes st = in.next_stance, sup = in.support;
  for (int i = 0; i < st.n; ++i) st.b[i] -= p.zmp_margin;
  for (int i = 0; i < sup.n; ++i) sup.b[i] -= p.dcm_margin;
  Eigen::Vector2d r = o.W_r_req;
  if (p.axes == "lateral") {  // along the sole's x axis onto its centre: the lateral offset alone
    const Eigen::Vector2d ex(std::cos(in.stance_yaw), std::sin(in.stance_yaw));
    r -= ex * ex.dot(r - in.W_c_stance);
  }
  o.stance_violation = st.violation(r);
  o.support_violation = sup.violation(in.W_xi);
  o.capturable = !(o.stance_violation > 0.0);
  bool inward = true;
  if (p.axes == "lateral" && p.inward_only) {
    const Eigen::Vector2d ey(-std::sin(in.stance_yaw), std::cos(in.stance_yaw));
    inward = (in.swing_left ? 1.0 : -1.0) * ey.dot(o.W_r_req - in.W_c_stance) > 0.0;
  }
  // The inner edge: the half-plane of the next stance sole whose outward normal is nearest to the swing side.
  const Eigen::Vector2d ey_in =
      (in.swing_left ? 1.0 : -1.0) * Eigen::Vector2d(-std::sin(in.stance_yaw), std::cos(in.stance_yaw));
  int i_in = 0;
  for (int i = 1; i < in.next_stance.n; ++i)
    if (in.next_stance.A.row(i).dot(ey_in) > in.next_stance.A.row(i_in).dot(ey_in)) i_in = i;
  if (in.next_stance.n > 0) {
    const Eigen::Vector2d a = in.next_stance.A.row(i_in).transpose();
    o.dcm_inside = (in.next_stance.b[i_in] - a.dot(in.W_xi)) / a.norm();
  }
  const bool hold = !p.hold_after_delay || in.delayed > 0.0;
  o.margin_short = hold && p.capture_margin > 0.0 && o.dcm_inside < p.capture_margin;
  o.unloaded = hold && p.load_share > 0.0 && in.stance_load_share < p.load_share;
  const bool budget = in.delayed + p.delay_step <= p.delay_max + 1e-9;
  const bool in_polygon = !(o.support_violation > 0.0);
  o.delay = p.enabled && budget && ((((!o.capturable && inward) || o.margin_short) && in_polygon) || o.unloaded);
  return o;
}

}  // namespace dcmwalk::simplified
