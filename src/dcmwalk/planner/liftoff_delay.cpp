#include "dcmwalk/planner/liftoff_delay.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::planner {

WalkingPlan delayLiftoff(const WalkingPlan& cur, double t, double delay) {
  if (!(delay > 0.0) || !std::isfinite(delay))
    throw PlanError(expectedGot("step_timing: delay", "> 0 s", delay));
  t = std::clamp(t, 0.0, cur.duration());
  PlanSample smp;
  cur.sample(t, smp);
  const std::vector<Footstep>& steps = cur.footsteps();
  const int k = smp.step_index, n = static_cast<int>(steps.size());
  if (smp.phase != Phase::DoubleSupport || k < 0 || k >= n || !(steps[k].t_liftoff > t))
    throw PlanError(expectedGot("step_timing", "a time in a double support before a footstep",
                                "t = " + std::to_string(t) + " s"));
  const double r = cur.params().double_support_ratio;
  PlanStart st;
  st.left.W_p = smp.feet[0].W_p;
  st.left.yaw = smp.feet[0].yaw;
  st.right.W_p = smp.feet[1].W_p;
  st.right.yaw = smp.feet[1].yaw;
  st.W_xi = smp.W_xi;
  st.W_xi_dot = smp.W_xi_dot;
  st.W_p_com = smp.W_p_com;
  st.next_swing = static_cast<int>(steps[k].foot);
  st.first_ds_duration = steps[k].t_liftoff - t + delay;
  // buildFromSteps' convention: step j lasts T_j (t_touchdown cumulative), its double support r T_j (the first
  // one first_ds_duration instead) and its single support (1 - r) T_j. T_j from the single support, so that each
  // single support keeps its duration exactly.
  std::vector<Footstep> later;
  later.reserve(n - k);
  double cum = 0.0;
  for (int j = k; j < n; ++j) {
    Footstep s = steps[j];
    cum += (s.t_touchdown - s.t_liftoff) / (1.0 - r);
    s.t_touchdown = cum;
    s.t_liftoff = NAN;
    later.push_back(s);
  }
  return WalkingPlan::buildFromSteps(cur.params(), cur.foot(), st, later);
}

}  // namespace dcmwalk::planner
