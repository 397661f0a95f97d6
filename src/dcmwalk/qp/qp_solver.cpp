// Backends of the QpSolver interface: ProxQP dense ("proxqp") and qpOASES SQProblem ("qpoases").
#include "dcmwalk/qp/qp_solver.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <proxsuite/proxqp/dense/dense.hpp>

#include "dcmwalk/common/error.hpp"

#ifdef DCMWALK_HAVE_QPOASES
#include <qpOASES.hpp>
#endif

namespace dcmwalk::qp {

const char* toString(QpStatus s) {
  switch (s) {
    case QpStatus::solved: return "solved";
    case QpStatus::max_iterations: return "max_iterations";
    case QpStatus::infeasible: return "infeasible";
    case QpStatus::failed: return "failed";
    case QpStatus::not_setup: return "not_setup";
  }
  return "unknown";
}

namespace {

constexpr double kInf = 1e20;  // what both backends treat as "no bound"

void allocateProblem(QpProblem& p, const QpSizes& s) {
  p.H.setZero(s.n, s.n);
  p.g.setZero(s.n);
  p.A.setZero(s.n_eq, s.n);
  p.b.setZero(s.n_eq);
  p.C.setZero(s.n_in, s.n);
  p.l.setConstant(s.n_in, -std::numeric_limits<double>::infinity());
  p.u.setConstant(s.n_in, std::numeric_limits<double>::infinity());
}

void checkSizes(const QpSizes& s) {
  DCMWALK_CHECK(s.n > 0 && s.n_eq >= 0 && s.n_in >= 0, "QP sizes n=" << s.n << " n_eq=" << s.n_eq << " n_in=" << s.n_in);
}

// ---------------------------------------------------------------------------------------------------------
class ProxQpDense final : public QpSolver {
 public:
  explicit ProxQpDense(const QpSettings& s) : settings_(s) {}
  const char* name() const override { return "proxqp"; }

  void setup(const QpSizes& sizes) override {
    checkSizes(sizes);
    sizes_ = sizes;
    allocateProblem(problem_, sizes);
    x_.setZero(sizes.n);
    l_.setZero(sizes.n_in);
    u_.setZero(sizes.n_in);
    qp_ = std::make_unique<proxsuite::proxqp::dense::QP<double>>(sizes.n, sizes.n_eq, sizes.n_in);
    qp_->settings.eps_abs = settings_.eps_abs;
    qp_->settings.eps_rel = settings_.eps_rel;
    qp_->settings.max_iter = settings_.max_iter;
    qp_->settings.verbose = false;
    // Primal and dual residuals alone let a warm-started solve stop with complementarity off by ~1e-6:
    // also require a small duality gap.
    qp_->settings.check_duality_gap = true;
    qp_->settings.eps_duality_gap_abs = settings_.eps_abs;
    qp_->settings.eps_duality_gap_rel = settings_.eps_rel;
    qp_->settings.initial_guess = settings_.warm_start
                                      ? proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT
                                      : proxsuite::proxqp::InitialGuessStatus::NO_INITIAL_GUESS;
    initialized_ = false;
    status_ = QpStatus::not_setup;
  }

  QpStatus solve() override {
    if (!qp_) return status_ = QpStatus::not_setup;
    const QpProblem& p = problem_;
    l_ = p.l.cwiseMax(-kInf);
    u_ = p.u.cwiseMin(kInf);
    if (!initialized_) {
      qp_->init(p.H, p.g, p.A, p.b, p.C, l_, u_);
      initialized_ = true;
    } else {
      qp_->update(p.H, p.g, p.A, p.b, p.C, l_, u_);
    }
    qp_->solve();
    iterations_ = static_cast<int>(qp_->results.info.iter);
    if (settings_.warm_start && qp_->results.info.status != proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED) {
      // A warm start from a distant previous problem can end in a false infeasibility verdict: retry cold.
      qp_->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::NO_INITIAL_GUESS;
      qp_->solve();
      qp_->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
      iterations_ += static_cast<int>(qp_->results.info.iter);
    }
    using proxsuite::proxqp::QPSolverOutput;
    switch (qp_->results.info.status) {
      case QPSolverOutput::PROXQP_SOLVED: status_ = QpStatus::solved; break;
      case QPSolverOutput::PROXQP_MAX_ITER_REACHED: status_ = QpStatus::max_iterations; break;
      case QPSolverOutput::PROXQP_PRIMAL_INFEASIBLE:
      case QPSolverOutput::PROXQP_DUAL_INFEASIBLE:
      case QPSolverOutput::PROXQP_SOLVED_CLOSEST_PRIMAL_FEASIBLE: status_ = QpStatus::infeasible; break;
      default: status_ = QpStatus::failed; break;
    }
    if (!qp_->results.x.allFinite()) status_ = QpStatus::failed;
    if (status_ == QpStatus::solved) x_ = qp_->results.x;
    // After a failure do not warm start from garbage.
    if (status_ != QpStatus::solved) initialized_ = false;
    return status_;
  }

 private:
  QpSettings settings_;
  std::unique_ptr<proxsuite::proxqp::dense::QP<double>> qp_;
  Eigen::VectorXd l_, u_;
  bool initialized_ = false;
};

// ---------------------------------------------------------------------------------------------------------
#ifdef DCMWALK_HAVE_QPOASES
class QpOasesSolver final : public QpSolver {
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

 public:
  explicit QpOasesSolver(const QpSettings& s) : settings_(s) {}
  const char* name() const override { return "qpoases"; }

  void setup(const QpSizes& sizes) override {
    checkSizes(sizes);
    sizes_ = sizes;
    allocateProblem(problem_, sizes);
    x_.setZero(sizes.n);
    const int m = sizes.n_eq + sizes.n_in;
    H_.setZero(sizes.n, sizes.n);
    AC_.setZero(std::max(m, 1), sizes.n);
    lbA_.setZero(std::max(m, 1));
    ubA_.setZero(std::max(m, 1));
    xOpt_.setZero(sizes.n);
    qp_ = std::make_unique<qpOASES::SQProblem>(sizes.n, m, qpOASES::HST_POSDEF);
    qpOASES::Options opt;
    opt.setToDefault();
    opt.printLevel = qpOASES::PL_NONE;
    opt.enableEqualities = qpOASES::BT_TRUE;
    qp_->setOptions(opt);
    initialized_ = false;
    status_ = QpStatus::not_setup;
  }

  QpStatus solve() override {
    if (!qp_) return status_ = QpStatus::not_setup;
    const QpProblem& p = problem_;
    const int ne = sizes_.n_eq, ni = sizes_.n_in;
    H_ = p.H;
    AC_.topRows(ne) = p.A;
    AC_.middleRows(ne, ni) = p.C;
    lbA_.head(ne) = p.b;
    ubA_.head(ne) = p.b;
    lbA_.segment(ne, ni) = p.l.cwiseMax(-kInf);
    ubA_.segment(ne, ni) = p.u.cwiseMin(kInf);
    const double* A = (ne + ni) > 0 ? AC_.data() : nullptr;
    const double* lb = (ne + ni) > 0 ? lbA_.data() : nullptr;
    const double* ub = (ne + ni) > 0 ? ubA_.data() : nullptr;
    qpOASES::int_t nWSR = settings_.max_iter;
    qpOASES::returnValue rv;
    if (initialized_ && settings_.warm_start) {
      rv = qp_->hotstart(H_.data(), p.g.data(), A, nullptr, nullptr, lb, ub, nWSR, nullptr);
      if (rv != qpOASES::SUCCESSFUL_RETURN && rv != qpOASES::RET_MAX_NWSR_REACHED) {
        // The homotopy from the previous active set failed: start over from scratch.
        qp_->reset();
        nWSR = settings_.max_iter;
        rv = qp_->init(H_.data(), p.g.data(), A, nullptr, nullptr, lb, ub, nWSR, nullptr);
      }
    } else {
      if (initialized_) qp_->reset();
      rv = qp_->init(H_.data(), p.g.data(), A, nullptr, nullptr, lb, ub, nWSR, nullptr);
    }
    iterations_ = static_cast<int>(nWSR);
    if (rv == qpOASES::SUCCESSFUL_RETURN) status_ = QpStatus::solved;
    else if (rv == qpOASES::RET_MAX_NWSR_REACHED) status_ = QpStatus::max_iterations;
    else if (qp_->isInfeasible()) status_ = QpStatus::infeasible;
    else status_ = QpStatus::failed;
    if (status_ == QpStatus::solved) {
      qp_->getPrimalSolution(xOpt_.data());
      if (xOpt_.allFinite()) x_ = xOpt_;
      else status_ = QpStatus::failed;
    }
    initialized_ = (status_ == QpStatus::solved);
    if (!initialized_) qp_->reset();
    return status_;
  }

 private:
  QpSettings settings_;
  std::unique_ptr<qpOASES::SQProblem> qp_;
  RowMat H_, AC_;
  Eigen::VectorXd lbA_, ubA_, xOpt_;
  bool initialized_ = false;
};
#endif

}  // namespace

std::unique_ptr<QpSolver> makeQpSolver(const std::string& backend, const QpSettings& settings,
                                       const std::string& field) {
  if (backend == "proxqp") return std::make_unique<ProxQpDense>(settings);
#ifdef DCMWALK_HAVE_QPOASES
  if (backend == "qpoases") return std::make_unique<QpOasesSolver>(settings);
  throw ConfigError(expectedGot(field, "one of proxqp, qpoases", backend));
#else
  throw ConfigError(expectedGot(field, "one of proxqp (qpoases is not available in this build)", backend));
#endif
}

}  // namespace dcmwalk::qp
