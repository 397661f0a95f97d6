#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/planner/walking_plan.hpp"

using namespace dcmwalk;
using namespace dcmwalk::planner;

namespace {

FootPose pose(double x, double y, double yaw = 0.0) {
  FootPose p;
  p.W_p = Eigen::Vector3d(x, y, 0.0);
  p.yaw = yaw;
  return p;
}

WalkingPlan plan(const WalkCommand& c, const PlannerParams& p = PlannerParams()) {
  return planWalk(p, FootGeometry(), pose(0, 0.08), pose(0, -0.08), c);
}

void expectStepsWithinLimits(const WalkingPlan& w) {
  const PlannerParams& p = w.params();
  FootPose feet[2] = {pose(0, 0.08), pose(0, -0.08)};
  double t_prev_td = -1.0;
  for (const Footstep& s : w.footsteps()) {
    const FootPose& st = feet[static_cast<int>(other(s.foot))];
    const Eigen::Vector2d d = s.pose.W_p.head<2>() - st.W_p.head<2>();
    const double side = s.foot == Foot::Left ? 1.0 : -1.0;
    const double lateral = side * (-std::sin(st.yaw) * d.x() + std::cos(st.yaw) * d.y());
    EXPECT_LE(d.norm(), p.step_length_max + 1e-9);
    EXPECT_GE(lateral, p.step_width_min - 1e-9);
    EXPECT_LE(std::abs(wrapAngle(s.pose.yaw - st.yaw)), p.stepYawMax() + 1e-9);
    if (t_prev_td >= 0.0) {
      const double T = s.t_touchdown - t_prev_td;
      EXPECT_GE(T, p.step_duration_min - 1e-9);
      EXPECT_LE(T, p.step_duration_max + 1e-9);
    }
    EXPECT_TRUE(s.pose.W_p.allFinite());
    t_prev_td = s.t_touchdown;
    feet[static_cast<int>(s.foot)] = s.pose;
  }
}

void expectZmpInsideSupport(const WalkingPlan& w) {
  PlanSample s;
  double worst = 1.0;
  for (double t = 0.0; t <= w.duration(); t += 0.01) {
    w.sample(t, s);
    worst = std::min(worst, s.support.margin(s.W_zmp));
  }
  EXPECT_GE(worst, -1e-9);
}

}  // namespace

TEST(Footsteps, StraightWalk3mRespectsEveryLimit) {
  const WalkingPlan w = plan(WalkCommand::goal(3.0, 0.0, 0.0));
  ASSERT_GT(w.footsteps().size(), 10u);
  expectStepsWithinLimits(w);
  const auto& st = w.footsteps();
  EXPECT_NEAR(st.back().pose.W_p.x(), 3.0, 1e-3);
  EXPECT_NEAR(st[st.size() - 2].pose.W_p.x(), 3.0, 1e-3);
}

TEST(Footsteps, Arc1mRadius90degRespectsEveryLimit) {
  const double v = 0.15, wz = v / 1.0;
  const WalkingPlan w = plan(WalkCommand::velocity(v, wz, (M_PI / 2) / wz));
  expectStepsWithinLimits(w);
  const Footstep& last = w.footsteps().back();
  EXPECT_NEAR(wrapAngle(last.pose.yaw), M_PI / 2, 1e-3);
  const Eigen::Vector2d mid = 0.5 * (w.footsteps().back().pose.W_p + w.footsteps()[w.footsteps().size() - 2].pose.W_p).head<2>();
  EXPECT_NEAR(mid.x(), 1.0, 2e-3);
  EXPECT_NEAR(mid.y(), 1.0, 2e-3);
}

TEST(Footsteps, TurnInPlace90degRespectsEveryLimit) {
  const WalkingPlan w = plan(WalkCommand::goal(0.0, 0.0, M_PI / 2));
  expectStepsWithinLimits(w);
  EXPECT_NEAR(wrapAngle(w.footsteps().back().pose.yaw), M_PI / 2, 1e-3);
}

TEST(Footsteps, FastGait30cm05sCanBePlanned) {
  PlannerParams p;
  p.step_length_max = 0.30;
  p.step_duration_min = 0.5;
  p.step_duration_max = 0.6;
  p.step_duration_nominal = 0.5;
  p.nominal_speed = 0.45;
  const WalkingPlan w = plan(WalkCommand::velocity(0.45, 0.0, 5.0), p);
  expectStepsWithinLimits(w);
  expectZmpInsideSupport(w);
}

TEST(Footsteps, Walking06mpsCanBePlanned) {
  PlannerParams p;
  p.step_length_max = 0.40;
  p.step_duration_min = 0.5;
  p.step_duration_max = 0.6;
  p.step_duration_nominal = 0.5;
  const WalkingPlan w = plan(WalkCommand::velocity(0.6, 0.0, 4.0), p);
  expectStepsWithinLimits(w);
}

TEST(Dcm, IsC1AtEveryPhaseBoundary) {
  for (const WalkCommand& c : {WalkCommand::goal(1.0, 0.0, 0.0), WalkCommand::velocity(0.15, 0.15, 4.0)}) {
    const WalkingPlan w = plan(c);
    ASSERT_GE(w.numPhases(), 3);
    for (int i = 1; i <= w.numPhases(); ++i) {
      const double tb = w.phaseStart(i), e = 1e-11;
      Eigen::Vector2d x0, v0, x1, v1;
      w.dcmAt(tb - e, x0, v0);
      w.dcmAt(tb + e, x1, v1);
      EXPECT_LT((x1 - x0).norm(), 1e-9) << "boundary " << i << " t=" << tb;
      EXPECT_LT((v1 - v0).norm(), 1e-9) << "boundary " << i << " t=" << tb;
    }
  }
}

TEST(Dcm, VelocityMatchesFiniteDifference) {
  const WalkingPlan w = plan(WalkCommand::goal(1.0, 0.2, 0.3));
  const double h = 1e-6;
  for (double t = 0.005; t < w.duration(); t += 0.0731) {
    Eigen::Vector2d xa, va, xb, vb, x, v;
    w.dcmAt(t - h, xa, va);
    w.dcmAt(t + h, xb, vb);
    w.dcmAt(t, x, v);
    EXPECT_LT(((xb - xa) / (2 * h) - v).norm(), 1e-5);
  }
}

TEST(Zmp, InsideSupportPolygonAtEvery10ms) {
  expectZmpInsideSupport(plan(WalkCommand::goal(3.0, 0.0, 0.0)));
  expectZmpInsideSupport(plan(WalkCommand::velocity(0.15, 0.15, M_PI / 2 / 0.15)));
  expectZmpInsideSupport(plan(WalkCommand::goal(0.0, 0.0, M_PI / 2)));
}

TEST(Com, SatisfiesLipRelationByFiniteDifferences) {
  const WalkingPlan w = plan(WalkCommand::goal(1.0, 0.0, 0.0));
  PlanSample a, b, s;
  const double h = 1e-6, om = w.omega();
  for (double t = 0.003; t < w.duration(); t += 0.0137) {
    w.sample(t - h, a);
    w.sample(t + h, b);
    w.sample(t, s);
    const Eigen::Vector2d fd = (b.W_p_com - a.W_p_com).head<2>() / (2 * h);
    EXPECT_LT((fd + om * (s.W_p_com.head<2>() - s.W_xi)).norm(), 1e-5) << t;
    EXPECT_LT((fd - s.W_v_com.head<2>()).norm(), 1e-5) << t;
    EXPECT_NEAR(s.W_p_com.z(), 0.53, 1e-12);
  }
}

TEST(Com, ClosedFormMatchesFineIntegration) {
  const WalkingPlan w = plan(WalkCommand::velocity(0.15, 0.1, 3.0));
  PlanSample s;
  w.sample(0.0, s);
  Eigen::Vector2d com = s.W_p_com.head<2>();
  const double dt = 1e-4, om = w.omega();
  for (double t = 0.0; t < w.duration() - dt / 2; t += dt) {  // RK2 on com_dot = -omega (com - xi)
    Eigen::Vector2d xi, xid, xim, xidm;
    w.dcmAt(t, xi, xid);
    w.dcmAt(t + dt / 2, xim, xidm);
    const Eigen::Vector2d cm = com - 0.5 * dt * om * (com - xi);
    com -= dt * om * (cm - xim);
  }
  w.sample(w.duration(), s);
  EXPECT_LT((com - s.W_p_com.head<2>()).norm(), 1e-6);
}

TEST(Walk, EndsAtRestWithDcmOverMiddleOfFinalFeet) {
  const WalkingPlan w = plan(WalkCommand::goal(1.0, 0.5, 0.5));
  PlanSample s;
  w.sample(w.duration(), s);
  EXPECT_LT(s.W_xi_dot.norm(), 1e-12);
  const Eigen::Vector2d mid = 0.5 * (w.rectangleCentre(Foot::Left, w.footsteps().back().foot == Foot::Left ? w.footsteps().back().pose : w.footsteps()[w.footsteps().size() - 2].pose) +
                                     w.rectangleCentre(Foot::Right, w.footsteps().back().foot == Foot::Right ? w.footsteps().back().pose : w.footsteps()[w.footsteps().size() - 2].pose));
  EXPECT_LT((s.W_xi - mid).norm(), 1e-12);
  EXPECT_LT((s.W_zmp - mid).norm(), 1e-12);
  EXPECT_LT((s.W_p_com.head<2>() - mid).norm(), 1e-5);  // the CoM has settled too
  EXPECT_LT(s.W_v_com.norm(), 1e-4);
  Eigen::Vector2d xi, xid;
  w.dcmAt(w.phaseStart(w.numPhases()), xi, xid);  // DCM at rest from the end of the final double support
  EXPECT_LT((xi - mid).norm(), 1e-12);
  EXPECT_LT(xid.norm(), 1e-12);
  w.sample(0.0, s);
  EXPECT_LT(s.W_xi_dot.norm(), 1e-12);  // and starts at rest
  EXPECT_TRUE(s.feet[0].in_contact && s.feet[1].in_contact);
}

TEST(Feet, FootInContactNeverMoves) {
  const WalkingPlan w = plan(WalkCommand::velocity(0.15, 0.1, 3.0));
  PlanSample prev, s;
  w.sample(0.0, prev);
  for (double t = 0.001; t <= w.duration(); t += 0.001) {
    w.sample(t, s);
    for (int f = 0; f < 2; ++f) {
      if (s.feet[f].in_contact && prev.feet[f].in_contact) {
        EXPECT_EQ(s.feet[f].W_p, prev.feet[f].W_p);
        EXPECT_EQ(s.feet[f].W_R, prev.feet[f].W_R);
        EXPECT_EQ(s.feet[f].W_v.norm(), 0.0);
      }
      if (!s.feet[f].in_contact) {
        EXPECT_GT(s.feet[f].W_p.z(), -1e-12);
      }
    }
    prev = s;
  }
}

TEST(Feet, SwingApexHeightEqualsSwingHeightAndVelocityMatchesFiniteDifference) {
  const WalkingPlan w = plan(WalkCommand::velocity(0.15, 0.0, 2.0));
  const Footstep& st = w.footsteps()[1];
  const int f = static_cast<int>(st.foot);
  PlanSample s, a, b;
  const double ta = st.t_liftoff + w.params().swing_apex_ratio * (st.t_touchdown - st.t_liftoff);
  w.sample(ta, s);
  EXPECT_NEAR(s.feet[f].W_p.z(), w.params().swing_height, 1e-12);
  double zmax = 0.0;
  for (double t = st.t_liftoff; t < st.t_touchdown; t += 0.001) {
    w.sample(t, s);
    zmax = std::max(zmax, s.feet[f].W_p.z());
    w.sample(t - 1e-6, a);
    w.sample(t + 1e-6, b);
    if (t > st.t_liftoff + 1e-3) EXPECT_LT(((b.feet[f].W_p - a.feet[f].W_p) / 2e-6 - s.feet[f].W_v).norm(), 1e-5);
  }
  EXPECT_NEAR(zmax, w.params().swing_height, 1e-6);
}

TEST(Replan, KeepsDcmComAndFeetContinuousAtMergePoint) {
  const WalkingPlan w = plan(WalkCommand::velocity(0.15, 0.0, 6.0));
  for (double t : {0.5, 2.13, 2.9, 3.55}) {
    const WalkingPlan r = replan(w, t, WalkCommand::velocity(0.1, 0.2, 3.0));
    PlanSample a, b;
    w.sample(t, a);
    r.sample(0.0, b);
    EXPECT_LT((a.W_xi - b.W_xi).norm(), 1e-9) << t;
    EXPECT_LT((a.W_xi_dot - b.W_xi_dot).norm(), 1e-9) << t;
    EXPECT_LT((a.W_p_com - b.W_p_com).norm(), 1e-9) << t;
    for (int f = 0; f < 2; ++f) {
      EXPECT_LT((a.feet[f].W_p - b.feet[f].W_p).norm(), 1e-9) << t;
      EXPECT_EQ(a.feet[f].in_contact, b.feet[f].in_contact) << t;
    }
    EXPECT_EQ(a.phase, b.phase) << t;
    for (int i = 1; i <= r.numPhases(); ++i) {
      Eigen::Vector2d x0, v0, x1, v1;
      r.dcmAt(r.phaseStart(i) - 1e-11, x0, v0);
      r.dcmAt(r.phaseStart(i) + 1e-11, x1, v1);
      EXPECT_LT((x1 - x0).norm() + (v1 - v0).norm(), 1e-9);
    }
    expectZmpInsideSupport(r);
  }
}

TEST(BadInput, StepDurationMinAboveMaxThrowsNamingBothFields) {
  PlannerParams p;
  p.step_duration_min = 0.8;
  try {
    validateParams(p, "planner");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("step_duration_min"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("step_duration_max"), std::string::npos);
  }
}

TEST(BadInput, StepLengthBelowWidthThrowsNamingTheField) {
  PlannerParams p;
  p.step_length_max = 0.12;
  try {
    plan(WalkCommand::goal(1, 0, 0), p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("step_length_max"), std::string::npos);
  }
}

TEST(BadInput, NanGoalThrowsNamingTheField) {
  try {
    plan(WalkCommand::goal(NAN, 0, 0));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("command.goal_x"), std::string::npos);
  }
}

TEST(BadInput, SpeedAboveStepLimitsThrowsPlanErrorNamingTheField) {
  try {
    plan(WalkCommand::velocity(0.5, 0.0, 2.0));
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("command.v"), std::string::npos);
  }
  EXPECT_THROW(plan(WalkCommand::velocity(0.1, 2.0, 2.0)), PlanError);
  PlannerParams p;
  p.step_width_min = 0.2;
  EXPECT_THROW(validateParams(p, "planner"), ConfigError);
}

TEST(Support, HalfplanesAgreeWithMarginAndPolygonIsCcwConvex) {
  const WalkingPlan w = plan(WalkCommand::velocity(0.15, 0.1, 2.0));
  SupportPolygon poly;
  Eigen::Matrix<double, 8, 2> A;
  Eigen::Matrix<double, 8, 1> b;
  for (double t = 0.0; t < w.duration(); t += 0.05) {
    w.supportAt(t, poly);
    ASSERT_GE(poly.n, 4);
    for (int i = 0; i < poly.n; ++i) {
      const Eigen::Vector2d e0 = poly.W_v[(i + 1) % poly.n] - poly.W_v[i];
      const Eigen::Vector2d e1 = poly.W_v[(i + 2) % poly.n] - poly.W_v[(i + 1) % poly.n];
      EXPECT_GT(e0.x() * e1.y() - e0.y() * e1.x(), 0.0);
    }
    poly.halfplanes(A, b);
    PlanSample s;
    w.sample(t, s);
    const bool inside = ((A * s.W_zmp - b).array() <= 1e-12).all();
    EXPECT_EQ(inside, poly.margin(s.W_zmp) >= -1e-12);
  }
}
