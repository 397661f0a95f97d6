// Foot CoP control (foot_cop.hpp): the distribution of the desired ZMP over the feet, the admittance law's
// signs and bounds, and its discrete loop on a toy ankle plant checked against the characteristic polynomial.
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
