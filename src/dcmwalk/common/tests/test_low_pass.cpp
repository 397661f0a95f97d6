#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/common/low_pass.hpp"

namespace dcmwalk {

// Two ways to the same filter: the discrete step response after k ticks, 1 - (1 - alpha)^k, equals the
// continuous first-order response 1 - exp(-t / tau), tau = 1 / (2 pi fc), at t = k dt.
TEST(LowPass, StepResponseEqualsTheContinuousFirstOrderLagAtTheTicks) {
  for (double fc : {0.5, 2.47, 10.0}) {
    const double dt = 0.01, a = lowPassAlpha(fc, dt);
    double y = 0.0;
    for (int k = 1; k <= 50; ++k) {
      y += a * (1.0 - y);
      EXPECT_NEAR(y, 1.0 - std::exp(-k * dt * 2.0 * M_PI * fc), 1e-12) << fc << " " << k;
    }
  }
  EXPECT_EQ(lowPassAlpha(0.0, 0.01), 0.0);
}

}  // namespace dcmwalk
