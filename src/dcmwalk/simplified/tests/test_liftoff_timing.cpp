// Tests of the lift-off timing decision (liftoff_timing.hpp): the capture test's r_req is the ZMP that brings the
// measured DCM onto the plan's touchdown DCM (checked by integrating the LIP), and a delay is asked exactly while
// r_req is outside the next stance foot, the DCM inside the double-support polygon and the delay budget left.
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/simplified/liftoff_timing.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;
using Eigen::Vector2d;

namespace {

/// Axis-aligned box [x0, x1] x [y0, y1] as half-planes.
planner::HalfPlanes box(double x0, double x1, double y0, double y1) {
  planner::HalfPlanes h;
  h.n = 4;
  h.A.row(0) << 1, 0, h.b[0] = x1;
  h.A.row(1) << -1, 0, h.b[1] = -x0;
  h.A.row(2) << 0, 1, h.b[2] = y1;
  h.A.row(3) << 0, -1, h.b[3] = -y0;
  return h;
}

const double kOmega = 4.3;

LiftoffTimingIn input(double xi_y) {
  LiftoffTimingIn in;
  in.W_xi = Vector2d(0.0, xi_y);
  in.W_xi_td_nom = Vector2d(0.1, 0.02);
  in.T = 0.42;
  in.next_stance = box(-0.05, 0.07, -0.10, -0.027);  // the right sole, the left one at y in [0.041, 0.114]
  in.support = box(-0.05, 0.07, -0.10, 0.114);
  in.W_c_stance = Vector2d(0.01, -0.0635);
  in.swing_left = true;
  return in;
}

}  // namespace

TEST(LiftoffTiming, TheRequiredZmpBringsTheDcmOntoThePlannedTouchdownDcmOnTheLip) {
  StepTimingParams p;
  p.enabled = true;
  const LiftoffTimingIn in = input(0.0);
  const LiftoffTimingOut o = liftoffTiming(p, kOmega, in);
  // Euler integration of xi_dot = omega (xi - r_req) over T (1e-5 s steps).
  Vector2d xi = in.W_xi;
  const double h = 1e-5;
  for (double s = 0.0; s < in.T - 0.5 * h; s += h) xi += h * kOmega * (xi - o.W_r_req);
  EXPECT_NEAR((xi - in.W_xi_td_nom).norm(), 0.0, 1e-4);
}

TEST(LiftoffTiming, DelaysWhileTheDcmIsNotCapturableByTheNextStanceFootAndStillInsideTheDoubleSupport) {
  StepTimingParams p;
  p.enabled = true;
  // Nominal: a DCM a little left of the right foot at its lift-off is capturable (r_req inside the shrunk foot).
  LiftoffTimingOut o = liftoffTiming(p, kOmega, input(-0.03));
  EXPECT_TRUE(o.capturable);
  EXPECT_FALSE(o.delay);
  // Pushed 4 cm to the left (the left foot's edge side): r_req outside the right foot, the DCM inside the polygon.
  o = liftoffTiming(p, kOmega, input(0.01));
  EXPECT_FALSE(o.capturable);
  EXPECT_GT(o.stance_violation, 0.0);
  EXPECT_LT(o.support_violation, 0.0);
  EXPECT_TRUE(o.delay);
  // Off the right sole on its outer side (away from the swing foot): the double support's extra support lies on the
  // other side: with inward_only no delay, without it a delay.
  LiftoffTimingIn out = input(-0.095);
  out.W_xi_td_nom.y() = -0.06;
  EXPECT_FALSE(liftoffTiming(p, kOmega, out).capturable);
  EXPECT_LT(liftoffTiming(p, kOmega, out).W_r_req.y(), -0.10 + p.zmp_margin);
  EXPECT_TRUE(liftoffTiming(p, kOmega, out).delay);
  p.inward_only = true;
  EXPECT_FALSE(liftoffTiming(p, kOmega, out).delay);
  EXPECT_TRUE(liftoffTiming(p, kOmega, input(0.01)).delay);  // the inward case still delays
  p.inward_only = false;
  // Beyond the polygon: waiting cannot bring it back, no delay.
  o = liftoffTiming(p, kOmega, input(0.12));
  EXPECT_FALSE(o.capturable);
  EXPECT_GT(o.support_violation, 0.0);
  EXPECT_FALSE(o.delay);
  // Off the plan forward only (r_req beyond the toes, laterally inside): a delay only with axes = both.
  LiftoffTimingIn fwd = input(-0.03);
  fwd.W_xi.x() = 0.065;  // inside the polygon, ahead of a touchdown DCM at x = 0
  fwd.W_xi_td_nom.x() = 0.0;
  EXPECT_GT(liftoffTiming(p, kOmega, fwd).W_r_req.x(), 0.07 - p.zmp_margin);
  EXPECT_FALSE(liftoffTiming(p, kOmega, fwd).delay);
  p.axes = "both";
  EXPECT_TRUE(liftoffTiming(p, kOmega, fwd).delay);
  p.axes = "lateral";
  // The budget: a double support already extended by delay_max waits no more; off: never.
  LiftoffTimingIn in = input(0.01);
  in.delayed = p.delay_max - 0.5 * p.delay_step;
  EXPECT_FALSE(liftoffTiming(p, kOmega, in).delay);
  in.delayed = p.delay_max - p.delay_step;
  EXPECT_TRUE(liftoffTiming(p, kOmega, in).delay);
  p.enabled = false;
  EXPECT_FALSE(liftoffTiming(p, kOmega, input(0.01)).delay);
  EXPECT_THROW(liftoffTiming(p, 0.0, input(0.0)), std::logic_error);
  LiftoffTimingIn no_swing = input(0.0);
  no_swing.T = 0.0;
  EXPECT_THROW(liftoffTiming(p, kOmega, no_swing), std::logic_error);
}
