#include "dcmwalk/simplified/step_adapter.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::simplified {

void StepAdjustmentParams::check() const {
  if (width_min > width_max)
    throw ConfigError(expectedGot("step_adjustment.width_min, step_adjustment.width_max", "width_min <= width_max",
                                  std::to_string(width_min) + " > " + std::to_string(width_max)));
  // 0 is the off switch; any other value is a plan's final double support, which the planner takes from 0.1 s
  // (planner.final_double_support_duration's range).
  if (recovery_final_double_support != 0.0 && recovery_final_double_support < 0.1)
    throw ConfigError(expectedGot("step_adjustment.recovery_final_double_support",
                                  "0 (planner.final_double_support_duration) or >= 0.1 s", recovery_final_double_support));
}

bool minimizeOverBox3(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi, Eigen::Vector3d& x) {
  double best = std::numeric_limits<double>::infinity();
  bool found = false;
  for (int code = 0; code < 27; ++code) {
    int state[3] = {code % 3, (code / 3) % 3, code / 9};  // 0 free, 1 at lo, 2 at hi
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    int free_idx[3], nf = 0;
    for (int i = 0; i < 3; ++i) {
      if (state[i] == 1) c[i] = lo[i];
      else if (state[i] == 2) c[i] = hi[i];
      else free_idx[nf++] = i;
    }
    // Free variables: H_ff x_f = -(g_f + H_fb x_b).
    if (nf > 0) {
      Eigen::Matrix3d Hf = Eigen::Matrix3d::Identity();
      Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
      for (int a = 0; a < nf; ++a) {
        const int i = free_idx[a];
        double r = -g[i];
        for (int j = 0; j < 3; ++j)
          if (state[j] != 0) r -= H(i, j) * c[j];
        rhs[a] = r;
        for (int b = 0; b < nf; ++b) Hf(a, b) = H(i, free_idx[b]);
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(Hf);
      const Eigen::Vector3d xf = ldlt.solve(rhs);
      for (int a = 0; a < nf; ++a) c[free_idx[a]] = xf[a];
    }
    bool ok = true;
    for (int i = 0; i < 3; ++i) ok = ok && c[i] >= lo[i] - 1e-12 && c[i] <= hi[i] + 1e-12;
    if (!ok) continue;
    const double J = 0.5 * c.dot(H * c) + g.dot(c);
    if (J < best) {
      best = J;
      x = c.cwiseMax(lo).cwiseMin(hi);
      found = true;
    }
  }
  return found;
}

Eigen::Vector2d swingLegShift(double omega, double k, double D, const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                              const Eigen::Vector2d& u) {
  if (!(k > 0.0)) return Eigen::Vector2d::Zero();
  double alpha, beta;
  const double wD = omega * D;
  if (wD < 1e-3) {  // the limits D -> 0 (series of E0, E1): alpha = omega (1 - omega D / 2), beta = -1
    alpha = omega * (1.0 - 0.5 * wD);
    beta = -1.0;
  } else {
    const double e = std::exp(-wD);
    const double E0 = (1.0 - e) / omega, E1 = (1.0 - e * (1.0 + wD)) / (omega * omega);
    alpha = 6.0 * E0 / (D * D) - 12.0 * E1 / (D * D * D);
    beta = -4.0 * E0 / D + 6.0 * E1 / (D * D);
  }
  return omega * k * (alpha * (u - p0) + beta * v0);
}

void StepAdapter::initialize(const StepAdjustmentParams& p, double omega) {
  validateParams(p, "step_adjustment");
  if (!(omega > 0) || !std::isfinite(omega)) throw ConfigError(expectedGot("omega", "> 0 1/s", omega));
  p_ = p;
  omega_ = omega;
  out_ = StepAdapterOut();
}

const StepAdapterOut& StepAdapter::solve(const StepAdapterIn& in) {
  DCMWALK_CHECK(in.T_nom > 0.0 && in.T_min > 0.0 && in.T_min <= in.T_max,
                "StepAdapter: times T_nom " << in.T_nom << ", T_min " << in.T_min << ", T_max " << in.T_max);
  const double tau_nom = std::exp(omega_ * in.T_nom);
  StepAdapterOut& o = out_;
  // Eq. (2): the ZMP that lands the DCM on the plan's touchdown value at the planned time.
  o.W_r_req = (tau_nom * in.W_xi - in.W_xi_td_nom) / (tau_nom - 1.0);
  planner::HalfPlanes shrunk = in.stance_foot;
  for (int i = 0; i < shrunk.n; ++i) shrunk.b[i] -= p_.zmp_margin;
  o.capturable = shrunk.contains(o.W_r_req);
  if (o.capturable) {
    o.W_r = o.W_r_req;
    o.W_u = in.W_u_nom;
    o.W_b = in.W_xi_td_nom - in.W_u_nom;
    o.T = in.T_nom;
    o.tau = tau_nom;
    o.cost = 0.0;
    o.W_S.setZero();
    return o;
  }
  if (!planner::minimizeOverPolygon(Eigen::Vector2d::Ones(), o.W_r_req, shrunk, o.W_r))
    planner::minimizeOverPolygon(Eigen::Vector2d::Ones(), o.W_r_req, in.stance_foot, o.W_r);
  // The QP in the stance sole frame S (rotations keep the norms of the cost).
  const double cy = std::cos(in.stance_yaw), sy = std::sin(in.stance_yaw);
  Eigen::Matrix2d W_R_S;
  W_R_S << cy, -sy, sy, cy;
  const Eigen::Vector2d u_nom = W_R_S.transpose() * (in.W_u_nom - in.W_p_stance);
  const Eigen::Vector2d r = W_R_S.transpose() * (o.W_r - in.W_p_stance);
  const Eigen::Vector2d xi = W_R_S.transpose() * (in.W_xi - in.W_p_stance);
  const Eigen::Vector2d b_nom = W_R_S.transpose() * (in.W_xi_td_nom - in.W_u_nom);
  const Eigen::Vector2d c = r - b_nom;
  const double wu = p_.weight_position, wb = p_.weight_offset, wt = p_.weight_time;
  const double side = in.swing_left ? 1.0 : -1.0;
  Eigen::Vector3d lo(-p_.backward_max, side > 0 ? p_.width_min : -p_.width_max, std::exp(omega_ * in.T_min));
  Eigen::Vector3d hi(p_.forward_max, side > 0 ? p_.width_max : -p_.width_min, std::exp(omega_ * in.T_max));
  Eigen::Vector3d z(u_nom.x(), u_nom.y(), tau_nom);
  // Eq. (3): the swing leg's term, in S, at the previous solution (the nominal step first); none with k = 0. Only
  // its component across the edges r is held on counts (Pa): along a direction where the CoP has room, the DCM
  // controller absorbs the leg's moment in the CoP (as in every plain step, controller/swing_zmp.hpp).
  const bool leg = p_.swing_leg_gain > 0.0;
  Eigen::Matrix2d Pa = Eigen::Matrix2d::Zero();
  if (leg) {
    int na = 0;
    Eigen::Vector2d n = Eigen::Vector2d::Zero();
    for (int i = 0; i < shrunk.n; ++i)
      if (shrunk.A.row(i).dot(o.W_r) - shrunk.b[i] > -1e-9) {
        n = shrunk.A.row(i).transpose();
        ++na;
      }
    if (na >= 2) Pa.setIdentity();
    else if (na == 1) Pa = (W_R_S.transpose() * n) * (W_R_S.transpose() * n).transpose();
  }
  const Eigen::Vector2d p0 = W_R_S.transpose() * (in.W_p_swing - in.W_p_stance), v0 = W_R_S.transpose() * in.W_v_swing;
  const double hr = in.horizontal_ratio, el = std::max(in.swing_elapsed, 0.0);
  auto shift = [&](const Eigen::Vector3d& zz) -> Eigen::Vector2d {
    const double T = std::log(zz[2]) / omega_;
    const double D = std::min(T, std::max(hr * (el + T) - el, hr * T));
    return Eigen::Vector2d(Pa * swingLegShift(omega_, p_.swing_leg_gain, D, p0, v0, zz.head<2>()));
  };
  Eigen::Vector2d S = Eigen::Vector2d::Zero();
  // The box QP in z = (u, tau), with eq. (3)'s leg term re-evaluated at the last solution (3 passes with it).
  auto solveOnBox = [&] {
    for (int it = 0; it < (leg ? 3 : 1); ++it) {
      if (leg) S = shift(z);
      // Residual b - b_nom = c + a tau - u with a = xi - r + S, c = r - b_nom.
      const Eigen::Vector2d a = xi - r + S;
      Eigen::Matrix3d H;
      H.topLeftCorner<2, 2>() = 2.0 * (wu + wb) * Eigen::Matrix2d::Identity();
      H.topRightCorner<2, 1>() = -2.0 * wb * a;
      H.bottomLeftCorner<1, 2>() = -2.0 * wb * a.transpose();
      H(2, 2) = 2.0 * (wt + wb * a.squaredNorm());
      Eigen::Vector3d g;
      g.head<2>() = -2.0 * (wu * u_nom + wb * c);
      g[2] = 2.0 * (-wt * tau_nom + wb * a.dot(c));
      const bool ok = minimizeOverBox3(H, g, lo, hi, z);
      DCMWALK_CHECK(ok, "StepAdapter: empty box");
    }
  };
  solveOnBox();
  // no_delay_at_width_min: solved again with the touchdown no later than planned when the solution ends at the
  // no-crossing bound (the lateral variable at width_min: lo on the left swing's side, hi on the right's) with a
  // later touchdown.
  const double y_width_min = side > 0 ? lo[1] : hi[1];
  if (p_.no_delay_at_width_min && std::abs(z[1] - y_width_min) <= 1e-9 && z[2] > tau_nom) {
    hi[2] = std::max(lo[2], tau_nom);
    z = Eigen::Vector3d(u_nom.x(), u_nom.y(), tau_nom);
    S.setZero();
    solveOnBox();
  }
  if (leg) S = shift(z);  // at the solution: W_b below is eq. (3)'s offset for the step returned
  const Eigen::Vector2d a = xi - r + S;
  const Eigen::Vector2d u = z.head<2>();
  o.tau = z[2];
  o.T = std::log(o.tau) / omega_;
  o.W_u = in.W_p_stance + W_R_S * u;
  o.W_b = W_R_S * (r + a * o.tau - u);
  o.W_S = W_R_S * S;
  const Eigen::Vector2d res = c + a * o.tau - u;
  o.cost = wu * (u - u_nom).squaredNorm() + wt * (o.tau - tau_nom) * (o.tau - tau_nom) + wb * res.squaredNorm();
  return o;
}

}  // namespace dcmwalk::simplified
