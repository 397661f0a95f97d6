// Small SO(3) helpers used by several layers (the paper's notation, Sec. II-A).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace dcmwalk {

/// Hat map: skew(v) * w = v x w.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// Vee map of a skew-symmetric matrix.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& S) { return {S(2, 1), S(0, 2), S(1, 0)}; }

/// sk(A)^vee with sk(A) = (A - A^T) / 2: the paper's attitude error for A = R R_ref^T.
inline Eigen::Vector3d skVee(const Eigen::Matrix3d& A) { return vee(0.5 * (A - A.transpose())); }

/// Rotation about the world z axis by `yaw` [rad].
inline Eigen::Matrix3d rotZ(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

/// Heading (yaw) of a rotation: angle of its x axis projected on the ground plane [rad].
inline double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

/// Wraps an angle to (-pi, pi].
inline double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace dcmwalk
