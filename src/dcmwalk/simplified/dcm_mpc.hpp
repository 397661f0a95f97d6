// DCM model predictive controller, paper eqs. (9)-(12).
//
// Prediction model (eq. 9, exact for a piecewise-constant ZMP): xi_{k+1} = F xi_k + G r_k,
//   F = e^{omega T}, G = 1 - e^{omega T} (per axis).
// Cost (eq. 11): sum_{j=0}^{N-1} (xi_j - xi_ref_j)' Q (.) + (r_j - r_{j-1})' R (.)  +  (xi_N - xi_ref_N)' Q_N (.)
//   with Q, R, Q_N diagonal (x, y), xi_0 = measured DCM, r_{-1} = previous desired ZMP.
// Constraints (eq. 10): A_k r_k <= b_k on the first step (default, the paper's choice) or on every step
//   (constrain_horizon, per-step polygons given by the caller).
// Problem (eq. 12): minimize the cost subject to the model, the constraints, xi_0 and r_{-1}.
// Output: r_0 (the desired ZMP now), the planned ZMPs r_0..r_{N-1} and DCMs xi_0..xi_N.
//
// Backends:
//  - "ours": a Riccati recursion per axis on the state (xi_k, r_{k-1}) (the axes decouple for diagonal
//    weights); the polygon constraint on r_0 is handled exactly: given the quadratic value function of
//    the rest of the horizon, the optimal r_0 solves a 2-D QP with diagonal Hessian over the polygon,
//    solved by active-set enumeration (minimizeOverPolygon). O(N), no factorization of a large matrix.
//    With constrain_horizon: a primal active-set method on the 2-D stage structure (state (xi_k, r_{k-1}) in 2-D,
//    input r_k in 2-D; the polygons couple x and y), each working set's equality-constrained QP solved exactly
//    by a Riccati recursion in 2x2 blocks, warm-started from the previous plan shifted by one step; O(N) per
//    active-set change (see dcm_mpc.cpp). Without a budget it agrees with ProxQP to 1.4e-9 m on recorded walk
//    ticks with active constraints (test DcmMpcHorizon.OursAgreesWithProxqpOnRecordedWalkTicksIncludingActive-
//    Constraints). The iteration budget (iteration_budget, default 20) bounds a tick's time: a tick that runs out
//    answers with the exact solution of the problem with the polygon on r_0 only (the first-step MPC above,
//    truncated = true) and keeps its feasible iterate, which the next tick continues from.
//  - "proxqp_dense", "proxqp_sparse", "qpoases": the full QP in w = (xi_0..xi_N, r_0..r_{N-1}) (4N + 2
//    variables, 2N + 2 equalities), cost scaled by 1 / max weight, warm-started from the previous tick.
// A failed solve (or a NaN) gives status fallback: the previous plan shifted by one step, clamped into the
// polygon; without a previous plan the instantaneous law (K_p = 2) clamped into the polygon.
// World frame W, ground plane, SI units. advance() does no heap allocation for "ours" (the generic
// backends may allocate inside the third-party solvers).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "dcmwalk/simplified/dcm_instantaneous.hpp"
#include "dcmwalk/simplified/dcm_params.hpp"
#include "dcmwalk/simplified/polygon.hpp"

namespace dcmwalk::simplified {

struct DcmMpcIn {
  double omega = 1.0;                                  ///< LIP frequency sqrt(g / z0) [1/s]
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero();      ///< measured DCM xi_0 [m]
  Eigen::Vector2d W_r_prev = Eigen::Vector2d::Zero();  ///< previous desired ZMP r_{-1} [m]
  Eigen::Matrix<double, 2, Eigen::Dynamic> W_xi_ref;   ///< (2 x N+1) DCM references xi_ref_0..xi_ref_N [m]
  std::vector<HalfPlanes> support;                     ///< 1 polygon (first step) or N (constrain_horizon)
};

struct DcmMpcOut {
  Eigen::Vector2d W_r_zmp = Eigen::Vector2d::Zero();  ///< desired ZMP r_0 [m]
  Eigen::Matrix<double, 2, Eigen::Dynamic> W_r_plan;  ///< (2 x N) planned ZMPs [m]
  Eigen::Matrix<double, 2, Eigen::Dynamic> W_xi_plan; ///< (2 x N+1) predicted DCMs [m]
  DcmStatus status = DcmStatus::ok;  ///< ok, clamped (constraint active), fallback, failed
  int iterations = 0;  ///< of the QP backend (ours first-step: 0 unconstrained, 1 clamped; horizon: active-set iterations)
  /// Ours with constrain_horizon: the iteration budget ran out; the plan is then the first-step MPC's (polygon on
  /// r_0 only), not the whole-horizon optimum.
  bool truncated = false;
};

class DcmMpc {
 public:
  DcmMpc();
  ~DcmMpc();
  DcmMpc(DcmMpc&&) noexcept;
  DcmMpc& operator=(DcmMpc&&) noexcept;
  /// Validates (ConfigError naming "dcm_controller.mpc.<field>") and allocates every workspace.
  void initialize(const DcmMpcParams& p);
  /// A DcmMpcIn with the right sizes for these parameters (fill it, then setInput()).
  DcmMpcIn makeInput() const;
  /// Copies the input (no allocation when the sizes match makeInput()'s). Throws ConfigError on wrong sizes.
  void setInput(const DcmMpcIn& in);
  DcmStatus advance();
  const DcmMpcOut& output() const { return out_; }
  const DcmMpcParams& params() const { return p_; }
  /// Forget the previous plan and warm start.
  void reset();
  struct Backend;

 private:
  void fallback();
  DcmMpcParams p_;
  DcmMpcIn in_;
  DcmMpcOut out_;
  bool have_plan_ = false;
  std::unique_ptr<Backend> backend_;
};

}  // namespace dcmwalk::simplified
