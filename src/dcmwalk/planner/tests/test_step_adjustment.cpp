// Tests of the step-adjustment replans (walking_plan.hpp: adjustStep, recoverySteps): the new plan starts where
// the references of the current one are (feet, CoM), or where the step adapter says (DCM, ZMP), the retargeted
// swing lands where and when asked, the later footsteps move with it, and a recovery plan ends at rest.
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "walk_fixture.hpp"

using namespace dcmwalk;
using namespace dcmwalk::planner;
using Eigen::Vector2d;

namespace {

using fixture::pose;
using fixture::walk;

/// Standing on feet 0.16 m apart (a plan to the pose the feet are at), and its sample at t = 0.5 s.
WalkingPlan standing(PlanSample& at_half_second) {
  WalkingPlan w = planWalk(PlannerParams(), FootGeometry(), pose(0, 0.08), pose(0, -0.08),
                           WalkCommand::goal(0.0, 0.0, 0.0));
  w.sample(0.5, at_half_second);
  return w;
}

/// A time in the middle of the swing of the second footstep.
double midSwing(const WalkingPlan& w, int k = 1) {
  const Footstep& s = w.footsteps()[k];
  return 0.5 * (s.t_liftoff + s.t_touchdown);
}

}  // namespace

TEST(AdjustStep, FeetAndComReferencesAreContinuousAtTheMergeAndTheSwingLandsWhereAndWhenAsked) {
  const WalkingPlan w = walk();
  const double t = midSwing(w);
  PlanSample a, b;
  w.sample(t, a);
  ASSERT_NE(a.phase, Phase::DoubleSupport);
  const Footstep& planned = w.footsteps()[a.step_index];
  StepAdjustment adj;
  adj.W_u = planned.pose.W_p.head<2>() + Vector2d(0.05, 0.06);
  adj.time_to_touchdown = 0.5 * (planned.t_touchdown - t) + 0.02;
  adj.W_zmp = a.W_zmp + Vector2d(0.0, 0.02);
  adj.W_xi = a.W_xi + Vector2d(0.02, 0.03);
  const WalkingPlan v = adjustStep(w, t, adj);
  v.sample(0.0, b);
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR((b.feet[f].W_p - a.feet[f].W_p).norm(), 0.0, 1e-12) << f;
    EXPECT_NEAR((b.feet[f].W_v - a.feet[f].W_v).norm(), 0.0, 1e-12) << f;
    EXPECT_NEAR(b.feet[f].yaw, a.feet[f].yaw, 1e-12) << f;
  }
  EXPECT_NEAR((b.W_p_com - a.W_p_com).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_xi - adj.W_xi).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_zmp - adj.W_zmp).norm(), 0.0, 1e-12);
  EXPECT_EQ(b.phase, a.phase);
  ASSERT_EQ(b.support.n, a.support.n);  // the stance foot, wherever the ZMP is held
  for (int i = 0; i < a.support.n; ++i) EXPECT_NEAR((b.support.W_v[i] - a.support.W_v[i]).norm(), 0.0, 1e-12);
  // The swing lands at W_u after time_to_touchdown, and the ZMP is held until then.
  const int f = static_cast<int>(planned.foot);
  PlanSample c;
  v.sample(adj.time_to_touchdown - 1e-6, c);
  EXPECT_FALSE(c.feet[f].in_contact);
  EXPECT_NEAR((c.W_zmp - adj.W_zmp).norm(), 0.0, 1e-9);
  v.sample(adj.time_to_touchdown + 1e-6, c);
  EXPECT_TRUE(c.feet[f].in_contact);
  EXPECT_NEAR((c.feet[f].W_p.head<2>() - adj.W_u).norm(), 0.0, 1e-9);
  EXPECT_NEAR(c.feet[f].W_p.z(), 0.0, 1e-9);
  // The foot references have no jump anywhere in the retargeted swing (1 ms samples, velocity-bounded steps).
  PlanSample p0, p1;
  for (double s = 0.0; s < adj.time_to_touchdown; s += 1e-3) {
    v.sample(s, p0);
    v.sample(s + 1e-3, p1);
    EXPECT_LT((p1.feet[f].W_p - p0.feet[f].W_p).norm(), 2e-3) << s;  // < 2 m/s
  }
  // The later footsteps move by the same displacement, with the same step durations.
  const Vector2d d = adj.W_u - planned.pose.W_p.head<2>();
  const int k = a.step_index;
  ASSERT_EQ(v.footsteps().size(), w.footsteps().size() - k);
  for (size_t j = 1; j < v.footsteps().size(); ++j) {
    EXPECT_NEAR((v.footsteps()[j].pose.W_p.head<2>() - w.footsteps()[k + j].pose.W_p.head<2>() - d).norm(), 0.0, 1e-12);
    EXPECT_NEAR(v.footsteps()[j].t_touchdown - v.footsteps()[j - 1].t_touchdown,
                w.footsteps()[k + j].t_touchdown - w.footsteps()[k + j - 1].t_touchdown, 1e-9);
  }
  // DCM and ZMP references continuous after the merge (C1 DCM: no ZMP jump at the touchdown).
  v.sample(adj.time_to_touchdown - 1e-7, p0);
  v.sample(adj.time_to_touchdown + 1e-7, p1);
  EXPECT_NEAR((p0.W_zmp - p1.W_zmp).norm(), 0.0, 1e-5);
}

TEST(AdjustStep, InDoubleSupportIsAPlanError) {
  const WalkingPlan w = walk();
  EXPECT_THROW(adjustStep(w, 0.2, StepAdjustment()), PlanError);
}

TEST(RecoverySteps, LandTheSwingFootAtTheTargetBringTheOtherBesideItAndEndAtRest) {
  PlanSample a;
  const WalkingPlan w = standing(a);
  RecoveryStep r;
  r.swing = Foot::Left;
  r.W_u = Vector2d(0.02, 0.18);
  r.W_xi = a.W_xi + Vector2d(0.0, 0.06);
  r.W_zmp = a.W_xi + Vector2d(0.0, 0.04);
  const WalkingPlan v = recoverySteps(w, 0.5, r);
  PlanSample b;
  v.sample(0.0, b);
  EXPECT_NEAR((b.W_xi - r.W_xi).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_zmp - r.W_zmp).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_p_com - a.W_p_com).norm(), 0.0, 1e-12);
  ASSERT_EQ(v.footsteps().size(), 2u);
  EXPECT_NEAR(v.footsteps()[0].t_liftoff, r.double_support, 1e-12);
  EXPECT_NEAR(v.footsteps()[0].t_touchdown - v.footsteps()[0].t_liftoff, r.swing_duration, 1e-12);
  v.sample(v.duration(), b);
  EXPECT_NEAR((b.feet[0].W_p.head<2>() - r.W_u).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.feet[1].W_p.head<2>() - Vector2d(0.02, 0.02)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.W_xi_dot.norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_p_com.head<2>() - b.W_xi).norm(), 0.0, 1e-5);
}

TEST(RecoverySteps, WithTheZmpHeldTheDcmRunsForwardAsTheLipWithThatZmpAndOneStepEndsOnTheStride) {
  // recovery_plan = hold (step_adjustment.recovery_plan): the plan's ZMP is W_zmp_ds through the double support
  // (up to the cubic's rounding of the exponential) and W_zmp_swing through the swing; the DCM at the lift-off and
  // at the touchdown is the LIP's closed form xi(t) = r + (xi0 - r) exp(omega t) with those ZMPs. With steps = 1
  // the plan has one footstep and comes to rest between the feet where they are after it. The CoM starts at W_com.
  PlanSample a;
  const WalkingPlan w = standing(a);
  RecoveryStep r;
  r.swing = Foot::Left;
  r.W_u = Vector2d(0.22, 0.06);
  r.W_xi = Vector2d(0.115, 0.0);
  r.W_zmp = Vector2d(0.1065, 0.0);
  r.W_zmp_ds = Vector2d(0.0965, 0.08);
  r.W_zmp_swing = Vector2d(0.0965, -0.054);
  r.W_com = Vector2d(0.056, 0.0);
  r.steps = 1;
  const WalkingPlan v = recoverySteps(w, 0.5, r);
  const double om = v.omega(), T_ds = r.double_support, T_sw = r.swing_duration;
  PlanSample b;
  v.sample(0.0, b);
  EXPECT_NEAR((b.W_xi - r.W_xi).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_p_com.head<2>() - r.W_com).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.W_zmp - r.W_zmp_ds).norm(), 0.0, 1e-9);
  ASSERT_EQ(v.footsteps().size(), 1u);
  const Vector2d xi_lo = r.W_zmp_ds + (r.W_xi - r.W_zmp_ds) * std::exp(om * T_ds);
  const Vector2d xi_td = r.W_zmp_swing + (xi_lo - r.W_zmp_swing) * std::exp(om * T_sw);
  Vector2d xi, xid;
  v.dcmAt(T_ds, xi, xid);
  EXPECT_NEAR((xi - xi_lo).norm(), 0.0, 1e-9);
  v.dcmAt(T_ds + T_sw, xi, xid);
  EXPECT_NEAR((xi - xi_td).norm(), 0.0, 1e-9);
  // In the double support the cubic's ZMP stays within 2 mm of the held one; in the swing it is the held one.
  for (double t = 0.0; t < T_ds; t += 0.005) {
    v.sample(t, b);
    EXPECT_LT((b.W_zmp - r.W_zmp_ds).norm(), 2e-3) << t;
  }
  v.sample(T_ds + 0.5 * T_sw, b);
  EXPECT_NEAR((b.W_zmp - r.W_zmp_swing).norm(), 0.0, 1e-12);
  v.sample(v.duration(), b);
  EXPECT_NEAR((b.feet[0].W_p.head<2>() - r.W_u).norm(), 0.0, 1e-12);
  EXPECT_NEAR((b.feet[1].W_p.head<2>() - Vector2d(0.0, -0.08)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(b.W_xi_dot.norm(), 0.0, 1e-12);
}

TEST(RecoverySteps, TheFinalDoubleSupportBringsTheDcmToRestInTheGivenTimeOrThePlannersWithout) {
  // RecoveryStep::final_double_support (step_adjustment.recovery_final_double_support): the DCM comes to rest that
  // long after the recovery foot's touchdown (the plan's last phase boundary), and is then at the middle of the foot
  // rectangles with zero velocity, while halfway through it still moves; NaN: planner.final_double_support_duration.
  PlanSample a;
  const WalkingPlan w = standing(a);
  RecoveryStep r;
  r.swing = Foot::Left;
  r.W_u = Vector2d(-0.15, 0.08);
  r.W_xi = Vector2d(-0.04, 0.0);
  r.W_zmp = Vector2d(-0.03, 0.0);
  r.W_zmp_ds = Vector2d(-0.03, -0.02);
  r.W_zmp_swing = Vector2d(-0.03, -0.05);
  r.steps = 1;
  const WalkingPlan v0 = recoverySteps(w, 0.5, r);
  r.final_double_support = 0.6;
  const WalkingPlan v = recoverySteps(w, 0.5, r);
  const double td = r.double_support + r.swing_duration;
  EXPECT_NEAR(v0.phaseStart(v0.numPhases()) - td, PlannerParams().final_double_support_duration, 1e-9);
  EXPECT_NEAR(v.phaseStart(v.numPhases()) - td, 0.6, 1e-9);
  PlanSample end;
  v.sample(v.duration(), end);
  const Vector2d mid = 0.5 * (v.rectangleCentre(Foot::Left, FootPose{end.feet[0].W_p, end.feet[0].yaw}) +
                              v.rectangleCentre(Foot::Right, FootPose{end.feet[1].W_p, end.feet[1].yaw}));
  Vector2d xi, xid;
  v.dcmAt(td + 0.6, xi, xid);
  EXPECT_NEAR((xi - mid).norm(), 0.0, 1e-9);
  EXPECT_NEAR(xid.norm(), 0.0, 1e-9);
  v.dcmAt(td + 0.3, xi, xid);
  EXPECT_GT(xid.norm(), 0.01);
  v0.dcmAt(td + 0.6, xi, xid);  // the planner's 1 s: still on its way
  EXPECT_GT((xi - mid).norm(), 1e-3);
}
