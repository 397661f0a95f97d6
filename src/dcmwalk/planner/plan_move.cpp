// WalkingPlan::moveRigidly: the plan moved by a rigid motion of the ground plane (walking_plan.hpp).
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/planner/walking_plan.hpp"

namespace dcmwalk::planner {

void WalkingPlan::moveRigidly(const Eigen::Vector2d& W_t, double yaw) {
  const Eigen::Matrix2d R = rotZ(yaw).topLeftCorner<2, 2>();
  auto point = [&](Eigen::Vector2d& x) { x = R * x + W_t; };
  auto pose = [&](FootPose& f) {
    f.W_p.head<2>() = R * f.W_p.head<2>() + W_t;
    f.yaw += yaw;  // the plan's yaws are unwrapped: a shift keeps them continuous
  };
  // DCM and CoM of a segment: exponential xi = z + c e^..., cubic xi = a0 + a1 s + ..., constant xi = z,
  // CoM = xp + h e^...; z and a0 are points, c, a1..a3 and h directions.
  for (Segment& s : segs_) {
    if (s.kind == 1) {
      s.a.col(0) = R * s.a.col(0) + W_t;
      for (int i = 1; i < 4; ++i) s.a.col(i) = R * s.a.col(i);
    } else {
      point(s.z);
      if (s.kind == 0) s.c = R * s.c;
    }
    s.h = R * s.h;
    for (int i = 0; i < s.support.n; ++i) point(s.support.W_v[i]);
  }
  for (Footstep& f : steps_) pose(f.pose);
  for (FootPose& f : initial_) pose(f);
  for (auto& sw : swings_)
    for (Swing& s : sw) {
      pose(s.from);
      pose(s.to);
      s.p0.head<2>() = R * s.p0.head<2>() + W_t;  // a swing retargeted in flight: its state at ts
      s.v0.head<2>() = R * s.v0.head<2>();
      s.yaw0 += yaw;
    }
}

}  // namespace dcmwalk::planner
