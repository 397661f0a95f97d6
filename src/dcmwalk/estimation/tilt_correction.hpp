// Tilt correction of the IMU orientation from leg kinematics (not in the paper; estimation.tilt_correction_hz).
//
// While both feet are flat on the ground (each carries at least `min_share` of the total normal force), the z axis
// of each sole is the world's vertical, so the joint encoders alone give the vertical in the IMU frame:
//   u_kin = (B_R_imu)^T B_R_F e_z          (B_R_F: sole F in the base frame, averaged over the two feet)
// while the IMU orientation (times the correction R_c, a rotation in the IMU frame) says
//   u_imu = (W_R_imu R_c)^T e_z.
// Each such tick R_c moves by a = 1 - exp(-2 pi f_c dt) of the rotation that takes u_kin onto u_imu:
//   R_c <- R_c AngleAxis(a theta, (u_kin x u_imu) / |u_kin x u_imu|),   theta = angle(u_kin, u_imu)
// a first-order (complementary) filter with cut-off f_c [Hz] on the tilt, counted in double-support time. Only
// roll and pitch are observable this way (the axis is perpendicular to the vertical): the heading stays the IMU's.
// A constant bias of the IMU's tilt (a 2 deg roll step toppled every architecture) is removed with the time
// constant 1 / (2 pi f_c) of double support; with f_c = 0 the IMU orientation is used as it is.
// Single support (optional, single_min_load > 0): while one foot carries at least single_min_load [N] and the other
// less than min_share of the total, and the caller reports the loaded sole flat (its CoP off the sole's edge),
// the same update runs with that sole's z axis alone (u_kin = (B_R_imu)^T B_R_F e_z). Double support is only a
// tenth to a fifth of a step at 0.2 m/s: a bias that appears early in single support otherwise stays whole until
// the next double support (measured, README fault table: instantaneous+position, seed 1).
#pragma once

#include <Eigen/Core>

namespace dcmwalk::estimation {

class TiltCorrection {
 public:
  /// cutoff_hz >= 0 (0: off), min_share in [0, 0.5], dt > 0 [s].
  /// single_min_load [N] >= 0 (0: no update in single support).
  void initialize(double cutoff_hz, double min_share, double dt, double single_min_load = 0.0);
  /// Forgets the correction (R_c = I).
  void reset() { R_c_.setIdentity(); }
  /// Sets R_c (a rotation).
  void setCorrection(const Eigen::Matrix3d& R_c) { R_c_ = R_c; }
  /// One tick: updates R_c when both feet are loaded (normal forces fz_L, fz_R [N] in the sole frames) and
  /// returns the corrected IMU orientation W_R_imu R_c. B_R_imu, B_R_L, B_R_R: the IMU and the soles in the base
  /// frame (joint kinematics). No allocation.
  Eigen::Matrix3d apply(const Eigen::Matrix3d& W_R_imu, const Eigen::Matrix3d& B_R_imu, const Eigen::Matrix3d& B_R_L,
                        const Eigen::Matrix3d& B_R_R, double fz_L, double fz_R, bool flat_L = true,
                        bool flat_R = true);
  /// R_c, the correction in the IMU frame.
  const Eigen::Matrix3d& correction() const { return R_c_; }
  /// The tilt of the correction [rad] (its rotation angle).
  double angle() const;
  /// Whether the last apply() updated the correction (both feet loaded, or one in single support).
  bool updated() const { return updated_; }
  /// Whether the last update came from one sole (single support).
  bool updatedSingle() const { return updated_single_; }
  bool enabled() const { return a_ > 0.0; }

 private:
  Eigen::Matrix3d R_c_ = Eigen::Matrix3d::Identity();
  double a_ = 0.0, min_share_ = 0.1, single_min_load_ = 0.0;
  bool updated_ = false, updated_single_ = false;
};

}  // namespace dcmwalk::estimation
