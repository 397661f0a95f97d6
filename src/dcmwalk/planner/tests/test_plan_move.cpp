// WalkingPlan::moveRigidly: a plan moved rigidly equals the plan of the same command from the moved feet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/planner/walking_plan.hpp"

using namespace dcmwalk;
using namespace dcmwalk::planner;

namespace {

FootPose footAt(double x, double y, double yaw) {
  FootPose p;
  p.W_p = Eigen::Vector3d(x, y, 0.0);
  p.yaw = yaw;
  return p;
}

FootPose moved(const FootPose& f, const Eigen::Vector2d& t, double yaw) {
  FootPose m = f;
  m.W_p.head<2>() = rotZ(yaw).topLeftCorner<2, 2>() * f.W_p.head<2>() + t;
  m.yaw = f.yaw + yaw;
  return m;
}

}  // namespace

// Two independent ways to the same plan: planning a velocity command (relative to the feet) from feet moved by
// a rigid motion, and moving the plan made from the unmoved feet. Every sampled signal must agree.
TEST(WalkingPlan, MovedRigidlyEqualsThePlanFromTheMovedFeet) {
  const PlannerParams p;
  const FootGeometry g;
  const FootPose l = footAt(0.3, 0.5, 0.2), r = footAt(0.31, 0.34, 0.2);
  const Eigen::Vector2d t(-1.2, 0.7);
  const double yaw = 0.9;
  for (const WalkCommand& c : {WalkCommand::velocity(0.2, 0.0, 6.0), WalkCommand::velocity(0.15, 0.3, 5.0)}) {
    WalkingPlan a = planWalk(p, g, l, r, c);
    a.moveRigidly(t, yaw);
    const WalkingPlan b = planWalk(p, g, moved(l, t, yaw), moved(r, t, yaw), c);
    ASSERT_EQ(a.footsteps().size(), b.footsteps().size());
    ASSERT_NEAR(a.duration(), b.duration(), 1e-9);
    for (size_t i = 0; i < a.footsteps().size(); ++i) {
      EXPECT_LT((a.footsteps()[i].pose.W_p - b.footsteps()[i].pose.W_p).norm(), 1e-9) << i;
      EXPECT_NEAR(a.footsteps()[i].pose.yaw, b.footsteps()[i].pose.yaw, 1e-9) << i;
    }
    PlanSample sa, sb;
    for (double tt = 0.0; tt <= a.duration(); tt += 0.01) {
      a.sample(tt, sa);
      b.sample(tt, sb);
      ASSERT_LT((sa.W_xi - sb.W_xi).norm(), 1e-9) << tt;
      ASSERT_LT((sa.W_xi_dot - sb.W_xi_dot).norm(), 1e-9) << tt;
      ASSERT_LT((sa.W_zmp - sb.W_zmp).norm(), 1e-9) << tt;
      ASSERT_LT((sa.W_p_com - sb.W_p_com).norm(), 1e-9) << tt;
      ASSERT_LT((sa.W_v_com - sb.W_v_com).norm(), 1e-9) << tt;
      ASSERT_NEAR(sa.heading, sb.heading, 1e-9) << tt;
      for (int f = 0; f < 2; ++f) {
        ASSERT_LT((sa.feet[f].W_p - sb.feet[f].W_p).norm(), 1e-9) << tt;
        ASSERT_LT((sa.feet[f].W_v - sb.feet[f].W_v).norm(), 1e-9) << tt;
        ASSERT_NEAR(sa.feet[f].yaw, sb.feet[f].yaw, 1e-9) << tt;
      }
      ASSERT_EQ(sa.phase, sb.phase) << tt;
      ASSERT_EQ(sa.support.n, sb.support.n) << tt;
      for (int i = 0; i < sa.support.n; ++i) {  // the same vertices (a hull may start at another one)
        double nearest = 1e9;
        for (int j = 0; j < sb.support.n; ++j) nearest = std::min(nearest, (sa.support.W_v[i] - sb.support.W_v[j]).norm());
        ASSERT_LT(nearest, 1e-9) << tt;
      }
    }
  }
}

// Moving by a motion and then by its inverse gives the plan back.
TEST(WalkingPlan, MovedRigidlyThereAndBackIsTheSamePlan) {
  WalkingPlan a = planWalk(PlannerParams(), FootGeometry(), footAt(0, 0.08, 0), footAt(0, -0.08, 0),
                           WalkCommand::velocity(0.2, 0.1, 4.0));
  const WalkingPlan b = a;
  const Eigen::Vector2d t(0.4, -0.2);
  const double yaw = -0.5;
  a.moveRigidly(t, yaw);
  a.moveRigidly(-(rotZ(-yaw).topLeftCorner<2, 2>() * t), -yaw);
  PlanSample sa, sb;
  for (double tt = 0.0; tt <= a.duration(); tt += 0.05) {
    a.sample(tt, sa);
    b.sample(tt, sb);
    ASSERT_LT((sa.W_xi - sb.W_xi).norm(), 1e-12) << tt;
    ASSERT_LT((sa.W_p_com - sb.W_p_com).norm(), 1e-12) << tt;
    ASSERT_LT((sa.feet[0].W_p - sb.feet[0].W_p).norm() + (sa.feet[1].W_p - sb.feet[1].W_p).norm(), 1e-12) << tt;
  }
}
