// Tests of the LIP capture bound (capture_bound.hpp), each against a second, independent computation: a forward
// simulation of the pushed LIP (eq. 1 integrated in 1 ms steps, exact for a piecewise-constant CoP and force) over
// a grid of constant CoPs and step positions, and a closed form of the one-dimensional case; and the bound's
// symmetries.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/simplified/capture_bound.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;
using Eigen::Vector2d;

namespace {

constexpr double kOmega = 4.3, kMass = 33.0, kTp = 0.2;

/// The corners of the default foot rectangle (0.16 x 0.072, centred 2.65 cm ahead of the sole) at a sole, yaw 0.
std::vector<Vector2d> corners(const Vector2d& sole) {
  return {sole + Vector2d(-0.0535, -0.036), sole + Vector2d(0.1065, -0.036), sole + Vector2d(0.1065, 0.036),
          sole + Vector2d(-0.0535, 0.036)};
}

planner::SupportPolygon hullOf(const std::vector<Vector2d>& pts) {
  std::array<Vector2d, 8> a;
  for (size_t i = 0; i < pts.size(); ++i) a[i] = pts[i];
  return planner::SupportPolygon::convexHull(a, static_cast<int>(pts.size()));
}

bool inside(const std::vector<Vector2d>& pts, const Vector2d& x, double tol = 1e-9) {
  return hullOf(pts).margin(x) >= -tol;
}

const Vector2d kLeftSole(0.0, 0.08), kRightSole(0.0, -0.08);

/// Standing on both feet, the DCM over the middle of the rectangles; recovery steps as the standing defaults.
CaptureProblem standing(const Vector2d& dir, planner::Foot first = planner::Foot::Left) {
  CaptureProblem p;
  p.omega = kOmega;
  p.mass = kMass;
  p.push_duration = kTp;
  p.W_dir = dir;
  p.W_xi = Vector2d(0.0265, 0.0);
  std::vector<Vector2d> pts = corners(kLeftSole), r = corners(kRightSole);
  pts.insert(pts.end(), r.begin(), r.end());
  p.support = hullOf(pts);
  p.swing1 = first;
  p.stance1.W_p << (first == planner::Foot::Left ? kRightSole : kLeftSole), 0.0;
  p.t_liftoff = 0.1;
  p.td1_min = 0.4;
  p.td1_max = 0.6;
  p.ds = 0.1;
  p.swing2_min = 0.3;
  p.swing2_max = 0.5;
  return p;
}

/// Single support on the right foot, the left one in the air (lifted 20 ms ago), the DCM inside the stance foot.
CaptureProblem singleSupport(const Vector2d& dir) {
  CaptureProblem p = standing(dir);
  p.W_xi = Vector2d(0.05, -0.06);
  p.support = hullOf(corners(kRightSole));
  p.t_liftoff = 0.0;
  p.td1_min = 0.28;
  p.td1_max = 0.50;
  p.ds = 0.18;
  p.swing2_min = 0.30;
  p.swing2_max = 0.52;
  return p;
}

/// The DCM at time T of the pushed LIP (impulse J along d over [0, kTp]) with the CoP held at r, from xi0.
Vector2d simulate(Vector2d xi, const Vector2d& r, double J, const Vector2d& d, double T) {
  const double dt = 1e-3;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 0; k < n; ++k) {
    const double t = (k + 0.5) * dt;
    const Vector2d f = t < kTp ? Vector2d(J / kTp * d) : Vector2d::Zero();
    const Vector2d rp = r - f / (kMass * kOmega * kOmega);  // xi_dot = omega (xi - rp)
    xi = rp + (xi - rp) * std::exp(kOmega * dt);
  }
  return xi;
}

/// 0 steps, brute force: a constant CoP on a grid of the support polygon for the push, then over the polygon. The
/// DCM can be held (CoP = DCM) once the push is over iff it is inside the polygon then, and a CoP constant over
/// the push reaches every weighted mean of CoPs a varying one could.
bool capturedWithoutStep(const CaptureProblem& p, double J) {
  std::vector<Vector2d> poly(p.support.W_v.begin(), p.support.W_v.begin() + p.support.n);
  Vector2d lo = poly[0], hi = poly[0];
  for (const auto& v : poly) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const int N = 60;
  for (int i = 0; i <= N; ++i)
    for (int j = 0; j <= N; ++j) {
      const Vector2d r = lo + (hi - lo).cwiseProduct(Vector2d(double(i) / N, double(j) / N));
      if (!inside(poly, r)) continue;
      if (inside(poly, simulate(p.W_xi, r, J, p.W_dir.normalized(), kTp), 1e-6)) return true;
    }
  return false;
}

/// 1 step in single support, brute force: the touchdown time on a 10 ms grid, a constant CoP on a grid of the
/// stance foot until it, the new sole on a grid of the step box; captured iff the DCM at the touchdown (after the
/// push) is in the hull of the two feet.
bool capturedWithOneStep(const CaptureProblem& p, double J) {
  const std::vector<Vector2d> stance = corners(p.stance1.W_p.head<2>());
  const Vector2d d = p.W_dir.normalized();
  for (double td = p.td1_min; td <= p.td1_max + 1e-9; td += 0.01)
    for (int i = 0; i <= 8; ++i)
      for (int j = 0; j <= 8; ++j) {
        const Vector2d r = stance[0] + (stance[2] - stance[0]).cwiseProduct(Vector2d(i / 8.0, j / 8.0));
        const Vector2d xi = simulate(p.W_xi, r, J, d, td);
        for (int a = 0; a <= 20; ++a)
          for (int b = 0; b <= 20; ++b) {
            const Vector2d u = p.stance1.W_p.head<2>() +
                               Vector2d(-p.backward_max + (p.forward_max + p.backward_max) * a / 20.0,
                                        p.width_min + (p.width_max - p.width_min) * b / 20.0);
            std::vector<Vector2d> both = stance, nf = corners(u);
            both.insert(both.end(), nf.begin(), nf.end());
            if (inside(both, xi, 1e-6)) return true;
          }
      }
  return false;
}

}  // namespace

TEST(CaptureBound, AnkleOnlyBoundSeparatesTheCapturedFromTheFallenInTheSimulatedLip) {
  for (const double deg : {0.0, 90.0, 180.0, -90.0, 30.0, 135.0}) {
    const Vector2d d(std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180));
    for (const CaptureProblem& p : {standing(d), singleSupport(d)}) {
      const CaptureResult r = captureBound(p, 0);
      ASSERT_GT(r.J_max, 0.5) << deg;
      EXPECT_TRUE(r.unpushed);
      EXPECT_EQ(r.binding, "ankle (support polygon edge)");
      EXPECT_TRUE(capturedWithoutStep(p, 0.98 * r.J_max)) << deg << " deg, J0 " << r.J_max;
      EXPECT_FALSE(capturedWithoutStep(p, 1.02 * r.J_max)) << deg << " deg, J0 " << r.J_max;
    }
  }
}

TEST(CaptureBound, OneStepBoundSeparatesTheCapturedFromTheFallenInTheSimulatedLip) {
  for (const double deg : {0.0, 90.0, 45.0}) {  // forward, towards the swing foot, between
    const Vector2d d(std::cos(deg * M_PI / 180), std::sin(deg * M_PI / 180));
    const CaptureProblem p = singleSupport(d);
    const CaptureResult r = captureBound(p, 1);
    ASSERT_GT(r.J_max, captureBound(p, 0).J_max) << deg;
    EXPECT_TRUE(capturedWithOneStep(p, 0.97 * r.J_max)) << deg << " deg, J1 " << r.J_max;
    EXPECT_FALSE(capturedWithOneStep(p, 1.03 * r.J_max)) << deg << " deg, J1 " << r.J_max;
  }
}

TEST(CaptureBound, ForwardBoundsMatchTheOneDimensionalClosedForm) {
  // A forward push from standing: along x the capture condition (eq. 2) is xi_x + kappa J <= the weighted sum of
  // the supports' front edges, largest with the earliest touchdowns and all the double-support weight on the front
  // foot. Front edges: both feet 0.1065, the first new foot 0.1065 + forward_max, the second 0.1065 + 2 forward_max.
  const CaptureProblem p = standing(Vector2d::UnitX());
  const double w = kOmega, kappa = pushDisplacementPerImpulse(kOmega, kMass, kTp);
  EXPECT_NEAR(kappa, (1 - std::exp(-w * kTp)) / (kMass * w * w * kTp), 1e-15);
  auto E = [w](double t) { return std::exp(-w * t); };
  const double front = 0.1065, x0 = 0.0265, F = p.forward_max;
  const double J0 = (front - x0) / kappa;
  const double td1 = p.td1_min, td2 = td1 + p.ds + p.swing2_min;
  const double J1 = ((1 - E(td1)) * front + E(td1) * (front + F) - x0) / kappa;
  const double J2 = ((1 - E(td1)) * front + (E(td1) - E(td2)) * (front + F) + E(td2) * (front + 2 * F) - x0) / kappa;
  const CaptureResult r0 = captureBound(p, 0), r1 = captureBound(p, 1), r2 = captureBound(p, 2);
  EXPECT_NEAR(r0.J_max, J0, 1e-6);
  EXPECT_NEAR(r1.J_max, J1, 1e-6);
  EXPECT_NEAR(r2.J_max, J2, 1e-6);
  EXPECT_NEAR(r1.td1, td1, 1e-9);
  EXPECT_NEAR(r1.lambda1, 0.0, 1e-9);  // the CoP on the new foot after the touchdown
  EXPECT_EQ(r1.binding, "forward_max + swing time (earliest touchdown)");
  EXPECT_NE(r2.binding.find("forward_max"), std::string::npos);
}

TEST(CaptureBound, APushAboveTheComScalesEveryBoundByTheComHeightOverThePushHeight) {
  // A push at h_p = 1.48 z_c (iCub's chest). Two ways: (a) every bound of the problem with push_lever = h_p / z_c is
  // the lever-1 bound over the lever; (b) the ankle bound against a forward integration of the moment balance about
  // the front edge of the feet (the CoP there, a point mass at constant height z_c, no angular momentum about it):
  //   m z_c x_ddot = m g (x - front) + h_p f(t),
  // survived when the CoM comes back (x_dot < 0 while x < front), fallen when it passes the edge.
  const double lever = 1.48, g = 9.81, zc = g / (kOmega * kOmega), hp = lever * zc;
  CaptureProblem p = standing(Vector2d::UnitX());
  CaptureProblem q = p;
  q.push_lever = lever;
  for (int n = 0; n <= 2; ++n) EXPECT_NEAR(captureBound(q, n).J_max, captureBound(p, n).J_max / lever, 1e-6) << n;
  const double front = 0.1065;
  auto survives = [&](double J) {
    double x = 0.0265, v = 0.0;
    const double dt = 1e-4;
    for (double t = 0; t < 5.0; t += dt) {
      const double f = t < kTp ? J / kTp : 0.0;
      const double a = (kMass * g * (x - front) + hp * f) / (kMass * zc);
      v += a * dt;
      x += v * dt;
      if (x > front) return false;
      if (t > kTp && v < 0) return true;
    }
    return false;
  };
  const double J0 = captureBound(q, 0).J_max;
  EXPECT_TRUE(survives(0.995 * J0)) << J0;
  EXPECT_FALSE(survives(1.005 * J0)) << J0;
  EXPECT_FALSE(survives(captureBound(p, 0).J_max * 0.9)) << "the CoM-height bound overstates a push at h_p";
  q.push_lever = 0.0;
  EXPECT_THROW(captureBound(q, 0), ConfigError);
}

TEST(CaptureBound, MirroredProblemsHaveEqualBounds) {
  // Standing: left and right pushes, the stepping foot on the push side.
  for (int n = 0; n <= 2; ++n) {
    const CaptureResult l = captureBound(standing(Vector2d::UnitY(), planner::Foot::Left), n);
    const CaptureResult r = captureBound(standing(-Vector2d::UnitY(), planner::Foot::Right), n);
    EXPECT_NEAR(l.J_max, r.J_max, 1e-9) << n;
    EXPECT_EQ(l.binding, r.binding) << n;
  }
  // Single support on the right foot pushed 30 deg right of forward == on the left foot pushed 30 deg left.
  const Vector2d d(std::cos(-M_PI / 6), std::sin(-M_PI / 6));
  CaptureProblem a = singleSupport(d), b = a;
  b.W_dir.y() = -a.W_dir.y();
  b.W_xi.y() = -a.W_xi.y();
  b.swing1 = planner::Foot::Right;
  b.stance1.W_p.y() = -a.stance1.W_p.y();
  b.support = hullOf(corners(b.stance1.W_p.head<2>()));
  for (int n = 0; n <= 2; ++n) EXPECT_NEAR(captureBound(a, n).J_max, captureBound(b, n).J_max, 1e-9) << n;
}

TEST(CaptureBound, APushOutOverTheStanceFootIsLimitedByTheNoCrossingWidth) {
  // Single support on the right foot pushed to the right: the left foot may not land right of width_min from
  // the stance sole (its right edge then 2.4 cm left of the sole, inside the stance foot's), so the step adds
  // nothing to the ankle's bound; a crossing step (width_min < 0, the foot 10 cm right of the stance sole) gains.
  const CaptureProblem p = singleSupport(-Vector2d::UnitY());
  const CaptureResult r1 = captureBound(p, 1);
  EXPECT_NE(r1.binding.find("width_min"), std::string::npos) << r1.binding;
  CaptureProblem q = p;
  EXPECT_NEAR(r1.J_max, captureBound(p, 0).J_max, 1e-9);
  q.width_min = -0.10;
  EXPECT_GT(captureBound(q, 1).J_max, r1.J_max + 1.0);
}

TEST(CaptureBound, BadInputIsRefusedNamingTheField) {
  CaptureProblem p = standing(Vector2d::UnitX());
  p.mass = 0;
  try {
    captureBound(p, 0);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mass"), std::string::npos);
  }
  EXPECT_THROW(captureBound(standing(Vector2d::UnitX()), 3), ConfigError);
  CaptureProblem q = standing(Vector2d::UnitX());
  q.td1_max = 0.2;
  EXPECT_THROW(captureBound(q, 1), ConfigError);
}
