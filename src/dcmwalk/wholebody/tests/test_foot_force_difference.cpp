// Foot force-difference control (foot_cop.hpp, force_difference): the desired split of the normal forces, the law's
// sign and bounds, the return to zero out of double support, and its discrete loop on a toy plant checked against the
// characteristic polynomial.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/wholebody/foot_cop.hpp"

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

/// Largest root modulus of z^d - a z^(d-1) + L = 0.
double spectralRadius(int d, double a, double L) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
  std::vector<double> c(d, 0.0);  // c_j: coefficient of z^j
  c[d - 1] = -a;
  c[0] += L;
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0;
  for (int j = 0; j < d; ++j) C(j, d - 1) = -c[j];
  const Eigen::EigenSolver<Eigen::MatrixXd> es(C);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

/// Toy plant: the measured force difference is df0 - k dz_{k-d} (the offset pressing one foot in d ticks later),
/// the total 330 N, the desired ZMP midway (desired difference 0). Runs the block n ticks; returns dz per tick.
std::vector<double> runToyLoop(const FootCopParams& p, double k, int d, double df0, int n) {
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
    const auto dz = runToyLoop(q, k * f / 0.98, d, 100.0, 3000);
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
