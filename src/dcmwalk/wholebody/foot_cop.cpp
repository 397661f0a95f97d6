#include "dcmwalk/wholebody/foot_cop.hpp"

#include "dcmwalk/common/low_pass.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::wholebody {

namespace {

/// World point (z = 0) -> sole coordinates (x, y) of the sole pose P.
Eigen::Vector2d toSole(const model::Pose& P, const Eigen::Vector2d& W_r) {
  const Eigen::Vector3d d(W_r.x() - P.p.x(), W_r.y() - P.p.y(), -P.p.z());
  return (P.R.transpose() * d).head<2>();
}

Eigen::Vector2d toWorld(const model::Pose& P, const Eigen::Vector2d& S_r) {
  return (P.p + P.R * Eigen::Vector3d(S_r.x(), S_r.y(), 0.0)).head<2>();
}

}  // namespace

void distributeZmp(const Eigen::Vector2d& W_zmp_des, const model::Pose W_H[2], const SoleBox box[2],
                   const bool active[2], const double f_z[2], Eigen::Vector2d cop_des[2]) {
  for (int i = 0; i < 2; ++i) cop_des[i] = box[i].centre();
  if (active[0] && active[1]) {
    const Eigen::Vector2d a0 = toWorld(W_H[0], box[0].centre()), a1 = toWorld(W_H[1], box[1].centre());
    const Eigen::Vector2d delta = W_zmp_des - (f_z[0] * a0 + f_z[1] * a1) / (f_z[0] + f_z[1]);
    cop_des[0] = box[0].clamp(toSole(W_H[0], a0 + delta));
    cop_des[1] = box[1].clamp(toSole(W_H[1], a1 + delta));
  } else {
    for (int i = 0; i < 2; ++i)
      if (active[i]) cop_des[i] = box[i].clamp(toSole(W_H[i], W_zmp_des));
  }
}

namespace {

/// Largest root modulus of z^d - a z^(d-1) + L (companion matrix).
double loopSpectralRadius(int d, double a, double L) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0;
  C(d - 1, d - 1) = a;  // -c_{d-1}, c_{d-1} = -a
  C(0, d - 1) -= L;     // -c_0, c_0 = L (d = 1: the single entry a - L)
  const Eigen::EigenSolver<Eigen::MatrixXd> es(C, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

double footCopLoopGainMargin(double admittance, double dt, double plant_stiffness, int delay_ticks, double leak_time) {
  const double L = admittance * dt * plant_stiffness, a = 1.0 - dt / leak_time;
  const int d = std::max(1, delay_ticks);
  if (!(L > 0)) return 100.0;
  auto stable = [&](double m) { return loopSpectralRadius(d, a, m * L) < 1.0; };
  if (stable(100.0)) return 100.0;
  if (!stable(0.0)) return 0.0;
  double lo = 0.0, hi = 100.0;
  while (hi - lo > 1e-6 * hi) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

void FootCop::initialize(const FootCopParams& p, const planner::FootGeometry& g, double dt) {
  validateParams(p, "foot_cop");
  if (!(dt > 0) || !std::isfinite(dt)) throw ConfigError(expectedGot("foot_cop: dt", "a control period > 0 s", dt));
  if (p.enabled) {
    const double m = footCopLoopGainMargin(p.admittance, dt, p.plant_stiffness, p.plant_delay_ticks, p.leak_time);
    if (m < 1.0) {
      std::ostringstream w;
      w.precision(3);
      w << "at most " << m * p.admittance << " rad/(N m s): with plant_stiffness = " << p.plant_stiffness
        << " N m/rad, plant_delay_ticks = " << p.plant_delay_ticks << ", leak_time = " << p.leak_time
        << " s and dt = " << dt << " s the foot CoP loop is unstable above it (gain margin " << m
        << " < 1; see foot_cop.hpp)";
      throw ConfigError(expectedGot("foot_cop.admittance", w.str(), p.admittance));
    }
  }
  if (p.force_difference) {
    const double m = footCopLoopGainMargin(p.force_difference_gain, dt, p.force_difference_plant_stiffness,
                                           p.force_difference_plant_delay_ticks, p.force_difference_leak_time);
    if (m < 1.0) {
      std::ostringstream w;
      w.precision(3);
      w << "at most " << m * p.force_difference_gain << " m/(N s): with force_difference_plant_stiffness = "
        << p.force_difference_plant_stiffness << " N/m, force_difference_plant_delay_ticks = "
        << p.force_difference_plant_delay_ticks
        << ", force_difference_leak_time = " << p.force_difference_leak_time << " s and dt = " << dt
        << " s the force-difference loop is unstable above it (gain margin " << m << " < 1; see foot_cop.hpp)";
      throw ConfigError(expectedGot("foot_cop.force_difference_gain", w.str(), p.force_difference_gain));
    }
  }
  p_ = p;
  dt_ = dt;
  ffd_decay_ = std::exp(-dt / p.swing_leak_time);
  box_[0] = soleBox(g, planner::Foot::Left, p.margin);
  box_[1] = soleBox(g, planner::Foot::Right, p.margin);
  beta_ = p.cutoff_hz > 0 ? lowPassAlpha(p.cutoff_hz, dt) : 1.0;
  max_angle_ = p.max_angle_deg * M_PI / 180.0;
  reset();
}

void FootCop::reset() { out_ = FootCopOut(); }

void FootCop::advance() {
  const model::Vector6d* w[2] = {&in_.L_wrench, &in_.R_wrench};
  const model::Pose W_H[2] = {in_.W_H_L, in_.W_H_R};
  const bool stance[2] = {in_.L_stance, in_.R_stance};
  bool active[2], loaded[2];
  double f_z[2];
  for (int i = 0; i < 2; ++i) {
    f_z[i] = (*w[i])(2);
    loaded[i] = stance[i] && f_z[i] >= p_.min_normal_force && w[i]->allFinite();
    active[i] = p_.enabled && loaded[i];
  }
  double f_share[2] = {f_z[0], f_z[1]};  // the forces the CoP distribution assumes
  forceDifference(loaded, f_z, f_share);
  Eigen::Vector2d cop_des[2];
  distributeZmp(in_.W_zmp_des, W_H, box_, active, f_share, cop_des);
  for (int i = 0; i < 2; ++i) {
    FootCopFoot& o = out_.foot[i];
    o.active = active[i];
    const Eigen::Vector2d theta0 = o.theta;
    if (active[i]) {
      const double tx = (*w[i])(3), ty = (*w[i])(4);
      o.cop_meas << -ty / f_z[i], tx / f_z[i];
      o.cop_des = cop_des[i];
      const Eigen::Vector2d e(tx - o.cop_des.y() * f_z[i], ty + o.cop_des.x() * f_z[i]);
      o.err_f += beta_ * (e - o.err_f);
      const Eigen::Vector2d rate = p_.admittance * o.err_f - theta0 / p_.leak_time;
      o.theta = (theta0 + dt_ * rate).cwiseMax(-max_angle_).cwiseMin(max_angle_);
    } else {  // no weight on the foot: exact exponential return to flat (no overshoot for any dt)
      o.err_f.setZero();
      o.theta = theta0 * std::exp(-dt_ / p_.swing_leak_time);
    }
    if (!o.theta.allFinite()) o.theta.setZero();
    o.theta_dot = (o.theta - theta0) / dt_;
  }
}

void FootCop::forceDifference(const bool loaded[2], const double f_z[2], double f_share[2]) {
  const double dz0 = out_.dz;
  out_.force_difference_active = p_.force_difference && loaded[0] && loaded[1] && in_.W_zmp_des.allFinite();
  out_.df_meas = f_z[0] - f_z[1];
  if (out_.force_difference_active) {
    const Eigen::Vector2d a0 = toWorld(in_.W_H_L, box_[0].centre()), a1 = toWorld(in_.W_H_R, box_[1].centre());
    const Eigen::Vector2d d = a0 - a1;
    const double dd = d.squaredNorm(), s = p_.force_difference_min_share;
    const double alpha = dd > 1e-9 ? std::clamp(d.dot(in_.W_zmp_des - a1) / dd, s, 1.0 - s) : 0.5;
    const double F = f_z[0] + f_z[1];
    f_share[0] = alpha * F;
    f_share[1] = (1.0 - alpha) * F;
    out_.df_des = f_share[0] - f_share[1];
    const double rate = p_.force_difference_gain * (out_.df_meas - out_.df_des) - dz0 / p_.force_difference_leak_time;
    out_.dz = std::clamp(dz0 + dt_ * rate, -p_.force_difference_max, p_.force_difference_max);
  } else {  // not both feet loaded: exact exponential return to zero
    out_.df_des = 0.0;
    out_.dz = dz0 * ffd_decay_;
  }
  if (!std::isfinite(out_.dz)) out_.dz = 0.0;
  out_.dz_dot = (out_.dz - dz0) / dt_;
}

void FootCop::applyHeight(int i, Eigen::Vector3d& W_p_ref, Eigen::Vector3d& W_v_ref, bool move_reference) const {
  const double s = i == 0 ? 0.5 : -0.5;
  W_v_ref.z() += s * out_.dz_dot;
  if (move_reference) W_p_ref.z() += s * out_.dz;
}

void FootCop::apply(int i, Eigen::Matrix3d& W_R_ref, Eigen::Vector3d& W_omega_ref, bool turn_reference) const {
  const FootCopFoot& o = out_.foot[i];
  const Eigen::Vector3d th(o.theta.x(), o.theta.y(), 0.0);
  const double a = th.norm();
  W_omega_ref += W_R_ref * Eigen::Vector3d(o.theta_dot.x(), o.theta_dot.y(), 0.0);
  if (turn_reference && a > 0) W_R_ref = W_R_ref * Eigen::AngleAxisd(a, th / a).toRotationMatrix();
}

}  // namespace dcmwalk::wholebody
