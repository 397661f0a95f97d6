// A small dense QP solver for the structure of the whole-body IK (qp_ik.hpp, eq. 19): equalities plus simple
// bounds on the last nb variables, few of which are active.
//
//   minimize    1/2 x^T H x + g^T x                 x (n x 1), H (n x n) symmetric, positive definite on ker A
//   subject to  A x = b                             A (m x n), full row rank
//               lo_i <= x_{n-nb+i} <= hi_i          i = 0..nb-1 (the joint velocity bounds (18) of the IK)
//
// Method: a primal-dual active-set iteration on the bounds (warm-started from the previous call's active set).
// For a working set W (each bound free, at its lower or at its upper value) the fixed variables are eliminated
// by decoupling their rows and columns, and the equality-constrained QP is solved by the range-space method on
// the augmented Lagrangian Hessian Ht = H + rho A^T A (the same minimiser on {A x = b}; Ht is well conditioned
// although the IK's H has eigenvalues of base_regularization = 1e-6 on the base):
//   L L^T = Ht_W,  V = L^-1 A_W^T (n x m),  w = L^-1 g_W,  (V^T V) lambda = -(b_W + V^T w),  x = -L^-T (w + V lambda).
// Then the bound multipliers r = H x + g + A^T lambda: W is optimal when every free variable lies within its
// bounds and r_j >= 0 at a lower, r_j <= 0 at an upper bound (the KKT conditions; the minimiser is unique, so
// this is the same point as any other solver's to within the tolerances). Otherwise the violated bounds join W
// and the bounds of wrong-sign multipliers leave it, and the solve repeats (at most max_iter times).
// solve() returns false (and the caller falls back to a generic solver) if a factorisation fails (A_W loses
// rank: infeasible or degenerate), the iteration does not settle within max_iter, or the final KKT check fails.
// No heap allocation after setup().
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

namespace dcmwalk::wholebody {

class BoxEqQp {
 public:
  /// Allocates for n variables, m equality rows, bounds on the last nb variables.
  void setup(int n, int m, int nb);
  /// Solves; lo, hi (nb x 1) with lo <= hi. Returns true when a verified KKT point is in x().
  bool solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& lambda() const { return lam_; }  ///< (m) equality multipliers
  int iterations() const { return iterations_; }
  int activeBounds() const;  ///< bounds in the working set after the last solve
  /// Forget the active set (the next solve starts with every bound free).
  void resetActiveSet();
  /// Why the last solve() returned false ("" after a success).
  const char* failure() const { return failure_; }
  /// |r| on the free variables over max(1, |g|, |A^T lambda|) at the last KKT check.
  double lastStationarity() const { return last_stationarity_; }

  double tol_primal = 1e-9;  ///< bound violation and |A x - b|_inf accepted [units of x, b]
  double tol_dual = 1e-9;    ///< wrong-sign bound multiplier and stationarity residual accepted [units of g]
  int max_iter = 50;

 private:
  int n_ = 0, m_ = 0, nb_ = 0;
  Eigen::MatrixXd Ht_, K_, Af_, V_, S_;
  Eigen::VectorXd gt_, q_, bf_, w_, lam_, x_, r_, y_;
  Eigen::LLT<Eigen::MatrixXd> llt_K_, llt_S_;
  std::vector<signed char> state_;  // per bound: 0 free, -1 at lower, +1 at upper
  int iterations_ = 0;
  const char* failure_ = "";
  double last_stationarity_ = 0.0;
  bool fail(const char* why) {
    failure_ = why;
    return false;
  }
};

}  // namespace dcmwalk::wholebody
