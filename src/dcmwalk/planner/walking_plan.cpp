#include "dcmwalk/planner/walking_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/common/so3.hpp"

namespace dcmwalk::planner {

namespace {

using Vec2 = Eigen::Vector2d;

/// Cubic Hermite on [0, T]: value and derivative at s.
/// Toe-down pitch theta [rad] and its rate [rad/s] of a nominal swing (not in the paper). Rising (tau < ta), the
/// toe gives up a fraction `ratio` of the sole's height above its lift-off height, dz: sin(theta) = ratio dz /
/// l_toe (the toe stays (1 - ratio) dz above the ground); then theta returns to 0 with a smoothstep over the first
/// half of the descent (flat before touchdown, C1 at the apex where dz' = 0). Why: a flat foot lifted from behind
/// the body needs the trailing ankle to dorsiflex further; iCub's ankle pitch limit (-35 deg, 12 deg beyond its
/// home -23 deg) was reached at lift-off for swing heights of 5 cm and more, the foot then pitched and the base
/// tilted until the robot fell (planner.swing_height=0.05, every architecture).
inline void swingPitch(double ratio, double l_toe, double dz, double vz, double dz_apex, double tau, double ta,
                       double T, double& theta, double& rate) {
  theta = rate = 0.0;
  if (!(ratio > 0.0) || !(l_toe > 0.0)) return;
  if (tau < ta) {
    const double a = std::clamp(ratio * dz / l_toe, 0.0, 0.99);
    theta = std::asin(a);
    rate = a > 0.0 && a < 0.99 ? ratio * vz / (l_toe * std::sqrt(1.0 - a * a)) : 0.0;
    return;
  }
  const double Tf = 0.5 * (T - ta), v = (tau - ta) / Tf;
  if (!(Tf > 0.0) || v >= 1.0) return;
  const double th_a = std::asin(std::clamp(ratio * dz_apex / l_toe, 0.0, 0.99));
  theta = th_a * (1.0 - v * v * (3.0 - 2.0 * v));
  rate = -th_a * 6.0 * v * (1.0 - v) / Tf;
}

inline void hermite(double p0, double v0, double p1, double v1, double T, double s, double& p, double& v) {
  const double a2 = (3.0 * (p1 - p0) - (2.0 * v0 + v1) * T) / (T * T);
  const double a3 = (2.0 * (p0 - p1) + (v0 + v1) * T) / (T * T * T);
  p = p0 + s * (v0 + s * (a2 + s * a3));
  v = v0 + s * (2.0 * a2 + 3.0 * a3 * s);
}

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

void rectangle(const Vec2& c, double yaw, double l, double w, std::array<Vec2, 4>& out) {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double loc[4][2] = {{0.5 * l, -0.5 * w}, {0.5 * l, 0.5 * w}, {-0.5 * l, 0.5 * w}, {-0.5 * l, -0.5 * w}};
  for (int i = 0; i < 4; ++i) out[i] = c + Vec2(cy * loc[i][0] - sy * loc[i][1], sy * loc[i][0] + cy * loc[i][1]);
}

/// The angle equal to a modulo 2 pi that is nearest to `ref` [rad].
inline double unwrapNear(double a, double ref) { return ref + wrapAngle(a - ref); }

/// Convex hull (Andrew's monotone chain) of up to 8 points, counter-clockwise, collinear points dropped.
void hull(std::array<Vec2, 8> pts, int n, SupportPolygon& poly) {
  auto less = [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); };
  for (int i = 1; i < n; ++i)  // insertion sort: n <= 8
    for (int j = i; j > 0 && less(pts[j], pts[j - 1]); --j) std::swap(pts[j], pts[j - 1]);
  std::array<Vec2, 17> h;
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 1e-15) --k;
    h[k++] = pts[i];
  }
  for (int i = n - 2, t = k + 1; i >= 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 1e-15) --k;
    h[k++] = pts[i];
  }
  poly.n = std::min(k - 1, SupportPolygon::kMax);
  for (int i = 0; i < poly.n; ++i) poly.W_v[i] = h[i];
}

}  // namespace

SupportPolygon SupportPolygon::convexHull(const std::array<Eigen::Vector2d, kMax>& pts, int n) {
  DCMWALK_CHECK(n >= 0 && n <= kMax, "SupportPolygon::convexHull: " << n << " points, at most " << kMax);
  SupportPolygon poly;
  hull(pts, std::clamp(n, 0, kMax), poly);
  return poly;
}

HalfPlanes SupportPolygon::halfPlanes() const {
  HalfPlanes H;
  H.n = n;
  for (int i = 0; i < n; ++i) {
    const Vec2 e = W_v[(i + 1) % n] - W_v[i];
    const Vec2 nrm = Vec2(e.y(), -e.x()).normalized();
    H.A.row(i) = nrm.transpose();
    H.b[i] = nrm.dot(W_v[i]);
  }
  return H;
}

double SupportPolygon::margin(const Eigen::Vector2d& r) const {
  return n > 0 ? -halfPlanes().violation(r) : std::numeric_limits<double>::infinity();
}

Eigen::Vector2d WalkingPlan::rectangleCentre(Foot f, const FootPose& pose) const { return soleCentre(geom_, f, pose); }

namespace {
/// Unwrapped yaws: the right foot within pi of the left one, a kept swing's target within pi of its lift-off
/// yaw, so that every yaw of the plan is continuous and yaw differences are plain differences.
PlanStart unwrapped(const PlanStart& start_in) {
  PlanStart start = start_in;
  start.right.yaw = unwrapNear(start.right.yaw, start.left.yaw);
  if (start.has_swing)
    start.swing.pose.yaw = unwrapNear(start.swing.pose.yaw, start.swing.foot == Foot::Left ? start.left.yaw : start.right.yaw);
  return start;
}
}  // namespace

WalkingPlan WalkingPlan::build(const PlannerParams& p, const FootGeometry& g, const PlanStart& start_in,
                               const WalkCommand& c) {
  const PlanStart start = unwrapped(start_in);
  validateParams(p, "planner");
  checkFootGeometry(g);
  checkCommand(p, c);
  FootPose feet[2] = {start.left, start.right};
  int next = start.next_swing;
  if (start.has_swing) {
    feet[static_cast<int>(start.swing.foot)] = start.swing.pose;
    next = static_cast<int>(other(start.swing.foot));
  }
  return buildFromSteps(p, g, start, planFootsteps(p, feet[0], feet[1], c, next, start.from_rest));
}

WalkingPlan WalkingPlan::buildFromSteps(const PlannerParams& p, const FootGeometry& g, const PlanStart& start_in,
                                        const std::vector<Footstep>& fs) {
  const PlanStart start = unwrapped(start_in);
  validateParams(p, "planner");
  checkFootGeometry(g);
  requireFinite(start.W_xi, "start.W_xi");
  requireFinite(start.W_xi_dot, "start.W_xi_dot");
  requireFinite(start.W_p_com, "start.W_p_com");
  WalkingPlan plan;
  plan.params_ = p;
  plan.quintic_swing_ = p.swing_profile == "quintic";
  plan.geom_ = g;
  plan.omega_ = p.omega();
  const double om = plan.omega_;
  plan.initial_[0] = start.left;
  plan.initial_[1] = start.right;
  plan.z_com_ = 0.5 * (start.left.W_p.z() + start.right.W_p.z()) + p.com_height;

  FootPose feet[2] = {start.left, start.right};
  double t_ds = 0.0;  // start of the double support before the first new lift-off
  if (start.has_swing) {
    DCMWALK_CHECK(start.swing.t_touchdown > 0.0, "a kept swing must land after the merge time");
    const int f = static_cast<int>(start.swing.foot);
    plan.steps_.push_back(start.swing);
    Swing sw{start.swing.t_liftoff, start.swing.t_touchdown, feet[f], start.swing.pose};
    if (start.retarget) {
      sw.retarget = true;
      sw.ts = 0.0;
      sw.p0 = start.swing_W_p;
      sw.v0 = start.swing_W_v;
      sw.yaw0 = unwrapNear(start.swing_yaw, start.swing.pose.yaw);
      sw.yaw_rate0 = start.swing_yaw_rate;
    }
    plan.swings_[f].push_back(sw);
    feet[f] = start.swing.pose;
    t_ds = start.swing.t_touchdown;
  }

  // Single-support phases: lift-off, touchdown, stance foot, ZMP.
  struct SS {
    double t0, t1;
    Foot stance;
    Vec2 z;
    int step;
    FootPose stance_pose, swing_from;
  };
  std::vector<SS> ss;
  if (start.has_swing) {
    const Foot st = other(start.swing.foot);
    ss.push_back({0.0, start.swing.t_touchdown, st, plan.rectangleCentre(st, start.left), 0,
                  st == Foot::Left ? start.left : start.right, {}});
    ss.back().z = plan.rectangleCentre(st, ss.back().stance_pose);
    if (start.W_zmp_swing.allFinite()) ss.back().z = start.W_zmp_swing;  // step adjustment: the ZMP held
  }
  const double r = p.double_support_ratio;
  double td_prev = t_ds, tu_prev = 0.0;
  for (size_t k = 0; k < fs.size(); ++k) {
    const double T = fs[k].t_touchdown - tu_prev;
    const double lift = k == 0 ? t_ds + (start.has_swing ? std::max(r * T, start.first_ds_duration) : start.first_ds_duration)
                               : td_prev + r * T;
    const double td = lift + (1.0 - r) * T;
    Footstep step = fs[k];
    step.pose.yaw = unwrapNear(step.pose.yaw, feet[static_cast<int>(step.foot)].yaw);
    step.t_liftoff = lift;
    step.t_touchdown = td;
    const int f = static_cast<int>(step.foot);
    const Foot st = other(step.foot);
    ss.push_back({lift, td, st, plan.rectangleCentre(st, feet[static_cast<int>(st)]),
                  static_cast<int>(plan.steps_.size()), feet[static_cast<int>(st)], feet[f]});
    plan.swings_[f].push_back({lift, td, feet[f], step.pose});
    feet[f] = step.pose;
    plan.steps_.push_back(step);
    td_prev = td;
    tu_prev = fs[k].t_touchdown;
  }
  const double t_last = ss.empty() ? 0.0 : ss.back().t1;
  const double final_ds = std::isfinite(start.final_ds_duration) ? start.final_ds_duration
                                                                  : p.final_double_support_duration;
  plan.t_end_ = t_last + final_ds;
  const Vec2 mid_final = 0.5 * (plan.rectangleCentre(Foot::Left, feet[0]) + plan.rectangleCentre(Foot::Right, feet[1]));

  // Backward recursion eq. (5) on the virtual steps (domain end s_j = middle of the next double support).
  const int M = static_cast<int>(ss.size());
  std::vector<Vec2> eos(M);
  std::vector<double> send(M);
  for (int j = 0; j < M; ++j)
    send[j] = j + 1 < M ? 0.5 * (ss[j].t1 + ss[j + 1].t0) : ss[j].t1 + 0.5 * final_ds;
  for (int j = M - 1; j >= 0; --j) {
    if (j == M - 1) {
      eos[j] = mid_final;
    } else {
      eos[j] = ss[j + 1].z + std::exp(-om * (send[j + 1] - send[j])) * (eos[j + 1] - ss[j + 1].z);
    }
  }

  // Segments.
  FootPose cur[2] = {start.left, start.right};
  auto dsPolygon = [&](SupportPolygon& poly) {
    std::array<Vec2, 8> pts;
    std::array<Vec2, 4> q;
    for (int f = 0; f < 2; ++f) {
      rectangle(plan.rectangleCentre(static_cast<Foot>(f), cur[f]), cur[f].yaw, g.length, g.width, q);
      for (int i = 0; i < 4; ++i) pts[4 * f + i] = q[i];
    }
    hull(pts, 8, poly);
  };
  Vec2 xi = start.W_xi, xid = start.W_xi_dot, com = start.W_p_com.head<2>();
  double t = 0.0;
  auto finishSeg = [&](Segment& s) {
    Vec2 xp0;
    plan.evalComXp(s, s.t0, xp0);
    s.h = com - xp0;
    plan.segs_.push_back(s);
    if (std::isfinite(s.t1)) {
      Vec2 xp1;
      plan.evalComXp(s, s.t1, xp1);
      com = xp1 + s.h * std::exp(-om * (s.t1 - s.t0));
      plan.evalDcm(s, s.t1, xi, xid);
      t = s.t1;
    }
  };
  auto addCubic = [&](double t1, const Vec2& p1, const Vec2& v1, int step) {
    Segment s;
    s.t0 = t;
    s.t1 = t1;
    s.kind = 1;
    const double T = t1 - t;
    s.a.col(0) = xi;
    s.a.col(1) = xid;
    s.a.col(2) = (3.0 * (p1 - xi) - (2.0 * xid + v1) * T) / (T * T);
    s.a.col(3) = (2.0 * (xi - p1) + (xid + v1) * T) / (T * T * T);
    s.phase = Phase::DoubleSupport;
    s.step = step;
    dsPolygon(s.support);
    finishSeg(s);
    // Land exactly on the target (removes rounding of the cubic evaluation).
    xi = p1;
    xid = v1;
  };
  for (int j = 0; j < M; ++j) {
    Segment s;
    s.kind = 0;
    s.z = ss[j].z;
    s.t0 = ss[j].t0;
    s.t1 = ss[j].t1;
    if (start.has_swing && j == 0) {
      s.c = xi - s.z;  // forward from the current state (the current plan is exponential here too)
    } else if (j == 0 && start.W_zmp_ds.allFinite()) {
      // Standing recovery: the double support with the ZMP held at W_zmp_ds (the cubic through the exponential's
      // end state), then the swing forward from there with the ZMP at W_zmp_swing.
      if (start.W_zmp_swing.allFinite()) s.z = start.W_zmp_swing;
      if (ss[0].t0 > t + 1e-12) {
        const Vec2 p1 = start.W_zmp_ds + (xi - start.W_zmp_ds) * std::exp(om * (ss[0].t0 - t));
        addCubic(ss[0].t0, p1, om * (p1 - start.W_zmp_ds), ss[0].step);
      }
      s.c = xi - s.z;
    } else {
      s.c = (eos[j] - s.z) * std::exp(om * (ss[j].t0 - send[j]));
      if (ss[j].t0 > t + 1e-12) addCubic(ss[j].t0, s.z + s.c, om * s.c, ss[j].step);
    }
    s.phase = ss[j].stance == Foot::Left ? Phase::LeftStance : Phase::RightStance;
    s.step = ss[j].step;
    std::array<Vec2, 4> q;
    rectangle(plan.rectangleCentre(ss[j].stance, ss[j].stance_pose), ss[j].stance_pose.yaw, g.length, g.width, q);
    s.support.n = 4;
    for (int i = 0; i < 4; ++i) s.support.W_v[i] = q[i];
    finishSeg(s);
    // Standing recovery with the ZMP held: at the touchdown the ZMP moves under the DCM (the step is placed under
    // it), so the double support after it starts with the DCM at rest instead of carrying the swing's run-away
    // speed into a cubic that overshoots past the new foot (measured: 13 N s forward, mpc+position, the plan's DCM
    // 9 cm past its touchdown value, 0.317 m, and the robot followed it over the new foot's toes).
    if (j == 0 && !start.has_swing && start.W_zmp_ds.allFinite()) xid.setZero();
    const int sw = static_cast<int>(other(ss[j].stance));
    cur[sw] = plan.steps_[s.step].pose;
  }
  addCubic(plan.t_end_, mid_final, Vec2::Zero(), static_cast<int>(plan.steps_.size()));
  Segment rest;
  rest.kind = 2;
  rest.t0 = plan.t_end_;
  rest.t1 = std::numeric_limits<double>::infinity();
  rest.z = mid_final;
  rest.c.setZero();
  rest.phase = Phase::DoubleSupport;
  rest.step = static_cast<int>(plan.steps_.size());
  dsPolygon(rest.support);
  finishSeg(rest);
  // The CoM converges to the resting DCM as exp(-omega t): extend the plan until it is within 1e-6 m, so that
  // the CoM reference (clamped at duration()) is at rest too.
  const double lag = plan.segs_.back().h.norm();
  if (lag > 1e-6) plan.t_end_ += std::log(lag / 1e-6) / om;
  DCMWALK_CHECK(std::isfinite(plan.t_end_) && plan.t_end_ >= 0.0, "plan duration " << plan.t_end_);
  return plan;
}

int WalkingPlan::segmentAt(double t) const {
  auto it = std::upper_bound(segs_.begin(), segs_.end(), t, [](double v, const Segment& s) { return v < s.t0; });
  const int i = static_cast<int>(it - segs_.begin()) - 1;
  return std::max(i, 0);
}

void WalkingPlan::evalDcm(const Segment& s, double t, Eigen::Vector2d& xi, Eigen::Vector2d& xid) const {
  const double tau = t - s.t0;
  if (s.kind == 0) {
    const double e = std::exp(omega_ * tau);
    xi = s.z + s.c * e;
    xid = omega_ * s.c * e;
  } else if (s.kind == 1) {
    xi = s.a.col(0) + tau * (s.a.col(1) + tau * (s.a.col(2) + tau * s.a.col(3)));
    xid = s.a.col(1) + tau * (2.0 * s.a.col(2) + 3.0 * tau * s.a.col(3));
  } else {
    xi = s.z;
    xid.setZero();
  }
}

void WalkingPlan::evalComXp(const Segment& s, double t, Eigen::Vector2d& xp) const {
  const double tau = t - s.t0, w = omega_;
  if (s.kind == 0) {
    xp = s.z + 0.5 * s.c * std::exp(w * tau);
  } else if (s.kind == 1) {
    const Vec2 x = s.a.col(0) + tau * (s.a.col(1) + tau * (s.a.col(2) + tau * s.a.col(3)));
    const Vec2 d1 = s.a.col(1) + tau * (2.0 * s.a.col(2) + 3.0 * tau * s.a.col(3));
    const Vec2 d2 = 2.0 * s.a.col(2) + 6.0 * tau * s.a.col(3);
    const Vec2 d3 = 6.0 * s.a.col(3);
    xp = x - d1 / w + d2 / (w * w) - d3 / (w * w * w);
  } else {
    xp = s.z;
  }
}

void WalkingPlan::dcmAt(double t, Eigen::Vector2d& W_xi, Eigen::Vector2d& W_xi_dot) const {
  t = std::clamp(t, 0.0, t_end_);
  evalDcm(segs_[segmentAt(t)], t, W_xi, W_xi_dot);
}

void WalkingPlan::supportAt(double t, SupportPolygon& polygon) const {
  t = std::clamp(t, 0.0, t_end_);
  polygon = segs_[segmentAt(t)].support;
}

// A swing retargeted in flight: x, y and yaw go from the planned state at ts (p0, v0, yaw0, yaw_rate0) to the new
// target with zero velocity at th = max(the planned end of the horizontal motion, ts + swing_horizontal_ratio of
// the remaining swing); z from (p0.z, v0.z) through the apex if it is still ahead (at swing_apex_ratio of the
// new swing duration), else straight to the touchdown. Position and velocity are continuous at ts.
void WalkingPlan::evalRetargeted(const Swing& s, double t, FootSample& out) const {
  const double T = s.t1 - s.t0, hr = params_.swing_horizontal_ratio;
  const double th = std::min(s.t1, std::max(s.t0 + hr * T, s.ts + hr * (s.t1 - s.ts)));
  double yaw = s.to.yaw, yaw_rate = 0.0;
  for (int i = 0; i < 2; ++i) {
    out.W_p[i] = s.to.W_p[i];
    out.W_v[i] = 0.0;
    if (t < th) hermite(s.p0[i], s.v0[i], s.to.W_p[i], 0.0, th - s.ts, t - s.ts, out.W_p[i], out.W_v[i]);
  }
  if (t < th) hermite(s.yaw0, s.yaw_rate0, s.to.yaw, 0.0, th - s.ts, t - s.ts, yaw, yaw_rate);
  const double ta = s.t0 + params_.swing_apex_ratio * T;
  const double za = std::max(s.from.W_p.z(), s.to.W_p.z()) + params_.swing_height;
  double z, vz;
  if (s.ts < ta && t < ta) hermite(s.p0.z(), s.v0.z(), za, 0.0, ta - s.ts, t - s.ts, z, vz);
  else if (s.ts < ta) hermite(za, 0.0, s.to.W_p.z(), -params_.landing_velocity, s.t1 - ta, t - ta, z, vz);
  else hermite(s.p0.z(), s.v0.z(), s.to.W_p.z(), -params_.landing_velocity, s.t1 - s.ts, t - s.ts, z, vz);
  out.W_p.z() = z;
  out.W_v.z() = vz;
  out.W_R = rotZ(yaw);
  out.yaw = yaw;
  out.W_omega = Eigen::Vector3d(0.0, 0.0, yaw_rate);
  out.in_contact = false;
}

void WalkingPlan::evalFoot(int f, double t, FootSample& out) const {
  const std::vector<Swing>& sw = swings_[f];
  auto it = std::upper_bound(sw.begin(), sw.end(), t, [](double v, const Swing& s) { return v < s.t0; });
  const FootPose* pose = &initial_[f];
  if (it != sw.begin()) {
    const Swing& s = *(it - 1);
    if (t < s.t1 && s.retarget) {
      evalRetargeted(s, t, out);
      return;
    }
    if (t < s.t1) {
      const double T = s.t1 - s.t0, tau = t - s.t0;
      // x, y and yaw move during the first swing_horizontal_ratio of the swing, so that the foot comes down
      // vertically (a foot that touches the ground early does not scuff it).
      const double Th = params_.swing_horizontal_ratio * T, u = std::min(1.0, tau / Th);
      double hs, hd;  // h(u) and dh/dt of planner.swing_profile
      if (quintic_swing_) {
        hs = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
        hd = tau < Th ? 30.0 * u * u * (1.0 - u) * (1.0 - u) / Th : 0.0;
      } else {
        hs = u * u * (3.0 - 2.0 * u);
        hd = tau < Th ? 6.0 * u * (1.0 - u) / Th : 0.0;
      }
      const Eigen::Vector3d d = s.to.W_p - s.from.W_p;
      const double dyaw = wrapAngle(s.to.yaw - s.from.yaw);
      const double yaw = s.from.yaw + dyaw * hs;
      out.W_p.head<2>() = s.from.W_p.head<2>() + d.head<2>() * hs;
      out.W_v.head<2>() = d.head<2>() * hd;
      const double ta = params_.swing_apex_ratio * T;
      const double za = std::max(s.from.W_p.z(), s.to.W_p.z()) + params_.swing_height;
      double z, vz;
      if (tau < ta) {
        hermite(s.from.W_p.z(), 0.0, za, 0.0, ta, tau, z, vz);
      } else {
        hermite(za, 0.0, s.to.W_p.z(), -params_.landing_velocity, T - ta, tau - ta, z, vz);
      }
      out.W_p.z() = z;
      out.W_v.z() = vz;
      double pitch, pitch_rate;  // toe down while the foot rises (swingPitch above)
      swingPitch(params_.swing_pitch_ratio, geom_.offset_x + 0.5 * geom_.length, z - s.from.W_p.z(), vz,
                 za - s.from.W_p.z(), tau, ta, T, pitch, pitch_rate);
      out.W_R = rotZ(yaw) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
      out.yaw = yaw;
      out.W_omega = Eigen::Vector3d(0.0, 0.0, dyaw * hd) + rotZ(yaw) * Eigen::Vector3d(0.0, pitch_rate, 0.0);
      out.in_contact = false;
      return;
    }
    pose = &s.to;
  }
  out.W_p = pose->W_p;
  out.W_R = rotZ(pose->yaw);
  out.yaw = pose->yaw;
  out.W_v.setZero();
  out.W_omega.setZero();
  out.in_contact = true;
}

void WalkingPlan::sample(double t, PlanSample& out) const {
  t = std::clamp(t, 0.0, t_end_);
  const Segment& s = segs_[segmentAt(t)];
  out.t = t;
  evalDcm(s, t, out.W_xi, out.W_xi_dot);
  out.W_zmp = out.W_xi - out.W_xi_dot / omega_;
  Vec2 xp;
  evalComXp(s, t, xp);
  const Vec2 com = xp + s.h * std::exp(-omega_ * (t - s.t0));
  out.W_p_com << com, z_com_;
  out.W_v_com << -omega_ * (com - out.W_xi), 0.0;
  evalFoot(0, t, out.feet[0]);
  evalFoot(1, t, out.feet[1]);
  out.heading = midYaw(out.feet[0].yaw, out.feet[1].yaw);
  out.heading_rate = 0.5 * (out.feet[0].W_omega.z() + out.feet[1].W_omega.z());
  out.support = s.support;
  out.phase = s.phase;
  out.step_index = s.step;
}

WalkingPlan planWalk(const PlannerParams& p, const FootGeometry& g, const FootPose& W_left, const FootPose& W_right,
                     const WalkCommand& c) {
  checkFootGeometry(g);
  requireFinite(W_left.W_p, "left.W_p");
  requireFinite(W_right.W_p, "right.W_p");
  PlanStart st;
  st.left = W_left;
  st.right = W_right;
  const Vec2 mid = 0.5 * (soleCentre(g, Foot::Left, W_left) + soleCentre(g, Foot::Right, W_right));
  st.W_xi = mid;
  st.W_xi_dot.setZero();
  st.W_p_com << mid, 0.5 * (W_left.W_p.z() + W_right.W_p.z()) + p.com_height;
  st.first_ds_duration = p.initial_double_support_duration;
  st.from_rest = true;
  return WalkingPlan::build(p, g, st, c);
}

WalkingPlan replan(const WalkingPlan& cur, double t, const WalkCommand& c) {
  t = std::clamp(t, 0.0, cur.t_end_);
  PlanSample smp;
  cur.sample(t, smp);
  const WalkingPlan::Segment& seg = cur.segs_[cur.segmentAt(t)];
  const PlannerParams& p = cur.params_;
  PlanStart st;
  st.W_xi = smp.W_xi;
  st.W_xi_dot = smp.W_xi_dot;
  st.W_p_com = smp.W_p_com;
  FootPose feet[2];
  for (int f = 0; f < 2; ++f) {
    feet[f].W_p = smp.feet[f].W_p;
    feet[f].yaw = smp.feet[f].yaw;  // unwrapped, continuous with the current plan
  }
  const int n = static_cast<int>(cur.steps_.size());
  if (seg.phase != Phase::DoubleSupport) {
    Footstep sw = cur.steps_[seg.step];
    const int f = static_cast<int>(sw.foot);
    for (const auto& s : cur.swings_[f])
      if (s.t0 <= t && t < s.t1) {
        feet[f] = s.from;
        if (s.retarget) {  // a swing adjusted in flight goes on from where its reference is
          st.retarget = true;
          st.swing_W_p = smp.feet[f].W_p;
          st.swing_W_v = smp.feet[f].W_v;
          st.swing_yaw = smp.feet[f].yaw;
          st.swing_yaw_rate = smp.feet[f].W_omega.z();
        }
      }
    if (seg.kind == 0) st.W_zmp_swing = seg.z;  // the ZMP of this single support (adjusted or not)
    sw.t_liftoff -= t;
    sw.t_touchdown -= t;
    st.has_swing = sw.t_touchdown > 0.0;
    st.swing = sw;
    if (!st.has_swing) feet[f] = sw.pose;
    // The current plan is stopping (this swing brings the feet side by side): restart from a full initial
    // double support after it lands.
    st.first_ds_duration = seg.step >= n - 2 ? p.initial_double_support_duration : 0.0;
  } else {
    const double remaining = std::isfinite(seg.t1) ? seg.t1 - t : 0.0;  // the rest segment has no end
    const bool stopping = seg.step >= n;
    if (!stopping) st.next_swing = static_cast<int>(cur.steps_[seg.step].foot);  // keep the alternation / the DCM shift already under way
    st.first_ds_duration = stopping ? std::max(remaining, p.initial_double_support_duration)
                                    : std::max(remaining, p.double_support_ratio * p.step_duration_min);
  }
  st.left = feet[0];
  st.right = feet[1];
  return WalkingPlan::build(p, cur.geom_, st, c);
}

namespace {
FootPose poseOfSample(const FootSample& f) {
  FootPose p;
  p.W_p = f.W_p;
  p.yaw = f.yaw;
  return p;
}
}  // namespace

WalkingPlan adjustStep(const WalkingPlan& cur, double t, const StepAdjustment& a) {
  t = std::clamp(t, 0.0, cur.t_end_);
  requireFinite(a.W_xi, "step_adjustment.W_xi");
  requireFinite(a.W_zmp, "step_adjustment.W_zmp");
  requireFinite(a.W_u, "step_adjustment.W_u");
  if (!(a.time_to_touchdown > 0.0) || !std::isfinite(a.time_to_touchdown))
    throw PlanError(expectedGot("step_adjustment.time_to_touchdown", "> 0 s", a.time_to_touchdown));
  PlanSample smp;
  cur.sample(t, smp);
  const WalkingPlan::Segment& seg = cur.segs_[cur.segmentAt(t)];
  if (seg.phase == Phase::DoubleSupport)
    throw PlanError(expectedGot("step_adjustment", "a time in single support", "t = " + std::to_string(t) + " s"));
  const int k = seg.step, n = static_cast<int>(cur.steps_.size());
  Footstep sw = cur.steps_[k];
  const int f = static_cast<int>(sw.foot);
  FootPose feet[2] = {poseOfSample(smp.feet[0]), poseOfSample(smp.feet[1])};
  for (const auto& s : cur.swings_[f])
    if (s.t0 <= t && t < s.t1) feet[f] = s.from;
  const Vec2 d = a.W_u - sw.pose.W_p.head<2>();
  PlanStart st;
  st.left = feet[0];
  st.right = feet[1];
  st.W_xi = a.W_xi;
  st.W_xi_dot = cur.omega_ * (a.W_xi - a.W_zmp);
  st.W_p_com = smp.W_p_com;
  st.W_zmp_swing = a.W_zmp;
  st.has_swing = true;
  sw.pose.W_p.head<2>() = a.W_u;
  sw.t_liftoff -= t;
  sw.t_touchdown = a.time_to_touchdown;
  st.swing = sw;
  st.retarget = true;
  st.swing_W_p = smp.feet[f].W_p;
  st.swing_W_v = smp.feet[f].W_v;
  st.swing_yaw = smp.feet[f].yaw;
  st.swing_yaw_rate = smp.feet[f].W_omega.z();
  // The later footsteps, moved by d, with their step durations and the double support after the touchdown.
  std::vector<Footstep> later;
  double td_prev = cur.steps_[k].t_touchdown, cum = 0.0;
  st.first_ds_duration = k + 1 < n ? cur.steps_[k + 1].t_liftoff - td_prev : 0.0;
  for (int j = k + 1; j < n; ++j) {
    Footstep s = cur.steps_[j];
    s.pose.W_p.head<2>() += d;
    cum += s.t_touchdown - td_prev;
    td_prev = s.t_touchdown;
    s.t_touchdown = cum;
    s.t_liftoff = std::numeric_limits<double>::quiet_NaN();
    later.push_back(s);
  }
  return WalkingPlan::buildFromSteps(cur.params_, cur.geom_, st, later);
}

WalkingPlan recoverySteps(const WalkingPlan& cur, double t, const RecoveryStep& r) {
  t = std::clamp(t, 0.0, cur.t_end_);
  requireFinite(r.W_xi, "step_adjustment.W_xi");
  requireFinite(r.W_zmp, "step_adjustment.W_zmp");
  requireFinite(r.W_u, "step_adjustment.W_u");
  PlanSample smp;
  cur.sample(t, smp);
  if (smp.phase != Phase::DoubleSupport)
    throw PlanError(expectedGot("step_adjustment", "a recovery step from double support", "t = " + std::to_string(t) + " s"));
  const int f = static_cast<int>(r.swing), o = 1 - f;
  const FootPose feet[2] = {poseOfSample(smp.feet[0]), poseOfSample(smp.feet[1])};
  PlanStart st;
  st.left = feet[0];
  st.right = feet[1];
  st.W_xi = r.W_xi;
  st.W_xi_dot = cur.omega_ * (r.W_xi - r.W_zmp);
  st.W_p_com = smp.W_p_com;
  if (r.W_com.allFinite()) st.W_p_com.head<2>() = r.W_com;
  if (r.W_zmp_ds.allFinite() && r.W_zmp_swing.allFinite()) {
    st.W_zmp_ds = r.W_zmp_ds;
    st.W_zmp_swing = r.W_zmp_swing;
    st.W_xi_dot = cur.omega_ * (r.W_xi - r.W_zmp_ds);
  }
  st.next_swing = f;
  st.first_ds_duration = r.double_support;
  st.final_ds_duration = r.final_double_support;
  const double T = r.swing_duration / (1.0 - cur.params_.double_support_ratio);  // swing = (1 - ratio) T
  std::vector<Footstep> steps(2);
  steps[0].foot = r.swing;
  steps[0].pose = feet[f];
  steps[0].pose.W_p.head<2>() = r.W_u;
  steps[0].t_touchdown = T;
  steps[1].foot = other(r.swing);
  steps[1].pose = feet[o];
  steps[1].pose.W_p.head<2>() += r.W_u - feet[f].W_p.head<2>();
  steps[1].t_touchdown = 2.0 * T;
  if (r.steps == 1) steps.resize(1);
  return WalkingPlan::buildFromSteps(cur.params_, cur.geom_, st, steps);
}

}  // namespace dcmwalk::planner
