// Speed ramp of a velocity command's reference unicycle (not in the paper; planner.speed_ramp_time, 0 = off).
//
// The reference of the person-following unicycle (footstep_planner.cpp) moves at the command's constant (v, w)
// from its first instant, so a walk from rest asks for its full speed at the first step. With a ramp time
// T_r > 0 the reference instead follows a trapezoid in time: from rest it rises linearly to (v, w) over T_r
// (only when planned from rest: a replan merges into a walk already under way), holds it, and at the end of the
// command falls linearly to rest over T_r. The linear ramps are staircases of kLevels constant levels
// (s_i = (i + 1/2) / kLevels of (v, w), each T_r / kLevels long), which the unicycle's segment integration is exact
// for and whose integral equals the linear ramp's. The distance v T and the turn w T of the command are kept:
// the constant part lasts T - T_r from rest (T - T_r / 2 in a replan), so the reference takes T_r (T_r / 2) longer.
// T_r is capped at the command's duration T.
// Measured, it does not help the top speed, so it is off: Table I (`dcmwalk benchmark --workers 2`, 10 m, nominal,
// seed 0, fast_gait) mpc+velocity / mpc+position / instantaneous+velocity / instantaneous+position 0.475 / 0.459 /
// 0.412 / 0.475 m/s without, 0.459 / 0.459 / 0.162 / 0.475 with T_r = 1.5 s (instantaneous+velocity fell at
// 0.225 m/s); the falls at 0.45 m/s of the earlier gait came 1-3 s later with T_r = 2 s, but came.
#pragma once

#include <algorithm>
#include <vector>

namespace dcmwalk::planner {

/// One constant-speed piece of the reference: speed v [m/s], yaw rate w [rad/s] for T [s].
struct SpeedLevel {
  double v, w, T;
};

inline constexpr int kSpeedRampLevels = 10;

/// Appends the pieces of a command (v, w) lasting T [s] with ramp time ramp_time [s] (<= 0: one piece).
inline void speedRampSegments(double ramp_time, double v, double w, double T, bool from_rest,
                              std::vector<SpeedLevel>& out) {
  const double Tr = std::min(ramp_time, T);
  if (!(Tr > 0.0)) {
    out.push_back({v, w, T});
    return;
  }
  const double h = Tr / kSpeedRampLevels;
  if (from_rest)
    for (int i = 0; i < kSpeedRampLevels; ++i) {
      const double s = (i + 0.5) / kSpeedRampLevels;
      out.push_back({s * v, s * w, h});
    }
  const double flat = from_rest ? T - Tr : T - 0.5 * Tr;
  if (flat > 0.0) out.push_back({v, w, flat});
  for (int i = kSpeedRampLevels - 1; i >= 0; --i) {
    const double s = (i + 0.5) / kSpeedRampLevels;
    out.push_back({s * v, s * w, h});
  }
}

}  // namespace dcmwalk::planner
