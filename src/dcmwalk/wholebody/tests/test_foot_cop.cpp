// Foot CoP control (foot_cop.hpp): the distribution of the desired ZMP over the feet, the admittance law's
// signs and bounds, and its discrete loop on a toy ankle plant checked against the characteristic polynomial; the
// force-difference loop (force_difference) at the end.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/wholebody/foot_cop.hpp"

// The allocation counters of this binary (defined with operator new in test_wholebody.cpp's
// test_alloc_counter.hpp; the same inline definitions).
namespace dcmwalk::testing {
inline std::atomic<bool> g_count_allocs{false};
inline std::atomic<long> g_allocs{0};
}  // namespace dcmwalk::testing

using namespace dcmwalk;
using namespace dcmwalk::wholebody;

namespace {

planner::FootGeometry icubFoot() {
  planner::FootGeometry g;
  g.length = 0.16;
  g.width = 0.072;
  g.offset_x = 0.0265;
  g.offset_y = 0.0;
  return g;
}

model::Pose sole(double x, double y, double yaw) {
  model::Pose P;
  P.p << x, y, 0.0;
  P.R = rotZ(yaw);
  return P;
}

Eigen::Vector2d world(const model::Pose& P, const Eigen::Vector2d& c) {
  return (P.p + P.R * Eigen::Vector3d(c.x(), c.y(), 0.0)).head<2>();
}

/// A wrench of normal force fz with its CoP at c (sole coordinates): tau = c x f.
model::Vector6d wrenchAt(double fz, const Eigen::Vector2d& c) {
  model::Vector6d w = model::Vector6d::Zero();
  w(2) = fz;
  w(3) = c.y() * fz;
  w(4) = -c.x() * fz;
  return w;
}

FootCopParams onParams() {
  FootCopParams p;
  p.enabled = true;
  return p;
}

/// Largest root modulus of z^d - a z^(d-1) + L = 0 (the loop theta_k = a theta_{k-1} - L theta_{k-d}).
double spectralRadius(int d, double a, double L) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);  // companion matrix of z^d + c_{d-1} z^{d-1} + ... + c_0
  std::vector<double> c(d, 0.0);                    // c_j: coefficient of z^j
  c[d - 1] = -a;
  c[0] += L;
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0;
  for (int j = 0; j < d; ++j) C(j, d - 1) = -c[j];
  double r = 0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(C);
  for (int i = 0; i < d; ++i) r = std::max(r, std::abs(es.eigenvalues()(i)));
  return r;
}

/// Toy ankle plant: the measured ankle pitch torque is tau0 - K theta_{k-d} (rigid sole on a stiff floor, the
/// commanded offset reaching the torque d ticks later). Runs the law for n ticks; returns theta per tick.
std::vector<double> runToyLoop(const FootCopParams& p, double K, int d, double x_cop0, double x_des, int n,
                               double fz = 300.0) {
  FootCop fc;
  fc.initialize(p, icubFoot(), 0.01);
  std::vector<double> th(n, 0.0);
  const model::Pose L = sole(0, 0.05, 0), R = sole(0, -0.05, 0);
  for (int k = 0; k < n; ++k) {
    const double th_del = k - d >= 0 ? th[k - d] : 0.0;
    const double tau_y = -x_cop0 * fz - K * th_del;  // pitch +: toe down, CoP forward, tau_y more negative
    FootCopIn in;
    in.L_wrench << 0, 0, fz, 0, tau_y, 0;
    in.R_wrench.setZero();
    in.W_H_L = L;
    in.W_H_R = R;
    in.W_zmp_des = world(L, Eigen::Vector2d(x_des, 0));
    in.L_stance = true;
    in.R_stance = false;
    fc.setInput(in);
    fc.advance();
    th[k] = fc.output().foot[0].theta.y();
  }
  return th;
}

}  // namespace

TEST(FootCop, DoubleSupportDistributionReproducesTheDesiredZmp) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto g = icubFoot();
  const SoleBox box[2] = {soleBox(g, planner::Foot::Left, 0.01), soleBox(g, planner::Foot::Right, 0.01)};
  for (int trial = 0; trial < 200; ++trial) {
    const model::Pose W_H[2] = {sole(0.05 * u(rng), 0.08 + 0.01 * u(rng), 0.2 * u(rng)),
                                sole(0.05 * u(rng), -0.08 + 0.01 * u(rng), 0.2 * u(rng))};
    const double f_z[2] = {200 + 150 * u(rng), 200 + 150 * u(rng)};
    const bool active[2] = {true, true};
    // A desired ZMP near the force-weighted centre, so that no clamp is active.
    const Eigen::Vector2d a0 = world(W_H[0], box[0].centre()), a1 = world(W_H[1], box[1].centre());
    const Eigen::Vector2d r = (f_z[0] * a0 + f_z[1] * a1) / (f_z[0] + f_z[1]) + 0.02 * Eigen::Vector2d(u(rng), u(rng));
    Eigen::Vector2d c[2];
    distributeZmp(r, W_H, box, active, f_z, c);
    // Way 1: the force-weighted mean of the two world CoPs is the desired ZMP.
    const Eigen::Vector2d zmp = (f_z[0] * world(W_H[0], c[0]) + f_z[1] * world(W_H[1], c[1])) / (f_z[0] + f_z[1]);
    EXPECT_LT((zmp - r).norm(), 1e-12);
    // Way 2: the weighted cost sum f_i |c_i - a_i|^2 grows along every feasible direction (minimum norm): moving
    // foot 0 by v and foot 1 by -f_0 v / f_1 keeps the constraint.
    const Eigen::Vector2d s0 = world(W_H[0], c[0]) - a0, s1 = world(W_H[1], c[1]) - a1;
    const double J = f_z[0] * s0.squaredNorm() + f_z[1] * s1.squaredNorm();
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector2d v = 1e-3 * Eigen::Vector2d(std::cos(k * M_PI / 4), std::sin(k * M_PI / 4));
      const double Jv = f_z[0] * (s0 + v).squaredNorm() + f_z[1] * (s1 - f_z[0] / f_z[1] * v).squaredNorm();
      EXPECT_GT(Jv, J);
    }
  }
}

TEST(FootCop, SingleSupportDesiredCopIsTheZmpClampedIntoTheShrunkSole) {
  const auto g = icubFoot();
  const double margin = 0.01;
  const SoleBox box[2] = {soleBox(g, planner::Foot::Left, margin), soleBox(g, planner::Foot::Right, margin)};
  const model::Pose W_H[2] = {sole(0.1, 0.07, 0.3), sole(0.0, -0.07, 0.0)};
  const double f_z[2] = {320, 0};
  const bool active[2] = {true, false};
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector2d r = W_H[0].p.head<2>() + Eigen::Vector2d(u(rng), u(rng));
    Eigen::Vector2d c[2];
    distributeZmp(r, W_H, box, active, f_z, c);
    // Brute force: the nearest point of the shrunk sole rectangle (a grid over it, 0.5 mm).
    double best = 1e9;
    Eigen::Vector2d nearest;
    for (double x = g.offset_x - 0.5 * g.length + margin; x <= g.offset_x + 0.5 * g.length - margin + 1e-9; x += 5e-4)
      for (double y = -0.5 * g.width + margin; y <= 0.5 * g.width - margin + 1e-9; y += 5e-4) {
        const double dd = (world(W_H[0], Eigen::Vector2d(x, y)) - r).norm();
        if (dd < best) best = dd, nearest << x, y;
      }
    EXPECT_LT((c[0] - nearest).norm(), 1e-3);
    EXPECT_EQ(c[1], box[1].centre());  // the foot in the air keeps its centre
  }
}

TEST(FootCop, CopAheadOfTheDesiredPitchesTheToeUpAndCopLeftRollsTheLeftEdgeUp) {
  FootCop fc;
  fc.initialize(onParams(), icubFoot(), 0.01);
  FootCopIn in;
  in.W_H_L = sole(0, 0.07, 0);
  in.W_H_R = sole(0, -0.07, 0);
  in.L_stance = true;
  in.R_stance = false;
  in.W_zmp_des = in.W_H_L.p.head<2>() + Eigen::Vector2d(0.02, 0.0);  // desired CoP 2 cm ahead of the ankle
  in.L_wrench = wrenchAt(300, Eigen::Vector2d(0.06, 0.02));            // measured ahead and to the left
  fc.setInput(in);
  fc.advance();
  const auto& o = fc.output().foot[0];
  ASSERT_TRUE(o.active);
  EXPECT_NEAR(o.cop_meas.x(), 0.06, 1e-12);
  EXPECT_NEAR(o.cop_meas.y(), 0.02, 1e-12);
  EXPECT_LT(o.theta.y(), 0.0);  // toe up: the heel takes the load, the CoP moves back
  EXPECT_GT(o.theta.x(), 0.0);  // roll +: the left (+y) edge lifts, the CoP moves right
  // Way 2: the turned reference tilts the sole's x axis up (toe up) and its y axis up (left edge up).
  Eigen::Matrix3d R = in.W_H_L.R;
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  fc.apply(0, R, w);
  EXPECT_GT(R.col(0).z(), 0.0);
  EXPECT_GT(R.col(1).z(), 0.0);
  EXPECT_NEAR(w.x(), o.theta_dot.x(), 1e-12);  // yaw 0: sole axes = world axes
  EXPECT_NEAR(w.y(), o.theta_dot.y(), 1e-12);
  // One tick from flat: theta = A dt e with e = f_z (CoP error) in torque.
  const double A = fc.params().admittance;
  EXPECT_NEAR(o.theta.y(), A * 0.01 * (-300 * (0.06 - 0.02)), 1e-12);
  EXPECT_NEAR(o.theta.x(), A * 0.01 * (300 * (0.02 - 0.0)), 1e-12);
}

TEST(FootCop, ToyAnkleLoopSettlesAtTheLeakyIntegratorsFixedPoint) {
  // Steady state of theta = a theta - A dt (K theta - e0) (a = 1 - dt/T): theta* = A T e0 / (1 + A T K).
  FootCopParams p = onParams();
  const double K = 8000, e0 = -300 * (0.05 - 0.01);  // CoP 5 cm measured, 1 cm desired
  const auto th = runToyLoop(p, K, 2, 0.05, 0.01, 600);
  const double expect = p.admittance * p.leak_time * e0 / (1 + p.admittance * p.leak_time * K);
  EXPECT_NEAR(th.back(), expect, 1e-6);
  // The residual CoP error is the leak's: e0 / (1 + A T K), a few per cent of the initial error.
  EXPECT_LT(std::abs(e0 - K * th.back()) / std::abs(e0), 1.0 / (p.admittance * p.leak_time * K));
}

TEST(FootCop, ToyLoopDecayMatchesTheCharacteristicPolynomialRoots) {
  // The per-tick loop gain L = A dt K with a d-tick delay: theta_k = a theta_{k-1} - L theta_{k-d} + A dt e0.
  // Its error decays as rho^k, rho the largest root modulus of z^d - a z^(d-1) + L. Way 1: the roots; way 2:
  // the simulated law.
  FootCopParams p = onParams();
  p.leak_time = 1e3;  // no leak: a = 1 to 1e-5
  p.max_angle_deg = 15;
  const double dt = 0.01, a = 1 - dt / p.leak_time;
  for (int d : {1, 2, 3}) {
    for (double L : {0.1, 0.25, 0.4}) {
      const double K = L / (p.admittance * dt);
      const auto th = runToyLoop(p, K, d, 0.03, 0.0, 400);
      const double th_inf = th.back();
      // Ratio of the error envelopes of two 10-tick windows n ticks apart (n such that rho^n stays well above
      // the rounding of theta), after the start-up transient.
      const double rho = spectralRadius(d, a, L);
      const int n = std::clamp(static_cast<int>(-8.0 / std::log10(rho)), 10, 40);
      double e1 = 0, e2 = 0;
      for (int k = 15; k < 25; ++k) e1 = std::max(e1, std::abs(th[k] - th_inf));
      for (int k = 15 + n; k < 25 + n; ++k) e2 = std::max(e2, std::abs(th[k] - th_inf));
      const double rho_sim = std::pow(e2 / e1, 1.0 / n);
      EXPECT_NEAR(rho_sim, rho, 0.03) << "d " << d << " L " << L;
      EXPECT_LT(rho, 1.0);
    }
  }
  // Beyond the stability limit the loop diverges (d = 2: L > a; d = 3: L > 0.618...).
  EXPECT_GT(spectralRadius(2, 1.0, 1.05), 1.0);
  EXPECT_LT(spectralRadius(3, 1.0, 0.6), 1.0);
  EXPECT_GT(spectralRadius(3, 1.0, 0.64), 1.0);
}

TEST(FootCop, OffsetReturnsToFlatExponentiallyWhenTheFootLeavesTheGround) {
  FootCopParams p = onParams();
  FootCop fc;
  fc.initialize(p, icubFoot(), 0.01);
  FootCopIn in;
  in.W_H_L = sole(0, 0.07, 0);
  in.W_H_R = sole(0, -0.07, 0);
  in.L_stance = true;
  in.R_stance = false;
  in.W_zmp_des = in.W_H_L.p.head<2>();
  in.L_wrench = wrenchAt(300, Eigen::Vector2d(0.09, -0.03));
  for (int k = 0; k < 30; ++k) {
    fc.setInput(in);
    fc.advance();
  }
  const Eigen::Vector2d th0 = fc.output().foot[0].theta;
  ASSERT_GT(th0.norm(), 1e-3);
  in.L_stance = false;  // lift-off
  in.L_wrench.setZero();
  for (int k = 1; k <= 20; ++k) {
    fc.setInput(in);
    fc.advance();
    EXPECT_FALSE(fc.output().foot[0].active);
    EXPECT_LT((fc.output().foot[0].theta - th0 * std::exp(-k * 0.01 / p.swing_leak_time)).norm(), 1e-12);
  }
}

TEST(FootCop, OffsetStaysWithinMaxAngle) {
  FootCopParams p = onParams();
  p.max_angle_deg = 2.0;
  p.leak_time = 100;
  FootCop fc;
  fc.initialize(p, icubFoot(), 0.01);
  FootCopIn in;
  in.W_H_L = sole(0, 0.07, 0);
  in.W_H_R = sole(0, -0.07, 0);
  in.R_stance = false;
  in.W_zmp_des = in.W_H_L.p.head<2>();
  in.L_wrench = wrenchAt(300, Eigen::Vector2d(-0.05, 0.035));  // an edge load the toy never relieves
  for (int k = 0; k < 500; ++k) {
    fc.setInput(in);
    fc.advance();
    EXPECT_LE(fc.output().foot[0].theta.cwiseAbs().maxCoeff(), 2.0 * M_PI / 180 + 1e-15);
  }
  EXPECT_NEAR(fc.output().foot[0].theta.cwiseAbs().maxCoeff(), 2.0 * M_PI / 180, 1e-15);
}

TEST(FootCop, DisabledOrUnloadedFeetKeepThePlannedReferences) {
  FootCopParams p;  // default
  p.enabled = false;
  FootCop fc;
  fc.initialize(p, icubFoot(), 0.01);
  FootCopIn in;
  in.W_H_L = sole(0, 0.07, 0);
  in.W_H_R = sole(0, -0.07, 0);
  in.L_wrench = wrenchAt(300, Eigen::Vector2d(0.09, 0.03));
  in.R_wrench = wrenchAt(10, Eigen::Vector2d(0.09, 0.03));  // below min_normal_force
  for (int k = 0; k < 10; ++k) {
    fc.setInput(in);
    fc.advance();
  }
  const Eigen::Matrix3d R0 = rotZ(0.4);
  for (int i = 0; i < 2; ++i) {
    Eigen::Matrix3d R = R0;
    Eigen::Vector3d w(0.1, 0.2, 0.3);
    fc.apply(i, R, w);
    EXPECT_EQ(R, R0);
    EXPECT_EQ(w, Eigen::Vector3d(0.1, 0.2, 0.3));
    EXPECT_FALSE(fc.output().foot[i].active);
  }
}

TEST(FootCop, ParamsOutOfRangeNameTheField) {
  FootCopParams p = onParams();
  p.leak_time = 0;
  FootCop fc;
  try {
    fc.initialize(p, icubFoot(), 0.01);
    FAIL() << "leak_time 0 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("foot_cop.leak_time"), std::string::npos) << e.what();
  }
  p = onParams();
  p.admittance = -1;
  EXPECT_THROW(fc.initialize(p, icubFoot(), 0.01), ConfigError);
}

TEST(FootCop, AdvanceAndApplyDoNotAllocate) {
  FootCop fc;
  FootCopParams p = onParams();
  p.force_difference = true;  // the force-difference loop too (both feet in stance below)
  fc.initialize(p, icubFoot(), 0.01);
  FootCopIn in;
  in.W_H_L = sole(0, 0.07, 0);
  in.W_H_R = sole(0, -0.07, 0);
  in.L_wrench = wrenchAt(300, Eigen::Vector2d(0.09, 0.03));
  in.R_wrench = wrenchAt(200, Eigen::Vector2d(-0.02, 0.01));
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), pz = Eigen::Vector3d::Zero(), vz = Eigen::Vector3d::Zero();
  dcmwalk::testing::g_allocs = 0;
  dcmwalk::testing::g_count_allocs = true;
  for (int k = 0; k < 20; ++k) {
    fc.setInput(in);
    fc.advance();
    fc.apply(0, R, w);
    fc.applyHeight(0, pz, vz);
  }
  dcmwalk::testing::g_count_allocs = false;
  EXPECT_EQ(dcmwalk::testing::g_allocs, 0);
  EXPECT_TRUE(fc.output().force_difference_active);
  EXPECT_NE(fc.output().dz, 0.0);
}

TEST(FootCop, VelocityIkGetsTheRateOnlyPositionIkAlsoTheTurnedReference) {
  FootCop fc;
  fc.initialize(onParams(), icubFoot(), 0.01);
  FootCopIn in;
  in.W_H_L = sole(0, 0.07, 0.5);
  in.W_H_R = sole(0, -0.07, 0.5);
  in.R_stance = false;
  in.W_zmp_des = in.W_H_L.p.head<2>();
  in.L_wrench = wrenchAt(300, Eigen::Vector2d(0.08, 0.02));
  for (int k = 0; k < 5; ++k) {
    fc.setInput(in);
    fc.advance();
  }
  const auto& o = fc.output().foot[0];
  const Eigen::Vector3d w_expect = in.W_H_L.R * Eigen::Vector3d(o.theta_dot.x(), o.theta_dot.y(), 0.0);
  Eigen::Matrix3d Rv = in.W_H_L.R, Rp = in.W_H_L.R;
  Eigen::Vector3d wv = Eigen::Vector3d::Zero(), wp = Eigen::Vector3d::Zero();
  fc.apply(0, Rv, wv, false);
  fc.apply(0, Rp, wp, true);
  EXPECT_EQ(Rv, in.W_H_L.R);
  EXPECT_LT((wv - w_expect).norm(), 1e-15);
  EXPECT_LT((wp - w_expect).norm(), 1e-15);
  // Way 2 for the turned reference: its rotation from the plan, expressed in the sole axes, is the offset.
  const Eigen::AngleAxisd d(in.W_H_L.R.transpose() * Rp);
  EXPECT_LT((d.angle() * d.axis() - Eigen::Vector3d(o.theta.x(), o.theta.y(), 0.0)).norm(), 1e-12);
}

// The gain margin check of initialize() (foot_cop.hpp, DEVELOPERS: a loop closed through the plant at the tick rate
// refuses a setting below margin 1). Way 1: the margin against the closed form of d = 2 without leak (z^2 - z + L
// is stable for L < 1, so m = 1 / (A dt K)) and against the roots of the characteristic polynomial at m; way 2: the
// block itself on the toy ankle plant of that model decays at 0.98 x the largest stable admittance and grows at
// 1.02 x; initialize accepts the first and refuses the second, naming foot_cop.admittance.
TEST(FootCop, AdmittanceBeyondTheLoopsGainMarginIsRefusedAndTheMarginMatchesTheBlockOnTheModelPlant) {
  FootCopParams p = onParams();
  p.leak_time = 1e6;       // a = 1 - 1e-8: the closed form of the leak-free loop
  p.max_angle_deg = 15.0;  // no clamp in the toy runs
  const double dt = 0.01;
  const double m = footCopLoopGainMargin(p.admittance, dt, p.plant_stiffness, 2, p.leak_time);
  EXPECT_NEAR(m, 1.0 / (p.admittance * dt * p.plant_stiffness), 1e-4 * m);
  EXPECT_NEAR(spectralRadius(2, 1.0 - dt / p.leak_time, m * p.admittance * dt * p.plant_stiffness), 1.0, 1e-5);
  // The defaults (iCub's K1 = 7410 N m/rad, d = 2, leak 1 s): margin 13.5 (the header).
  const FootCopParams def;
  EXPECT_NEAR(footCopLoopGainMargin(def.admittance, dt, def.plant_stiffness, def.plant_delay_ticks, def.leak_time),
              13.5, 0.1);
  const double A_max = m * p.admittance;
  // The block at 0.98 A_max (accepted) on the toy plant, once with the configured stiffness (loop gain 0.98 of
  // the limit) and once with a stiffer one (1.02 of it: what 1.02 A_max would close on the configured plant).
  FootCopParams q = p;
  q.admittance = 0.98 * A_max;
  for (double f : {0.98, 1.02}) {
    const double K = q.plant_stiffness * f / 0.98;
    const auto th = runToyLoop(q, K, 2, 0.03, 0.0, 1500);
    const double th_inf = q.admittance * q.leak_time * (-300 * 0.03) / (1 + q.admittance * q.leak_time * K);
    double early = 0, late = 0;
    for (int k = 20; k < 40; ++k) early = std::max(early, std::abs(th[k] - th_inf));
    for (int k = 1400; k < 1420; ++k) late = std::max(late, std::abs(th[k] - th_inf));
    if (f < 1) EXPECT_LT(late, 0.5 * early) << f;
    else EXPECT_GT(late, 2.0 * early) << f;
  }
  {
    FootCop fc;
    EXPECT_NO_THROW(fc.initialize(q, icubFoot(), dt));
    q.admittance = 1.02 * A_max;
    try {
      fc.initialize(q, icubFoot(), dt);
      ADD_FAILURE() << "admittance " << q.admittance << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("foot_cop.admittance"), std::string::npos) << e.what();
    }
  }
  // Off, the block closes no loop: any admittance is accepted.
  FootCopParams off = p;
  off.enabled = false;
  off.admittance = 10.0 * A_max;
  FootCop fc;
  EXPECT_NO_THROW(fc.initialize(off, icubFoot(), dt));
}

// ------------------------------------------------------------------------------------------------------------------
// Foot force-difference control (foot_cop.hpp, force_difference): the desired split of the normal forces, the law's
// sign and bounds, the return to zero out of double support, and its discrete loop on a toy plant checked against the
// characteristic polynomial.
namespace {

FootCopParams ffdParams() {
  FootCopParams p;
  p.force_difference = true;  // the ankle admittance stays off: the force-difference loop alone
  return p;
}

/// Both feet in double support, 0.1 m apart, the desired ZMP at r; measured normal forces f_L, f_R.
FootCopIn doubleSupport(double f_L, double f_R, const Eigen::Vector2d& r) {
  FootCopIn in;
  in.W_H_L = sole(0, 0.05, 0);
  in.W_H_R = sole(0, -0.05, 0);
  in.L_wrench.setZero();
  in.R_wrench.setZero();
  in.L_wrench(2) = f_L;
  in.R_wrench(2) = f_R;
  in.W_zmp_des = r;
  in.L_stance = in.R_stance = true;
  return in;
}

/// Toy plant: the measured force difference is df0 - k dz_{k-d} (the offset pressing one foot in d ticks later),
/// the total 330 N, the desired ZMP midway (desired difference 0). Runs the block n ticks; returns dz per tick.
std::vector<double> runToyForceLoop(const FootCopParams& p, double k, int d, double df0, int n) {
  FootCop fc;
  fc.initialize(p, icubFoot(), 0.01);
  std::vector<double> dz(n, 0.0);
  const Eigen::Vector2d mid = world(sole(0, 0, 0), icubFoot().offset_x * Eigen::Vector2d::UnitX());
  for (int i = 0; i < n; ++i) {
    const double df = df0 - k * (i - d >= 0 ? dz[i - d] : 0.0);
    fc.setInput(doubleSupport(165 + 0.5 * df, 165 - 0.5 * df, mid));
    fc.advance();
    dz[i] = fc.output().dz;
  }
  return dz;
}

}  // namespace

TEST(FootForceDifference, TooMuchForceOnTheLeftRaisesTheLeftReferenceAndLowersTheRightOne) {
  FootCop fc;
  const FootCopParams p = ffdParams();
  fc.initialize(p, icubFoot(), 0.01);
  const Eigen::Vector2d mid(icubFoot().offset_x, 0.0);  // the midpoint of the sole centres: desired split 50/50
  fc.setInput(doubleSupport(250, 80, mid));
  fc.advance();
  const auto& o = fc.output();
  ASSERT_TRUE(o.force_difference_active);
  EXPECT_NEAR(o.df_des, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(o.df_meas, 170.0);
  // One tick from zero: dz = K dt e.
  EXPECT_NEAR(o.dz, p.force_difference_gain * 0.01 * 170.0, 1e-15);
  EXPECT_GT(o.dz, 0.0);
  // Way 2: the references it gives: the left sole up by dz / 2, the right one down by dz / 2, rates alike.
  Eigen::Vector3d pL(0, 0.05, 0), vL = Eigen::Vector3d::Zero(), pR(0, -0.05, 0), vR = Eigen::Vector3d::Zero();
  fc.applyHeight(0, pL, vL);
  fc.applyHeight(1, pR, vR);
  EXPECT_GT(pL.z(), 0.0);
  EXPECT_LT(pR.z(), 0.0);
  EXPECT_NEAR(pL.z() - pR.z(), o.dz, 1e-18);
  EXPECT_NEAR(vL.z() - vR.z(), o.dz / 0.01, 1e-15);
  // The velocity IK's form: the rate only, the position as planned.
  Eigen::Vector3d q(0, 0.05, 0), w = Eigen::Vector3d::Zero();
  fc.applyHeight(0, q, w, false);
  EXPECT_EQ(q.z(), 0.0);
  EXPECT_NEAR(w.z(), 0.5 * o.dz / 0.01, 1e-15);
}

TEST(FootForceDifference, DesiredSplitPutsTheForceWeightedSoleCentresAtTheNearestPointToTheDesiredZmp) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto g = icubFoot();
  FootCopParams p = ffdParams();
  p.force_difference_min_share = 0.1;
  const SoleBox box[2] = {soleBox(g, planner::Foot::Left, p.margin), soleBox(g, planner::Foot::Right, p.margin)};
  for (int trial = 0; trial < 200; ++trial) {
    FootCop fc;
    fc.initialize(p, g, 0.01);
    FootCopIn in = doubleSupport(100 + 100 * (1 + u(rng)), 100 + 100 * (1 + u(rng)), Eigen::Vector2d::Zero());
    in.W_H_L = sole(0.05 * u(rng), 0.08 + 0.02 * u(rng), 0.3 * u(rng));
    in.W_H_R = sole(0.05 * u(rng), -0.08 + 0.02 * u(rng), 0.3 * u(rng));
    in.W_zmp_des = 0.15 * Eigen::Vector2d(u(rng), u(rng));
    fc.setInput(in);
    fc.advance();
    const auto& o = fc.output();
    ASSERT_TRUE(o.force_difference_active);
    const double F = in.L_wrench(2) + in.R_wrench(2);
    const double alpha = 0.5 * (1.0 + o.df_des / F);  // f_L,d / F
    const Eigen::Vector2d a0 = world(in.W_H_L, box[0].centre()), a1 = world(in.W_H_R, box[1].centre());
    // Way 1: alpha minimises |alpha a_L + (1 - alpha) a_R - r| over [s, 1 - s] (a grid of 1e-4).
    double best = 1e9, best_alpha = 0;
    for (double t = 0.1; t <= 0.9 + 1e-12; t += 1e-4) {
      const double d = (t * a0 + (1 - t) * a1 - in.W_zmp_des).norm();
      if (d < best) best = d, best_alpha = t;
    }
    EXPECT_NEAR(alpha, best_alpha, 2e-4);
    // Way 2: inside the bounds the residual is orthogonal to the segment between the centres.
    if (alpha > 0.1 + 1e-9 && alpha < 0.9 - 1e-9)
      EXPECT_NEAR((alpha * a0 + (1 - alpha) * a1 - in.W_zmp_des).dot(a0 - a1), 0.0, 1e-12);
    EXPECT_GE(alpha, 0.1 - 1e-12);
    EXPECT_LE(alpha, 0.9 + 1e-12);
  }
}

TEST(FootForceDifference, OffsetIsBoundedAndReturnsToZeroExponentiallyOutOfDoubleSupport) {
  FootCopParams p = ffdParams();
  p.force_difference_max = 1e-4;
  p.force_difference_gain = 1e-5;
  FootCop fc;
  fc.initialize(p, icubFoot(), 0.01);
  const Eigen::Vector2d mid(icubFoot().offset_x, 0.0);
  for (int k = 0; k < 200; ++k) {  // a large constant error: the offset runs into its bound
    fc.setInput(doubleSupport(320, 10 + p.min_normal_force, mid));
    fc.advance();
    EXPECT_LE(std::abs(fc.output().dz), p.force_difference_max);
  }
  EXPECT_DOUBLE_EQ(fc.output().dz, p.force_difference_max);
  // The right foot lifts (planned swing): no longer active, dz_k = dz_0 exp(-k dt / swing_leak_time).
  FootCopIn in = doubleSupport(330, 0, mid);
  in.R_stance = false;
  for (int k = 1; k <= 20; ++k) {
    fc.setInput(in);
    fc.advance();
    EXPECT_FALSE(fc.output().force_difference_active);
    EXPECT_NEAR(fc.output().dz, p.force_difference_max * std::exp(-k * 0.01 / p.swing_leak_time), 1e-15);
  }
  // Way 2: a foot planned in contact but below min_normal_force is unloaded too.
  fc.setInput(doubleSupport(330, 0.5 * p.min_normal_force, mid));
  fc.advance();
  EXPECT_FALSE(fc.output().force_difference_active);
}

TEST(FootForceDifference, OffChangesNeitherTheReferencesNorTheCopDistribution) {
  FootCopParams on = ffdParams(), off;
  on.enabled = off.enabled = true;  // the ankle admittance on in both
  off.force_difference = false;
  FootCop a, b;
  a.initialize(off, icubFoot(), 0.01);
  b.initialize(on, icubFoot(), 0.01);
  FootCopParams plain;  // the defaults: force_difference off
  EXPECT_FALSE(plain.force_difference);
  const Eigen::Vector2d r(icubFoot().offset_x + 0.01, 0.03);
  FootCopIn in = doubleSupport(250, 80, r);
  a.setInput(in);
  a.advance();
  b.setInput(in);
  b.advance();
  EXPECT_EQ(a.output().dz, 0.0);
  EXPECT_FALSE(a.output().force_difference_active);
  Eigen::Vector3d p = Eigen::Vector3d(0.1, 0.2, 0.3), v = Eigen::Vector3d(0.4, 0.5, 0.6);
  const Eigen::Vector3d p0 = p, v0 = v;
  a.applyHeight(0, p, v);
  EXPECT_EQ(p, p0);
  EXPECT_EQ(v, v0);
  // Off, the CoPs are distributed on the measured split (foot_cop.hpp): the same as distributeZmp with it.
  const SoleBox box[2] = {soleBox(icubFoot(), planner::Foot::Left, off.margin),
                          soleBox(icubFoot(), planner::Foot::Right, off.margin)};
  const model::Pose W_H[2] = {in.W_H_L, in.W_H_R};
  const bool act[2] = {true, true};
  const double f_meas[2] = {250, 80};
  Eigen::Vector2d c[2];
  distributeZmp(r, W_H, box, act, f_meas, c);
  EXPECT_EQ(a.output().foot[0].cop_des, c[0]);
  EXPECT_EQ(a.output().foot[1].cop_des, c[1]);
  // On, on the desired split: the force-weighted mean of the desired CoPs, with the desired forces, is r.
  const double fd[2] = {0.5 * (330 + b.output().df_des), 0.5 * (330 - b.output().df_des)};
  const Eigen::Vector2d zmp =
      (fd[0] * world(in.W_H_L, b.output().foot[0].cop_des) + fd[1] * world(in.W_H_R, b.output().foot[1].cop_des)) /
      330.0;
  EXPECT_LT((zmp - r).norm(), 1e-12);
}

// The gain margin check of initialize() (DEVELOPERS: a loop closed through the plant at the tick rate refuses a
// setting below margin 1). Way 1: the margin against the closed forms without leak (z^2 - z + L stable for L < 1,
// z^3 - z^2 + L for L < (sqrt 5 - 1) / 2) and the polynomial's roots at it; way 2: the block itself on the toy plant
// of that model decays at 0.98 x the largest stable gain and grows at 1.02 x; initialize accepts the first and
// refuses the second, naming foot_cop.force_difference_gain.
TEST(FootForceDifference, GainBeyondTheLoopsGainMarginIsRefusedAndTheMarginMatchesTheBlockOnTheModelPlant) {
  FootCopParams p = ffdParams();
  p.force_difference_leak_time = 1e6;  // a = 1 - 1e-8: the closed forms of the leak-free loop
  p.force_difference_max = 0.02;       // no clamp in the toy runs
  const double dt = 0.01, k = p.force_difference_plant_stiffness;
  for (int d : {2, 3}) {
    const double L_crit = d == 2 ? 1.0 : 0.5 * (std::sqrt(5.0) - 1.0);
    const double m = footCopLoopGainMargin(p.force_difference_gain, dt, k, d, p.force_difference_leak_time);
    EXPECT_NEAR(m, L_crit / (p.force_difference_gain * dt * k), 1e-4 * m) << d;
    EXPECT_NEAR(spectralRadius(d, 1.0 - dt / p.force_difference_leak_time, m * p.force_difference_gain * dt * k), 1.0,
                1e-5);
  }
  // The defaults (k_z 3.4e6 N/m, d = 3, leak 0.5 s, K_f 3e-6): margin 6.1 on the model.
  const FootCopParams def;
  EXPECT_NEAR(footCopLoopGainMargin(def.force_difference_gain, dt, def.force_difference_plant_stiffness,
                                    def.force_difference_plant_delay_ticks, def.force_difference_leak_time),
              6.1, 0.1);
  const int d = p.force_difference_plant_delay_ticks;
  const double K_max = footCopLoopGainMargin(p.force_difference_gain, dt, k, d, p.force_difference_leak_time) *
                       p.force_difference_gain;
  FootCopParams q = p;
  q.force_difference_gain = 0.98 * K_max;
  for (double f : {0.98, 1.02}) {
    const auto dz = runToyForceLoop(q, k * f / 0.98, d, 100.0, 3000);
    const double dz_inf = 100.0 / (k * f / 0.98);  // leak-free: the offset that cancels the error
    double early = 0, late = 0;
    for (int i = 20; i < 40; ++i) early = std::max(early, std::abs(dz[i] - dz_inf));
    for (int i = 2900; i < 2920; ++i) late = std::max(late, std::abs(dz[i] - dz_inf));
    if (f < 1) EXPECT_LT(late, 0.5 * early) << f;
    else EXPECT_GT(late, 2.0 * early) << f;
  }
  FootCop fc;
  EXPECT_NO_THROW(fc.initialize(q, icubFoot(), dt));
  q.force_difference_gain = 1.02 * K_max;
  try {
    fc.initialize(q, icubFoot(), dt);
    ADD_FAILURE() << "force_difference_gain " << q.force_difference_gain << " accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("foot_cop.force_difference_gain"), std::string::npos) << e.what();
  }
  q.force_difference = false;  // off, the block closes no such loop: any gain is accepted
  EXPECT_NO_THROW(fc.initialize(q, icubFoot(), dt));
}
