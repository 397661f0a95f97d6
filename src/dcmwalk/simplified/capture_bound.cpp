#include "dcmwalk/simplified/capture_bound.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::simplified {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Poly {
  std::array<Eigen::Vector2d, 8> v;
  int n = 0;
};

Eigen::Matrix2d rot(double yaw) {
  Eigen::Matrix2d R;
  R << std::cos(yaw), -std::sin(yaw), std::sin(yaw), std::cos(yaw);
  return R;
}

Poly rectangle(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, const Eigen::Vector2d& at, double yaw) {
  const Eigen::Matrix2d R = rot(yaw);
  Poly p;
  p.n = 4;
  const Eigen::Vector2d c[4] = {{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}};
  for (int i = 0; i < 4; ++i) p.v[i] = at + R * c[i];
  return p;
}

/// The foot rectangle of foot f in its sole frame shrunk by margin, rotated by yaw, placed at `at`.
Poly footRect(const planner::FootGeometry& g, planner::Foot f, const Eigen::Vector2d& at, double yaw, double margin) {
  const planner::SoleBox b = planner::soleBox(g, f, margin);
  return rectangle(b.lo, b.hi, at, yaw);
}

/// A convex counter-clockwise polygon with its edges moved inwards by m (the vertices: consecutive offset edges
/// intersected).
Poly shrunk(const planner::SupportPolygon& sp, double m) {
  Poly p;
  p.n = sp.n;
  const planner::HalfPlanes h = sp.halfPlanes();
  for (int i = 0; i < sp.n; ++i) {
    const int a = (i + sp.n - 1) % sp.n, b = i;  // the edges ending and starting at vertex i
    Eigen::Matrix2d M;
    M.row(0) = h.A.row(a);
    M.row(1) = h.A.row(b);
    const Eigen::Vector2d rhs(h.b[a] - m, h.b[b] - m);
    p.v[i] = std::abs(M.determinant()) > 1e-12 ? Eigen::Vector2d(M.inverse() * rhs) : sp.W_v[i];
  }
  return p;
}

double support(const Poly& p, const Eigen::Vector2d& n) {
  double h = -kInf;
  for (int i = 0; i < p.n; ++i) h = std::max(h, n.dot(p.v[i]));
  return h;
}

/// Outward unit edge normals of a convex polygon (either orientation).
void appendNormals(const Poly& p, std::vector<Eigen::Vector2d>& out) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i = 0; i < p.n; ++i) c += p.v[i] / p.n;
  for (int i = 0; i < p.n; ++i) {
    const Eigen::Vector2d e = p.v[(i + 1) % p.n] - p.v[i];
    if (e.norm() < 1e-12) continue;
    Eigen::Vector2d nrm(e.y(), -e.x());
    nrm.normalize();
    if (nrm.dot(p.v[i] - c) < 0) nrm = -nrm;
    out.push_back(nrm);
  }
}

/// max (sense +1) or min (sense -1) of z[0] over {z : A z <= b} (dim = A.cols() <= 3) by vertex enumeration;
/// false when no vertex is feasible. The feasible set is bounded in z[0] by construction (a bounded capture set).
bool lpExtremeJ(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int dim, double sense, Eigen::Vector3d& zbest) {
  const int m = static_cast<int>(A.rows());
  double best = -kInf;
  bool found = false;
  int idx[3] = {0, 1, 2};
  auto tryVertex = [&](const int* I) {
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
    using SmallV = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
    Small M(dim, dim);
    SmallV r(dim);
    for (int a = 0; a < dim; ++a) {
      for (int j = 0; j < dim; ++j) M(a, j) = A(I[a], j);
      r[a] = b[I[a]];
    }
    const Eigen::FullPivLU<Small> lu(M);
    if (lu.rank() < dim) return;
    Eigen::Vector3d z = Eigen::Vector3d::Zero();
    z.head(dim) = lu.solve(r);
    const Eigen::VectorXd viol = A * z.head(dim) - b;
    if (viol.maxCoeff() > 1e-9) return;
    if (sense * z[0] > best) {
      best = sense * z[0];
      zbest = z;
      found = true;
    }
  };
  if (dim == 1) {
    for (idx[0] = 0; idx[0] < m; ++idx[0]) tryVertex(idx);
  } else if (dim == 2) {
    for (idx[0] = 0; idx[0] < m; ++idx[0])
      for (idx[1] = idx[0] + 1; idx[1] < m; ++idx[1]) tryVertex(idx);
  } else {
    for (idx[0] = 0; idx[0] < m; ++idx[0])
      for (idx[1] = idx[0] + 1; idx[1] < m; ++idx[1])
        for (idx[2] = idx[1] + 1; idx[2] < m; ++idx[2]) tryVertex(idx);
  }
  return found;
}

std::vector<double> grid(double lo, double hi, double step) {
  std::vector<double> g;
  if (hi <= lo + 1e-12) return {lo};
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / step - 1e-9)));
  for (int i = 0; i <= n; ++i) g.push_back(lo + (hi - lo) * i / n);
  return g;
}

void check(const CaptureProblem& p, int steps) {
  auto pos = [](const char* f, double v) {
    if (!(v > 0) || !std::isfinite(v)) throw ConfigError(expectedGot(std::string("capture bound: ") + f, "> 0", v));
  };
  pos("omega", p.omega);
  pos("mass", p.mass);
  pos("push_duration", p.push_duration);
  pos("push_lever", p.push_lever);
  pos("time_step", p.time_step);
  if (!(p.W_dir.norm() > 0)) throw ConfigError("capture bound: direction: expected a non-zero vector, got 0");
  if (steps < 0 || steps > 2) throw ConfigError(expectedGot("capture bound: steps", "0, 1 or 2", steps));
  if (p.support.n < 3)
    throw ConfigError(expectedGot("capture bound: support", "a polygon of >= 3 vertices", p.support.n));
  if (!(p.t_liftoff >= 0 && p.td1_min >= p.t_liftoff && p.td1_max >= p.td1_min && p.ds >= 0 && p.swing2_min > 0 &&
        p.swing2_max >= p.swing2_min))
    throw ConfigError("capture bound: times: expected 0 <= t_liftoff <= td1_min <= td1_max, ds >= 0, "
                      "0 < swing2_min <= swing2_max, got t_liftoff " + std::to_string(p.t_liftoff) + ", td1 [" +
                      std::to_string(p.td1_min) + ", " + std::to_string(p.td1_max) + "], ds " + std::to_string(p.ds) +
                      ", swing2 [" + std::to_string(p.swing2_min) + ", " + std::to_string(p.swing2_max) + "]");
  if (p.planned_steps && !(p.td1_planned >= p.t_liftoff && p.swing2_planned > 0))
    throw ConfigError("capture bound: planned steps: expected td1_planned >= t_liftoff and swing2_planned > 0");
  if (!(p.cop_margin >= 0 && 2 * p.cop_margin < std::min(p.foot.length, p.foot.width)))
    throw ConfigError(expectedGot("capture bound: cop_margin", "in [0, half the foot width)", p.cop_margin));
  if (!(p.width_min <= p.width_max && -p.backward_max <= p.forward_max))
    throw ConfigError("capture bound: step limits: expected width_min <= width_max and -backward_max <= forward_max");
}

/// The face of step box (frame yaw, swing side `side`) whose bound is active for the outward normal n.
std::string boxFace(const Eigen::Vector2d& W_n, double yaw, double side) {
  const Eigen::Vector2d n = rot(yaw).transpose() * W_n;
  std::string s;
  auto add = [&](const char* f) { s += (s.empty() ? "" : " & ") + std::string(f); };
  const double eps = 1e-3;  // normals within 0.06 deg of an axis (feet yaws of 1e-5 rad at home) count as the axis
  if (n.x() > eps) add("forward_max");
  if (n.x() < -eps) add("backward_max");
  if (side * n.y() > eps) add("width_max");
  if (side * n.y() < -eps) add("width_min (no crossing)");
  return s;
}

}  // namespace

double pushDisplacementPerImpulse(double omega, double mass, double push_duration, double push_lever) {
  return push_lever * (1.0 - std::exp(-omega * push_duration)) / (mass * omega * omega * push_duration);
}

CaptureResult captureBound(const CaptureProblem& p, int steps) {
  check(p, steps);
  const double w = p.omega;
  const Eigen::Vector2d d = p.W_dir.normalized();
  const double kappa = pushDisplacementPerImpulse(p.omega, p.mass, p.push_duration, p.push_lever);
  const planner::Foot f1 = p.swing1, f0 = planner::other(p.swing1);
  const double side1 = f1 == planner::Foot::Left ? 1.0 : -1.0;
  const Eigen::Vector2d pst = p.stance1.W_p.head<2>();
  // The polygons (W): P0 the support at the push start, FST the stance rectangle, F1 / F2 the new feet's shapes
  // about their soles, B1 / B2 the step boxes of delta1 = u1 - pst (stance frame) and delta2 = u2 - u1.
  const Poly P0 = shrunk(p.support, p.cop_margin);
  const Poly FST = footRect(p.foot, f0, pst, p.stance1.yaw, p.cop_margin);
  const Poly F1 = footRect(p.foot, f1, Eigen::Vector2d::Zero(), p.yaw1, p.cop_margin);
  const Poly F2 = footRect(p.foot, f0, Eigen::Vector2d::Zero(), p.yaw2, p.cop_margin);
  auto box = [&](double side, double yaw) {
    const double ylo = side > 0 ? p.width_min : -p.width_max, yhi = side > 0 ? p.width_max : -p.width_min;
    return rectangle({-p.backward_max, ylo}, {p.forward_max, yhi}, Eigen::Vector2d::Zero(), yaw);
  };
  auto point = [](const Eigen::Vector2d& x) {
    Poly q;
    q.n = 4;
    q.v.fill(x);
    return q;
  };
  const Poly B1 = p.planned_steps ? point(p.W_u1_planned - pst) : box(side1, p.stance1.yaw);
  const Poly B2 = p.planned_steps ? point(p.W_u2_planned - p.W_u1_planned) : box(-side1, p.yaw1);
  std::vector<const Poly*> polys = {&P0, &FST, &F1, &F2, &B1, &B2};
  std::vector<Eigen::Vector2d> normals;
  for (const Poly* q : polys) appendNormals(*q, normals);
  {  // the same normal twice is the same constraint
    std::vector<Eigen::Vector2d> u;
    for (const auto& a : normals)
      if (std::none_of(u.begin(), u.end(), [&](const Eigen::Vector2d& b) { return (a - b).norm() < 1e-9; }))
        u.push_back(a);
    normals.swap(u);
  }
  const int K = static_cast<int>(normals.size());
  // h[k][i]: the support function of polygon i at normal k; hp[k] = n_k . pst; nx[k] = n_k . xi(0); s[k] = n_k . d.
  std::vector<std::array<double, 6>> h(K);
  std::vector<double> hp(K), nx(K), s(K);
  for (int k = 0; k < K; ++k) {
    for (size_t i = 0; i < polys.size(); ++i) h[k][i] = support(*polys[i], normals[k]);
    hp[k] = normals[k].dot(pst);
    nx[k] = normals[k].dot(p.W_xi);
    s[k] = normals[k].dot(d);
  }
  auto beta = [w](double a, double b) { return std::exp(-w * a) - std::exp(-w * b); };
  auto tail = [w](double a) { return std::exp(-w * a); };
  // Term weights (P0, FST, F1, F2) as affine functions of the lambdas: weight = c0 + c1 l1 + c2 l2.
  struct Aff {
    double c0 = 0, c1 = 0, c2 = 0;
  };
  const int dim = 1 + steps;  // z = (J, lambda1[, lambda2])
  std::vector<double> g1 = steps == 0 ? std::vector<double>{p.td1_min} : grid(p.td1_min, p.td1_max, p.time_step);
  std::vector<double> g2 =
      steps < 2 ? std::vector<double>{p.swing2_min} : grid(p.swing2_min, p.swing2_max, p.time_step);
  if (p.planned_steps) {
    g1 = {p.td1_planned};
    g2 = {p.swing2_planned};
  }
  CaptureResult res;
  res.steps = steps;
  res.J_max = -kInf;
  res.J_min = kInf;
  Eigen::MatrixXd A(K + 2 * steps, dim);
  Eigen::VectorXd bb(K + 2 * steps);
  std::vector<double> Jbest1(g1.size(), -kInf);
  int best_i = -1, best_j = -1;
  int best_k = -1;
  for (size_t i = 0; i < g1.size(); ++i) {
    for (size_t j = 0; j < g2.size(); ++j) {
      const double td1 = g1[i], td2 = td1 + p.ds + g2[j];
      Aff wP0, wST, w1, w2;
      if (steps == 0) {
        wP0.c0 = 1.0;
      } else if (steps == 1) {
        wP0.c0 = beta(0.0, p.t_liftoff);
        wST.c0 = beta(p.t_liftoff, td1);
        wST.c1 = tail(td1);
        w1.c0 = tail(td1);
        w1.c1 = -tail(td1);
      } else {
        const double bds = beta(td1, td1 + p.ds);
        wP0.c0 = beta(0.0, p.t_liftoff);
        wST.c0 = beta(p.t_liftoff, td1);
        wST.c1 = bds;
        w1.c0 = bds + beta(td1 + p.ds, td2);
        w1.c1 = -bds;
        w1.c2 = tail(td2);
        w2.c0 = tail(td2);
        w2.c2 = -tail(td2);
      }
      // n_k . (xi0 + kappa J d) <= H_k(lambda) = sum_terms weight * support, i.e.
      // kappa s_k J - (H_k1 l1 + H_k2 l2) <= H_k0 - n_k . xi0.
      for (int k = 0; k < K; ++k) {
        const auto& hk = h[k];
        auto H = [&](double Aff::*c) {
          const double a1 = w1.*c, a2 = w2.*c;
          return (wP0.*c) * hk[0] + (wST.*c) * hk[1] + a1 * hk[2] + a2 * hk[3] + (a1 + a2) * (hp[k] + hk[4]) +
                 a2 * hk[5];
        };
        A(k, 0) = kappa * s[k];
        if (dim > 1) A(k, 1) = -H(&Aff::c1);
        if (dim > 2) A(k, 2) = -H(&Aff::c2);
        bb[k] = H(&Aff::c0) - nx[k];
      }
      for (int l = 0; l < steps; ++l) {  // 0 <= lambda_l <= 1
        A.row(K + 2 * l).setZero();
        A.row(K + 2 * l + 1).setZero();
        A(K + 2 * l, 1 + l) = 1.0;
        bb[K + 2 * l] = 1.0;
        A(K + 2 * l + 1, 1 + l) = -1.0;
        bb[K + 2 * l + 1] = 0.0;
      }
      Eigen::Vector3d zmax, zmin;
      if (!lpExtremeJ(A, bb, dim, 1.0, zmax)) continue;
      lpExtremeJ(A, bb, dim, -1.0, zmin);
      res.J_min = std::min(res.J_min, zmin[0]);
      if (zmin[0] <= 1e-12 && zmax[0] >= -1e-12) res.unpushed = true;
      Jbest1[i] = std::max(Jbest1[i], zmax[0]);
      if (zmax[0] > res.J_max + 1e-12) {
        res.J_max = zmax[0];
        res.td1 = td1;
        res.td2 = td2;
        res.lambda1 = dim > 1 ? zmax[1] : 0.0;
        res.lambda2 = dim > 2 ? zmax[2] : 0.0;
        best_i = static_cast<int>(i);
        best_j = static_cast<int>(j);
        // The edge the ray leaves through: the tightest upper bound on J at this strategy.
        double tight = kInf;
        for (int k = 0; k < K; ++k) {
          if (s[k] <= 1e-9) continue;
          const double Jk = (bb[k] - A.row(k).tail(dim - 1).dot(zmax.head(dim).tail(dim - 1))) / A(k, 0);
          if (Jk < tight - 1e-12) {
            tight = Jk;
            best_k = k;
          }
        }
      }
    }
  }
  if (best_k < 0) {
    res.binding = "no capturing strategy along this direction";
    return res;
  }
  const Eigen::Vector2d n = normals[best_k];
  res.W_normal = n;
  // Step positions at the optimum: the step boxes' support points along the normal crossed.
  auto supportPoint = [&](const Poly& q) {
    int a = 0;
    for (int i = 1; i < q.n; ++i)
      if (n.dot(q.v[i]) > n.dot(q.v[a]) + 1e-12) a = i;
    return q.v[a];
  };
  if (steps >= 1) res.W_u1 = pst + supportPoint(B1);
  if (steps >= 2) res.W_u2 = res.W_u1 + supportPoint(B2);
  if (steps == 0) {
    res.binding = "ankle (support polygon edge)";
  } else if (p.planned_steps) {
    res.binding = "planned step" + std::string(steps == 2 ? "s" : "") + " (support edge at the planned feet)";
  } else {
    std::string b = steps == 1 ? boxFace(n, p.stance1.yaw, side1) : boxFace(n, p.yaw1, -side1);
    if (steps == 2) {
      const std::string b1 = boxFace(n, p.stance1.yaw, side1);
      if (b1 != b) b = "step 1 " + b1 + ", step 2 " + b;
    }
    if (b.empty()) b = "ankle";
    if (best_i == 0 && g1.size() > 1 && Jbest1[1] < res.J_max - 1e-9) b += " + swing time (earliest touchdown)";
    if (best_i + 1 == static_cast<int>(g1.size()) && g1.size() > 1) b += " + delay_max (latest touchdown)";
    if (steps == 2 && best_j == 0 && g2.size() > 1) b += " + swing_min (2nd step)";
    res.binding = b;
  }
  return res;
}

CaptureProblem captureProblemAt(const planner::WalkingPlan& plan, double t, bool standing,
                                planner::Foot recovery_foot, const Eigen::Vector2d& W_dir, double mass,
                                double push_duration, const StepAdjustmentParams& sa) {
  CaptureProblem p;
  p.omega = plan.omega();
  p.mass = mass;
  p.push_duration = push_duration;
  p.W_dir = W_dir;
  p.foot = plan.foot();
  p.forward_max = sa.forward_max;
  p.backward_max = sa.backward_max;
  p.width_min = sa.width_min;
  p.width_max = sa.width_max;
  planner::PlanSample ps;
  plan.sample(t, ps);
  p.W_xi = ps.W_xi;
  p.support = ps.support;
  auto poseOf = [&](planner::Foot f) {
    planner::FootPose fp;
    fp.W_p = ps.feet[static_cast<int>(f)].W_p;
    fp.W_p.z() = 0.0;
    fp.yaw = ps.feet[static_cast<int>(f)].yaw;
    return fp;
  };
  if (standing) {
    DCMWALK_CHECK(ps.phase == planner::Phase::DoubleSupport, "captureProblemAt: standing needs double support at t");
    p.swing1 = recovery_foot;
    p.stance1 = poseOf(planner::other(recovery_foot));
    p.yaw1 = ps.feet[static_cast<int>(recovery_foot)].yaw;
    p.yaw2 = p.stance1.yaw;
    p.t_liftoff = sa.recovery_double_support;
    p.td1_min = p.t_liftoff + std::min(sa.swing_min, sa.recovery_swing);
    p.td1_max = p.t_liftoff + sa.recovery_swing + sa.delay_max;
    p.ds = sa.recovery_double_support;
    p.swing2_min = std::min(sa.swing_min, sa.recovery_swing);
    p.swing2_max = sa.recovery_swing + sa.delay_max;
    return p;
  }
  const auto& steps = plan.footsteps();
  int k = -1;  // the first step: the swing in progress, or the next one to lift off
  for (size_t i = 0; i < steps.size(); ++i)
    if (steps[i].t_touchdown > t) {
      k = static_cast<int>(i);
      break;
    }
  if (k < 0 || k + 1 >= static_cast<int>(steps.size()))
    throw PlanError("capture bound: expected two footsteps of the plan after t = " + std::to_string(t) + " s");
  const planner::Footstep& s1 = steps[k];
  const planner::Footstep& s2 = steps[k + 1];
  p.swing1 = s1.foot;
  p.stance1 = poseOf(planner::other(s1.foot));
  p.yaw1 = s1.pose.yaw;
  p.yaw2 = s2.pose.yaw;
  p.W_u1_planned = s1.pose.W_p.head<2>();
  p.W_u2_planned = s2.pose.W_p.head<2>();
  p.td1_planned = s1.t_touchdown - t;
  p.swing2_planned = s2.t_touchdown - s2.t_liftoff;
  const double T_nom = s1.t_touchdown - t;
  if (s1.t_liftoff <= t) {  // single support: the swing is under way; the controller's bounds (walking_controller)
    p.t_liftoff = 0.0;
    p.td1_min = std::min(T_nom, std::max(sa.remaining_min, sa.swing_min - (t - s1.t_liftoff)));
  } else {  // double support: the lift-off comes as planned, the swing at least swing_min
    p.t_liftoff = s1.t_liftoff - t;
    p.td1_min = std::min(T_nom, p.t_liftoff + sa.swing_min);
  }
  p.td1_max = T_nom + sa.delay_max;
  p.ds = s2.t_liftoff - s1.t_touchdown;
  const double sw2 = s2.t_touchdown - s2.t_liftoff;
  p.swing2_min = std::min(sw2, sa.swing_min);
  p.swing2_max = sw2 + sa.delay_max;
  return p;
}

}  // namespace dcmwalk::simplified
