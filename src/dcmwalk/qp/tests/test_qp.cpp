// Tests of the QP backends: random strictly convex QPs with equalities and two-sided inequalities.
// Cross-checks: the two backends agree, and each solution satisfies the KKT conditions (multipliers
// recovered independently by least squares on the detected active set).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/qp/qp_solver.hpp"

using namespace dcmwalk;
using namespace dcmwalk::qp;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void randomQp(QpProblem& p, const QpSizes& s, std::mt19937& rng) {
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> ud(0.0, 1.0);
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < M.size(); ++i) M.data()[i] = nd(rng);
    return M;
  };
  Eigen::MatrixXd M = randn(s.n, s.n);
  p.H = M * M.transpose() + 0.5 * Eigen::MatrixXd::Identity(s.n, s.n);
  p.g = 3.0 * randn(s.n, 1);
  p.A = randn(s.n_eq, s.n);
  const Eigen::VectorXd x0 = randn(s.n, 1);  // a feasible point
  p.b = p.A * x0;
  p.C = randn(s.n_in, s.n);
  const Eigen::VectorXd c0 = p.C * x0;
  for (int i = 0; i < s.n_in; ++i) {
    const double kind = ud(rng);
    p.l[i] = kind < 0.2 ? -kInf : c0[i] - 0.5 * ud(rng);
    p.u[i] = (kind > 0.2 && kind < 0.4) ? kInf : c0[i] + 0.5 * ud(rng);
  }
}

/// Max KKT violation of x: primal feasibility, stationarity with multipliers of the right sign.
double kktViolation(const QpProblem& p, const Eigen::VectorXd& x) {
  const double tol_act = 1e-7;
  double viol = (p.A * x - p.b).cwiseAbs().maxCoeff();
  const Eigen::VectorXd cx = p.C * x;
  std::vector<int> act;
  std::vector<double> sgn;
  for (int i = 0; i < cx.size(); ++i) {
    viol = std::max({viol, p.l[i] - cx[i], cx[i] - p.u[i]});
    if (std::abs(cx[i] - p.u[i]) < tol_act) act.push_back(i), sgn.push_back(1.0);
    else if (std::abs(cx[i] - p.l[i]) < tol_act) act.push_back(i), sgn.push_back(-1.0);
  }
  const int ne = static_cast<int>(p.A.rows()), na = static_cast<int>(act.size());
  Eigen::MatrixXd J(ne + na, x.size());
  J.topRows(ne) = p.A;
  for (int k = 0; k < na; ++k) J.row(ne + k) = sgn[k] * p.C.row(act[k]);
  const Eigen::VectorXd grad = p.H * x + p.g;
  // grad + J^T lambda = 0, lambda_ineq >= 0
  const Eigen::VectorXd lambda = J.transpose().colPivHouseholderQr().solve(-grad);
  viol = std::max(viol, (grad + J.transpose() * lambda).cwiseAbs().maxCoeff());
  for (int k = 0; k < na; ++k) viol = std::max(viol, -lambda[ne + k]);
  return viol;
}

}  // namespace

TEST(QpSolver, UnknownBackendIsConfigErrorNamingField) {
  try {
    makeQpSolver("gurobi", QpSettings{}, "wholebody.qp.backend");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("wholebody.qp.backend"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gurobi"), std::string::npos);
  }
}

TEST(QpSolver, SolveBeforeSetupReportsNotSetup) {
  auto s = makeQpSolver("proxqp", QpSettings{});
  EXPECT_EQ(s->solve(), QpStatus::not_setup);
}

TEST(QpSolver, BackendsAgreeAndSatisfyKktOnRandomConvexQps) {
  std::mt19937 rng(42);
  const QpSizes sizes{12, 3, 10};
  std::vector<std::unique_ptr<QpSolver>> solvers;
  solvers.push_back(makeQpSolver("proxqp", QpSettings{}));
#ifdef DCMWALK_HAVE_QPOASES
  solvers.push_back(makeQpSolver("qpoases", QpSettings{}));
#endif
  for (auto& s : solvers) s->setup(sizes);
  int active_total = 0;
  for (int trial = 0; trial < 100; ++trial) {
    QpProblem p;
    p.l.resize(sizes.n_in);
    p.u.resize(sizes.n_in);
    randomQp(p, sizes, rng);
    std::vector<Eigen::VectorXd> xs;
    for (auto& s : solvers) {
      QpProblem& q = s->problem();  // filled in place (same sizes)
      q.H = p.H, q.g = p.g, q.A = p.A, q.b = p.b, q.C = p.C, q.l = p.l, q.u = p.u;
      ASSERT_EQ(s->solve(), QpStatus::solved) << s->name() << " trial " << trial;
      EXPECT_LT(kktViolation(p, s->solution()), 1e-6) << s->name() << " trial " << trial;
      xs.push_back(s->solution());
    }
    for (size_t k = 1; k < xs.size(); ++k)
      EXPECT_LT((xs[k] - xs[0]).cwiseAbs().maxCoeff(), 1e-6) << solvers[k]->name() << " trial " << trial;
    const Eigen::VectorXd cx = p.C * xs[0];
    for (int i = 0; i < sizes.n_in; ++i)
      active_total += (std::abs(cx[i] - p.u[i]) < 1e-7 || std::abs(cx[i] - p.l[i]) < 1e-7);
  }
  EXPECT_GT(active_total, 50);  // the instances exercise the inequality constraints
}

TEST(QpSolver, WarmStartedSequenceMatchesColdSolves) {
  // A slowly varying sequence (like the ticks of a controller): warm-started and cold solvers agree.
  std::mt19937 rng(7);
  const QpSizes sizes{8, 2, 6};
  QpProblem base;
  base.l.resize(sizes.n_in);
  base.u.resize(sizes.n_in);
  randomQp(base, sizes, rng);
  for (const char* be : {"proxqp", "qpoases"}) {
#ifndef DCMWALK_HAVE_QPOASES
    if (std::string(be) == "qpoases") continue;
#endif
    QpSettings warm, cold;
    cold.warm_start = false;
    auto a = makeQpSolver(be, warm), c = makeQpSolver(be, cold);
    a->setup(sizes);
    c->setup(sizes);
    for (int k = 0; k < 30; ++k) {
      for (QpSolver* s : {a.get(), c.get()}) {
        QpProblem& q = s->problem();
        q = base;
        q.g += 0.1 * k * Eigen::VectorXd::Ones(sizes.n);
        ASSERT_EQ(s->solve(), QpStatus::solved) << be << " tick " << k;
      }
      EXPECT_LT((a->solution() - c->solution()).cwiseAbs().maxCoeff(), 1e-6) << be << " tick " << k;
      EXPECT_LT(kktViolation(a->problem(), a->solution()), 1e-6) << be << " tick " << k;
    }
  }
}

TEST(QpSolver, InfeasibleProblemIsReportedNotSolved) {
  for (const char* be : {"proxqp", "qpoases"}) {
#ifndef DCMWALK_HAVE_QPOASES
    if (std::string(be) == "qpoases") continue;
#endif
    auto s = makeQpSolver(be, QpSettings{});
    s->setup({2, 0, 2});
    QpProblem& q = s->problem();
    q.H.setIdentity();
    q.g.setZero();
    q.C << 1, 0, 1, 0;  // x0 >= 1 and x0 <= -1
    q.l << 1, -kInf;
    q.u << kInf, -1;
    EXPECT_NE(s->solve(), QpStatus::solved) << be;
    EXPECT_TRUE(s->solution().allFinite());
    // And it recovers on the next, feasible problem.
    q.l << -1, -kInf;
    q.u << kInf, 1;
    q.g << -3, 0;
    EXPECT_EQ(s->solve(), QpStatus::solved) << be;
    EXPECT_NEAR(s->solution()[0], 1.0, 1e-6) << be;
  }
}
