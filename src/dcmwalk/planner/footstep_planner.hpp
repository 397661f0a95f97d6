// Unicycle footstep planner (paper Sec. III-A, after Dafarra et al. 2018).
//
// 1. A unicycle (x, y, theta) [m, m, rad] in W, started at the middle of the feet with their mean yaw, is driven
//    by a "person-following" controller: the point p_D = (x, y) + D (cos theta, sin theta) placed D ahead tracks
//    a reference point p_ref(t) (the same point of a reference unicycle driven by the command):
//        p_D_dot = p_ref_dot + K (p_ref - p_D),   [v; w] = M(theta)^-1 p_D_dot,
//        M(theta) = [cos -D sin; sin D cos]  (invertible for D != 0),
//    integrated with a midpoint rule at unicycle_dt.
//    Velocity mode: the reference unicycle moves with (v, yaw_rate) for `duration`; v < 0 walks backward
//    (|v| <= backward_speed_max), with the point placed D behind (D -> -D): ahead it would be an unstable lead
//    when reversing (heading error ~ exp(|v| t / D)), behind the heading error decays as exp(-|v| t / D).
//    Goal mode: turn towards the goal, drive to it, turn to the goal yaw (nominal_speed, nominal_yaw_rate).
// 2. Footsteps alternate left/right at +-step_width_nominal/2 laterally from the unicycle path. The impact time
//    of each step is the decision variable: candidates t_imp in [t_prev + T_min, t_prev + T_max] on the
//    unicycle_dt grid; a candidate is admissible if |p - p_stance| <= step_length_max (step_length_backward_max
//    when it lands behind the stance foot: negative x in the stance sole frame), its lateral distance in
//    the stance sole frame >= step_width_min (on the correct side) and |yaw - yaw_stance| <= step_yaw_max;
//    the admissible candidate minimizing
//        J = w_t ((T - T_nom) / T_nom)^2 + w_p ((L_max - L) / L_max)^2
//    is chosen (L_max the limit of that candidate). After the unicycle stops, the feet are brought side by side
//    at its final pose.
//    The unicycle heading theta is integrated, not wrapped: footstep yaws are continuous along the path (a walk
//    that turns round goes past +-pi); yaw differences are wrapped.
// Requests that cannot be met throw PlanError (or ConfigError for a NaN/inf) naming the command field.
#pragma once

#include <vector>

#include "dcmwalk/planner/planner_params.hpp"

namespace dcmwalk::planner {

/// One footstep: the foot, its pose in W once landed, lift-off and touchdown times [s].
/// From planFootsteps, t_touchdown is the unicycle impact time (t = 0 at the previous touchdown) and
/// t_liftoff is unset (NaN); WalkingPlan::footsteps() gives plan times.
struct Footstep {
  Foot foot = Foot::Left;
  FootPose pose;
  double t_liftoff = 0.0;
  double t_touchdown = 0.0;
};

struct UnicycleSample {
  double t, x, y, theta;  ///< [s], [m], [m], [rad] in W
};

/// Validates a command (finite fields, feasible speed and yaw rate); throws PlanError/ConfigError naming it.
void checkCommand(const PlannerParams& p, const WalkCommand& c);

/// Integrates the unicycle under the person-following controller from (x0, y0, theta0). One sample per
/// unicycle_dt, the last one at the end of the reference motion. Output size >= 1.
/// from_rest: a walk that starts from rest (the speed ramp's rise, planner.speed_ramp_time, speed_ramp.hpp).
void integrateUnicycle(const PlannerParams& p, double x0, double y0, double theta0, const WalkCommand& c,
                       std::vector<UnicycleSample>& out, bool from_rest = false);

/// Plans the footsteps from the feet `left`, `right` (both on the ground). `first_swing`: which foot moves
/// first (Left/Right), or -1 to choose it from the command (the foot on the turning side, else the right one).
/// The result ends with both feet side by side at the final unicycle pose (possibly empty when already there).
std::vector<Footstep> planFootsteps(const PlannerParams& p, const FootPose& left, const FootPose& right,
                                    const WalkCommand& c, int first_swing = -1, bool from_rest = false);

}  // namespace dcmwalk::planner
