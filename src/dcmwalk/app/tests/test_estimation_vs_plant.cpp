#include <gtest/gtest.h>

#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_runner.hpp"
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/estimation/state_estimator.hpp"
#include "dcmwalk/sim/plant.hpp"

using namespace dcmwalk;

// The estimator (leg odometry + IMU + kinematics + F/T) and the simulator's ground truth are two independent
// ways to the base pose, the CoM and the ZMP: they agree on the standing robot.
TEST(EstimatorOnPlant, StandingEstimateMatchesSimulatorGroundTruth) {
  const app::Config c = app::loadConfig({}, {});
  model::RobotModel m(c.robot_config);
  sim::Plant plant(c.robot_config, c.sim, 0);
  plant.reset();
  estimation::StateEstimator est;
  est.initialize(c.estimation, m, c.planner.omega(), c.sim.control_dt);
  model::Pose A = plant.leftSolePose();
  est.reset(estimation::Anchor::left, A);
  sim::JointCommand cmd;
  cmd.s_des = plant.homePosture();
  cmd.s_dot_des = Eigen::VectorXd::Zero(m.nJoints());
  estimation::SensorInput in;
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(plant.step(cmd));
    const auto& sr = plant.sensors();
    app::readSensors(sr, in);
    est.setInput(in);
    est.advance();
    const auto& o = est.output();
    const double tol_p = 2e-3;
    EXPECT_LT((o.W_H_B.p - plant.basePose().p).norm(), tol_p) << "tick " << k;
    EXPECT_LT((o.W_p_com - plant.comPosition()).norm(), tol_p) << "tick " << k;
    EXPECT_LT((o.W_v_com.head<2>()).norm(), 0.05) << "tick " << k;
    ASSERT_TRUE(o.zmp_valid);
    if (k < 5) continue;  // the first ticks after the reset: the F/T sample lags the contact forces by 1 ms
    EXPECT_LT((o.W_zmp - sr.W_p_zmp.head<2>()).norm(), 2e-3) << "tick " << k;
    EXPECT_LT((o.W_zmp - plant.contactCoP().head<2>()).norm(), 3e-3) << "tick " << k;
    if (k == 99) {
      std::cout << "base " << o.W_H_B.p.transpose() << " true " << plant.basePose().p.transpose() << "\ncom "
                << o.W_p_com.transpose() << " true " << plant.comPosition().transpose() << "\nzmp "
                << o.W_zmp.transpose() << " plant " << sr.W_p_zmp.transpose() << " cop "
                << plant.contactCoP().transpose() << "\n";
    }
  }
}
