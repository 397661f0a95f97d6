#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "walk_reference.hpp"

#include "dcmwalk/common/test_alloc_counter.hpp"  // this binary counts its heap allocations
using dcmwalk::testing::g_allocs;
using dcmwalk::testing::g_count_allocs;

using namespace dcmwalk;
using namespace dcmwalk::model;
using namespace dcmwalk::wholebody;
using dcmwalk::wholebody::walkref::Standing;
using dcmwalk::wholebody::walkref::WalkReference;

namespace {

const RobotModel& icub() {
  static RobotModel m(RobotConfig::load("icub_v2_5"));
  return m;
}

double angleDeg(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A * B.transpose()).angle() * 180.0 / M_PI;
}

WholeBodyIn standingInput(const Standing& st) {
  WholeBodyIn in;
  in.W_H_B = st.W_H_B;
  in.s = st.s;
  in.s_dot = Eigen::VectorXd::Zero(st.s.size());
  in.W_H_L_ref = st.W_H_L;
  in.W_H_R_ref = st.W_H_R;
  in.W_p_com_ref = st.W_p_com;
  in.W_R_T_ref = st.W_R_T;
  return in;
}

struct WalkErrors {
  double foot_pos = 0, foot_deg = 0, com = 0, limit_violation = 0;
  double k_max = 0, k_rms = 0;  // centroidal angular momentum of the solutions [kg m^2/s] (world x and y)
  double k_roll_rms = 0, k_pitch_rms = 0;  // its world x and y components alone
  double k_out_diff = 0;  // max |W_k_com (the IK's output) - the recomputed one| [kg m^2/s] (task on only)
  int not_ok = 0, ticks = 0;
};

// Runs the walk; the "robot" is the kinematic model integrated exactly: in position mode the measured state is
// the IK's desired state, in velocity mode the IK's nu is integrated from the measured state. `outage_ticks` > 0:
// every QP solve fails on that many ticks from t = 1 s (injectSolverFailures), with the given fallback; the
// allocations of those ticks' advance() are counted in `outage_allocs`.
WalkErrors runWalk(const std::string& mode, const std::string& backend, double k_weight = 0.0, int outage_ticks = 0,
                   const std::string& fallback = "least_squares", long* outage_allocs = nullptr,
                   const std::vector<double>& k_axes = {1.0, 1.0, 1.0}) {
  const RobotModel& m = icub();
  RobotData d(m);
  const Standing st = walkref::standingAtHome(m);
  const WalkReference ref(st);
  WholeBodyParams p;
  p.mode = mode;
  p.backend = backend;
  p.angular_momentum_weight = k_weight;
  p.fallback = fallback;
  p.angular_momentum_axes = k_axes;
  WholeBodyIk ik;
  ik.initialize(p, m);
  WholeBodyIn in = standingInput(st);
  Eigen::MatrixXd A_G(6, m.nv());
  int tick = 0;
  Pose W_H_B = st.W_H_B;
  Eigen::VectorXd s = st.s;
  WalkErrors e;
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(m.nv());
  for (double t = 0.0; t < ref.duration(); t += p.dt) {
    in.W_H_B = W_H_B;
    in.s = s;
    in.s_dot = nu.tail(m.nJoints());
    in.W_v_B = nu.head<6>();
    ref.fill(t, in);
    ik.setInput(in);
    if (outage_ticks > 0 && tick == 100) ik.injectSolverFailures(outage_ticks);
    const bool outage = outage_ticks > 0 && tick >= 100 && tick < 100 + outage_ticks;
    // The state this tick's QP is evaluated at: the measured one (velocity mode, and position mode's first tick),
    // else the IK's integrated state.
    const Pose B_eval = mode == "position" && tick > 0 ? ik.evalBasePose() : W_H_B;
    const Eigen::VectorXd s_eval = mode == "position" && tick > 0 ? ik.evalJoints() : s;
    g_allocs = 0;
    g_count_allocs = outage;
    if (ik.advance() != IkStatus::ok) ++e.not_ok;
    g_count_allocs = false;
    if (outage && outage_allocs) *outage_allocs += g_allocs;
    ++tick;
    const WholeBodyOut& o = ik.output();
    nu = o.nu;
    // Angular momentum about the CoM of the solution, at the state the QP was evaluated at.
    update(m, d, ik.evalBasePose(), ik.evalJoints());
    centroidalMomentumMatrix(m, d, A_G);
    const Eigen::Vector3d k = A_G.bottomRows<3>() * nu;
    e.k_max = std::max(e.k_max, k.head<2>().norm());
    e.k_rms += k.head<2>().squaredNorm();
    update(m, d, B_eval, s_eval);
    centroidalMomentumMatrix(m, d, A_G);
    const Eigen::Vector3d k_eval = A_G.bottomRows<3>() * nu;
    e.k_roll_rms += k_eval.x() * k_eval.x();
    e.k_pitch_rms += k_eval.y() * k_eval.y();
    if (k_weight > 0) e.k_out_diff = std::max(e.k_out_diff, (o.W_k_com - k_eval).cwiseAbs().maxCoeff());
    if (mode == "position") {
      W_H_B = o.W_H_B_des;
      s = o.s_des;
    } else {
      integrate(W_H_B, s, o.nu, p.dt);
    }
    // Compare the new state with the reference at t + dt.
    WholeBodyIn r;
    ref.fill(t + p.dt, r);
    update(m, d, W_H_B, s);
    const Pose L = framePose(m, d, m.leftSoleFrame()), R = framePose(m, d, m.rightSoleFrame());
    e.foot_pos = std::max({e.foot_pos, (L.p - r.W_H_L_ref.p).norm(), (R.p - r.W_H_R_ref.p).norm()});
    e.foot_deg = std::max({e.foot_deg, angleDeg(L.R, r.W_H_L_ref.R), angleDeg(R.R, r.W_H_R_ref.R)});
    e.com = std::max(e.com, (comPosition(m, d) - r.W_p_com_ref).norm());
    for (int i = 0; i < m.nJoints(); ++i)
      e.limit_violation = std::max({e.limit_violation, s[i] - m.jointPositionMax()[i], m.jointPositionMin()[i] - s[i]});
    ++e.ticks;
  }
  e.k_rms = std::sqrt(e.k_rms / std::max(1, e.ticks));
  e.k_roll_rms = std::sqrt(e.k_roll_rms / std::max(1, e.ticks));
  e.k_pitch_rms = std::sqrt(e.k_pitch_rms / std::max(1, e.ticks));
  std::printf("[walk %s/%s w_k=%g] %d ticks: max foot pos err %.3g mm, foot ori err %.3g deg, CoM err %.3g mm, "
              "limit violation %.3g rad, not ok %d, |k_xy| max %.4f rms %.4f kg m^2/s\n",
              mode.c_str(), backend.c_str(), k_weight, e.ticks, e.foot_pos * 1e3, e.foot_deg, e.com * 1e3,
              e.limit_violation, e.not_ok, e.k_max, e.k_rms);
  return e;
}

}  // namespace

TEST(HomePosture, SolesFlatFeet16cmApartCom53cmHighOverFeetCentre) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  // Both soles flat and parallel: the left is world-aligned by construction, the right must be too.
  EXPECT_LT(angleDeg(st.W_H_R.R, Eigen::Matrix3d::Identity()), 0.05);
  EXPECT_NEAR(st.W_H_L.p.z(), st.W_H_R.p.z(), 1e-4);
  EXPECT_NEAR(st.W_H_L.p.x(), st.W_H_R.p.x(), 1e-4);
  // The pelvis is level (base z axis vertical).
  EXPECT_NEAR(st.W_H_B.R(2, 2), 1.0, 1e-6);
  const double width = st.W_H_L.p.y() - st.W_H_R.p.y();
  const double h = st.W_p_com.z() - st.W_H_L.p.z();
  const double dx = st.W_p_com.x() - (st.W_H_L.p.x() + m.config().foot_offset_x);
  std::printf("[home] feet width %.4f m, CoM height above soles %.4f m, CoM x - foot centre %.4f m, CoM y %.4f m\n",
              width, h, dx, st.W_p_com.y());
  EXPECT_NEAR(width, 0.16, 1e-3);
  EXPECT_NEAR(h, 0.53, 1e-3);
  EXPECT_NEAR(dx, 0.0, 1e-3);
  EXPECT_NEAR(st.W_p_com.y(), 0.0, 1e-3);
}

TEST(WholeBodyIk, PositionModeTracksWalkWithin1mmAndHalfDegree) {
  for (const std::string backend : {"ours", "proxqp", "qpoases"}) {
    const WalkErrors e = runWalk("position", backend);
    EXPECT_LT(e.foot_pos, 1e-3) << backend;
    EXPECT_LT(e.foot_deg, 0.5) << backend;
    EXPECT_LT(e.com, 1e-3) << backend;
    EXPECT_LE(e.limit_violation, 1e-9) << backend;
    EXPECT_EQ(e.not_ok, 0) << backend;
  }
}

TEST(WholeBodyIk, VelocityModeTracksWalkOnExactlyIntegratedKinematics) {
  for (const std::string backend : {"ours", "proxqp"}) {
    const WalkErrors e = runWalk("velocity", backend);
    EXPECT_LT(e.foot_pos, 1e-3) << backend;
    EXPECT_LT(e.foot_deg, 0.5) << backend;
    EXPECT_LT(e.com, 1e-3) << backend;
    EXPECT_LE(e.limit_violation, 1e-9) << backend;
    EXPECT_EQ(e.not_ok, 0) << backend;
  }
}

// A 0.5 s outage of every QP solve mid-walk (the fault that toppled every architecture when the IK held its
// previous motion): the least-squares fallback (ik_fallback.hpp) keeps the feet and the CoM on their references
// within millimetres, with no allocation; holding the previous motion (fallback = hold) loses them by centimetres.
TEST(WholeBodyIk, AHalfSecondQpOutageIsBridgedByTheLeastSquaresFallbackWithinMillimetres) {
  for (const std::string mode : {"position", "velocity"}) {
    long allocs = 0;
    const WalkErrors ls = runWalk(mode, "ours", 0.0, 50, "least_squares", &allocs);
    EXPECT_EQ(ls.not_ok, 50) << mode;  // every outage tick says so (status least_squares, warning set)
    EXPECT_LT(ls.foot_pos, 2e-3) << mode;
    EXPECT_LT(ls.foot_deg, 0.5) << mode;
    EXPECT_LT(ls.com, 2e-3) << mode;
    EXPECT_LE(ls.limit_violation, 1e-9) << mode;
    EXPECT_EQ(allocs, 0) << mode;
    const WalkErrors hold = runWalk(mode, "ours", 0.0, 50, "hold");
    EXPECT_GT(hold.foot_pos + hold.com, 10.0 * (ls.foot_pos + ls.com)) << mode;
  }
}

TEST(WholeBodyIk, AngularMomentumTaskReducesCentroidalAngularMomentumAndKeepsTracking) {
  // The same walk with the task off and on: the hard tasks still track within 1 mm, and the roll/pitch angular
  // momentum about the CoM (recomputed here from the solution) drops.
  for (const std::string mode : {"position", "velocity"}) {
    const WalkErrors off = runWalk(mode, "proxqp", 0.0);
    const WalkErrors on = runWalk(mode, "proxqp", 1000.0);
    EXPECT_LT(on.foot_pos, 1e-3) << mode;
    EXPECT_LT(on.foot_deg, 0.5) << mode;
    EXPECT_LT(on.com, 1e-3) << mode;
    EXPECT_LE(on.limit_violation, 1e-9) << mode;
    EXPECT_EQ(on.not_ok, 0) << mode;
    EXPECT_GT(off.k_rms, 0.0) << mode;
    EXPECT_LT(on.k_rms, 0.7 * off.k_rms) << mode;
  }
}

// The task's per-axis factors (angular_momentum_axes, D_k) act axis by axis: the presets weight the roll axis (world
// x), which takes the sideways pushes over the stance foot (data/robots/icub_v2_5.yaml, architectures:). On the
// same walk, the pitch-only task (the former velocity presets, [0, 1, 0]) and the task with roll added ([2, 1, 0],
// as the velocity presets now): the roll momentum of the solution drops, the pitch momentum changes little, the
// hard tasks still track. Two ways to the momentum: recomputed here from the centroidal momentum matrix at the
// evaluation state, and the IK's own output W_k_com, which agree.
TEST(WholeBodyIk, AngularMomentumAxisFactorsReduceTheRollMomentumOnlyWhereTheRollAxisIsWeighted) {
  for (const std::string mode : {"position", "velocity"}) {
    const WalkErrors pitch = runWalk(mode, "ours", 50.0, 0, "least_squares", nullptr, {0.0, 1.0, 0.0});
    const WalkErrors roll = runWalk(mode, "ours", 50.0, 0, "least_squares", nullptr, {2.0, 1.0, 0.0});
    std::printf("[k axes %s] roll rms %.4f -> %.4f, pitch rms %.4f -> %.4f kg m^2/s\n", mode.c_str(),
                pitch.k_roll_rms, roll.k_roll_rms, pitch.k_pitch_rms, roll.k_pitch_rms);
    EXPECT_LT(roll.foot_pos, 1e-3) << mode;
    EXPECT_LT(roll.foot_deg, 0.5) << mode;
    EXPECT_LT(roll.com, 1e-3) << mode;
    EXPECT_EQ(roll.not_ok, 0) << mode;
    EXPECT_GT(pitch.k_roll_rms, 0.0) << mode;
    EXPECT_LT(roll.k_roll_rms, 0.7 * pitch.k_roll_rms) << mode;
    EXPECT_NEAR(roll.k_pitch_rms, pitch.k_pitch_rms, 0.2 * pitch.k_pitch_rms + 1e-4) << mode;
    EXPECT_LT(roll.k_out_diff, 1e-9) << mode;
    EXPECT_LT(pitch.k_out_diff, 1e-9) << mode;
  }
}

// The hip strategy (angular_momentum_dcm_*, qp_ik.hpp): standing at home in position mode, the pitch-only task
// at the presets' weight, a forward DCM error of 5 cm held for 0.3 s, then none. Two ways to the momentum: the
// IK's W_k_hip against the closed form of its leaky integral (k_y(n) = m g G e_d tau (1 - (1 - dt/tau)^n) while
// the error lasts, then the decay (1 - dt/tau)^n), and the QP solution's own pitch momentum, which follows it with
// the same sign while the feet and the CoM still track. An error within the deadband leaves the solution bit for
// bit as with the strategy off.
TEST(WholeBodyIk, HipStrategyBuildsPitchMomentumWhileTheDcmErrorExceedsTheDeadband) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  auto params = [](double G) {
    WholeBodyParams p;
    p.angular_momentum_weight = 50.0;
    p.angular_momentum_axes = {0.0, 1.0, 0.0};
    p.angular_momentum_dcm_gain = G;
    p.angular_momentum_dcm_max = 100.0;  // not reached: the closed form below has no clamp
    return p;
  };
  const WholeBodyParams p = params(3.0);
  WholeBodyIk ik, off, within;
  ik.initialize(p, m);
  off.initialize(params(0.0), m);
  within.initialize(p, m);
  WholeBodyIn in = standingInput(st);
  const double e = 0.05, ed = e - p.angular_momentum_dcm_deadband, tau = p.angular_momentum_dcm_decay;
  const double a = 1.0 - p.dt / tau, k_inf = m.totalMass() * 9.81 * p.angular_momentum_dcm_gain * ed * tau;
  double k_sol_max = 0.0, k_hip_peak = 0.0, foot_err = 0.0;
  const int n_on = 30;
  for (int n = 1; n <= 60; ++n) {
    in.W_xi_error = Eigen::Vector2d(n <= n_on ? e : 0.0, 0.0);
    ik.setInput(in);
    ASSERT_EQ(ik.advance(), IkStatus::ok) << n;
    const WholeBodyOut& o = ik.output();
    const double expected = n <= n_on ? k_inf * (1.0 - std::pow(a, n)) : k_inf * (1.0 - std::pow(a, n_on)) * std::pow(a, n - n_on);
    EXPECT_NEAR(o.W_k_hip.y(), expected, 1e-9 * k_inf) << n;
    EXPECT_EQ(o.W_k_hip.x(), 0.0);
    if (n <= n_on) {
      EXPECT_GT(o.W_k_com.y(), 0.0) << n;  // the trunk and the arms pitch forward
      k_sol_max = std::max(k_sol_max, o.W_k_com.y());
      k_hip_peak = std::max(k_hip_peak, o.W_k_hip.y());
    }
    RobotData d(m);
    update(m, d, o.W_H_B_des, o.s_des);
    foot_err = std::max({foot_err, (framePose(m, d, m.leftSoleFrame()).p - st.W_H_L.p).norm(),
                         (framePose(m, d, m.rightSoleFrame()).p - st.W_H_R.p).norm()});
    // Within the deadband (and the strategy off): the same solution.
    WholeBodyIn in_within = in;
    in_within.W_xi_error = Eigen::Vector2d(0.9 * p.angular_momentum_dcm_deadband, 0.0);
    WholeBodyIn in_off = in;
    in_off.W_xi_error.setZero();
    within.setInput(in_within);
    off.setInput(in_off);
    within.advance();
    off.advance();
    EXPECT_EQ(within.output().nu, off.output().nu) << n;
  }
  std::printf("[hip strategy] k_hip peak %.3f kg m^2/s (limit %.3f), solution's pitch momentum up to %.3f, "
              "feet within %.3g mm\n", k_hip_peak, k_inf, k_sol_max, foot_err * 1e3);
  EXPECT_GT(k_sol_max, 0.3 * k_hip_peak);
  EXPECT_LT(foot_err, 1e-3);
}

// The lateral hip strategy (angular_momentum_dcm_lateral_*, qp_ik.hpp): standing at home in position mode with the
// position presets' pitch-only task (the roll axis has no factor of its own), a lateral DCM error of 2.5 cm to the
// right (e_y < 0, a push out to the right) held for 0.3 s, then none. The roll momentum it builds has the sign that
// pulls the DCM back (k_x > 0: m c_ddot_y = m omega^2 (c_y - p_y) + k_x_dot / z accelerates the CoM to +y), checked
// two ways: the IK's W_k_hip against the closed form of its leaky integral, and the roll momentum of the QP
// solution recomputed here from the centroidal momentum matrix at the solution's state (the IK's W_k_com agrees),
// which follows it with the same sign while the feet and the CoM still track; the mirrored error gives the mirrored
// momentum. With the lateral gain at 0 the roll axis has no factor and the solution is the pitch-only task's bit
// for bit, and within the deadband too.
TEST(WholeBodyIk, LateralHipStrategyBuildsRollMomentumOfTheSignThatPullsTheDcmBack) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  auto params = [](double G_lat) {
    WholeBodyParams p;
    p.angular_momentum_weight = 50.0;
    p.angular_momentum_axes = {0.0, 1.0, 0.0};
    p.angular_momentum_dcm_lateral_gain = G_lat;
    p.angular_momentum_dcm_lateral_weight = 2.0;
    return p;
  };
  const WholeBodyParams p = params(3.0);
  const double e = 0.025, ed = e - p.angular_momentum_dcm_deadband, tau = p.angular_momentum_dcm_decay;
  // k_inf (1.46 kg m^2/s) stays below the default k_max (3): the closed form below has no clamp.
  const double a = 1.0 - p.dt / tau, k_inf = m.totalMass() * 9.81 * p.angular_momentum_dcm_lateral_gain * ed * tau;
  const int n_on = 30;
  for (const double sign : {-1.0, 1.0}) {  // -1: the DCM right of its plan, +1: left of it
    WholeBodyIk ik, off, within;
    ik.initialize(p, m);
    off.initialize(params(0.0), m);
    within.initialize(p, m);
    WholeBodyIn in = standingInput(st);
    double k_sol_min = 1e9, k_sol_max = -1e9, k_hip_peak = 0.0, foot_err = 0.0, com_err = 0.0, k_diff = 0.0;
    Eigen::MatrixXd A_G(6, m.nv());
    for (int n = 1; n <= 60; ++n) {
      in.W_xi_error = Eigen::Vector2d(0.0, n <= n_on ? sign * e : 0.0);
      ik.setInput(in);
      // The state the QP is evaluated at: the measured one at the first tick, then the previous solution's.
      const Pose B_eval = n == 1 ? in.W_H_B : ik.output().W_H_B_des;
      const Eigen::VectorXd s_eval = n == 1 ? in.s : ik.output().s_des;
      ASSERT_EQ(ik.advance(), IkStatus::ok) << n;
      const WholeBodyOut& o = ik.output();
      RobotData d(m);
      update(m, d, B_eval, s_eval);  // the solution's momentum at the state the QP was evaluated at
      centroidalMomentumMatrix(m, d, A_G);
      const Eigen::Vector3d k = A_G.bottomRows<3>() * o.nu;
      k_diff = std::max(k_diff, (k - o.W_k_com).cwiseAbs().maxCoeff());
      const double expected = -sign * (n <= n_on ? k_inf * (1.0 - std::pow(a, n))
                                                 : k_inf * (1.0 - std::pow(a, n_on)) * std::pow(a, n - n_on));
      EXPECT_NEAR(o.W_k_hip.x(), expected, 1e-9 * k_inf) << n;
      EXPECT_EQ(o.W_k_hip.y(), 0.0) << n;
      if (n <= n_on) {
        k_sol_min = std::min(k_sol_min, -sign * k.x());
        k_sol_max = std::max(k_sol_max, -sign * k.x());
        k_hip_peak = std::max(k_hip_peak, std::abs(o.W_k_hip.x()));
      }
      update(m, d, o.W_H_B_des, o.s_des);
      foot_err = std::max({foot_err, (framePose(m, d, m.leftSoleFrame()).p - st.W_H_L.p).norm(),
                           (framePose(m, d, m.rightSoleFrame()).p - st.W_H_R.p).norm()});
      com_err = std::max(com_err, (comPosition(m, d) - st.W_p_com).norm());
      WholeBodyIn in_within = in;
      in_within.W_xi_error = Eigen::Vector2d(0.0, sign * 0.9 * p.angular_momentum_dcm_deadband);
      WholeBodyIn in_off = in;
      off.setInput(in_off);
      within.setInput(in_within);
      off.advance();
      within.advance();
      EXPECT_EQ(within.output().nu, off.output().nu) << n;
    }
    std::printf("[lateral hip strategy, e_y %+.3f m] k_hip peak %.3f kg m^2/s (limit %.3f), the solution's roll "
                "momentum (sign that pulls back) %.3f .. %.3f, feet within %.3g mm, CoM %.3g mm\n", sign * e,
                k_hip_peak, k_inf, k_sol_min, k_sol_max, foot_err * 1e3, com_err * 1e3);
    EXPECT_LT(k_diff, 1e-9);
    EXPECT_GT(k_sol_min, 0.0);  // every tick of the burst: the sign that pulls the DCM back
    EXPECT_GT(k_sol_max, 0.3 * k_hip_peak);
    EXPECT_LT(foot_err, 1e-3);
    EXPECT_LT(com_err, 1e-3);
  }
}

// The lateral hip strategy's torso factor (angular_momentum_dcm_lateral_torso_factor, qp_ik.hpp): standing at home
// in position mode as above, a lateral DCM error of 2.5 cm to the right held 0.3 s. With the factor the torso frame
// (iCub's root_link, the pelvis) stays nearer level and the torso roll joint turns further, while the solution's
// roll momentum keeps the sign that pulls the DCM back: checked on the torso frame's roll (its pose in the solution)
// and on the torso roll joint, two views of where the momentum comes from. With the lateral gain at 0 the factor
// leaves the solution bit for bit (it acts only while the burst's momentum is not 0).
TEST(WholeBodyIk, LateralTorsoFactorKeepsTheTorsoFrameLevelWhileTheTrunkGivesTheRollMomentum) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  auto params = [](double G_lat, double f_T) {
    WholeBodyParams p;
    p.angular_momentum_weight = 50.0;
    p.angular_momentum_axes = {0.0, 1.0, 0.0};
    p.angular_momentum_dcm_lateral_gain = G_lat;
    p.angular_momentum_dcm_lateral_weight = 4.0;
    p.angular_momentum_dcm_lateral_torso_factor = f_T;
    return p;
  };
  const auto& names = m.jointNames();
  const int torso_roll = static_cast<int>(std::find(names.begin(), names.end(), "torso_roll") - names.begin());
  ASSERT_LT(torso_roll, static_cast<int>(names.size()));
  struct Burst { double frame_roll_deg = 0, joint_roll_deg = 0, k_min = 1e9; };
  auto burst = [&](double G_lat, double f_T, std::vector<Eigen::VectorXd>* nus) {
    WholeBodyIk ik;
    ik.initialize(params(G_lat, f_T), m);
    WholeBodyIn in = standingInput(st);
    Burst b;
    for (int n = 1; n <= 30; ++n) {
      in.W_xi_error = Eigen::Vector2d(0.0, -0.025);
      ik.setInput(in);
      EXPECT_EQ(ik.advance(), IkStatus::ok) << n;
      const WholeBodyOut& o = ik.output();
      if (nus) nus->push_back(o.nu);
      b.k_min = std::min(b.k_min, o.W_k_com.x());
      RobotData d(m);
      update(m, d, o.W_H_B_des, o.s_des);
      const Eigen::Matrix3d R = framePose(m, d, m.torsoFrame()).R * st.W_R_T.transpose();
      b.frame_roll_deg = std::abs(std::atan2(R(2, 1), R(2, 2))) * 180.0 / M_PI;
      b.joint_roll_deg = std::abs(o.s_des[torso_roll] - st.s[torso_roll]) * 180.0 / M_PI;
    }
    return b;
  };
  const Burst without = burst(3.0, 0.0, nullptr), with = burst(3.0, 10.0, nullptr);
  std::printf("[lateral torso factor] torso frame roll %.2f -> %.2f deg, torso roll joint %.2f -> %.2f deg, the "
              "solution's roll momentum at least %.3f / %.3f kg m^2/s\n", without.frame_roll_deg,
              with.frame_roll_deg, without.joint_roll_deg, with.joint_roll_deg, without.k_min, with.k_min);
  EXPECT_LT(with.frame_roll_deg, 0.5 * without.frame_roll_deg);
  EXPECT_GT(with.joint_roll_deg, without.joint_roll_deg);
  EXPECT_GT(with.k_min, 0.0);  // every tick: the sign that pulls the DCM back
  std::vector<Eigen::VectorXd> off_plain, off_factor;
  burst(0.0, 0.0, &off_plain);
  burst(0.0, 10.0, &off_factor);
  for (size_t i = 0; i < off_plain.size(); ++i) EXPECT_EQ(off_plain[i], off_factor[i]) << i;
}

// The lateral hip strategy's return rate (angular_momentum_dcm_lateral_return_rate, qp_ik.hpp): standing at home in
// position mode with the position presets' pitch-only task, a lateral DCM error of 5 cm to the right held 0.3 s
// (the trunk rolls to its -30 deg limit), then none for 1.5 s (the posture task brings it back). With the rate
// (0.1 rad/s) the torso roll joint moves back no faster than the rate after the burst (without it up to 0.72
// rad/s), and it is still further from home at the end than without (two views of the slower return: the joint's
// speed and its position). The joints it acts
// on, those whose columns are zero in both sole Jacobians, are iCub's torso and arm joints by name. Without a
// burst (the error within the deadband) the rate leaves the solution bit for bit.
TEST(WholeBodyIk, LateralReturnRateSlowsTheTrunksReturnAfterABurstAndLeavesASolutionWithoutOneBitForBit) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  auto params = [](double rate) {
    WholeBodyParams p;
    p.angular_momentum_weight = 50.0;
    p.angular_momentum_axes = {0.0, 1.0, 0.0};
    p.angular_momentum_dcm_lateral_gain = 3.0;
    p.angular_momentum_dcm_lateral_weight = 4.0;
    p.angular_momentum_dcm_lateral_return_rate = rate;
    return p;
  };
  const double rate = 0.1;  // [rad/s]
  const auto& names = m.jointNames();
  const int torso_roll = static_cast<int>(std::find(names.begin(), names.end(), "torso_roll") - names.begin());
  ASSERT_LT(torso_roll, static_cast<int>(names.size()));
  {
    WholeBodyIk ik;
    ik.initialize(params(rate), m);
    for (int i = 0; i < m.nJoints(); ++i) {
      const std::string& j = names[i];
      const bool upper_by_name = j.find("torso") != std::string::npos || j.find("shoulder") != std::string::npos ||
                                 j.find("elbow") != std::string::npos || j.find("wrist") != std::string::npos ||
                                 j.find("neck") != std::string::npos;
      EXPECT_EQ(ik.upperBodyJoints()[i] == 1, upper_by_name) << j;
    }
  }
  struct Run { double speed_max = 0, roll_end_deg = 0, roll_peak_deg = 0; std::vector<Eigen::VectorXd> nus; };
  auto run = [&](double r, double e) {
    WholeBodyIk ik;
    ik.initialize(params(r), m);
    WholeBodyIn in = standingInput(st);
    Run out;
    double prev = st.s[torso_roll];
    for (int n = 1; n <= 180; ++n) {
      in.W_xi_error = Eigen::Vector2d(0.0, n <= 30 ? -e : 0.0);
      ik.setInput(in);
      EXPECT_EQ(ik.advance(), IkStatus::ok) << n;
      const WholeBodyOut& o = ik.output();
      out.nus.push_back(o.nu);
      const double s = o.s_des[torso_roll];
      if (n > 30)  // the return
        out.speed_max = std::max(out.speed_max, std::abs(s - prev) / 0.01);
      out.roll_peak_deg = std::max(out.roll_peak_deg, std::abs(s - st.s[torso_roll]) * 180.0 / M_PI);
      out.roll_end_deg = std::abs(s - st.s[torso_roll]) * 180.0 / M_PI;
      prev = s;
    }
    return out;
  };
  const Run off = run(0.0, 0.05), on = run(rate, 0.05);
  std::printf("[lateral return rate %.2f rad/s] torso roll peak %.2f / %.2f deg, at 1.8 s %.2f / %.2f deg, return "
              "speed at most %.3f / %.3f rad/s (off / on)\n", rate, off.roll_peak_deg,
              on.roll_peak_deg, off.roll_end_deg, on.roll_end_deg, off.speed_max, on.speed_max);
  EXPECT_GT(off.roll_peak_deg, 2.0);  // the burst rolls the trunk
  EXPECT_GT(off.speed_max, 1.5 * rate);  // without the rate it comes back faster than the rate
  EXPECT_LE(on.speed_max, rate * 1.05);
  EXPECT_GT(on.roll_end_deg, off.roll_end_deg + 1.0);
  const Run off_within = run(0.0, 0.019), on_within = run(rate, 0.019);  // within the deadband: no burst
  for (size_t i = 0; i < off_within.nus.size(); ++i) EXPECT_EQ(off_within.nus[i], on_within.nus[i]) << i;
}

TEST(WholeBodyIk, PostureTaskBringsJointsToHomeWithFeetFixed) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  WholeBodyParams p;
  WholeBodyIk ik;
  ik.initialize(p, m);
  WholeBodyIn in = standingInput(st);
  // Perturb every joint by up to 8 deg (inside the limits).
  for (int i = 0; i < m.nJoints(); ++i)
    in.s[i] = std::clamp(st.s[i] + 0.14 * std::sin(1.7 * i + 0.3), m.jointPositionMin()[i] + 0.01,
                         m.jointPositionMax()[i] - 0.01);
  const double err0 = (in.s - st.s).norm();
  int relaxed = 0;
  for (int k = 0; k < 600; ++k) {
    ik.setInput(in);
    const IkStatus s = ik.advance();
    ASSERT_NE(s, IkStatus::held) << k;  // the first ticks may relax the feet tasks (initial errors of cm)
    relaxed += s == IkStatus::relaxed;
    if (k >= 100) EXPECT_EQ(s, IkStatus::ok) << k;
  }
  const double err = (ik.output().s_des - m.homePosture()).norm();
  std::printf("[posture] |s - s_home| from %.3g rad to %.3g rad in 6 s (%d relaxed ticks at the start)\n", err0,
              err, relaxed);
  EXPECT_LT(err, 1e-3);
}

TEST(WholeBodyIk, JointPositionLimitsStopWithinOneTick) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  WholeBodyParams p;
  const int elbow = 6;  // l_elbow
  ASSERT_EQ(m.jointNames()[elbow], "l_elbow");
  p.posture_deg.assign(m.config().home_posture_deg.begin(), m.config().home_posture_deg.end());
  p.posture_deg[elbow] = m.jointPositionMax()[elbow] * 180 / M_PI + 30.0;  // beyond the limit
  p.posture_gain = 50.0;
  WholeBodyIk ik;
  ik.initialize(p, m);
  WholeBodyIn in = standingInput(st);
  double max_s = -1e9;
  for (int k = 0; k < 300; ++k) {
    ik.setInput(in);
    ik.advance();
    max_s = std::max(max_s, ik.output().s_des[elbow]);
    EXPECT_LE(std::abs(ik.output().s_dot_cmd[elbow]), m.jointVelocityLimit()[elbow] + 1e-6);
  }
  EXPECT_LE(max_s, m.jointPositionMax()[elbow] + 1e-7);
  EXPECT_NEAR(max_s, m.jointPositionMax()[elbow], 1e-4);
}

/// Params of a test variant: "ours", "proxqp", "qpoases", or "proxqp+k"/"ours+k" (the angular momentum task on).
WholeBodyParams paramsForVariant(const std::string& variant) {
  WholeBodyParams p;
  const bool k = variant.size() > 2 && variant.compare(variant.size() - 2, 2, "+k") == 0;
  p.backend = k ? variant.substr(0, variant.size() - 2) : variant;
  if (k) p.angular_momentum_weight = 10.0, p.angular_momentum_gain = 1.0;
  return p;
}

TEST(WholeBodyIk, UnreachableFootReferenceRelaxesOrHoldsWithWarningAndNoNan) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  for (const std::string backend : {"ours", "proxqp", "qpoases", "proxqp+k", "ours+k"}) {
    const WholeBodyParams p = paramsForVariant(backend);
    WholeBodyIk ik;
    ik.initialize(p, m);
    WholeBodyIn in = standingInput(st);
    in.W_H_L_ref.p.x() += 1.0;  // a metre ahead: out of reach and far beyond the joint speed limits
    bool warned = false;
    for (int k = 0; k < 50; ++k) {
      ik.setInput(in);
      const IkStatus s = ik.advance();
      warned = warned || ik.output().warning;
      EXPECT_NE(s, IkStatus::ok) << backend << " tick " << k;
      ASSERT_TRUE(ik.output().s_des.allFinite());
      ASSERT_TRUE(ik.output().s_dot_cmd.allFinite());
      for (int i = 0; i < m.nJoints(); ++i) {
        EXPECT_LE(ik.output().s_des[i], m.jointPositionMax()[i] + 1e-7);
        EXPECT_GE(ik.output().s_des[i], m.jointPositionMin()[i] - 1e-7);
      }
    }
    EXPECT_TRUE(warned) << backend;
  }
}

TEST(WholeBodyIk, NanInputHoldsPreviousSolutionWithWarning) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  for (const std::string mode : {"position", "velocity"}) {
    WholeBodyParams p;
    p.mode = mode;
    WholeBodyIk ik;
    ik.initialize(p, m);
    WholeBodyIn in = standingInput(st);
    ik.setInput(in);
    ASSERT_EQ(ik.advance(), IkStatus::ok);
    const Eigen::VectorXd s_before = ik.output().s_des;
    in.W_p_com_ref.x() = std::nan("");
    ik.setInput(in);
    EXPECT_EQ(ik.advance(), IkStatus::held);
    EXPECT_TRUE(ik.output().warning);
    EXPECT_TRUE(ik.output().s_des.allFinite());
    EXPECT_TRUE(ik.output().s_dot_cmd.allFinite());
    if (mode == "position") EXPECT_LT((ik.output().s_des - s_before).norm(), 1e-12);
  }
}

TEST(WholeBodyIk, BadInputSizesAreConfigErrors) {
  const RobotModel& m = icub();
  WholeBodyIk ik;
  ik.initialize(WholeBodyParams(), m);
  WholeBodyIn in = standingInput(walkref::standingAtHome(m));
  in.s.resize(5);
  EXPECT_THROW(ik.setInput(in), ConfigError);
}

TEST(WholeBodyParams, CheckNamesTheOffendingField) {
  const RobotModel& m = icub();
  auto expectError = [&](WholeBodyParams p, const std::string& field) {
    try {
      WholeBodyIk ik;
      ik.initialize(p, m);
      ADD_FAILURE() << "no error for " << field;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  WholeBodyParams p;
  p.foot_kp = -1.0;
  expectError(p, "wholebody.foot_kp");
  p = WholeBodyParams();
  p.torso_weight = -2.0;
  expectError(p, "wholebody.torso_weight");
  p = WholeBodyParams();
  p.posture_deg = {0, 0, 0};
  expectError(p, "wholebody.posture_deg");
  p = WholeBodyParams();
  p.torso_frame = "no_such_frame";
  expectError(p, "wholebody.torso_frame: unknown frame 'no_such_frame'");
  p = WholeBodyParams();
  p.mode = "torque";
  expectError(p, "wholebody.mode");
  p = WholeBodyParams();
  p.backend = "osqp";
  expectError(p, "wholebody.backend");
  p = WholeBodyParams();
  p.angular_momentum_axes = {1, 1};
  expectError(p, "wholebody.angular_momentum_axes");
  p = WholeBodyParams();
  p.angular_momentum_weight = -1.0;
  expectError(p, "wholebody.angular_momentum_weight");
  // Read from a YAML tree through the same schema.
  WholeBodyParams q;
  EXPECT_THROW(readParams(q, ConfigTree::fromString("posture_gain: -3"), "wholebody"), ConfigError);
  WholeBodyParams q2;
  readParams(q2, ConfigTree::fromString("mode: velocity\nbackend: qpoases"), "wholebody");
  EXPECT_EQ(q2.mode, "velocity");
}

TEST(WholeBodyIk, ControlTickMakesNoHeapAllocationInOurCode) {
  const RobotModel& m = icub();
  const Standing st = walkref::standingAtHome(m);
  const WalkReference ref(st);
  for (const std::string backend : {"ours", "proxqp", "qpoases", "proxqp+k", "ours+k"}) {
    const WholeBodyParams p = paramsForVariant(backend);
    WholeBodyIk ik;
    ik.initialize(p, m);
    WholeBodyIn in = standingInput(st);
    long prepare_allocs = 0, advance_allocs = 0, setinput_allocs = 0;
    for (int k = 0; k < 300; ++k) {
      ref.fill(k * p.dt, in);
      const bool count = k >= 10;
      g_allocs = 0;
      g_count_allocs = count;
      ik.setInput(in);
      g_count_allocs = false;
      setinput_allocs += g_allocs;
      g_allocs = 0;
      g_count_allocs = count;
      ik.prepare();  // model update, task Jacobians, QP filled in place
      g_count_allocs = false;
      prepare_allocs += g_allocs;
      g_allocs = 0;
      g_count_allocs = count;
      ik.advance();  // the whole tick, QP solve included
      g_count_allocs = false;
      advance_allocs += g_allocs;
    }
    std::printf("[alloc %s] over 290 ticks: setInput %ld, prepare %ld, whole advance (incl. QP solve) %ld\n",
                backend.c_str(), setinput_allocs, prepare_allocs, advance_allocs);
    EXPECT_EQ(setinput_allocs, 0) << backend;
    EXPECT_EQ(prepare_allocs, 0) << backend;
    // Our solver allocates nothing either (ProxQP and qpOASES do, inside their solves).
    if (backend.rfind("ours", 0) == 0) EXPECT_EQ(advance_allocs, 0) << backend;
  }
}

TEST(WholeBodyIk, PositionModeTracksAPlannedTenStepWalk) {
  // The CoM and feet references of a walk from the planner layer (default PlannerParams, 0.2 m/s for 6 s), fed
  // straight to the position-mode IK on the kinematic model alone (the IK integrates its own state exactly).
  const RobotModel& m = icub();
  RobotData d(m);
  // Home stance as in the walk runner's plan mode: the sole poses at the home posture, turned flat, facing +x
  // with the middle of the feet at the origin.
  update(m, d, Pose::identity(), m.homePosture());
  const Pose B_H_L = framePose(m, d, m.leftSoleFrame()), B_H_R = framePose(m, d, m.rightSoleFrame());
  const double yl = yawOf(B_H_L.R), yr = yawOf(B_H_R.R);
  const double heading = std::atan2(std::sin(yl) + std::sin(yr), std::cos(yl) + std::cos(yr));
  const Eigen::Vector3d mid = 0.5 * (B_H_L.p + B_H_R.p);
  Pose W_H_Lflat;  // the flat left sole in the turned stance
  W_H_Lflat.p = rotZ(-heading) * (B_H_L.p - mid);
  W_H_Lflat.p.z() = 0.0;
  W_H_Lflat.R = rotZ(wrapAngle(yl - heading));
  // The base pose that puts the left sole exactly there; the right one follows from the home posture.
  Pose W_H_B;
  W_H_B.R = W_H_Lflat.R * B_H_L.R.transpose();
  W_H_B.p = W_H_Lflat.p - W_H_B.R * B_H_L.p;
  Eigen::VectorXd s = m.homePosture();
  update(m, d, W_H_B, s);
  const Pose L0 = framePose(m, d, m.leftSoleFrame()), R0 = framePose(m, d, m.rightSoleFrame());
  auto flat = [](const Pose& P) {
    planner::FootPose f;
    f.W_p = P.p;
    f.W_p.z() = 0.0;
    f.yaw = yawOf(P.R);
    return f;
  };
  planner::FootGeometry geom;
  geom.length = m.config().foot_length;
  geom.width = m.config().foot_width;
  geom.offset_x = m.config().foot_offset_x;
  geom.offset_y = m.config().foot_offset_y;
  const planner::WalkingPlan plan =
      planner::planWalk(planner::PlannerParams(), geom, flat(L0), flat(R0), planner::WalkCommand::velocity(0.2, 0.0, 6.0));
  const int n_steps = static_cast<int>(plan.footsteps().size());
  EXPECT_GE(n_steps, 9);
  EXPECT_LE(n_steps, 13);

  WholeBodyParams p;  // position mode, defaults but the position architectures' feet gain
  p.foot_kp = 60.0;   // python/dcmwalk/data/architectures/*_position.yaml
  WholeBodyIk ik;
  ik.initialize(p, m);
  // Torso reference as in the walk runner: the torso frame's start orientation relative to the feet heading,
  // turned with the planned feet heading.
  const int torso = p.torso_frame.empty() ? m.torsoFrame() : m.frameIndex(p.torso_frame);
  const Eigen::Matrix3d F_R_T = rotZ(-std::atan2(std::sin(yawOf(L0.R)) + std::sin(yawOf(R0.R)), std::cos(yawOf(L0.R)) + std::cos(yawOf(R0.R)))) * framePose(m, d, torso).R;
  auto poseOf = [](const planner::FootSample& f) {
    Pose P;
    P.p = f.W_p;
    P.R = f.W_R;
    return P;
  };
  auto fillRef = [&](double t, WholeBodyIn& in) {
    planner::PlanSample ps;
    plan.sample(t, ps);
    in.W_H_L_ref = poseOf(ps.feet[0]);
    in.W_H_R_ref = poseOf(ps.feet[1]);
    in.W_v_L_ref << ps.feet[0].W_v, ps.feet[0].W_omega;
    in.W_v_R_ref << ps.feet[1].W_v, ps.feet[1].W_omega;
    in.W_p_com_ref = ps.W_p_com;
    in.W_v_com_ref = ps.W_v_com;
    in.W_R_T_ref = rotZ(ps.heading) * F_R_T;
  };
  {
    WholeBodyIn r;
    fillRef(0.0, r);
    std::printf("[planned walk] %d footsteps, %.2f s; start errors: feet %.3g / %.3g mm, %.3g / %.3g deg, CoM %.3g mm\n",
                n_steps, plan.duration(), (L0.p - r.W_H_L_ref.p).norm() * 1e3, (R0.p - r.W_H_R_ref.p).norm() * 1e3,
                angleDeg(L0.R, r.W_H_L_ref.R), angleDeg(R0.R, r.W_H_R_ref.R),
                (comPosition(m, d) - r.W_p_com_ref).norm() * 1e3);
  }
  WholeBodyIn in;
  in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
  WalkErrors e;
  double a_max = 0;
  const int ticks = static_cast<int>(std::ceil(plan.duration() / p.dt));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * p.dt;
    in.W_H_B = W_H_B;
    in.s = s;
    fillRef(t, in);
    ik.setInput(in);
    if (ik.advance() != IkStatus::ok) ++e.not_ok;
    W_H_B = ik.output().W_H_B_des;
    s = ik.output().s_des;
    in.s_dot = ik.output().s_dot_cmd;
    in.W_v_B = ik.output().nu.head<6>();
    // The new state against the reference at t + dt, at every tick.
    WholeBodyIn r;
    fillRef(t + p.dt, r);
    update(m, d, W_H_B, s);
    const Pose L = framePose(m, d, m.leftSoleFrame()), R = framePose(m, d, m.rightSoleFrame());
    const double ep = std::max((L.p - r.W_H_L_ref.p).norm(), (R.p - r.W_H_R_ref.p).norm());
    const double eo = std::max(angleDeg(L.R, r.W_H_L_ref.R), angleDeg(R.R, r.W_H_R_ref.R));
    const double ec = (comPosition(m, d) - r.W_p_com_ref).norm();
    double lim = -1e9;
    for (int i = 0; i < m.nJoints(); ++i)
      lim = std::max({lim, s[i] - m.jointPositionMax()[i], m.jointPositionMin()[i] - s[i]});
    EXPECT_LT(ep, 1e-3) << "t=" << t;  // the lag a dt / (2 K_p) is 2.1 mm at foot_kp 30, 1.05 mm at 60
    EXPECT_LT(eo, 0.5) << "t=" << t;
    EXPECT_LT(ec, 1e-3) << "t=" << t;
    EXPECT_LE(lim, 0.0) << "t=" << t;
    e.foot_pos = std::max(e.foot_pos, ep);
    for (int f = 0; f < 2; ++f) {  // reference acceleration of the feet over the tick [m/s^2]
      const Eigen::Vector3d v0 = (f ? in.W_v_R_ref : in.W_v_L_ref).head<3>(), v1 = (f ? r.W_v_R_ref : r.W_v_L_ref).head<3>();
      a_max = std::max(a_max, (v1 - v0).norm() / p.dt);
    }
    e.foot_deg = std::max(e.foot_deg, eo);
    e.com = std::max(e.com, ec);
    e.limit_violation = std::max(e.limit_violation, lim);
    ++e.ticks;
  }
  EXPECT_EQ(e.not_ok, 0);
  // Independent account of the feet position error: eq. (17) in discrete time with the reference velocity held
  // over a tick, e_{k+1} = (1 - K_p dt) e_k - a dt^2 / 2, lags a reference of acceleration a by a dt / (2 K_p)
  // at steady state. The planned swings (x, y over 80 % of the swing by cubics) reach ~10 m/s^2, so the lag,
  // not a tracking failure, sets the maximum (measured: 1.69 mm at K_p = 30, 0.93 mm at 60, 0.63 mm at 100).
  const double lag = a_max * p.dt / (2.0 * p.foot_kp);
  EXPECT_LT(e.foot_pos, 1.1 * lag + 1e-4);
  EXPECT_GT(e.foot_pos, 0.5 * lag);
  std::printf("[planned walk] feet reference acceleration max %.3g m/s^2: predicted lag a dt / (2 K_p) = %.3g mm\n",
              a_max, lag * 1e3);
  std::printf("[planned walk] %d ticks: max foot pos err %.3g mm, foot ori err %.3g deg, CoM err %.3g mm, "
              "max joint limit excess %.3g rad (<= 0: inside), not ok %d\n",
              e.ticks, e.foot_pos * 1e3, e.foot_deg, e.com * 1e3, e.limit_violation, e.not_ok);
}
