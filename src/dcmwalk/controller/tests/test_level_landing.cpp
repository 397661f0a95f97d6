// Level landing (controller/level_landing.hpp): a foot reference corrected for the stance sole's tilt lands on the
// floor once the real robot (the IK's model turned by that tilt about the stance sole) carries it there, flat;
// uncorrected it hovers d sin(tilt) above the floor (the geometry computed directly); the deadband leaves small
// tilts alone and the correction is the tilt beyond it.
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/controller/level_landing.hpp"

using namespace dcmwalk;
using dcmwalk::controller::landingTilt;
using dcmwalk::controller::untilt;

namespace {
constexpr double kDeg = M_PI / 180.0;
Eigen::Matrix3d rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}
}  // namespace

TEST(LevelLanding, TheCorrectedFootLandsFlatOnTheFloorWhereTheTiltedStanceFootCarriesIt) {
  // Left stance sole at (0.72, 0.08) with yaw 0.3, tilted by 3 deg about a horizontal axis (mostly its roll axis,
  // some pitch: a tilt has no twist about the vertical); the right foot's reference on the floor 0.16 m to its right
  // and 0.12 m ahead, flat.
  const double yaw = 0.3;
  model::Pose P;  // the stance sole's reference (and the IK's model of it)
  P.p = Eigen::Vector3d(0.72, 0.08, 0.0);
  P.R = rot(yaw, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d k = (P.R * Eigen::Vector3d(-1.0, 0.35, 0.0)).normalized();  // horizontal, unit
  const double theta = 3.0 * kDeg;
  const Eigen::Matrix3d tilt = rot(theta, k);  // world-frame tilt
  const Eigen::Matrix3d E_R = tilt * P.R;  // the real (estimated) stance sole
  model::Pose X;
  X.p = P.p + P.R * Eigen::Vector3d(0.12, -0.16, 0.0);
  X.R = rot(yaw, Eigen::Vector3d::UnitZ());
  model::Vector6d V;
  V << 0.1, -0.2, -0.3, 0.0, 0.0, 0.05;
  // Uncorrected: the real robot carries the reference to tilt (X - P), above the floor by (k x d)_z sin(theta)
  // for the horizontal offset d (Rodrigues' formula: the other two terms are horizontal).
  const Eigen::Vector3d hover = P.p + tilt * (X.p - P.p);
  EXPECT_NEAR(hover.z(), k.cross(X.p - P.p).z() * std::sin(theta), 1e-12);
  EXPECT_GT(hover.z(), 0.005);  // about 6 mm: the hover measured in closed loop (docs/pushes.md)
  // Corrected (no deadband): lands on the floor, flat, with the velocity the plan asked for.
  const Eigen::Vector3d c = landingTilt(E_R, P.R, 0.0, 10.0 * kDeg);
  model::Pose Xc = X;
  model::Vector6d Vc = V;
  untilt(c, P.p, Xc, Vc);
  const Eigen::Vector3d real_p = P.p + tilt * (Xc.p - P.p);
  const Eigen::Matrix3d real_R = tilt * Xc.R;
  EXPECT_NEAR((real_p - X.p).norm(), 0.0, 1e-12);
  EXPECT_NEAR((real_R - X.R).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((tilt * Vc.head<3>()) - V.head<3>()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(((tilt * Vc.tail<3>()) - V.tail<3>()).norm(), 0.0, 1e-12);
  // The tilt's angle: the angle between the two sole normals.
  const double angle = std::acos(std::clamp(E_R.col(2).dot(P.R.col(2)), -1.0, 1.0));
  EXPECT_NEAR(c.norm(), angle, 1e-12);
  EXPECT_NEAR(angle, theta, 1e-12);
}

TEST(LevelLanding, TiltsWithinTheDeadbandAreLeftAloneAndLargerOnesCorrectedBeyondIt) {
  const Eigen::Matrix3d ref = rot(-1.2, Eigen::Vector3d::UnitZ());
  // A yaw difference alone is no tilt.
  EXPECT_EQ(landingTilt(rot(0.2, Eigen::Vector3d::UnitZ()) * ref, ref, 0.0, 1.0), Eigen::Vector3d::Zero());
  const Eigen::Vector3d ax = Eigen::Vector3d(1.0, 2.0, 0.0).normalized();
  EXPECT_EQ(landingTilt(rot(0.8 * kDeg, ax) * ref, ref, 1.0 * kDeg, 6.0 * kDeg), Eigen::Vector3d::Zero());
  const Eigen::Vector3d c = landingTilt(rot(2.5 * kDeg, ax) * ref, ref, 1.0 * kDeg, 6.0 * kDeg);
  EXPECT_NEAR((c - 1.5 * kDeg * ax).norm(), 0.0, 1e-12);
  const Eigen::Vector3d cmax = landingTilt(rot(9.0 * kDeg, ax) * ref, ref, 1.0 * kDeg, 6.0 * kDeg);
  EXPECT_NEAR((cmax - 5.0 * kDeg * ax).norm(), 0.0, 1e-12);  // at most max - deadband
  model::Pose X;
  X.p = Eigen::Vector3d(1.0, 2.0, 0.03);
  X.R = ref;
  model::Vector6d V = model::Vector6d::Ones();
  const model::Pose X0 = X;
  untilt(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.5, 0.5, 0.0), X, V);  // zero: unchanged to the bit
  EXPECT_EQ(X.p, X0.p);
  EXPECT_EQ(X.R, X0.R);
  EXPECT_EQ(V, model::Vector6d::Ones());
}
