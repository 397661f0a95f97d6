// Tests of our structured DCM MPC with the polygon on every step of the horizon (constrain_horizon, issue 13):
// the active-set Riccati solver against ProxQP (tight tolerance) on recorded instances of a planned walk with
// push-like DCM offsets (constraints active on many ticks), against our exact first-step solver when only the
// first polygon can be active, and warm against cold starts.
#include <gtest/gtest.h>

#include <random>

#include "dcmwalk/simplified/dcm_mpc.hpp"
#include "dcmwalk/simplified/tests/mpc_instances.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;
using Eigen::Vector2d;
namespace mi = dcmwalk::simplified::testing;

namespace {
DcmMpcParams horizonParams(const std::string& backend) {
  DcmMpcParams p;  // N = 200, T = 10 ms, the default weights
  p.backend = backend;
  p.constrain_horizon = true;
  p.eps = 1e-10;
  p.max_iter = 10000;
  p.iteration_budget = 0;  // the exact solver (the budget: test_dcm_mpc_budget.cpp)
  return p;
}
int activeSteps(const DcmMpcIn& in, const DcmMpcOut& out) {
  int n = 0;
  for (int k = 0; k < out.W_r_plan.cols(); ++k) n += in.support[k].violation(out.W_r_plan.col(k)) > -1e-9;
  return n;
}
}  // namespace

TEST(DcmMpcHorizon, OursAgreesWithProxqpOnRecordedWalkTicksIncludingActiveConstraints) {
  mi::MpcScenario sc;
  sc.ticks = 90;  // ticks 50..69 carry the first push (+x)
  const DcmMpcParams po = horizonParams("ours");
  std::vector<DcmMpcIn> inst = mi::makeWalkInstances(po, sc);
  DcmMpc ours, prox;
  ours.initialize(po);
  prox.initialize(horizonParams("proxqp_sparse"));
  Vector2d r_prev = inst[0].W_xi_ref.col(0);
  int ticks_active = 0, ticks_r0_active = 0, ticks_free = 0, most_steps = 0;
  double worst_r = 0, worst_xi = 0;
  for (int k = 0; k < sc.ticks; ++k) {
    DcmMpcIn& in = inst[k];
    in.W_r_prev = r_prev;
    ours.setInput(in);
    prox.setInput(in);
    ASSERT_NE(ours.advance(), DcmStatus::fallback) << k;
    ASSERT_NE(prox.advance(), DcmStatus::fallback) << k;
    const DcmMpcOut &o = ours.output(), &x = prox.output();
    worst_r = std::max(worst_r, (o.W_r_plan - x.W_r_plan).cwiseAbs().maxCoeff());
    worst_xi = std::max(worst_xi, (o.W_xi_plan - x.W_xi_plan).cwiseAbs().maxCoeff());
    EXPECT_LT((o.W_r_plan - x.W_r_plan).cwiseAbs().maxCoeff(), 1e-6) << "tick " << k;
    EXPECT_LT((o.W_xi_plan - x.W_xi_plan).cwiseAbs().maxCoeff(), 1e-6) << "tick " << k;
    for (int j = 0; j < po.horizon; ++j) ASSERT_TRUE(in.support[j].contains(o.W_r_plan.col(j), 1e-9)) << k << " " << j;
    const int steps = activeSteps(in, o);
    EXPECT_EQ(o.status == DcmStatus::clamped, steps > 0) << k;
    ticks_active += steps > 0;
    ticks_free += steps == 0;
    ticks_r0_active += in.support[0].violation(o.W_r_zmp) > -1e-9;
    most_steps = std::max(most_steps, steps);
    r_prev = o.W_r_zmp;
  }
  RecordProperty("max_plan_diff_m", std::to_string(worst_r));
  EXPECT_GE(ticks_active, 30);
  EXPECT_GE(ticks_free, 10);
  EXPECT_GE(ticks_r0_active, 5);
  EXPECT_GE(most_steps, 5);  // several steps of the horizon on the polygon boundary at once
  std::printf("ours vs ProxQP over %d ticks: max |r diff| %.2e m, max |xi diff| %.2e m; %d ticks with an active "
              "polygon row (%d on r_0, up to %d steps at once), %d free\n",
              sc.ticks, worst_r, worst_xi, ticks_active, ticks_r0_active, most_steps, ticks_free);
}

TEST(DcmMpcHorizon, EqualsTheExactFirstStepSolverWhenOnlyTheFirstPolygonCanBind) {
  mi::MpcScenario sc;
  sc.ticks = 400;
  DcmMpcParams pf;
  pf.backend = "ours";
  const std::vector<DcmMpcIn> first = mi::makeWalkInstances(pf, sc);
  DcmMpc horizon, exact;
  horizon.initialize(horizonParams("ours"));
  exact.initialize(pf);
  DcmMpcIn hin = horizon.makeInput();
  const HalfPlanes big = HalfPlanes::box({-100, -100}, {100, 100});
  int clamped = 0;
  Vector2d r_prev = first[0].W_xi_ref.col(0);
  for (int k = 0; k < sc.ticks; ++k) {
    DcmMpcIn in = first[k];
    in.W_r_prev = r_prev;
    hin.omega = in.omega, hin.W_xi = in.W_xi, hin.W_r_prev = in.W_r_prev, hin.W_xi_ref = in.W_xi_ref;
    hin.support[0] = in.support[0];
    for (size_t j = 1; j < hin.support.size(); ++j) hin.support[j] = big;
    exact.setInput(in);
    horizon.setInput(hin);
    ASSERT_NE(exact.advance(), DcmStatus::fallback);
    ASSERT_NE(horizon.advance(), DcmStatus::fallback);
    clamped += exact.output().status == DcmStatus::clamped;
    EXPECT_EQ(horizon.output().status, exact.output().status) << k;
    EXPECT_LT((horizon.output().W_r_plan - exact.output().W_r_plan).cwiseAbs().maxCoeff(), 1e-9) << k;
    r_prev = exact.output().W_r_zmp;
  }
  EXPECT_GE(clamped, 30);
}

TEST(DcmMpcHorizon, WarmStartedAndColdStartedSolvesAgree) {
  mi::MpcScenario sc;
  sc.ticks = 240;
  sc.push_m = 0.08;
  const DcmMpcParams p = horizonParams("ours");
  std::vector<DcmMpcIn> inst = mi::makeWalkInstances(p, sc);
  DcmMpc warm, cold;
  warm.initialize(p);
  cold.initialize(p);
  Vector2d r_prev = inst[0].W_xi_ref.col(0);
  int compared = 0;
  for (int k = 0; k < sc.ticks; ++k) {
    inst[k].W_r_prev = r_prev;
    warm.setInput(inst[k]);
    ASSERT_NE(warm.advance(), DcmStatus::fallback) << k;
    r_prev = warm.output().W_r_zmp;
    if (k % 7 != 3) continue;
    cold.reset();
    cold.setInput(inst[k]);
    ASSERT_NE(cold.advance(), DcmStatus::fallback) << k;
    EXPECT_LT((cold.output().W_r_plan - warm.output().W_r_plan).cwiseAbs().maxCoeff(), 1e-9) << k;
    ++compared;
  }
  EXPECT_GT(compared, 30);
}
