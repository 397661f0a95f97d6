// The plant's cost switches (issue 13) keep its physics: the body-on-floor test by distance finds the touch MuJoCo's
// contacts find, and sensors computed only where sampled read the same as sensors computed every physics step.
#include <gtest/gtest.h>

#include "dcmwalk/sim/plant.hpp"

using namespace dcmwalk;
using namespace dcmwalk::sim;

namespace {
model::RobotConfig icubConfig() { return model::RobotConfig::load("icub_v2_5"); }

JointCommand home(const Plant& p) {
  JointCommand c;
  c.s_des = p.homePosture();
  c.s_dot_des = Eigen::VectorXd::Zero(p.nJoints());
  return c;
}
}  // namespace

TEST(PlantCostSwitches, BodyContactByDistanceEndsTheEpisodeAtTheStepOfMujocosFirstContact) {
  const model::RobotConfig cfg = icubConfig();
  std::string reason[2];
  double t_fall[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    SimParams sp;
    sp.profile = "nominal";
    sp.fall_tilt_deg = 179;  // only the body-contact check ends the episode
    sp.fall_height_drop = 10;
    sp.body_contact_check = k == 0 ? "contacts" : "distance";
    Plant p(cfg, sp, 11);
    p.addPush({cfg.torso_frame, Eigen::Vector3d(400, 0, 0), 1.0, 0.2});
    const JointCommand c = home(p);
    while (p.time() < 5.0 - 1e-9 && p.step(c)) {
    }
    ASSERT_TRUE(p.fell()) << sp.body_contact_check;
    reason[k] = p.fallReason();
    t_fall[k] = p.fallTime();
  }
  EXPECT_NE(reason[0].find("touched the floor"), std::string::npos) << reason[0];
  EXPECT_EQ(reason[0], reason[1]);
  EXPECT_EQ(t_fall[0], t_fall[1]);  // the same physics step
}

TEST(PlantCostSwitches, SensorsOnlyWhereSampledReadBitForBitAsSensorsEveryStep) {
  const model::RobotConfig cfg = icubConfig();
  SimParams a, b;
  a.profile = b.profile = "nominal";
  a.sensors_every_step = true;
  b.sensors_every_step = false;
  Plant pa(cfg, a, 3), pb(cfg, b, 3);
  pa.addPush({cfg.torso_frame, Eigen::Vector3d(30, 20, 0), 0.3, 0.2});  // some motion for the IMU to see
  pb.addPush({cfg.torso_frame, Eigen::Vector3d(30, 20, 0), 0.3, 0.2});
  const JointCommand c = home(pa);
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(pa.step(c), pb.step(c));
    const SensorReadings &x = pa.sensors(), &y = pb.sensors();
    ASSERT_EQ(x.imu_acc, y.imu_acc) << "tick " << k;
    ASSERT_EQ(x.imu_omega, y.imu_omega) << "tick " << k;
    ASSERT_EQ(x.W_R_imu, y.W_R_imu) << "tick " << k;
    ASSERT_EQ(x.s, y.s) << "tick " << k;
    ASSERT_EQ(x.L_f_left, y.L_f_left) << "tick " << k;
    ASSERT_EQ(x.R_f_right, y.R_f_right) << "tick " << k;
    ASSERT_EQ(pa.qpos(), pb.qpos()) << "tick " << k;
  }
  EXPECT_GT(pa.sensors().imu_omega.norm(), 1e-4);  // the IMU saw the push
}
