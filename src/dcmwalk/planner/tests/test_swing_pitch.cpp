// The swing foot's toe-down pitch (planner.swing_pitch_ratio, walking_plan.cpp swingPitch): while the foot rises the
// toe keeps (1 - ratio) of the sole's height above the ground, the foot is flat again before touchdown, and the
// sampled angular velocity is the derivative of the sampled orientation.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dcmwalk/planner/walking_plan.hpp"

using namespace dcmwalk::planner;

namespace {
WalkingPlan planned(double ratio) {
  PlannerParams p;
  p.swing_height = 0.05;
  p.swing_pitch_ratio = ratio;
  FootGeometry g;
  g.length = 0.16;
  g.width = 0.072;
  g.offset_x = 0.0265;
  FootPose l, r;
  l.W_p = Eigen::Vector3d(0.0, 0.08, 0.0);
  r.W_p = Eigen::Vector3d(0.0, -0.08, 0.0);
  return planWalk(p, g, l, r, WalkCommand::velocity(0.2, 0.0, 4.0));
}
}  // namespace

TEST(SwingPitch, ToeKeepsItsShareOfTheSoleHeightFootIsFlatAtTouchdownAndOmegaIsTheDerivative) {
  const double ratio = 0.5, l_toe = 0.0265 + 0.08;
  const WalkingPlan plan = planned(ratio);
  PlanSample a, b, c;
  double pitch_max = 0.0;
  for (double t = 0.0; t < plan.duration(); t += 0.005) {
    plan.sample(t, b);
    for (int f = 0; f < 2; ++f) {
      const FootSample& s = b.feet[f];
      const Eigen::Vector3d x = s.W_R.col(0);  // the sole's forward axis
      const double pitch = std::asin(std::clamp(-x.z(), -1.0, 1.0));
      pitch_max = std::max(pitch_max, pitch);
      EXPECT_GE(pitch, -1e-12) << "t = " << t;   // toe down only
      const double toe_z = s.W_p.z() + l_toe * x.z();
      EXPECT_GE(toe_z, (1.0 - ratio) * s.W_p.z() - 1e-9) << "t = " << t;  // the toe keeps its share
      if (s.in_contact) EXPECT_NEAR(pitch, 0.0, 1e-12) << "t = " << t;   // flat on the ground
      const double e = 1e-6;
      plan.sample(t - e, a);
      plan.sample(t + e, c);
      if (a.feet[f].in_contact != c.feet[f].in_contact || t < e) continue;
      const Eigen::Matrix3d dR = (c.feet[f].W_R - a.feet[f].W_R) / (2 * e);
      const Eigen::Matrix3d W = dR * s.W_R.transpose();  // [omega]x
      // 1e-4: the pitch is C1, not C2, at the apex and where it is flat again; the central difference across
      // such a point errs by e |jump of the pitch acceleration| / 4, about 3e-5 rad/s here (elsewhere ~1e-9).
      EXPECT_NEAR(W(2, 1), s.W_omega.x(), 1e-4) << "t = " << t;
      EXPECT_NEAR(W(0, 2), s.W_omega.y(), 1e-4) << "t = " << t;
      EXPECT_NEAR(W(1, 0), s.W_omega.z(), 1e-4) << "t = " << t;
    }
  }
  EXPECT_NEAR(pitch_max, std::asin(ratio * 0.05 / l_toe), 2e-3);  // at the apex
  const WalkingPlan flat = planned(0.0);  // the off switch: a flat swing foot
  for (double t = 0.0; t < flat.duration(); t += 0.01) {
    flat.sample(t, b);
    for (int f = 0; f < 2; ++f) EXPECT_NEAR(b.feet[f].W_R(2, 0), 0.0, 1e-12);
  }
}
