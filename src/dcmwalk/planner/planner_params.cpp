#include "dcmwalk/planner/planner_params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dcmwalk/model/robot_config.hpp"

namespace dcmwalk::planner {

namespace {
std::string num(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}
}  // namespace

double PlannerParams::maxSpeed() const {
  const double l2 = step_length_max * step_length_max - step_width_nominal * step_width_nominal;
  return l2 > 0.0 ? std::sqrt(l2) / step_duration_min : 0.0;
}

double PlannerParams::maxBackwardStepSpeed() const {
  const double l2 = step_length_backward_max * step_length_backward_max - step_width_nominal * step_width_nominal;
  return l2 > 0.0 ? std::sqrt(l2) / step_duration_min : 0.0;
}

bool PlannerParams::turnAdmissible(double v, double w) const {
  const double T = std::ceil(step_duration_min / unicycle_dt - 1e-9) * unicycle_dt;  // the planner's first tick
  const double a = std::abs(w) * T, h = 0.5 * step_width_nominal, tol = 1e-12;
  if (a > stepYawMax() + tol) return false;
  // R sin a and R (1 - cos a), R = |v| / |w| (their limits |v| T and 0 as w -> 0).
  const double Rs = a < 1e-9 ? std::abs(v) * T : std::abs(v) * std::sin(a) / std::abs(w);
  const double Rc = a < 1e-9 ? 0.0 : std::abs(v) * (1.0 - std::cos(a)) / std::abs(w);
  const double side_out = h * (1.0 + std::cos(a)) - Rc;
  if (side_out < step_width_min - tol) return false;
  const double ahead_out = Rs + h * std::sin(a), ahead_in = Rs - h * std::sin(a);  // walking forward
  const double L = std::hypot(ahead_out, side_out);
  const double sgn = v < 0.0 ? -1.0 : 1.0;  // walking backward the feet land behind (mirror image)
  for (const double ahead : {sgn * ahead_out, sgn * ahead_in})
    if (L > (ahead < 0.0 ? step_length_backward_max : step_length_max) + tol) return false;
  return true;
}

double PlannerParams::maxYawRate(double v) const {
  double lo = 0.0, hi = stepYawMax() / step_duration_min;
  if (!turnAdmissible(v, lo)) return 0.0;
  if (turnAdmissible(v, hi)) return hi;
  while (hi - lo > 1e-6) {
    const double mid = 0.5 * (lo + hi);
    (turnAdmissible(v, mid) ? lo : hi) = mid;
  }
  return lo;
}

void PlannerParams::check() const {
  const std::string p = "planner.";
  if (com_height < com_height_min || com_height > com_height_max)
    throw ConfigError(p + "com_height: expected in [planner.com_height_min, planner.com_height_max] = [" +
                      num(com_height_min) + ", " + num(com_height_max) + "] m, the CoM heights the robot walks " +
                      "at (its robot file says why), got " + num(com_height));
  if (swing_height > swing_height_max)
    throw ConfigError(p + "swing_height: expected <= planner.swing_height_max = " + num(swing_height_max) +
                      " m, the highest swing the robot walks with (its robot file says why), got " + num(swing_height));
  if (double_support_ratio > double_support_ratio_max)
    throw ConfigError(p + "double_support_ratio: expected <= planner.double_support_ratio_max = " +
                      num(double_support_ratio_max) + ", the longest double support the robot walks with (its " +
                      "robot file says why), got " + num(double_support_ratio));
  if (step_duration_min < step_duration_shortest)
    throw ConfigError(p + "step_duration_min: expected >= planner.step_duration_shortest = " +
                      num(step_duration_shortest) + " s, the shortest step the robot walks with (its robot file " +
                      "says why), got " + num(step_duration_min));
  if (step_duration_min > step_duration_max)
    throw ConfigError(p + "step_duration_min, " + p + "step_duration_max: expected step_duration_min <= " +
                      "step_duration_max, got " + num(step_duration_min) + " > " + num(step_duration_max));
  if (step_duration_nominal < step_duration_min || step_duration_nominal > step_duration_max)
    throw ConfigError(p + "step_duration_nominal: expected in [step_duration_min, step_duration_max] = [" +
                      num(step_duration_min) + ", " + num(step_duration_max) + "] s, got " +
                      num(step_duration_nominal));
  if (step_width_min > step_width_nominal)
    throw ConfigError(p + "step_width_min, " + p + "step_width_nominal: expected step_width_min <= " +
                      "step_width_nominal, got " + num(step_width_min) + " > " + num(step_width_nominal));
  if (step_length_max <= step_width_nominal)
    throw ConfigError(p + "step_length_max, " + p + "step_width_nominal: expected step_length_max > " +
                      "step_width_nominal (the step length is the distance between the feet, at least the " +
                      "width), got a step length " + num(step_length_max) + " below the width " +
                      num(step_width_nominal));
  if (step_length_backward_max <= step_width_nominal)
    throw ConfigError(p + "step_length_backward_max, " + p + "step_width_nominal: expected step_length_backward_max > " +
                      "step_width_nominal (the step length is the distance between the feet), got " +
                      num(step_length_backward_max) + " <= " + num(step_width_nominal));
  if (backward_speed_max > maxBackwardStepSpeed())
    throw ConfigError(p + "backward_speed_max: expected <= sqrt(step_length_backward_max^2 - step_width_nominal^2) / " +
                      "step_duration_min = " + num(maxBackwardStepSpeed()) + " m/s, got " + num(backward_speed_max));
  if (unicycle_dt > 0.25 * step_duration_min)
    throw ConfigError(p + "unicycle_dt, " + p + "step_duration_min: expected unicycle_dt <= step_duration_min / 4, got " +
                      num(unicycle_dt) + " > " + num(0.25 * step_duration_min));
  if (nominal_speed > maxSpeed())
    throw ConfigError(p + "nominal_speed: expected <= sqrt(step_length_max^2 - step_width_nominal^2) / " +
                      "step_duration_min = " + num(maxSpeed()) + " m/s, got " + num(nominal_speed));
  if (nominal_yaw_rate * step_duration_min > stepYawMax())
    throw ConfigError(p + "nominal_yaw_rate: expected <= step_yaw_max_deg / step_duration_min = " +
                      num(stepYawMax() / step_duration_min) + " rad/s, got " + num(nominal_yaw_rate));
  const double swing_min = (1.0 - double_support_ratio) * step_duration_min;
  const double t_down = (1.0 - swing_apex_ratio) * swing_min;
  if (landing_velocity * t_down > 3.0 * swing_height + 1e-12)
    throw ConfigError(p + "landing_velocity, " + p + "swing_height: expected landing_velocity <= 3 swing_height / " +
                      "((1 - swing_apex_ratio) (1 - double_support_ratio) step_duration_min) = " +
                      num(3.0 * swing_height / t_down) + " m/s (monotonic descent), got " + num(landing_velocity));
}

SoleBox soleBox(const FootGeometry& g, Foot f, double margin) {
  const double oy = f == Foot::Left ? g.offset_y : -g.offset_y;
  const double hx = std::max(0.0, 0.5 * g.length - margin), hy = std::max(0.0, 0.5 * g.width - margin);
  SoleBox b;
  b.lo << g.offset_x - hx, oy - hy;
  b.hi << g.offset_x + hx, oy + hy;
  return b;
}

Eigen::Vector2d soleCentre(const FootGeometry& g, Foot f, const FootPose& pose) {
  const Eigen::Vector2d S_c = soleBox(g, f, 0.0).centre();
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return pose.W_p.head<2>() + Eigen::Vector2d(c * S_c.x() - s * S_c.y(), s * S_c.x() + c * S_c.y());
}

FootGeometry footGeometryOf(const model::RobotConfig& r) {
  FootGeometry g;
  g.length = r.foot_length;
  g.width = r.foot_width;
  g.offset_x = r.foot_offset_x;
  g.offset_y = r.foot_offset_y;
  return g;
}

void checkFootGeometry(const FootGeometry& g) {
  if (!(std::isfinite(g.length) && g.length > 0.0)) throw ConfigError(expectedGot("foot.length", "> 0 m", g.length));
  if (!(std::isfinite(g.width) && g.width > 0.0)) throw ConfigError(expectedGot("foot.width", "> 0 m", g.width));
  if (!std::isfinite(g.offset_x)) throw ConfigError(expectedGot("foot.offset_x", "a finite value m", g.offset_x));
  if (!std::isfinite(g.offset_y)) throw ConfigError(expectedGot("foot.offset_y", "a finite value m", g.offset_y));
}

}  // namespace dcmwalk::planner
