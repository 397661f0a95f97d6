// A later lift-off in double support (step timing, simplified/liftoff_timing.hpp decides when).
#pragma once

#include "dcmwalk/planner/walking_plan.hpp"

namespace dcmwalk::planner {

/// The plan `current` from its time t (new plan time 0 = t) with the double support in progress extended by
/// `delay` [s] > 0: it starts from current's own DCM, DCM velocity, CoM and feet at t (no reference jumps: the
/// double support's DCM is the planner's cubic from that state, so the ZMP reference is continuous too), the next
/// lift-off comes `delay` later, and every later footstep keeps its pose, its single-support duration and the
/// double support before it, shifted by `delay` (the DCM of each single support is then current's, shifted).
/// Throws PlanError when t is not in a double support followed by a footstep, or delay is not positive.
WalkingPlan delayLiftoff(const WalkingPlan& current, double t, double delay);

}  // namespace dcmwalk::planner
