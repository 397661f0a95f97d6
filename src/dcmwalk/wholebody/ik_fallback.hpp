// The whole-body IK's fallback when its QP (eq. 19) cannot be solved at all (wholebody.fallback =
// least_squares; not in the paper): the same tasks as a weighted least-squares problem without inequalities,
//   minimize 1/2 nu^T H nu + g^T nu + w/2 |A nu - b|^2     ->     (H + w A^T A) nu = w A^T b - g
// (H, g: the soft tasks (12)-(13) and the regularisation; A nu = b: the hard feet and CoM tasks (16), weighted
// by w = relaxed_task_weight, as in the relaxed QP), solved by a Cholesky factorisation, and then the joint
// velocities clipped to the bounds (18). H is positive definite (posture weights on the joints, base
// regularisation), so the factorisation exists whenever the inputs are finite: the robot keeps tracking the
// feet, the CoM reference of layer 2 (the DCM loop stays closed) and the torso through a solver outage, where
// holding the previous motion (wholebody.fallback = hold) lets the DCM diverge. Measured: see the fault table in
// the README (a 50-tick QP outage).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <memory>

namespace dcmwalk::wholebody {

class LeastSquaresFallback {
 public:
  /// Allocates for nv = 6 + n variables.
  void initialize(int nv);
  /// Solves the problem above; the last n entries of the solution are clipped to [lo, hi]. Returns false (x()
  /// unchanged in meaning) when the factorisation fails or the solution is not finite. No heap allocation.
  bool solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, double w);
  const Eigen::VectorXd& x() const { return x_; }

 private:
  Eigen::MatrixXd K_;
  Eigen::VectorXd rhs_, x_;
  std::unique_ptr<Eigen::LLT<Eigen::MatrixXd>> llt_;  // set up in place (a moved LLT copies uninitialised state)
};

}  // namespace dcmwalk::wholebody
