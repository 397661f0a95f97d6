// The speed ramp of a velocity command (planner.speed_ramp_time, speed_ramp.hpp): the reference keeps the
// command's distance and turn, rises from rest as the linear ramp (the staircase's integral), and the first
// footstep of a walk from rest is shorter with it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dcmwalk/planner/footstep_planner.hpp"
#include "dcmwalk/planner/speed_ramp.hpp"
#include "dcmwalk/planner/walking_plan.hpp"

using namespace dcmwalk::planner;

TEST(SpeedRamp, StaircaseKeepsDistanceAndTurnAndLastsTheRampLonger) {
  for (bool from_rest : {true, false}) {
    std::vector<SpeedLevel> segs;
    const double v = 0.45, w = 0.2, T = 8.0, Tr = 2.0;
    speedRampSegments(Tr, v, w, T, from_rest, segs);
    double d = 0.0, a = 0.0, t = 0.0;
    for (const auto& s : segs) {
      d += s.v * s.T;
      a += s.w * s.T;
      t += s.T;
      EXPECT_LE(s.v, v + 1e-12);
    }
    EXPECT_NEAR(d, v * T, 1e-12);
    EXPECT_NEAR(a, w * T, 1e-12);
    EXPECT_NEAR(t, T + (from_rest ? Tr : 0.5 * Tr), 1e-12);
  }
  std::vector<SpeedLevel> off;
  speedRampSegments(0.0, 0.3, 0.0, 5.0, true, off);  // the off switch: the command as it is
  ASSERT_EQ(off.size(), 1u);
  EXPECT_EQ(off[0].v, 0.3);
  EXPECT_EQ(off[0].T, 5.0);
}

TEST(SpeedRamp, UnicycleFromRestFollowsTheLinearRampAndEndsWhereTheCommandEnds) {
  PlannerParams p, q;
  q.speed_ramp_time = 2.0;
  const WalkCommand c = WalkCommand::velocity(0.2, 0.0, 6.0);
  std::vector<UnicycleSample> u0, u1;
  integrateUnicycle(p, 0.0, 0.0, 0.0, c, u0, true);
  integrateUnicycle(q, 0.0, 0.0, 0.0, c, u1, true);
  EXPECT_NEAR(u1.back().x, u0.back().x, 1e-3);  // the same distance
  EXPECT_NEAR(u1.back().y, 0.0, 1e-9);
  EXPECT_NEAR(u1.back().t - u0.back().t, 2.0, 0.011);  // the ramp time longer (unicycle_dt resolution)
  // The reference at the end of the rise is at v Tr / 2 = 0.2 m; the unicycle lags it by ~v / K (its gain).
  const int k = static_cast<int>(std::lround(2.0 / q.unicycle_dt));
  EXPECT_NEAR(u1[k].x, 0.2, 0.2 / q.unicycle_gain + 0.01);
  EXPECT_LT(u1[k].x, u0[k].x - 0.1);
}

TEST(SpeedRamp, FirstStepFromRestIsShorterAndAReplanDoesNotRiseAgain) {
  PlannerParams p;
  p.step_length_max = 0.34;
  p.step_duration_min = 0.5;
  FootGeometry g;
  FootPose l, r;
  l.W_p = Eigen::Vector3d(0.0, 0.08, 0.0);
  r.W_p = Eigen::Vector3d(0.0, -0.08, 0.0);
  const WalkCommand c = WalkCommand::velocity(0.4, 0.0, 10.0);
  const WalkingPlan off = planWalk(p, g, l, r, c);
  p.speed_ramp_time = 2.0;
  const WalkingPlan on = planWalk(p, g, l, r, c);
  ASSERT_FALSE(on.footsteps().empty());
  EXPECT_LT(on.footsteps()[0].pose.W_p.x(), off.footsteps()[0].pose.W_p.x() - 0.05);
  EXPECT_NEAR(on.footsteps().back().pose.W_p.x(), off.footsteps().back().pose.W_p.x(), 0.01);  // same distance
  // A replan while walking at speed: its steps go on at the commanded length (no second rise from rest).
  const double t = 6.0;
  const WalkingPlan re = replan(on, t, c);
  const auto& s = re.footsteps();
  ASSERT_GE(s.size(), 4u);
  EXPECT_GT(std::abs(s[3].pose.W_p.x() - s[2].pose.W_p.x()), 0.15);
}
