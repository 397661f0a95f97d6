// Whole-body QP control layer (paper Sec. III-C, eqs. 14-19): a velocity-level inverse kinematics.
//
// Decision variable nu = (W_pdot_B, W_omega_B, s_dot) (6+n x 1), world-aligned (see model/robot_model.hpp).
//   minimize   1/2 (v*_T - J_T nu)^T W_T (v*_T - J_T nu) + 1/2 (s_dot - s_dot*)^T Lambda (s_dot - s_dot*)   (14)
//   subject to J_LF nu = v*_LF,  J_RF nu = v*_RF,  J_C nu = v*_C                                           (16)
//              max(-s_dot_max, (s_min - s)/dt) <= s_dot <= min(s_dot_max, (s_max - s)/dt)                 (18)
// (the problem as a whole is eq. 19) with (J_T the angular rows of the torso frame Jacobian)
//   v*_T  = -K_T sk(W_R_T W_R_T*^T)^vee                                                                   (14)
//   s_dot* = -K_s (s - s_d)                                                                               (15)
//   v*_#F = [W_pdot*_#F - K_p e_p - K_i int e_p;  W_omega*_#F - K_o sk(W_R_#F W_R*_#F^T)^vee],
//           e_p = W_p_#F - W_p*_#F                                                                        (17)
//   v*_C  = W_xdot*_com - K_C (W_x_com - W_x*_com) - K_Ci int (W_x_com - W_x*_com)
// The joint position limits enter as velocity bounds that stop a joint at its limit within one tick.
//
// Optional centroidal angular momentum task (not in the paper; off by default, angular_momentum_weight = 0):
//   + 1/2 w_k (A_k nu - k*)^T D_k (A_k nu - k*),   k* = -K_k int_0^t k dt,   D_k = R_h diag(axes) R_h^T
// (axes = angular_momentum_axes in the heading frame: roll about forward, pitch about left, yaw; R_h = rotZ of
// WholeBodyIn::heading, the plan's heading), so that the task does not depend on where the world's x axis points:
// a robot walking along world y gets the weights of one walking along x (test_ik_move_world).
// with A_k the angular rows of the centroidal momentum matrix (model::centroidalMomentumMatrix, world-aligned,
// about the CoM), k = A_k nu the angular momentum of the QP solution [kg m^2/s] and its integral accumulated
// from the solutions (reset by reset()). The LIP of layer 2 assumes k = 0; the swing leg violates it and the
// task lets the arms and the trunk counter it.
// Hip strategy (not in the paper; off by default, angular_momentum_dcm_gain = 0): k* += k_h, a momentum the trunk
// and the arms build while the DCM error e = xi - xi* (WholeBodyIn::W_xi_error, estimate minus plan) exceeds a
// deadband d, so that the rate of change of k moves the centroidal moment pivot past the CoP by G e_d:
//   e_d = sign(e) max(|e| - d, 0) per axis,   k_h_dot = m g G (e_d,x ... about y; -e_d,y about x) - k_h / tau,
//   |k_h| <= k_max per axis,
// with e and k_h in the heading frame (e = R_h^T (xi - xi*), k* += R_h k_h; x forward, y left).
// Why the signs: with the CoM at height z, m c_ddot_x = m omega^2 (c_x - p_x) - k_y_dot / z, so a positive k_y_dot
// (the trunk pitching forward) decelerates a CoM the CoP on the toe can no longer; likewise k_x_dot for y with the
// opposite sign. G [-] is the CMP shift per metre of DCM error, tau [s] returns k_h to 0 when the error is gone.
// The factors of angular_momentum_axes weight it as the rest of the task (an axis with factor 0 has no hip
// strategy). Plain walks whose DCM error stays within d are untouched bit for bit. On in iCub's
// instantaneous+position (robot file, architectures:; measured there and in docs/pushes.md, session 7).
// Lateral hip strategy (session 8; off by default, angular_momentum_dcm_lateral_gain = 0): with G_lat > 0, G above
// drives the pitch axis (sagittal error e_x) alone and G_lat the roll axis (with G_lat = 0, G drives both, as
// before): k_h_dot,x = -m g G_lat e_d,y - k_h,x / tau. A push
// out to the right (e_y < 0) builds k_x > 0, the trunk rolling to the right, into the push: its reaction rolls the
// rest of the robot back over the stance foot and moves the CMP past the CoP on the foot's outer edge. Where the
// roll axis has no factor of its own (the position-controlled presets: a standing roll regularisation cost their
// plain walks, session 6) angular_momentum_dcm_lateral_weight f_lat gives it one while the strategy acts:
//   D_k,x = axes_x + f_lat min(1, |k_h,x| / (0.1 k_max)),
// ramped with k_h,x so that the weight neither jumps when it starts nor stays once k_h,x has decayed (below 1e-9
// kg m^2/s k_h,x is reset to 0 and the term is gone); the posture task then returns the trunk. A budget B
// (angular_momentum_dcm_lateral_budget, 0 = none) ends a burst early: once the solution's roll momentum, integrated
// since k_h,x left 0, reaches B (an inertia times an angle) k_h,x returns to 0 with a 0.03 s time constant, and the
// next burst waits for the error to come back within d (measured on iCub: a budget lost 0.5-1.5 N s, so none is
// set). The joint limits bound the burst as well: the QP stops a joint at its limit (18). How much it can give:
// rotating the trunk by theta (inertia I about the CoM) moves the DCM by at most I theta / (m z) (docs/pushes.md,
// "Lateral hip strategy"): on iCub 0.81 kg m^2 over the torso roll's 30 deg, 2.4 cm, 3.5 N s of chest push.
// A torso factor f_T (angular_momentum_dcm_lateral_torso_factor, session 9; 0 = none) adds
// w_T f_T min(1, |k_h,x| / (0.1 k_max)) to the torso task's roll (heading x) row while k_h,x is not 0: the torso frame
// (iCub's root_link, the pelvis) is held level, so the roll momentum comes from the trunk and the arms and not from
// the stance hip, which lifts the swing hip (on iCub a pelvis rolled 14 deg straightened the swing knee and the
// landing foot hovered; docs/pushes.md, session 9). Which error the walking controller passes while a plan runs:
// angular_momentum_dcm_lateral_walking (phases: as angular_momentum_dcm_phases; edge: only in single support with
// the desired ZMP or the measured CoP at the stance sole's outer edge, WalkingController::lateralEdgeError;
// cmp: for the MPC architectures, whose step adapter's replans reset the plan error, the desired ZMP's reach past
// the stance edge with angular_momentum_dcm_lateral_cmp_margin widening the MPC's and the step adapter's stance
// polygon, WalkingController::lateralCmpError; session 10, where two other replan-invariant triggers, the first
// plan's DCM and a LIP capture deficit, gained nothing and were removed; docs/pushes.md).
//
// Fallbacks (never a NaN to the joints): if the QP fails, the hard tasks are relaxed into soft ones of weight
// `relaxed_task_weight` (status relaxed, warning set); if that fails too, the same relaxed problem without its
// bounds is solved by a Cholesky factorisation and the joint velocities clipped to them (fallback =
// least_squares, ik_fallback.hpp; status least_squares, warning set); if that fails too, with fallback = hold, or
// when the input holds NaNs, the previous solution is held (status held, warning set): position mode continues the previous solution nu (base and
// joints) at 0.9 of its speed per held tick, velocity mode repeats the previous s_dot_cmd clipped to this
// tick's bounds.
//
// Delay prediction (velocity mode, predict_ticks p > 0; not in the paper): the QP's state is the measured one moved on
// by the previous solution, (W_H_B, s) <- integrate((W_H_B, s), nu_{k-1}, p dt) (model::integrate, the exact one
// of position mode), so that its task errors are those of the state the new command starts from on a plant with p
// ticks of actuation delay; the kinematics are then computed at that state (share_kinematics does not apply).
// The first tick after reset() has no solution to move on with and uses the measured state.
// predict_phases walking_double_support: the prediction only on the ticks the caller marks (WholeBodyIn::predict; the
// controller marks those where a plan runs with both feet in contact: not standing), the others evaluated at the
// measured state. Why (instantaneous+velocity, docs/pushes.md "Session 13: double support left in the instantaneous
// architectures"): the predictor's gain in the push out over the next stance foot (double support left) is its action
// in double support, and its action in single support costs the push out over the stance foot, which rolls on its
// edge (single support right, seeds 0-7 at 6.5-8.5 N s: 30 of 40 survived off, 14 on every tick, 21 in double support
// only, 32 with the edge-aware tilt correction as well). On a tick that switches it the QP's state moves by one tick
// of the last solution.
// Its loop (ikTaskLoopSpectralRadius below): a task of gain K (foot_kp, foot_ko, com_kp, torso_ko, posture_gain) on the
// kinematic plant, e_{k+1} = e_k + dt v_{k-n} (n ticks of actuation delay), v_k = -K (e_k + p dt v_{k-1}), has the
// characteristic polynomial (z - 1)(z + a p) z^n + a z with a = K dt. Its gain margins (on a = 0.3: K = 30 1/s at
// 100 Hz, the defaults of com_kp and foot_kp): n = 0, p = 0: 2/a (6.7); n = 1, p = 0: 1/a (3.3, the plant of `nominal`
// as the IK sees it without the predictor); n = 1, p = 1: 2/a again (6.7: the delay compensated exactly); n = 0, p = 1:
// 2/(3a) (2.2, the predictor on a plant without delay, `ideal`). WholeBodyParams::check refuses p = 1 with a task
// gain whose margin on the plant without delay is below 1 (K >= 2 / (3 dt)), naming the field.
// Off by default, on in iCub's mpc+velocity architecture on every tick (its robot file, with the measurements; in
// walking double support only with the edge-aware tilt correction it took instantaneous+velocity's double support left
// 8.0 -> 9.0 N s, but that correction falls under a 2 deg IMU bias step, so it is off there too; session 11's
// measurement, iCub, nominal, docs/pushes.md "Session 11: the path from the desired ZMP to the true CoP"):
// on, the plain walks' ZMP error RMS drops by a third in both velocity architectures (2 m: 2.9 -> 2.0 cm, 10 m: 3.5 ->
// 2.4 cm, seeds 0-1) and double support left goes 9.0 -> 10.5 / 8.0 -> 9.0 N s (mpc+velocity /
// instantaneous+velocity, seeds 0-3), but mpc+velocity's double support right falls from 14.5 to 10.5 N s (grid 10-15
// N s, seeds 0-3: 20 -> 7 of 24 survived; the plant without its delay gives the same 10.5), instantaneous+velocity's
// single support right from 7.5 to 6.5 (seeds 0-3), and mpc+velocity's standing recovery step without the hip
// strategy (backward 12-14 N s, seeds 0-3) from 11 to 7 of 20; Table I 0.553 -> 0.584 / 0.522 -> 0.553 m/s.
//
// Backends: "ours" (default) solves (19) by the active-set method of box_eq_qp.hpp, which exploits its structure
// (equalities (16), bounds (18) on s_dot only, few active) and verifies the KKT conditions; when it cannot (a
// factorisation fails, the active set does not settle, the check fails) the tick falls back to ProxQP (and to the
// relaxed problem as above). "proxqp" and "qpoases" solve (19) as a generic dense QP.
//
// Modes (paper Sec. III-C-1), one switch:
//   velocity: the QP is evaluated at the measured state; output joint velocities s_dot_cmd (s_des = s + s_dot dt).
//   position: the QP is evaluated at the integrated desired state (base and joints, initialised from the
//             measured state at the first tick or after reset()); nu is integrated exactly over dt on
//             R^3 x SO(3) x R^n; output s_des (n) [rad] and s_dot_cmd (n) [rad/s].
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/qp/qp_solver.hpp"
#include "dcmwalk/wholebody/box_eq_qp.hpp"
#include "dcmwalk/wholebody/ik_fallback.hpp"

namespace dcmwalk::wholebody {

struct WholeBodyParams {
  std::string mode = "position";  ///< position | velocity
  // Backend: measured with dcmwalk-bench-ik (iCub, 10-step walk, position mode), see bench/ik.cpp and the commit.
  std::string backend = "ours";   ///< ours | proxqp | qpoases
  double dt = 0.01;               ///< control period [s]
  double foot_kp = 30.0;          ///< K_p of the feet position [1/s]
  double foot_ki = 0.0;           ///< K_i of the feet position [1/s^2]
  double foot_ko = 30.0;          ///< K_o of the feet orientation [1/s]
  double com_kp = 30.0;           ///< K_C [1/s]
  double com_ki = 0.0;            ///< K_Ci [1/s^2]
  double torso_ko = 10.0;         ///< K_T of the torso orientation [1/s]
  // Torso weight and gain: measured on iCub at 0.2 m/s, the orientation task with weight 10 and gain 5 let the
  // IK roll/pitch the pelvis by +-7 deg each step (hip hiking is cheaper in joint-velocity norm), which made every
  // architecture fall within 4 steps; weight 100, gain 10 (with the pelvis as torso frame) keep it within 1-2 deg.
  double torso_weight = 100.0;    ///< W_T = torso_weight I_3 [s^2/rad^2] (cost weight)
  double posture_gain = 5.0;      ///< K_s = posture_gain I_n [1/s]
  double posture_weight = 1.0;    ///< Lambda = posture_weight I_n (times posture_weights[i] if given)
  std::vector<double> posture_weights;  ///< per-joint factor on Lambda (empty: the robot config's, else all 1)
  std::vector<double> posture_deg;      ///< s_d per joint [deg] (empty: the robot's home posture)
  std::string torso_frame;              ///< torso task frame ("" = the robot config's torso_frame)
  double base_regularization = 1e-6;    ///< weight on |nu_base|^2 keeping H positive definite
  double relaxed_task_weight = 1e4;     ///< weight of the hard tasks when relaxed after a failed solve
  std::string fallback = "least_squares";  ///< least_squares | hold: when no QP solves (ik_fallback.hpp)
  double angular_momentum_weight = 0.0;  ///< w_k [s^2/(kg^2 m^4)] (0: task off)
  std::vector<double> angular_momentum_axes = {1.0, 1.0, 1.0};  ///< D_k diagonal (heading x, y, z)
  double angular_momentum_gain = 0.0;   ///< K_k on the integral of k [1/s] (0: k* = 0)
  double angular_momentum_dcm_gain = 0.0;      ///< G of the hip strategy [-] (0: off)
  double angular_momentum_dcm_deadband = 0.02;  ///< d [m]
  double angular_momentum_dcm_decay = 0.3;      ///< tau [s]
  double angular_momentum_dcm_max = 3.0;        ///< k_max [kg m^2/s] per axis
  /// When the hip strategy acts (the controller sets WholeBodyIn::W_xi_error): always (walking and standing, on the
  /// estimate's DCM), or standing only (on the edge-aware DCM, EstimatedState::W_xi_edge; the error is zero while a
  /// plan runs, standing recovery plans included, so its momentum decays then).
  std::string angular_momentum_dcm_phases = "always";
  double angular_momentum_dcm_lateral_gain = 0.0;    ///< G_lat of the roll hip strategy [-] (0: off)
  double angular_momentum_dcm_lateral_weight = 0.0;  ///< f_lat, roll factor added while it acts [-]
  double angular_momentum_dcm_lateral_budget = 0.0;  ///< B, roll momentum integral per burst [kg m^2] (0: none)
  double angular_momentum_dcm_lateral_torso_factor = 0.0;  ///< f_T, torso task roll factor while it acts [-]
  /// While a plan runs, which lateral error the lateral hip strategy gets (read by the walking controller):
  /// "phases" as angular_momentum_dcm_phases says; "edge" only in single support while the desired ZMP or the
  /// measured CoP is at or beyond the stance sole's outer edge and the error points out over that edge (session 9,
  /// docs/pushes.md); "cmp" on the desired ZMP's reach past the stance sole's outer edge, which
  /// angular_momentum_dcm_lateral_cmp_margin lets the MPC and the step adapter plan (session 10).
  std::string angular_momentum_dcm_lateral_walking = "phases";
  /// With edge or cmp: in double support too, while the DCM is beyond the support polygon's outer edge sideways
  /// (WalkingController::lateralDoubleSupportError; session 10).
  bool angular_momentum_dcm_lateral_double_support = false;
  double angular_momentum_dcm_lateral_capture_lead = 0.0;  ///< [m] added to a cmp error (walking)
  /// [m] single support: the MPC's and step adapter's stance polygon this far beyond the outer edge (read by the
  /// walking controller, WalkingController::widenForHip; 0: none)
  double angular_momentum_dcm_lateral_cmp_margin = 0.0;
  bool angular_momentum_dcm_lateral_cmp_outward = false;  ///< the margin only while the DCM is outward of the sole
  /// [rad/s] once the lateral hip strategy has acted (its roll momentum not 0), the posture task's velocity
  /// K_s (s_d - s) of the joints that move neither sole (the trunk, the arms) is clipped to this, until none of
  /// them is clipped any more with the strategy's momentum back at 0: the trunk returns from its roll no faster than
  /// this, so the momentum it hands back comes slowly (session 12, docs/pushes.md; 0: off).
  double angular_momentum_dcm_lateral_return_rate = 0.0;
  int max_iter = 1000;                  ///< QP iteration cap
  double eps_abs = 1e-9;                ///< QP absolute tolerance
  /// Velocity mode: the kinematics at the measured configuration are taken from the estimator's pass at the
  /// identity base (WholeBodyIn::B_kinematics, moved rigidly to the measured base: model::updateFromIdentityBase)
  /// instead of a forward pass of their own; the same values to rounding (tested to 1e-12).
  bool share_kinematics = true;
  /// Velocity mode: the QP is evaluated at the measured state moved on by the last solution nu over this many
  /// ticks (0: at the measured state), a Smith predictor of the actuation delay: a command computed at tick k
  /// starts to act one tick later on a plant with a one-tick delay (`nominal`, `harsh`), from the state the
  /// previous command has moved it to by then (0 or 1). See "Delay prediction" in the header.
  int predict_ticks = 0;
  /// Where the predictor acts (with predict_ticks > 0): "always", or "walking_double_support" (only on the ticks the
  /// caller marks with WholeBodyIn::predict: the controller marks those where a plan runs with both feet in contact;
  /// the other ticks are evaluated at the measured state). See "Delay prediction" in the header.
  std::string predict_phases = "always";

  template <class V>
  void visit(V& v) {
    v.choice("mode", mode, {"position", "velocity"}, "Position- or velocity-controlled robot (paper Sec. III-C-1)");
    v.choice("backend", backend, {"ours", "proxqp", "qpoases"},
             "QP solver (ours: structured active set with a ProxQP fallback)");
    v.num("dt", dt, "s", gt(0.0), "Control period");
    v.num("foot_kp", foot_kp, "1/s", ge(0.0), "Feet position gain K_p");
    v.num("foot_ki", foot_ki, "1/s^2", ge(0.0), "Feet position integral gain K_i");
    v.num("foot_ko", foot_ko, "1/s", ge(0.0), "Feet orientation gain K_o");
    v.num("com_kp", com_kp, "1/s", ge(0.0), "CoM position gain K_C");
    v.num("com_ki", com_ki, "1/s^2", ge(0.0), "CoM integral gain");
    v.num("torso_ko", torso_ko, "1/s", ge(0.0), "Torso orientation gain K_T");
    v.num("torso_weight", torso_weight, "s^2/rad^2", ge(0.0), "Torso task weight");
    v.num("posture_gain", posture_gain, "1/s", ge(0.0), "Postural gain K_s");
    v.num("posture_weight", posture_weight, "s^2/rad^2", gt(0.0), "Postural task weight Lambda");
    v.nums("posture_weights", posture_weights, "-", ge(0.0), "Per-joint factors on Lambda (empty: robot.posture_weights, else 1)");
    v.nums("posture_deg", posture_deg, "deg", anyValue(), "Postural reference s_d (empty: robot home posture)");
    v.text("torso_frame", torso_frame, "Torso task frame (empty: robot.torso_frame)");
    v.num("base_regularization", base_regularization, "-", gt(0.0), "Regularisation of the base velocity");
    v.num("relaxed_task_weight", relaxed_task_weight, "-", gt(0.0), "Weight of hard tasks once relaxed");
    v.choice("fallback", fallback, {"least_squares", "hold"},
             "When no QP solves: least_squares (the relaxed tasks without bounds, velocities clipped) or hold "
             "(the previous solution continued)");
    v.num("angular_momentum_weight", angular_momentum_weight, "s^2/(kg^2 m^4)", ge(0.0),
          "Weight of the centroidal angular momentum task (0: off)");
    v.nums("angular_momentum_axes", angular_momentum_axes, "-", ge(0.0),
           "Per-axis factors of the angular momentum task in the heading frame (roll about forward, pitch about "
           "left, yaw; 3 values)");
    v.num("angular_momentum_gain", angular_momentum_gain, "1/s", ge(0.0),
          "Gain on the integrated angular momentum: k* = -K int k dt (0: k* = 0)");
    v.num("angular_momentum_dcm_gain", angular_momentum_dcm_gain, "-", closed(0.0, 10.0),
          "Hip strategy: the angular momentum reference builds while the DCM error exceeds "
          "angular_momentum_dcm_deadband, moving the centroidal moment pivot by this gain times the excess (0: off)");
    v.num("angular_momentum_dcm_deadband", angular_momentum_dcm_deadband, "m", closed(0.0, 0.5),
          "Hip strategy: DCM error (per axis) below which it does not act");
    v.num("angular_momentum_dcm_decay", angular_momentum_dcm_decay, "s", closed(0.01, 10.0),
          "Hip strategy: time constant of the return of its momentum to 0");
    v.num("angular_momentum_dcm_max", angular_momentum_dcm_max, "kg m^2/s", ge(0.0),
          "Hip strategy: largest momentum per axis");
    v.choice("angular_momentum_dcm_phases", angular_momentum_dcm_phases, {"always", "standing"},
             "Hip strategy: when it acts: walking and standing on the estimate's DCM (always), or only while "
             "standing, on the edge-aware DCM, its momentum decaying while a plan runs (standing)");
    v.num("angular_momentum_dcm_lateral_gain", angular_momentum_dcm_lateral_gain, "-", closed(0.0, 10.0),
          "Lateral hip strategy: as angular_momentum_dcm_gain for the lateral (heading y) DCM error, which builds "
          "roll (heading x) momentum (0: off, angular_momentum_dcm_gain drives both axes; > 0: that gain drives "
          "the pitch axis alone)");
    v.num("angular_momentum_dcm_lateral_weight", angular_momentum_dcm_lateral_weight, "-", ge(0.0),
          "Lateral hip strategy: factor added to the roll axis of angular_momentum_axes while its momentum is "
          "not 0, ramped with it (0: the roll axis keeps its factor; where that is 0 the strategy has no effect)");
    v.num("angular_momentum_dcm_lateral_budget", angular_momentum_dcm_lateral_budget, "kg m^2", ge(0.0),
          "Lateral hip strategy: once the roll momentum of the solution integrates to this (inertia times angle) "
          "since a burst began, its momentum returns to 0 within 0.1 s and it acts again only once the error is "
          "back within the deadband (0: no budget)");
    v.num("angular_momentum_dcm_lateral_torso_factor", angular_momentum_dcm_lateral_torso_factor, "-", ge(0.0),
          "Lateral hip strategy: factor of torso_weight added to the torso task's roll (heading x) row while its "
          "momentum is not 0, ramped as angular_momentum_dcm_lateral_weight (0: none): the torso frame (iCub's "
          "pelvis) kept level, so that the trunk and the arms give the roll momentum and the swing leg still "
          "reaches the floor");
    v.choice("angular_momentum_dcm_lateral_walking", angular_momentum_dcm_lateral_walking,
             {"phases", "edge", "cmp"},
             "Lateral hip strategy while a plan runs: on the lateral error angular_momentum_dcm_phases gives "
             "(phases), or on the estimate's lateral DCM error only in single support while the desired ZMP or the "
             "measured CoP is within 5 mm of the stance sole's outer edge or beyond it and the error points out "
             "over that edge, zero otherwise so that its momentum decays (edge); or on the desired ZMP's reach beyond the stance sole's outer edge, which "
             "angular_momentum_dcm_lateral_cmp_margin lets the MPC and the step adapter plan (cmp)");
    v.flag("angular_momentum_dcm_lateral_double_support", angular_momentum_dcm_lateral_double_support,
           "Lateral hip strategy with walking edge or cmp: in double support too, while the DCM is beyond the support "
           "polygon's outer edge sideways (edge: the plan error pointing out; cmp: the desired ZMP's reach beyond "
           "it, the margin widening the MPC's polygon there)");
    v.num("angular_momentum_dcm_lateral_capture_lead", angular_momentum_dcm_lateral_capture_lead, "m",
          closed(0.0, 0.1),
          "Lateral hip strategy with walking cmp: added to a positive desired-ZMP reach "
          "before the deadband (at the deadband the strategy acts from the first mm; 0: only past the deadband)");
    v.num("angular_momentum_dcm_lateral_cmp_margin", angular_momentum_dcm_lateral_cmp_margin, "m", closed(0.0, 0.05),
          "Lateral hip strategy with walking edge or cmp: in single support the stance polygon of "
          "the DCM MPC and of the step adapter reaches this far beyond the stance sole's outer edge, the offset of "
          "the centroidal moment pivot the strategy is counted on for (0: none)");
    v.flag("angular_momentum_dcm_lateral_cmp_outward", angular_momentum_dcm_lateral_cmp_outward,
           "Lateral hip strategy: angular_momentum_dcm_lateral_cmp_margin only while the estimated DCM is outward of "
           "the stance sole's origin (along its outward axis)");
    v.num("angular_momentum_dcm_lateral_return_rate", angular_momentum_dcm_lateral_return_rate, "rad/s", ge(0.0),
          "Lateral hip strategy: once it has acted, the posture task's joint velocity of the joints that move neither "
          "sole (trunk, arms) is clipped to this until none is clipped with its momentum back at 0, so that the trunk "
          "returns from its roll slowly (0: off)");
    v.num("max_iter", max_iter, "-", ge(1.0), "QP iteration cap");
    v.num("eps_abs", eps_abs, "-", gt(0.0), "QP absolute tolerance");
    v.flag("share_kinematics", share_kinematics,
           "Velocity mode: reuse the estimator's kinematics pass (moved to the measured base) instead of a new one");
    v.num("predict_ticks", predict_ticks, "-", closed(0, 1),
          "Velocity mode: evaluate the QP at the measured state moved on by the last solution over this many ticks "
          "(a predictor of the actuation delay; 0: at the measured state)");
    v.choice("predict_phases", predict_phases, {"always", "walking_double_support"},
             "Velocity mode, predict_ticks > 0: the predictor acts on every tick (always) or only while a plan runs "
             "with both feet in contact (walking_double_support; the other ticks are evaluated at the measured "
             "state)");
  }
  void check() const;
  /// Checks that need the robot: posture sizes, torso frame. Throws ConfigError naming "wholebody.<field>".
  void check(const model::RobotModel& m) const;
};

/// Spectral radius of a velocity-IK task loop on the kinematic plant (header, "Delay prediction"): gain [1/s] K >= 0,
/// dt [s] > 0, delay_ticks n in [0, 8], predict_ticks p in {0, 1}.
double ikTaskLoopSpectralRadius(double gain, double dt, int delay_ticks, int predict_ticks);
/// The largest factor m on the gain for which that loop is stable (radius < 1), searched in [0, 100] to 1e-6
/// relative.
double ikTaskLoopGainMargin(double gain, double dt, int delay_ticks, int predict_ticks);

struct WholeBodyIn {
  // Measured state.
  model::Pose W_H_B;                                  ///< base pose
  model::Vector6d W_v_B = model::Vector6d::Zero();    ///< base velocity (world-aligned) [m/s, rad/s]
  Eigen::VectorXd s;                                  ///< (n) joint positions [rad]
  Eigen::VectorXd s_dot;                              ///< (n) joint velocities [rad/s]
  // References.
  model::Pose W_H_L_ref, W_H_R_ref;                   ///< left / right sole poses
  model::Vector6d W_v_L_ref = model::Vector6d::Zero(); ///< left sole velocity (W_pdot, W_omega)
  model::Vector6d W_v_R_ref = model::Vector6d::Zero(); ///< right sole velocity
  Eigen::Vector3d W_p_com_ref = Eigen::Vector3d::Zero();  ///< x* (incl. the CoM height) [m]
  Eigen::Vector3d W_v_com_ref = Eigen::Vector3d::Zero();  ///< xdot* from layer 2 [m/s]
  Eigen::Matrix3d W_R_T_ref = Eigen::Matrix3d::Identity(); ///< torso orientation reference
  Eigen::Vector2d W_xi_error = Eigen::Vector2d::Zero();   ///< DCM estimate minus plan (hip strategy) [m]
  /// Yaw of the heading frame (x forward, y left, z up) [rad]: the angular momentum task's axes and the hip
  /// strategies' components are taken in it (the controller passes its plan's continuous heading).
  double heading = 0.0;
  /// Optional (velocity mode, share_kinematics): a kinematics pass at the identity base and joint positions s,
  /// valid until advance() returns (the estimator's, StateEstimator::kinematics()); null: the IK makes its own.
  const model::RobotData* B_kinematics = nullptr;
  /// With predict_ticks > 0 and predict_phases walking_double_support: the delay predictor acts on this tick (false:
  /// the QP is evaluated at the measured state). Ignored with predict_phases always.
  bool predict = true;
};

enum class IkStatus { ok, relaxed, held, not_initialized, least_squares };
const char* toString(IkStatus s);

struct WholeBodyOut {
  Eigen::VectorXd s_dot_cmd;  ///< (n) joint velocity command [rad/s]
  Eigen::VectorXd s_des;      ///< (n) desired joint positions [rad] (position mode: integrated)
  model::Pose W_H_B_des;      ///< desired (integrated) base pose; velocity mode: measured + nu dt
  Eigen::VectorXd nu;         ///< (6+n) QP solution used
  IkStatus status = IkStatus::not_initialized;
  bool warning = false;       ///< relaxed or held this tick
  bool hard_relaxed = false;  ///< hard tasks were relaxed
  bool held = false;          ///< previous solution held
  bool least_squares = false; ///< no QP solved; the least-squares fallback did (ik_fallback.hpp)
  int qp_iterations = 0;
  int active_bounds = 0;      ///< joint velocity bounds active in the solution (backend ours; else -1)
  bool kinematics_shared = false;  ///< this tick's kinematics came from WholeBodyIn::B_kinematics
  bool qp_fallback = false;   ///< backend ours could not solve this tick; ProxQP did
  qp::QpStatus qp_status = qp::QpStatus::not_setup;
  Eigen::Vector3d W_k_com = Eigen::Vector3d::Zero();  ///< A_k nu of the solution [kg m^2/s] (task on only)
  Eigen::Vector3d W_k_hip = Eigen::Vector3d::Zero();  ///< the hip strategy's part of k* [kg m^2/s]
};

class WholeBodyIk {
 public:
  WholeBodyIk();
  ~WholeBodyIk();
  /// Validates params against the model and allocates everything. Keeps a reference to `model`.
  void initialize(const WholeBodyParams& params, const model::RobotModel& model);
  /// Copies the input (no allocation). Throws ConfigError on wrong sizes.
  void setInput(const WholeBodyIn& in);
  /// One tick: model update, tasks, QP update and solve, integration. No heap allocation in our code.
  IkStatus advance();
  const WholeBodyOut& output() const { return out_; }
  /// The joints that move neither sole (1; angular_momentum_dcm_lateral_return_rate clips their posture return).
  const Eigen::VectorXi& upperBodyJoints() const { return upper_; }
  /// Position mode: the next advance() restarts the integrated state from the measured one.
  void reset();
  /// Position mode: moves the integrated state's world by the rigid motion T (W' = T W): the desired base pose
  /// becomes T W_H_B_des, the joints are kept (so the joint command does not jump) and the world-aligned
  /// vectors (previous solution, error integrals) are rotated. The caller moves the references by the same T
  /// (WalkingController's re-anchoring on the measured stance foot). Velocity mode (the state is the measured
  /// one) and before the first tick: a no-op. No heap allocation.
  void moveWorld(const model::Pose& T);
  /// Fault injection: the QP solves of the next `ticks` advance() calls are reported failed (status failed), so
  /// that the fallbacks run as on a real failure (relaxed hard tasks, then the previous solution held).
  void injectSolverFailures(int ticks) { inject_failures_ = ticks; }
  /// The time step of the next advance() [s] (> 0; params.dt until set): the time since the last tick, for the
  /// integrals and the position-mode integration, and the step of the joint position limits (18).
  void setPeriod(double dt) { dt_ = dt; }
  /// The first part of advance(): model update at the evaluation state, tasks, QP filled in place.
  void prepare();
  const WholeBodyParams& params() const { return params_; }
  /// The state at which the last QP was evaluated (measured or integrated desired).
  const model::Pose& evalBasePose() const { return W_H_B_eval_; }
  const Eigen::VectorXd& evalJoints() const { return s_eval_; }
  /// The QP (19) of the last prepare(): H, g, A = [J_LF; J_RF; J_C], b, C = [0 I], l, u (for tests and export).
  const qp::QpProblem& qpProblem() const { return qp_->problem(); }

 private:
  void solveAndPost();
  /// prepare()'s hip strategies (qp_ik.cpp): k_h into k*, the lateral burst's roll factor into `axes` and its torso
  /// roll row into `p`.
  void hipStrategy(Eigen::Vector3d& axes, qp::QpProblem& p);
  WholeBodyParams params_;
  const model::RobotModel* model_ = nullptr;
  std::unique_ptr<model::RobotData> data_;
  std::unique_ptr<qp::QpSolver> qp_, qp_relaxed_;
  BoxEqQp box_;
  LeastSquaresFallback ls_;
  bool ours_ = false, ls_on_ = true;
  WholeBodyIn in_;
  WholeBodyOut out_;
  bool velocity_mode_ = false;
  bool predict_gated_ = false;  ///< predict_phases walking_double_support: the predictor acts only where in_.predict
  bool have_state_ = false;
  bool have_prev_nu_ = false;  ///< prev_nu_ is a solution since the last reset (predict_ticks)
  bool input_ok_ = false;
  int inject_failures_ = 0;
  double dt_ = 0.01;
  int n_ = 0, nv_ = 0;
  int torso_frame_ = -1;
  model::Pose W_H_B_eval_;
  Eigen::VectorXd s_eval_, s_d_, lambda_, lo_, hi_, prev_sdot_, prev_nu_;
  Eigen::MatrixXd J_L_, J_R_, J_T_, J_C_, A_;
  Eigen::VectorXd b_;
  Eigen::Vector3d v_T_;
  Eigen::Vector3d int_L_, int_R_, int_C_;
  Eigen::MatrixXd A_G_, DA_k_;  // (6 x nv) centroidal momentum matrix, (3 x nv) D_k A_k
  Eigen::Matrix3d R_h_ = Eigen::Matrix3d::Identity(), D_k_ = Eigen::Matrix3d::Identity();  // R_h, D_k
  Eigen::RowVectorXd J_roll_;  // (nv) the torso's angular velocity row about the heading's x axis
  Eigen::Vector3d int_k_ = Eigen::Vector3d::Zero(), k_ref_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d k_hip_ = Eigen::Vector3d::Zero();  ///< hip strategy's momentum k_h, heading frame [kg m^2/s]
  double lat_q_ = 0.0;       ///< the lateral burst's integral of the solution's roll momentum [kg m^2]
  bool lat_spent_ = false;   ///< the lateral burst has used its budget (k_h,x returns to 0)
  /// angular_momentum_dcm_lateral_return_rate: the joints that move neither sole (1), and whether the posture
  /// task's return of them is being clipped (set when k_h,x is not 0, cleared once nothing is clipped with it at 0)
  Eigen::VectorXi upper_;
  bool lat_return_ = false;
  double mass_ = 0.0;  ///< total mass [kg]
};

}  // namespace dcmwalk::wholebody
