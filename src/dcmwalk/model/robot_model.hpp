// Kinematic model of a floating-base humanoid (paper Sec. II-B), built from a RobotConfig.
//
// Model/Data split: RobotModel is immutable after construction (description loaded with a free-flyer root and
// reduced to the controlled joints, the others locked at 0); RobotData is the workspace of the hot calls, which
// take (const RobotModel&, RobotData&, ...) and never allocate on the heap after RobotData's construction.
// Pinocchio is hidden behind pimpls: only src/dcmwalk/model/*.cpp include its headers.
//
// Configuration q = (W_p_B, W_R_B, s): base position (3) and rotation in world, joint positions s (n x 1) [rad],
// in the order of RobotConfig::controlled_joints.
//
// VELOCITY CONVENTION (the paper's, Sec. II-B): nu = (W_pdot_B, W_omega_B, s_dot), (6+n x 1):
//   W_pdot_B  linear velocity of the base origin, world coordinates [m/s]
//   W_omega_B angular velocity of the base, world coordinates [rad/s]  (W_Rdot_B = skew(W_omega_B) W_R_B)
//   s_dot     joint velocities [rad/s].
// Frame velocities are v_F = (W_pdot_F, W_omega_F) = J_F nu: linear velocity of the frame origin and angular
// velocity of the frame, both in world coordinates ("mixed" / world-aligned representation). The CoM Jacobian
// gives W_pdot_com = J_com nu. (Pinocchio's free-flyer velocity is the base twist in the base LOCAL frame; the
// conversion nu_pin = blockdiag(W_R_B^T, W_R_B^T, I) nu is done inside the model layer.)
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "dcmwalk/model/robot_config.hpp"

namespace dcmwalk::model {

/// A rigid transform W_H_A: origin position W_p_A [m] and rotation W_R_A.
struct Pose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  static Pose identity() { return {}; }
};

using Vector6d = Eigen::Matrix<double, 6, 1>;

class RobotModel {
 public:
  /// Loads the description, reduces it, validates the config against it. Throws ConfigError.
  explicit RobotModel(const RobotConfig& config);
  ~RobotModel();
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const RobotConfig& config() const;
  std::string descriptionFile() const;  ///< resolved path of the description
  int nJoints() const;                  ///< n
  int nv() const { return 6 + nJoints(); }
  double totalMass() const;  ///< [kg]

  /// Frame index by name; throws ConfigError "<field>: unknown frame 'name' in <file>".
  int frameIndex(const std::string& name, const std::string& field = "frame") const;
  bool hasFrame(const std::string& name) const;
  int baseFrame() const;
  int leftSoleFrame() const;
  int rightSoleFrame() const;
  int torsoFrame() const;

  const std::vector<std::string>& jointNames() const;  ///< controlled joints, in order
  const Eigen::VectorXd& jointPositionMin() const;     ///< (n x 1) [rad], from the description
  const Eigen::VectorXd& jointPositionMax() const;     ///< (n x 1) [rad]
  const Eigen::VectorXd& jointVelocityLimit() const;   ///< (n x 1) [rad/s], symmetric, from the config
  const Eigen::VectorXd& homePosture() const;          ///< (n x 1) [rad], from the config

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

class RobotData {
 public:
  explicit RobotData(const RobotModel& model);
  ~RobotData();
  RobotData(RobotData&&) noexcept;
  RobotData& operator=(RobotData&&) noexcept;

  struct Impl;
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Updates kinematics (frame placements, joint Jacobians, CoM and its Jacobian) at q = (W_H_B, s (n x 1)).
/// Stores nu = 0 for frameVelocity.
void update(const RobotModel& m, RobotData& d, const Pose& W_H_B, const Eigen::Ref<const Eigen::VectorXd>& s);
/// Same, and stores nu = (W_v_B (6 x 1, world-aligned, see above), s_dot (n x 1)) for frameVelocity/comVelocity.
void update(const RobotModel& m, RobotData& d, const Pose& W_H_B, const Eigen::Ref<const Eigen::VectorXd>& s,
            const Vector6d& W_v_B, const Eigen::Ref<const Eigen::VectorXd>& s_dot);

/// The kinematics of update(m, d, W_H_B, s) without a forward pass, from `at_identity`, a RobotData last updated
/// at (identity base, s): the same configuration moved rigidly by W_H_B. Joint placements oMi -> W_H_B oMi (the
/// universe stays), joint Jacobian columns (spatial motions in world, at its origin) -> the adjoint of W_H_B times
/// them, W_p_com -> W_R_B p + W_p_B, J_com -> W_R_B J_com (the base columns act on the base-local twist, which
/// a rigid move of the world does not change). Everything the kinematics queries below read then agrees with a
/// full update to rounding (tested to 1e-12). Stores nu = 0. No allocation. Returns false (d untouched) when
/// `at_identity` is not at the identity base with these joint positions s (then call update()).
bool updateFromIdentityBase(const RobotModel& m, RobotData& d, const RobotData& at_identity, const Pose& W_H_B,
                            const Eigen::Ref<const Eigen::VectorXd>& s);

/// W_H_F of frame `frame` at the last update.
Pose framePose(const RobotModel& m, const RobotData& d, int frame);
/// J_F (6 x 6+n), world-aligned: v_F = (W_pdot_F, W_omega_F) = J_F nu. Writes into J (must be 6 x nv).
void frameJacobian(const RobotModel& m, RobotData& d, int frame, Eigen::Ref<Eigen::MatrixXd> J);
/// v_F = J_F nu with the nu of the last update (6 x 1).
Vector6d frameVelocity(const RobotModel& m, RobotData& d, int frame);
/// W_p_com [m].
Eigen::Vector3d comPosition(const RobotModel& m, const RobotData& d);
/// J_com (3 x 6+n): W_pdot_com = J_com nu. Writes into J (must be 3 x nv).
void comJacobian(const RobotModel& m, const RobotData& d, Eigen::Ref<Eigen::MatrixXd> J);

/// Centroidal momentum matrix A_G (6 x 6+n), world-aligned (Orin & Goswami's CMM in our nu convention):
///   h_G = (W_l, W_k_G) = A_G nu, W_l = m W_pdot_com total linear momentum [kg m/s], W_k_G the angular momentum
///   about the CoM in world coordinates [kg m^2/s]. Rows 0-2 equal m J_com; rows 3-5 are the angular part.
/// Evaluated at the configuration of the last update (recomputes the kinematics: one extra pass). No allocation.
/// Writes into A (must be 6 x nv).
void centroidalMomentumMatrix(const RobotModel& m, RobotData& d, Eigen::Ref<Eigen::MatrixXd> A);
/// h_G (6 x 1) at the configuration and nu of the last update, by Pinocchio's independent forward pass over body
/// velocities (computeCentroidalMomentum), for checks and logging. No allocation.
Vector6d centroidalMomentum(const RobotModel& m, RobotData& d);

/// Exact integration of a constant world-aligned velocity nu over dt on Q = R^3 x SO(3) x R^n:
/// W_p_B += W_pdot_B dt, W_R_B = exp(skew(W_omega_B) dt) W_R_B, s += s_dot dt. In place, no allocation.
void integrate(Pose& W_H_B, Eigen::Ref<Eigen::VectorXd> s, const Eigen::Ref<const Eigen::VectorXd>& nu, double dt);

/// exp map of so(3): rotation of angle |w| about w / |w|.
Eigen::Matrix3d expSO3(const Eigen::Vector3d& w);

}  // namespace dcmwalk::model
