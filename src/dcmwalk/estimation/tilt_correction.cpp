#include "dcmwalk/estimation/tilt_correction.hpp"

#include "dcmwalk/common/low_pass.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace dcmwalk::estimation {

void TiltCorrection::initialize(double cutoff_hz, double min_share, double dt) {
  a_ = cutoff_hz > 0.0 ? lowPassAlpha(cutoff_hz, dt) : 0.0;
  min_share_ = min_share;
  reset();
  updated_ = false;
}

double TiltCorrection::angle() const { return Eigen::AngleAxisd(R_c_).angle(); }

Eigen::Matrix3d TiltCorrection::apply(const Eigen::Matrix3d& W_R_imu, const Eigen::Matrix3d& B_R_imu,
                                      const Eigen::Matrix3d& B_R_L, const Eigen::Matrix3d& B_R_R, double fz_L,
                                      double fz_R) {
  updated_ = false;
  const double total = fz_L + fz_R;
  const bool flat = a_ > 0.0 && total > 0.0 && fz_L >= min_share_ * total && fz_R >= min_share_ * total;
  if (flat) {
    const Eigen::Vector3d B_up = (B_R_L.col(2) + B_R_R.col(2)).normalized();
    const Eigen::Vector3d u_kin = B_R_imu.transpose() * B_up;
    const Eigen::Vector3d u_imu = (W_R_imu * R_c_).transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c = u_kin.cross(u_imu);
    const double s = c.norm(), theta = std::atan2(s, u_kin.dot(u_imu));
    if (s > 1e-12 && std::isfinite(theta)) {
      R_c_ = R_c_ * Eigen::AngleAxisd(a_ * theta, c / s).toRotationMatrix();
      R_c_ = Eigen::Quaterniond(R_c_).normalized().toRotationMatrix();  // the products accumulate rounding
      updated_ = true;
    }
  }
  return W_R_imu * R_c_;
}

}  // namespace dcmwalk::estimation
