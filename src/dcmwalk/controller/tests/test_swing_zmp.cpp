// Swing-leg ZMP compensation (controller/swing_zmp.hpp): the offset is gain times the swing foot's acceleration
// (checked against a second difference of the planned swing-foot position), zero in double support and when off,
// bounded by max_offset and scaled down only so that the shrunk polygon keeps the foot's centroid; the shrunk
// polygon holds exactly the points r with r and r + Delta in the polygon.
#include <gtest/gtest.h>

#include <random>

#include "dcmwalk/controller/swing_zmp.hpp"

using namespace dcmwalk;
using namespace dcmwalk::controller;

namespace {
planner::WalkingPlan plan04() {
  planner::PlannerParams p;
  p.step_length_max = 0.34;
  p.step_duration_min = 0.5;
  p.double_support_ratio = 0.05;
  p.swing_horizontal_ratio = 1.0;
  planner::FootGeometry g;
  planner::FootPose l, r;
  l.W_p = Eigen::Vector3d(0.0, 0.08, 0.0);
  r.W_p = Eigen::Vector3d(0.0, -0.08, 0.0);
  return planner::planWalk(p, g, l, r, planner::WalkCommand::velocity(0.4, 0.0, 6.0));
}
}  // namespace

TEST(SwingZmp, OffsetIsGainTimesTheSwingFootAccelerationAndZeroInDoubleSupportOrOff) {
  const planner::WalkingPlan plan = plan04();
  SwingZmpParams sp;
  sp.gain = 0.0075;
  sp.max_offset = 1.0;  // unbounded here
  SwingZmp sz, off;
  sz.initialize(sp, 0.01);
  off.initialize(SwingZmpParams{}, 0.01);
  planner::PlanSample ps, a, b;
  int n_ss = 0, n_exact = 0;
  double peak = 0.0;
  const double h = 0.01;
  for (double t = 1.0; t < plan.duration() - 1.0; t += 0.013) {
    plan.sample(t, ps);
    const Eigen::Vector2d d = sz.update(plan, t, ps);
    EXPECT_EQ(off.update(plan, t, ps).norm(), 0.0);
    if (ps.phase == planner::Phase::DoubleSupport) {
      EXPECT_EQ(d.norm(), 0.0) << "t = " << t;
      continue;
    }
    plan.sample(t - h, a);
    plan.sample(t + h, b);
    if (a.phase != ps.phase || b.phase != ps.phase) continue;
    const int sw = ps.phase == planner::Phase::LeftStance ? 1 : 0;
    // Second difference of the position (the block differences the velocity): O(h^2) apart on a smooth swing.
    const Eigen::Vector2d acc =
        (b.feet[sw].W_p.head<2>() - 2.0 * ps.feet[sw].W_p.head<2>() + a.feet[sw].W_p.head<2>()) / (h * h);
    // Delta = s gain a_sw with s in [0, 1]: s < 1 only where it would empty the polygon (checked below).
    const Eigen::Vector2d e = sp.gain * acc;
    const double s = e.squaredNorm() > 0.0 ? d.dot(e) / e.squaredNorm() : 0.0;
    EXPECT_NEAR((d - s * e).norm(), 0.0, 2e-4) << "t = " << t;
    EXPECT_GE(s, -1e-9) << "t = " << t;
    EXPECT_LE(s, 1.0 + 2e-4 / std::max(e.norm(), 1e-3)) << "t = " << t;
    if ((d - e).norm() < 2e-4) ++n_exact;
    peak = std::max(peak, d.norm());
    ++n_ss;
  }
  EXPECT_GT(n_ss, 100);
  EXPECT_GT(n_exact, n_ss / 2);  // most single-support ticks: the offset itself
  EXPECT_GT(peak, 0.02);  // 0.4 m/s, 0.5 s steps: several m/s^2 of swing acceleration
  sp.max_offset = 0.01;
  sz.initialize(sp, 0.01);
  for (double t = 1.0; t < plan.duration() - 1.0; t += 0.013) {
    plan.sample(t, ps);
    EXPECT_LE(sz.update(plan, t, ps).norm(), 0.01 + 1e-12);
  }
}

TEST(SwingZmp, ShrunkPolygonHoldsExactlyThePointsWithRAndRPlusDeltaInside) {
  const planner::WalkingPlan plan = plan04();
  SwingZmpParams sp;
  sp.gain = 0.0075;
  SwingZmp sz;
  sz.initialize(sp, 0.01);
  planner::PlanSample ps;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  int checked = 0;
  for (double t = 1.0; t < plan.duration() - 1.0; t += 0.037) {
    plan.sample(t, ps);
    const Eigen::Vector2d d = sz.update(plan, t, ps);
    if (d.norm() < 1e-3) continue;
    const planner::HalfPlanes P = ps.support.halfPlanes();
    planner::HalfPlanes S = P;
    sz.shrink(S);
    const Eigen::Vector2d c = 0.5 * (ps.feet[0].W_p + ps.feet[1].W_p).head<2>();
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector2d r = c + Eigen::Vector2d(u(rng), u(rng));
      const bool both = P.contains(r, 1e-12) && P.contains(r + d, 1e-12);
      if (std::abs(S.violation(r)) < 1e-9) continue;  // on the boundary
      EXPECT_EQ(S.contains(r, 0.0), both) << "t = " << t;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(SwingZmp, ShrunkPolygonKeepsTheFootCentroidForAnyGain) {
  const planner::WalkingPlan plan = plan04();
  SwingZmpParams sp;
  sp.gain = 0.05;  // the largest gain and offset the schema admits: Delta alone would empty the sole's polygon
  sp.max_offset = 0.1;
  SwingZmp sz;
  sz.initialize(sp, 0.01);
  planner::PlanSample ps;
  int scaled = 0;
  for (double t = 1.0; t < plan.duration() - 1.0; t += 0.011) {
    plan.sample(t, ps);
    const Eigen::Vector2d d = sz.update(plan, t, ps);
    if (ps.phase == planner::Phase::DoubleSupport) continue;
    planner::HalfPlanes S = ps.support.halfPlanes();
    sz.shrink(S);
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (int i = 0; i < ps.support.n; ++i) c += ps.support.W_v[i];
    c /= ps.support.n;
    EXPECT_TRUE(S.contains(c, 1e-12)) << "t = " << t;
    EXPECT_TRUE(ps.support.halfPlanes().contains(c + 2.0 * d, 1e-9)) << "t = " << t;  // half the room at most
    if (d.norm() > 0.01 && d.norm() < 0.1 - 1e-9) ++scaled;
  }
  EXPECT_GT(scaled, 10);
}

// polygon_margin: every edge of the polygon moves inward by the same margin (the distance of a point to each
// edge drops by exactly m), capped at half the room the centroid keeps to the nearest edge (so the centroid stays
// inside), with or without the offset; 0 leaves the polygon as it was.
TEST(SwingZmp, PolygonMarginMovesEveryEdgeInwardByTheSameCappedMargin) {
  const planner::WalkingPlan plan = plan04();
  for (double gain : {0.0, 0.0075}) {
    SwingZmpParams sp;
    sp.gain = gain;
    sp.polygon_margin = 0.01;
    SwingZmp sz, big, off;
    sz.initialize(sp, 0.01);
    sp.polygon_margin = 0.05;  // the schema's largest: above half the sole's half-width, so it is capped
    big.initialize(sp, 0.01);
    sp.polygon_margin = 0.0;
    off.initialize(sp, 0.01);
    planner::PlanSample ps;
    int capped = 0, n = 0;
    for (double t = 1.0; t < plan.duration() - 1.0; t += 0.017) {
      plan.sample(t, ps);
      sz.update(plan, t, ps);
      big.update(plan, t, ps);
      off.update(plan, t, ps);
      planner::HalfPlanes A = ps.support.halfPlanes(), S = A, B = A;
      off.shrink(A);  // the offset's shrink only
      sz.shrink(S);
      big.shrink(B);
      EXPECT_EQ(off.margin(), 0.0);
      for (int i = 0; i < A.n; ++i) {
        EXPECT_NEAR(A.b(i) - S.b(i), sz.margin(), 1e-12);
        EXPECT_NEAR(A.b(i) - B.b(i), big.margin(), 1e-12);
      }
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      for (int i = 0; i < ps.support.n; ++i) c += ps.support.W_v[i];
      c /= ps.support.n;
      EXPECT_TRUE(B.contains(c, 1e-12)) << "t = " << t;
      // The cap: half of the smallest room the centroid has in the offset-shrunk polygon.
      double room = 1e9;
      for (int i = 0; i < A.n; ++i) room = std::min(room, A.b(i) - A.A.row(i).dot(c));
      EXPECT_NEAR(big.margin(), std::min(0.05, 0.5 * room), 1e-12) << "t = " << t;
      EXPECT_NEAR(sz.margin(), std::min(0.01, 0.5 * room), 1e-12) << "t = " << t;
      if (big.margin() < 0.05 - 1e-9) ++capped;
      ++n;
    }
    EXPECT_EQ(capped, n) << "gain " << gain;
    EXPECT_GT(n, 100);
  }
}
