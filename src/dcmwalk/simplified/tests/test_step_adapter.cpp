// Tests of the step adapter (step_adapter.hpp): its exact active-set solution against ProxQP on the same QP
// written with the DCM offset b as a variable and an equality constraint (eq. 1), the capture test (no adjustment
// inside the foot's capture region), the DCM offset restored at touchdown on an integrated ideal LIP, and the
// reach bounds (no leg crossing). The no-allocation test is in test_simplified.cpp (the binary's counter).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/qp/qp_solver.hpp"
#include "dcmwalk/simplified/step_adapter.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;
using Eigen::Vector2d;

namespace {

constexpr double kOmega = 4.3;  // about sqrt(9.81 / 0.53)

/// The stance foot rectangle (length 0.16, width 0.072, centred 2.65 cm ahead of the sole) at p, yaw.
planner::HalfPlanes footAt(const Vector2d& p, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  const Vector2d loc[4] = {{0.1065, -0.036}, {0.1065, 0.036}, {-0.0535, 0.036}, {-0.0535, -0.036}};
  Vector2d v[4];
  for (int i = 0; i < 4; ++i) v[i] = p + R * loc[i];
  return planner::HalfPlanes::fromVertices(v, 4, "test");
}

/// A nominal single support of a walk at about 0.2 m/s: right stance at p, the left foot lands 0.13 m ahead and
/// 0.16 m to the left after T_nom, the DCM moves from behind the foot centre to the planned offset.
StepAdapterIn nominalStep(const Vector2d& p, double yaw, double T_nom) {
  StepAdapterIn in;
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  in.W_p_stance = p;
  in.stance_yaw = yaw;
  in.swing_left = true;
  in.stance_foot = footAt(p, yaw);
  in.W_u_nom = p + R * Vector2d(0.13, 0.16);
  const Vector2d r = p + R * Vector2d(0.0265, 0.0);
  in.W_xi_td_nom = p + R * Vector2d(0.07, 0.05);
  in.W_xi = r + (in.W_xi_td_nom - r) * std::exp(-kOmega * T_nom);  // on the plan (eq. 1 backwards)
  in.T_nom = T_nom;
  in.T_min = 0.15;
  in.T_max = T_nom + 0.1;
  return in;
}

/// The same QP for ProxQP: x = (u (2, in W), tau, b (2, in W)); b = r + (xi - r) tau - u as 2 equality rows,
/// the reach box in the stance frame and the tau bounds as inequality rows.
Eigen::VectorXd proxqpSolution(const StepAdjustmentParams& p, const StepAdapterIn& in, const StepAdapterOut& o) {
  auto qp = qp::makeQpSolver("proxqp", qp::QpSettings{1e-12, 0.0, 10000, false});
  qp->setup({5, 2, 3});
  auto& P = qp->problem();
  const double tau_nom = std::exp(kOmega * in.T_nom);
  const Vector2d b_nom = in.W_xi_td_nom - in.W_u_nom;
  P.H.setZero();
  P.g.setZero();
  P.H.topLeftCorner<2, 2>() = 2.0 * p.weight_position * Eigen::Matrix2d::Identity();
  P.g.head<2>() = -2.0 * p.weight_position * in.W_u_nom;
  P.H(2, 2) = 2.0 * p.weight_time;
  P.g[2] = -2.0 * p.weight_time * tau_nom;
  P.H.bottomRightCorner<2, 2>() = 2.0 * p.weight_offset * Eigen::Matrix2d::Identity();
  P.g.tail<2>() = -2.0 * p.weight_offset * b_nom;
  // u + b - (xi - r) tau = r
  P.A.setZero();
  P.A.leftCols<2>() = Eigen::Matrix2d::Identity();
  P.A.col(2) = -(in.W_xi - o.W_r);
  P.A.rightCols<2>() = Eigen::Matrix2d::Identity();
  P.b = o.W_r;
  const double c = std::cos(in.stance_yaw), s = std::sin(in.stance_yaw);
  P.C.setZero();
  P.C(0, 0) = c;  // x in S
  P.C(0, 1) = s;
  P.C(1, 0) = -s;  // y in S
  P.C(1, 1) = c;
  P.C(2, 2) = 1.0;
  const double xs = c * in.W_p_stance.x() + s * in.W_p_stance.y(), ys = -s * in.W_p_stance.x() + c * in.W_p_stance.y();
  P.l << xs - p.backward_max, ys + (in.swing_left ? p.width_min : -p.width_max), std::exp(kOmega * in.T_min);
  P.u << xs + p.forward_max, ys + (in.swing_left ? p.width_max : -p.width_min), std::exp(kOmega * in.T_max);
  EXPECT_EQ(qp->solve(), qp::QpStatus::solved);
  return qp->solution();
}

}  // namespace

TEST(StepAdapter, AgreesWithProxQpOnRandomPushesTo1e6) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  StepAdjustmentParams p;
  StepAdapter a;
  a.initialize(p, kOmega);
  int adjusted = 0, bound_active = 0;
  for (int k = 0; k < 300; ++k) {
    StepAdapterIn in = nominalStep(Vector2d(u(rng), u(rng)), M_PI * u(rng), 0.25 + 0.15 * (u(rng) + 1));
    in.swing_left = k % 2 == 0;
    if (!in.swing_left) {  // mirror: left stance, the right foot lands to the right
      const double c = std::cos(in.stance_yaw), s = std::sin(in.stance_yaw);
      const Vector2d left(-s, c);
      in.W_u_nom -= 2.0 * 0.16 * left;
      in.W_xi_td_nom -= 2.0 * 0.05 * left;
      in.W_xi -= 2.0 * left.dot(in.W_xi - in.W_p_stance) * left;
    }
    in.W_xi += 0.08 * Vector2d(u(rng), u(rng));  // a push
    const StepAdapterOut& o = a.solve(in);
    if (o.capturable) continue;
    ++adjusted;
    const Eigen::VectorXd x = proxqpSolution(p, in, o);
    EXPECT_NEAR((o.W_u - x.head<2>()).norm(), 0.0, 1e-6) << "case " << k;
    EXPECT_NEAR(o.tau, x[2], 1e-6) << "case " << k;
    EXPECT_NEAR((o.W_b - x.tail<2>()).norm(), 0.0, 1e-6) << "case " << k;
    const double c = std::cos(in.stance_yaw), s = std::sin(in.stance_yaw);
    const Vector2d d = o.W_u - in.W_p_stance, uS(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    if (std::abs(std::abs(uS.y()) - p.width_min) < 1e-9 || std::abs(uS.x() - p.forward_max) < 1e-9 ||
        std::abs(o.T - in.T_min) < 1e-9)
      ++bound_active;
  }
  EXPECT_GT(adjusted, 100);     // most pushes of 8 cm need a step
  EXPECT_GT(bound_active, 10);  // and the bounds are exercised
}

TEST(StepAdapter, NoAdjustmentWhenTheRequiredZmpIsInsideTheFoot) {
  StepAdjustmentParams p;
  StepAdapter a;
  a.initialize(p, kOmega);
  const StepAdapterIn nominal = nominalStep(Vector2d(0.3, -0.08), 0.2, 0.35);
  // On the plan the required ZMP (eq. 2) is the plan's own ZMP, the foot centre.
  const StepAdapterOut o0 = a.solve(nominal);
  EXPECT_TRUE(o0.capturable);
  EXPECT_NEAR((o0.W_r_req - (nominal.W_p_stance + Vector2d(std::cos(0.2), std::sin(0.2)) * 0.0265)).norm(), 0.0, 1e-12);
  // A small DCM error (5 mm): still capturable, the nominal step exactly.
  StepAdapterIn in = nominal;
  in.W_xi += Vector2d(0.003, -0.004);
  const StepAdapterOut& o = a.solve(in);
  EXPECT_TRUE(o.capturable);
  EXPECT_EQ(o.W_u, in.W_u_nom);
  EXPECT_EQ(o.T, in.T_nom);
  // Independently: holding r_req, the LIP lands on the planned DCM at the planned time (eq. 1 forward).
  const Vector2d xi_td = o.W_r_req + (in.W_xi - o.W_r_req) * std::exp(kOmega * in.T_nom);
  EXPECT_NEAR((xi_td - in.W_xi_td_nom).norm(), 0.0, 1e-12);
  // A large one (4 cm sideways): not capturable, the step moves.
  in.W_xi = nominal.W_xi + Vector2d(-0.04 * std::sin(0.2), 0.04 * std::cos(0.2));
  const StepAdapterOut& o2 = a.solve(in);
  EXPECT_FALSE(o2.capturable);
  EXPECT_GT((o2.W_u - in.W_u_nom).norm(), 0.02);
}

TEST(StepAdapter, RestoresTheDcmOffsetAtTouchdownOfTheIdealLip) {
  StepAdjustmentParams p;
  p.weight_offset = 1e6;  // the offset dominates: restored up to w_u / w_b
  StepAdapter a;
  a.initialize(p, kOmega);
  StepAdapterIn in = nominalStep(Vector2d(0.0, 0.0), 0.0, 0.35);
  in.W_xi += Vector2d(0.07, 0.04);  // pushed forward and outward (towards the swing side): room to step
  const StepAdapterOut& o = a.solve(in);
  ASSERT_FALSE(o.capturable);
  // The ideal LIP, integrated (RK4, 0.1 ms) with the ZMP held at o.W_r, until the adapted touchdown.
  Vector2d xi = in.W_xi;
  const double h = 1e-4;
  const int n = static_cast<int>(std::round(o.T / h));
  const double hh = o.T / n;
  auto f = [&](const Vector2d& x) { return Vector2d(kOmega * (x - o.W_r)); };
  for (int k = 0; k < n; ++k) {
    const Vector2d k1 = f(xi), k2 = f(xi + 0.5 * hh * k1), k3 = f(xi + 0.5 * hh * k2), k4 = f(xi + hh * k3);
    xi += hh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR((xi - o.W_u - o.W_b).norm(), 0.0, 1e-9);  // eq. (1) is the LIP's solution
  EXPECT_NEAR((xi - o.W_u - (in.W_xi_td_nom - in.W_u_nom)).norm(), 0.0, 1e-5);  // offset restored
  EXPECT_GT((o.W_u - in.W_u_nom).norm(), 0.02);
}

TEST(StepAdapter, APushTowardsTheStanceSideNeverCrossesTheLegsAndShortensTheStep) {
  StepAdjustmentParams p;
  StepAdapter a;
  a.initialize(p, kOmega);
  StepAdapterIn in = nominalStep(Vector2d(0.0, 0.0), 0.0, 0.35);
  in.W_xi += Vector2d(0.0, -0.06);  // right stance, pushed to the right: the left foot cannot follow
  const StepAdapterOut& o = a.solve(in);
  ASSERT_FALSE(o.capturable);
  EXPECT_NEAR(o.W_u.y() - in.W_p_stance.y(), p.width_min, 1e-12);
  EXPECT_LT(o.T, in.T_nom);  // the sooner the foot lands, the less the DCM runs away
  EXPECT_GE(o.T, in.T_min - 1e-12);
}

TEST(StepAdapter, AWidthRangeThatIsEmptyIsAConfigErrorNamingBothFields) {
  StepAdjustmentParams p;
  p.width_min = 0.3;
  p.width_max = 0.2;
  StepAdapter a;
  try {
    a.initialize(p, kOmega);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("step_adjustment.width_min, step_adjustment.width_max"), std::string::npos);
  }
}

namespace {
/// x, y of the retargeted swing (WalkingPlan::evalRetargeted): the cubic from (p0, v0) at 0 to (u, 0) at D, then u.
Vector2d swingAcceleration(const Vector2d& p0, const Vector2d& v0, const Vector2d& u, double D, double s) {
  if (s >= D) return Vector2d::Zero();
  const Vector2d a2 = (3.0 * (u - p0) - 2.0 * v0 * D) / (D * D), a3 = (2.0 * (p0 - u) + v0 * D) / (D * D * D);
  return 2.0 * a2 + 6.0 * a3 * s;
}
}  // namespace

// Eq. (3)'s closed form against the integral itself (Simpson, 20000 intervals), for swings braking and
// accelerating, long and short; and its limit as D -> 0 (the series branch) meets the closed form.
TEST(StepAdapter, SwingLegShiftIsTheIntegralOfTheRetargetedSwingsAcceleration) {
  const double k = 0.0045;
  const Vector2d p0(0.05, 0.10), cases_u[3] = {{0.15, 0.18}, {0.05, 0.10}, {-0.02, 0.14}};
  const Vector2d cases_v[3] = {{0.5, 0.6}, {0.0, 0.0}, {-0.3, 0.2}};
  for (double D : {0.02, 0.12, 0.3}) {
    for (int c = 0; c < 3; ++c) {
      const int n = 20000;
      const double h = D / n;
      Vector2d I = Vector2d::Zero();
      for (int i = 0; i <= n; ++i) {
        const double s = i * h, wgt = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
        I += wgt * std::exp(-kOmega * s) * swingAcceleration(p0, cases_v[c], cases_u[c], D, std::min(s, D - 1e-15));
      }
      I *= h / 3.0 * kOmega * k;
      const Vector2d S = swingLegShift(kOmega, k, D, p0, cases_v[c], cases_u[c]);
      EXPECT_NEAR((S - I).norm(), 0.0, 1e-9) << "D " << D << " case " << c;
    }
  }
  // The series branch (omega D < 1e-3) and the closed form just above it agree to the series' order.
  const Vector2d a = swingLegShift(kOmega, k, 0.999e-3 / kOmega, p0, cases_v[0], cases_u[0]);
  const Vector2d b = swingLegShift(kOmega, k, 1.001e-3 / kOmega, p0, cases_v[0], cases_u[0]);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-6);
  EXPECT_EQ(swingLegShift(kOmega, 0.0, 0.1, p0, cases_v[0], cases_u[0]), Vector2d::Zero());
}

// With the swing leg's term (swing_leg_gain > 0), the adapter's step is the one of the model it states: the DCM
// integrated (RK4) under xi_dot = omega (xi - r) + omega k P a_sw, with the ZMP held at r and a_sw the retargeted
// swing's acceleration to the step returned (P: across the edge r is held on), reaches u + b at the touchdown. A
// foot flying outward that has to brake slows the DCM: the step is narrower than the LIP's (k = 0), and k = 0 is
// the LIP's adapter exactly.
TEST(StepAdapter, WithTheSwingLegTermTheDcmAtTouchdownIsTheOneItPlannedFor) {
  StepAdjustmentParams p;
  StepAdapter lip, leg;
  lip.initialize(p, kOmega);
  p.swing_leg_gain = 0.0045;
  leg.initialize(p, kOmega);
  StepAdapterIn in = nominalStep(Vector2d(0.0, -0.08), 0.0, 0.2);
  in.W_xi += Vector2d(0.0, 0.06);  // pushed towards the swing side (left)
  in.W_p_swing = Vector2d(0.05, 0.12);  // the left foot in flight, moving outward (an earlier adjustment)
  in.W_v_swing = Vector2d(0.3, 0.5);
  in.swing_elapsed = 0.2;
  in.horizontal_ratio = 0.8;
  const StepAdapterOut o0 = lip.solve(in);
  const StepAdapterOut& o = leg.solve(in);
  ASSERT_FALSE(o.capturable);
  EXPECT_LT(o.W_S.y(), -0.005);            // braking the outward foot: the DCM runs out less
  EXPECT_NEAR(o.W_S.x(), 0.0, 1e-12);      // only across the edge the ZMP is held on (the inner edge, y)
  EXPECT_LT(o.W_u.y(), o0.W_u.y() - 0.005);  // a narrower step than the LIP's
  const double D = std::min(o.T, std::max(0.8 * (0.2 + o.T) - 0.2, 0.8 * o.T));
  Vector2d xi = in.W_xi;
  const int n = 4000;
  const double hh = o.T / n;
  auto f = [&](double s, const Vector2d& x) {
    Vector2d a = swingAcceleration(in.W_p_swing, in.W_v_swing, o.W_u, D, s);
    a.x() = 0.0;  // P: the y edge only
    return Vector2d(kOmega * (x - o.W_r) + kOmega * p.swing_leg_gain * a);
  };
  for (int i = 0; i < n; ++i) {
    const double s = i * hh;
    const Vector2d k1 = f(s, xi), k2 = f(s + 0.5 * hh, xi + 0.5 * hh * k1), k3 = f(s + 0.5 * hh, xi + 0.5 * hh * k2),
                   k4 = f(s + hh, xi + hh * k3);
    xi += hh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR((xi - o.W_u - o.W_b).norm(), 0.0, 2e-5);  // the cubic's kink at D limits RK4 to about this
  // k = 0 is the LIP's adapter to the bit.
  p.swing_leg_gain = 0.0;
  StepAdapter zero;
  zero.initialize(p, kOmega);
  const StepAdapterOut& oz = zero.solve(in);
  EXPECT_EQ(oz.W_u, o0.W_u);
  EXPECT_EQ(oz.T, o0.T);
  EXPECT_EQ(oz.W_S, Vector2d::Zero());
}

// With the default weights a push towards the swing side is caught by landing sooner before landing wider (the
// LIP bound's optimum, capture_bound.hpp: the earliest touchdown): the adapter moves the touchdown well ahead of the
// plan and takes a narrower step than with the touchdown time held (weight_time huge), and both restore the
// plan's DCM offset. Cross-checked two ways: the active-set solution against a grid search over the touchdown
// time (for a fixed tau the cost is separable in u: the unconstrained optimum clipped into the reach box is exact),
// and the DCM at touchdown (u + b, eq. 1) against the ideal LIP integrated (RK4) with the ZMP held at r.
TEST(StepAdapter, APushTowardsTheSwingSideLandsSoonerBeforeLandingWider) {
  StepAdjustmentParams p;
  StepAdapter a;
  a.initialize(p, kOmega);
  StepAdjustmentParams held = p;
  held.weight_time = 1e3;
  StepAdapter h;
  h.initialize(held, kOmega);
  StepAdapterIn in = nominalStep(Vector2d(0.0, -0.08), 0.0, 0.32);  // right stance, 0.1 s into the swing
  in.T_min = 0.2;                                                    // swing_min 0.3 s after the lift-off
  in.T_max = 0.42;
  in.W_xi += Vector2d(0.0, 0.05);  // pushed 5 cm to the left, towards the swing foot
  const StepAdapterOut o = a.solve(in);
  const StepAdapterOut& oh = h.solve(in);
  ASSERT_FALSE(o.capturable);
  ASSERT_FALSE(oh.capturable);
  EXPECT_NEAR(oh.T, in.T_nom, 1e-3);       // time held: the step alone catches it
  EXPECT_LT(o.T, in.T_nom - 0.05);         // default: at least 50 ms sooner
  EXPECT_LT(o.W_u.y(), oh.W_u.y() - 0.02);  // and at least 2 cm narrower
  const Vector2d b_nom = in.W_xi_td_nom - in.W_u_nom;
  EXPECT_LT((o.W_b - b_nom).norm(), 0.02);
  EXPECT_LT((oh.W_b - b_nom).norm(), 0.02);
  // Grid search over T (0.1 ms) of the same cost, u optimal for each tau (in S = W here: yaw 0, origin the stance
  // sole): the grid's best is no better than the active set's and sits at the same T.
  const Vector2d r = o.W_r - in.W_p_stance, xi = in.W_xi - in.W_p_stance, un = in.W_u_nom - in.W_p_stance;
  const Vector2d c = r - b_nom, av = xi - r;
  const double wu = p.weight_position, wb = p.weight_offset, wt = p.weight_time;
  const double tau_nom = std::exp(kOmega * in.T_nom);
  double best = 1e300, T_best = 0.0;
  for (double T = in.T_min; T <= in.T_max + 1e-12; T += 1e-4) {
    const double tau = std::exp(kOmega * T);
    Vector2d u = (wu * un + wb * (c + av * tau)) / (wu + wb);
    u.x() = std::clamp(u.x(), -p.backward_max, p.forward_max);
    u.y() = std::clamp(u.y(), p.width_min, p.width_max);
    const double J = wu * (u - un).squaredNorm() + wt * (tau - tau_nom) * (tau - tau_nom) +
                     wb * (c + av * tau - u).squaredNorm();
    if (J < best) best = J, T_best = T;
  }
  EXPECT_GE(best, o.cost - 1e-12);
  EXPECT_LT(best, o.cost + 1e-6);
  EXPECT_NEAR(T_best, o.T, 5e-4);
  // The ideal LIP with the ZMP held at r until the adapted touchdown reaches u + b (eq. 1).
  for (const StepAdapterOut* s : {&o, &oh}) {
    Vector2d x = in.W_xi;
    const int n = 4000;
    const double hh = s->T / n;
    auto f = [&](const Vector2d& y) { return Vector2d(kOmega * (y - s->W_r)); };
    for (int i = 0; i < n; ++i) {
      const Vector2d k1 = f(x), k2 = f(x + 0.5 * hh * k1), k3 = f(x + 0.5 * hh * k2), k4 = f(x + hh * k3);
      x += hh / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    EXPECT_NEAR((x - s->W_u - s->W_b).norm(), 0.0, 1e-9);
  }
}

// no_delay_at_width_min (session 12): a retarget that ends at the no-crossing bound with a later touchdown is solved
// again with the touchdown no later than planned. Checked two ways on random pushes towards the stance side: that
// solution against ProxQP on the same QP with T_max = T_nom, and every other retarget unchanged bit for bit.
TEST(StepAdapter, ARetargetAtTheNoCrossingBoundLandsNoLaterThanPlannedWithNoDelayAtWidthMin) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  StepAdjustmentParams p_off, p_on;
  p_on.no_delay_at_width_min = true;
  StepAdapter a_off, a_on;
  a_off.initialize(p_off, kOmega);
  a_on.initialize(p_on, kOmega);
  int at_bound_late = 0, other = 0;
  for (int k = 0; k < 400; ++k) {
    StepAdapterIn in = nominalStep(Vector2d(u(rng), u(rng)), M_PI * u(rng), 0.3 + 0.1 * (u(rng) + 1));
    const double c = std::cos(in.stance_yaw), s = std::sin(in.stance_yaw);
    const Vector2d fwd(c, s), left(-s, c);
    // Right stance, the DCM pushed towards the stance side (to the right, up to its outer edge at -0.036 m) and
    // forward or back: the left step is held at width_min and the lateral offset is out of its reach.
    in.W_xi = in.W_p_stance + fwd * (0.03 + 0.04 * u(rng)) + left * (-0.034 + 0.03 * u(rng));
    const StepAdapterOut o_off = a_off.solve(in);
    const StepAdapterOut o_on = a_on.solve(in);
    if (o_off.capturable) continue;
    const Vector2d d = o_off.W_u - in.W_p_stance;
    const bool at_bound = std::abs(left.dot(d) - p_off.width_min) < 1e-9;
    if (at_bound && o_off.T > in.T_nom + 1e-9) {
      ++at_bound_late;
      EXPECT_LE(o_on.T, in.T_nom + 1e-12) << "case " << k;
      StepAdapterIn in_nd = in;
      in_nd.T_max = in.T_nom;
      const Eigen::VectorXd x = proxqpSolution(p_off, in_nd, o_on);
      EXPECT_NEAR((o_on.W_u - x.head<2>()).norm(), 0.0, 1e-6) << "case " << k;
      EXPECT_NEAR(o_on.tau, x[2], 1e-6) << "case " << k;
      EXPECT_NEAR((o_on.W_b - x.tail<2>()).norm(), 0.0, 1e-6) << "case " << k;
      EXPECT_LE(o_on.W_u.dot(fwd) - in.W_p_stance.dot(fwd), o_off.W_u.dot(fwd) - in.W_p_stance.dot(fwd) + 1e-12)
          << "case " << k << ": no later touchdown, no longer step";
    } else {
      ++other;
      EXPECT_EQ(o_on.W_u, o_off.W_u) << "case " << k;
      EXPECT_EQ(o_on.T, o_off.T) << "case " << k;
      EXPECT_EQ(o_on.W_b, o_off.W_b) << "case " << k;
    }
  }
  EXPECT_GT(at_bound_late, 20);  // the case the switch is for is exercised
  EXPECT_GT(other, 20);          // and so is the rest
}
