// The estimator takes every kinematic quantity from one pass at the identity base, moved to the estimated base
// (state_estimator.cpp, step 3): cross-check against a separate kinematics pass at the estimated base.
#include <gtest/gtest.h>

#include "dcmwalk/estimation/state_estimator.hpp"

using namespace dcmwalk;
using namespace dcmwalk::estimation;

TEST(StateEstimatorKinematics, SolesComAndAnchorVelocityEqualAPassAtTheEstimatedBaseForEitherAnchor) {
  const model::RobotModel m(model::RobotConfig::load("icub_v2_5"));
  model::RobotData d(m);
  const int n = m.nJoints();
  std::srand(7);
  for (const Anchor anchor : {Anchor::left, Anchor::right}) {
    StateEstimator est;
    est.initialize(EstimatorParams{}, m, 4.3, 0.01);
    model::Pose A;
    A.p = {0.4, -0.2, 0.0};
    A.R = model::expSO3(Eigen::Vector3d(0.0, 0.0, 0.9));
    est.reset(anchor, A);
    SensorInput in;
    in.s = m.homePosture() + 0.1 * Eigen::VectorXd::Random(n);
    in.s_dot = 0.5 * Eigen::VectorXd::Random(n);
    in.W_R_imu = model::expSO3(Eigen::Vector3d(0.1, -0.05, 1.2));
    in.imu_omega = Eigen::Vector3d(0.3, -0.2, 0.4);
    est.setInput(in);
    est.advance();
    const EstimatedState& o = est.output();
    // The independent way: update the kinematics at the estimated base and read everything there.
    model::update(m, d, o.W_H_B, o.s);
    const model::Pose L = model::framePose(m, d, m.leftSoleFrame()), R = model::framePose(m, d, m.rightSoleFrame());
    EXPECT_LT((o.W_H_L.p - L.p).norm(), 1e-12);
    EXPECT_LT((o.W_H_L.R - L.R).norm(), 1e-12);
    EXPECT_LT((o.W_H_R.p - R.p).norm(), 1e-12);
    EXPECT_LT((o.W_H_R.R - R.R).norm(), 1e-12);
    EXPECT_LT(((anchor == Anchor::left ? L : R).p - A.p).norm(), 1e-12);  // the anchor sole where it was put
    EXPECT_LT((o.W_p_com - model::comPosition(m, d)).norm(), 1e-12);
    Eigen::MatrixXd J(6, 6 + n), Jc(3, 6 + n);
    model::frameJacobian(m, d, anchor == Anchor::left ? m.leftSoleFrame() : m.rightSoleFrame(), J);
    model::comJacobian(m, d, Jc);
    EXPECT_LT((J.topRows<3>() * o.nu).norm(), 1e-12);  // the anchor sole does not slide
    EXPECT_LT((o.W_v_com - Jc * o.nu).norm(), 1e-12);
  }
}
