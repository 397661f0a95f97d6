// Swing-leg ZMP compensation (not in the paper; config section "swing_zmp", off by default: gain = 0).
//
// Layer 2 treats the robot as a LIP: the ZMP r it commands is that of a point mass at the CoM. The swing leg is
// not a point mass at the CoM: when it accelerates, the whole-body QP keeps the total CoM on its reference, so the
// trunk accelerates against the leg, and the two horizontal accelerations at different heights are a moment about
// the CoM (a rate of centroidal angular momentum k_dot). The contact CoP is then r + Delta with
// Delta = (-k_dot_y, k_dot_x) / (m g). This block models Delta by the planned swing-foot acceleration
//   Delta = gain * a_sw,   a_sw = d^2/dt^2 W_p_swing (horizontal, from the plan, central difference over +-dt),
// zero in double support, |Delta| bounded by max_offset [m], and uses it in two places of the tick:
//   - the ZMP-CoM controller's ZMP reference (eq. 13) becomes r_des + Delta, the CoP the feet should measure for
//     the LIP's r_des; without it, eq. 13 reads Delta as a ZMP error and moves the CoM against it. Delta does
//     not depend on the loop's state (a feedforward of the plan), so the loop's characteristic polynomial and
//     its gain margin (zmp_com.hpp) are unchanged;
//   - the DCM controller's support polygon of the current tick (the MPC's first step, or the instantaneous
//     law's clamp) becomes P intersected with (P - Delta): the LIP's ZMP must leave both r and r + Delta in
//     the foot (each half-plane a' r <= b becomes a' r <= min(b, b - a' Delta)). So that it never empties, Delta
//     is scaled down until the polygon's vertex centroid c keeps half its distance to every edge in P - Delta
//     (a_i' Delta <= (b_i - a_i' c) / 2): c then lies in the shrunk polygon.
// Measured gain (iCub, dcmwalk walk --dcm-controller mpc --wholebody position --speed 0.38 --distance 10
// --preset fast_gait, nominal, seed 0, t = 5-20 s, single-support ticks): the true contact CoP (zmp_*_true,
// simulator contact forces) minus the desired ZMP, in the stance sole frame, against the planned swing-foot
// acceleration along the sole: least squares 0.0075 s^2 (correlation 0.82; +7.3 cm at lift-off, -6.1 cm before
// touchdown, +-7 m/s^2); mpc+velocity at 0.32 m/s: 0.0077 s^2 (correlation 0.70). With the angular momentum task
// of the fast_gait preset the offset shrinks (late in the swing it is gone) and the fit no longer holds.
// Measured effect, none so far, so it stays off: Table I (`dcmwalk benchmark --workers 2`, 10 m, nominal, seed 0,
// fast_gait) mpc+velocity / mpc+position / instantaneous+velocity / instantaneous+position 0.475 / 0.459 / 0.412 /
// 0.475 m/s off, 0.459 / 0.459 / 0.428 / 0.459 with gain 0.004 (one bisection step either way); single walks with
// the task at weight 100: gain 0.0075 made mpc+position fall at 0.41 m/s (18.0 s; it walks without), gain 0.003
// left its fall at 0.45 m/s unchanged (4.8 s against 4.6 s). (Measured before the centroid scaling above was added;
// at gain 0.004 the offset, below 0.004 * 8 m/s^2 = 3.2 cm along the sole, stays within the 4 cm it allows there.)
//
// Edge margin (polygon_margin, independent of the gain; 0: off): every half-plane of the DCM controller's polygon
// of the current tick is moved inward by m = min(polygon_margin, (b_i - a_i' c) / 2 over the edges i), so that
// the desired ZMP stays m inside the sole and the vertex centroid c stays inside. Why: at 0.5 m/s (mpc+position,
// fast_gait, nominal, seed 0) the DCM controller put the ZMP on the stance sole's boundary for 0.1-0.2 s per
// step, the true contact CoP sat on a corner of the sole (heel-outer), the foot rolled 2-5 deg onto it and, held
// by one corner's friction only, turned about the vertical by 4-11 deg per step until the feet crossed.
//
// Inputs: the plan, the plan time t [s] and its sample at t, dt [s]. Output: Delta (2) [m] in W. No allocation.
#pragma once

#include <Eigen/Core>
#include <algorithm>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/planner/walking_plan.hpp"

namespace dcmwalk::controller {

struct SwingZmpParams {
  double gain = 0.0;         ///< [s^2] ZMP offset per unit swing-foot acceleration (0: off)
  double max_offset = 0.03;  ///< [m] bound of |Delta|
  bool shrink_support = true;  ///< also shrink the DCM controller's support polygon (else only eq. 13's reference)
  double polygon_margin = 0.0;  ///< [m] the DCM controller's polygon moved inward by this on every edge (0: off)
  template <class V>
  void visit(V& v) {
    v.num("gain", gain, "s^2", closed(0.0, 0.05),
          "Swing-leg ZMP compensation: expected CoP offset per unit planned swing-foot acceleration, fed to the "
          "ZMP-CoM reference and the DCM controller's polygon (controller/swing_zmp.hpp); 0: off");
    v.num("max_offset", max_offset, "m", closed(0.0, 0.1), "Bound of the CoP offset's norm");
    v.flag("shrink_support", shrink_support,
           "Also keep the LIP ZMP plus the offset inside the DCM controller's support polygon");
    v.num("polygon_margin", polygon_margin, "m", closed(0.0, 0.05),
          "Distance the DCM controller's desired ZMP keeps from every edge of the support polygon (at most half "
          "the centroid's distance to an edge); 0: the whole sole");
  }
};

class SwingZmp {
 public:
  void initialize(const SwingZmpParams& p, double dt) {
    p_ = p;
    dt_ = dt;
    delta_.setZero();
  }
  bool enabled() const { return p_.gain > 0.0; }
  /// Delta at plan time t from the plan (ps: its sample at t), and the edge margin of this tick. No allocation.
  const Eigen::Vector2d& update(const planner::WalkingPlan& plan, double t, const planner::PlanSample& ps) {
    delta_.setZero();
    margin_ = 0.0;
    if (enabled() && ps.phase != planner::Phase::DoubleSupport) offset(plan, t, ps);
    if (p_.polygon_margin > 0.0 && ps.support.n > 0) {
      // At most half the room the centroid keeps to each edge once Delta has moved it (shrink_support).
      const planner::HalfPlanes P = ps.support.halfPlanes();
      const Eigen::Vector2d c = centroid(ps.support);
      margin_ = p_.polygon_margin;
      for (int i = 0; i < P.n; ++i) {
        const double push = p_.shrink_support ? std::max(0.0, P.A.row(i).dot(delta_)) : 0.0;
        margin_ = std::min(margin_, std::max(0.0, 0.5 * (P.b(i) - P.A.row(i).dot(c) - push)));
      }
    }
    return delta_;
  }
  const Eigen::Vector2d& delta() const { return delta_; }
  /// The edge margin of this tick [m] (0 when polygon_margin = 0).
  double margin() const { return margin_; }
  /// P intersected with (P - Delta) (shrink_support; a no-op when off or Delta = 0), then every edge moved inward
  /// by the margin, in place.
  void shrink(planner::HalfPlanes& P) const {
    if (enabled() && p_.shrink_support)
      for (int i = 0; i < P.n; ++i) P.b(i) = std::min(P.b(i), P.b(i) - P.A.row(i).dot(delta_));
    for (int i = 0; i < P.n; ++i) P.b(i) -= margin_;
  }

 private:
  static Eigen::Vector2d centroid(const planner::SupportPolygon& poly) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = 0; i < poly.n; ++i) c += poly.W_v[i];
    return c / poly.n;
  }
  /// Delta in single support (gain > 0): gain times the planned swing-foot acceleration, bounded and scaled.
  void offset(const planner::WalkingPlan& plan, double t, const planner::PlanSample& ps) {
    const int sw = ps.phase == planner::Phase::LeftStance ? 1 : 0;
    plan.sample(t - dt_, a_);
    plan.sample(t + dt_, b_);
    if (a_.phase != ps.phase || b_.phase != ps.phase) return;  // at a phase boundary: no difference across it
    const Eigen::Vector2d acc = (b_.feet[sw].W_v.head<2>() - a_.feet[sw].W_v.head<2>()) / (2.0 * dt_);
    delta_ = p_.gain * acc;
    const double n = delta_.norm();
    if (n > p_.max_offset) delta_ *= p_.max_offset / n;
    if (ps.support.n == 0) return;
    const planner::HalfPlanes P = ps.support.halfPlanes();
    const Eigen::Vector2d c = centroid(ps.support);
    double scale = 1.0;
    for (int i = 0; i < P.n; ++i) {
      const double push = P.A.row(i).dot(delta_), room = 0.5 * (P.b(i) - P.A.row(i).dot(c));
      if (push > room) scale = std::min(scale, std::max(0.0, room) / push);
    }
    delta_ *= scale;
  }
  SwingZmpParams p_;
  double dt_ = 0.01;
  Eigen::Vector2d delta_ = Eigen::Vector2d::Zero();
  double margin_ = 0.0;
  planner::PlanSample a_, b_;
};

}  // namespace dcmwalk::controller
