#include "dcmwalk/estimation/tilt_correction.hpp"

#include "dcmwalk/common/low_pass.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace dcmwalk::estimation {

void TiltCorrection::initialize(double cutoff_hz, double min_share, double dt, double single_min_load) {
  a_ = cutoff_hz > 0.0 ? lowPassAlpha(cutoff_hz, dt) : 0.0;
  min_share_ = min_share;
  single_min_load_ = single_min_load;
  reset();
  updated_ = false;
}

double TiltCorrection::angle() const { return Eigen::AngleAxisd(R_c_).angle(); }

Eigen::Matrix3d TiltCorrection::apply(const Eigen::Matrix3d& W_R_imu, const Eigen::Matrix3d& B_R_imu,
                                      const Eigen::Matrix3d& B_R_L, const Eigen::Matrix3d& B_R_R, double fz_L,
                                      double fz_R, bool flat_L, bool flat_R) {
  updated_ = updated_single_ = false;
  const double total = fz_L + fz_R;
  const bool flat = a_ > 0.0 && total > 0.0 && fz_L >= min_share_ * total && fz_R >= min_share_ * total;
  // Single support: one foot loaded and flat, the other (nearly) unloaded.
  const bool single_L = a_ > 0.0 && single_min_load_ > 0.0 && !flat && flat_L && fz_L >= single_min_load_ &&
                        fz_R < min_share_ * total;
  const bool single_R = a_ > 0.0 && single_min_load_ > 0.0 && !flat && flat_R && fz_R >= single_min_load_ &&
                        fz_L < min_share_ * total;
  if (flat || single_L || single_R) {
    const Eigen::Vector3d B_up =
        flat ? (B_R_L.col(2) + B_R_R.col(2)).normalized() : Eigen::Vector3d(single_L ? B_R_L.col(2) : B_R_R.col(2));
    const Eigen::Vector3d u_kin = B_R_imu.transpose() * B_up;
    const Eigen::Vector3d u_imu = (W_R_imu * R_c_).transpose() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d c = u_kin.cross(u_imu);
    const double s = c.norm(), theta = std::atan2(s, u_kin.dot(u_imu));
    if (s > 1e-12 && std::isfinite(theta)) {
      R_c_ = R_c_ * Eigen::AngleAxisd(a_ * theta, c / s).toRotationMatrix();
      R_c_ = Eigen::Quaterniond(R_c_).normalized().toRotationMatrix();  // the products accumulate rounding
      updated_ = true;
      updated_single_ = !flat;
    }
  }
  return W_R_imu * R_c_;
}

}  // namespace dcmwalk::estimation
