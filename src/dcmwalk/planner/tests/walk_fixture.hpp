// The walk the replanning tests start from (test_step_adjustment.cpp, test_liftoff_delay.cpp): the planner's
// defaults, feet 0.16 m apart at the origin, 5 s at 0.2 m/s.
#pragma once

#include "dcmwalk/planner/walking_plan.hpp"

namespace dcmwalk::planner::fixture {

inline FootPose pose(double x, double y) {
  FootPose p;
  p.W_p = Eigen::Vector3d(x, y, 0.0);
  return p;
}

inline WalkingPlan walk() {
  return planWalk(PlannerParams(), FootGeometry(), pose(0, 0.08), pose(0, -0.08), WalkCommand::velocity(0.2, 0.0, 5.0));
}

}  // namespace dcmwalk::planner::fixture
