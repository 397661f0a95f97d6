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

// capture_margin: the DCM's distance inside the next stance sole's inner edge, from the sole's half-planes, equals
// the lateral distance computed directly from the rectangle (centre, yaw, half width), for an axis-aligned and a
// turned sole; a delay while it is short of the margin (inside the polygon only), none at 0; with hold_after_delay
// only once the capture test has delayed this double support.
TEST(LiftoffTiming, CaptureMarginWaitsWhileTheDcmIsLessThanTheMarginInsideTheNextStanceSolesInnerEdge) {
  StepTimingParams p;
  p.enabled = true;
  // Axis-aligned: the right sole's inner edge at y = -0.027 (the left foot swings next).
  for (double y : {-0.06, -0.03, -0.02, 0.01}) {
    const LiftoffTimingOut o = liftoffTiming(p, kOmega, input(y));
    EXPECT_NEAR(o.dcm_inside, -0.027 - y, 1e-12) << y;
    EXPECT_FALSE(o.margin_short);
  }
  // Turned by 0.3 rad: the rectangle's vertices about its centre, half width 0.0365, half length 0.06.
  const double yaw = 0.3, hw = 0.0365, hl = 0.06;
  const Vector2d c(0.01, -0.0635), ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  const Vector2d v[4] = {c + hl * ex + hw * ey, c - hl * ex + hw * ey, c - hl * ex - hw * ey, c + hl * ex - hw * ey};
  LiftoffTimingIn turned = input(0.0);
  turned.next_stance = planner::HalfPlanes::fromVertices(v, 4, "test");
  turned.W_c_stance = c;
  turned.stance_yaw = yaw;
  for (double s : {-0.02, 0.0, 0.01, 0.03}) {
    turned.W_xi = c + 0.015 * ex + (hw - s) * ey;  // s inside the inner (+ey) edge
    EXPECT_NEAR(liftoffTiming(p, kOmega, turned).dcm_inside, s, 1e-12) << s;
  }
  // The margin: -0.03 is 0.3 cm inside the inner edge, capturable by the capture test, short of a 1 cm margin.
  // hold_after_delay (the default): it only keeps waiting a lift-off already delayed in this double support.
  p.capture_margin = 0.01;
  LiftoffTimingIn held = input(-0.03);
  EXPECT_FALSE(liftoffTiming(p, kOmega, held).delay);
  held.delayed = p.delay_step;
  EXPECT_TRUE(liftoffTiming(p, kOmega, held).delay);
  p.hold_after_delay = false;
  LiftoffTimingOut o = liftoffTiming(p, kOmega, input(-0.03));
  EXPECT_TRUE(o.capturable);
  EXPECT_TRUE(o.margin_short);
  EXPECT_TRUE(o.delay);
  o = liftoffTiming(p, kOmega, input(-0.045));  // 1.8 cm inside
  EXPECT_FALSE(o.margin_short);
  EXPECT_FALSE(o.delay);
  LiftoffTimingIn beyond = input(0.12);  // beyond the polygon: waiting cannot help
  beyond.W_xi_td_nom.y() = 0.12;
  EXPECT_TRUE(liftoffTiming(p, kOmega, beyond).margin_short);
  EXPECT_FALSE(liftoffTiming(p, kOmega, beyond).delay);
  LiftoffTimingIn spent = input(-0.03);
  spent.delayed = p.delay_max;
  EXPECT_FALSE(liftoffTiming(p, kOmega, spent).delay);
}

// load_share: a delay while the next stance foot's share of the normal force is below it, whatever the DCM (even
// beyond the polygon), within the budget; at 0 (off) the share is not read; with hold_after_delay only once the
// capture test has delayed this double support.
TEST(LiftoffTiming, LoadShareWaitsWhileTheNextStanceFootCarriesLessThanItsShareWhateverTheDcm) {
  StepTimingParams p;
  p.enabled = true;
  LiftoffTimingIn in = input(-0.045);  // capturable, 1.8 cm inside the inner edge
  in.stance_load_share = 0.1;
  EXPECT_FALSE(liftoffTiming(p, kOmega, in).unloaded);
  EXPECT_FALSE(liftoffTiming(p, kOmega, in).delay);
  p.load_share = 0.5;
  EXPECT_FALSE(liftoffTiming(p, kOmega, in).delay);  // hold_after_delay: not before a first delay
  in.delayed = p.delay_step;
  EXPECT_TRUE(liftoffTiming(p, kOmega, in).delay);
  in.delayed = 0.0;
  p.hold_after_delay = false;
  EXPECT_TRUE(liftoffTiming(p, kOmega, in).unloaded);
  EXPECT_TRUE(liftoffTiming(p, kOmega, in).delay);
  in.stance_load_share = 0.5;
  EXPECT_FALSE(liftoffTiming(p, kOmega, in).delay);
  LiftoffTimingIn beyond = input(0.12);
  beyond.W_xi_td_nom.y() = 0.12;
  beyond.stance_load_share = 0.0;
  EXPECT_GT(liftoffTiming(p, kOmega, beyond).support_violation, 0.0);
  EXPECT_TRUE(liftoffTiming(p, kOmega, beyond).delay);
  beyond.delayed = p.delay_max;
  EXPECT_FALSE(liftoffTiming(p, kOmega, beyond).delay);
  p.enabled = false;
  EXPECT_FALSE(liftoffTiming(p, kOmega, input(-0.045)).delay);
}
