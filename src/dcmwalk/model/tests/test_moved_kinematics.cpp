// updateFromIdentityBase (the kinematics of a configuration from a pass at the identity base, moved rigidly)
// against a full update() at the same configuration.
#include <gtest/gtest.h>

#include <random>

#include "dcmwalk/model/robot_model.hpp"

using namespace dcmwalk::model;

namespace {

const RobotModel& icubModel() {
  static RobotModel m(RobotConfig::load("icub_v2_5"));
  return m;
}

Eigen::VectorXd randomJoints(std::mt19937& rng, const RobotModel& m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd s(m.nJoints());
  for (int i = 0; i < m.nJoints(); ++i)
    s[i] = m.jointPositionMin()[i] + u(rng) * (m.jointPositionMax()[i] - m.jointPositionMin()[i]);
  return s;
}

}  // namespace

TEST(RobotModel, MovedIdentityPassMatchesFullUpdateTo1e12) {
  const RobotModel& m = icubModel();
  RobotData at_identity(m), moved(m), full(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int frames[] = {m.leftSoleFrame(), m.rightSoleFrame(), m.torsoFrame(), m.baseFrame(),
                        m.frameIndex(m.config().imu_frame)};
  Eigen::MatrixXd J1(6, m.nv()), J2(6, m.nv()), Jc1(3, m.nv()), Jc2(3, m.nv());
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd s = randomJoints(rng, m);
    Pose W_H_B;
    W_H_B.p = Eigen::Vector3d(u(rng), u(rng), 0.6 + 0.1 * u(rng)) * 3.0;
    W_H_B.R = expSO3(Eigen::Vector3d(u(rng), u(rng), 3.0 * u(rng)));
    update(m, at_identity, Pose::identity(), s);
    ASSERT_TRUE(updateFromIdentityBase(m, moved, at_identity, W_H_B, s));
    update(m, full, W_H_B, s);
    for (int f : frames) {
      const Pose a = framePose(m, moved, f), b = framePose(m, full, f);
      EXPECT_LT((a.p - b.p).cwiseAbs().maxCoeff(), 1e-12) << "frame " << f;
      EXPECT_LT((a.R - b.R).cwiseAbs().maxCoeff(), 1e-12) << "frame " << f;
      frameJacobian(m, moved, f, J1);
      frameJacobian(m, full, f, J2);
      EXPECT_LT((J1 - J2).cwiseAbs().maxCoeff(), 1e-12) << "frame " << f;
    }
    EXPECT_LT((comPosition(m, moved) - comPosition(m, full)).cwiseAbs().maxCoeff(), 1e-12);
    comJacobian(m, moved, Jc1);
    comJacobian(m, full, Jc2);
    EXPECT_LT((Jc1 - Jc2).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(RobotModel, MovedPassRefusesASourceAtAnotherConfiguration) {
  const RobotModel& m = icubModel();
  RobotData src(m), dst(m);
  std::mt19937 rng(3);
  const Eigen::VectorXd s = randomJoints(rng, m);
  Pose B;
  B.p = Eigen::Vector3d(0.1, 0.0, 0.5);
  update(m, src, B, s);  // not at the identity base
  EXPECT_FALSE(updateFromIdentityBase(m, dst, src, Pose::identity(), s));
  update(m, src, Pose::identity(), s);
  Eigen::VectorXd s2 = s;
  s2[3] += 1e-9;  // other joint positions
  EXPECT_FALSE(updateFromIdentityBase(m, dst, src, B, s2));
  EXPECT_TRUE(updateFromIdentityBase(m, dst, src, B, s));
}
