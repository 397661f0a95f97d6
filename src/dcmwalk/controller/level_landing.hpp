// Level landing (not in the paper; step_adjustment.level_landing, WalkingController::levelLanding): the geometry.
//
// The position-mode IK integrates its own model of the robot, in which the stance sole is at its reference pose
// P (flat). When the real stance sole E is tilted (rolled or pitched on an edge), the real robot is the model
// turned by the tilt Q = the smallest rotation taking the model's vertical e_z to n = (E.R P.R') e_z, about the
// stance sole (pivot P.p; the rotation about an edge instead of the sole origin moves the foot by half a sole
// width x sin(tilt), 1.8 mm for iCub at 2.8 deg, neglected). A reference X of another foot, met in the model,
// is then Q X in the world: a foot planned on the floor at lateral distance d hovers d sin(tilt) above it. The
// corrected reference Q' X (Q' the tilt beyond a deadband, rotation vector c) puts it back on the floor:
//   landingTilt:  c = axis(e_z x n) * clamp(tilt - deadband, 0, max - deadband)       (rotation vector, W) [rad]
//   untilt:       X.p <- pivot + R(c)' (X.p - pivot),  X.R <- R(c)' X.R,  V <- R(c)' V (linear and angular)
// Inputs: rotations in W (3 x 3), deadband and max [rad] (0 <= deadband <= max), pivot [m] in W. No allocation.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dcmwalk/model/robot_model.hpp"

namespace dcmwalk::controller {

/// The stance sole's tilt beyond `deadband` (estimated orientation against its reference, the yaw dropped), as a
/// rotation vector in W [rad]; zero within the deadband or when not finite.
inline Eigen::Vector3d landingTilt(const Eigen::Matrix3d& W_R_est, const Eigen::Matrix3d& W_R_ref, double deadband,
                                   double max) {
  const Eigen::Vector3d n = (W_R_est * W_R_ref.transpose()).col(2);
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(n);
  const double s = axis.norm(), tilt = std::atan2(s, n.z());
  const double a = std::max(0.0, std::min(tilt, max) - deadband);
  if (!(s > 1e-12) || !(a > 0.0) || !n.allFinite()) return Eigen::Vector3d::Zero();
  return axis / s * a;
}

/// Applies the inverse of the tilt c (rotation vector [rad], W) about `pivot` [m] to a foot reference (pose, and its
/// velocity (linear, angular) in W).
inline void untilt(const Eigen::Vector3d& c, const Eigen::Vector3d& pivot, model::Pose& X, model::Vector6d& V) {
  const double a = c.norm();
  if (!(a > 0.0)) return;
  const Eigen::Matrix3d Rt = Eigen::AngleAxisd(a, c / a).toRotationMatrix().transpose();
  X.p = pivot + Rt * (X.p - pivot);
  X.R = Rt * X.R;
  V.head<3>() = Rt * V.head<3>();
  V.tail<3>() = Rt * V.tail<3>();
}

}  // namespace dcmwalk::controller
