// LIP capture bound of a push: the largest impulse that the linear inverted pendulum (paper eq. 2) with the
// robot's own feet and step limits could capture at best, with 0, 1 or 2 steps (issue 11: "what limits it").
//
// Model (stated, not measured). Units SI; points [m] in the world frame W (ground plane), times [s] from the push
// start t = 0, omega = sqrt(g / z_com) [1/s], mass m [kg].
//  - DCM dynamics with a horizontal push force f(t) = (J / T_p) d on [0, T_p] (unit direction d, impulse J [N s]):
//        xi_dot = omega (xi - r) + f / (m omega),        r the CoP (= ZMP)                               (1)
//    The CoM height is constant, no angular momentum about the CoM (no hip / upper-body strategy), no foot
//    rolling: the CoP may sit anywhere in the support polygon, up to its edges (or cop_margin inside them).
//  - The push's line of action at height h_p above the ground (the pushed link's CoM; the LIP's own push acts at
//    the CoM, h_p = z_c). With no angular momentum about the CoM the moment of the push about the CoM, (h_p - z_c)
//    f, must be taken by the CoP too: the moment balance about the CoM gives
//        x_ddot = omega^2 (x - r) + (h_p / z_c) f / m,
//    so a push at h_p moves the DCM as the force (h_p / z_c) f at the CoM would: f in (1) is scaled by
//    push_lever = h_p / z_c (1 by default), and every bound by z_c / h_p. iCub's chest push: h_p = 0.747 m
//    (the chest link's CoM in the home posture, MuJoCo), z_c = 0.530 m, push_lever 1.41.
//  - Support. Until the first lift-off, the current support polygon (planner::SupportPolygon of the plan: the
//    stance foot in single support, the hull of both feet in double support). During a swing, the stance foot's
//    rectangle; after a touchdown, the hull of the two feet on the ground (the CoP anywhere between them); the
//    feet are the robot's foot rectangles (planner::FootGeometry) at their sole poses.
//  - Steps, constrained as the step adapter (step_adapter.hpp) constrains them: the new sole position in the
//    frame S of the foot it is placed from (x along that sole's yaw) satisfies x in [-backward_max, forward_max]
//    and, on the swing foot's side, the lateral distance in [width_min, width_max] (width_min > 0: no leg
//    crossing); a new foot keeps the yaw of its planned footstep. Touchdown times: the first touchdown in
//    [td1_min, td1_max] (the adapter's: at least remaining_min from now and swing_min from the lift-off, at most
//    delay_max after the planned touchdown), lift-offs at their planned times, the second step's double support
//    its planned duration and its swing in [swing_min, planned swing + delay_max]. The first stepping foot is the
//    plan's (walking) or given by the caller (standing: a recovery step of either foot). With planned_steps the
//    feet land where and when the plan has them (the bound of a walk without step adjustment).
//  - Capture: the DCM stays bounded and comes to rest over the final support, i.e. (integrating (1) from 0 to
//    infinity; a constant CoP r = xi holds it once it is over the final polygon)
//        xi(0) + kappa J d = integral_0^inf omega e^{-omega s} r(s) ds,
//        kappa = (1 - e^{-omega T_p}) / (m omega^2 T_p)   [m / (N s)].                                   (2)
//    The right side is a Minkowski sum of the support polygons of the successive intervals [a, b], each scaled by
//    e^{-omega a} - e^{-omega b}, the last (final support) by e^{-omega T}. A double-support interval's hull is
//    written as its two feet with weights lambda and 1 - lambda of the interval's (exact: the CoP on one foot for
//    the first part of the interval, on the other for the rest). A foot placed at u = p_stance + delta enters as
//    its rectangle shape plus its weight times the step box of delta. For fixed times and lambdas the capture set
//    is a convex polygon whose edge normals are those of its terms, so the interval of capturable J along d is
//    exact from the support functions at those normals; it is maximized over the times (a grid of time_step) and
//    lambdas (a grid, then golden-section refinement: the capture set is concave in the lambdas).
// Output per number of steps n (0, 1, 2; "at most n" takes the best of the counts up to n): the largest J with a
// capturing strategy, whether the unpushed state (J = 0) is capturable with exactly n steps, the strategy found
// (touchdown times, lambdas, step positions) and what binds: the support edge crossed by the ray at the optimum,
// as "ankle" (0 steps: a support polygon edge) or the step box face (forward_max, backward_max, width_max,
// width_min: no crossing) of the last step, plus "swing time" when the first touchdown sits at its earliest time.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "dcmwalk/planner/planner_params.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "dcmwalk/simplified/step_adapter.hpp"

namespace dcmwalk::simplified {

struct CaptureProblem {
  double omega = 4.3;          ///< [1/s]
  double mass = 33.0;          ///< [kg]
  double push_duration = 0.2;  ///< T_p [s]
  double push_lever = 1.0;     ///< h_p / z_c: the push's height above the ground over the CoM height (> 0)
  Eigen::Vector2d W_dir = Eigen::Vector2d::UnitX();  ///< push direction (normalized on use)
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero();    ///< DCM at the push start [m]
  planner::SupportPolygon support;                   ///< support polygon at the push start (until t_liftoff)
  planner::FootGeometry foot;                        ///< the foot rectangle in its sole frame
  // The first step: `swing1` leaves at t_liftoff (0: already in the air) and lands at td1 in [td1_min, td1_max],
  // placed from the foot `stance1` (which carries the robot during the swing).
  planner::Foot swing1 = planner::Foot::Left;
  planner::FootPose stance1;  ///< the sole pose of the other foot
  double yaw1 = 0.0;          ///< yaw of the first new foot [rad]
  double t_liftoff = 0.0, td1_min = 0.3, td1_max = 0.4;
  // The second step: the foot stance1 lifts off ds after td1 and lands swing2 in [swing2_min, swing2_max] later,
  // placed from the first new foot.
  double yaw2 = 0.0;
  double ds = 0.18, swing2_min = 0.3, swing2_max = 0.52;
  double forward_max = 0.25, backward_max = 0.15, width_min = 0.14, width_max = 0.30;  ///< as StepAdjustmentParams
  // The plan's own steps (no step adjustment): with planned_steps the feet land exactly at W_u1_planned /
  // W_u2_planned at td1_planned / td1_planned + ds + swing2_planned (the step limits and time ranges unused).
  bool planned_steps = false;
  Eigen::Vector2d W_u1_planned = Eigen::Vector2d::Zero(), W_u2_planned = Eigen::Vector2d::Zero();
  double td1_planned = 0.4, swing2_planned = 0.42;
  double cop_margin = 0.0;   ///< [m] the CoP stays this far inside every foot rectangle and the first support
  // 5 ms: against 1 ms the bounds of 20 single-support cases (5 directions, 1 and 2 steps, two touchdown ranges)
  // differ by less than 1e-4 N s (the optimum sits at the ends of the time ranges); 1 ms costs 5x the time.
  double time_step = 0.005;  ///< [s] grid of the touchdown times
};

struct CaptureResult {
  int steps = 0;
  double J_max = 0.0;          ///< [N s] largest capturable impulse (-inf: no strategy for any J along d)
  double J_min = 0.0;          ///< [N s] the smallest one over the strategies found (> 0: J = 0 not capturable)
  bool unpushed = false;       ///< J = 0 capturable with exactly `steps` steps
  std::string binding;         ///< what limits J_max
  Eigen::Vector2d W_normal = Eigen::Vector2d::Zero();  ///< outward normal of the capture-set edge crossed
  double td1 = 0.0, td2 = 0.0, lambda1 = 0.0, lambda2 = 0.0;  ///< the strategy at J_max
  Eigen::Vector2d W_u1 = Eigen::Vector2d::Zero(), W_u2 = Eigen::Vector2d::Zero();  ///< sole positions at J_max
};

/// kappa of (2): the DCM displacement at the push start equivalent to a unit impulse [m / (N s)], for a push at
/// push_lever = h_p / z_c times the CoM height.
double pushDisplacementPerImpulse(double omega, double mass, double push_duration, double push_lever = 1.0);

/// The bound with exactly n = 0, 1, 2 steps. Throws ConfigError on bad input (omega, mass, times, limits).
CaptureResult captureBound(const CaptureProblem& p, int steps);

/// The problem of a push at plan time t of `plan` (the walking plan of the run's config): DCM and support from
/// plan.sample(t); in single support the swing in progress is the first step (its planned lift-off and touchdown,
/// T bounds as the controller gives them to the adapter), in double support the next planned footstep; the second
/// step is the one after it (W_u*_planned, td1_planned, swing2_planned: the plan's). Standing (`standing`, t should
/// be in the initial double support): a recovery step of `recovery_foot` after recovery_double_support, swing
/// recovery_swing, then the other foot the same way.
CaptureProblem captureProblemAt(const planner::WalkingPlan& plan, double t, bool standing,
                                planner::Foot recovery_foot, const Eigen::Vector2d& W_dir, double mass,
                                double push_duration, const StepAdjustmentParams& sa);

}  // namespace dcmwalk::simplified
