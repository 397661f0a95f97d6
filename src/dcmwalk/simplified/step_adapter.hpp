// Online step adjustment on the LIP's DCM dynamics (beyond the paper: its Sec. V names push recovery as future
// work; the formulation follows the idea of the step adapters of Khadiv et al. 2016 and Shafiee, Romualdi et
// al. 2019: the next footstep position and the step time are the decision variables of a small QP on the DCM).
//
// Law. In single support with the ZMP held at a point r inside the stance foot, the DCM obeys
// xi_dot = omega (xi - r) (paper eq. 2), so at the touchdown T seconds ahead
//     xi_td = r + (xi - r) tau,        tau = exp(omega T)                                        (1)
// with xi the measured DCM now. The plan expects xi_td_nom at its touchdown, i.e. the DCM offset
// b_nom = xi_td_nom - u_nom from the nominal footstep u_nom (sole position).
//  - Capture test. The ZMP that brings xi to xi_td_nom at the nominal time is
//        r_req = (tau_nom xi - xi_td_nom) / (tau_nom - 1);                                       (2)
//    if r_req lies in the stance foot shrunk by zmp_margin, the DCM controller can do it: no adjustment
//    (the output is the nominal step, exactly).
//  - Otherwise r is r_req projected into the shrunk foot (the best the ankle can do) and
//        minimize   w_u |u - u_nom|^2 + w_tau (tau - tau_nom)^2 + w_b |b - b_nom|^2
//        over       u (2), tau, with b = r + (xi - r) tau - u        (eq. 1: b is the DCM offset at touchdown)
//        s.t.       u in the stance sole frame S: x in [-backward_max, forward_max],
//                   lateral y on the swing side in [width_min, width_max] (no leg crossing),
//                   tau in [exp(omega T_min), exp(omega T_max)] (minimum remaining / total swing time).
//    b eliminated, it is a strictly convex QP in (u_x^S, u_y^S, tau) with box bounds, solved exactly by
//    enumerating the 27 candidate active sets (each variable free, at its lower or at its upper bound): the
//    feasible candidate of least cost is the optimum. Fixed-size, no heap allocation.
//  - For the ideal LIP (the ZMP at r until the touchdown at T), the DCM at touchdown is u + b; when no bound is
//    active, w_b large makes b -> b_nom: the DCM offset of the plan is restored at the new foot.
//  - Swing leg (swing_leg_gain k [s^2], 0: off, the pure LIP above). The swing leg is not a point mass at the CoM:
//    its horizontal acceleration a_sw is a rate of centroidal angular momentum, and with the CoP held at r the CoM
//    accelerates by omega^2 (c - r) + omega^2 k a_sw (the centroidal moment pivot is r - k a_sw), so
//        xi_dot = omega (xi - r) + omega k a_sw,   xi_td = r + tau (xi - r + S),
//        S = omega k int_0^T exp(-omega s) a_sw(s) ds                                             (3)
//    with a_sw the acceleration of the retargeted swing (WalkingPlan: x, y a cubic from the swing's planned
//    position p0 and velocity v0 now to u with zero velocity at D = the end of its horizontal motion, then at
//    rest), in closed form S = omega k (alpha(D) (u - p0) + beta(D) v0), alpha = 6 E0 / D^2 - 12 E1 / D^3,
//    beta = -4 E0 / D + 6 E1 / D^2, E0 = int_0^D exp(-omega s) ds, E1 = int_0^D s exp(-omega s) ds. S depends on
//    u and T (through D): the QP above is solved with xi replaced by xi + S, S evaluated at the previous
//    solution, three times from (u_nom, T_nom) (dS/du = omega k alpha, about 0.1 for iCub: a contraction). The
//    capture test (2) stays the plan's LIP, so a walk that never adjusts is unchanged by k. Braking a foot that
//    flies outward (v0 towards u) slows the DCM (beta < 0); the displacement still ahead pushes it (alpha > 0).
//    Measured (iCub, mpc+position, nominal, seed 0, 6 N s push to the left 20 ms after the left lift-off, ground
//    truth from log.csv): over the 0.15 s from the last adjustment to the touchdown, the true CoM acceleration
//    minus omega^2 (c - true CoP) against the true swing sole's lateral acceleration: least squares k = 0.0045
//    s^2, correlation 0.98; the LIP on the true CoP predicts a DCM at touchdown of 0.100 m, the truth is 0.088 m,
//    the LIP plus that term 0.089 m.
//
// Units SI; points [m] in the world frame W (ground plane), the stance sole frame S (origin the stance sole,
// x along its yaw). Times [s].
#pragma once

#include <Eigen/Core>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/planner/planner_params.hpp"
#include "dcmwalk/planner/polygon.hpp"

namespace dcmwalk::simplified {

/// Config section "step_adjustment".
struct StepAdjustmentParams {
  // Off by default, on in the mpc+velocity and mpc+position architecture presets. Measured (iCub, nominal, 0.2 s
  // chest pushes, `dcmwalk pushes --seeds 2 --tol 5`, off/on on one build): mpc+velocity left in single support
  // 4 -> 6 N s (session 3); mpc+position single support left / right 2 -> 4 / 2 -> 3 N s, double support right
  // 8 -> 7, standing unchanged (16 N s sideways with the tip hold, controller/tip_hold.hpp); the instantaneous
  // architectures gain nothing in single support (instantaneous+velocity left 3 -> 2). What limits it: the feet
  // tip over an edge (4-13 deg of roll or pitch) before the adjusted step lands. Standing, its recovery steps change
  // no mpc+position result (11 / 11 / 16 / 16 N s forward / backward / left / right, on and off): a lateral push
  // tips the robot onto the foot that would have to step. Session 5 (docs/pushes.md, one build, seeds 0-1): on in
  // the instantaneous architectures it loses 0.5-2 N s in 7 of their 16 walking cells and gains none.
  bool enabled = false;             ///< adjust the swing in progress (walking) and take recovery steps (standing)
  double zmp_margin = 0.01;         ///< [m] the ZMP counted on stays this far inside the stance foot
  double forward_max = 0.25;        ///< [m] swing sole x in S, at most
  double backward_max = 0.15;       ///< [m] swing sole x in S, at least -backward_max
  double width_min = 0.14;          ///< [m] lateral distance of the feet in S, at least (no leg crossing)
  double width_max = 0.30;          ///< [m] lateral distance of the feet in S, at most
  double remaining_min = 0.15;      ///< [s] time from an adjustment to the touchdown, at least
  double swing_min = 0.30;          ///< [s] lift-off to touchdown, at least
  double delay_max = 0.10;          ///< [s] a touchdown may come at most this much later than planned
  double weight_position = 1.0;     ///< w_u [1/m^2]
  double weight_offset = 10.0;      ///< w_b [1/m^2]
  // 0.0003 (0.1 until session 8). The cost's scales: tau = exp(omega T) is about 4 mid-swing and moves by about
  // 1.4 for a touchdown 0.1 s sooner, so at 0.1 that cost as much as moving the foot 45 cm (w_u |du|^2) and the
  // touchdown time moved only when a reach bound stopped the foot; at 0.0003 as much as 2.5 cm. A push towards the
  // swing side is then caught by landing sooner before landing wider, as the LIP bound's optimum does (the earliest
  // touchdown, capture_bound.hpp): the DCM runs out less, the step is narrower and the next swing (the other foot,
  // which has to follow the wide step sideways and whose leg's lateral swing pushes the DCM back out) is shorter.
  // Measured (iCub, nominal, `dcmwalk pushes --arch mpc+position --arch mpc+velocity --phase single_support --phase
  // double_support --seeds 2`, one build, 0.1 -> 0.001 -> 0.0003 [-> 0.0001], N s forward / backward / left / right;
  // docs/pushes.md session 8): single support mpc+position 9.5 / 15.5 / 6.0 / 5.5 -> 10.0 / 15.0 / 10.0 / 6.5 ->
  // 10.0 / 14.5 / 13.0 / 6.0, mpc+velocity 11.0 / 13.5 / 9.0 / 7.0 -> 10.5 / 13.5 / 11.0 / 7.0 -> 11.0 / 13.5 /
  // 11.5 / 7.0; double support mpc+position 11.5 / 13.5 / 7.5 / 9.5 -> 11.0 / 13.0 / 8.0 / 10.5 -> 11.5 / 13.0 /
  // 8.0 / 11.0, mpc+velocity 13.0 / 17.0 / 7.0 / 9.5 -> 13.5 / 17.5 / 6.5 / 10.5 -> 13.5 / 17.0 / 6.5 / 10.5.
  // Plain walks never adjust (the capture test does not depend on the weights): logs byte-identical.
  double weight_time = 0.0003;      ///< w_tau [-]
  double replan_distance = 0.01;    ///< [m] the plan is regenerated when the footstep moves at least this much
  double replan_time = 0.02;        ///< [s] ... or the touchdown moves at least this much
  bool standing_recovery = true;    ///< standing: a recovery step when the DCM leaves the support polygon
  // 0.03: with 0, 40 N (8 N s) standing pushes that the ankles take triggered a recovery step and fell (forward:
  // mpc+position and instantaneous+position, backward: instantaneous+position, seed 0); with 0.03 all three stand.
  double standing_margin = 0.03;    ///< [m] recovery step when the DCM is this far outside the (shrunk) polygon
  /// Which DCM triggers and starts a recovery step: "estimate" (the estimator's, EstimatedState::W_xi, whose
  /// tilt correction assumes flat feet in double support) or "edge" (W_xi_edge: that correction paused while a
  /// foot's CoP is at its sole's edge, estimation.tilt_edge_margin; the whole estimate uses it from the recovery's
  /// start to its first touchdown; the step is placed for the DCM run-away with the ZMP at the polygon's edge and
  /// at the feet's current width; no swing of the recovery plan is adjusted). Measured (mpc+position, 13 N s
  /// forward standing, seed 0, ground truth from com_x_true): 0.05 s after the push's end the true DCM is 0.121 m,
  /// 1.4 cm beyond the toes (0.107 m), W_xi 0.088 m, W_xi_edge 0.119 m; the recovery plan starts as the push ends
  /// (2.19 s) instead of 0.64 s later (feet pitched 3.4 instead of 21 deg). It stays "estimate": the earlier step
  /// saves no standing push (`dcmwalk pushes --phase standing --jobs 2`, seeds 0-1, the four architectures: the
  /// same table either way, docs/pushes.md session 6): by the lift-off the feet have pitched 9-13 deg onto their
  /// toes and the stance foot loses its contact, or (10 N s, an earlier trigger) the step lands and the feet rock
  /// back onto their heels.
  std::string recovery_dcm = "estimate";
  /// [m] with recovery_dcm = edge: a recovery step when W_xi_edge is this far outside the polygon shrunk by
  /// zmp_margin (0.015: 5 mm beyond the soles' edge; at -0.02, 10 N s forward, which the ankles take, stepped and
  /// fell; at 0 and 0.015 11 N s does not step).
  double recovery_edge_margin = 0.015;
  /// The CoM a recovery plan starts from: the standing plan's (plan) or the estimate's (estimate; with
  /// recovery_dcm = edge shifted by W_xi_edge - W_xi; eq. 13's integrated CoM is reset to it too), so that eq. 13's
  /// CoM reference starts where the CoM is. Stays "plan": with recovery_plan = hold it saved no push either way
  /// (13 N s forward, mpc+position, seed 0: the feet flat at the start, then the stance foot pitched 9-14 deg in the
  /// swing; `dcmwalk pushes --phase standing`, mpc architectures, forward / backward, seeds 0-1: the same table).
  std::string recovery_com = "plan";
  /// The recovery plan's DCM: the planner's (replan: the backward recursion from the final stance, its first
  /// double support a cubic from the measured DCM, whatever ZMP that takes) or held (hold: the ZMP held in the
  /// support polygon through the double support, placed to bring the DCM over the stance foot's inner edge by the
  /// lift-off, then on the stance foot's point nearest the DCM through the swing; the step under the DCM that
  /// gives at touchdown, at least the feet's current width apart; at the touchdown the ZMP moves under the DCM).
  /// With replan the plan's first double support pulls the DCM 6 cm back in 0.1 s (its ZMP 0.28 m, beyond the toes;
  /// 13 N s forward, mpc+position, seed 0), its CoM reference lags the falling robot and eq. 13 tips the feet onto
  /// their toes. The MPC presets set hold (data/architectures/mpc_*.yaml, with the measurements).
  std::string recovery_plan = "replan";
  /// 2: the recovery foot, then the other beside it; 1: the robot stands on the stride. With hold, 2 steps saved
  /// one backward push fewer and one forward more (mpc+position standing 11.5 / 11.5 against 11.0 / 12.5 N s
  /// forward / backward; mpc+velocity 12.0 / 13.0 either way; the second swing lets the DCM run out sideways).
  int recovery_steps = 2;
  double recovery_double_support = 0.10;  ///< [s] double support before a recovery step
  double recovery_swing = 0.40;           ///< [s] swing duration of a recovery step
  /// [s] double support from a recovery step's last touchdown to rest (0: planner.final_double_support_duration)
  double recovery_final_double_support = 0.0;
  // On: at 17.5 N s sideways standing the step fired 0.56 s after the push and lifted the foot the robot was tipped
  // onto; with the guard the pushes table is unchanged and plain walks byte-identical (docs/pushes.md, session 5).
  bool recovery_keeps_loaded_foot = true;  ///< no recovery step lifts the foot the robot has tipped onto
  double swing_leg_gain = 0.0;  ///< [s^2] k of eq. (3): the swing leg's acceleration in the prediction (0: off)
  // Off by default; on in iCub's instantaneous+position and (session 9) instantaneous+velocity (its robot file, with
  // the measurements): there the forward, backward and inward retargets lose more cells than they save, the outward
  // ones catch a push towards the swing foot (single support left 6.5 -> 12.0 N s, docs/pushes.md session 8;
  // instantaneous+velocity 9.0 -> 12.5, session 9).
  bool outward_only = false;  ///< walking: only adjustments that move the swing foot outward (its side)
  // 90 by default (session 8's rule: any retarget with an outward part of at least replan_distance); 45 in iCub's
  // instantaneous+velocity (its robot file, with the measurements). Why: after a forward push in double support the
  // robot pitches back in the next swing, the DCM falls 3-5 cm behind its plan and the adapter moves the swing foot
  // 9 cm back and 4.5 cm out (instantaneous+velocity, 12.5 N s forward, seed 1, footsteps.csv); the outward part
  // passed the 90 deg gate, the backward step with it, and the robot fell at 7.67 s (it walks on without the
  // retarget). The push towards the swing foot is caught by a step 3.5 cm out and 3.0 cm back (landing 0.12 s
  // sooner; 12.5 N s to the left in single support, seed 0, footsteps.csv), inside 45 deg.
  double outward_cone_deg = 90.0;  ///< [deg] outward_only: the retarget within this angle of the outward direction
  // Off by default: delay_max then bounds each retarget's touchdown against the plan in force, and successive
  // retargets can add their delays up. On in iCub's mpc+velocity (its robot file, with the measurements; not in
  // mpc+position, where it lost a cell; docs/pushes.md, session 9 "double support left in the MPC architectures").
  // Why: after a push to the left in double support (mpc+velocity, 7 N s, seed 0) the DCM sits 4-17 mm inside the
  // ZMP the adapter holds on the left sole's edge, the right step is at width_min, and a later touchdown is the only
  // variable left that reduces the lateral offset residual (by that distance times the change of tau): six
  // retargets delayed the touchdown by 0.22 s in all, the DCM ran on forward meanwhile, the foot landed 24 cm ahead
  // of the left one and the robot fell; with the delays bounded in all it lands 0.09 s late, 16 cm ahead, and walks
  // on.
  bool delay_from_first_plan = false;  ///< delay_max counts from the swing's touchdown as planned at its lift-off
  // Off by default (session 12, docs/pushes.md "Session 12: double support left in the position architectures").
  // Why: after a push to the left in double support (mpc+position, 9.5 N s, seed 1, ground truth) the right step
  // sits at width_min and the DCM on the left sole's edge: the lateral residual is out of the step's reach, and the
  // QP trades a later touchdown for it (each retarget up to delay_max against the plan in force); meanwhile the DCM
  // runs on forward and the foot follows it: it landed 0.24 s late, 25 cm ahead of the left foot (0.12 planned),
  // the DCM then ended ahead of the double-support polygon's front-left edge, the step timing did not wait, and the
  // left step widened to 0.31 m and rolled.
  bool no_delay_at_width_min = false;  ///< a retarget at the no-crossing bound keeps its planned touchdown (no later)
  // Off by default, on in iCub's mpc_position (0.04 / -0.01, robot file, with the measurements; session 13,
  // docs/pushes.md "Session 13: double support left in mpc+position"). The DCM MPC in the double support after a
  // retargeted swing (WalkingController::holdSagittalZmp): while the measured DCM is more than hold_lateral_error [m]
  // from the plan's DCM sideways (heading frame), the MPC's ZMP r_0 is also bounded to h' r >= h' xi - hold_behind
  // (h the heading's unit vector, xi the measured DCM; the bound at most 5 mm inside the polygon's front, so the
  // polygon stays non-empty). Why: after a push to the left in double support (mpc+position, 10 N s) the right step
  // lands on time with the DCM 6-7 cm left of the plan's; the MPC put its ZMP on the trailing (left) sole's outer edge
  // 5-8 cm behind the DCM, which drove the DCM forward out of the double-support polygon through its front-left edge
  // before it came back sideways, and the step timing, which waits only inside that polygon, let the left foot lift.
  // Instantaneous controller: not read.
  double hold_lateral_error = 0.0;  ///< [m] the bound while the DCM is this far off the plan sideways (0: off)
  double hold_behind = 0.0;          ///< [m] the ZMP at most this far behind the measured DCM along the heading
  // Level landing (WalkingController::levelLanding, controller/level_landing.hpp; position-controlled IK only,
  // whether or not `enabled`). Measured on one build (iCub, nominal, `dcmwalk pushes --arch mpc+position --arch
  // instantaneous+position --phase single_support --phase double_support --seeds 2`, off -> on with deadband 0.3
  // deg, N s forward / backward / left / right; runs in docs/pushes.md, session 6): single support mpc+position
  // 3.5 / 8.0 / 4.5 / 2.5 -> 4.0 / 9.0 / 6.0 / 3.5, instantaneous+position 3.0 / 8.0 / 2.5 / 2.0 -> 3.5 / 8.5 /
  // 3.5 / 2.0; double support mpc+position 7.0 / 9.5 / 5.0 / 7.5 -> 7.0 / 9.0 / 5.5 / 9.0, instantaneous+position
  // 6.0 / 8.5 / 4.5 / 7.5 -> 6.5 / 9.0 / 4.5 / 8.0 (11 cells gain, one loses a bisection step). Plain walks (2 m
  // and 10 m at 0.2 m/s, seeds 0-1): mpc+position logs byte-identical (the stance tilt never passes 0.3 deg),
  // instantaneous+position changed in 3 of 4 below 0.01 mm in every error metric. With the deadband at 1 deg the
  // correction is 1 deg short and the 6 N s push to the left in double support (the case in levelLanding's
  // comment) still hovered 3.9 mm; at 0.5 deg the 6 N s single-support push to the left fell for seed 0.
  bool level_landing = true;                ///< the landing foot's reference undoes the stance foot's tilt
  double level_landing_deadband_deg = 0.3;  ///< [deg] stance tilts up to this are left alone
  double level_landing_max_deg = 6.0;       ///< [deg] the tilt undone, at most
  double level_landing_rate = 0.5;          ///< [rad/s] rate limit of the correction
  // Off: no net gain. Measured on one build (`dcmwalk pushes --arch mpc+velocity --arch instantaneous+velocity
  // --phase single_support --phase double_support --seeds 2`, off -> on, N s forward / backward / left / right;
  // runs/pushes_s6_velocity_ik_level_landing_off, _on): single support mpc+velocity 8.5 / 9.5 / 6.5 / 2.0 -> 9.5 /
  // 9.5 / 6.5 / 2.5, instantaneous+velocity 8.5 / 9.0 / 2.5 / 2.5 -> 9.0 / 9.0 / 4.5 / 2.5; double support
  // mpc+velocity 10.5 / 11.0 / 3.5 / 10.0 -> 10.5 / 10.5 / 3.5 / 9.5, instantaneous+velocity 10.0 / 9.5 / 3.0 /
  // 8.5 -> 9.5 / 8.5 / 3.0 / 8.0 (the velocity IK already sees the foot's height in the estimated world, 4.5 mm
  // of a true 5.9 mm hover at a 2.4 deg stance roll: the full tilt overcorrects it).
  bool level_landing_velocity_ik = false;   ///< also with the velocity-controlled IK
  // Only while the stance foot's measured CoP is this close to its sole's edge (estimation::copAtSoleEdge): a foot
  // with its CoP inside is flat, and its estimated tilt is the IMU's error. Without the gate, a 2 deg IMU bias step
  // at 4 s (test_faults.py, mpc+position, nominal, seed 0) tilted the landing foot by 1.7 deg and the robot fell at
  // 6.24 s; with it, it walks (seeds 0 and 1). The pushes it costs (`dcmwalk pushes --arch mpc+position --arch
  // instantaneous+position --phase single_support --phase double_support --seeds 2`, against the ungated values
  // above): double support right mpc+position 9.0 -> 8.0 N s; the other 15 cells unchanged.
  double level_landing_edge_margin = 0.01;  ///< [m]
  // A swing is adjusted only once its foot has let go of the robot: while the planned swing foot still carries more
  // than this share of the total normal force (both F/T sensors trusted), no adjustment (0: no such test). Why
  // (mpc+velocity, 10 N s to the right 20 ms into the double support, seed 0, log.csv): the push tips the robot
  // onto the right foot, the one that lifts next; at the planned lift-off it still carries the robot (true CoP
  // under it) and the adapter, seeing a DCM 2.6 cm short of the plan's, retargets the step outwards and installs a
  // plan whose DCM runs away from the stance foot's edge; the true CoP, still under the lifting foot, lags it, the
  // DCM controller drives the CoP to the stance foot's outer edge to catch up, and 13 adjustments later the foot
  // lands 14 cm wide with the DCM beyond it. Without adjustment the robot stands on the stance foot's inner edge and
  // walks on. Measured on one build (`dcmwalk pushes --arch mpc+velocity --arch mpc+position --phase single_support
  // --phase double_support`, seeds 0-1, N s forward / backward / left / right, 0 -> 0.2, with weight_time 0.0003):
  // single support mpc+velocity 11.0 / 13.5 / 11.5 / 7.0 -> 11.5 / 13.5 / 11.5 / 7.0, mpc+position 10.0 / 14.5 /
  // 13.0 / 6.0 -> 10.0 / 15.0 / 13.0 / 6.0; double support mpc+velocity 13.5 / 17.0 / 6.5 / 10.5 -> 13.5 / 16.0 /
  // 6.5 / 14.5, mpc+position 11.5 / 13.0 / 8.0 / 11.0 -> 11.0 / 13.0 / 8.0 / 11.5 (runs/pushes_s8_unloaded_off,
  // _on). Before weight_time 0.0003 (weight 0.1): double support right 9.5 -> 13.0 / 10.5 (mpc+velocity /
  // mpc+position); with 0.1 / 0.35 instead of 0.2, mpc+velocity double support backward 14.5 / 16.0 and right 13.0
  // / 12.5. Plain walks (2 m and 10 m at 0.2 m/s, both mpc architectures, seeds 0-1): no adjustment, log.csv
  // byte-identical. Talos (the same pushes, --robot talos): 4 cells gain 0.4-4.0 N s, 2 lose 1.8, all >= 15.5.
  double swing_unloaded_share = 0.2;  ///< [-] of the total normal force
  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled,
           "Online step adjustment: the swing in progress retargets when the DCM leaves the foot's capture region; "
           "standing, a push beyond the feet triggers recovery steps");
    v.num("zmp_margin", zmp_margin, "m", closed(0.0, 0.05), "The ZMP counted on stays this far inside the stance foot");
    v.num("forward_max", forward_max, "m", closed(0.0, 1.0), "Swing sole ahead of the stance sole, at most");
    v.num("backward_max", backward_max, "m", closed(0.0, 1.0), "Swing sole behind the stance sole, at most");
    v.num("width_min", width_min, "m", closed(0.0, 1.0), "Lateral distance of the feet, at least (no crossing)");
    v.num("width_max", width_max, "m", closed(0.0, 1.0), "Lateral distance of the feet, at most");
    v.num("remaining_min", remaining_min, "s", closed(0.02, 1.0), "Time from an adjustment to the touchdown, at least");
    v.num("swing_min", swing_min, "s", closed(0.05, 2.0), "Swing duration (lift-off to touchdown), at least");
    v.num("delay_max", delay_max, "s", closed(0.0, 1.0), "Largest delay of a touchdown");
    v.num("weight_position", weight_position, "1/m^2", open(0.0, 1e6), "Cost weight on the footstep displacement");
    v.num("weight_offset", weight_offset, "1/m^2", ge(0.0), "Cost weight on the DCM offset error at touchdown");
    v.num("weight_time", weight_time, "", open(0.0, 1e6), "Cost weight on tau = exp(omega T) - its nominal value");
    v.num("replan_distance", replan_distance, "m", closed(0.0, 1.0),
          "The plan is regenerated when the adapted footstep moves at least this much");
    v.num("replan_time", replan_time, "s", closed(0.0, 1.0),
          "... or when the adapted touchdown time moves at least this much");
    v.flag("standing_recovery", standing_recovery,
           "Standing: a recovery step when the DCM leaves the support polygon, then back to standing");
    v.num("standing_margin", standing_margin, "m", closed(-0.05, 0.2),
          "A recovery step when the DCM is this far outside the support polygon shrunk by zmp_margin");
    v.choice("recovery_dcm", recovery_dcm, {"estimate", "edge"},
             "DCM that triggers and starts a recovery step: the estimator's, or the edge-aware one (its tilt "
             "correction paused while a foot's CoP is at its sole's edge)");
    v.num("recovery_edge_margin", recovery_edge_margin, "m", closed(-0.05, 0.2),
          "recovery_dcm = edge: a recovery step when that DCM is this far outside the polygon shrunk by zmp_margin");
    v.choice("recovery_com", recovery_com, {"plan", "estimate"},
             "CoM a recovery plan starts from: the standing plan's, or the estimate's (with recovery_dcm = edge "
             "shifted as the edge-aware DCM is), so that eq. 13's CoM reference starts where the CoM is");
    v.choice("recovery_plan", recovery_plan, {"replan", "hold"},
             "Recovery plan's DCM: the planner's backward recursion (replan), or forward from the measured DCM with "
             "the ZMP held in the polygon through the double support (shifting the DCM over the stance foot) and "
             "on the stance foot through the swing (hold)");
    v.num("recovery_steps", recovery_steps, "", closed(1, 2),
          "Steps of a standing recovery: 2, the recovery foot then the other beside it; 1, the recovery foot "
          "only (the robot then stands on the stride)");
    v.num("recovery_double_support", recovery_double_support, "s", closed(0.02, 1.0),
          "Double support before a recovery step");
    v.num("recovery_swing", recovery_swing, "s", closed(0.1, 2.0), "Swing duration of a recovery step");
    v.num("recovery_final_double_support", recovery_final_double_support, "s", closed(0.0, 20.0),
          "Double support from a recovery step's last touchdown to rest: the time the DCM takes back to the middle of "
          "the feet (0: planner.final_double_support_duration)");
    v.flag("recovery_keeps_loaded_foot", recovery_keeps_loaded_foot,
           "No recovery step when the other foot carries less than tip_hold.trigger_share of the normal force "
           "(the robot tipped onto the foot that would step)");
    v.num("swing_leg_gain", swing_leg_gain, "s^2", closed(0.0, 0.05),
          "The retargeted swing leg's acceleration in the DCM prediction at touchdown: the centroidal moment pivot "
          "is the ZMP minus this gain times the swing sole's horizontal acceleration (step_adapter.hpp eq. 3); 0: "
          "the LIP alone");
    v.flag("outward_only", outward_only,
           "Walking: the swing retargets only when the adapter moves it outward, towards its own side, by at least "
           "replan_distance");
    v.num("outward_cone_deg", outward_cone_deg, "deg", closed(1.0, 90.0),
          "outward_only: a retarget goes ahead only when its displacement points within this angle of the outward "
          "lateral direction (in the stance sole's frame; 90: any with an outward part of at least replan_distance)");
    v.flag("delay_from_first_plan", delay_from_first_plan,
           "Walking: a retarget's touchdown comes at most delay_max after the swing's touchdown as planned when its "
           "single support began (off: after the touchdown of the plan in force, so that successive retargets can "
           "delay it by more than delay_max in all)");
    v.flag("no_delay_at_width_min", no_delay_at_width_min,
           "Walking: a retarget whose swing ends at the no-crossing bound (width_min) lands no later than the plan in "
           "force (the QP is solved again with the touchdown at most the planned one): a later touchdown then only "
           "buys a lateral DCM offset the step cannot take, and the step lengthens with the DCM's forward run");
    v.num("hold_lateral_error", hold_lateral_error, "m", closed(0.0, 0.5),
          "DCM MPC, the double support after a retargeted swing: while the measured DCM is more than this from the "
          "plan's sideways (heading frame), its ZMP is kept at most hold_behind behind the measured DCM along the "
          "heading (0: off)");
    v.num("hold_behind", hold_behind, "m", closed(-0.05, 0.2),
          "hold_lateral_error: the MPC's ZMP at most this far behind the measured DCM along the heading");
    v.flag("level_landing", level_landing,
           "Position-controlled IK, walking: the swing (then landing) foot's reference is rotated about the stance "
           "sole by the inverse of the stance foot's estimated tilt, so that a foot lands on the floor while the stance "
           "foot is rolled or pitched on an edge (applies whether or not step adjustment is enabled)");
    v.num("level_landing_deadband_deg", level_landing_deadband_deg, "deg", closed(0.0, 10.0),
          "Stance foot tilts up to this are left alone (the correction is the tilt beyond it)");
    v.num("level_landing_max_deg", level_landing_max_deg, "deg", closed(0.0, 20.0), "The tilt undone, at most");
    v.num("level_landing_rate", level_landing_rate, "rad/s", open(0.0, 100.0),
          "Rate limit of the correction's rotation (continuous references when the stance foot changes)");
    v.flag("level_landing_velocity_ik", level_landing_velocity_ik,
           "Level landing also with the velocity-controlled IK (wholebody.mode velocity)");
    v.num("level_landing_edge_margin", level_landing_edge_margin, "m", closed(0.0, 0.05),
          "The correction acts only while the stance foot's measured CoP is this close to its sole's edge (a foot "
          "with its CoP inside is flat: its estimated tilt is the IMU's error)");
    v.num("swing_unloaded_share", swing_unloaded_share, "", closed(0.0, 1.0),
          "Walking: no swing is adjusted while its foot still carries more than this share of the total normal "
          "force (measured, both F/T sensors trusted): a push tipped the robot onto it or it has not lifted yet "
          "(0: no such test)");
  }
  /// Cross-field conditions: width_min <= width_max. Throws ConfigError naming the fields.
  void check() const;
};

struct StepAdapterIn {
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero();         ///< measured DCM [m]
  Eigen::Vector2d W_xi_td_nom = Eigen::Vector2d::Zero();  ///< planned DCM at the planned touchdown [m]
  Eigen::Vector2d W_u_nom = Eigen::Vector2d::Zero();      ///< planned swing sole position at touchdown [m]
  Eigen::Vector2d W_p_stance = Eigen::Vector2d::Zero();   ///< stance sole position [m]
  double stance_yaw = 0.0;                                ///< [rad]
  bool swing_left = true;                                 ///< the swing foot is the left one (lands at +y in S)
  planner::HalfPlanes stance_foot;                        ///< the stance foot rectangle in W
  double T_nom = 0.3;            ///< [s] planned time to touchdown (> 0)
  double T_min = 0.15, T_max = 0.4;  ///< [s] bounds of the time to touchdown, 0 < T_min <= T_max
  // The swing in progress (eq. 3, used when swing_leg_gain > 0): its planned sole position and velocity now, the
  // time since its lift-off and the planner's swing_horizontal_ratio (the retargeted x, y motion ends at
  // D = min(T, max(ratio (elapsed + T) - elapsed, ratio T)) from now, as WalkingPlan's retargeted swing).
  Eigen::Vector2d W_p_swing = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d W_v_swing = Eigen::Vector2d::Zero();  ///< [m/s]
  double swing_elapsed = 0.0;                           ///< [s] >= 0
  double horizontal_ratio = 0.8;                        ///< (0, 1]
};

struct StepAdapterOut {
  bool capturable = true;  ///< r_req (eq. 2) inside the shrunk foot: the nominal step, no adjustment
  Eigen::Vector2d W_r_req = Eigen::Vector2d::Zero();  ///< eq. (2) [m]
  Eigen::Vector2d W_r = Eigen::Vector2d::Zero();      ///< the ZMP held until touchdown (r_req projected) [m]
  Eigen::Vector2d W_u = Eigen::Vector2d::Zero();      ///< footstep (swing sole at touchdown) [m]
  Eigen::Vector2d W_b = Eigen::Vector2d::Zero();      ///< DCM offset at touchdown xi_td - u [m]
  double T = 0.0;     ///< [s] time to touchdown
  double tau = 1.0;   ///< exp(omega T)
  double cost = 0.0;  ///< the QP's cost at the solution
  Eigen::Vector2d W_S = Eigen::Vector2d::Zero();  ///< eq. (3)'s swing-leg term at the solution [m] (0 when k = 0)
};

/// Eq. (3)'s S [m] for a swing from (p0, v0) now to u with zero velocity after D > 0 [s] (k [s^2], omega [1/s]).
Eigen::Vector2d swingLegShift(double omega, double k, double D, const Eigen::Vector2d& p0, const Eigen::Vector2d& v0,
                              const Eigen::Vector2d& u);

/// Exact minimizer of 1/2 x' H x + g' x over lo <= x <= hi (x in R^3, H symmetric positive definite) by
/// enumeration of the 27 active sets. Returns false when no candidate is feasible (lo > hi somewhere).
bool minimizeOverBox3(const Eigen::Matrix3d& H, const Eigen::Vector3d& g, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi, Eigen::Vector3d& x);

class StepAdapter {
 public:
  /// Validates (ConfigError naming "step_adjustment.<field>").
  void initialize(const StepAdjustmentParams& p, double omega);
  /// One solve. No heap allocation.
  const StepAdapterOut& solve(const StepAdapterIn& in);
  const StepAdapterOut& output() const { return out_; }
  const StepAdjustmentParams& params() const { return p_; }
  double omega() const { return omega_; }

 private:
  StepAdjustmentParams p_;
  double omega_ = 1.0;
  StepAdapterOut out_;
};

}  // namespace dcmwalk::simplified
