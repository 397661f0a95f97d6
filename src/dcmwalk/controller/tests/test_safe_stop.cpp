// safe_stop.hpp: the "beside" stop's goal puts the feet side by side at the front foot, whatever the heading and
// which foot is in front: checked by placing the other foot at the goal mirrored about the front foot's
// lateral offset (it lands on the front foot's lateral line, as far from it as the back foot was).
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/controller/safe_stop.hpp"

using namespace dcmwalk::controller;

TEST(SafeStop, TheBesideGoalIsAtTheFrontFootHalfTheLateralDistanceTowardsTheBackFoot) {
  for (double h : {0.0, 0.7, -2.5, 3.1}) {
    const Eigen::Vector2d fwd(std::cos(h), std::sin(h)), lat(-std::sin(h), std::cos(h));
    const Eigen::Vector2d o(1.0, -2.0);
    for (int front = 0; front < 2; ++front) {
      // Left foot at +lat 0.08, right at -lat 0.08; the front one 0.12 m ahead.
      const Eigen::Vector2d pl = o + 0.08 * lat + (front == 0 ? 0.12 : 0.0) * fwd;
      const Eigen::Vector2d pr = o - 0.08 * lat + (front == 1 ? 0.12 : 0.0) * fwd;
      const Eigen::Vector3d g = besideGoal(pl, h, pr, h, h);
      const Eigen::Vector2d expected = o + 0.12 * fwd;  // the middle of the feet side by side at the front foot
      EXPECT_NEAR((g.head<2>() - expected).norm(), 0.0, 1e-12) << h << " " << front;
      EXPECT_NEAR(g.z(), h, 1e-12);
      // The back foot moved to the goal's other side lands on the front foot's lateral line.
      const Eigen::Vector2d pf = front == 0 ? pl : pr;
      const Eigen::Vector2d new_back = 2.0 * g.head<2>() - pf;
      EXPECT_NEAR(fwd.dot(new_back - pf), 0.0, 1e-12);
      EXPECT_NEAR(std::abs(lat.dot(new_back - pf)), 0.16, 1e-12);
    }
  }
}

TEST(SafeStop, AFaultShorterThanFtFaultSDoesNotStopAndOffNeverStops) {
  SafeStopParams p;
  p.ft_fault_s = 0.05;
  const double short_fault[2] = {0.04, 0.0}, long_fault[2] = {0.0, 0.05};
  EXPECT_FALSE(safeStopDue(p, short_fault));
  EXPECT_TRUE(safeStopDue(p, long_fault));
  p.enabled = false;
  EXPECT_FALSE(safeStopDue(p, long_fault));
}
