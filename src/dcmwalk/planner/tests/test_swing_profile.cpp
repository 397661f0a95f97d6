// planner.swing_profile (planner_params.hpp): the quintic time law of the swing foot's horizontal motion starts and
// ends with zero velocity and zero acceleration (the cubic's acceleration steps to 6 d / Th^2 at lift-off), lands
// on the same footsteps at the same times as the cubic, and its reported velocity is the derivative of its
// position (central differences); its peak acceleration is 10 sqrt(3) / 3 d / Th^2, 0.96 times the cubic's.
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/planner/walking_plan.hpp"

using namespace dcmwalk;
using namespace dcmwalk::planner;

namespace {

WalkingPlan fastPlan(const std::string& profile) {
  PlannerParams p;
  p.step_length_max = 0.34;
  p.step_duration_min = 0.45;
  p.step_duration_nominal = 0.5;
  p.double_support_ratio = 0.05;
  p.swing_horizontal_ratio = 1.0;
  p.swing_profile = profile;
  FootPose l, r;
  l.W_p = Eigen::Vector3d(0.0, 0.08, 0.0);
  r.W_p = Eigen::Vector3d(0.0, -0.08, 0.0);
  return planWalk(p, FootGeometry(), l, r, WalkCommand::velocity(0.45, 0.0, 4.0));
}

/// Horizontal acceleration of foot f at t by the second difference of the sampled position.
Eigen::Vector2d accelerationAt(const WalkingPlan& w, int f, double t, double h) {
  PlanSample a, s, b;
  w.sample(t - h, a);
  w.sample(t, s);
  w.sample(t + h, b);
  return (b.feet[f].W_p.head<2>() - 2.0 * s.feet[f].W_p.head<2>() + a.feet[f].W_p.head<2>()) / (h * h);
}

}  // namespace

TEST(SwingProfile, QuinticStartsAndEndsWithZeroAccelerationWhereTheCubicSteps) {
  const WalkingPlan q = fastPlan("quintic"), c = fastPlan("cubic");
  ASSERT_EQ(q.footsteps().size(), c.footsteps().size());
  const double h = 1e-4;
  int swings = 0;
  for (std::size_t k = 1; k + 1 < q.footsteps().size(); ++k) {
    const Footstep& st = q.footsteps()[k];
    const int f = static_cast<int>(st.foot);
    const double T = st.t_touchdown - st.t_liftoff;
    if (T < 0.3) continue;
    // The step's length d: where the foot was before this swing and where it lands.
    PlanSample before, after;
    q.sample(st.t_liftoff - 1e-3, before);
    q.sample(st.t_touchdown + 1e-3, after);
    const double d = (after.feet[f].W_p - before.feet[f].W_p).head<2>().norm();
    if (d < 0.1) continue;
    const double a_cubic = 6.0 * d / (T * T);
    // Just after lift-off and just before touchdown (inside the swing by 2 h): the quintic's acceleration is
    // O(d (2h / T)^1 / T^2) small, the cubic's is about its 6 d / T^2 step.
    for (double t : {st.t_liftoff + 2 * h, st.t_touchdown - 2 * h}) {
      EXPECT_LT(accelerationAt(q, f, t, h).norm(), 0.01 * a_cubic) << "t = " << t;
      EXPECT_GT(accelerationAt(c, f, t, h).norm(), 0.9 * a_cubic) << "t = " << t;
    }
    // The peak over the swing: 10 sqrt(3) / 3 d / T^2 at u = 1/2 -+ sqrt(3)/6.
    double peak = 0.0;
    for (double t = st.t_liftoff + 2 * h; t < st.t_touchdown - 2 * h; t += 1e-3)
      peak = std::max(peak, accelerationAt(q, f, t, h).norm());
    EXPECT_NEAR(peak, 10.0 * std::sqrt(3.0) / 3.0 * d / (T * T), 0.01 * a_cubic);
    ++swings;
  }
  EXPECT_GT(swings, 4);
}

TEST(SwingProfile, QuinticLandsOnTheCubicsFootstepsAndItsVelocityIsTheDerivativeOfItsPosition) {
  const WalkingPlan q = fastPlan("quintic"), c = fastPlan("cubic");
  ASSERT_EQ(q.footsteps().size(), c.footsteps().size());
  for (std::size_t k = 0; k < q.footsteps().size(); ++k) {
    EXPECT_LT((q.footsteps()[k].pose.W_p - c.footsteps()[k].pose.W_p).norm(), 1e-12) << k;
    EXPECT_DOUBLE_EQ(q.footsteps()[k].t_touchdown, c.footsteps()[k].t_touchdown) << k;
  }
  PlanSample s, a, b, sc;
  int checked = 0;
  for (double t = 0.0; t <= q.duration(); t += 0.0037) {
    q.sample(t, s);
    c.sample(t, sc);
    for (int f = 0; f < 2; ++f) {
      EXPECT_EQ(s.feet[f].in_contact, sc.feet[f].in_contact) << "t = " << t;
      if (s.feet[f].in_contact) {
        EXPECT_LT((s.feet[f].W_p - sc.feet[f].W_p).norm(), 1e-12) << "t = " << t;
        continue;
      }
      q.sample(t - 1e-6, a);
      q.sample(t + 1e-6, b);
      if (a.feet[f].in_contact || b.feet[f].in_contact) continue;
      EXPECT_LT(((b.feet[f].W_p - a.feet[f].W_p) / 2e-6 - s.feet[f].W_v).norm(), 1e-5) << "t = " << t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(SwingProfile, AnUnknownProfileIsRefusedNamingTheField) {
  PlannerParams p;
  p.swing_profile = "septic";
  try {
    validateParams(p, "planner");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.swing_profile"), std::string::npos) << e.what();
  }
}
