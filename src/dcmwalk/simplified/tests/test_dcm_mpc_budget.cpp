// Tests of the iteration budget of our whole-horizon DCM MPC (constrain_horizon, dcm_controller.mpc.
// iteration_budget, issue 13): a tick that runs out of iterations answers with the exact solution of the problem
// with the polygon on r_0 only (the first-step MPC, checked against an independent solver), and a tick that does
// not is the whole-horizon optimum (checked against the exact solver); the iterations stay within the budget.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dcmwalk/simplified/dcm_mpc.hpp"
#include "dcmwalk/simplified/tests/mpc_instances.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;
using Eigen::Vector2d;
namespace mi = dcmwalk::simplified::testing;

namespace {
DcmMpcParams budgetParams(int budget) {
  DcmMpcParams p;  // N = 200, T = 10 ms, the default weights
  p.constrain_horizon = true;
  p.max_iter = 10000;
  p.iteration_budget = budget;
  return p;
}

/// The first-step MPC (polygon on r_0 only) on the same instance.
DcmMpcOut firstStepAnswer(const DcmMpcIn& in) {
  DcmMpcParams p;
  DcmMpc m;
  m.initialize(p);
  DcmMpcIn one = m.makeInput();
  one.omega = in.omega, one.W_xi = in.W_xi, one.W_r_prev = in.W_r_prev, one.W_xi_ref = in.W_xi_ref;
  one.support[0] = in.support[0];
  m.setInput(one);
  m.advance();
  return m.output();
}

bool insideEveryPolygon(const DcmMpcIn& in, const DcmMpcOut& o) {
  for (int k = 0; k < o.W_r_plan.cols(); ++k)
    if (!in.support[k].contains(o.W_r_plan.col(k), 1e-9)) return false;
  return true;
}
}  // namespace

TEST(DcmMpcBudget, ColdSolvesShortOfTheirIterationsAnswerWithTheFirstStepMpcAndReachTheOptimumWithEnough) {
  mi::MpcScenario sc;
  sc.ticks = 60;
  sc.push_m = 0.08;  // ticks 50-69 are pushed: many steps of the horizon on the polygon boundary
  std::vector<DcmMpcIn> inst = mi::makeWalkInstances(budgetParams(0), sc);
  const DcmMpcIn& in = inst[55];
  DcmMpc exact;
  exact.initialize(budgetParams(0));
  exact.setInput(in);
  ASSERT_EQ(exact.advance(), DcmStatus::clamped);
  const int needed = exact.output().iterations;
  ASSERT_GE(needed, 5);  // the instance needs several active-set changes from a cold start
  const DcmMpcOut first = firstStepAnswer(in);
  ASSERT_GT((first.W_r_plan - exact.output().W_r_plan).cwiseAbs().maxCoeff(), 1e-3);  // the two answers differ
  for (int b : {1, needed / 2, needed - 1, needed, needed + 5}) {
    DcmMpc m;  // a cold start every time
    m.initialize(budgetParams(b));
    m.setInput(in);
    ASSERT_NE(m.advance(), DcmStatus::fallback) << b;
    const DcmMpcOut& o = m.output();
    EXPECT_LE(o.iterations, b);
    EXPECT_EQ(o.truncated, b < needed) << b;
    const DcmMpcOut& want = b < needed ? first : exact.output();
    EXPECT_LT((o.W_r_plan - want.W_r_plan).cwiseAbs().maxCoeff(), 1e-12) << b;
    EXPECT_LT((o.W_xi_plan - want.W_xi_plan).cwiseAbs().maxCoeff(), 1e-12) << b;
    EXPECT_TRUE(in.support[0].contains(o.W_r_zmp, 1e-9)) << b;
  }
}

TEST(DcmMpcBudget, OnAPushedWalkATickIsTheHorizonOptimumOrWhenTruncatedTheFirstStepMpc) {
  mi::MpcScenario sc;
  sc.ticks = 300;
  sc.push_m = 0.08;
  std::vector<DcmMpcIn> inst = mi::makeWalkInstances(budgetParams(0), sc);
  const int budget = 20;  // the default
  ASSERT_EQ(DcmMpcParams().iteration_budget, budget);
  DcmMpc budgeted, exact;
  budgeted.initialize(budgetParams(budget));
  exact.initialize(budgetParams(0));
  Vector2d r_prev = inst[0].W_xi_ref.col(0);
  int truncated = 0, optimal = 0, last_push_end = -1, worst_lag = 0;
  for (int k = 0; k < sc.ticks; ++k) {
    DcmMpcIn& in = inst[k];
    in.W_r_prev = r_prev;  // the budgeted controller's own closed sequence
    budgeted.setInput(in);
    ASSERT_NE(budgeted.advance(), DcmStatus::fallback) << k;
    const DcmMpcOut& o = budgeted.output();
    EXPECT_LE(o.iterations, budget) << k;
    r_prev = o.W_r_zmp;
    if (sc.pushed(k)) last_push_end = k + 1;
    if (o.truncated) {
      ++truncated;
      if (!sc.pushed(k)) worst_lag = std::max(worst_lag, k + 1 - last_push_end);
      EXPECT_LT((o.W_r_plan - firstStepAnswer(in).W_r_plan).cwiseAbs().maxCoeff(), 1e-12) << k;
      EXPECT_TRUE(in.support[0].contains(o.W_r_zmp, 1e-9)) << k;
      continue;
    }
    ASSERT_TRUE(insideEveryPolygon(in, o)) << k;
    exact.reset();
    exact.setInput(in);
    ASSERT_NE(exact.advance(), DcmStatus::fallback) << k;
    EXPECT_LT((o.W_r_plan - exact.output().W_r_plan).cwiseAbs().maxCoeff(), 1e-6) << k;
    ++optimal;
  }
  EXPECT_GE(truncated, 3);  // the budget was exercised (on the pushed ticks)
  // After a push the iterate catches up within a bounded number of ticks (measured: 18).
  EXPECT_LE(worst_lag, 25);
  EXPECT_GE(optimal, 3 * sc.ticks / 4);
  std::printf("budget %d: %d of %d ticks truncated, the last %d ticks after a push ended; %d at the whole-horizon "
              "optimum\n", budget, truncated, sc.ticks, worst_lag, optimal);
}
