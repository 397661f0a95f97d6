#include "dcmwalk/estimation/state_estimator.hpp"

#include "dcmwalk/common/low_pass.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/planner/planner_params.hpp"

namespace dcmwalk::estimation {

using model::Pose;

bool zmpFromWrenches(const Pose& W_H_L, const model::Vector6d& L_wrench, const Pose& W_H_R,
                     const model::Vector6d& R_wrench, double min_foot_force, double min_total_force,
                     Eigen::Vector2d& W_zmp) {
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), tau = Eigen::Vector3d::Zero();
  auto add = [&](const Pose& P, const model::Vector6d& w) {
    const Eigen::Vector3d fw = P.R * w.head<3>();
    if (!(fw.z() >= min_foot_force)) return;
    f += fw;
    tau += P.R * w.tail<3>() + P.p.cross(fw);
  };
  add(W_H_L, L_wrench);
  add(W_H_R, R_wrench);
  if (!(f.z() > min_total_force)) return false;
  const Eigen::Vector2d z(-tau.y() / f.z(), tau.x() / f.z());
  if (!z.allFinite()) return false;
  W_zmp = z;
  return true;
}

void EstimatorParams::check() const {
  if (anchor_unloaded_share > 0.0 && !(anchor_reloaded_share >= anchor_unloaded_share))
    throw ConfigError(expectedGot("estimation.anchor_reloaded_share",
                                  ">= estimation.anchor_unloaded_share (" + std::to_string(anchor_unloaded_share) + ")",
                                  anchor_reloaded_share));
  if (!(anchor_load_off <= anchor_load_on))
    throw ConfigError(expectedGot("estimation.anchor_load_off",
                                  "<= estimation.anchor_load_on (" + std::to_string(anchor_load_on) + ")",
                                  anchor_load_off));
}

void FootLoad::update(double fz_L, double fz_R, double on, double off, double min_total) {
  const double f[2] = {std::max(fz_L, 0.0), std::max(fz_R, 0.0)};
  const double total = f[0] + f[1];
  for (int i = 0; i < 2; ++i) {
    if (!(total > min_total)) {
      loaded[i] = false;
      continue;
    }
    const double share = f[i] / total;
    if (share >= on) loaded[i] = true;
    else if (share < off) loaded[i] = false;
  }
}

void StateEstimator::initialize(const EstimatorParams& p, const model::RobotModel& m, double omega, double dt) {
  validateParams(p, "estimation");
  if (!(omega > 0)) throw ConfigError(expectedGot("estimation.omega", "> 0 1/s", omega));
  p_ = p;
  m_ = &m;
  data_ = std::make_unique<model::RobotData>(m);
  d_ = data_.get();
  imu_frame_ = m.frameIndex(m.config().imu_frame, "robot.imu_frame");
  omega_ = omega;
  dt_ = dt;
  const int n = m.nJoints();
  out_.nu = Eigen::VectorXd::Zero(6 + n);
  out_.s = Eigen::VectorXd::Zero(n);
  out_.s_dot = Eigen::VectorXd::Zero(n);
  s_dot_filt_ = Eigen::VectorXd::Zero(n);
  J_ = Eigen::MatrixXd::Zero(6, 6 + n);
  const double single_load = p.tilt_correction_single_share * m.totalMass() * 9.81;
  tilt_.initialize(p.tilt_correction_hz, p.tilt_correction_min_share, dt, single_load);
  tilt_edge_.initialize(p.tilt_correction_hz, p.tilt_correction_min_share, dt, single_load);
  monitor_.initialize(p.sensor_monitor, p.min_normal_force, m.totalMass() * 9.81, n);
  Jcom_ = Eigen::MatrixXd::Zero(3, 6 + n);
}

void StateEstimator::reset(Anchor anchor, const Pose& W_H_anchor) {
  out_.anchor = out_.odometry_foot = anchor;
  estimated_ = false;
  W_H_anchor_ = W_H_anchor;
  filt_init_ = false;
  zmp_filt_init_ = false;
  a_com_init_ = false;
  acc_z_init_ = false;
  a_com_filt_.setZero();
  imu_filt_init_ = false;
  tilt_.reset();
  tilt_edge_.reset();
  use_edge_ = false;
  monitor_.reset();
  contact_.sole_height[0] = contact_.sole_height[1] = 0.0;  // on the ground until the first estimate
}

Pose StateEstimator::groundPose(Anchor a) const {
  Pose P = a == Anchor::left ? out_.W_H_L : out_.W_H_R;
  P.p.z() = 0.0;
  P.R = rotZ(yawOf(P.R));  // flat on the ground
  return P;
}

void StateEstimator::setAnchor(Anchor a) {
  if (a == out_.anchor) return;
  // A foot the odometry already holds (anchor_unloaded_share: the old anchor carried nothing) keeps its pose.
  if (out_.odometry_foot != a) W_H_anchor_ = groundPose(a);
  out_.anchor = out_.odometry_foot = a;
}

void StateEstimator::setAnchor(Anchor a, const Pose& W_H_anchor) {
  if (a == out_.anchor) return;
  Pose P = W_H_anchor;
  P.p.z() = 0.0;
  P.R = rotZ(yawOf(P.R));
  out_.anchor = out_.odometry_foot = a;
  W_H_anchor_ = P;
}

void StateEstimator::holdLoadedFoot() {
  if (!(p_.anchor_unloaded_share > 0.0) || !estimated_) return;
  const Anchor other = out_.anchor == Anchor::left ? Anchor::right : Anchor::left;
  const double f[2] = {std::max(out_.L_wrench[2], 0.0), std::max(out_.R_wrench[2], 0.0)};
  const double total = f[0] + f[1];
  Anchor held = out_.odometry_foot;
  if (monitor_.faulty(0) || monitor_.faulty(1)) {
    held = out_.anchor;  // a substitute's share says nothing
  } else if (total > p_.min_normal_force) {
    const double share = f[out_.anchor == Anchor::left ? 0 : 1] / total;
    if (share < p_.anchor_unloaded_share) held = other;
    else if (share >= p_.anchor_reloaded_share) held = out_.anchor;
  }
  if (held == out_.odometry_foot) return;
  // The previous tick's estimate of that foot as it is (not put on the ground): no jump in the base position.
  W_H_anchor_ = held == Anchor::left ? out_.W_H_L : out_.W_H_R;
  out_.odometry_foot = held;
}

bool copAtSoleEdge(const model::Vector6d& w, const model::RobotConfig& rc, double sign_y, double margin) {
  if (!(w[2] > 0.0)) return false;
  const planner::Foot f = sign_y > 0.0 ? planner::Foot::Left : planner::Foot::Right;
  const Eigen::Vector2d S_cop(-w[4] / w[2], w[3] / w[2]);  // the CoP in sole coordinates
  return !planner::soleBox(planner::footGeometryOf(rc), f, margin).contains(S_cop);
}

double StateEstimator::supportAcceleration(const SensorInput& in) {
  const double fc = monitor_.accelerometerCutoffHz();
  if (!(fc > 0) || !in.imu_acc.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const double a = (in.W_R_imu * in.imu_acc).z();  // the IMU's orientation as measured: a tilt error costs 1 - cos
  acc_z_filt_ = acc_z_init_ ? acc_z_filt_ + lowPassAlpha(fc, dt_) * (a - acc_z_filt_) : a;
  acc_z_init_ = true;
  return acc_z_filt_;
}

Eigen::Matrix3d StateEstimator::imuOrientation(const SensorInput& in) {
  if (!(p_.imu_orientation_cutoff_hz > 0)) return in.W_R_imu;
  if (!imu_filt_init_) {
    W_R_imu_filt_ = in.W_R_imu;
    imu_filt_init_ = true;
    return W_R_imu_filt_;
  }
  // Prediction by the gyro (IMU frame), then a step of a = 1 - exp(-2 pi f_c dt) towards the measured orientation.
  const Eigen::Vector3d w = in.imu_omega * dt_;
  if (w.norm() > 0) W_R_imu_filt_ = W_R_imu_filt_ * Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
  const Eigen::AngleAxisd e(W_R_imu_filt_.transpose() * in.W_R_imu);
  const double a = lowPassAlpha(p_.imu_orientation_cutoff_hz, dt_);
  W_R_imu_filt_ = W_R_imu_filt_ * Eigen::AngleAxisd(a * e.angle(), e.axis()).toRotationMatrix();
  // Re-orthonormalize (the products accumulate rounding).
  const Eigen::Quaterniond q(W_R_imu_filt_);
  W_R_imu_filt_ = q.normalized().toRotationMatrix();
  return W_R_imu_filt_;
}

void StateEstimator::advance() {
  DCMWALK_DEBUG_ASSERT(in_ && m_);
  const auto& in = *in_;
  const auto& m = *m_;
  auto& d = *d_;
  out_.s = in.s;
  // The gyro's rate used in the velocities: with joint_velocity_cutoff_gyro, through the joints' low-pass.
  Eigen::Vector3d imu_omega = in.imu_omega;
  if (p_.joint_velocity_cutoff_hz > 0) {
    const double a = lowPassAlpha(p_.joint_velocity_cutoff_hz, dt_);
    if (!filt_init_) {
      s_dot_filt_ = in.s_dot;
      gyro_filt_ = in.imu_omega;
    }
    s_dot_filt_ += a * (in.s_dot - s_dot_filt_);
    gyro_filt_ += a * (in.imu_omega - gyro_filt_);
    out_.s_dot = s_dot_filt_;
    if (p_.joint_velocity_cutoff_gyro) imu_omega = gyro_filt_;
  } else {
    out_.s_dot = in.s_dot;
  }
  filt_init_ = true;

  // 0) The F/T readings checked (sensor_monitor.hpp; the soles' heights of the previous tick): a faulty sensor is
  //    taken as absent, its wrench zero, by the tilt correction and the ZMP.
  monitor_.advance(in.L_wrench, in.R_wrench, in.s, contact_, supportAcceleration(in));
  for (int f = 0; f < 2; ++f) out_.ft_fault[f] = monitor_.fault(f);
  // A faulty sensor: zero while its foot is in swing, its last good reading (hold) or that reading scaled to the
  // load the other foot leaves (estimate) while the plan has it in contact.
  const auto substitute = [&](int f, const model::Vector6d& w, const model::Vector6d& other, model::Vector6d& used) {
    if (!monitor_.faulty(f) || !monitor_.substitutes()) used = w;
    else if (contact_.planned_swing[f]) used.setZero();
    else used = monitor_.estimate(f, other);
  };
  substitute(0, in.L_wrench, in.R_wrench, out_.L_wrench);
  substitute(1, in.R_wrench, in.L_wrench, out_.R_wrench);
  const bool hold = monitor_.substitutes();  // no tilt correction on a substitute
  const double fz_tilt_L = hold && monitor_.faulty(0) ? 0.0 : out_.L_wrench[2];
  const double fz_tilt_R = hold && monitor_.faulty(1) ? 0.0 : out_.R_wrench[2];
  holdLoadedFoot();  // the foot leg odometry holds this tick (anchor_unloaded_share)

  // 1) The tick's one kinematics pass, at the identity base (B coordinates): B_R_imu and B_H_anchor.
  model::update(m, d, Pose::identity(), out_.s);
  const int anchor_frame = out_.odometry_foot == Anchor::left ? m.leftSoleFrame() : m.rightSoleFrame();
  const Pose B_H_imu = model::framePose(m, d, imu_frame_);
  const Pose B_H_A = model::framePose(m, d, anchor_frame);

  // 2) Base pose: orientation from the IMU (optionally through the complementary filter, then the tilt
  //    correction from the soles' kinematics), position from the anchor foot.
  Pose& B = out_.W_H_B;
  const Eigen::Matrix3d W_R_imu_f = imuOrientation(in);
  const Eigen::Matrix3d B_R_L = model::framePose(m, d, m.leftSoleFrame()).R;
  const Eigen::Matrix3d B_R_R = model::framePose(m, d, m.rightSoleFrame()).R;
  // A sole whose CoP is at its edge is not flat (single-support tilt correction, edge-aware correction).
  const bool edge_L = copAtSoleEdge(out_.L_wrench, m.config(), 1.0, p_.tilt_edge_margin);
  const bool edge_R = copAtSoleEdge(out_.R_wrench, m.config(), -1.0, p_.tilt_edge_margin);
  const bool single = p_.tilt_correction_single_share > 0.0;
  const bool flat_L = !single || !edge_L, flat_R = !single || !edge_R;
  // The edge-aware correction: a foot whose CoP is at its sole's edge counts as unloaded (not flat); with
  // tilt_correction_edge the main correction takes the same rule.
  const double fz_edge_L = edge_L ? 0.0 : fz_tilt_L;
  const double fz_edge_R = edge_R ? 0.0 : fz_tilt_R;
  const bool te = p_.tilt_correction_edge;
  const Eigen::Matrix3d W_R_imu =
      tilt_.enabled() ? tilt_.apply(W_R_imu_f, B_H_imu.R, B_R_L, B_R_R, te ? fz_edge_L : fz_tilt_L,
                                    te ? fz_edge_R : fz_tilt_R, flat_L, flat_R)
                      : W_R_imu_f;
  const Eigen::Matrix3d W_R_imu_edge =
      tilt_edge_.enabled() ? tilt_edge_.apply(W_R_imu_f, B_H_imu.R, B_R_L, B_R_R, fz_edge_L, fz_edge_R) : W_R_imu_f;
  B.R = (use_edge_ ? W_R_imu_edge : W_R_imu) * B_H_imu.R.transpose();
  B.p = W_H_anchor_.p - B.R * B_H_A.p;

  // 3) Everything at the estimated base from the same kinematics pass (one pass per tick, not two): the robot's
  //    configuration is the one at the identity base moved rigidly by W_H_B, so W_H_F = W_H_B B_H_F, W_p = W_R_B B_p
  //    + W_p_B, and (nu world-aligned, robot_model.hpp) a point P of the robot moves at
  //    W_pdot_P = W_pdot_B + W_omega_B x (W_R_B B_p_P) + W_R_B B_J_P s_dot, with B_J_P the joint columns of its
  //    Jacobian at the identity base. Base velocity from the gyro and the non-sliding anchor (W_pdot_A = 0).
  const int n = m.nJoints();
  model::frameJacobian(m, d, anchor_frame, J_);  // at the identity base
  const Eigen::Vector3d W_omega_B = in.W_R_imu * ((use_edge_ ? tilt_edge_ : tilt_).correction() * imu_omega);
  Eigen::Vector3d B_v_A, B_v_com;  // B_J s_dot of the anchor and of the CoM
  B_v_A.noalias() = J_.block<3, Eigen::Dynamic>(0, 6, 3, n) * out_.s_dot;
  model::comJacobian(m, d, Jcom_);
  B_v_com.noalias() = Jcom_.rightCols(n) * out_.s_dot;
  const Eigen::Vector3d B_p_com = model::comPosition(m, d);
  // The base velocity (the non-sliding anchor) and the CoM's position and velocity for a base orientation R_B and
  // angular velocity w: one formula for the estimate and for the edge-aware DCM (the same kinematics).
  struct BaseMotion {
    Eigen::Vector3d W_v_B, W_p_com, W_v_com;
  };
  const auto baseMotion = [&](const Eigen::Matrix3d& R_B, const Eigen::Vector3d& w) {
    BaseMotion o;
    const Eigen::Vector3d W_p_B = W_H_anchor_.p - R_B * B_H_A.p;  // = B.p for R_B = B.R
    o.W_v_B = -(w.cross(R_B * B_H_A.p) + R_B * B_v_A);
    const Eigen::Vector3d W_r_com = R_B * B_p_com;  // base origin to CoM, world coordinates
    o.W_p_com = W_p_B + W_r_com;
    o.W_v_com = o.W_v_B + w.cross(W_r_com) + R_B * B_v_com;
    return o;
  };
  const BaseMotion bm = baseMotion(B.R, W_omega_B);
  out_.nu.head<3>() = bm.W_v_B;
  out_.nu.segment<3>(3) = W_omega_B;
  out_.nu.tail(n) = out_.s_dot;
  out_.W_p_com = bm.W_p_com;
  out_.W_v_com = bm.W_v_com;
  out_.W_xi = out_.W_p_com.head<2>() + out_.W_v_com.head<2>() / omega_;
  // The edge-aware DCM: the same with the edge-aware correction's base rotation and gyro.
  const BaseMotion be = baseMotion(W_R_imu_edge * B_H_imu.R.transpose(),
                                   in.W_R_imu * (tilt_edge_.correction() * imu_omega));
  out_.W_xi_edge = be.W_p_com.head<2>() + be.W_v_com.head<2>() / omega_;
  const auto atBase = [&B](const Pose& B_H_F) {
    Pose W_H_F;
    W_H_F.p = B.p + B.R * B_H_F.p;
    W_H_F.R = B.R * B_H_F.R;
    return W_H_F;
  };
  out_.W_H_L = atBase(model::framePose(m, d, m.leftSoleFrame()));
  out_.W_H_R = atBase(model::framePose(m, d, m.rightSoleFrame()));
  estimated_ = true;
  contact_.sole_height[0] = out_.W_H_L.p.z();  // for the next tick's contact tests
  contact_.sole_height[1] = out_.W_H_R.p.z();

  // The CoM acceleration, for the LIP's ZMP when a faulty F/T leaves the ZMP unknown (sensor_monitor.hpp).
  if (monitor_.lipZmp()) {
    const Eigen::Vector2d v = out_.W_v_com.head<2>();
    if (a_com_init_) a_com_filt_ += lowPassAlpha(monitor_.lipCutoffHz(), dt_) * ((v - v_com_prev_) / dt_ - a_com_filt_);
    a_com_init_ = true;
    v_com_prev_ = v;
  }

  // 4) ZMP from the foot wrenches.
  Eigen::Vector2d z;
  out_.zmp_valid = zmpFromWrenches(out_.W_H_L, out_.L_wrench, out_.W_H_R, out_.R_wrench, p_.min_normal_force,
                                   p_.min_normal_force, z);
  if (monitor_.zmpUnknown(0, !contact_.planned_swing[0], in.R_wrench[2]) ||
      monitor_.zmpUnknown(1, !contact_.planned_swing[1], in.L_wrench[2])) {
    out_.zmp_valid = monitor_.lipZmp() && a_com_init_;  // the LIP's ZMP (paper eq. 2) or none
    z = out_.W_p_com.head<2>() - a_com_filt_ / (omega_ * omega_);
  }
  if (out_.zmp_valid) {
    out_.W_zmp_raw = z;
    if (p_.zmp_cutoff_hz > 0) {
      const double a = lowPassAlpha(p_.zmp_cutoff_hz, dt_);
      if (!zmp_filt_init_) zmp_filt_ = z;
      zmp_filt_ += a * (z - zmp_filt_);
      zmp_filt_init_ = true;
      out_.W_zmp = zmp_filt_;
    } else {
      out_.W_zmp = z;
    }
  }
}

}  // namespace dcmwalk::estimation
