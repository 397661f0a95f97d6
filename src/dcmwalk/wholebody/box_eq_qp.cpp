#include "dcmwalk/wholebody/box_eq_qp.hpp"

#include <algorithm>
#include <cmath>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::wholebody {

void BoxEqQp::setup(int n, int m, int nb) {
  DCMWALK_CHECK(n > 0 && m >= 0 && nb >= 0 && nb <= n, "BoxEqQp sizes n=" << n << " m=" << m << " nb=" << nb);
  n_ = n;
  m_ = m;
  nb_ = nb;
  Ht_.setZero(n, n);
  K_.setZero(n, n);
  Af_.setZero(m, n);
  V_.setZero(n, m);
  S_.setZero(m, m);
  gt_.setZero(n);
  q_.setZero(n);
  bf_.setZero(m);
  w_.setZero(n);
  lam_.setZero(m);
  x_.setZero(n);
  r_.setZero(n);
  y_.setZero(n);
  // Factorize identities once: allocates the factors' storage here (not in solve) and leaves every member of
  // the LLT objects initialized (Eigen's LLT(size) constructor leaves its info unset, which moving it copies:
  // undefined behaviour, seen by UBSan).
  llt_K_.compute(Eigen::MatrixXd::Identity(n, n));
  llt_S_.compute(Eigen::MatrixXd::Identity(m, m));
  state_.assign(static_cast<size_t>(nb), 0);
  iterations_ = 0;
}

void BoxEqQp::resetActiveSet() { std::fill(state_.begin(), state_.end(), 0); }

int BoxEqQp::activeBounds() const {
  return static_cast<int>(std::count_if(state_.begin(), state_.end(), [](signed char s) { return s != 0; }));
}

bool BoxEqQp::solve(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                    const Eigen::VectorXd& b, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  DCMWALK_DEBUG_ASSERT(H.rows() == n_ && A.rows() == m_ && lo.size() == nb_);
  const int k0 = n_ - nb_;  // first bounded variable
  // Augmented Lagrangian Hessian and gradient: same minimiser on {A x = b}, well conditioned.
  const double rho = std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
  Ht_ = H;
  Ht_.noalias() += rho * A.transpose() * A;
  gt_ = g;
  gt_.noalias() -= rho * A.transpose() * b;
  // Equal bounds are fixed whatever their multiplier.
  for (int i = 0; i < nb_; ++i)
    if (lo[i] >= hi[i]) state_[i] = -1;
  iterations_ = 0;
  failure_ = "";
  for (int it = 0; it < max_iter; ++it) {
    ++iterations_;
    K_ = Ht_;
    q_ = gt_;
    Af_ = A;
    bf_ = b;
    for (int i = 0; i < nb_; ++i) {
      if (state_[i] == 0) continue;
      const int j = k0 + i;
      const double v = state_[i] < 0 ? lo[i] : hi[i];
      q_.noalias() += K_.col(j) * v;  // the gradient's Ht_Fj x_j term
      bf_.noalias() -= Af_.col(j) * v;
      K_.row(j).setZero();
      K_.col(j).setZero();
      K_(j, j) = 1.0;
      q_[j] = -v;
      Af_.col(j).setZero();
    }
    llt_K_.compute(K_);
    if (llt_K_.info() != Eigen::Success) return fail("the Hessian on the free variables is not positive definite");
    V_ = Af_.transpose();
    llt_K_.matrixL().solveInPlace(V_);
    w_ = q_;
    llt_K_.matrixL().solveInPlace(w_);
    S_.noalias() = V_.transpose() * V_;
    llt_S_.compute(S_);
    if (llt_S_.info() != Eigen::Success) return fail("the equalities lost rank with the fixed variables");
    lam_ = -bf_;
    lam_.noalias() -= V_.transpose() * w_;
    llt_S_.solveInPlace(lam_);
    y_ = w_;
    y_.noalias() += V_ * lam_;
    llt_K_.matrixU().solveInPlace(y_);
    x_ = -y_;
    if (!x_.allFinite() || !lam_.allFinite()) return fail("non-finite solution");
    // Bound multipliers r = H x + g + A^T lambda (zero on the free variables).
    r_ = g;
    r_.noalias() += H * x_;
    r_.noalias() += A.transpose() * lam_;
    // Primal-dual active-set update: all violated bounds in, all wrong-sign multipliers out. That can cycle
    // (measured: on the walk's QPs with tightened bounds); after kFullUpdates iterations only the single worst
    // violated bound joins, or, if none, the single worst wrong-sign multiplier leaves.
    constexpr int kFullUpdates = 4;
    const bool full = it < kFullUpdates;
    bool changed = false;
    int worst_add = -1, worst_drop = -1;
    signed char add_side = 0;
    double worst_add_v = 0.0, worst_drop_v = 0.0;
    for (int i = 0; i < nb_; ++i) {
      const int j = k0 + i;
      if (state_[i] == 0) {
        const double below = lo[i] - x_[j], above = x_[j] - hi[i];
        if (below > tol_primal || above > tol_primal) {
          const signed char side = below > above ? -1 : 1;
          const double v = std::max(below, above);
          if (full) state_[i] = side, changed = true;
          else if (v > worst_add_v) worst_add = i, worst_add_v = v, add_side = side;
        }
      } else if (lo[i] < hi[i]) {
        const double wrong = state_[i] < 0 ? -r_[j] : r_[j];
        if (wrong > tol_dual) {
          if (full) state_[i] = 0, changed = true;
          else if (wrong > worst_drop_v) worst_drop = i, worst_drop_v = wrong;
        }
      }
    }
    if (!full) {
      if (worst_add >= 0) state_[worst_add] = add_side, changed = true;
      else if (worst_drop >= 0) state_[worst_drop] = 0, changed = true;
    }
    if (changed) continue;
    // KKT check: equalities, stationarity on the unbounded and the free bounded variables.
    bf_ = b;
    bf_.noalias() -= A * x_;
    if (bf_.cwiseAbs().maxCoeff() > tol_primal * std::max(1.0, b.cwiseAbs().maxCoeff())) return fail("equality residual above tolerance");
    // Relative to the size of the terms that cancel in r (rounding in H x and A^T lambda).
    y_.noalias() = A.transpose() * lam_;
    const double r_scale = std::max({1.0, g.cwiseAbs().maxCoeff(), y_.cwiseAbs().maxCoeff()});
    double r_free = 0.0;
    for (int j = 0; j < n_; ++j) {
      const bool free = j < k0 || state_[j - k0] == 0;
      if (free) r_free = std::max(r_free, std::abs(r_[j]));
    }
    last_stationarity_ = r_free / r_scale;
    if (r_free > tol_dual * r_scale) {
      return fail("stationarity residual above tolerance");
    }
    failure_ = "";
    return true;
  }
  return fail("the active set did not settle within max_iter");
}

}  // namespace dcmwalk::wholebody
