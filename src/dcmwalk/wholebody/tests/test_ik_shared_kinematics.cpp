// The velocity-mode IK on a shared kinematics pass (WholeBodyIn::B_kinematics, the estimator's at the identity
// base) against the IK making its own pass, on the same inputs of the synthetic walk.
#include <gtest/gtest.h>

#include "dcmwalk/wholebody/qp_ik.hpp"
#include "dcmwalk/wholebody/tests/walk_reference.hpp"

using namespace dcmwalk;
using namespace dcmwalk::wholebody;

namespace {
using walkref::icubModel;
double relDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return ((a - b).array().abs() / (1.0 + b.array().abs())).maxCoeff();
}
}  // namespace

TEST(WholeBodyIk, VelocityModeOnTheSharedPassMatchesItsOwnPassTo1e12) {
  const model::RobotModel& m = icubModel();
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  WholeBodyParams p;
  p.mode = "velocity";
  WholeBodyIk shared, own;
  shared.initialize(p, m);
  p.share_kinematics = false;
  own.initialize(p, m);
  model::RobotData at_identity(m);
  WholeBodyIn in;
  in.W_H_B = st.W_H_B;
  in.s = st.s;
  in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
  model::Pose W_H_B = st.W_H_B;
  Eigen::VectorXd s = st.s;
  double worst_qp = 0.0, worst_nu = 0.0;
  int ticks = 0;
  for (double t = 0.0; t < ref.duration(); t += p.dt, ++ticks) {
    in.W_H_B = W_H_B;
    in.s = s;
    ref.fill(t, in);
    model::update(m, at_identity, model::Pose::identity(), s);  // the estimator's pass
    in.B_kinematics = &at_identity;
    shared.setInput(in);
    in.B_kinematics = nullptr;
    own.setInput(in);
    ASSERT_EQ(shared.advance(), IkStatus::ok);
    ASSERT_EQ(own.advance(), IkStatus::ok);
    ASSERT_TRUE(shared.output().kinematics_shared);
    ASSERT_FALSE(own.output().kinematics_shared);
    const qp::QpProblem &a = shared.qpProblem(), &b = own.qpProblem();
    worst_qp = std::max({worst_qp, relDiff(a.H, b.H), relDiff(a.g, b.g), relDiff(a.A, b.A), relDiff(a.b, b.b),
                         relDiff(a.l, b.l), relDiff(a.u, b.u)});
    worst_nu = std::max(worst_nu, (shared.output().nu - own.output().nu).cwiseAbs().maxCoeff());
    model::integrate(W_H_B, s, own.output().nu, p.dt);
    in.s_dot = own.output().nu.tail(m.nJoints());
    in.W_v_B = own.output().nu.head<6>();
  }
  EXPECT_GT(ticks, 1000);
  EXPECT_LT(worst_qp, 1e-12);
  EXPECT_LT(worst_nu, 1e-9);  // the QP's answer to data equal to 1e-12
}

TEST(WholeBodyIk, SharedPassIsIgnoredInPositionModeAndWhenOff) {
  const model::RobotModel& m = icubModel();
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  model::RobotData at_identity(m);
  model::update(m, at_identity, model::Pose::identity(), st.s);
  for (const bool velocity : {false, true}) {
    WholeBodyParams p;
    p.mode = velocity ? "velocity" : "position";
    p.share_kinematics = !velocity;  // position mode with sharing on; velocity mode with sharing off
    WholeBodyIk ik;
    ik.initialize(p, m);
    WholeBodyIn in;
    in.W_H_B = st.W_H_B;
    in.s = st.s;
    in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
    ref.fill(0.0, in);
    in.B_kinematics = &at_identity;
    ik.setInput(in);
    ASSERT_EQ(ik.advance(), IkStatus::ok);
    EXPECT_FALSE(ik.output().kinematics_shared) << p.mode;
  }
}
