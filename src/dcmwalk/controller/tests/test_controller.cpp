// WalkingController on a kinematic robot: the measured joints are the commanded ones (a perfect position servo),
// the IMU reads the IK's desired base orientation, and each foot in contact carries its share of the weight at
// the sole origin. Enough to run every block of the tick through standing, walking, replanning and stopping.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/model/robot_config.hpp"

#include "dcmwalk/common/test_alloc_counter.hpp"  // this binary counts its heap allocations
using dcmwalk::testing::g_allocs;
using dcmwalk::testing::g_count_allocs;

using namespace dcmwalk;
using namespace dcmwalk::controller;

namespace {

const model::RobotModel& icub() {
  static model::RobotModel m(model::RobotConfig::load("icub_v2_5"));
  return m;
}

ControllerParams paramsFor(const std::string& dcm, const std::string& wb) {
  ControllerParams p;
  p.dcm_controller.type = dcm;
  p.wholebody.mode = wb;
  // The kinematic robot's F/T readings are exact and constant under load while it moves: to the sensor monitor
  // (estimation/sensor_monitor.hpp) a frozen sensor. Its frozen test is off here; the contact tests stay on.
  p.estimation.sensor_monitor.frozen_ticks = 0;
  return p;
}

/// A perfect robot: joints at the command, base where the IK wants it, weight on the feet in contact.
struct KinematicRobot {
  estimation::SensorInput in;
  /// In the home posture, the IMU turned so that the soles face `heading` [rad].
  explicit KinematicRobot(const model::RobotModel& m, double heading = 0.0) {
    in.s = m.homePosture();
    in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
    model::RobotData d(m);
    model::update(m, d, model::Pose::identity(), in.s);
    const double yaw0 = yawOf(model::framePose(m, d, m.leftSoleFrame()).R);
    in.W_R_imu = rotZ(heading - yaw0) * model::framePose(m, d, m.frameIndex(m.config().imu_frame)).R;
  }
  void follow(const ControllerOutput& o, double weight) {
    in.s = o.s_des;
    if (!o.position_mode) in.s += 0.01 * o.s_dot_des;
    in.s_dot = o.s_dot_des;
    if (o.ik_status != wholebody::IkStatus::not_initialized) in.W_R_imu = o.W_H_B_des.R;
    const bool l = o.ref.feet[0].in_contact, r = o.ref.feet[1].in_contact;
    const double share = (l && r) ? 0.5 : 1.0;
    in.L_wrench.setZero();
    in.R_wrench.setZero();
    if (l) in.L_wrench[2] = share * weight;
    if (r) in.R_wrench[2] = share * weight;
  }
};

/// Runs `ticks` ticks from time t; returns the number of heap allocations inside advance().
long run(WalkingController& c, KinematicRobot& robot, double& t, int ticks) {
  const double weight = icub().totalMass() * 9.81;
  long allocs = 0;
  for (int k = 0; k < ticks; ++k, t += c.params().dt) {
    c.setInput(robot.in, t);
    g_allocs = 0;
    g_count_allocs = true;
    const bool ok = c.advance();
    g_count_allocs = false;
    allocs += g_allocs;
    EXPECT_TRUE(ok) << "tick at t = " << t;
    robot.follow(c.output(), weight);
  }
  return allocs;
}

/// An mpc controller with the given whole-body mode, 20 ticks into standing on the kinematic robot, and the joint
/// positions it commanded last (the guards' tests below start from it).
struct TwentyTicksIn {
  WalkingController c;
  KinematicRobot robot{icub()};
  double t = 0.0;
  Eigen::VectorXd s_last;
  explicit TwentyTicksIn(const char* wholebody_mode) {
    c.initialize(paramsFor("mpc", wholebody_mode), icub());
    run(c, robot, t, 20);
    s_last = c.output().s_des;
  }
};

/// A controller with params `p` on the kinematic robot `robot`: 50 ticks standing, then 150 ticks into a walk at
/// 0.15 m/s for 4 s. Returns the heap allocations inside advance() over those ticks.
long startWalking(WalkingController& c, const ControllerParams& p, KinematicRobot& robot, double& t) {
  c.initialize(p, icub());
  long allocs = run(c, robot, t, 50);
  c.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 4.0));
  return allocs + run(c, robot, t, 150);
}

/// Ticks on until the early single support of a left swing (less than 0.05 s after its planned lift-off).
void runToEarlyLeftSwing(WalkingController& c, KinematicRobot& robot, double& t) {
  for (int k = 0; k < 200 && !(c.output().ref.phase == planner::Phase::RightStance &&
                               c.output().plan_time - c.plan().footsteps()[c.output().ref.step_index].t_liftoff < 0.05);
       ++k)
    run(c, robot, t, 1);
}

int jointIndex(const std::string& name) {
  const auto& names = icub().jointNames();
  const int j = static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
  EXPECT_LT(j, static_cast<int>(names.size())) << name;
  return j;
}

}  // namespace

TEST(WalkingController, AdvanceNeverAllocatesInAnyArchitecture) {
  for (const char* dcm : {"mpc", "instantaneous"})
    for (const char* wb : {"position", "velocity"}) {
      WalkingController c;
      c.initialize(paramsFor(dcm, wb), icub());
      KinematicRobot robot(icub());
      double t = 0.0;
      long allocs = run(c, robot, t, 50);  // standing
      c.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 2.0));
      allocs += run(c, robot, t, 150);  // starting and walking
      EXPECT_TRUE(c.walking()) << dcm << "+" << wb;
      c.setCommand(planner::WalkCommand::velocity(0.1, 0.1, 1.0));  // a replan while walking
      allocs += run(c, robot, t, 150);
      EXPECT_EQ(allocs, 0) << dcm << "+" << wb;
      EXPECT_EQ(c.replans(), 1);
    }
}

// The session-6 paths of the tick (the accelerometer's support force in the F/T monitor, the edge-aware tilt
// correction, the level landing) run without allocation too. Two position-IK controllers get the same readings
// (those the robot following the first one makes): the accelerometer at +g, and from the first single support
// on the IMU rolled by 2 deg and each loaded sole's CoP on its toe edge, so that the stance foot's estimated tilt
// (2 deg > the 0.3 deg deadband) is corrected. The second has step_adjustment.level_landing off: its joint
// commands equal the first's to the bit until the correction acts, and differ after it.
TEST(WalkingController, TheAccelerometerEdgeTiltAndLevelLandingPathsNeverAllocateAndTheOffSwitchRestoresTheOld) {
  for (const char* dcm : {"mpc", "instantaneous"}) {
    ControllerParams p = paramsFor(dcm, "position");
    ASSERT_TRUE(p.step_adjustment.level_landing);
    WalkingController on, off;
    on.initialize(p, icub());
    p.step_adjustment.level_landing = false;
    off.initialize(p, icub());
    KinematicRobot robot(icub());
    const model::RobotConfig& rc = icub().config();
    const double weight = icub().totalMass() * 9.81, toe = rc.foot_offset_x + 0.5 * rc.foot_length;
    const Eigen::Matrix3d roll = Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
    bool tilted = false;
    long allocs = 0;
    double diff_before = 0.0, diff_after = 0.0;
    double t = 0.0;
    for (int k = 0; k < 400; ++k, t += on.params().dt) {
      if (k == 50) {
        on.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 2.0));
        off.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 2.0));
      }
      robot.in.imu_acc = robot.in.W_R_imu.transpose() * Eigen::Vector3d(0.0, 0.0, 9.81);
      on.setInput(robot.in, t);
      off.setInput(robot.in, t);
      g_allocs = 0;
      g_count_allocs = true;
      const bool ok = on.advance() && off.advance();
      g_count_allocs = false;
      allocs += g_allocs;
      ASSERT_TRUE(ok) << dcm << " t = " << t;
      const double diff = (on.output().s_des - off.output().s_des).cwiseAbs().maxCoeff();
      (tilted ? diff_after : diff_before) = std::max(tilted ? diff_after : diff_before, diff);
      tilted = tilted || (on.walking() && on.output().ref.phase != planner::Phase::DoubleSupport);
      robot.follow(on.output(), weight);
      if (tilted) {
        robot.in.W_R_imu = roll * robot.in.W_R_imu;
        robot.in.L_wrench[4] = -robot.in.L_wrench[2] * toe;  // tau_y = -f_z x_CoP: the CoP on the toe edge
        robot.in.R_wrench[4] = -robot.in.R_wrench[2] * toe;
      }
    }
    EXPECT_EQ(allocs, 0) << dcm;
    EXPECT_TRUE(tilted) << dcm;
    EXPECT_EQ(diff_before, 0.0) << dcm;  // off restores the old commands to the bit while nothing is tilted
    EXPECT_GT(diff_after, 1e-4) << dcm;  // [rad] the correction acted
  }
}

TEST(WalkingController, ACommandGivenBeforeTheFirstTickStartsTheWalkAtThatTick) {
  WalkingController c;
  c.initialize(paramsFor("mpc", "position"), icub());
  c.setCommand(planner::WalkCommand::velocity(0.1, 0.0, 2.0));
  EXPECT_FALSE(c.started());
  KinematicRobot robot(icub());
  double t = 3.0;
  run(c, robot, t, 1);
  EXPECT_TRUE(c.started());
  EXPECT_TRUE(c.walking());
  EXPECT_DOUBLE_EQ(c.output().plan_time, 0.0);
  ASSERT_FALSE(c.footsteps().empty());
  EXPECT_GT(c.footsteps().front().t_liftoff, 3.0);  // footsteps are in the caller's time
  EXPECT_NEAR(c.planEndTime(), 3.0 + c.plan().duration(), 1e-12);
}

TEST(WalkingController, StandsAtRestUntilCommandedAndTheFeetStartWhereTheLeftSoleWasAnchored) {
  WalkingController c;
  c.initialize(paramsFor("instantaneous", "position"), icub());
  model::Pose L = model::Pose::identity();
  L.p = Eigen::Vector3d(1.0, -2.0, 0.3);  // z is put on the ground
  L.R = rotZ(0.7);
  c.reset(L);
  KinematicRobot robot(icub(), 0.7);
  double t = 0.0;
  run(c, robot, t, 100);
  EXPECT_FALSE(c.walking());
  const auto& o = c.output();
  EXPECT_NEAR((o.estimate.W_H_L.p - Eigen::Vector3d(1.0, -2.0, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(yawOf(o.estimate.W_H_L.R), 0.7, 1e-9);
  // At rest the references are the stance's: the DCM and the CoM over the middle of the foot rectangles.
  EXPECT_NEAR((o.ref.W_xi - o.ref.W_p_com.head<2>()).norm(), 0.0, 1e-9);
  EXPECT_LT((o.estimate.W_p_com.head<2>() - o.ref.W_p_com.head<2>()).norm(), 0.01);
}

TEST(WalkingController, ReadingsThatAreNotFiniteHoldThePreviousCommand) {
  WalkingController c;
  c.initialize(paramsFor("mpc", "velocity"), icub());
  KinematicRobot robot(icub());
  double t = 0.0;
  run(c, robot, t, 20);
  const Eigen::VectorXd before = c.output().s_dot_des;
  estimation::SensorInput bad = robot.in;
  bad.s[3] = NAN;
  c.setInput(bad, t);
  EXPECT_FALSE(c.advance());
  EXPECT_EQ(c.output().s_dot_des, before);
  bad = robot.in;
  bad.R_wrench[2] = INFINITY;
  c.setInput(bad, t);
  EXPECT_FALSE(c.advance());
  c.setInput(robot.in, t);  // good readings again: the tick runs
  EXPECT_TRUE(c.advance());
  EXPECT_TRUE(c.output().s_dot_des.allFinite());
}

TEST(WalkingController, ReadingsOfTheWrongSizeAreAConfigErrorNamingTheField) {
  WalkingController c;
  c.initialize(paramsFor("mpc", "position"), icub());
  estimation::SensorInput in;
  in.s = Eigen::VectorXd::Zero(3);
  in.s_dot = Eigen::VectorXd::Zero(3);
  try {
    c.setInput(in, 0.0);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.s"), std::string::npos) << e.what();
  }
}

TEST(WalkingController, StopEndsTheWalkEarlierThanThePlanAndKeepsTheLandedSteps) {
  WalkingController c;
  c.initialize(paramsFor("mpc", "position"), icub());
  KinematicRobot robot(icub());
  double t = 0.0;
  run(c, robot, t, 10);
  c.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 10.0));
  const double end_planned = c.planEndTime();
  run(c, robot, t, 250);
  const double t_stop = t;
  size_t landed = 0;
  for (const auto& f : c.footsteps()) landed += f.t_touchdown <= t_stop;
  c.stop();
  EXPECT_LT(c.planEndTime(), end_planned - 3.0);
  size_t kept = 0;
  for (const auto& f : c.footsteps()) kept += f.t_touchdown <= t_stop;
  EXPECT_EQ(kept, landed);
  run(c, robot, t, static_cast<int>((c.planEndTime() - t) / 0.01) + 5);
  EXPECT_FALSE(c.walking());
  // At rest after the stop: the feet side by side (the same heading, a step width apart).
  const auto& o = c.output();
  EXPECT_NEAR((o.ref.feet[0].W_p - o.ref.feet[1].W_p).norm(), c.params().planner.step_width_nominal, 0.02);
}

TEST(WalkingController, AGoalInTheStanceFrameIsTurnedIntoTheWorldByTheFeetHeading) {
  WalkingController c;
  c.initialize(paramsFor("mpc", "position"), icub());
  model::Pose L = model::Pose::identity();
  L.R = rotZ(M_PI / 2);  // facing +y
  c.reset(L);
  KinematicRobot robot(icub(), M_PI / 2);
  double t = 0.0;
  run(c, robot, t, 5);
  const planner::PlanSample& ps0 = c.output().ref;
  const Eigen::Vector3d mid0 = 0.5 * (ps0.feet[0].W_p + ps0.feet[1].W_p);
  c.setGoalInStanceFrame(0.5, 0.0, 0.0);  // half a metre forward = +y in W
  planner::PlanSample end;
  c.plan().sample(c.plan().duration(), end);
  const Eigen::Vector3d mid1 = 0.5 * (end.feet[0].W_p + end.feet[1].W_p);
  EXPECT_NEAR(mid1.x() - mid0.x(), 0.0, 0.02);
  EXPECT_NEAR(mid1.y() - mid0.y(), 0.5, 0.02);
}

TEST(WalkingController, AnEstimateThatIsNotFiniteLatchesASafeHoldNamingTheBlockAndTheTime) {
  for (const char* wb : {"position", "velocity"}) {
    TwentyTicksIn w(wb);
    auto& [c, robot, t, s_last] = w;
    estimation::SensorInput bad = robot.in;
    bad.W_R_imu.setConstant(1.7e308);  // finite readings whose base velocity estimate overflows
    bad.imu_omega.setConstant(1.0);
    c.setInput(bad, t);
    EXPECT_FALSE(c.advance());
    const auto& o = c.output();
    ASSERT_TRUE(o.fault.active) << wb;
    EXPECT_STREQ(o.fault.block, "estimation");
    EXPECT_DOUBLE_EQ(o.fault.t, t);
    EXPECT_TRUE(o.s_dot_des.isZero());
    if (std::string(wb) == "position") EXPECT_EQ(o.s_des, s_last);
    c.setInput(robot.in, t + 0.01);  // latched: good readings do not resume the walk
    EXPECT_FALSE(c.advance());
    EXPECT_TRUE(c.output().s_dot_des.isZero());
    c.reset();  // until reset()
    c.setInput(robot.in, t + 0.02);
    EXPECT_TRUE(c.advance());
    EXPECT_FALSE(c.output().fault.active);
  }
}

// The guards after the estimate (above) and after each later block: a NaN in the plan sample, the desired ZMP,
// the desired CoM or the joint command latches the safe hold naming that block, at that tick, servos holding the
// last finite command (position: the joint positions of the previous tick, zero velocities).
TEST(WalkingController, ANonFiniteOutputOfAnyBlockLatchesASafeHoldNamingThatBlock) {
  for (const char* wb : {"position", "velocity"})
    for (const char* block : {"references", "dcm_controller", "zmp_com", "wholebody"}) {
      TwentyTicksIn w(wb);
      auto& [c, robot, t, s_last] = w;
      c.injectNonFinite(block);
      c.setInput(robot.in, t);
      EXPECT_FALSE(c.advance()) << wb << " " << block;
      const auto& o = c.output();
      ASSERT_TRUE(o.fault.active) << wb << " " << block;
      EXPECT_STREQ(o.fault.block, block);
      EXPECT_DOUBLE_EQ(o.fault.t, t);
      EXPECT_TRUE(o.s_dot_des.isZero()) << wb << " " << block;
      EXPECT_TRUE(o.s_des.allFinite());
      if (std::string(wb) == "position") EXPECT_EQ(o.s_des, s_last) << block;
    }
  WalkingController c;
  EXPECT_THROW(c.injectNonFinite("planner"), ConfigError);
}

TEST(WalkingController, AnInjectedQpFailureIsCaughtByTheIkFallbacksWithoutAFault) {
  WalkingController c;
  ControllerParams p = paramsFor("mpc", "position");
  p.wholebody.fallback = "hold";  // the fallback below the least-squares one (tested next)
  c.initialize(p, icub());
  KinematicRobot robot(icub());
  double t = 0.0;
  run(c, robot, t, 10);
  c.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 2.0));
  run(c, robot, t, 100);
  c.injectIkFailures(5);
  Eigen::VectorXd prev = c.output().s_dot_des;
  for (int k = 0; k < 5; ++k) {
    run(c, robot, t, 1);
    EXPECT_TRUE(c.output().ik_warning);
    EXPECT_EQ(c.output().ik_status, wholebody::IkStatus::held);
    // Position variant: the previous solution continued at 0.9 of its speed per held tick.
    EXPECT_NEAR((c.output().s_dot_des - 0.9 * prev).norm(), 0.0, 1e-9 * (1.0 + prev.norm()));
    prev = c.output().s_dot_des;
  }
  run(c, robot, t, 1);
  EXPECT_FALSE(c.output().ik_warning);
  EXPECT_FALSE(c.output().fault.active);
}

// A 0.5 s QP outage mid-walk: the IK's least-squares fallback (wholebody.fallback = least_squares, the default)
// solves every tick of it, the walk goes on tracking the plan's feet and layer 2's CoM, without allocation and
// without a fault.
TEST(WalkingController, AHalfSecondQpOutageIsBridgedByTheLeastSquaresFallback) {
  for (const std::string wb : {"position", "velocity"}) {
    WalkingController c;
    c.initialize(paramsFor("mpc", wb), icub());
    KinematicRobot robot(icub());
    double t = 0.0;
    run(c, robot, t, 10);
    c.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 3.0));
    run(c, robot, t, 100);
    c.injectIkFailures(50);
    double foot = 0.0, com = 0.0;
    long allocs = 0;
    for (int k = 0; k < 50; ++k) {
      allocs += run(c, robot, t, 1);
      const ControllerOutput& o = c.output();
      EXPECT_EQ(o.ik_status, wholebody::IkStatus::least_squares) << wb << " tick " << k;
      EXPECT_TRUE(o.ik_warning);
      foot = std::max({foot, (o.estimate.W_H_L.p - o.ref.feet[0].W_p).norm(),
                       (o.estimate.W_H_R.p - o.ref.feet[1].W_p).norm()});
      com = std::max(com, (o.estimate.W_p_com.head<2>() - o.W_com_des).norm());
    }
    EXPECT_EQ(allocs, 0) << wb;
    EXPECT_LT(foot, 5e-3) << wb;
    EXPECT_LT(com, 5e-3) << wb;
    run(c, robot, t, 1);
    EXPECT_EQ(c.output().ik_status, wholebody::IkStatus::ok) << wb;
    EXPECT_FALSE(c.output().fault.active) << wb;
  }
}

// A late tick (the caller's clock jumped by 4 periods: the servos held the command for 3): with
// controller.integration = elapsed, the integrated states move by the elapsed time, in step with the plan sampled
// at the caller's clock (the ZMP-CoM desired CoM by 4 dt times its velocity, the position-mode IK's joints by
// 4 dt times their velocity); with nominal, by one period.
TEST(WalkingController, ALateTickIsIntegratedOverTheElapsedTime) {
  for (const std::string integration : {"elapsed", "nominal"}) {
    ControllerParams p = paramsFor("instantaneous", "position");
    p.timing.integration = integration;
    WalkingController c;
    c.initialize(p, icub());
    KinematicRobot robot(icub());
    double t = 0.0;
    run(c, robot, t, 10);
    c.setCommand(planner::WalkCommand::velocity(0.15, 0.0, 3.0));
    run(c, robot, t, 100);
    const Eigen::Vector2d com0 = c.output().W_com_des;
    const Eigen::VectorXd s0 = c.output().s_des;
    t += 3 * p.dt;  // three ticks not run
    run(c, robot, t, 1);
    const double h = (integration == "elapsed" ? 4 : 1) * p.dt;
    const ControllerOutput& o = c.output();
    ASSERT_GT(o.W_com_dot_des.norm(), 0.01);
    EXPECT_LT((o.W_com_des - com0 - h * o.W_com_dot_des).norm(), 1e-9) << integration;
    EXPECT_LT((o.s_des - s0 - h * o.s_dot_des).norm(), 1e-9) << integration;
    EXPECT_FALSE(o.fault.active);
  }
}

TEST(WalkingController, TheLateTickBoundIsCheckedNamingTheField) {
  ControllerParams p = paramsFor("mpc", "position");
  p.timing.max_late_ticks = 0.5;
  WalkingController c;
  try {
    c.initialize(p, icub());
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.max_late_ticks"), std::string::npos) << e.what();
  }
}

// Step adjustment on (step_adjustment.enabled): a walk whose DCM stays in the stance foot's capture region never
// adjusts a step, so advance() still never allocates; a DCM error of about 5 cm in single support (a stance
// ankle roll velocity of 3 rad/s added to the readings: the estimated body rolls about the ankle) retargets the
// swing in flight, with the swing foot reference continuous (no jump at the adjusting tick).
TEST(WalkingController, StepAdjustmentAllocatesOnlyOnTheTicksThatAdjustAndRetargetsTheSwingWithoutAJump) {
  for (const char* dcm : {"mpc", "instantaneous"}) {
    ControllerParams p = paramsFor(dcm, "position");
    p.step_adjustment.enabled = true;
    WalkingController c;
    KinematicRobot robot(icub());
    double t = 0.0;
    const long allocs = startWalking(c, p, robot, t);
    EXPECT_EQ(allocs, 0) << dcm;
    EXPECT_EQ(c.stepAdjustments(), 0) << dcm;
    // Run to the early single support of a left swing, then add the ankle roll velocity.
    const double weight = icub().totalMass() * 9.81;
    runToEarlyLeftSwing(c, robot, t);
    ASSERT_EQ(c.output().ref.phase, planner::Phase::RightStance) << dcm;
    const planner::Footstep planned = c.plan().footsteps()[c.output().ref.step_index];
    const int ankle = jointIndex("r_ankle_roll");
    Eigen::Vector3d foot_prev = c.output().ref.feet[0].W_p;
    double jump = 0.0;
    for (int k = 0; k < 15 && c.stepAdjustments() == 0; ++k, t += c.params().dt) {
      robot.in.s_dot[ankle] += 3.0;
      c.setInput(robot.in, t);
      ASSERT_TRUE(c.advance());
      robot.follow(c.output(), weight);
      jump = std::max(jump, (c.output().ref.feet[0].W_p - foot_prev).norm());
      foot_prev = c.output().ref.feet[0].W_p;
    }
    ASSERT_GT(c.stepAdjustments(), 0) << dcm;
    EXPECT_LT(jump, 0.01) << dcm;  // < 1 m/s at 100 Hz: the swing reference does not jump
    const planner::Footstep& adjusted = c.plan().footsteps()[c.output().ref.step_index];
    EXPECT_EQ(adjusted.foot, planner::Foot::Left);
    EXPECT_EQ(c.output().ref.phase, planner::Phase::RightStance);
    EXPECT_GT((adjusted.pose.W_p - planned.pose.W_p).norm(), 0.01) << dcm;
  }
}

// In a double support before a footstep whose lift-off is more than 0.12 s away (the step timing tests start there).
static bool doubleSupportAhead(const WalkingController& c) {
  const auto& fs = c.plan().footsteps();
  return c.output().ref.phase == planner::Phase::DoubleSupport && c.output().ref.step_index < (int)fs.size() &&
         fs[c.output().ref.step_index].t_liftoff - c.output().plan_time > 0.12;
}

// Step timing on (step_timing.enabled, simplified/liftoff_timing.hpp): a walk whose DCM is capturable at every
// lift-off never delays one, so advance() never allocates; a lateral DCM error in double support (both ankle rolls'
// velocity readings offset by 3 rad/s: the estimated body rolls about the ankles) delays the next lift-off, with
// the DCM, CoM and feet references continuous at every tick (no jump where the plan is regenerated).
TEST(WalkingController, StepTimingDelaysTheLiftoffOnlyWhenTheDcmIsNotCapturableAndNoReferenceJumps) {
  for (const char* dcm : {"mpc", "instantaneous"}) {
    int delayed_runs = 0;
    for (double sign : {1.0, -1.0}) {
      ControllerParams p = paramsFor(dcm, "position");
      p.step_timing.enabled = true;
      WalkingController c;
      KinematicRobot robot(icub());
      double t = 0.0;
      const long allocs = startWalking(c, p, robot, t);
      EXPECT_EQ(allocs, 0) << dcm;
      EXPECT_EQ(c.liftoffDelays(), 0) << dcm;
      // Run to the start of a double support before a footstep, then offset the ankle roll readings.
      const auto stepAhead = [&] { return doubleSupportAhead(c); };
      for (int k = 0; k < 200 && !stepAhead(); ++k) run(c, robot, t, 1);
      ASSERT_TRUE(stepAhead()) << dcm;
      const auto& names = icub().jointNames();
      std::vector<int> ankles;
      for (const char* n : {"l_ankle_roll", "r_ankle_roll"})
        ankles.push_back(static_cast<int>(std::find(names.begin(), names.end(), n) - names.begin()));
      const double weight = icub().totalMass() * 9.81;
      planner::PlanSample prev = c.output().ref;
      double jump_dcm = 0.0, jump_com = 0.0, jump_feet = 0.0;
      for (int k = 0; k < 30; ++k, t += c.params().dt) {
        for (int a : ankles) robot.in.s_dot[a] = sign * 3.0;
        c.setInput(robot.in, t);
        ASSERT_TRUE(c.advance());
        robot.follow(c.output(), weight);
        const auto& r = c.output().ref;
        // The change beyond what the previous tick's velocity predicts (a jump shows whole; smooth motion leaves
        // an acceleration times dt^2, below 0.2 mm here).
        const double dt = c.params().dt;
        jump_dcm = std::max(jump_dcm, (r.W_xi - prev.W_xi - dt * prev.W_xi_dot).norm());
        jump_com = std::max(jump_com, (r.W_p_com - prev.W_p_com - dt * prev.W_v_com).norm());
        for (int f = 0; f < 2; ++f)
          jump_feet = std::max(jump_feet, (r.feet[f].W_p - prev.feet[f].W_p - dt * prev.feet[f].W_v).norm());
        prev = r;
      }
      if (c.liftoffDelays() == 0) continue;
      ++delayed_runs;
      // 1 mm; the estimated DCM is 2.5-4 cm off the plan's here: a plan restarted on it would jump by that.
      EXPECT_LT(jump_dcm, 1e-3) << dcm;
      EXPECT_LT(jump_com, 1e-3) << dcm;
      EXPECT_LT(jump_feet, 1e-3) << dcm;
      EXPECT_GT((c.output().estimate.W_xi - c.output().ref.W_xi).norm(), 0.02) << dcm;
    }
    EXPECT_GE(delayed_runs, 1) << dcm << ": neither sign of the DCM error delayed a lift-off";
  }
}

// step_adjustment.swing_unloaded_share: the DCM error of the test above, but with the left (swing) foot's sensor
// still reading a share of the weight (the robot has not left it yet). Above the share no swing is adjusted; with
// the test off (share 0), or once the foot reads less, the same readings adjust it.
TEST(WalkingController, ASwingWhoseFootStillCarriesTheRobotIsNotAdjusted) {
  struct Case {
    double share, swing_load;
    bool adjusts;
  };
  for (const Case k : {Case{0.2, 0.4, false}, Case{0.0, 0.4, true}, Case{0.2, 0.1, true}}) {
    ControllerParams p = paramsFor("mpc", "position");
    p.step_adjustment.enabled = true;
    p.step_adjustment.swing_unloaded_share = k.share;
    WalkingController c;
    KinematicRobot robot(icub());
    double t = 0.0;
    startWalking(c, p, robot, t);
    runToEarlyLeftSwing(c, robot, t);
    ASSERT_EQ(c.output().ref.phase, planner::Phase::RightStance);
    const int ankle = jointIndex("r_ankle_roll");
    const double weight = icub().totalMass() * 9.81;
    for (int tick = 0; tick < 15 && c.stepAdjustments() == 0; ++tick, t += c.params().dt) {
      robot.in.s_dot[ankle] += 3.0;
      robot.in.L_wrench[2] = k.swing_load * weight;  // the planned swing foot still on the floor, loaded
      robot.in.R_wrench[2] = (1.0 - k.swing_load) * weight;
      c.setInput(robot.in, t);
      ASSERT_TRUE(c.advance());
      robot.follow(c.output(), weight);
    }
    EXPECT_EQ(c.stepAdjustments() > 0, k.adjusts) << "share " << k.share << ", swing foot load " << k.swing_load;
  }
}

// step_timing.load_share (hold_after_delay off, so that the share alone decides): a plain walk's double support whose
// next stance foot's sensor reads less than the share holds the lift-off, one delay_step at a time up to delay_max;
// reading more, or with the share at 0, the foot lifts as planned. Cross-checked two ways: the controller's count of
// delays, and the lift-off time in its plan (moved by the count times delay_step).
TEST(WalkingController, StepTimingLoadShareHoldsTheLiftoffWhileTheNextStanceFootCarriesLessThanItsShare) {
  struct Case {
    double share, stance_load;
    bool delays;
  };
  for (const Case k : {Case{0.5, 0.2, true}, Case{0.5, 0.8, false}, Case{0.0, 0.2, false}}) {
    ControllerParams p = paramsFor("mpc", "position");
    p.step_timing.enabled = true;
    p.step_timing.load_share = k.share;
    p.step_timing.hold_after_delay = false;
    WalkingController c;
    KinematicRobot robot(icub());
    double t = 0.0;
    startWalking(c, p, robot, t);
    const auto stepAhead = [&] { return doubleSupportAhead(c); };
    for (int i = 0; i < 200 && !stepAhead(); ++i) run(c, robot, t, 1);
    ASSERT_TRUE(stepAhead());
    const int k0 = c.output().ref.step_index;
    const planner::Footstep step = c.plan().footsteps()[k0];
    const int stance = 1 - static_cast<int>(step.foot);
    const double t_lo = c.plan().footsteps()[k0].t_liftoff - c.output().plan_time + t;  // caller's time
    const double weight = icub().totalMass() * 9.81;
    double t_lifted = -1.0;  // the first tick whose reference is no longer in the double support
    for (int tick = 0; tick < 60 && t_lifted < 0.0; ++tick, t += c.params().dt) {
      (stance == 0 ? robot.in.L_wrench : robot.in.R_wrench)[2] = k.stance_load * weight;
      (stance == 0 ? robot.in.R_wrench : robot.in.L_wrench)[2] = (1.0 - k.stance_load) * weight;
      c.setInput(robot.in, t);
      ASSERT_TRUE(c.advance());
      robot.follow(c.output(), weight);
      if (c.output().ref.phase != planner::Phase::DoubleSupport) t_lifted = t;
    }
    ASSERT_GT(t_lifted, 0.0);
    const int n = c.liftoffDelays();
    EXPECT_EQ(n > 0, k.delays) << "share " << k.share << ", stance load " << k.stance_load;
    EXPECT_LE(n * p.step_timing.delay_step, p.step_timing.delay_max + 1e-9);
    if (k.delays) {
      EXPECT_EQ(n, static_cast<int>(std::floor(p.step_timing.delay_max / p.step_timing.delay_step + 1e-9)));
    }
    EXPECT_NEAR(t_lifted - t_lo, n * p.step_timing.delay_step, 1.5 * c.params().dt);
  }
}
