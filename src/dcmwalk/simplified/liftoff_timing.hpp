// Step timing: the next lift-off waits while the measured DCM is not capturable by the next stance foot (beyond
// the paper; issue 11's "step adjustment of position and timing", the timing half in double support).
//
// Law. In double support, on the last control tick before the planned lift-off of the next swing (step k), with
// xi the measured DCM, T the time from now to step k's planned touchdown and xi_td_nom the plan's DCM there, the
// capture test of the step adapter (step_adapter.hpp eq. 2) is evaluated for the next stance foot, as if the ZMP
// were on that foot from now on:
//     r_req = (tau xi - xi_td_nom) / (tau - 1),   tau = exp(omega T).
// If r_req lies in the next stance foot shrunk by zmp_margin, the foot lifts off as planned. Otherwise, while the
// DCM is inside the double-support polygon shrunk by dcm_margin (there the ZMP can still move it towards the
// stance foot: waiting cannot help a DCM beyond the polygon, which only a step catches), and the double support
// has been extended by less than delay_max, the lift-off is delayed by delay_step: the plan is regenerated from
// its own state now (planner::delayLiftoff: the same DCM, DCM velocity, CoM and feet, so no reference jumps) with
// the double support longer and every later phase shifted by the same time. The test is repeated on the new last
// tick. A walk whose DCM stays capturable at every lift-off never regenerates its plan.
// Two further reasons to wait (each off at 0; session 10, docs/pushes.md "Session 10: a lift-off that waits"):
// - capture_margin c_m: the measured DCM is less than c_m inside the next stance sole's inner edge (the edge on the
//   swing foot's side), measured across the sole: d_in = b_in - a_in' xi < c_m, with (a_in, b_in) the half-plane of
//   that edge (its outward normal the one nearest to the swing side's lateral axis). Like the capture test, it delays
//   only while the DCM is inside the double-support polygon shrunk by dcm_margin.
// - load_share s_L: the next stance foot carries less than s_L of the measured total normal force (F/T; given by the
//   caller, 1 when the sensors are not trusted): lifting the other foot would leave the robot on a foot that does not
//   yet hold it. This one waits whatever the DCM (delay_max bounds it).
//
// Units SI; points [m] in the world frame W (ground plane); times [s].
#pragma once

#include <Eigen/Core>
#include <string>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/planner/polygon.hpp"

namespace dcmwalk::simplified {

/// Config section "step_timing".
struct StepTimingParams {
  bool enabled = false;       ///< delay the next lift-off while the DCM is not capturable by the next stance foot
  double zmp_margin = 0.01;   ///< [m] the next stance foot shrunk by this in the capture test
  double dcm_margin = 0.0;    ///< [m] a delay only while the DCM is this far inside the double-support polygon
  double delay_step = 0.04;   ///< [s] one extension of the double support
  double delay_max = 0.3;     ///< [s] one double support is extended by at most this
  // 0.04 (= delay_step): with 0 (the test on the last tick only) the extended double support's DCM cubic spans one
  // delay_step from the lift-off state back to itself and its ZMP reference zigzags by 1.3-1.6 cm per tick
  // (mpc+position, 8 N s to the left in double support, seed 0); with 0.04 it moves as in a plain double support.
  double lead = 0.04;         ///< [s] the test runs when the lift-off is this close (at least one tick)
  /// Which part of the capture test counts: "lateral" (r_req moved along the stance sole's x axis onto its centre:
  /// only a DCM off sideways delays) or "both".
  std::string axes = "lateral";
  /// A delay only while r_req is off the stance sole towards the swing foot (axes lateral): a DCM beyond the stance
  /// sole's outer edge is not helped by the double support, whose extra support lies on the other side. Off by
  /// default: instantaneous+position's double support left (the delay in the push's own double support, the DCM
  /// going out over the next stance sole) needs it off (8.0 -> 7.0 N s with it, seeds 0-1); on in iCub's
  /// mpc+position (icub_v2_5.yaml, with the measurements).
  bool inward_only = false;
  double capture_margin = 0.0;  ///< [m] also wait while the DCM is less than this inside the next stance sole (0: off)
  double load_share = 0.0;      ///< also wait while the next stance foot carries less than this share (0: off)
  /// capture_margin and load_share only keep waiting a lift-off that the capture test has delayed already in this
  /// double support (so a walk whose capture test never fires never reads them); false: they delay on their own.
  bool hold_after_delay = true;
  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled,
           "Walking, double support: the next lift-off waits (the double support is extended and the plan shifted "
           "in time from its current state) while the measured DCM is not capturable by the next stance foot");
    v.num("zmp_margin", zmp_margin, "m", closed(0.0, 0.05),
          "The capture test's ZMP stays this far inside the next stance foot");
    v.num("dcm_margin", dcm_margin, "m", closed(-0.05, 0.1),
          "A delay only while the DCM is this far inside the double-support polygon (beyond it a step is needed)");
    v.num("delay_step", delay_step, "s", closed(0.01, 0.5), "One extension of the double support");
    v.num("delay_max", delay_max, "s", closed(0.0, 2.0), "One double support is extended by at most this");
    v.choice("axes", axes, {"lateral", "both"},
             "Which offset of the capture test's ZMP from the next stance foot delays: across the sole only (lateral) "
             "or in any direction (both)");
    v.flag("inward_only", inward_only,
           "With axes lateral: a delay only while the capture test's ZMP is off the next stance sole on the swing "
           "foot's side (the double support cannot bring back a DCM beyond the stance sole's outer edge)");
    v.num("capture_margin", capture_margin, "m", closed(0.0, 0.05),
          "Also wait while the measured DCM is less than this far inside the next stance sole's inner edge (the swing "
          "foot's side), across the sole, and inside the double-support polygon (0: no such test)");
    v.num("load_share", load_share, "", closed(0.0, 0.9),
          "Also wait while the next stance foot carries less than this share of the measured total normal force (F/T, "
          "both sensors trusted), whatever the DCM, up to delay_max (0: no such test)");
    v.flag("hold_after_delay", hold_after_delay,
           "capture_margin and load_share only keep waiting a lift-off the capture test has already delayed in this "
           "double support (false: they delay on their own)");
    v.num("lead", lead, "s", closed(0.0, 0.5),
          "The test runs on the first tick this close to the planned lift-off (at least the last tick before it); "
          "the extended double support's DCM is a cubic over lead + delay_step");
  }
};

struct LiftoffTimingIn {
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero();         ///< measured DCM [m]
  Eigen::Vector2d W_xi_td_nom = Eigen::Vector2d::Zero();  ///< the plan's DCM at the next touchdown [m]
  double T = 0.4;                  ///< [s] time from now to the next touchdown (> 0)
  planner::HalfPlanes next_stance;  ///< the next stance foot's rectangle in W
  Eigen::Vector2d W_c_stance = Eigen::Vector2d::Zero();  ///< its centre [m]
  double stance_yaw = 0.0;                               ///< its yaw [rad]
  bool swing_left = false;  ///< the foot that lifts next is the left one (on the stance sole's +y side)
  planner::HalfPlanes support;      ///< the double-support polygon in W
  double delayed = 0.0;            ///< [s] this double support's extension so far
  double stance_load_share = 1.0;  ///< the next stance foot's share of the measured total normal force (1: unknown)
};

struct LiftoffTimingOut {
  bool capturable = true;  ///< r_req in the shrunk next stance foot
  Eigen::Vector2d W_r_req = Eigen::Vector2d::Zero();  ///< [m]
  double stance_violation = 0.0;   ///< [m] distance of r_req outside the shrunk stance foot (<= 0 inside)
  double support_violation = 0.0;  ///< [m] distance of the DCM outside the polygon shrunk by dcm_margin
  double dcm_inside = 0.0;  ///< [m] the DCM's distance inside the next stance sole's inner edge (< 0 beyond it)
  bool margin_short = false;  ///< capture_margin > 0 and dcm_inside < capture_margin
  bool unloaded = false;      ///< load_share > 0 and stance_load_share < load_share
  bool delay = false;              ///< extend the double support by delay_step
};

/// The decision above (no allocation). Throws std::logic_error (DCMWALK_CHECK) on a non-positive or non-finite omega
/// or T: both are invariants of a checked config and plan.
LiftoffTimingOut liftoffTiming(const StepTimingParams& p, double omega, const LiftoffTimingIn& in);

}  // namespace dcmwalk::simplified
