// One interface for the QP solvers of dcmwalk (dense problems: the whole-body IK, the MPC baselines).
//
//   minimize    1/2 x^T H x + g^T x            x (n x 1)
//   subject to  A x = b                        A (n_eq x n)
//               l <= C x <= u                  C (n_in x n)
//
// Usage: setup(sizes) once (allocates), then every tick fill problem() in place and call solve()
// (no heap allocation after setup for the backends that allow it), read solution() and status().
// Backends: "proxqp" (ProxQP dense, the default), "qpoases" (where cmeel-qpoases links).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

namespace dcmwalk::qp {

struct QpSizes {
  int n = 0;     ///< number of decision variables
  int n_eq = 0;  ///< number of equality rows
  int n_in = 0;  ///< number of two-sided inequality rows
};

/// Problem data, owned by the solver and sized by setup(); fill it in place every tick.
struct QpProblem {
  Eigen::MatrixXd H;  ///< (n x n) symmetric positive semidefinite
  Eigen::VectorXd g;  ///< (n x 1)
  Eigen::MatrixXd A;  ///< (n_eq x n)
  Eigen::VectorXd b;  ///< (n_eq x 1)
  Eigen::MatrixXd C;  ///< (n_in x n)
  Eigen::VectorXd l;  ///< (n_in x 1), -inf allowed
  Eigen::VectorXd u;  ///< (n_in x 1), +inf allowed
};

enum class QpStatus { solved, max_iterations, infeasible, failed, not_setup };
const char* toString(QpStatus s);

struct QpSettings {
  double eps_abs = 1e-9;   ///< absolute tolerance on primal/dual residuals
  double eps_rel = 0.0;    ///< relative tolerance
  int max_iter = 1000;
  bool warm_start = true;  ///< start from the previous solution (and active set where the backend has one)
};

class QpSolver {
 public:
  virtual ~QpSolver() = default;
  virtual void setup(const QpSizes& sizes) = 0;
  virtual QpStatus solve() = 0;
  QpProblem& problem() { return problem_; }
  const Eigen::VectorXd& solution() const { return x_; }
  QpStatus status() const { return status_; }
  int iterations() const { return iterations_; }
  const QpSizes& sizes() const { return sizes_; }
  virtual const char* name() const = 0;

 protected:
  QpSizes sizes_;
  QpProblem problem_;
  Eigen::VectorXd x_;
  QpStatus status_ = QpStatus::not_setup;
  int iterations_ = 0;
};

/// Makes a backend by name ("proxqp", "qpoases"); throws ConfigError naming `field` for an unknown one.
std::unique_ptr<QpSolver> makeQpSolver(const std::string& backend, const QpSettings& settings,
                                       const std::string& field = "qp.backend");

}  // namespace dcmwalk::qp
