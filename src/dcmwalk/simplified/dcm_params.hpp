// Parameters of the DCM controllers (config section "dcm_controller"), paper Sec. III-B.
#pragma once

#include <Eigen/Core>
#include <string>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::simplified {

/// Instantaneous DCM controller, eq. (7).
struct DcmInstantaneousParams {
  Eigen::Vector2d kp{2.0, 2.0};              ///< K_p^xi (diagonal), > 1 per axis [-]
  Eigen::Vector2d ki{0.5, 0.5};              ///< K_i^xi (diagonal), >= 0 [1/s]
  Eigen::Vector2d integral_limit{0.05, 0.05};  ///< |integral of (xi - xi_ref)| clamp (anti-windup) [m s]
  bool clamp_to_polygon = false;             ///< project the output into the support polygon
  template <class V>
  void visit(V& v) {
    v.vec("kp", kp, "-", gt(1.0), "Proportional DCM gain K_p (x, y), eq. (7); must exceed 1");
    v.vec("ki", ki, "1/s", ge(0.0), "Integral DCM gain K_i (x, y), eq. (7)");
    v.vec("integral_limit", integral_limit, "m s", ge(0.0), "Anti-windup clamp of the DCM error integral");
    v.flag("clamp_to_polygon", clamp_to_polygon, "Project the desired ZMP into the support polygon");
  }
};

/// DCM MPC, eqs. (9)-(12). Q, R, Q_N are diagonal (x, y): the axes then decouple except through the polygon.
struct DcmMpcParams {
  double T = 0.01;                    ///< sampling time of the prediction model [s]
  int horizon = 200;                  ///< N, number of steps of the preview window
  Eigen::Vector2d q{7500.0, 7500.0};  ///< Q diagonal [1/m^2]
  Eigen::Vector2d r{9e4, 9e4};        ///< R diagonal, on ZMP increments [1/m^2]
  Eigen::Vector2d q_final{7500.0, 7500.0};  ///< Q_N diagonal [1/m^2]
  std::string backend = "ours";       ///< ours | proxqp_dense | proxqp_sparse | qpoases
  bool constrain_horizon = false;     ///< ZMP in a (per-step) polygon on every step, not only the first
  double eps = 1e-9;                  ///< tolerance of the generic QP backends (on the scaled problem)
  int max_iter = 1000;                ///< iterations of the generic QP backends / of ours along the horizon
  /// Ours with constrain_horizon: active-set iterations per tick (about 6 us each for N = 200). A tick that runs
  /// out answers with the exact solution with the polygon on r_0 only (DcmMpcOut::truncated) and the next tick
  /// continues from its feasible iterate. 0: no budget (iterate to the optimum or max_iter, else fallback).
  /// 20: measured on `dcmwalk bench mpc --constrain-horizon 1` (p99 1.2-2.1 ms -> 0.16 ms; see README).
  int iteration_budget = 20;
  template <class V>
  void visit(V& v) {
    v.num("T", T, "s", gt(0.0), "Sampling time of the discretized DCM dynamics, eq. (9)");
    v.num("horizon", horizon, "steps", closed(1, 5000), "Preview window N, eq. (11)");
    v.vec("q", q, "1/m^2", gt(0.0), "DCM tracking weight Q (diagonal), eq. (11a)");
    v.vec("r", r, "1/m^2", gt(0.0), "ZMP increment weight R (diagonal), eq. (11b)");
    v.vec("q_final", q_final, "1/m^2", gt(0.0), "Terminal DCM weight Q_N (diagonal), eq. (11c)");
    v.choice("backend", backend, {"ours", "proxqp_dense", "proxqp_sparse", "qpoases"},
             "QP solver: our structured Riccati solver (with constrain_horizon: its active-set variant) or a generic "
             "QP on the full problem");
    v.flag("constrain_horizon", constrain_horizon,
           "Constrain the ZMP on every step of the horizon (per-step polygons) instead of the first only");
    v.num("eps", eps, "-", open(0.0, 1.0), "Tolerance of the generic QP backends");
    v.num("max_iter", max_iter, "-", ge(1), "Iteration limit of the QP solvers");
    v.num("iteration_budget", iteration_budget, "-", ge(0),
          "Ours with constrain_horizon: active-set iterations per tick; a tick that runs out uses the solution with "
          "the polygon on r_0 only and the next continues from its iterate (0: iterate to the optimum)");
  }
};

struct DcmControllerParams {
  std::string type = "mpc";  ///< mpc | instantaneous
  DcmInstantaneousParams instantaneous;
  DcmMpcParams mpc;
  template <class V>
  void visit(V& v) {
    v.choice("type", type, {"mpc", "instantaneous"}, "DCM controller: predictive (eqs. 9-12) or instantaneous (eq. 7)");
    v.section("instantaneous", instantaneous);
    v.section("mpc", mpc);
  }
};

}  // namespace dcmwalk::simplified
