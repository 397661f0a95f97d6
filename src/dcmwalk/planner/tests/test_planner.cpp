#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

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

/// A gait: step length limit, nominal and minimum width [m], shortest, nominal and longest step [s].
PlannerParams gait(double length_max, double width_nominal, double width_min, double t_min, double t_nominal,
                   double t_max) {
  PlannerParams p;
  p.step_length_max = length_max;
  p.step_width_nominal = width_nominal;
  p.step_width_min = width_min;
  p.step_duration_min = t_min;
  p.step_duration_nominal = t_nominal;
  p.step_duration_max = t_max;
  return p;
}

/// Checks every step of `steps` from the feet (left, right) against the planner's length, width and yaw limits;
/// returns the feet (left, right) after the last step.
std::pair<FootPose, FootPose> expectFootstepsWithinLimits(const PlannerParams& p, const std::vector<Footstep>& steps,
                                                          const FootPose& left, const FootPose& right) {
  FootPose feet[2] = {left, right};
  for (const Footstep& s : steps) {
    const FootPose& st = feet[static_cast<int>(other(s.foot))];
    const Eigen::Vector2d d = s.pose.W_p.head<2>() - st.W_p.head<2>();
    const double side = s.foot == Foot::Left ? 1.0 : -1.0;
    const double lateral = side * (-std::sin(st.yaw) * d.x() + std::cos(st.yaw) * d.y());
    const double forward = std::cos(st.yaw) * d.x() + std::sin(st.yaw) * d.y();
    EXPECT_LE(d.norm(), (forward < 0.0 ? p.step_length_backward_max : p.step_length_max) + 1e-9);
    EXPECT_GE(lateral, p.step_width_min - 1e-9);
    EXPECT_LE(std::abs(wrapAngle(s.pose.yaw - st.yaw)), p.stepYawMax() + 1e-9);
    EXPECT_TRUE(s.pose.W_p.allFinite());
    feet[static_cast<int>(s.foot)] = s.pose;
  }
  return {feet[0], feet[1]};
}

void expectStepsWithinLimits(const WalkingPlan& w, const FootPose& left = pose(0, 0.08),
                             const FootPose& right = pose(0, -0.08)) {
  const PlannerParams& p = w.params();
  expectFootstepsWithinLimits(p, w.footsteps(), left, right);
  double t_prev_td = -1.0;
  for (const Footstep& s : w.footsteps()) {
    if (t_prev_td >= 0.0) {
      const double T = s.t_touchdown - t_prev_td;
      EXPECT_GE(T, p.step_duration_min - 1e-9);
      EXPECT_LE(T, p.step_duration_max + 1e-9);
    }
    t_prev_td = s.t_touchdown;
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
    const HalfPlanes H = poly.halfPlanes();
    A = H.A;
    b = H.b;
    PlanSample s;
    w.sample(t, s);
    const bool inside = ((A * s.W_zmp - b).array() <= 1e-12).all();
    EXPECT_EQ(inside, poly.margin(s.W_zmp) >= -1e-12);
  }
}

namespace {

/// Samples the plan every 10 ms and checks that the feet yaws and the heading are continuous scalars that agree
/// with the rotations: W_R = rotZ(yaw) for each foot, the heading bisects the two feet x axes (computed from the
/// rotation matrices, independently of the scalar yaws), heading_rate matches a finite difference. Returns the
/// largest |heading| seen [rad].
double expectContinuousYaws(const WalkingPlan& w) {
  PlanSample a, b;
  w.sample(0.0, a);
  double max_abs_heading = std::abs(a.heading);
  const double dt = 0.01;
  for (double t = dt; t <= w.duration(); t += dt) {
    w.sample(t, b);
    for (int f = 0; f < 2; ++f) {
      // A swing turns at most 2 step_yaw_max in (1 - ds) T_min: far below 0.05 rad per 10 ms.
      EXPECT_LT(std::abs(b.feet[f].yaw - a.feet[f].yaw), 0.05) << "foot " << f << " t " << t;
      EXPECT_LT((rotZ(b.feet[f].yaw) - b.feet[f].W_R).norm(), 1e-12) << t;
    }
    EXPECT_LT(std::abs(b.heading - a.heading), 0.05) << t;
    EXPECT_LT(std::abs(b.feet[0].yaw - b.feet[1].yaw), w.params().stepYawMax() + 1e-9) << t;
    const Eigen::Matrix3d H_T = rotZ(b.heading).transpose();
    EXPECT_NEAR(yawOf(H_T * b.feet[0].W_R), -yawOf(H_T * b.feet[1].W_R), 1e-9) << t;
    EXPECT_LT(std::abs(yawOf(H_T * b.feet[0].W_R)), M_PI / 2) << t;
    PlanSample m;
    w.sample(t - 0.5 * dt, m);
    if (t > 0.5 * dt && t < w.duration()) {
      PlanSample p1, p0;
      w.sample(t - 0.5 * dt + 1e-6, p1);
      w.sample(t - 0.5 * dt - 1e-6, p0);
      EXPECT_NEAR((p1.heading - p0.heading) / 2e-6, m.heading_rate, 1e-4) << t;
    }
    max_abs_heading = std::max(max_abs_heading, std::abs(b.heading));
    a = b;
  }
  return max_abs_heading;
}

/// Footstep yaws: each differs from the stance foot's by at most step_yaw_max as a plain difference (the
/// planner's yaws are unwrapped consistently), which equals the wrapped difference.
void expectFootstepYawsUnwrapped(const WalkingPlan& w, const FootPose& left, const FootPose& right) {
  FootPose feet[2] = {left, right};
  feet[1].yaw = feet[0].yaw + wrapAngle(feet[1].yaw - feet[0].yaw);
  for (const Footstep& s : w.footsteps()) {
    const double stance = feet[static_cast<int>(other(s.foot))].yaw;
    EXPECT_LE(std::abs(s.pose.yaw - stance), w.params().stepYawMax() + 1e-9);
    EXPECT_NEAR(s.pose.yaw - stance, wrapAngle(s.pose.yaw - stance), 1e-12);
    feet[static_cast<int>(s.foot)] = s.pose;
  }
}

}  // namespace

TEST(Yaw, CirclePastPiGivesContinuousFeetYawsAndHeading) {
  // 0.1 m/s at 0.3 rad/s for 15 s: the heading goes from 0 to 4.5 rad, through pi at 10.5 s.
  const WalkingPlan w = plan(WalkCommand::velocity(0.1, 0.3, 15.0));
  expectStepsWithinLimits(w);
  expectFootstepYawsUnwrapped(w, pose(0, 0.08), pose(0, -0.08));
  EXPECT_GT(expectContinuousYaws(w), 4.4);
  expectZmpInsideSupport(w);
  PlanSample end;
  w.sample(w.duration(), end);
  EXPECT_NEAR(end.heading, 4.5, 1e-3);
}

TEST(Yaw, GoalBehindTurnsRoundAndBackWithContinuousYaws) {
  // The case: turn round (to +-pi), walk 1 m, turn back to yaw 0.
  const WalkingPlan w = plan(WalkCommand::goal(-1.0, 0.0, 0.0));
  expectStepsWithinLimits(w);
  expectFootstepYawsUnwrapped(w, pose(0, 0.08), pose(0, -0.08));
  EXPECT_GT(expectContinuousYaws(w), M_PI - 1e-3);
  const auto& st = w.footsteps();
  EXPECT_NEAR(0.5 * (st.back().pose.W_p.x() + st[st.size() - 2].pose.W_p.x()), -1.0, 2e-3);
  EXPECT_NEAR(wrapAngle(st.back().pose.yaw), 0.0, 1e-3);
}

TEST(Yaw, FeetStraddlingPiGiveHeadingNearPiNotZero) {
  // Feet facing -x, given wrapped on either side of pi (as a replan or an estimator reports them): the heading
  // is pi, the walk goes along -x, and (a + b) / 2 = 0 would have been wrong by pi.
  const double a = M_PI - 0.05, b = -M_PI + 0.05;
  const FootPose l = pose(0.0, -0.08, a), r = pose(0.0, 0.08, b);
  const WalkingPlan w = planWalk(PlannerParams(), FootGeometry(), l, r, WalkCommand::velocity(0.15, 0.0, 3.0));
  expectStepsWithinLimits(w, l, r);
  expectFootstepYawsUnwrapped(w, l, r);
  expectContinuousYaws(w);
  PlanSample s;
  w.sample(0.0, s);
  EXPECT_NEAR(wrapAngle(s.heading - M_PI), 0.0, 1e-12);
  EXPECT_NEAR(midYaw(a, b), M_PI, 1e-12);
  EXPECT_NEAR(midYaw(b, a), -M_PI, 1e-12);
  const auto& st = w.footsteps();
  EXPECT_LT(st.back().pose.W_p.x(), -0.3);
  expectZmpInsideSupport(w);
}

TEST(Replan, KeepsFeetYawsAndHeadingContinuousAcrossPi) {
  const WalkingPlan w = plan(WalkCommand::velocity(0.1, 0.3, 15.0));
  double t_pi = 0.0;  // the heading crosses pi
  PlanSample s;
  for (double t = 0.0; t <= w.duration(); t += 0.01) {
    w.sample(t, s);
    if (s.heading < M_PI) t_pi = t;
  }
  ASSERT_GT(t_pi, 10.0);
  for (double t : {t_pi - 0.45, t_pi - 0.1, t_pi + 0.2, t_pi + 0.55}) {  // in swing and in double support
    const WalkingPlan r = replan(w, t, WalkCommand::velocity(0.1, -0.2, 4.0));
    PlanSample a, b;
    w.sample(t, a);
    r.sample(0.0, b);
    for (int f = 0; f < 2; ++f) EXPECT_NEAR(a.feet[f].yaw, b.feet[f].yaw, 1e-12) << t;
    EXPECT_NEAR(a.heading, b.heading, 1e-12) << t;
    EXPECT_NEAR(a.heading, M_PI, 0.2) << t;
    expectContinuousYaws(r);
    expectZmpInsideSupport(r);
  }
}

TEST(Footsteps, BackwardWalk05mStepsBehindWithinBackwardLimits) {
  const PlannerParams p;
  const WalkingPlan w = plan(WalkCommand::velocity(-0.1, 0.0, 5.0));
  ASSERT_GT(w.footsteps().size(), 6u);
  expectStepsWithinLimits(w);
  // Every footstep but the last (feet side by side) lands behind the stance foot, at most
  // step_length_backward_max from it.
  FootPose feet[2] = {pose(0, 0.08), pose(0, -0.08)};
  const auto& st = w.footsteps();
  for (size_t k = 0; k + 1 < st.size(); ++k) {
    const FootPose& s = feet[static_cast<int>(other(st[k].foot))];
    const Eigen::Vector2d d = st[k].pose.W_p.head<2>() - s.W_p.head<2>();
    EXPECT_LT(d.x(), 0.0) << k;
    EXPECT_LE(d.norm(), p.step_length_backward_max + 1e-9) << k;
    feet[static_cast<int>(st[k].foot)] = st[k].pose;
  }
  EXPECT_NEAR(0.5 * (st.back().pose.W_p.x() + st[st.size() - 2].pose.W_p.x()), -0.5, 2e-3);
  EXPECT_NEAR(st.back().pose.yaw, 0.0, 1e-9);
  expectZmpInsideSupport(w);
  expectContinuousYaws(w);
}

TEST(BadInput, BackwardSpeedAboveItsLimitThrowsPlanErrorNamingBothFields) {
  try {
    plan(WalkCommand::velocity(-0.15, 0.0, 2.0));
    FAIL();
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find("command.v"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("planner.backward_speed_max"), std::string::npos) << e.what();
  }
  PlannerParams p;
  p.backward_speed_max = 0.0;  // refuses backward walking
  EXPECT_THROW(plan(WalkCommand::velocity(-0.01, 0.0, 2.0), p), PlanError);
  EXPECT_NO_THROW(plan(WalkCommand::velocity(0.0, 0.2, 2.0), p));
  p.backward_speed_max = 0.2;  // above sqrt(0.18^2 - 0.16^2) / 0.55 = 0.15 m/s
  try {
    validateParams(p, "planner");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.backward_speed_max"), std::string::npos) << e.what();
  }
}

TEST(Footsteps, BackwardWalk4mKeepsItsHeading) {
  // The reference point D ahead of the unicycle is an unstable lead when reversing (heading error growing as
  // exp(|v| t / D)); the planner places it behind for v < 0 (40 s at -0.1 m/s: 40 e-foldings with it ahead).
  // The feet start at yaw 0.3 (a heading that is not a multiple of pi/2, so that rounding perturbs it: with the
  // point ahead the heading error was 1e-13 rad after 5 s, 4e-7 after 20 s, e-folding each second).
  const double th = 0.3, c = std::cos(th), s = std::sin(th);
  const FootPose l = pose(-0.08 * s, 0.08 * c, th), r = pose(0.08 * s, -0.08 * c, th);
  const WalkingPlan w = planWalk(PlannerParams(), FootGeometry(), l, r, WalkCommand::velocity(-0.1, 0.0, 40.0));
  expectStepsWithinLimits(w, l, r);
  for (const Footstep& f : w.footsteps()) EXPECT_NEAR(f.pose.yaw, th, 1e-9);
  const auto& st = w.footsteps();
  const Eigen::Vector2d mid = 0.5 * (st.back().pose.W_p + st[st.size() - 2].pose.W_p).head<2>();
  EXPECT_NEAR(mid.x(), -4.0 * c, 2e-3);
  EXPECT_NEAR(mid.y(), -4.0 * s, 2e-3);
}

// The one sole rectangle: soleBox() against the rectangle's corners written out by hand, and contains() against a
// point-by-point distance to the box (inside by at least the margin <=> in the shrunk box).
TEST(SoleBox, IsTheFootRectangleShrunkOnEverySideAndContainsItsBoundary) {
  FootGeometry g;
  g.length = 0.16;
  g.width = 0.072;
  g.offset_x = 0.0265;
  g.offset_y = 0.01;
  const SoleBox l = soleBox(g, Foot::Left, 0.005), r = soleBox(g, Foot::Right, 0.005);
  EXPECT_NEAR(l.lo.x(), 0.0265 - 0.075, 1e-15);
  EXPECT_NEAR(l.hi.x(), 0.0265 + 0.075, 1e-15);
  EXPECT_NEAR(l.lo.y(), 0.01 - 0.031, 1e-15);
  EXPECT_NEAR(l.hi.y(), 0.01 + 0.031, 1e-15);
  EXPECT_NEAR(r.lo.y(), -0.01 - 0.031, 1e-15);  // the right sole's offset is mirrored
  EXPECT_NEAR(r.hi.y(), -0.01 + 0.031, 1e-15);
  EXPECT_TRUE(l.contains(l.lo) && l.contains(l.hi) && l.contains(l.centre()));
  const SoleBox full = soleBox(g, Foot::Left, 0.0);
  for (double x = -0.07; x <= 0.13; x += 0.0025)
    for (double y = -0.04; y <= 0.06; y += 0.0025) {
      const Eigen::Vector2d p(x, y);
      const double inside =
          std::min({p.x() - full.lo.x(), full.hi.x() - p.x(), p.y() - full.lo.y(), full.hi.y() - p.y()});
      if (std::abs(inside - 0.005) > 1e-9) EXPECT_EQ(l.contains(p), inside > 0.005) << x << " " << y;
    }
  const SoleBox point = soleBox(g, Foot::Left, 0.1);  // a margin beyond the half-width: the centre point
  EXPECT_TRUE(point.lo.isApprox(point.hi) && point.lo.isApprox(full.centre()));
}

// A zero-speed command from feet apart along the heading, as a standing recovery step leaves them
// (step_adjustment.recovery_steps = 1; docs/pushes.md, session 8): the feet end side by side, every step within the
// limits. iCub's gait (robots/icub_v2_5.yaml). A 0.23 m forward stride: the back foot's step to the middle (0.197 m
// backward) is beyond step_length_backward_max (0.18), the front foot's (0.197 m forward) within step_length_max
// (0.20): the front foot steps first (the back foot first throws, as the automatic choice did before). A 0.25 m
// stride: neither step to the middle is admissible (0.204 m): the back foot steps up beside the front one.
TEST(Footsteps, ZeroSpeedFromARecoveryStrideEndsSideBySideWithinTheLimits) {
  PlannerParams p = gait(0.20, 0.16, 0.14, 0.55, 0.65, 0.75);
  p.step_length_backward_max = 0.18;
  const WalkCommand stop = WalkCommand::velocity(0.0, 0.0, 0.1);
  for (const double sign : {1.0, -1.0}) {  // the left foot ahead, then the right one
    for (const double stride : {0.23, 0.25}) {
      const FootPose left = pose(sign > 0 ? stride : 0.0, 0.08), right = pose(sign > 0 ? 0.0 : stride, -0.08);
      std::vector<Footstep> steps;
      ASSERT_NO_THROW(steps = planFootsteps(p, left, right, stop)) << "stride " << stride << " sign " << sign;
      ASSERT_FALSE(steps.empty());
      const auto [end_l, end_r] = expectFootstepsWithinLimits(p, steps, left, right);
      const FootPose feet[2] = {end_l, end_r};
      EXPECT_NEAR(feet[0].W_p.x(), feet[1].W_p.x(), 1e-6);  // side by side
      EXPECT_NEAR(feet[0].W_p.y() - feet[1].W_p.y(), p.step_width_nominal, 1e-6);
      const Foot front = sign > 0 ? Foot::Left : Foot::Right;
      if (stride < 0.24) {  // at the stride's middle, the front foot first
        EXPECT_EQ(steps.front().foot, front);
        EXPECT_NEAR(feet[0].W_p.x(), 0.5 * stride, 1e-6);
        // The back foot first (the controller's choice mid-walk): its step to the middle is 0.197 m backward, too
        // long, so it is pulled back to step_length_backward_max and the front foot then steps beside it.
        std::vector<Footstep> back_first;
        ASSERT_NO_THROW(back_first = planFootsteps(p, left, right, stop, static_cast<int>(other(front))));
        ASSERT_FALSE(back_first.empty());
        EXPECT_EQ(back_first.front().foot, other(front));
        const FootPose& b = back_first.front().pose;
        const FootPose& f = front == Foot::Left ? left : right;
        EXPECT_NEAR(std::hypot(b.W_p.x() - f.W_p.x(), b.W_p.y() - f.W_p.y()), p.step_length_backward_max, 1e-9);
      } else {  // beside the front foot, which does not move: one step
        EXPECT_EQ(steps.size(), 1u);
        EXPECT_EQ(steps.front().foot, other(front));
        EXPECT_NEAR(feet[0].W_p.x(), stride, 1e-6);
      }
    }
  }
}

// A command at the gait limit itself (v = maxSpeed(): every step exactly step_length_max long from feet on the path)
// from feet a few mm behind and outside the path: the steps that would be too long are pulled back to the limit
// along the stance sole's x axis with their width kept, every limit holds, and the feet end side by side at the
// path's end. From the feet on the path the same command gives steps of length maxSpeed() T_min to 1e-9 m.
TEST(Footsteps, CommandAtTheGaitLimitFromFeetOffThePathIsPlannedWithinEveryLimit) {
  PlannerParams p = gait(0.30, 0.17, 0.15, 0.7, 0.8, 1.0);  // Talos's: 0.30 m, 0.17 m wide, 0.7 s
  p.nominal_speed = 0.3;
  const double v = p.maxSpeed();
  const WalkCommand c = WalkCommand::velocity(v, 0.0, 6.0);
  const FootPose on_l = pose(0, 0.085), on_r = pose(0, -0.085);
  std::vector<Footstep> on;
  ASSERT_NO_THROW(on = planFootsteps(p, on_l, on_r, c, 1));
  ASSERT_GT(on.size(), 4u);
  EXPECT_NEAR((on[1].pose.W_p - on[0].pose.W_p).head<2>().norm(), p.step_length_max, 1e-9);
  for (const double off : {0.001, 0.003, 0.01}) {
    const FootPose left = pose(-off, 0.085 + off), right = pose(-off, -0.085 - off);
    std::vector<Footstep> steps;
    ASSERT_NO_THROW(steps = planFootsteps(p, left, right, c, 1)) << "offset " << off;
    ASSERT_FALSE(steps.empty());
    SCOPED_TRACE("offset " + std::to_string(off));
    const auto [end_l, end_r] = expectFootstepsWithinLimits(p, steps, left, right);
    const FootPose feet[2] = {end_l, end_r};
    // The first step (the right foot, from the left one) was pulled back to the limit.
    EXPECT_NEAR((steps[0].pose.W_p - left.W_p).head<2>().norm(), p.step_length_max, 1e-9);
    EXPECT_NEAR(feet[0].W_p.x(), feet[1].W_p.x(), 1e-6);  // side by side at the end
    EXPECT_NEAR(feet[0].W_p.y() - feet[1].W_p.y(), p.step_width_nominal, 1e-6);
  }
}
