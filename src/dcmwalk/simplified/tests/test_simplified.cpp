// Tests of the simplified-model control layer: the DCM MPC backends against each other (ProxQP at tight
// tolerance as the reference), the controllers' validation, and closed-loop walks on a LIP plant.
#include <gtest/gtest.h>

#include "dcmwalk/common/test_support.hpp"

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "dcmwalk/simplified/dcm_instantaneous.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"
#include "dcmwalk/simplified/polygon.hpp"
#include "dcmwalk/simplified/step_adapter.hpp"
#include "dcmwalk/simplified/zmp_com.hpp"

#include "dcmwalk/common/test_alloc_counter.hpp"  // this binary counts its heap allocations
using dcmwalk::testing::g_allocs;
using dcmwalk::testing::g_count_allocs;

using namespace dcmwalk;
using namespace dcmwalk::simplified;
using Eigen::Vector2d;

namespace {

using dcmwalk::testing::configErrorOf;

HalfPlanes randomPolygon(std::mt19937& rng, const Vector2d& centre) {
  std::uniform_real_distribution<double> u(0, 1);
  const int n = 3 + static_cast<int>(u(rng) * 6) % 6;  // 3..8 vertices on an ellipse
  std::vector<double> ang(n);
  for (auto& a : ang) a = 2 * M_PI * u(rng);
  std::sort(ang.begin(), ang.end());
  const double ax = 0.03 + 0.1 * u(rng), ay = 0.02 + 0.1 * u(rng);
  std::vector<Vector2d> v;
  for (double a : ang) v.push_back(centre + Vector2d(ax * std::cos(a), ay * std::sin(a)));
  try {
    return HalfPlanes::fromVertices(v.data(), n, "test");
  } catch (const ConfigError&) {
    return HalfPlanes::box(centre - Vector2d(ax, ay), centre + Vector2d(ax, ay));
  }
}

DcmMpcParams mpcParams(const std::string& backend, int N) {
  DcmMpcParams p;
  p.backend = backend;
  p.horizon = N;
  p.eps = 1e-10;
  p.max_iter = 10000;
  return p;
}

}  // namespace

// ------------------------------------------------------------------------------------------------ polygon
TEST(Polygon, MinimizeOverPolygonMatchesBruteForceGrid) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3, 0.3), uh(0.1, 10.0);
  for (int t = 0; t < 50; ++t) {
    const HalfPlanes P = randomPolygon(rng, Vector2d(u(rng), u(rng)) * 0.3);
    const Vector2d h(uh(rng), uh(rng)), c(u(rng), u(rng));
    Vector2d r;
    ASSERT_TRUE(minimizeOverPolygon(h, c, P, r));
    EXPECT_TRUE(P.contains(r, 1e-9));
    const double best = h.dot((r - c).cwiseAbs2());
    // No point of a fine grid inside the polygon has a lower cost.
    for (double x = -0.5; x <= 0.5; x += 0.004)
      for (double y = -0.5; y <= 0.5; y += 0.004)
        if (P.contains({x, y}, 0.0)) EXPECT_GE(h.dot((Vector2d(x, y) - c).cwiseAbs2()), best - 1e-12);
  }
}

TEST(Polygon, NonConvexOrEmptyPolygonIsConfigErrorNamingIt) {
  std::vector<Vector2d> dart{{0, 0}, {1, 0}, {0.2, 0.2}, {0, 1}};
  EXPECT_NE(configErrorOf([&] { HalfPlanes::fromVertices(dart.data(), 4, "support.left"); }).find("support.left"),
            std::string::npos);
  std::vector<Vector2d> line{{0, 0}, {1, 0}, {2, 0}};
  EXPECT_NE(configErrorOf([&] { HalfPlanes::fromVertices(line.data(), 3, "support.x"); }).find("support.x"),
            std::string::npos);
  HalfPlanes empty = HalfPlanes::box({0, 0}, {1, 1});
  empty.b[0] = -1;  // x <= -1 and x >= 0
  EXPECT_NE(configErrorOf([&] { empty.validate("support.empty"); }).find("support.empty"), std::string::npos);
}

// ----------------------------------------------------------------------------------------------- validation
TEST(DcmControllers, BadGainsHorizonAndWeightsAreConfigErrorsNamingTheField) {
  DcmInstantaneous inst;
  DcmInstantaneousParams ip;
  ip.kp = {0.9, 2.0};
  EXPECT_NE(configErrorOf([&] { inst.initialize(ip, 4.3); }).find("dcm_controller.instantaneous.kp"), std::string::npos);
  ip = {};
  ip.ki = {-1.0, 0.0};
  EXPECT_NE(configErrorOf([&] { inst.initialize(ip, 4.3); }).find("dcm_controller.instantaneous.ki"), std::string::npos);

  DcmMpc mpc;
  DcmMpcParams mp;
  mp.horizon = 0;
  EXPECT_NE(configErrorOf([&] { mpc.initialize(mp); }).find("dcm_controller.mpc.horizon"), std::string::npos);
  mp = {};
  mp.T = 0;
  EXPECT_NE(configErrorOf([&] { mpc.initialize(mp); }).find("dcm_controller.mpc.T"), std::string::npos);
  mp = {};
  mp.r = {9e4, -1};
  EXPECT_NE(configErrorOf([&] { mpc.initialize(mp); }).find("dcm_controller.mpc.r"), std::string::npos);
  mp = {};
  mp.backend = "cplex";
  EXPECT_NE(configErrorOf([&] { mpc.initialize(mp); }).find("dcm_controller.mpc.backend"), std::string::npos);

  ZmpCom zc;
  ZmpComParams zp;
  zp.walking.k_zmp = {5.0, 1.0};  // above omega = 4.3
  EXPECT_NE(configErrorOf([&] { zc.initialize(zp, 4.3); }).find("zmp_com.walking.k_zmp"), std::string::npos);
  zp = {};
  zp.standing.k_com = {3.0, 6.0};  // below omega
  EXPECT_NE(configErrorOf([&] { zc.initialize(zp, 4.3); }).find("zmp_com.standing.k_com"), std::string::npos);
}

TEST(DcmControllers, ParamsReadFromYamlSection) {
  DcmControllerParams p;
  readParams(p, ConfigTree::fromString("type: instantaneous\nmpc: {horizon: 50, backend: proxqp_sparse}\n"),
             "dcm_controller");
  EXPECT_EQ(p.type, "instantaneous");
  EXPECT_EQ(p.mpc.horizon, 50);
  EXPECT_EQ(p.mpc.backend, "proxqp_sparse");
  const std::string e = configErrorOf([&] {
    DcmControllerParams q;
    readParams(q, ConfigTree::fromString("mpc: {horizon: 0}\n"), "dcm_controller");
  });
  EXPECT_NE(e.find("dcm_controller.mpc.horizon"), std::string::npos) << e;
}

// ---------------------------------------------------------------------------------------------- MPC backends
TEST(DcmMpc, AllBackendsAgreeWithProxqpOnRandomInstances) {
  const int N = 40;  // the structure does not depend on N; N = 200 is covered by the closed-loop tests
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<std::string> names{"ours", "proxqp_sparse", "qpoases"};
  DcmMpc ref;
  ref.initialize(mpcParams("proxqp_dense", N));
  std::vector<DcmMpc> others(names.size());
  for (size_t b = 0; b < names.size(); ++b) others[b].initialize(mpcParams(names[b], N));
  DcmMpcIn in = ref.makeInput();
  int active = 0, inactive = 0;
  for (int t = 0; t < 200; ++t) {
    in.omega = 3.0 + 2.0 * (u(rng) + 1);
    const Vector2d c0(0.2 * u(rng), 0.2 * u(rng));
    in.support[0] = randomPolygon(rng, c0);
    in.W_xi = c0 + Vector2d(0.15 * u(rng), 0.15 * u(rng));
    in.W_r_prev = c0 + Vector2d(0.05 * u(rng), 0.05 * u(rng));
    const Vector2d v(0.4 * u(rng), 0.2 * u(rng));
    for (int k = 0; k <= N; ++k) in.W_xi_ref.col(k) = c0 + v * (k * 0.01) + 0.02 * Vector2d(u(rng), u(rng));
    ref.setInput(in);
    ASSERT_NE(ref.advance(), DcmStatus::fallback) << t;
    (ref.output().status == DcmStatus::clamped ? active : inactive)++;
    for (size_t b = 0; b < names.size(); ++b) {
      others[b].setInput(in);
      ASSERT_NE(others[b].advance(), DcmStatus::fallback) << names[b] << " " << t;
      EXPECT_LT((others[b].output().W_r_zmp - ref.output().W_r_zmp).cwiseAbs().maxCoeff(), 1e-6) << names[b] << " " << t;
      EXPECT_LT((others[b].output().W_r_plan - ref.output().W_r_plan).cwiseAbs().maxCoeff(), 1e-5) << names[b] << " " << t;
      EXPECT_TRUE(in.support[0].contains(others[b].output().W_r_zmp, 1e-7)) << names[b] << " " << t;
    }
  }
  EXPECT_GT(active, 20);
  EXPECT_GT(inactive, 20);
}

TEST(DcmMpc, ConstrainedHorizonKeepsEveryPlannedZmpInItsPolygon) {
  const int N = 30;
  std::mt19937 rng(5);
  for (const char* be : {"ours", "proxqp_dense", "proxqp_sparse", "qpoases"}) {
    DcmMpcParams p = mpcParams(be, N);
    p.constrain_horizon = true;
    DcmMpc m;
    m.initialize(p);
    DcmMpcIn in = m.makeInput();
    in.omega = 4.3;
    in.W_xi = {0.0, 0.05};
    for (int k = 0; k < N; ++k) in.support[k] = HalfPlanes::box({-0.05 + 0.002 * k, -0.04}, {0.05 + 0.002 * k, 0.04});
    for (int k = 0; k <= N; ++k) in.W_xi_ref.col(k) = Vector2d(0.01 * k, 0.1);  // pulls the ZMP out
    m.setInput(in);
    ASSERT_EQ(m.advance(), DcmStatus::clamped) << be;
    for (int k = 0; k < N; ++k) EXPECT_TRUE(in.support[k].contains(m.output().W_r_plan.col(k), 1e-7)) << be << " " << k;
  }
}

TEST(DcmMpc, NanInputFallsBackToAFiniteZmpInsideThePolygon) {
  DcmMpc m;
  m.initialize(mpcParams("ours", 50));
  DcmMpcIn in = m.makeInput();
  in.omega = 4.3;
  in.support[0] = HalfPlanes::box({-0.05, -0.03}, {0.05, 0.03});
  m.setInput(in);
  EXPECT_EQ(m.advance(), DcmStatus::ok);
  in.W_xi = {std::nan(""), 0};
  m.setInput(in);
  EXPECT_EQ(m.advance(), DcmStatus::fallback);
  EXPECT_TRUE(m.output().W_r_zmp.allFinite());
  EXPECT_TRUE(in.support[0].contains(m.output().W_r_zmp));
}

TEST(DcmControllers, AdvanceDoesNotAllocate) {
  DcmMpc m;
  m.initialize(mpcParams("ours", 200));
  DcmMpcIn in = m.makeInput();
  in.omega = 4.3;
  in.support[0] = HalfPlanes::box({-0.05, -0.03}, {0.05, 0.03});
  in.W_xi_ref.setConstant(0.2);  // constraint active
  DcmInstantaneous inst;
  DcmInstantaneousParams ip;
  ip.clamp_to_polygon = true;
  inst.initialize(ip, 4.3);
  DcmInstantaneousIn ii;
  ii.support = in.support[0];
  ii.W_xi = {0.3, 0.3};
  ZmpCom zc;
  zc.initialize(ZmpComParams{}, 4.3);
  ZmpComIn zi;
  g_allocs = 0;
  g_count_allocs = true;
  for (int k = 0; k < 10; ++k) {
    m.setInput(in);
    m.advance();
    inst.setInput(ii);
    inst.advance();
    zi.walking = k % 2;
    zc.setInput(zi);
    zc.advance();
  }
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_EQ(m.output().status, DcmStatus::clamped);
  // Ours with the polygon on every step (active-set Riccati solver), constraints active on many steps.
  DcmMpcParams hp = mpcParams("ours", 200);
  hp.constrain_horizon = true;
  DcmMpc h;
  h.initialize(hp);
  DcmMpcIn hi = h.makeInput();
  hi.omega = 4.3;
  for (auto& s : hi.support) s = HalfPlanes::box({-0.05, -0.03}, {0.05, 0.03});
  for (int k = 0; k <= 200; ++k) hi.W_xi_ref.col(k) = Vector2d(0.001 * k, 0.04);
  g_allocs = 0;
  g_count_allocs = true;
  for (int k = 0; k < 5; ++k) {
    hi.W_xi.x() = 0.01 * k;
    h.setInput(hi);
    h.advance();
  }
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_EQ(h.output().status, DcmStatus::clamped);
}

TEST(DcmInstantaneous, ClampedOutputStaysInPolygonAndIntegralDoesNotWindUp) {
  DcmInstantaneous c;
  DcmInstantaneousParams p;
  p.clamp_to_polygon = true;
  p.ki = {1.0, 1.0};
  p.integral_limit = {1.0, 1.0};
  c.initialize(p, 4.3);
  DcmInstantaneousIn in;
  in.support = HalfPlanes::box({-0.05, -0.03}, {0.05, 0.03});
  in.W_xi = {0.2, 0.0};  // a large error saturating x
  for (int k = 0; k < 500; ++k) {
    c.setInput(in);
    EXPECT_EQ(c.advance(), DcmStatus::clamped);
    EXPECT_TRUE(in.support.contains(c.output().W_r_zmp));
  }
  EXPECT_NEAR(c.output().integral.x(), 0.0, 1e-12);  // never integrated while saturated outward
  // Unclamped: eq. (7) by hand.
  DcmInstantaneous d;
  p.clamp_to_polygon = false;
  d.initialize(p, 4.0);
  in.W_xi = {0.01, 0.02};
  in.W_xi_ref = {0.0, 0.01};
  in.W_xi_ref_dot = {0.4, 0.0};
  d.setInput(in);
  d.advance();
  EXPECT_NEAR(d.output().W_r_zmp.x(), 0.0 - 0.1 + 2 * 0.01, 1e-12);
  EXPECT_NEAR(d.output().W_r_zmp.y(), 0.01 + 2 * 0.01, 1e-12);
}

TEST(ZmpCom, LawAndMinimumJerkGainBlend) {
  ZmpCom z;
  ZmpComParams p;
  z.initialize(p, 4.3);
  z.reset(Vector2d::Zero(), true);
  ZmpComIn in;
  in.W_x = {0.01, 0};
  in.W_x_ref = {0.02, 0};
  in.W_r_ref = {0.03, 0};
  in.W_r = {0.01, 0};
  in.W_x_dot_ref = {0.1, 0};
  z.setInput(in);
  z.advance();
  EXPECT_NEAR(z.output().W_x_dot_des.x(), 0.1 - 1.0 * 0.02 + 5.0 * 0.01, 1e-12);
  in.walking = false;
  double prev = z.output().k_com.x();
  for (int k = 0; k < 20; ++k) {
    z.setInput(in);
    z.advance();
    EXPECT_GE(z.output().k_com.x(), prev - 1e-12);  // monotone from 5 to 6
    prev = z.output().k_com.x();
  }
  EXPECT_NEAR(z.output().k_com.x(), 6.0, 1e-12);
  EXPECT_NEAR(z.output().k_zmp.x(), 0.5, 1e-12);
}

/// One tick of the ZMP-CoM controller (eq. 13) on the LIP's measured CoM and ZMP, planned CoM references.
static bool zmpComStep(ZmpCom& zc, const Vector2d& x, const planner::PlanSample& s, const Vector2d& r_des,
                       const Vector2d& zmp, double dt) {
  ZmpComIn zi;
  zi.W_x = x;
  zi.W_x_ref = s.W_p_com.head<2>();
  zi.W_x_dot_ref = s.W_v_com.head<2>();
  zi.W_r_ref = r_des;
  zi.W_r = zmp;
  zi.dt = dt;
  zc.setInput(zi);
  return zc.advance();
}

/// The tests' plant: a LIP integrated in closed form over h [s] with the ZMP r following the desired one through
/// a first-order lag of time constant tau [s]: r' = (r_des - r) / tau, xi' = omega (xi - r), x' = -omega (x - xi)
/// (the ZMP is held constant over the substep).
static void lipSubstep(Vector2d& x, Vector2d& xi, Vector2d& zmp, const Vector2d& r_des, double om, double tau, double h) {
  zmp += (1 - std::exp(-h / tau)) * (r_des - zmp);
  const Vector2d xi0 = xi;
  xi = zmp + std::exp(om * h) * (xi0 - zmp);
  const Vector2d C = x - zmp - 0.5 * (xi0 - zmp);
  x = zmp + 0.5 * (xi0 - zmp) * std::exp(om * h) + C * std::exp(-om * h);
}

// ------------------------------------------------------------------------------------- closed loop on a LIP
namespace {

struct WalkResult {
  double rms = 0, max_after_kick = 0, min_margin = 1e9, com_vel_rms = 0;
  std::vector<Vector2d> xi;  // DCM after every tick
};

/// LIP plant in closed form (1 ms substeps), ZMP = first-order lag (tau) of the desired ZMP.
WalkResult walk(const std::string& type, double kick_y, double tau = 0.01) {
  using namespace dcmwalk::planner;
  FootPose l, r;
  l.W_p = {0, 0.08, 0};
  r.W_p = {0, -0.08, 0};
  const WalkingPlan plan = planWalk(PlannerParams(), FootGeometry(), l, r, WalkCommand::velocity(0.2, 0.0, 8.0));
  const double om = plan.omega(), dt = 0.01;
  DcmMpc mpc;
  DcmMpcParams mp;
  mpc.initialize(mp);
  DcmMpcIn mi = mpc.makeInput();
  DcmInstantaneous inst;
  DcmInstantaneousParams ip;
  ip.clamp_to_polygon = true;
  inst.initialize(ip, om);
  DcmInstantaneousIn ii;
  ZmpCom zc;
  zc.initialize(ZmpComParams{}, om);
  PlanSample s;
  plan.sample(0, s);
  Vector2d xi = s.W_xi, x = s.W_p_com.head<2>(), zmp = s.W_zmp, r_prev = s.W_zmp;
  zc.reset(x, true);
  SupportPolygon sp;
  WalkResult res;
  double sum = 0, sumv = 0;
  int n = 0;
  const double t_kick = 0.5 * plan.duration();
  for (double t = 0; t < plan.duration() + 1.0; t += dt) {
    plan.sample(t, s);
    if (kick_y != 0 && std::abs(t - t_kick) < 0.5 * dt) xi.y() += kick_y;
    plan.supportAt(t, sp);
    const HalfPlanes P = sp.halfPlanes();
    Vector2d r_des;
    if (type == "mpc") {
      mi.omega = om;
      mi.W_xi = xi;
      mi.W_r_prev = r_prev;
      for (int k = 0; k <= mp.horizon; ++k) {
        Vector2d xr, xrd;
        plan.dcmAt(t + k * mp.T, xr, xrd);
        mi.W_xi_ref.col(k) = xr;
      }
      mi.support[0] = P;
      mpc.setInput(mi);
      EXPECT_NE(mpc.advance(), DcmStatus::fallback);
      r_des = mpc.output().W_r_zmp;
    } else {
      ii.W_xi = xi;
      ii.W_xi_ref = s.W_xi;
      ii.W_xi_ref_dot = s.W_xi_dot;
      ii.support = P;
      ii.dt = dt;
      inst.setInput(ii);
      inst.advance();
      r_des = inst.output().W_r_zmp;
    }
    EXPECT_TRUE(P.contains(r_des, 1e-9)) << type << " t=" << t;
    r_prev = r_des;
    // ZMP-CoM controller on the measured state.
    EXPECT_TRUE(zmpComStep(zc, x, s, r_des, zmp, dt));
    const Vector2d x_dot = -om * (x - xi);
    sumv += (zc.output().W_x_dot_des - x_dot).squaredNorm();
    // Plant.
    const double h = 0.001;
    for (int j = 0; j < 10; ++j) {
      lipSubstep(x, xi, zmp, r_des, om, tau, h);
      res.min_margin = std::min(res.min_margin, sp.margin(zmp));
    }
    Vector2d xr, xrd;
    plan.dcmAt(t + dt, xr, xrd);
    const double e = (xi - xr).norm();
    res.xi.push_back(xi);
    if (kick_y == 0) sum += e * e, ++n;
    if (kick_y != 0 && t > t_kick + 1.0 && t < t_kick + 2.0) res.max_after_kick = std::max(res.max_after_kick, e);
  }
  res.rms = n ? std::sqrt(sum / n) : 0;
  res.com_vel_rms = std::sqrt(sumv / std::max(n, 1));
  return res;
}

}  // namespace

TEST(ClosedLoopLip, MpcTracksTenStepWalkWithZmpInsidePolygon) {
  const WalkResult r = walk("mpc", 0.0);
  EXPECT_LT(r.rms, 0.005);
  EXPECT_GT(r.min_margin, -1e-6);
  std::cout << "mpc: DCM error RMS " << r.rms << " m, min ZMP margin " << r.min_margin << " m\n";
}

TEST(ClosedLoopLip, InstantaneousTracksTenStepWalkWithZmpInsidePolygon) {
  const WalkResult r = walk("instantaneous", 0.0);
  EXPECT_LT(r.rms, 0.005);
  EXPECT_GT(r.min_margin, -1e-6);
  std::cout << "instantaneous: DCM error RMS " << r.rms << " m, min ZMP margin " << r.min_margin << " m\n";
}

TEST(ClosedLoopLip, SidewaysDcmKickRecoveredWithinOneSecond) {
  for (const char* type : {"mpc", "instantaneous"}) {
    // The deviation caused by the kick: kicked run against the same run without the kick.
    const WalkResult r = walk(type, 0.03), r0 = walk(type, 0.0);
    const size_t k_kick = static_cast<size_t>(std::lround(0.5 * (r0.xi.size() - 100)));  // t_kick / dt
    double dev = 0;
    for (size_t k = k_kick + 100; k < std::min(r.xi.size(), r0.xi.size()); ++k)
      dev = std::max(dev, (r.xi[k] - r0.xi[k]).norm());
    EXPECT_LT(dev, 0.005) << type;
    EXPECT_GT(r.min_margin, -1e-6) << type;
    std::cout << type << ": max DCM deviation from the unkicked walk, from 1 s after the kick on: " << dev << " m\n";
  }
}

// --------------------------------------------------------------- closed loop on a LIP, infeasible reference
namespace {

struct InfeasibleResult {
  double mpc_violation = -1e9;      ///< max over ticks of the polygon violation of the MPC's r_0 [m]
  double inst_violation = -1e9;     ///< same for the unclamped instantaneous law at the same states [m]
  double realized_margin = 1e9;     ///< min over substeps of the LIP ZMP's margin in the polygon [m]
  double inst_run_violation = -1e9; ///< max violation of the desired ZMP in the run driven by that law [m]
  double final_dcm_error = 0;       ///< |xi - xi_ref| at the end of the run [m]
  int ticks_out = 0;                ///< ticks of the MPC run at which the instantaneous law left the polygon
};

/// A planned 0.2 m/s walk on the LIP of walk() (closed form, ZMP = first-order lag tau of the desired ZMP),
/// with a lateral offset `dy` added to the DCM reference over plan times [t0, t1). `type` drives the loop:
/// "mpc" (default DcmMpcParams: constraint on r_0 only) or "instantaneous" (eq. 7, no clamp).
InfeasibleResult walkWithOffset(const std::string& type, double dy, double t0, double t1, double tau = 0.01) {
  using namespace dcmwalk::planner;
  FootPose l, r;
  l.W_p = {0, 0.08, 0};
  r.W_p = {0, -0.08, 0};
  const WalkingPlan plan = planWalk(PlannerParams(), FootGeometry(), l, r, WalkCommand::velocity(0.2, 0.0, 8.0));
  const double om = plan.omega(), dt = 0.01;
  auto offset = [&](double t) { return Vector2d(0.0, t >= t0 && t < t1 ? dy : 0.0); };
  DcmMpc mpc;
  const DcmMpcParams mp;  // defaults
  mpc.initialize(mp);
  DcmMpcIn mi = mpc.makeInput();
  DcmInstantaneous inst;
  DcmInstantaneousParams ip;  // clamp_to_polygon = false by default: the plain law
  inst.initialize(ip, om);
  ZmpCom zc;
  zc.initialize(ZmpComParams{}, om);
  PlanSample s;
  plan.sample(0, s);
  Vector2d xi = s.W_xi, x = s.W_p_com.head<2>(), zmp = s.W_zmp, r_prev = s.W_zmp;
  zc.reset(x, true);
  InfeasibleResult res;
  SupportPolygon sp;
  for (double t = 0; t < plan.duration() + 1.0; t += dt) {
    plan.sample(t, s);
    plan.supportAt(t, sp);
    EXPECT_EQ(sp.n, s.support.n);
    const HalfPlanes P = HalfPlanes::fromVertices(sp.W_v.data(), sp.n, "support");
    DcmInstantaneousIn ii;
    ii.W_xi = xi;
    ii.W_xi_ref = s.W_xi + offset(t);
    ii.W_xi_ref_dot = s.W_xi_dot;  // the offset is piecewise constant
    ii.support = P;
    ii.dt = dt;
    Vector2d r_des;
    if (type == "mpc") {
      mi.omega = om;
      mi.W_xi = xi;
      mi.W_r_prev = r_prev;
      for (int k = 0; k <= mp.horizon; ++k) {
        Vector2d xr, xrd;
        plan.dcmAt(t + k * mp.T, xr, xrd);
        mi.W_xi_ref.col(k) = xr + offset(t + k * mp.T);
      }
      mi.support[0] = P;
      mpc.setInput(mi);
      EXPECT_NE(mpc.advance(), DcmStatus::fallback) << "t=" << t;
      r_des = mpc.output().W_r_zmp;
      res.mpc_violation = std::max(res.mpc_violation, P.violation(r_des));
      EXPECT_TRUE(P.contains(r_des, 1e-6)) << "t=" << t << " r_0=" << r_des.transpose();
      // Control: the instantaneous law (eq. 7, stateless evaluation) at the very same state and reference.
      const Vector2d r_inst = inst.law(ii, false);
      res.inst_violation = std::max(res.inst_violation, P.violation(r_inst));
      if (!P.contains(r_inst, 1e-6)) ++res.ticks_out;
    } else {
      inst.setInput(ii);
      inst.advance();
      r_des = inst.output().W_r_zmp;
      res.inst_run_violation = std::max(res.inst_run_violation, P.violation(r_des));
    }
    r_prev = r_des;
    EXPECT_TRUE(zmpComStep(zc, x, s, r_des, zmp, dt));
    const double h = 0.001;
    for (int j = 0; j < 10; ++j) {
      lipSubstep(x, xi, zmp, r_des, om, tau, h);
      res.realized_margin = std::min(res.realized_margin, sp.margin(zmp));
      if (type == "mpc") EXPECT_TRUE(P.contains(zmp, 1e-6)) << "t=" << t + (j + 1) * h << " zmp=" << zmp.transpose();
    }
    Vector2d xr, xrd;
    plan.dcmAt(t + dt, xr, xrd);
    res.final_dcm_error = (xi - xr).norm();
  }
  return res;
}

}  // namespace

TEST(ClosedLoopLip, MpcKeepsZmpInsidePolygonWhenReferenceWouldPushItOut) {
  // A 20 cm lateral offset on the DCM reference over [3.0, 3.05) s of the walk: no ZMP in the support polygon
  // can make the DCM follow it. The instantaneous law then asks for a ZMP outside the polygon (control case, at
  // the MPC run's states and in its own run); the MPC's r_0 stays inside at every tick, so does the LIP's ZMP,
  // and the walk recovers. Measured with this setup: r_0 stays inside (<= 1e-12 m) for every window
  // tried (0.02-1 s, 15-25 cm, both sides), but from 0.1 s on the MPC (constraint on r_0 only, 2 s preview of
  // the offset) carries the DCM out of the polygon and the LIP falls; and when the saturated r_0 is on the swing
  // foot's side at a lift-off, the lagged LIP ZMP is outside the new single-support polygon for a few ms.
  const double dy = 0.20, t0 = 3.0, t1 = 3.05;
  const InfeasibleResult m = walkWithOffset("mpc", dy, t0, t1);
  const InfeasibleResult i = walkWithOffset("instantaneous", dy, t0, t1);
  EXPECT_GT(m.inst_violation, 0.05);
  EXPECT_GT(m.ticks_out, 0);
  EXPECT_GT(i.inst_run_violation, 0.05);
  EXPECT_LE(m.mpc_violation, 1e-6);
  EXPECT_GT(m.realized_margin, -1e-6);
  EXPECT_LT(m.final_dcm_error, 1e-3);  // recovered: the DCM stayed capturable
  std::cout << "offset " << dy << " m over [" << t0 << ", " << t1 << ") s: instantaneous law out of the polygon by up to "
            << m.inst_violation << " m (" << m.ticks_out << " ticks) at the MPC run's states, " << i.inst_run_violation
            << " m in its own run; MPC r_0 max violation " << m.mpc_violation << " m, LIP ZMP min margin "
            << m.realized_margin << " m; final DCM error mpc " << m.final_dcm_error << " m, instantaneous "
            << i.final_dcm_error << " m\n";
}

TEST(StepAdapter, SolveNeverAllocates) {
  StepAdapter a;
  a.initialize(StepAdjustmentParams{}, 4.3);
  StepAdapterIn in;
  in.stance_foot = HalfPlanes::box({-0.05, -0.1}, {0.1, -0.04});
  in.W_p_stance = {0.0, -0.08};
  in.W_u_nom = {0.13, 0.08};
  in.W_xi_td_nom = {0.07, -0.03};
  in.T_nom = 0.3;
  g_allocs = 0;
  g_count_allocs = true;
  for (int k = 0; k < 10; ++k) {
    in.W_xi = {0.02 * k, 0.01 * k};  // from capturable to far outside the foot
    a.solve(in);
  }
  g_count_allocs = false;
  EXPECT_EQ(g_allocs.load(), 0);
  EXPECT_FALSE(a.output().capturable);
}
