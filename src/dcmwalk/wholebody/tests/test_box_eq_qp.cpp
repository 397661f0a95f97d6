// The structured IK solver (box_eq_qp.hpp) against ProxQP on the QPs (19) recorded along walks.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "dcmwalk/qp/qp_solver.hpp"
#include "dcmwalk/wholebody/box_eq_qp.hpp"
#include "walk_reference.hpp"

using namespace dcmwalk;
using namespace dcmwalk::wholebody;

namespace {

const model::RobotModel& robot() {
  static model::RobotModel m(model::RobotConfig::load("icub_v2_5"));
  return m;
}

struct Recorded {
  Eigen::MatrixXd H, A;
  Eigen::VectorXd g, b, lo, hi;
};

// The QPs of the 10-step reference walk as WholeBodyIk builds them (ProxQP backend), one per tick.
std::vector<Recorded> recordWalk(const std::string& mode, double k_weight) {
  const model::RobotModel& m = robot();
  const auto st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  WholeBodyParams p;
  p.mode = mode;
  p.backend = "proxqp";
  p.angular_momentum_weight = k_weight;
  p.angular_momentum_gain = k_weight > 0 ? 1.0 : 0.0;
  WholeBodyIk ik;
  ik.initialize(p, m);
  WholeBodyIn in;
  in.W_H_B = st.W_H_B;
  in.s = st.s;
  in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
  std::vector<Recorded> out;
  model::Pose W_H_B = st.W_H_B;
  Eigen::VectorXd s = st.s;
  for (double t = 0.0; t < ref.duration(); t += p.dt) {
    in.W_H_B = W_H_B;
    in.s = s;
    ref.fill(t, in);
    ik.setInput(in);
    ik.advance();
    const qp::QpProblem& q = ik.qpProblem();
    out.push_back({q.H, q.A, q.g, q.b, q.l, q.u});
    if (mode == "position") {
      W_H_B = ik.output().W_H_B_des;
      s = ik.output().s_des;
    } else {
      model::integrate(W_H_B, s, ik.output().nu, p.dt);
    }
    in.s_dot = ik.output().s_dot_cmd;
  }
  return out;
}

// ProxQP, cold started, tight tolerance: the reference answer.
bool proxqp(const Recorded& r, Eigen::VectorXd& x) {
  const int n = static_cast<int>(r.H.rows()), nb = static_cast<int>(r.lo.size());
  qp::QpSettings s;
  s.eps_abs = 1e-10;
  s.warm_start = false;
  auto solver = qp::makeQpSolver("proxqp", s);
  solver->setup({n, static_cast<int>(r.A.rows()), nb});
  qp::QpProblem& p = solver->problem();
  p.H = r.H;
  p.g = r.g;
  p.A = r.A;
  p.b = r.b;
  p.C.setZero();
  for (int i = 0; i < nb; ++i) p.C(i, n - nb + i) = 1.0;
  p.l = r.lo;
  p.u = r.hi;
  if (solver->solve() != qp::QpStatus::solved) return false;
  x = solver->solution();
  return true;
}

}  // namespace

TEST(BoxEqQp, AgreesWithProxQpTo1e6OnRecordedWalkProblemsWithAndWithoutActiveBounds) {
  struct Case {
    const char* mode;
    double k_weight;
  };
  int compared = 0, with_active = 0, active_total = 0, declined = 0;
  double max_diff = 0, max_diff_active = 0;
  for (const Case c : {Case{"position", 0.0}, Case{"velocity", 0.0}, Case{"position", 10.0}}) {
    const std::vector<Recorded> problems = recordWalk(c.mode, c.k_weight);
    ASSERT_GT(problems.size(), 1000u);
    const int n = static_cast<int>(problems[0].H.rows()), nb = static_cast<int>(problems[0].lo.size());
    BoxEqQp ours, ours_tight;  // warm-started along the walk, as in WholeBodyIk
    ours.setup(n, static_cast<int>(problems[0].A.rows()), nb);
    ours_tight.setup(n, static_cast<int>(problems[0].A.rows()), nb);
    for (size_t k = 0; k < problems.size(); ++k) {
      const Recorded& r = problems[k];
      Eigen::VectorXd x_ref;
      ASSERT_TRUE(proxqp(r, x_ref)) << c.mode << " tick " << k;
      ASSERT_TRUE(ours.solve(r.H, r.g, r.A, r.b, r.lo, r.hi)) << c.mode << " tick " << k << ": " << ours.failure();
      const double d = (ours.x() - x_ref).cwiseAbs().maxCoeff();
      EXPECT_LT(d, 1e-6) << c.mode << " tick " << k;
      max_diff = std::max(max_diff, d);
      ++compared;
      // The same problem with bounds tightened to half of the solution's speed on every third moving joint
      // (below and above, alternately): a few bounds active, as near the joint limits.
      Recorded t = r;
      int moved = 0;
      for (int i = 0; i < nb; ++i) {
        const double v = x_ref[n - nb + i];
        if (std::abs(v) < 1e-3 || (moved++ % 3) != 0) continue;
        if (v > 0) t.hi[i] = 0.5 * v;
        else t.lo[i] = 0.5 * v;
      }
      Eigen::VectorXd x_tight;
      ASSERT_TRUE(proxqp(t, x_tight)) << c.mode << " tick " << k;
      // Ours may decline (then WholeBodyIk falls back to ProxQP); when it answers, the answer agrees.
      if (!ours_tight.solve(t.H, t.g, t.A, t.b, t.lo, t.hi)) {
        ++declined;
        if (declined <= 3)
          std::printf("[box_eq_qp] %s tight tick %zu declined: %s after %d iterations (rel. stationarity %.3g)\n",
                      c.mode, k, ours_tight.failure(), ours_tight.iterations(), ours_tight.lastStationarity());
        ours_tight.resetActiveSet();
        ++compared;
        continue;
      }
      const double dt = (ours_tight.x() - x_tight).cwiseAbs().maxCoeff();
      EXPECT_LT(dt, 1e-6) << c.mode << " tight tick " << k;
      max_diff_active = std::max(max_diff_active, dt);
      with_active += ours_tight.activeBounds() > 0;
      active_total += ours_tight.activeBounds();
      ++compared;
    }
  }
  std::printf("[box_eq_qp] %d problems: max |x - x_proxqp| %.3g (walk), %.3g (tightened bounds: %d with active "
              "bounds, %.2f active on average, %d declined)\n",
              compared, max_diff, max_diff_active, with_active, static_cast<double>(active_total) / std::max(1, with_active), declined);
  EXPECT_GT(with_active, compared / 4);
  // Measured: 559 of the 4203 tightened problems declined (a working set on the way lost rank; the PDAS update
  // has no ratio test), none of the walk's own. WholeBodyIk then solves the tick with ProxQP.
  EXPECT_LE(declined, 0.15 * (compared / 2));
}

TEST(BoxEqQp, RefusesARankDeficientEqualitySetInsteadOfAnsweringWrong) {
  // Two copies of one equality row: A loses rank, the range-space factorisation must fail (caller falls back).
  BoxEqQp q;
  q.setup(3, 2, 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3), A(2, 3);
  A << 1, 1, 0, 1, 1, 0;
  Eigen::VectorXd g = Eigen::VectorXd::Zero(3), b(2), lo(1), hi(1);
  b << 1, 2;  // inconsistent
  lo << -1;
  hi << 1;
  EXPECT_FALSE(q.solve(H, g, A, b, lo, hi));
}

TEST(BoxEqQp, SmallProblemMatchesTheHandSolution) {
  // min 1/2 |x|^2 - 2 x_2  s.t. x_0 + x_1 = 1,  -0.5 <= x_2 <= 0.5:  x = (0.5, 0.5, 0.5), bound x_2 <= 0.5 active
  // with multiplier r_2 = x_2 - 2 = -1.5 (<= 0 at an upper bound).
  BoxEqQp q;
  q.setup(3, 1, 1);
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(3, 3), A(1, 3);
  A << 1, 1, 0;
  Eigen::VectorXd g(3), b(1), lo(1), hi(1);
  g << 0, 0, -2;
  b << 1;
  lo << -0.5;
  hi << 0.5;
  ASSERT_TRUE(q.solve(H, g, A, b, lo, hi));
  EXPECT_NEAR(q.x()[0], 0.5, 1e-12);
  EXPECT_NEAR(q.x()[1], 0.5, 1e-12);
  EXPECT_NEAR(q.x()[2], 0.5, 1e-12);
  EXPECT_EQ(q.activeBounds(), 1);
  EXPECT_NEAR(q.lambda()[0], -0.5, 1e-12);
}
