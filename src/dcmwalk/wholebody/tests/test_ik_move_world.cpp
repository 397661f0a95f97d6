// WholeBodyIk::moveWorld: moving the position-mode IK's integrated world and its references by the same rigid
// motion leaves the joint command unchanged (the QP is invariant under a rigid motion about the vertical).
#include <gtest/gtest.h>

#include <cstdio>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"
#include "walk_reference.hpp"

using namespace dcmwalk;
using namespace dcmwalk::model;
using namespace dcmwalk::wholebody;

namespace {

Pose movedPose(const Pose& T, const Pose& P) {
  Pose M;
  M.p = T.R * P.p + T.p;
  M.R = T.R * P.R;
  return M;
}

void moveReferences(const Pose& T, WholeBodyIn& in) {
  in.W_H_L_ref = movedPose(T, in.W_H_L_ref);
  in.W_H_R_ref = movedPose(T, in.W_H_R_ref);
  for (Vector6d* v : {&in.W_v_L_ref, &in.W_v_R_ref}) {
    v->head<3>() = T.R * v->head<3>().eval();
    v->tail<3>() = T.R * v->tail<3>().eval();
  }
  in.W_p_com_ref = T.R * in.W_p_com_ref + T.p;
  in.W_v_com_ref = T.R * in.W_v_com_ref;
  in.W_R_T_ref = T.R * in.W_R_T_ref;
}

}  // namespace

// Two position-mode IKs on the same walk; at 1 s one of them has its world moved by T (a yaw and a shift on the
// ground) and from then on gets the references moved by T: its joint command stays the other's, and its desired
// base pose the other's moved by T, to rounding.
TEST(WholeBodyIk, MovingTheWorldAndTheReferencesTogetherLeavesTheJointCommandUnchanged) {
  static RobotModel m(RobotConfig::load("icub_v2_5"));
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  WholeBodyParams p;
  p.mode = "position";
  WholeBodyIk a, b;
  a.initialize(p, m);
  b.initialize(p, m);
  Pose T;
  T.R = rotZ(0.05);
  T.p = Eigen::Vector3d(0.004, -0.003, 0.0);
  WholeBodyIn in;
  in.W_H_B = st.W_H_B;
  in.s = st.s;
  in.s_dot = Eigen::VectorXd::Zero(st.s.size());
  bool moved = false;
  double worst_s = 0.0, worst_base = 0.0;
  for (double t = 0.0; t < 3.0; t += p.dt) {
    ref.fill(t, in);
    a.setInput(in);
    ASSERT_EQ(a.advance(), IkStatus::ok);
    if (!moved && t >= 1.0) {
      b.moveWorld(T);
      moved = true;
    }
    WholeBodyIn in_b = in;
    if (moved) moveReferences(T, in_b);
    b.setInput(in_b);
    ASSERT_EQ(b.advance(), IkStatus::ok);
    worst_s = std::max(worst_s, (a.output().s_des - b.output().s_des).lpNorm<Eigen::Infinity>());
    const Pose Ba = moved ? movedPose(T, a.output().W_H_B_des) : a.output().W_H_B_des;
    worst_base = std::max({worst_base, (Ba.p - b.output().W_H_B_des.p).norm(),
                           (Ba.R - b.output().W_H_B_des.R).norm()});
  }
  EXPECT_LT(worst_s, 1e-7);
  EXPECT_LT(worst_base, 1e-7);
}

// The angular momentum task's axes and the hip strategies are taken in the heading frame (qp_ik.hpp): with the
// velocity presets' unequal factors (roll 2, pitch 1, yaw 0), both hip strategies acting on a DCM error beyond the
// deadband and the torso's roll row, an IK whose world, references, DCM error and heading are all turned by 0.6 rad
// gives the other's joint command to rounding. The same IK told the old heading (the axes left in the world) does
// not: the property depends on the heading input, not on the task being symmetric.
TEST(WholeBodyIk, TheMomentumTaskAndTheHipStrategiesTurnWithTheHeading) {
  static RobotModel m(RobotConfig::load("icub_v2_5"));
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  WholeBodyParams p;
  p.mode = "position";
  p.angular_momentum_weight = 50.0;
  p.angular_momentum_axes = {2.0, 1.0, 0.0};
  p.angular_momentum_dcm_gain = 3.0;
  p.angular_momentum_dcm_lateral_gain = 3.0;
  p.angular_momentum_dcm_lateral_weight = 4.0;
  p.angular_momentum_dcm_lateral_torso_factor = 3.0;
  WholeBodyIk a, b, c;
  for (WholeBodyIk* ik : {&a, &b, &c}) ik->initialize(p, m);
  Pose T;
  T.R = rotZ(0.6);
  T.p = Eigen::Vector3d(0.004, -0.003, 0.0);
  WholeBodyIn in;
  in.W_H_B = st.W_H_B;
  in.s = st.s;
  in.s_dot = Eigen::VectorXd::Zero(st.s.size());
  in.W_xi_error = Eigen::Vector2d(0.03, -0.035);  // beyond the 2 cm deadband on both axes
  bool moved = false;
  double worst_b = 0.0, worst_c = 0.0, k_hip_max = 0.0;
  for (double t = 0.0; t < 2.0; t += p.dt) {
    ref.fill(t, in);
    a.setInput(in);
    ASSERT_EQ(a.advance(), IkStatus::ok);
    if (!moved && t >= 0.5) {
      b.moveWorld(T);
      c.moveWorld(T);
      moved = true;
    }
    WholeBodyIn in_b = in;
    if (moved) {
      moveReferences(T, in_b);
      in_b.W_xi_error = T.R.topLeftCorner<2, 2>() * in.W_xi_error;
    }
    WholeBodyIn in_c = in_b;
    if (moved) in_b.heading = in.heading + 0.6;
    b.setInput(in_b);
    c.setInput(in_c);
    ASSERT_EQ(b.advance(), IkStatus::ok);
    ASSERT_EQ(c.advance(), IkStatus::ok);
    worst_b = std::max(worst_b, (a.output().s_des - b.output().s_des).lpNorm<Eigen::Infinity>());
    worst_c = std::max(worst_c, (a.output().s_des - c.output().s_des).lpNorm<Eigen::Infinity>());
    k_hip_max = std::max(k_hip_max, a.output().W_k_hip.head<2>().lpNorm<Eigen::Infinity>());
  }
  EXPECT_GT(k_hip_max, 0.5);  // the hip strategies act [kg m^2/s]
  EXPECT_LT(worst_b, 1e-7);
  EXPECT_GT(worst_c, 1e-3);  // [rad]
  std::printf("[heading] k_hip max %.2f kg m^2/s; joint command difference turned with / without the heading: "
              "%.1e / %.1e rad\n", k_hip_max, worst_b, worst_c);
}

// Velocity mode evaluates the QP at the measured state: moveWorld has nothing to move.
TEST(WholeBodyIk, MoveWorldIsANoOpInVelocityMode) {
  static RobotModel m(RobotConfig::load("icub_v2_5"));
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  WholeBodyParams p;
  p.mode = "velocity";
  WholeBodyIk a, b;
  a.initialize(p, m);
  b.initialize(p, m);
  WholeBodyIn in;
  in.W_H_B = st.W_H_B;
  in.s = st.s;
  in.s_dot = Eigen::VectorXd::Zero(st.s.size());
  Pose T;
  T.R = rotZ(0.3);
  T.p = Eigen::Vector3d(0.1, 0.2, 0.0);
  for (double t = 0.0; t < 0.5; t += p.dt) {
    ref.fill(t, in);
    a.setInput(in);
    b.setInput(in);
    a.advance();
    b.moveWorld(T);
    b.advance();
    ASSERT_EQ(a.output().s_dot_cmd, b.output().s_dot_cmd);
  }
}
