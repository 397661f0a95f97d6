#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "dcmwalk/common/low_pass.hpp"
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/common/test_support.hpp"
#include "dcmwalk/estimation/state_estimator.hpp"

using namespace dcmwalk;
using namespace dcmwalk::estimation;

namespace {
struct Fixture : ::testing::Test {
  model::RobotModel m{model::RobotConfig::load("icub_v2_5")};
  model::RobotData d{m};
  int n = m.nJoints();

  /// The estimated tilt [deg] (the angle between the estimated and the true vertical in the base frame) after
  /// `ticks` of the robot still at home on the left sole L0, its IMU reading R_true * bias, with these foot wrenches;
  /// the estimated heading is checked to stay the IMU's.
  double tiltAfter(const EstimatorParams& p, const model::Pose& L0, const Eigen::Matrix3d& R_true,
                   const Eigen::Matrix3d& bias, const model::Vector6d& L_wrench, const model::Vector6d& R_wrench,
                   int ticks) {
    StateEstimator est;
    est.initialize(p, m, 4.3, 0.01);
    est.reset(Anchor::left, L0);
    SensorInput in;
    in.s = m.homePosture();
    in.s_dot = Eigen::VectorXd::Zero(n);
    in.W_R_imu = R_true * bias;
    in.L_wrench = L_wrench;
    in.R_wrench = R_wrench;
    for (int k = 0; k < ticks; ++k) {
      est.setInput(in);
      est.advance();
    }
    const Eigen::Matrix3d& R = est.output().W_H_B.R;
    EXPECT_NEAR(yawOf(R), yawOf(R_true), 1e-3) << "L f_z " << L_wrench[2] << " N, R f_z " << R_wrench[2] << " N";
    const Eigen::Vector3d up = R.transpose().col(2), up_true = R_true.transpose().col(2);
    return std::atan2(up.cross(up_true).norm(), up.dot(up_true)) * 180.0 / M_PI;
  }
};
}  // namespace

// Leg odometry and the non-sliding anchor give back the true base pose and base velocity when the anchor
// foot really is still: cross-check against the kinematics used to make the readings.
TEST_F(Fixture, LegOdometryRecoversBasePoseAndTwistWhenAnchorFootIsStill) {
  std::srand(3);
  model::Pose B;
  B.p = {0.3, -0.1, 0.6};
  B.R = model::expSO3(Eigen::Vector3d(0.05, -0.08, 0.7));
  Eigen::VectorXd s = m.homePosture() + 0.05 * Eigen::VectorXd::Random(n);
  Eigen::VectorXd s_dot = 0.3 * Eigen::VectorXd::Random(n);
  model::update(m, d, B, s);
  Eigen::MatrixXd J(6, 6 + n);
  model::frameJacobian(m, d, m.leftSoleFrame(), J);
  // Base twist such that the left sole does not move: J_b v_B = -J_s s_dot.
  Eigen::VectorXd nu(6 + n);
  nu.tail(n) = s_dot;
  nu.head<6>() = J.leftCols<6>().fullPivLu().solve(-J.rightCols(n) * s_dot);
  const model::Pose L = model::framePose(m, d, m.leftSoleFrame());
  Eigen::MatrixXd Jc(3, 6 + n);
  model::comJacobian(m, d, Jc);
  const Eigen::Vector3d v_com = Jc * nu;

  StateEstimator est;
  est.initialize(EstimatorParams{}, m, 4.3, 0.01);
  est.reset(Anchor::left, L);
  SensorInput in;
  in.s = s;
  in.s_dot = s_dot;
  in.W_R_imu = B.R;
  in.imu_omega = B.R.transpose() * nu.segment<3>(3);
  est.setInput(in);
  est.advance();
  const auto& o = est.output();
  EXPECT_LT((o.W_H_B.p - B.p).norm(), 1e-9);
  EXPECT_LT((o.W_H_B.R - B.R).norm(), 1e-9);
  EXPECT_LT((o.nu - nu).norm(), 1e-8);
  EXPECT_LT((o.W_v_com - v_com).norm(), 1e-8);
  const Eigen::Vector2d xi = model::comPosition(m, d).head<2>() + v_com.head<2>() / 4.3;
  EXPECT_LT((o.W_xi - xi).norm(), 1e-8);
}

// The ZMP of a single-foot wrench whose moment puts the centre of pressure at a known point of the sole.
TEST_F(Fixture, ZmpFromWrenchesEqualsKnownCentreOfPressure) {
  StateEstimator est;
  est.initialize(EstimatorParams{}, m, 4.3, 0.01);
  model::update(m, d, model::Pose::identity(), m.homePosture());
  const model::Pose L0 = model::framePose(m, d, m.leftSoleFrame());
  model::Pose L;  // left sole at (0.1, 0.2, 0), flat, yawed
  L.p = {0.1, 0.2, 0.0};
  L.R = rotZ(0.3);
  est.reset(Anchor::left, L);
  SensorInput in;
  in.s = m.homePosture();
  in.s_dot = Eigen::VectorXd::Zero(n);
  in.W_R_imu = L.R * L0.R.transpose();  // base orientation that makes the left sole flat and yawed by 0.3
  // Force 300 N up through the point c = (0.03, -0.01) of the sole: tau = c x f in sole coordinates.
  const Eigen::Vector3d c(0.03, -0.01, 0.0), f(0, 0, 300);
  in.L_wrench << f, c.cross(f);
  est.setInput(in);
  est.advance();
  const auto& o = est.output();
  ASSERT_TRUE(o.zmp_valid);
  const Eigen::Vector3d expected = o.W_H_L.p + o.W_H_L.R * c;
  EXPECT_LT((o.W_zmp - expected.head<2>()).norm(), 1e-9);
}

TEST(EstimatorParams, NegativeMinimumForceIsRejectedNamingTheField) {
  EstimatorParams p;
  p.min_normal_force = -1;
  const std::string msg = dcmwalk::testing::configErrorOf([&] { validateParams(p, "estimation"); });
  EXPECT_NE(msg.find("estimation.min_normal_force"), std::string::npos) << msg;
}

TEST(EstimatorParams, AnAnchorUnloadShareAboveTheLoadShareIsRejectedNamingTheFields) {
  EstimatorParams p;
  p.anchor_load_on = 0.4;
  p.anchor_load_off = 0.5;
  const std::string msg = dcmwalk::testing::configErrorOf([&] { validateParams(p, "estimation"); });
  EXPECT_NE(msg.find("estimation.anchor_load_off"), std::string::npos) << msg;
  EXPECT_NE(msg.find("estimation.anchor_load_on"), std::string::npos) << msg;
  p.anchor_load_off = 0.4;  // equal: no hysteresis, admitted
  EXPECT_NO_THROW(validateParams(p, "estimation"));
}

// FootLoad is a hysteresis on each foot's share of the normal force: checked (1) on a ramp of the load from one foot
// to the other and back, where the flag must flip exactly at the first tick at `on` going up and at the first below
// `off` coming down, and (2) on a random sequence against its definition by the last crossings: a foot is loaded iff
// its last tick at or above `on` is later than its last tick below `off` or with the feet carrying no more than
// min_total.
TEST(FootLoad, IsLoadedFromTheShareReachingOnUntilItFallsBelowOffOrNothingCarriesTheRobot) {
  const double on = 0.5, off = 0.3, min_total = 5.0, W = 300.0;
  FootLoad fl;
  // (1) the left foot's force 0 -> W -> 0 in steps of W / 20 (the right foot carries the rest)
  std::vector<int> steps;
  for (int i = 0; i <= 20; ++i) steps.push_back(i);
  for (int i = 19; i >= 0; --i) steps.push_back(i);
  bool up = true;
  for (size_t k = 0; k < steps.size(); ++k) {
    if (k > 0 && steps[k] < steps[k - 1]) up = false;
    const double fL = 15.0 * steps[k], fR = W - fL;
    fl.update(fL, fR, on, off, min_total);
    const double sL = fL / (fL + fR), sR = fR / (fL + fR);
    const bool expect_L = up ? sL >= on : sL >= off;  // the left rises (on) then falls (off)
    const bool expect_R = up ? sR >= off : sR >= on;  // the right falls then rises
    EXPECT_EQ(fl.loaded[0], expect_L) << "tick " << k << " share " << sL;
    EXPECT_EQ(fl.loaded[1], expect_R) << "tick " << k << " share " << sR;
  }
  // (2) random forces (some ticks with both feet unloaded, some negative readings) against the last crossings
  fl.reset();
  std::srand(7);
  int last_on[2] = {-1, -1}, last_off[2] = {-1, -1};
  for (int k = 0; k < 2000; ++k) {
    const double a = (std::rand() % 1000) / 1000.0;
    const double fL = k % 97 == 0 ? 1.0 : (std::rand() % 10 == 0 ? -3.0 : a * W);
    const double fR = k % 97 == 0 ? 1.0 : (1.0 - a) * W;
    fl.update(fL, fR, on, off, min_total);
    const double L = std::max(fL, 0.0), R = std::max(fR, 0.0), tot = L + R;
    const double sh[2] = {L / tot, R / tot};
    for (int i = 0; i < 2; ++i) {
      if (!(tot > min_total) || sh[i] < off) last_off[i] = k;
      else if (sh[i] >= on) last_on[i] = k;
      EXPECT_EQ(fl.loaded[i], last_on[i] > last_off[i]) << "tick " << k << " foot " << i;
    }
  }
}

// Two vertical point forces on the feet, applied at known points of the soles: the ZMP of their wrenches (torques
// about the sole origins, sole coordinates) is the force-weighted mean of the application points.
TEST(ZmpFromWrenches, IsTheForceWeightedMeanOfTheContactPointsOfVerticalForces) {
  using dcmwalk::model::Pose;
  using dcmwalk::model::Vector6d;
  Pose L = Pose::identity(), R = Pose::identity();
  L.p = Eigen::Vector3d(0.1, 0.08, 0.0);
  L.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  R.p = Eigen::Vector3d(-0.05, -0.09, 0.0);
  const Eigen::Vector3d pl(0.03, -0.01, 0.0), pr(-0.02, 0.015, 0.0);  // application points, sole coordinates
  const double fl = 120.0, fr = 200.0;
  auto wrench = [](const Eigen::Vector3d& p, double fz) {
    Vector6d w;
    w << 0, 0, fz, p.cross(Eigen::Vector3d(0, 0, fz));
    return w;
  };
  Eigen::Vector2d z;
  ASSERT_TRUE(dcmwalk::estimation::zmpFromWrenches(L, wrench(pl, fl), R, wrench(pr, fr), 5.0, 5.0, z));
  const Eigen::Vector3d expect = (fl * (L.p + L.R * pl) + fr * (R.p + R.R * pr)) / (fl + fr);
  EXPECT_NEAR((z - expect.head<2>()).norm(), 0.0, 1e-12);
  // A foot below the threshold is left out; no force at all gives no ZMP.
  ASSERT_TRUE(dcmwalk::estimation::zmpFromWrenches(L, wrench(pl, 3.0), R, wrench(pr, fr), 5.0, 5.0, z));
  EXPECT_NEAR((z - (R.p + R.R * pr).head<2>()).norm(), 0.0, 1e-12);
  EXPECT_FALSE(dcmwalk::estimation::zmpFromWrenches(L, Vector6d::Zero(), R, Vector6d::Zero(), 5.0, 5.0, z));
}

// The complementary filter of the IMU orientation: when the gyro and the orientation agree (a base turning at a
// constant rate), it has no lag and gives the measured orientation back; noise on the orientation alone is
// attenuated (white noise of 1 mrad per axis and sample, 2 Hz cut-off at 100 Hz: the output's error is a fraction
// of the input's).
TEST_F(Fixture, ImuComplementaryFilterHasNoLagWhenGyroAgreesAndAttenuatesOrientationNoise) {
  EstimatorParams p;
  p.imu_orientation_cutoff_hz = 2.0;
  StateEstimator est;
  est.initialize(p, m, 4.3, 0.01);
  model::update(m, d, model::Pose::identity(), m.homePosture());
  est.reset(Anchor::left, model::framePose(m, d, m.leftSoleFrame()));
  SensorInput in;
  in.s = m.homePosture();
  in.s_dot = Eigen::VectorXd::Zero(n);
  const Eigen::Vector3d w(0.1, -0.2, 0.5);  // [rad/s], IMU frame
  Eigen::Matrix3d R = model::expSO3(Eigen::Vector3d(0.02, 0.01, 0.3));
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    if (k > 0) R = R * model::expSO3(w * 0.01);
    in.W_R_imu = R;
    in.imu_omega = w;
    est.setInput(in);
    est.advance();
    // The IMU frame of iCub is the base frame (root_link): the base orientation is the filtered IMU orientation.
    worst = std::max(worst, Eigen::AngleAxisd(est.output().W_H_B.R.transpose() * R).angle());
  }
  EXPECT_LT(worst, 1e-9);

  std::srand(7);
  StateEstimator noisy;
  noisy.initialize(p, m, 4.3, 0.01);
  noisy.reset(Anchor::left, model::Pose::identity());
  in.imu_omega.setZero();
  const Eigen::Matrix3d R0 = model::expSO3(Eigen::Vector3d(0.0, 0.0, 0.4));
  double in_sq = 0, out_sq = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d e = 1e-3 * Eigen::Vector3d::Random() * std::sqrt(3.0);  // uniform, std 1 mrad per axis
    in.W_R_imu = R0 * model::expSO3(e);
    noisy.setInput(in);
    noisy.advance();
    if (k < 200) continue;  // start-up
    in_sq += e.squaredNorm();
    out_sq += std::pow(Eigen::AngleAxisd(R0.transpose() * noisy.output().W_H_B.R).angle(), 2);
  }
  // A first-order low-pass with a = 1 - exp(-2 pi 2 Hz 0.01 s) = 0.118 passes sqrt(a / (2 - a)) = 0.25 of white noise.
  EXPECT_LT(std::sqrt(out_sq / in_sq), 0.35);
}

// The tilt correction (tilt_correction.hpp): a 2 deg roll bias of the IMU (the fault that toppled every
// architecture) is removed while both feet are loaded, with the first-order time constant 1 / (2 pi f_c), and the
// heading stays the IMU's; with one foot unloaded, or with the correction off, the bias stays.
TEST_F(Fixture, TiltCorrectionRemovesAnImuTiltBiasWhileBothFeetAreLoadedAndKeepsTheHeading) {
  model::update(m, d, model::Pose::identity(), m.homePosture());
  const model::Pose L0 = model::framePose(m, d, m.leftSoleFrame());
  const Eigen::Matrix3d R_true = rotZ(0.3) * L0.R.transpose();  // the IMU (= base) orientation of flat feet
  const Eigen::Matrix3d bias = model::expSO3(Eigen::Vector3d(2.0 * M_PI / 180.0, 0.0, 0.0));
  auto tiltAfter = [&](double cutoff_hz, double fz_right, int ticks) {
    EstimatorParams p;
    p.tilt_correction_hz = cutoff_hz;
    p.tilt_correction_single_share = 0.0;  // double support only (the single-support update: the next test)
    model::Vector6d L = model::Vector6d::Zero(), R = model::Vector6d::Zero();
    L[2] = 160.0;
    R[2] = fz_right;
    return Fixture::tiltAfter(p, L0, R_true, bias, L, R, ticks);
  };
  // 0.5 Hz: a = 1 - exp(-pi 0.01) = 0.031 per tick; after 1 s (100 ticks) exp(-pi) = 4.3 % of the bias is left.
  EXPECT_NEAR(tiltAfter(0.5, 160.0, 100), 2.0 * std::exp(-M_PI), 0.02);
  EXPECT_LT(tiltAfter(0.5, 160.0, 400), 0.01);
  EXPECT_NEAR(tiltAfter(0.5, 2.0, 400), 2.0, 1e-6);   // single support: not observed, left as it is
  EXPECT_NEAR(tiltAfter(0.0, 160.0, 400), 2.0, 1e-6);  // off
}

// estimation.tilt_correction_single_share: in single support the stance sole alone gives the vertical, so a 2 deg
// roll bias that appears while one foot carries the weight (seed 1 of instantaneous+position stopped safely on the
// biased estimate before the next double support) is removed there too. Cross-checked two ways: the angle left
// after 20 ticks is the first-order 2 exp(-2 pi f_c t) of the double-support update, and tick for tick equal to the
// double-support correction of the same flat feet; with the stance CoP at its sole's edge (a foot that may be
// rolling), with the stance foot carrying less than the share, or with the share 0, the bias stays.
TEST_F(Fixture, TiltCorrectionInSingleSupportRemovesAnImuTiltBiasFromAFlatLoadedStanceSoleOnly) {
  model::update(m, d, model::Pose::identity(), m.homePosture());
  const model::Pose L0 = model::framePose(m, d, m.leftSoleFrame());
  const Eigen::Matrix3d R_true = rotZ(0.3) * L0.R.transpose();
  const Eigen::Matrix3d bias = model::expSO3(Eigen::Vector3d(2.0 * M_PI / 180.0, 0.0, 0.0));
  const double weight = m.totalMass() * 9.81;
  // fz_L, fz_R [N]; cop_y: the left CoP's lateral offset in the sole frame [m]
  auto tiltAfter = [&](double share, double fz_L, double fz_R, double cop_y, int ticks) {
    EstimatorParams p;
    p.tilt_correction_hz = 2.0;
    p.tilt_correction_single_share = share;
    model::Vector6d L = model::Vector6d::Zero(), R = model::Vector6d::Zero();
    L[2] = fz_L;
    L[3] = fz_L * cop_y;                           // tau_x = f_z p_y about the sole origin
    L[4] = -fz_L * m.config().foot_offset_x;       // tau_y = -f_z p_x: the CoP mid-sole
    R[2] = fz_R;
    return Fixture::tiltAfter(p, L0, R_true, bias, L, R, ticks);
  };
  const double cop_mid = m.config().foot_offset_y;  // the sole rectangle's centre line (left foot)
  // 2 Hz: a = 1 - exp(-4 pi 0.01) per tick; after 0.2 s exp(-0.8 pi) = 8.1 % of the bias is left.
  const double single = tiltAfter(0.5, weight, 0.0, cop_mid, 20);
  EXPECT_NEAR(single, 2.0 * std::exp(-0.8 * M_PI), 0.02);
  // = double support, to the 0.0007 deg by which the two soles' verticals differ in the home posture
  EXPECT_NEAR(single, tiltAfter(0.5, 0.5 * weight, 0.5 * weight, cop_mid, 20), 2e-3);
  EXPECT_NEAR(tiltAfter(0.5, weight, 0.0, cop_mid + 0.5 * m.config().foot_width, 20), 2.0, 1e-6);  // at the edge
  EXPECT_NEAR(tiltAfter(0.5, 0.4 * weight, 0.0, cop_mid, 20), 2.0, 1e-6);  // not loaded enough
  EXPECT_NEAR(tiltAfter(0.0, weight, 0.0, cop_mid, 20), 2.0, 1e-6);        // off
}

TEST(CopAtSoleEdge, IsTrueWithinTheMarginOfTheRectanglesEdgeOrOutsideAndFalseInsideOrUnloaded) {
  // Two ways to the same point: a wrench whose CoP is p (tau_x = f_z p_y, tau_y = -f_z p_x about the sole origin),
  // against the rectangle written out (centre (offset_x, sign * offset_y), half-sizes length / 2, width / 2).
  model::RobotConfig rc;
  rc.foot_length = 0.16, rc.foot_width = 0.08, rc.foot_offset_x = 0.02, rc.foot_offset_y = 0.01;
  const auto wrench = [](double px, double py, double fz) {
    model::Vector6d w = model::Vector6d::Zero();
    w[2] = fz, w[3] = fz * py, w[4] = -fz * px;
    return w;
  };
  for (const double sign : {1.0, -1.0}) {
    const double cy = sign * 0.01;
    EXPECT_FALSE(estimation::copAtSoleEdge(wrench(0.02, cy, 200.0), rc, sign, 0.01)) << sign;  // the centre
    EXPECT_TRUE(estimation::copAtSoleEdge(wrench(0.02 + 0.075, cy, 200.0), rc, sign, 0.01)) << sign;  // 5 mm: toe
    EXPECT_FALSE(estimation::copAtSoleEdge(wrench(0.02 + 0.065, cy, 200.0), rc, sign, 0.01)) << sign;  // 15 mm
    EXPECT_TRUE(estimation::copAtSoleEdge(wrench(0.02, cy - 0.035, 200.0), rc, sign, 0.01)) << sign;   // a side
    EXPECT_TRUE(estimation::copAtSoleEdge(wrench(0.02 - 0.1, cy, 200.0), rc, sign, 0.0)) << sign;      // outside
    EXPECT_FALSE(estimation::copAtSoleEdge(wrench(0.02 + 0.075, cy, 0.0), rc, sign, 0.01)) << sign;    // no load
  }
}

// estimation.joint_velocity_cutoff_gyro: with the joint velocities low-passed, the gyro's rate goes through the same
// low-pass, so that the estimated CoM velocity is that low-pass of the true one. Readings at a fixed configuration
// (the estimator is linear in s_dot and the gyro there): the joints oscillate at 5 Hz with the base turning so that
// the left sole stays still, in a direction of the joint velocities that leaves the CoM still too (the base rocking
// about the stance foot while the CoM holds). Cross-checked two ways: the estimate equals a first-order low-pass,
// computed here, of the true CoM velocity J_com nu for random joint velocities; and for the CoM-still motion it is
// zero, while with the raw gyro (the flag off, the session-8 estimator) it swings by centimetres per second.
TEST_F(Fixture, WithTheGyroFilteredLikeTheJointsTheComVelocityIsTheLowPassOfTheTrueOneAndABaseRockingAboutAStillComReadsStill) {
  std::srand(5);
  model::Pose B;
  B.p = {0.1, 0.05, 0.6};
  B.R = model::expSO3(Eigen::Vector3d(0.03, -0.05, 0.2));
  const Eigen::VectorXd s = m.homePosture() + 0.05 * Eigen::VectorXd::Random(n);
  model::update(m, d, B, s);
  Eigen::MatrixXd J(6, 6 + n), Jc(3, 6 + n);
  model::frameJacobian(m, d, m.leftSoleFrame(), J);
  model::comJacobian(m, d, Jc);
  const Eigen::MatrixXd base = J.leftCols<6>().fullPivLu().solve(-J.rightCols(n));  // nu_B = base s_dot: sole still
  const Eigen::MatrixXd M = Jc.leftCols<6>() * base + Jc.rightCols(n);               // v_com = M s_dot
  const model::Pose L = model::framePose(m, d, m.leftSoleFrame());
  const Eigen::VectorXd dir_any = Eigen::VectorXd::Random(n);
  const Eigen::MatrixXd P = Eigen::MatrixXd::Identity(n, n) - M.completeOrthogonalDecomposition().pseudoInverse() * M;
  const Eigen::VectorXd dir_still = P * dir_any;  // the CoM does not move, the base does
  ASSERT_LT((M * dir_still).norm(), 1e-9);
  ASSERT_GT((base * dir_still).segment<3>(3).norm(), 0.1 * dir_still.norm());

  const double dt = 0.01, fc = 7.0, a = lowPassAlpha(fc, dt);
  const auto run = [&](bool gyro, const Eigen::VectorXd& dir, double& err_lp, double& v_max) {
    EstimatorParams p;
    p.joint_velocity_cutoff_hz = fc;
    p.joint_velocity_cutoff_gyro = gyro;
    p.imu_orientation_cutoff_hz = 0.0;
    p.tilt_correction_hz = 0.0;
    StateEstimator est;
    est.initialize(p, m, 4.3, dt);
    est.reset(Anchor::left, L);
    SensorInput in;
    in.s = s;
    in.W_R_imu = B.R;
    Eigen::Vector3d v_lp = Eigen::Vector3d::Zero();
    err_lp = v_max = 0.0;
    for (int k = 0; k < 100; ++k) {
      in.s_dot = 0.5 * std::sin(2.0 * M_PI * 5.0 * k * dt) * dir;
      const Eigen::VectorXd nu_B = base * in.s_dot;
      in.imu_omega = B.R.transpose() * nu_B.segment<3>(3);
      const Eigen::Vector3d v = M * in.s_dot;
      v_lp = k == 0 ? v : Eigen::Vector3d(v_lp + a * (v - v_lp));
      est.setInput(in);
      est.advance();
      err_lp = std::max(err_lp, (est.output().W_v_com - v_lp).norm());
      v_max = std::max(v_max, est.output().W_v_com.norm());
    }
  };
  double err, vmax;
  run(true, dir_any, err, vmax);
  EXPECT_LT(err, 1e-9);
  EXPECT_GT(vmax, 0.01);  // the motion moves the CoM
  run(true, dir_still, err, vmax);
  EXPECT_LT(vmax, 1e-9);
  run(false, dir_still, err, vmax);
  EXPECT_GT(vmax, 0.01);  // raw gyro against lagged joints: the CoM seems to move
}

// estimation.tilt_correction_edge: the double support's tilt correction leaves out a foot whose CoP is at its sole's
// edge (a foot that rolls about the edge, or that its leg lifts while the edge still carries it, is not flat).
// Cross-checked two ways: with the left CoP on its inner edge the 2 deg roll bias stays whole with the flag (only
// the right foot counts as flat, and one foot alone is no double support) and goes with the first-order law without
// it; with both CoPs inside the sole the flag changes nothing; and with the flag the estimate's DCM is the
// edge-aware one (W_xi = W_xi_edge) tick for tick.
TEST_F(Fixture, TiltCorrectionWithTheEdgeFlagLeavesOutAFootWhoseCopIsAtItsSolesEdge) {
  model::update(m, d, model::Pose::identity(), m.homePosture());
  const model::Pose L0 = model::framePose(m, d, m.leftSoleFrame());
  const Eigen::Matrix3d R_true = rotZ(0.3) * L0.R.transpose();
  const Eigen::Matrix3d bias = model::expSO3(Eigen::Vector3d(2.0 * M_PI / 180.0, 0.0, 0.0));
  const double mid = m.config().foot_offset_y, inner = mid - 0.5 * m.config().foot_width + 0.002;
  auto wrenches = [&](double cop_y_L, model::Vector6d& L, model::Vector6d& R) {
    L.setZero(), R.setZero();
    L[2] = R[2] = 160.0;
    L[3] = 160.0 * cop_y_L;                        // tau_x = f_z p_y: the left CoP's lateral offset
    L[4] = R[4] = -160.0 * m.config().foot_offset_x;  // tau_y = -f_z p_x: mid-sole
    R[3] = -160.0 * mid;                           // the right sole's centre line
  };
  auto tiltAfter = [&](bool edge, double cop_y_L, int ticks) {
    EstimatorParams p;
    p.tilt_correction_hz = 2.0;
    p.tilt_correction_edge = edge;
    model::Vector6d L, R;
    wrenches(cop_y_L, L, R);
    return Fixture::tiltAfter(p, L0, R_true, bias, L, R, ticks);
  };
  EXPECT_NEAR(tiltAfter(true, inner, 40), 2.0, 1e-6);                           // the rolled foot left out
  EXPECT_NEAR(tiltAfter(false, inner, 20), 2.0 * std::exp(-0.8 * M_PI), 0.02);  // taken for flat
  EXPECT_NEAR(tiltAfter(true, mid, 20), tiltAfter(false, mid, 20), 1e-12);      // inside: the same
  // W_xi = W_xi_edge with the flag, on a moving configuration with the edge CoP on every other tick.
  std::srand(5);
  EstimatorParams p;
  p.tilt_correction_edge = true;
  StateEstimator est;
  est.initialize(p, m, 4.3, 0.01);
  est.reset(Anchor::left, L0);
  SensorInput in;
  in.W_R_imu = R_true * bias;
  for (int k = 0; k < 50; ++k) {
    in.s = m.homePosture() + 0.01 * Eigen::VectorXd::Random(n);
    in.s_dot = 0.2 * Eigen::VectorXd::Random(n);
    in.imu_omega = 0.05 * Eigen::Vector3d::Random();
    wrenches(k % 2 ? inner : mid, in.L_wrench, in.R_wrench);
    est.setInput(in);
    est.advance();
    EXPECT_LT((est.output().W_xi - est.output().W_xi_edge).norm(), 1e-12) << k;
  }
}

// estimation.anchor_unloaded_share: while the anchor foot carries (almost) nothing and the other foot the robot,
// leg odometry holds the other foot still. The robot turns about the right sole (J_R nu = 0, random joint
// velocities) with the left sole, the caller's anchor, in the air; the F/T readings put the load on the right foot.
// Cross-checked two ways: the estimated base twist and CoM velocity equal the true ones (the right sole still) with
// the hold, and without it they are off by the left sole's true velocity; at the hold's start and end the base pose
// does not jump (a still configuration gives the same estimate before and after); the caller's anchor stays left,
// and the anchor is held again only once its share reaches anchor_reloaded_share (hysteresis).
TEST_F(Fixture, AnUnloadedAnchorHandsTheOdometryToTheLoadedFootWithoutAJumpAndBackAtTheReloadedShare) {
  std::srand(7);
  model::Pose B;
  B.p = {0.1, 0.05, 0.55};
  B.R = model::expSO3(Eigen::Vector3d(0.04, -0.03, 0.4));
  const Eigen::VectorXd s = m.homePosture() + 0.05 * Eigen::VectorXd::Random(n);
  const Eigen::VectorXd s_dot = 0.3 * Eigen::VectorXd::Random(n);
  model::update(m, d, B, s);
  Eigen::MatrixXd JR(6, 6 + n), JL(6, 6 + n);
  model::frameJacobian(m, d, m.rightSoleFrame(), JR);
  model::frameJacobian(m, d, m.leftSoleFrame(), JL);
  Eigen::VectorXd nu(6 + n);
  nu.tail(n) = s_dot;
  nu.head<6>() = JR.leftCols<6>().fullPivLu().solve(-JR.rightCols(n) * s_dot);  // the right sole still
  const Eigen::Vector3d v_L = (JL * nu).head<3>();                             // the left sole's true velocity
  ASSERT_GT(v_L.norm(), 0.05);
  const model::Pose L = model::framePose(m, d, m.leftSoleFrame());
  auto input = [&](double fz_L, double fz_R, bool moving) {
    SensorInput in;
    in.s = s;
    in.s_dot = moving ? s_dot : Eigen::VectorXd::Zero(n);
    in.W_R_imu = B.R;
    in.imu_omega = moving ? Eigen::Vector3d(B.R.transpose() * nu.segment<3>(3)) : Eigen::Vector3d::Zero();
    in.L_wrench[2] = fz_L;
    in.R_wrench[2] = fz_R;
    return in;
  };
  for (const double share : {0.0, 0.05}) {
    EstimatorParams p;
    p.tilt_correction_hz = 0.0;  // the orientation is the IMU's: the test is about the position
    p.imu_orientation_cutoff_hz = 0.0;
    p.anchor_unloaded_share = share;
    StateEstimator est;
    est.initialize(p, m, 4.3, 0.01);
    est.reset(Anchor::left, L);
    SensorInput in = input(150.0, 150.0, false);  // both loaded, still
    est.setInput(in);
    est.advance();
    const Eigen::Vector3d p0 = est.output().W_H_B.p;
    EXPECT_LT((p0 - B.p).norm(), 1e-9);
    in = input(2.0, 300.0, false);  // the left foot unloaded: the hold starts, still no motion
    est.setInput(in);
    est.advance();
    EXPECT_LT((est.output().W_H_B.p - p0).norm(), 1e-9) << share;  // no jump
    EXPECT_EQ(est.output().anchor, Anchor::left);
    EXPECT_EQ(est.output().odometry_foot, share > 0 ? Anchor::right : Anchor::left);
    in = input(2.0, 300.0, true);  // moving about the right sole
    est.setInput(in);
    est.advance();
    const auto& o = est.output();
    const double err = (o.nu.head<3>() - nu.head<3>()).norm();
    if (share > 0) {
      EXPECT_LT(err, 1e-8);
      Eigen::MatrixXd Jc(3, 6 + n);
      model::comJacobian(m, d, Jc);
      EXPECT_LT((o.W_v_com - Jc * nu).norm(), 1e-8);
    } else {
      EXPECT_NEAR(err, v_L.norm(), 1e-8);  // the base velocity that holds the flying left sole still
    }
    if (share == 0) continue;
    // Hysteresis: a share between unloaded and reloaded keeps the right foot, the reloaded share gives it back,
    // with no jump (still configuration).
    in = input(30.0, 270.0, false);  // 0.1
    est.setInput(in);
    est.advance();
    EXPECT_EQ(est.output().odometry_foot, Anchor::right);
    const Eigen::Vector3d p1 = est.output().W_H_B.p;
    in = input(90.0, 210.0, false);  // 0.3 >= 0.2
    est.setInput(in);
    est.advance();
    EXPECT_EQ(est.output().odometry_foot, Anchor::left);
    EXPECT_LT((est.output().W_H_B.p - p1).norm(), 1e-9);
    // The caller makes the held foot the anchor: its pose is kept (no jump either).
    in = input(2.0, 300.0, false);
    est.setInput(in);
    est.advance();
    EXPECT_EQ(est.output().odometry_foot, Anchor::right);
    const Eigen::Vector3d p2 = est.output().W_H_B.p;
    est.setAnchor(Anchor::right);
    est.setInput(in);
    est.advance();
    EXPECT_EQ(est.output().anchor, Anchor::right);
    EXPECT_EQ(est.output().odometry_foot, Anchor::right);
    EXPECT_LT((est.output().W_H_B.p - p2).norm(), 1e-9);
  }
}

TEST(EstimatorParams, AReloadedShareBelowTheUnloadedShareIsRejectedNamingTheFields) {
  EstimatorParams p;
  p.anchor_unloaded_share = 0.1;
  p.anchor_reloaded_share = 0.05;
  const std::string msg = dcmwalk::testing::configErrorOf([&] { validateParams(p, "estimation"); });
  EXPECT_NE(msg.find("estimation.anchor_reloaded_share"), std::string::npos) << msg;
  EXPECT_NE(msg.find("estimation.anchor_unloaded_share"), std::string::npos) << msg;
  p.anchor_unloaded_share = 0.0;  // off: the other field is not read
  EXPECT_NO_THROW(validateParams(p, "estimation"));
}
