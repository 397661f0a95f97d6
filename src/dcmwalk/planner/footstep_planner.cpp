#include "dcmwalk/planner/footstep_planner.hpp"

#include <limits>
#include <sstream>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/planner/speed_ramp.hpp"

namespace dcmwalk::planner {

namespace {

using RefSegment = SpeedLevel;  // speed_ramp.hpp

struct RefState {
  double x, y, th, v, w;
};

std::string str(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

void requireFiniteField(double x, const char* field, const char* unit) {
  if (!std::isfinite(x)) throw ConfigError(expectedGot(std::string("command.") + field, std::string("a finite value ") + unit, x));
}

std::vector<RefSegment> referenceSegments(const PlannerParams& p, double x0, double y0, double th0,
                                          const WalkCommand& c, bool from_rest) {
  std::vector<RefSegment> segs;
  if (c.mode == WalkCommand::Mode::Velocity) {
    if (c.duration > 0.0) speedRampSegments(p.speed_ramp_time, c.v, c.yaw_rate, c.duration, from_rest, segs);
    return segs;
  }
  const double dx = c.goal_x - x0, dy = c.goal_y - y0, dist = std::hypot(dx, dy);
  auto turn = [&](double a) {
    if (std::abs(a) > 1e-9) segs.push_back({0.0, a > 0 ? p.nominal_yaw_rate : -p.nominal_yaw_rate, std::abs(a) / p.nominal_yaw_rate});
  };
  if (dist > 1e-3) {
    const double h = std::atan2(dy, dx);
    turn(wrapAngle(h - th0));
    segs.push_back({p.nominal_speed, 0.0, dist / p.nominal_speed});
    turn(wrapAngle(c.goal_yaw - h));
  } else {
    turn(wrapAngle(c.goal_yaw - th0));
  }
  return segs;
}

/// Exact state of the reference unicycle at time t (constant (v, w) per segment; at rest after the end).
RefState refAt(const std::vector<RefSegment>& segs, double x0, double y0, double th0, double t) {
  RefState s{x0, y0, th0, 0.0, 0.0};
  double t0 = 0.0;
  for (const RefSegment& g : segs) {
    const double tau = std::min(std::max(t - t0, 0.0), g.T);
    if (std::abs(g.w) < 1e-12) {
      s.x += g.v * tau * std::cos(s.th);
      s.y += g.v * tau * std::sin(s.th);
    } else {
      const double th1 = s.th + g.w * tau;
      s.x += g.v / g.w * (std::sin(th1) - std::sin(s.th));
      s.y -= g.v / g.w * (std::cos(th1) - std::cos(s.th));
      s.th = th1;
    }
    if (t < t0 + g.T) {
      s.v = g.v;
      s.w = g.w;
      return s;
    }
    t0 += g.T;
  }
  return s;
}

FootPose footOnPath(const UnicycleSample& u, Foot f, double width, double z) {
  const double side = f == Foot::Left ? 0.5 * width : -0.5 * width;
  FootPose fp;
  fp.W_p = Eigen::Vector3d(u.x - side * std::sin(u.theta), u.y + side * std::cos(u.theta), z);
  fp.yaw = u.theta;
  return fp;
}

bool samePose(const FootPose& a, const FootPose& b) {
  return (a.W_p.head<2>() - b.W_p.head<2>()).norm() < 1e-3 && std::abs(wrapAngle(a.yaw - b.yaw)) < 1e-3;
}

}  // namespace

void checkCommand(const PlannerParams& p, const WalkCommand& c) {
  if (c.mode == WalkCommand::Mode::Velocity) {
    requireFiniteField(c.v, "v", "m/s");
    requireFiniteField(c.yaw_rate, "yaw_rate", "rad/s");
    requireFiniteField(c.duration, "duration", "s");
    if (c.v < -p.backward_speed_max)
      throw PlanError(expectedGot("command.v", ">= -planner.backward_speed_max = " + str(-p.backward_speed_max) +
                                                   " m/s (backward walking is limited to slow speeds; " +
                                                   "planner.backward_speed_max = 0 refuses it)", c.v));
    if (c.v > p.maxSpeed())
      throw PlanError(expectedGot("command.v", "<= sqrt(step_length_max^2 - step_width_nominal^2) / step_duration_min = " +
                                                   str(p.maxSpeed()) + " m/s", c.v));
    const double wmax = p.stepYawMax() / p.step_duration_min;
    if (std::abs(c.yaw_rate) > wmax)
      throw PlanError(expectedGot("command.yaw_rate", "|yaw_rate| <= step_yaw_max_deg / step_duration_min = " + str(wmax) + " rad/s",
                                  c.yaw_rate));
    if (c.duration < 0.0 || c.duration > 3600.0)
      throw PlanError(expectedGot("command.duration", "in [0, 3600] s", c.duration));
  } else {
    requireFiniteField(c.goal_x, "goal_x", "m");
    requireFiniteField(c.goal_y, "goal_y", "m");
    requireFiniteField(c.goal_yaw, "goal_yaw", "rad");
  }
}

void integrateUnicycle(const PlannerParams& p, double x0, double y0, double th0, const WalkCommand& c,
                       std::vector<UnicycleSample>& out, bool from_rest) {
  const std::vector<RefSegment> segs = referenceSegments(p, x0, y0, th0, c, from_rest);
  double T = 0.0;
  for (const auto& g : segs) T += g.T;
  if (T > 3600.0) throw PlanError(expectedGot("command", "a walk shorter than 3600 s", str(T) + " s"));
  // Reversing, the point D ahead would be an unstable lead (heading error growing as exp(|v| t / D)): place it
  // D behind instead, which leads the motion (error decaying as exp(-|v| t / D)).
  const bool reversing = c.mode == WalkCommand::Mode::Velocity && c.v < 0.0;
  const double dt = p.unicycle_dt, D = reversing ? -p.unicycle_ref_distance : p.unicycle_ref_distance;
  const double K = p.unicycle_gain;
  const int n = static_cast<int>(std::ceil(T / dt - 1e-9));
  out.clear();
  out.reserve(n + 1);
  double x = x0, y = y0, th = th0;
  out.push_back({0.0, x, y, th});
  auto f = [&](double t, double xs, double ys, double ths, double& dx, double& dy, double& dth) {
    const RefState r = refAt(segs, x0, y0, th0, t);
    const double cr = std::cos(r.th), sr = std::sin(r.th);
    const double prx = r.x + D * cr, pry = r.y + D * sr;
    const double vrx = r.v * cr - D * r.w * sr, vry = r.v * sr + D * r.w * cr;
    const double c = std::cos(ths), s = std::sin(ths);
    const double ux = vrx + K * (prx - (xs + D * c)), uy = vry + K * (pry - (ys + D * s));
    const double v = c * ux + s * uy, w = (-s * ux + c * uy) / D;
    dx = v * c;
    dy = v * s;
    dth = w;
  };
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    double dx, dy, dth;
    f(t, x, y, th, dx, dy, dth);
    double xm = x + 0.5 * dt * dx, ym = y + 0.5 * dt * dy, thm = th + 0.5 * dt * dth;
    f(t + 0.5 * dt, xm, ym, thm, dx, dy, dth);
    x += dt * dx;
    y += dt * dy;
    th += dt * dth;
    out.push_back({(k + 1) * dt, x, y, th});
  }
  // The reference has stopped at T <= n dt: snap the final pose on it (removes the residual tracking error,
  // which is below 1e-4 m for the default gains).
  const RefState r = refAt(segs, x0, y0, th0, T + 1.0);
  out.back().x = r.x;
  out.back().y = r.y;
  out.back().theta = r.th;
}

namespace {
/// Whether every sample of the unicycle path U stays at its first position (to 1 mm) with heading th0 (to 1 mrad):
/// a command that leaves the unicycle where it is.
bool pathStays(const std::vector<UnicycleSample>& U, double th0) {
  for (const auto& u : U)
    if (!(std::hypot(u.x - U.front().x, u.y - U.front().y) < 1e-3 && std::abs(wrapAngle(u.theta - th0)) < 1e-3))
      return false;
  return true;
}
}  // namespace

std::vector<Footstep> planFootsteps(const PlannerParams& p, const FootPose& left, const FootPose& right,
                                    const WalkCommand& c, int first_swing, bool from_rest) {
  checkCommand(p, c);
  requireFinite(left.W_p, "left.W_p");
  requireFinite(right.W_p, "right.W_p");
  if (!std::isfinite(left.yaw)) throw ConfigError(expectedGot("left.yaw", "a finite value rad", left.yaw));
  if (!std::isfinite(right.yaw)) throw ConfigError(expectedGot("right.yaw", "a finite value rad", right.yaw));

  const Eigen::Vector3d mid = 0.5 * (left.W_p + right.W_p);
  const double th0 = midYaw(left.yaw, right.yaw);  // unwrapped near the feet yaws (the path continues them)
  std::vector<UnicycleSample> U;
  integrateUnicycle(p, mid.x(), mid.y(), th0, c, U, from_rest);
  int last = static_cast<int>(U.size()) - 1;
  const double dt = p.unicycle_dt, z = mid.z(), w = p.step_width_nominal;
  const int tmin = static_cast<int>(std::ceil(p.step_duration_min / dt - 1e-9));
  const int tmax = static_cast<int>(std::floor(p.step_duration_max / dt + 1e-9));
  const double yaw_max = p.stepYawMax();

  FootPose feet[2] = {left, right};
  FootPose final_pose[2] = {footOnPath(U.back(), Foot::Left, w, z), footOnPath(U.back(), Foot::Right, w, z)};
  auto at_final = [&](int f) { return samePose(feet[f], final_pose[f]); };

  // The best impact tick of foot s's step from the stance foot st after tick prev (cost: step duration and length
  // against their nominal values), -1 when none is admissible.
  // With pull_back, when every tick is admissible in width and yaw but too long, the shortest of those steps is
  // taken, pulled back along the stance sole's x axis to the length limit (its width kept). A command within
  // maxSpeed() never asks more than the limit from feet on the path, but a replan starts from the measured feet, a
  // few mm off it: at the gait limit itself (Talos, 0.35312 m/s, 10 m) the first replan of every architecture found
  // no step before this. The first-swing choice below asks for steps admissible as they are (no pull_back).
  auto bestStep = [&](Foot s, const FootPose& st, int prev, FootPose& best_pose, bool pull_back) {
    const double side = s == Foot::Left ? 1.0 : -1.0;
    const double cs = std::cos(st.yaw), ss = std::sin(st.yaw);
    double best = std::numeric_limits<double>::infinity(), shortest = best;
    int best_tick = -1, short_tick = -1;
    FootPose short_pose;
    for (int tick = prev + tmin; tick <= prev + tmax; ++tick) {
      const FootPose cand = footOnPath(U[std::min(tick, last)], s, w, z);
      const Eigen::Vector2d d = cand.W_p.head<2>() - st.W_p.head<2>();
      const double L = d.norm();
      const double lateral = side * (-ss * d.x() + cs * d.y());
      const double forward = cs * d.x() + ss * d.y();  // < 0: a backward step
      const double L_max = forward < 0.0 ? p.step_length_backward_max : p.step_length_max;
      const double dyaw = std::abs(wrapAngle(cand.yaw - st.yaw));
      if (lateral < p.step_width_min - 1e-12 || dyaw > yaw_max + 1e-12) continue;
      if (L > L_max + 1e-12) {
        if (L - L_max < shortest && lateral < L_max) {
          shortest = L - L_max;
          short_tick = tick;
          short_pose = cand;
          const double fwd = std::copysign(std::sqrt(L_max * L_max - lateral * lateral), forward) * (1.0 - 1e-12);
          short_pose.W_p.head<2>() = st.W_p.head<2>() + fwd * Eigen::Vector2d(cs, ss) +
                                     side * lateral * Eigen::Vector2d(-ss, cs);
        }
        continue;
      }
      const double et = (tick * dt - prev * dt - p.step_duration_nominal) / p.step_duration_nominal;
      const double ep = (L_max - L) / L_max;
      const double J = p.cost_weight_time * et * et + p.cost_weight_position * ep * ep;
      if (J < best) {
        best = J;
        best_tick = tick;
        best_pose = cand;
      }
    }
    if (best_tick < 0 && short_tick >= 0 && pull_back) {
      best_pose = short_pose;
      return short_tick;
    }
    return best_tick;
  };

  Foot s;
  if (first_swing == 0 || first_swing == 1) {
    s = static_cast<Foot>(first_swing);
  } else {
    const double dth = U[std::min(tmin, last)].theta - th0;
    s = dth > 1e-9 ? Foot::Left : Foot::Right;
    if (last == 0 && at_final(static_cast<int>(s)) && !at_final(static_cast<int>(other(s)))) s = other(s);
    // The other foot first when this one has no admissible first step and the other has: from feet apart along the
    // heading (a standing recovery step's stride, step_adjustment.recovery_steps = 1) the back foot's step to the
    // middle is a long backward one (0.197 m against step_length_backward_max 0.18 for iCub after a 0.23 m forward
    // stride) while the front foot's is a forward one within step_length_max.
    FootPose unused;
    const bool s_ok = bestStep(s, feet[static_cast<int>(other(s))], 0, unused, false) >= 0;
    const bool o_ok = !s_ok && bestStep(other(s), feet[static_cast<int>(s)], 0, unused, false) >= 0;
    if (o_ok) s = other(s);
    // Neither (a stride longer than either step to the middle: 0.25 m for iCub): a command that leaves the unicycle
    // where it is stands beside the front foot instead, the back foot stepping up to it (the safe stop's beside gait,
    // controller/safe_stop.hpp).
    if (!s_ok && !o_ok && pathStays(U, th0)) {
      const Eigen::Vector2d fwd(std::cos(th0), std::sin(th0));
      const int front = fwd.dot((left.W_p - right.W_p).head<2>()) >= 0.0 ? 0 : 1;
      const FootPose& pf = feet[front];
      const Eigen::Vector2d lat(-std::sin(pf.yaw), std::cos(pf.yaw));
      const Eigen::Vector2d g = pf.W_p.head<2>() + (front == 0 ? -0.5 : 0.5) * w * lat;
      integrateUnicycle(p, g.x(), g.y(), pf.yaw, c, U, from_rest);
      last = static_cast<int>(U.size()) - 1;
      for (int f = 0; f < 2; ++f) final_pose[f] = footOnPath(U.back(), static_cast<Foot>(f), w, z);
      s = static_cast<Foot>(1 - front);
    }
  }

  std::vector<Footstep> steps;
  // A command that leaves the unicycle where it is (a goal at the current pose, a zero speed) needs no step.
  if (pathStays(U, th0) && at_final(0) && at_final(1)) return steps;
  int prev = 0;
  while (!(prev >= last && at_final(0) && at_final(1))) {
    if (steps.size() > 20000) throw PlanError("command: the walk needs more than 20000 footsteps");
    FootPose best_pose;
    const int best_tick = bestStep(s, feet[static_cast<int>(other(s))], prev, best_pose, true);
    if (best_tick < 0)
      throw PlanError("command: no admissible impact time for the " + std::string(footName(s)) + " footstep after t = " +
                      str(prev * dt) + " s of the unicycle path (it needs a step longer than planner.step_length_max, " +
                      "or than planner.step_length_backward_max backward, narrower than planner.step_width_min or " +
                      "turning more than planner.step_yaw_max_deg within " +
                      "[step_duration_min, step_duration_max]); lower the speed (--speed, scenario.speed) or the yaw rate " +
                      "(--yaw-rate, scenario.yaw_rate_deg)");
    Footstep fs;
    fs.foot = s;
    fs.pose = best_pose;
    fs.t_liftoff = std::numeric_limits<double>::quiet_NaN();
    fs.t_touchdown = best_tick * dt;
    steps.push_back(fs);
    feet[static_cast<int>(s)] = best_pose;
    prev = best_tick;
    s = other(s);
  }
  return steps;
}

}  // namespace dcmwalk::planner
