// Tests of planner::delayLiftoff (liftoff_delay.hpp): the plan with a longer double support starts exactly where
// the current one is (no reference jumps), and after the new lift-off it is the current plan shifted in time by
// the delay (checked on the footstep times and, independently, on the sampled DCM, ZMP and feet).
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/planner/liftoff_delay.hpp"
#include "walk_fixture.hpp"

using namespace dcmwalk;
using namespace dcmwalk::planner;

using fixture::pose;
using fixture::walk;

TEST(DelayLiftoff, StartsWhereTheCurrentPlanIsAndIsTheCurrentPlanShiftedByTheDelayAfterTheLiftoff) {
  const WalkingPlan w = walk();
  const int k = 3;  // a double support in the middle of the walk
  const double t = w.footsteps()[k].t_liftoff - 0.005, delay = 0.08;
  PlanSample a, b;
  w.sample(t, a);
  ASSERT_EQ(a.phase, Phase::DoubleSupport);
  ASSERT_EQ(a.step_index, k);
  const WalkingPlan v = delayLiftoff(w, t, delay);
  v.sample(0.0, b);
  EXPECT_NEAR((b.W_xi - a.W_xi).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_xi_dot - a.W_xi_dot).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_zmp - a.W_zmp).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_p_com - a.W_p_com).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_v_com - a.W_v_com).norm(), 0.0, 1e-12);
  for (int f = 0; f < 2; ++f) EXPECT_NEAR((b.feet[f].W_p - a.feet[f].W_p).norm(), 0.0, 1e-12) << f;
  EXPECT_EQ(b.phase, Phase::DoubleSupport);
  // Footstep times: the same steps, each lift-off and touchdown `delay` later (plan time t -> 0).
  const int n = static_cast<int>(w.footsteps().size());
  ASSERT_EQ(static_cast<int>(v.footsteps().size()), n - k);
  for (int j = 0; j < n - k; ++j) {
    const Footstep &o = w.footsteps()[k + j], &s = v.footsteps()[j];
    EXPECT_EQ(s.foot, o.foot);
    EXPECT_NEAR((s.pose.W_p - o.pose.W_p).norm(), 0.0, 1e-12) << j;
    EXPECT_NEAR(s.t_liftoff, o.t_liftoff - t + delay, 1e-9) << j;
    EXPECT_NEAR(s.t_touchdown, o.t_touchdown - t + delay, 1e-9) << j;
  }
  // Sampled: from the new lift-off on, the DCM, ZMP and feet are the current plan's `delay` earlier (the CoM,
  // integrated through a different double support, converges to it).
  PlanSample c, d;
  for (double s = v.footsteps()[0].t_liftoff + 1e-6; s < v.duration() - 0.5; s += 0.013) {
    v.sample(s, c);
    w.sample(s + t - delay, d);
    ASSERT_EQ(c.phase, d.phase) << s;
    EXPECT_NEAR((c.W_xi - d.W_xi).norm(), 0.0, 1e-9) << s;
    EXPECT_NEAR((c.W_zmp - d.W_zmp).norm(), 0.0, 1e-9) << s;
    for (int f = 0; f < 2; ++f) EXPECT_NEAR((c.feet[f].W_p - d.feet[f].W_p).norm(), 0.0, 1e-9) << s;
  }
  // No jump in the extended double support: the ZMP reference moves less than 2 mm per ms (2 m/s), and the
  // feet stay in contact until the new lift-off.
  PlanSample p0, p1;
  for (double s = 0.0; s < v.footsteps()[0].t_liftoff + 0.05; s += 1e-3) {
    v.sample(s, p0);
    v.sample(s + 1e-3, p1);
    EXPECT_LT((p1.W_zmp - p0.W_zmp).norm(), 2e-3) << s;
    EXPECT_LT((p1.W_p_com - p0.W_p_com).norm(), 1e-3) << s;
    if (s + 1e-3 < v.footsteps()[0].t_liftoff) EXPECT_TRUE(p1.feet[0].in_contact && p1.feet[1].in_contact) << s;
  }
}

TEST(DelayLiftoff, InSingleSupportOrWithoutAPositiveDelayIsAPlanError) {
  const WalkingPlan w = walk();
  const Footstep& s = w.footsteps()[2];
  EXPECT_THROW(delayLiftoff(w, 0.5 * (s.t_liftoff + s.t_touchdown), 0.04), PlanError);
  EXPECT_THROW(delayLiftoff(w, s.t_liftoff - 0.01, 0.0), PlanError);
  EXPECT_THROW(delayLiftoff(w, w.duration(), 0.04), PlanError);  // the final double support: no next footstep
}
