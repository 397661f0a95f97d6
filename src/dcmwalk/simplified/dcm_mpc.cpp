#include "dcmwalk/simplified/dcm_mpc.hpp"

#include <Eigen/Sparse>
#include <cmath>
#include <proxsuite/proxqp/sparse/sparse.hpp>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/qp/qp_solver.hpp"

namespace dcmwalk::simplified {

struct DcmMpc::Backend {
  virtual ~Backend() = default;
  /// Solves for in; writes out.W_r_plan, out.W_xi_plan, out.iterations. Returns false on failure.
  virtual bool solve(const DcmMpcIn& in, DcmMpcOut& out, bool& active) = 0;
  virtual void reset() {}
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------------------------------------------------
// Ours: Riccati recursion per axis on z = (xi_k, r_{k-1}), exact 2-D QP for r_0.
class RiccatiBackend final : public DcmMpc::Backend {
 public:
  explicit RiccatiBackend(const DcmMpcParams& p) : p_(p) {
    for (int i = 0; i < 2; ++i) {
      K0_[i].resize(p.horizon);
      K1_[i].resize(p.horizon);
      kf_[i].resize(p.horizon);
    }
  }
  bool solve(const DcmMpcIn& in, DcmMpcOut& out, bool& active) override {
    const int N = p_.horizon;
    const double a = std::exp(in.omega * p_.T), gg = 1.0 - a;
    Eigen::Vector2d h, c;
    for (int i = 0; i < 2; ++i) {
      const double q = p_.q[i], R = p_.r[i];
      double P00 = p_.q_final[i], P01 = 0.0, P11 = 0.0;
      double s0 = -p_.q_final[i] * in.W_xi_ref(i, N), s1 = 0.0;
      double Huu = 1, Huz0 = 0, hu = 0;
      for (int k = N - 1; k >= 0; --k) {
        const double bp0 = gg * P00 + P01, bp1 = gg * P01 + P11;  // B' P
        Huu = R + bp0 * gg + bp1;
        Huz0 = bp0 * a;  // Huz = [Huz0, -R]
        hu = gg * s0 + s1;
        const double inv = 1.0 / Huu;
        K0_[i][k] = -Huz0 * inv;
        K1_[i][k] = R * inv;
        kf_[i][k] = -hu * inv;
        // P = Hzz - Huz' Huz / Huu,  s = hz - Huz' hu / Huu
        const double nP00 = q + a * a * P00 - Huz0 * Huz0 * inv;
        const double nP01 = Huz0 * R * inv;
        const double nP11 = R - R * R * inv;
        const double ns0 = -q * in.W_xi_ref(i, k) + a * s0 - Huz0 * hu * inv;
        const double ns1 = R * hu * inv;
        P00 = nP00, P01 = nP01, P11 = nP11, s0 = ns0, s1 = ns1;
      }
      // At k = 0: cost in u0 is Huu u^2 + 2 (Huz z0 + hu) u.
      h[i] = Huu;
      c[i] = -(Huz0 * in.W_xi[i] - p_.r[i] * in.W_r_prev[i] + hu) / Huu;
    }
    Eigen::Vector2d u0 = c;
    active = false;
    out.iterations = 0;
    if (!in.support.empty() && in.support[0].n > 0 && !in.support[0].contains(c, 0.0)) {
      if (!minimizeOverPolygon(h, c, in.support[0], u0)) return false;
      active = true;
      out.iterations = 1;
    }
    // Forward: closed loop of the Riccati feedback from step 1 on.
    Eigen::Vector2d xi = in.W_xi, rp = u0;
    out.W_xi_plan.col(0) = xi;
    out.W_r_plan.col(0) = u0;
    xi = a * xi + gg * u0;
    out.W_xi_plan.col(1) = xi;
    for (int k = 1; k < N; ++k) {
      Eigen::Vector2d u;
      for (int i = 0; i < 2; ++i) u[i] = K0_[i][k] * xi[i] + K1_[i][k] * rp[i] + kf_[i][k];
      out.W_r_plan.col(k) = u;
      xi = a * xi + gg * u;
      rp = u;
      out.W_xi_plan.col(k + 1) = xi;
    }
    return out.W_r_plan.allFinite() && out.W_xi_plan.allFinite();
  }

 private:
  DcmMpcParams p_;
  std::vector<double> K0_[2], K1_[2], kf_[2];
};

// ------------------------------------------------------------------------------------------------------
// Ours with the polygon on every step (constrain_horizon): a primal active-set method on the stage structure.
// The stage is 2-D: state z_k = (xi_k, r_{k-1}) (4), input u_k = r_k (2), z_{k+1} = (a xi_k + g u_k, u_k); the
// polygon rows A_k u_k <= b_k couple x and y. For a working set W_k (0, 1 or 2 rows of stage k held as
// equalities) the equality-constrained QP is solved exactly by a Riccati recursion in 2x2 blocks, with the
// input restricted to the affine set of W_k: u_k = e_k + (range of M_k), M_k = E (E' H_uu E)^-1 E' (E a basis of
// the null space of the active rows), so that u_k = e_k - M_k (H_uz z_k + h_u + H_uu e_k). Iteration (Nocedal
// & Wright, Numerical Optimization, Sec. 16.5): from a feasible u, step towards the EQP solution; a blocking
// row is added to W; at the EQP solution the multipliers (from an adjoint pass of the gradient) decide: all
// >= 0 is optimal, else the most negative row is dropped. The feasible start is the previous solution shifted
// by one step with its working set (projected into the new polygons where they moved), or the polygon centres
// on a cold start. Only stages <= the changed one need a new backward pass (the recursion runs from N down).
// Cost: O(N) per iteration (about 6 us for N = 200 here), workspace allocated at construction. The iterations of a
// tick are bounded by iteration_budget: a push can need hundreds (470 at most on the bench walk, one row added or
// dropped per iteration); a tick that runs out answers with the first-step problem's exact solution (polygon on r_0
// only, RiccatiBackend) and keeps its feasible iterate, which the next tick continues from.
class HorizonActiveSetBackend final : public DcmMpc::Backend {
  using M2 = Eigen::Matrix2d;
  using V2 = Eigen::Vector2d;
  struct Ws {
    int m = 0;
    int j[2] = {-1, -1};
    bool has(int r) const { return (m > 0 && j[0] == r) || (m > 1 && j[1] == r); }
  };

 public:
  explicit HorizonActiveSetBackend(const DcmMpcParams& p) : p_(p), first_step_(p) {
    const int N = p.horizon;
    Pxx_.resize(N + 1), Pxr_.resize(N + 1), Prr_.resize(N + 1), px_.resize(N + 1), pr_.resize(N + 1);
    Kx_.resize(N), Kr_.resize(N), kf_.resize(N), u_.resize(N), ue_.resize(N), xi_.resize(N + 1);
    ws_.resize(N), prev_u_.resize(N), prev_ws_.resize(N);
    Q_ = p.q.asDiagonal(), R_ = p.r.asDiagonal(), QN_ = p.q_final.asDiagonal();
    lambda_tol_ = 1e-9 * std::max({p.q.maxCoeff(), p.r.maxCoeff(), p.q_final.maxCoeff()});
  }
  void reset() override { have_prev_ = false; }

  bool solve(const DcmMpcIn& in, DcmMpcOut& out, bool& active) override {
    const int N = p_.horizon;
    a_ = std::exp(in.omega * p_.T), g_ = 1.0 - a_;
    out.truncated = false;
    if (!start(in)) return false;
    Pxx_[N] = QN_, Pxr_[N].setZero(), Prr_[N].setZero();
    px_[N] = -QN_ * in.W_xi_ref.col(N), pr_[N].setZero();
    int from = N - 1, it = 0;
    bool optimal = false;
    const bool budgeted = p_.iteration_budget > 0;
    const int limit = budgeted ? std::min(p_.iteration_budget, p_.max_iter) : p_.max_iter;
    for (; it < limit && !optimal; ++it) {
      backward(in, from);
      forward(in);
      // Step u -> ue: the first row outside W that blocks it.
      double alpha = 1.0;
      int kb = -1, jb = -1;
      for (int k = 0; k < N; ++k) {
        const V2 d = ue_[k] - u_[k];
        if (d.cwiseAbs().maxCoeff() < 1e-15) continue;
        const HalfPlanes& P = poly(in, k);
        for (int j = 0; j < P.n; ++j) {
          if (ws_[k].has(j)) continue;
          const double ad = P.A.row(j).dot(d);
          if (ad <= 1e-14) continue;
          const double t = std::max(0.0, (P.b[j] - P.A.row(j).dot(u_[k])) / ad);
          if (t < alpha) alpha = t, kb = k, jb = j;
        }
      }
      if (kb >= 0) {
        for (int k = 0; k < N; ++k) u_[k] += alpha * (ue_[k] - u_[k]);
        Ws& w = ws_[kb];
        if (w.m >= 2) return false;  // cannot happen: a vertex stage does not move
        w.j[w.m++] = jb;
        from = kb;
        continue;
      }
      for (int k = 0; k < N; ++k) u_[k] = ue_[k];
      // Multipliers of the working rows: g_k + A_W' lambda = 0, g_k the gradient of the cost in u_k.
      V2 mx = QN_ * (xi_[N] - in.W_xi_ref.col(N)), mr = V2::Zero();
      double worst = -lambda_tol_;
      int kw = -1, sw = -1;
      for (int k = N - 1; k >= 0; --k) {
        const V2 rp = k > 0 ? u_[k - 1] : in.W_r_prev;
        const V2 du = R_ * (u_[k] - rp);
        const V2 gk = du + g_ * mx + mr;
        const Ws& w = ws_[k];
        if (w.m == 1) {
          const V2 n = poly(in, k).A.row(w.j[0]).transpose();
          const double l = -n.dot(gk) / n.squaredNorm();
          if (l < worst) worst = l, kw = k, sw = 0;
        } else if (w.m == 2) {
          const HalfPlanes& P = poly(in, k);
          M2 C;
          C.row(0) = P.A.row(w.j[0]), C.row(1) = P.A.row(w.j[1]);
          const V2 l = -C.transpose().inverse() * gk;
          for (int s = 0; s < 2; ++s)
            if (l[s] < worst) worst = l[s], kw = k, sw = s;
        }
        mx = Q_ * (xi_[k] - in.W_xi_ref.col(k)) + a_ * mx;
        mr = -du;
      }
      if (kw < 0) {
        optimal = true;
        break;
      }
      Ws& w = ws_[kw];
      if (sw == 0) w.j[0] = w.j[1];
      w.j[--w.m] = -1;
      from = kw;
    }
    if (!optimal && !budgeted) return false;
    if (!optimal) {
      // Budget spent. u_ is feasible (every step stays in the polygons) and the next tick continues from it; this
      // tick's answer is the exact solution with the polygon on r_0 only (the paper's MPC, RiccatiBackend).
      prev_u_ = u_, prev_ws_ = ws_;
      have_prev_ = true;
      const bool ok = first_step_.solve(in, out, active);
      out.truncated = true;
      out.iterations = it;
      return ok;
    }
    active = false;
    for (int k = 0; k < N; ++k) {
      out.W_r_plan.col(k) = u_[k];
      active = active || ws_[k].m > 0;
    }
    for (int k = 0; k <= N; ++k) out.W_xi_plan.col(k) = xi_[k];
    out.iterations = it + 1;
    prev_u_ = u_, prev_ws_ = ws_;  // same sizes: no allocation
    have_prev_ = true;
    return out.W_r_plan.allFinite() && out.W_xi_plan.allFinite();
  }

 private:
  static const HalfPlanes& poly(const DcmMpcIn& in, int k) { return in.support[static_cast<size_t>(k)]; }

  /// A feasible start and its working set (rows active there, independent, at most 2 per stage): the previous
  /// solution shifted by one step, or on a cold start the unconstrained solution; projected into the polygons.
  bool start(const DcmMpcIn& in) {
    const int N = p_.horizon;
    if (!have_prev_) {
      for (auto& w : ws_) w = Ws{};
      Pxx_[N] = QN_, Pxr_[N].setZero(), Prr_[N].setZero();
      px_[N] = -QN_ * in.W_xi_ref.col(N), pr_[N].setZero();
      backward(in, N - 1);
      forward(in);
    }
    for (int k = 0; k < N; ++k) {
      const HalfPlanes& P = poly(in, k);
      if (P.n <= 0) return false;
      const int s = std::min(k + 1, N - 1);
      V2 u = have_prev_ ? prev_u_[s] : ue_[k];
      Ws w = have_prev_ ? prev_ws_[s] : Ws{};
      if (P.violation(u) > 1e-12) {
        if (!minimizeOverPolygon(V2::Ones(), V2(u), P, u)) return false;
        w = Ws{};
        for (int j = 0; j < P.n && w.m < 2; ++j)
          if (std::abs(P.A.row(j).dot(u) - P.b[j]) <= 1e-10) add(P, w, j);
      } else {  // keep the rows of the shifted working set that are still active and independent
        Ws kept;
        for (int i = 0; i < w.m; ++i)
          if (w.j[i] < P.n && std::abs(P.A.row(w.j[i]).dot(u) - P.b[w.j[i]]) <= 1e-10) add(P, kept, w.j[i]);
        w = kept;
      }
      u_[k] = u;
      ws_[k] = w;
    }
    return true;
  }
  static void add(const HalfPlanes& P, Ws& w, int j) {
    if (w.m == 1) {
      const double det = P.A(w.j[0], 0) * P.A(j, 1) - P.A(w.j[0], 1) * P.A(j, 0);
      if (std::abs(det) < 1e-9) return;
    }
    if (w.m < 2) w.j[w.m++] = j;
  }

  /// Riccati recursion of the EQP of the working set, stages from..0 (stages > from are unchanged).
  void backward(const DcmMpcIn& in, int from) {
    const double a = a_, g = g_;
    for (int k = from; k >= 0; --k) {
      const M2& Pxx = Pxx_[k + 1];
      const M2& Pxr = Pxr_[k + 1];
      const M2& Prr = Prr_[k + 1];
      const M2 Ruu = R_ + (g * g) * Pxx + g * (Pxr + Pxr.transpose()) + Prr;  // H_uu = R + B' P B
      const V2 ru = g * px_[k + 1] + pr_[k + 1];                               // h_u = B' p
      const M2 Y = a * (g * Pxx + Pxr.transpose());                            // H_uz on xi (on r_prev: -R)
      M2 M;
      V2 e;
      const Ws& w = ws_[k];
      const HalfPlanes& P = poly(in, k);
      if (w.m == 0) {
        M = Ruu.inverse();
        e.setZero();
      } else if (w.m == 1) {
        const V2 n = P.A.row(w.j[0]).transpose();
        e = n * (P.b[w.j[0]] / n.squaredNorm());
        const V2 t(-n.y(), n.x());
        M = t * t.transpose() / t.dot(Ruu * t);
      } else {
        M2 C;
        C.row(0) = P.A.row(w.j[0]), C.row(1) = P.A.row(w.j[1]);
        e = C.inverse() * V2(P.b[w.j[0]], P.b[w.j[1]]);
        M.setZero();
      }
      const V2 kf = e - M * (ru + Ruu * e);
      const M2 MY = M * Y;
      Kx_[k] = -MY;
      Kr_[k] = M * R_;
      kf_[k] = kf;
      Pxx_[k] = Q_ + (a * a) * Pxx - Y.transpose() * MY;
      Pxr_[k] = Y.transpose() * Kr_[k];
      Prr_[k] = R_ - R_ * Kr_[k];
      px_[k] = -Q_ * in.W_xi_ref.col(k) + a * px_[k + 1] + Y.transpose() * kf;
      pr_[k] = -R_ * kf;
    }
  }
  void forward(const DcmMpcIn& in) {
    V2 xi = in.W_xi, rp = in.W_r_prev;
    xi_[0] = xi;
    for (int k = 0; k < p_.horizon; ++k) {
      const V2 u = Kx_[k] * xi + Kr_[k] * rp + kf_[k];
      ue_[k] = u;
      xi = a_ * xi + g_ * u;
      rp = u;
      xi_[k + 1] = xi;
    }
  }

  DcmMpcParams p_;
  M2 Q_, R_, QN_;
  double a_ = 1, g_ = 0, lambda_tol_ = 0;
  std::vector<M2> Pxx_, Pxr_, Prr_, Kx_, Kr_;
  std::vector<V2> px_, pr_, kf_, u_, ue_, xi_, prev_u_;
  std::vector<Ws> ws_, prev_ws_;
  bool have_prev_ = false;
  RiccatiBackend first_step_;  ///< the answer of a tick that runs out of its iteration budget
};

// ------------------------------------------------------------------------------------------------------
// The full QP in w = (xi_0..xi_N, r_0..r_{N-1}); shared assembly for the generic backends.
struct FullQp {
  int N = 0, n = 0, n_eq = 0, n_in = 0, n_con_steps = 0;
  double scale = 1.0, omega = -1.0;
  int ixi(int k) const { return 2 * k; }
  int ir(int k) const { return 2 * (N + 1) + 2 * k; }

  void sizes(const DcmMpcParams& p) {
    N = p.horizon;
    n = 4 * N + 2;
    n_eq = 2 * N + 2;
    n_con_steps = p.constrain_horizon ? N : 1;
    n_in = HalfPlanes::kMax * n_con_steps;
    scale = 1.0 / std::max({p.q.maxCoeff(), p.r.maxCoeff(), p.q_final.maxCoeff()});
  }
  /// Calls add(row, col, value) for every entry of H (full symmetric).
  template <class F>
  void hessian(const DcmMpcParams& p, F&& add) const {
    for (int k = 0; k <= N; ++k)
      for (int i = 0; i < 2; ++i) add(ixi(k) + i, ixi(k) + i, 2 * scale * (k < N ? p.q[i] : p.q_final[i]));
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < 2; ++i) {
        const double R2 = 2 * scale * p.r[i];
        add(ir(k) + i, ir(k) + i, R2);  // (r_k - r_{k-1})^2, r_{-1} is data
        if (k + 1 < N) {
          add(ir(k) + i, ir(k) + i, R2);
          add(ir(k) + i, ir(k + 1) + i, -R2);
          add(ir(k + 1) + i, ir(k) + i, -R2);
        }
      }
  }
  template <class F>
  void equalities(double om, double T, F&& add) const {
    const double a = std::exp(om * T), gg = 1.0 - a;
    for (int i = 0; i < 2; ++i) add(i, ixi(0) + i, 1.0);
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < 2; ++i) {
        const int row = 2 + 2 * k + i;
        add(row, ixi(k + 1) + i, 1.0);
        add(row, ixi(k) + i, -a);
        add(row, ir(k) + i, -gg);
      }
  }
  void vectors(const DcmMpcParams& p, const DcmMpcIn& in, Eigen::Ref<Eigen::VectorXd> g, Eigen::Ref<Eigen::VectorXd> b,
               Eigen::Ref<Eigen::VectorXd> u) const {
    g.setZero();
    for (int k = 0; k <= N; ++k)
      for (int i = 0; i < 2; ++i) g[ixi(k) + i] = -2 * scale * (k < N ? p.q[i] : p.q_final[i]) * in.W_xi_ref(i, k);
    for (int i = 0; i < 2; ++i) g[ir(0) + i] = -2 * scale * p.r[i] * in.W_r_prev[i];
    b.setZero();
    b.head<2>() = in.W_xi;
    for (int s = 0; s < n_con_steps; ++s) {
      const HalfPlanes& P = in.support.size() > static_cast<size_t>(s) ? in.support[s] : in.support.front();
      for (int j = 0; j < HalfPlanes::kMax; ++j) u[HalfPlanes::kMax * s + j] = j < P.n ? P.b[j] : kInf;
    }
  }
  /// C entries: calls set(row, col, value) for every structural entry (zero-padded rows included).
  template <class F>
  void inequalities(const DcmMpcIn& in, F&& set) const {
    for (int s = 0; s < n_con_steps; ++s) {
      const HalfPlanes& P = in.support.size() > static_cast<size_t>(s) ? in.support[s] : in.support.front();
      for (int j = 0; j < HalfPlanes::kMax; ++j)
        for (int i = 0; i < 2; ++i) set(HalfPlanes::kMax * s + j, ir(s) + i, j < P.n ? P.A(j, i) : 0.0);
    }
  }
  void extract(const Eigen::VectorXd& w, DcmMpcOut& out) const {
    for (int k = 0; k <= N; ++k) out.W_xi_plan.col(k) = w.segment<2>(ixi(k));
    for (int k = 0; k < N; ++k) out.W_r_plan.col(k) = w.segment<2>(ir(k));
  }
};

bool constraintActive(const DcmMpcIn& in, const DcmMpcOut& out, int steps) {
  for (int s = 0; s < steps && s < out.W_r_plan.cols(); ++s) {
    const HalfPlanes& P = in.support.size() > static_cast<size_t>(s) ? in.support[s] : in.support.front();
    if (P.n > 0 && P.violation(out.W_r_plan.col(s)) > -1e-7) return true;
  }
  return false;
}

class DenseQpBackend final : public DcmMpc::Backend {
 public:
  DenseQpBackend(const DcmMpcParams& p, const std::string& which) : p_(p) {
    qp::QpSettings s;
    s.eps_abs = p.eps;
    s.max_iter = which == "qpoases" ? 100000 : p.max_iter;
    solver_ = qp::makeQpSolver(which == "qpoases" ? "qpoases" : "proxqp", s, "dcm_controller.mpc.backend");
    f_.sizes(p);
    solver_->setup({f_.n, f_.n_eq, f_.n_in});
    auto& pr = solver_->problem();
    pr.H.setZero();
    f_.hessian(p, [&](int r, int c, double v) { pr.H(r, c) += v; });
  }
  bool solve(const DcmMpcIn& in, DcmMpcOut& out, bool& active) override {
    auto& pr = solver_->problem();
    if (in.omega != f_.omega) {
      pr.A.setZero();
      f_.equalities(in.omega, p_.T, [&](int r, int c, double v) { pr.A(r, c) = v; });
      f_.omega = in.omega;
    }
    f_.vectors(p_, in, pr.g, pr.b, pr.u);
    pr.l.setConstant(-kInf);
    f_.inequalities(in, [&](int r, int c, double v) { pr.C(r, c) = v; });
    const qp::QpStatus st = solver_->solve();
    out.iterations = solver_->iterations();
    if (st != qp::QpStatus::solved) return false;
    f_.extract(solver_->solution(), out);
    active = constraintActive(in, out, f_.n_con_steps);
    return true;
  }

 private:
  DcmMpcParams p_;
  FullQp f_;
  std::unique_ptr<qp::QpSolver> solver_;
};

class SparseProxBackend final : public DcmMpc::Backend {
  using SpMat = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

 public:
  explicit SparseProxBackend(const DcmMpcParams& p) : p_(p), qp_(nullptr) {
    f_.sizes(p);
    std::vector<Eigen::Triplet<double>> t;
    f_.hessian(p, [&](int r, int c, double v) { t.emplace_back(r, c, v); });
    H_.resize(f_.n, f_.n);
    H_.setFromTriplets(t.begin(), t.end());
    A_.resize(f_.n_eq, f_.n);
    C_.resize(f_.n_in, f_.n);
    g_.setZero(f_.n);
    b_.setZero(f_.n_eq);
    l_.setConstant(f_.n_in, -1e20);
    u_.setZero(f_.n_in);
    qp_ = std::make_unique<proxsuite::proxqp::sparse::QP<double, int>>(f_.n, f_.n_eq, f_.n_in);
    qp_->settings.eps_abs = p.eps;
    qp_->settings.eps_rel = 0;
    qp_->settings.max_iter = p.max_iter;
    qp_->settings.verbose = false;
    qp_->settings.check_duality_gap = true;
    qp_->settings.eps_duality_gap_abs = p.eps;
    qp_->settings.eps_duality_gap_rel = 0;
    qp_->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
  }
  bool solve(const DcmMpcIn& in, DcmMpcOut& out, bool& active) override {
    if (in.omega != f_.omega) {
      std::vector<Eigen::Triplet<double>> t;
      f_.equalities(in.omega, p_.T, [&](int r, int c, double v) { t.emplace_back(r, c, v); });
      A_.setFromTriplets(t.begin(), t.end());
      f_.omega = in.omega;
      initialized_ = false;
    }
    std::vector<Eigen::Triplet<double>>& tc = tc_;
    tc.clear();
    f_.inequalities(in, [&](int r, int c, double v) { tc.emplace_back(r, c, v); });
    C_.setFromTriplets(tc.begin(), tc.end(), [](double, double b) { return b; });
    f_.vectors(p_, in, g_, b_, u_);
    u_ = u_.cwiseMin(1e20);
    if (!initialized_) {
      qp_->init(H_, g_, A_, b_, C_, l_, u_);
      initialized_ = true;
    } else {
      qp_->update(std::nullopt, g_, std::nullopt, b_, C_, l_, u_);
    }
    qp_->solve();
    out.iterations = static_cast<int>(qp_->results.info.iter);
    if (qp_->results.info.status != proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED) {  // retry cold
      qp_->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::NO_INITIAL_GUESS;
      qp_->solve();
      qp_->settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT;
      out.iterations += static_cast<int>(qp_->results.info.iter);
    }
    if (qp_->results.info.status != proxsuite::proxqp::QPSolverOutput::PROXQP_SOLVED || !qp_->results.x.allFinite()) {
      initialized_ = false;
      return false;
    }
    x_ = qp_->results.x;
    f_.extract(x_, out);
    active = constraintActive(in, out, f_.n_con_steps);
    return true;
  }

 private:
  DcmMpcParams p_;
  FullQp f_;
  SpMat H_, A_, C_;
  Eigen::VectorXd g_, b_, l_, u_, x_;
  std::vector<Eigen::Triplet<double>> tc_;
  std::unique_ptr<proxsuite::proxqp::sparse::QP<double, int>> qp_;
  bool initialized_ = false;
};

}  // namespace

DcmMpc::DcmMpc() = default;
DcmMpc::~DcmMpc() = default;
DcmMpc::DcmMpc(DcmMpc&&) noexcept = default;
DcmMpc& DcmMpc::operator=(DcmMpc&&) noexcept = default;

void DcmMpc::initialize(const DcmMpcParams& p) {
  validateParams(p, "dcm_controller.mpc");
  p_ = p;
  if (p.backend == "ours" && p.constrain_horizon) backend_ = std::make_unique<HorizonActiveSetBackend>(p);
  else if (p.backend == "ours") backend_ = std::make_unique<RiccatiBackend>(p);
  else if (p.backend == "proxqp_sparse") backend_ = std::make_unique<SparseProxBackend>(p);
  else backend_ = std::make_unique<DenseQpBackend>(p, p.backend);
  in_ = makeInput();
  out_ = {};
  out_.W_r_plan.setZero(2, p.horizon);
  out_.W_xi_plan.setZero(2, p.horizon + 1);
  have_plan_ = false;
}

DcmMpcIn DcmMpc::makeInput() const {
  DcmMpcIn in;
  in.W_xi_ref.setZero(2, p_.horizon + 1);
  in.support.assign(p_.constrain_horizon ? p_.horizon : 1, HalfPlanes{});
  return in;
}

void DcmMpc::setInput(const DcmMpcIn& in) {
  if (in.W_xi_ref.cols() != p_.horizon + 1)
    throw ConfigError(expectedGot("dcm_controller.mpc: W_xi_ref columns", std::to_string(p_.horizon + 1), in.W_xi_ref.cols()));
  const size_t ns = p_.constrain_horizon ? p_.horizon : 1;
  if (in.support.size() != ns && !(in.support.size() >= 1 && !p_.constrain_horizon))
    throw ConfigError(expectedGot("dcm_controller.mpc: support polygons", std::to_string(ns), in.support.size()));
  in_.omega = in.omega;
  in_.W_xi = in.W_xi;
  in_.W_r_prev = in.W_r_prev;
  in_.W_xi_ref = in.W_xi_ref;
  for (size_t s = 0; s < ns; ++s) in_.support[s] = in.support[s];
}

void DcmMpc::reset() {
  have_plan_ = false;
  if (backend_) backend_->reset();
}

void DcmMpc::fallback() {
  const HalfPlanes& P = in_.support.front();
  const int N = p_.horizon;
  if (have_plan_) {  // the previous plan shifted by one step
    for (int k = 0; k + 1 < N; ++k) out_.W_r_plan.col(k) = out_.W_r_plan.col(k + 1);
    for (int k = 0; k < N; ++k) out_.W_xi_plan.col(k) = out_.W_xi_plan.col(k + 1);
  } else {  // the instantaneous law with K_p = 2, no integral
    const double T = p_.T;
    const Eigen::Vector2d xid = (in_.W_xi_ref.col(1) - in_.W_xi_ref.col(0)) / T;
    Eigen::Vector2d r = in_.W_xi_ref.col(0) - xid / in_.omega + 2.0 * (in_.W_xi - in_.W_xi_ref.col(0));
    if (!r.allFinite()) r = in_.W_r_prev;
    out_.W_r_plan.colwise() = r;
    out_.W_xi_plan.colwise() = in_.W_xi;
  }
  Eigen::Vector2d r = out_.W_r_plan.col(0);
  if (!r.allFinite()) r = in_.W_r_prev.allFinite() ? in_.W_r_prev : Eigen::Vector2d::Zero();
  if (P.n > 0) {
    Eigen::Vector2d rc;
    if (minimizeOverPolygon(Eigen::Vector2d::Ones(), r, P, rc)) r = rc;
  }
  out_.W_r_zmp = r;
  out_.status = DcmStatus::fallback;
}

DcmStatus DcmMpc::advance() {
  DCMWALK_CHECK(backend_ != nullptr, "DcmMpc::advance before initialize");
  const bool finite_in = std::isfinite(in_.omega) && in_.omega > 0 && in_.W_xi.allFinite() &&
                         in_.W_r_prev.allFinite() && in_.W_xi_ref.allFinite();
  bool active = false;
  const bool ok = finite_in && backend_->solve(in_, out_, active);
  if (!ok || !out_.W_r_plan.col(0).allFinite()) {
    fallback();
    return out_.status;
  }
  out_.W_r_zmp = out_.W_r_plan.col(0);
  out_.status = active ? DcmStatus::clamped : DcmStatus::ok;
  have_plan_ = true;
  return out_.status;
}

}  // namespace dcmwalk::simplified
