// The two discrete ZMP-CoM laws (zmp_com.hpp) closed around simple plants: the continuous-time equivalence of the
// acceleration law with eq. (13) through the LIP, the stability boundaries the header derives, and the rejection
// of a ZMP disturbance by the observer.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dcmwalk/simplified/zmp_com.hpp"

namespace dcmwalk::simplified {
namespace {

using Eigen::Vector2d;
constexpr double kOmega = 4.3;

/// A stiff position-servoed robot reduced to its CoM: the CoM follows the integrated command exactly, one tick
/// behind (x_{k+1} = x_des_{k+1}); the contact ZMP of tick k answers the CoM acceleration realized over it with
/// beta times the LIP's response, plus a disturbance d: r = x - beta (v_k - v_{k-1}) / (omega^2 dt) + d.
struct StiffServoPlant {
  double beta = 1.0;
  Vector2d d = Vector2d::Zero();
  Vector2d x = Vector2d::Zero(), v = Vector2d::Zero(), r = Vector2d::Zero();
  void step(const ZmpComOut& o, double dt) {
    r = x - beta * (o.W_x_dot_des - v) / (kOmega * kOmega * dt) + d;
    v = o.W_x_dot_des;
    x = o.W_x_des;
  }
  /// The block's input on this plant while standing at the origin (tick k; no ZMP measured before the first).
  ZmpComIn standingInput(int k, double dt) const {
    ZmpComIn in;
    in.W_x = x;
    in.W_x_dot = v;
    in.W_r = r;
    in.r_valid = k > 0;
    in.walking = false;
    in.dt = dt;
    return in;
  }
};

/// Runs `ticks` ticks of a standing hold (all references at the origin, desired ZMP at the origin) from a CoM
/// offset of 1 cm and returns the largest |measured ZMP| over the last second.
double standingZmpSwing(const std::string& law, double beta, double g, double zmp_filter_hz, int ticks = 600,
                        double dt = 0.01, Vector2d d = Vector2d::Zero()) {
  ZmpComParams p;
  p.law = law;
  p.disturbance_gain = g;
  p.command_delay_ticks = 0;  // the plant has no delay beyond the tick
  p.zmp_cutoff_hz = zmp_filter_hz > 0 ? zmp_filter_hz : 1e4;  // 1e4 Hz: no filter at 100 Hz
  ZmpCom zc;
  zc.initialize(p, kOmega);
  StiffServoPlant plant;
  plant.beta = beta;
  plant.d = d;
  plant.x = {0.01, 0.0};
  zc.reset(plant.x, false);
  double swing = 0;
  for (int k = 0; k < ticks; ++k) {
    zc.setInput(plant.standingInput(k, dt));
    if (!zc.advance()) return INFINITY;
    plant.step(zc.output(), dt);
    if (!plant.r.allFinite() || plant.r.norm() > 1e3) return INFINITY;
    if (k >= ticks - int(1.0 / dt)) swing = std::max(swing, plant.r.norm());
  }
  return swing;
}

TEST(ZmpComLaw, VelocityLawThroughAStiffServoIsUnstableForUsefulGainsAndStableBelowTheJuryBound) {
  // a = K_zmp / (omega^2 dt): the standing K_zmp = 0.5 gives a = 2.7 > 1/2; unfiltered it diverges.
  EXPECT_GT(standingZmpSwing("velocity", 1.0, 0.0, 0.0), 1.0);
  // With the 10 Hz filter of the estimator it does not settle either (a limit cycle or divergence).
  EXPECT_GT(standingZmpSwing("velocity", 1.0, 0.0, 10.0), 0.01);
}

TEST(ZmpComLaw, AccelerationLawIsStableExactlyInsideTheObserverBound) {
  // g = 0.5, fc = 10 Hz: the observer alone is stable for beta in (1 - 1/g, 1 + (2/alpha - 1)/g) = (-1, 7.51)
  // at dt = 0.01 s and (-1, 32.8) at dt = 2 ms; the velocity loop narrows the first to (-1.6, 6.4) and the second
  // to (-1.9, 31) (scanned in steps of 0.25). Inside, the measured ZMP settles to the origin (< 0.1 mm) from a
  // 1 cm CoM offset.
  for (double beta : {-1.25, 0.3, 1.0, 2.0, 6.0})
    for (double dt : {0.01, 0.002}) EXPECT_LT(standingZmpSwing("acceleration", beta, 0.5, 0.0, int(6 / dt), dt), 1e-4)
        << "beta " << beta << " dt " << dt;
  // Just outside the bound on either side the loop diverges; with g = 0 the observer and its bound are gone.
  EXPECT_GT(standingZmpSwing("acceleration", 6.75, 0.5, 0.0), 1.0);
  EXPECT_GT(standingZmpSwing("acceleration", -2.0, 0.5, 0.0), 1.0);
  EXPECT_LT(standingZmpSwing("acceleration", 8.0, 0.0, 0.0), 1e-4);
}

TEST(ZmpComLaw, AccelerationLawIsEquation13ThroughTheLipInContinuousTime) {
  // Eq. (13) with the LIP's ZMP r = x - x_ddot / omega^2 is the ODE (K_zmp / omega^2) x_ddot + x_dot =
  // x_dot_ref - K_zmp (r_ref - x) + K_com (x_ref - x); integrated with RK4 at 0.1 ms it must match the acceleration
  // law run at 1 ms on an ideal plant (x, x_dot follow the command), for a moving reference.
  ZmpComParams p;
  p.law = "acceleration";
  p.disturbance_gain = 0.0;
  ZmpCom zc;
  zc.initialize(p, kOmega);
  const double kz = p.walking.k_zmp.x(), kc = p.walking.k_com.x(), w2 = kOmega * kOmega;
  auto ref = [](double t, double& x, double& xd, double& r) {
    x = 0.05 * std::sin(2.0 * t);
    xd = 0.1 * std::cos(2.0 * t);
    r = x + 4.0 * x / (kOmega * kOmega);  // the LIP's ZMP of the reference
  };
  // The ODE state (x, x_dot), from rest at 2 cm.
  auto f = [&](double t, const Eigen::Vector2d& y) {
    double xr, xdr, rr;
    ref(t, xr, xdr, rr);
    const double xdd = (xdr - kz * (rr - y[0]) + kc * (xr - y[0]) - y[1]) * w2 / kz;
    return Eigen::Vector2d(y[1], xdd);
  };
  Eigen::Vector2d y(0.02, 0.0);
  const double h = 1e-4, T = 3.0;
  for (double t = 0; t < T - 1e-12; t += h) {
    const Eigen::Vector2d k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                          k4 = f(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  const double dt = 1e-3;
  zc.reset(Vector2d(0.02, 0.0), true);
  Vector2d x(0.02, 0.0), v = Vector2d::Zero();
  for (int k = 0; k < int(std::lround(T / dt)); ++k) {
    const double t = k * dt;
    double xr, xdr, rr;
    ref(t, xr, xdr, rr);
    ZmpComIn in;
    in.W_x = x;
    in.W_x_dot = v;
    in.W_x_ref = {xr, 0};
    in.W_x_dot_ref = {xdr, 0};
    in.W_r_ref = {rr, 0};
    in.dt = dt;
    zc.setInput(in);
    ASSERT_TRUE(zc.advance());
    x = zc.output().W_x_des;
    v = zc.output().W_x_dot_des;
  }
  EXPECT_NEAR(x.x(), y[0], 2e-4);
  EXPECT_NEAR(v.x(), y[1], 2e-3);
  EXPECT_NEAR(x.y(), 0.0, 1e-12);
}

TEST(ZmpComLaw, TheObserverRejectsAConstantZmpDisturbanceInProportionToItsGain) {
  // A 2 cm ZMP offset the LIP does not explain (e.g. a multi-body moment or a sensor bias). At steady state
  // (v = 0, d_hat = d) the law gives x (1 - K_com/K_zmp) = -g d, so the measured ZMP r = x + d misses its own
  // target r_target = K_com x / K_zmp by exactly d (1 - g): g = 1 realizes the target, g = 0 ignores d.
  const Vector2d d(0.02, 0.0);
  auto residual = [&](double g) {
    ZmpComParams p;
    p.law = "acceleration";
    p.disturbance_gain = g;
    ZmpCom zc;
    zc.initialize(p, kOmega);
    StiffServoPlant plant;
    plant.d = d;
    zc.reset(plant.x, false);
    for (int k = 0; k < 1000; ++k) {
      zc.setInput(plant.standingInput(k, 0.01));
      zc.advance();
      plant.step(zc.output(), 0.01);
    }
    return plant.r.x() - zc.output().W_r_target.x();
  };
  for (double g : {0.0, 0.5, 1.0}) EXPECT_NEAR(residual(g), d.x() * (1 - g), 1e-6) << "g " << g;
}

/// The velocity law on the stiff-servo model of the header, simulated tick by tick through the ZmpCom block
/// itself (measured ZMP low-passed at fc, n ticks of actuation delay); returns the growth factor per tick of
/// |v| between ticks 160-210 and 210-260, which tends to the loop's spectral radius (or to < 1 when it decays).
double simulatedGrowthPerTick(double k_zmp, double fc, int n, double dt = 0.01) {
  ZmpComParams p;
  p.walking.k_zmp = {k_zmp, k_zmp};
  p.walking.k_com = {kOmega * 1.01, kOmega * 1.01};
  p.blend_time = 0.0;
  p.zmp_cutoff_hz = fc > 0 ? fc : 1e4;
  ZmpCom zc;
  zc.initialize(p, kOmega);
  zc.reset(Vector2d::Zero(), true);
  std::vector<double> v(300, 0.0);
  double norm_a = 0, norm_b = 0;
  for (int k = 3 + n; k < 260; ++k) {
    const double r = -(v[k - 1 - n] - v[k - 2 - n]) / (kOmega * kOmega * dt) + (k == 3 + n ? 1e-3 : 0.0);
    ZmpComIn in;
    in.W_r = {r, 0};  // the block low-passes it at fc
    in.dt = dt;
    zc.setInput(in);
    zc.advance();
    v[k] = zc.output().W_x_dot_des.x();
    // the K_com term sees x = 0 = x_ref: only the ZMP term acts, as in the model
    if (k >= 160 && k < 210) norm_a = std::max(norm_a, std::abs(v[k]));
    if (k >= 210) norm_b = std::max(norm_b, std::abs(v[k]));
  }
  return norm_a > 0 ? std::pow(norm_b / norm_a, 1.0 / 50.0) : 0.0;
}

TEST(ZmpComLaw, LoopSpectralRadiusMatchesTheSimulatedGrowthOfTheVelocityLaw) {
  // Two ways to the stability of eq. 13 through a stiff servo: the roots of the characteristic polynomial and
  // the block itself run on the same linear plant.
  for (double k : {0.5, 1.0})
    for (double fc : {1.5, 3.0, 10.0})
      for (int n : {0, 1}) {
        const double rho = zmpLoopSpectralRadius(k, kOmega, 0.01, fc, n);
        const double growth = simulatedGrowthPerTick(k, fc, n);
        if (rho > 1.0) EXPECT_NEAR(growth, rho, 0.02) << "k " << k << " fc " << fc << " n " << n << " rho " << rho;
        else EXPECT_LT(growth, 1.0 + 1e-9) << "k " << k << " fc " << fc << " n " << n;
      }
  // The numbers the header quotes (K_zmp = 1, one tick of delay).
  EXPECT_NEAR(zmpLoopGainMargin(1.0, kOmega, 0.01, 10.0), 0.31, 0.01);
  EXPECT_NEAR(zmpLoopGainMargin(1.0, kOmega, 0.01, 1.5), 1.97, 0.02);
  EXPECT_NEAR(zmpLoopGainMargin(0.6, kOmega, 0.01, 2.5), 1.97, 0.02);
  EXPECT_NEAR(zmpLoopGainMargin(1.0, kOmega, 0.01, 0.0, 0), 0.5 * 0.01 * kOmega * kOmega, 1e-4);  // Jury: a < 1/2
}

TEST(ZmpComLaw, AnUnstableVelocityLoopIsRefusedNamingTheCutoffAndTheStableLimit) {
  ZmpComParams p;  // walking K_zmp = 1
  EXPECT_NO_THROW(checkZmpLoopMargin(p, kOmega, 0.01, 1.5, "zmp_com.zmp_cutoff_hz"));
  try {
    checkZmpLoopMargin(p, kOmega, 0.01, 10.0, "zmp_com.zmp_cutoff_hz");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("zmp_com.zmp_cutoff_hz"), std::string::npos) << w;
    EXPECT_NE(w.find("zmp_com.walking.k_zmp"), std::string::npos) << w;
    EXPECT_NE(w.find("below 2.9"), std::string::npos) << w;  // the largest stable cutoff, 2.97 Hz
  }
  p.law = "acceleration";
  EXPECT_NO_THROW(checkZmpLoopMargin(p, kOmega, 0.01, 10.0, "zmp_com.zmp_cutoff_hz"));
}

TEST(ZmpComLaw, TheAutomaticCutoffGivesTheRequestedMarginForTheLargerGainOfBothSets) {
  ZmpComParams p;  // walking K_zmp 1, standing 0.5, margin 1.2
  ZmpCom zc;
  zc.initialize(p, kOmega, 0.01, true);
  EXPECT_NEAR(zmpLoopGainMargin(1.0, kOmega, 0.01, zc.cutoffHz()), 1.2, 1e-3);
  EXPECT_NEAR(zc.cutoffHz(), 2.47, 0.01);
  p.loop_gain_margin = 2.0;
  zc.initialize(p, kOmega, 0.01, true);
  EXPECT_NEAR(zc.cutoffHz(), 1.48, 0.01);
  p.loop_gain_margin = 1.2;
  zc.initialize(p, kOmega, 0.01, false);  // a velocity servo: the measured 10 Hz
  EXPECT_EQ(zc.cutoffHz(), 10.0);
  p.zmp_cutoff_hz = 4.0;  // given: kept
  zc.initialize(p, kOmega, 0.01, true);
  EXPECT_EQ(zc.cutoffHz(), 4.0);
}

/// Walking-gain velocity law against a CoM pinned at the origin (the contact CoP saturated on a foot edge: the
/// robot cannot move its CoM the way the command asks), the CoM reference 2 cm away and the measured ZMP on the
/// desired one: returns the largest |W_x_des - x| over `ticks` ticks, and the ticks the bound acted on.
double pinnedCommandOffset(double bound, int ticks, int* bounded = nullptr) {
  ZmpComParams p;
  p.command_offset_max = bound;
  ZmpCom zc;
  zc.initialize(p, kOmega, 0.01, true);
  zc.reset(Vector2d::Zero(), true);
  double worst = 0;
  int n = 0;
  for (int k = 0; k < ticks; ++k) {
    ZmpComIn in;
    in.W_x_ref = {0.0, -0.02};
    in.W_r_ref = in.W_r = {0.0, 0.11};
    zc.setInput(in);
    EXPECT_TRUE(zc.advance());
    worst = std::max(worst, zc.output().W_x_des.cwiseAbs().maxCoeff());
    n += zc.output().offset_bounded;
  }
  if (bounded) *bounded = n;
  return worst;
}

TEST(ZmpComLaw, CommandOffsetBoundStopsTheWindupOfTheCoMCommandAgainstAPinnedCoM) {
  // Unbounded, the integral of K_com (x_ref - x) runs on linearly: 5 1/s x 2 cm x 0.5 s = 5 cm after 50 ticks.
  EXPECT_NEAR(pinnedCommandOffset(0.0, 50), 5.0 * 0.02 * 0.5, 1e-9);
  EXPECT_NEAR(pinnedCommandOffset(0.0, 100), 5.0 * 0.02 * 1.0, 1e-9);
  // Bounded at 1 cm it reaches the bound after 0.1 s (10 ticks of 1 mm; the 10th lands on it to rounding) and
  // stays on it.
  int bounded = 0;
  EXPECT_NEAR(pinnedCommandOffset(0.01, 100, &bounded), 0.01, 1e-12);
  EXPECT_GE(bounded, 90);
  EXPECT_LE(bounded, 91);
}

TEST(ZmpComLaw, CommandOffsetBoundAboveTheOffsetsOfAWalkChangesNothing) {
  // The standing hold of the stiff-servo plant (filtered, stable) from a 1 cm CoM offset: the command stays within
  // 1 cm of the CoM, so a 2 cm bound never acts and every output is the unbounded law's to the bit.
  for (int variant = 0; variant < 2; ++variant) {
    ZmpComParams p[2];
    p[0].command_offset_max = 0.0;  // the law unbounded
    p[1].command_offset_max = 0.02;
    ZmpCom zc[2];
    StiffServoPlant plant[2];
    for (int i = 0; i < 2; ++i) {
      p[i].zmp_cutoff_hz = 1.5;
      zc[i].initialize(p[i], kOmega);
      plant[i].x = {0.01, variant ? -0.005 : 0.0};
      zc[i].reset(plant[i].x, false);
    }
    for (int k = 0; k < 300; ++k) {
      for (int i = 0; i < 2; ++i) {
        zc[i].setInput(plant[i].standingInput(k, 0.01));
        ASSERT_TRUE(zc[i].advance());
        plant[i].step(zc[i].output(), 0.01);
      }
      ASSERT_FALSE(zc[1].output().offset_bounded) << k;
      ASSERT_EQ(zc[0].output().W_x_des, zc[1].output().W_x_des) << k;
      ASSERT_EQ(zc[0].output().W_x_dot_des, zc[1].output().W_x_dot_des) << k;
    }
  }
}

TEST(ZmpComLaw, UnknownLawIsAConfigErrorNamingTheField) {
  ZmpComParams p;
  p.law = "torque";
  ZmpCom zc;
  try {
    zc.initialize(p, kOmega);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("law"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dcmwalk::simplified
