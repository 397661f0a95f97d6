#include "dcmwalk/estimation/sensor_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::estimation {

namespace {
constexpr double kGravity = 9.81;  // [m/s^2] the weight the estimator passes is m * 9.81
}  // namespace

const char* ftFaultName(FtFault f) {
  switch (f) {
    case FtFault::frozen: return "frozen";
    case FtFault::loaded_in_swing: return "loaded in swing";
    case FtFault::unloaded_in_stance: return "unloaded in stance";
    default: return "none";
  }
}

void SensorMonitor::initialize(const SensorMonitorParams& p, double min_normal_force, double weight, int n_joints) {
  validateParams(p, "estimation.sensor_monitor");
  p_ = p;
  min_force_ = min_normal_force;
  weight_ = weight;
  s_prev_ = Eigen::VectorXd::Zero(n_joints);
  reset();
}

void SensorMonitor::reset() {
  st_[0] = st_[1] = Foot();
  has_s_ = false;
}

void SensorMonitor::advance(const model::Vector6d& L, const model::Vector6d& R, const Eigen::VectorXd& s,
                            const ContactExpectation& c, double acc_z) {
  if (!p_.enabled) return;
  const bool moved = has_s_ && (s.array() != s_prev_.array()).any();
  s_prev_ = s;
  has_s_ = true;
  // The support force the soles must carry: m a_z measured, or the weight.
  // A missing load under min_normal_force is below what a sensor resolves (a robot in free fall reads nothing).
  const double support = std::isfinite(acc_z) ? weight_ * std::max(0.0, acc_z) / kGravity : weight_;
  const double expected = p_.weight_share * support;
  bool light[2];  // both feet read less than the share of it (estimate: unknown while the other one is faulty)
  for (int f = 0; f < 2; ++f)
    light[f] = expected > min_force_ && L[2] + R[2] < expected && !(p_.reaction == "estimate" && faulty(1 - f));
  check(0, L, moved, c, light[0]);
  check(1, R, moved, c, light[1]);
}

model::Vector6d SensorMonitor::estimate(int f, const model::Vector6d& other) const {
  const model::Vector6d& w = st_[f].last_good;
  if (p_.reaction != "estimate" || faulty(1 - f)) return w;
  const double fz = std::max(0.0, weight_ - other[2]);
  if (w[2] >= min_force_) return w * (fz / w[2]);
  model::Vector6d n = model::Vector6d::Zero();
  n[2] = fz;
  return n;
}

void SensorMonitor::check(int f, const model::Vector6d& w, bool moved, const ContactExpectation& c,
                          bool light) {
  Foot& ft = st_[f];
  const double fz = w[2];
  const bool same = ft.has_prev && (w.array() == ft.prev.array()).all();
  ft.prev = w;
  ft.has_prev = true;
  // Frozen: identical loaded readings while the robot moves.
  ft.repeats = same && moved && fz >= min_force_ ? ft.repeats + 1 : 0;
  const bool frozen = p_.frozen_ticks > 0 && ft.repeats >= p_.frozen_ticks;
  // Contact consistency (plan + kinematics).
  const bool contact_tests = p_.swing_height > 0.0;
  const bool in_air = c.planned_swing[f] && c.sole_height[f] > p_.swing_height;
  const bool loaded_in_swing = contact_tests && in_air && fz >= p_.swing_force;
  const bool sole_stance = !c.planned_swing[f] && light && c.sole_height[f] < p_.swing_height;
  ft.unloaded = contact_tests && sole_stance && fz < min_force_ ? ft.unloaded + 1 : 0;
  const bool unloaded = ft.unloaded >= p_.unloaded_ticks;
  const FtFault now = frozen            ? FtFault::frozen
                      : loaded_in_swing ? FtFault::loaded_in_swing
                      : unloaded        ? FtFault::unloaded_in_stance
                                        : FtFault::none;
  if (now != FtFault::none) {
    if (ft.fault == FtFault::none) ft.fault = now;  // keeps the reason it was first caught for
    ft.good = 0;
    return;
  }
  if (ft.fault == FtFault::none) {
    // The last loaded reading that changed: the substitute while it is faulty (a sensor that sticks keeps the value
    // it had, a true reading; a dropout's zeros are not loaded).
    if (fz >= min_force_ && !same) ft.last_good = w;
    return;
  }
  // Trusted again after recover_ticks loaded readings that changed and are consistent; unloaded ticks (a foot in
  // the air, or a sensor that still reads zero) count neither way.
  if (fz < min_force_) return;
  if (ft.fault == FtFault::unloaded_in_stance) {  // it read zero; a load is back: trusted at once
    ft.fault = FtFault::none;
    return;
  }
  ft.good = !same ? ft.good + 1 : 0;
  if (ft.good >= p_.recover_ticks) {
    ft.fault = FtFault::none;
    ft.good = 0;
  }
}

}  // namespace dcmwalk::estimation
