// Recorded DCM MPC instances of a planned walk, shared by the MPC bench (bench/mpc.cpp) and the tests.
//
// A 9 s walk at 0.2 m/s from the planner (default PlannerParams / FootGeometry), sampled every T: tick k at
// t = k T has the DCM references xi_ref(t + j T), j = 0..N, and the support polygon at t (first step) or at
// t + j T, j = 0..N-1 (constrain_horizon). The measured DCM is the reference plus a small deterministic wobble
// (4 mm / 6 mm) and, on `push_ticks` consecutive ticks of every `push_every` (from tick `push_start`), a push-like
// offset of `push_m` metres whose direction turns by 90 degrees from one push to the next (+x, +y, -x, -y): the
// polygon constraint is active on (about) those ticks. W_r_prev is left at the reference; a caller feeds it.
#pragma once

#include <cmath>
#include <vector>

#include "dcmwalk/planner/walking_plan.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"

namespace dcmwalk::simplified::testing {

struct MpcScenario {
  int ticks = 1000;
  double push_m = 0.05;  ///< push-like DCM offset [m]; 0: the unconstrained walk
  int push_every = 100, push_ticks = 20, push_start = 50;
  bool pushed(int k) const {
    return push_m > 0 && k >= push_start && (k - push_start) % push_every < push_ticks;
  }
};

inline planner::WalkingPlan scenarioPlan() {
  planner::FootPose l, r;
  l.W_p = {0, 0.08, 0};
  r.W_p = {0, -0.08, 0};
  return planner::planWalk(planner::PlannerParams(), planner::FootGeometry(), l, r,
                           planner::WalkCommand::velocity(0.2, 0.0, 9.0));
}

inline void fillSupport(const planner::WalkingPlan& plan, double t, HalfPlanes& hp) {
  planner::SupportPolygon sp;
  plan.supportAt(t, sp);
  hp = sp.halfPlanes();
}

/// The instances of the scenario for the MPC `p` (its horizon, T and constrain_horizon).
inline std::vector<DcmMpcIn> makeWalkInstances(const DcmMpcParams& p, const MpcScenario& s) {
  const planner::WalkingPlan plan = scenarioPlan();
  DcmMpc tmp;
  tmp.initialize(p);
  std::vector<DcmMpcIn> inst;
  inst.reserve(s.ticks);
  const int N = p.horizon;
  for (int k = 0; k < s.ticks; ++k) {
    DcmMpcIn in = tmp.makeInput();
    const double t = k * p.T;
    in.omega = plan.omega();
    for (int j = 0; j <= N; ++j) {
      Eigen::Vector2d x, xd;
      plan.dcmAt(t + j * p.T, x, xd);
      in.W_xi_ref.col(j) = x;
    }
    in.W_xi = in.W_xi_ref.col(0) + Eigen::Vector2d(0.004 * std::sin(3 * t), 0.006 * std::cos(2 * t));
    if (s.pushed(k)) {
      const int which = ((k - s.push_start) / s.push_every) % 4;
      const double ang = which * M_PI / 2;
      in.W_xi += s.push_m * Eigen::Vector2d(std::cos(ang), std::sin(ang));
    }
    for (size_t j = 0; j < in.support.size(); ++j) fillSupport(plan, t + j * p.T, in.support[j]);
    in.W_r_prev = in.W_xi_ref.col(0);
    inst.push_back(in);
  }
  return inst;
}

}  // namespace dcmwalk::simplified::testing
