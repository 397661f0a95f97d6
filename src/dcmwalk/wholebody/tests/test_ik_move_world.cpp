// WholeBodyIk::moveWorld: moving the position-mode IK's integrated world and its references by the same rigid
// motion leaves the joint command unchanged (the QP is invariant under a rigid motion about the vertical).
#include <gtest/gtest.h>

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
