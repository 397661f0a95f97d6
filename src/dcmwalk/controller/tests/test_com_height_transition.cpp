// The CoM height transition (controller/com_height_transition.hpp): a minimum-jerk move from the start height to
// the plan's, whose velocity is the derivative of its position and peaks at the configured speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dcmwalk/controller/com_height_transition.hpp"

using dcmwalk::controller::ComHeightTransition;

TEST(ComHeightTransition, StartsAtTheStandingHeightEndsAtThePlansAndPeaksAtTheSpeedLimit) {
  ComHeightTransition h;
  const double t0 = 2.0, z_start = 0.53, z0 = 0.47, v = 0.05;
  h.start(t0, z_start, z0, v);
  EXPECT_NEAR(h.duration(), 1.875 * 0.06 / 0.05, 1e-12);
  double v_peak = 0.0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = t0 + h.duration() * k / 1000.0;
    double z = z0, vz = 0.0;
    h.apply(t, z, vz);
    if (k == 0) {
      EXPECT_NEAR(z, z_start, 1e-12);
      EXPECT_NEAR(vz, 0.0, 1e-12);
    }
    EXPECT_LE(std::min(z0, z_start) - 1e-12, z);  // monotonic blend: never beyond either end
    EXPECT_LE(z, std::max(z0, z_start) + 1e-12);
    v_peak = std::max(v_peak, std::abs(vz));
  }
  EXPECT_NEAR(v_peak, v, 1e-6);  // at tau = 1/2
  double z = z0 + 0.01, vz = 0.0;  // after the end: the plan's own values, untouched
  h.apply(h.endTime() + 1e-3, z, vz);
  EXPECT_EQ(z, z0 + 0.01);
  EXPECT_EQ(vz, 0.0);
}

TEST(ComHeightTransition, VelocityIsTheDerivativeOfTheHeight) {
  ComHeightTransition h;
  h.start(0.0, 0.50, 0.56, 0.04);
  const double e = 1e-6;
  for (double t = 0.05; t < h.duration(); t += 0.1) {
    double za = 0.56, zb = 0.56, va = 0.0, vb = 0.0, v = 0.0, z = 0.56;
    h.apply(t - e, za, va);
    h.apply(t + e, zb, vb);
    h.apply(t, z, v);
    EXPECT_NEAR(v, (zb - za) / (2 * e), 1e-6) << "t = " << t;
  }
}

TEST(ComHeightTransition, ZeroSpeedOrNoHeightChangeLeavesThePlanAsIs) {
  for (auto [dz, v] : {std::pair{0.03, 0.0}, std::pair{0.00005, 0.05}}) {
    ComHeightTransition h;
    h.start(1.0, 0.53 + dz, 0.53, v);
    EXPECT_EQ(h.duration(), 0.0);
    EXPECT_EQ(h.endTime(), 1.0);
    double z = 0.53, vz = 0.0;
    h.apply(1.0, z, vz);
    EXPECT_EQ(z, 0.53);
    EXPECT_EQ(vz, 0.0);
  }
}
