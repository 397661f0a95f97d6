// Foot CoP control: the stance ankles comply so that each foot's centre of pressure (CoP) follows the desired one
// instead of pivoting on an edge. Not in the paper (Romualdi et al. 2018); it is the foot damping control of the
// HRP-4 stabilizer of Caron, Kheddar and Tempier (ICRA 2019, "Stair climbing stabilization of the HRP-4 humanoid
// robot using whole-body admittance control"): the ankle torque error drives the angular velocity of the foot
// orientation reference given to the inverse kinematics (a damping / admittance law), per foot, with the desired
// ankle torques taken from the desired ZMP distributed over the feet in contact.
//
// Per foot i in {L, R}, in its sole frame (x forward, y left, z up; torques about the sole origin):
//   measured    f_z = w(2),  tau_m = (w(3), w(4)),  CoP_m = (-tau_y / f_z, tau_x / f_z)       (w = F/T wrench)
//   in contact  active_i = stance_i (planned) and f_z >= min_normal_force
//   desired CoP c_i: one foot active: the desired ZMP r (W, z = 0) in sole coordinates, clamped into the sole
//               rectangle shrunk by `margin`;
//               both active (double support): the force-weighted minimum-norm shift of both CoPs from their
//               rectangle centres a_i (W),
//                   min  sum_i f_i |c_i - a_i|^2   s.t.  sum_i f_i c_i = (f_L + f_R) r
//                   =>   c_i = a_i + delta,   delta = r - (f_L a_L + f_R a_R) / (f_L + f_R),
//               each then clamped into its shrunk rectangle; f_i the measured normal forces (the split is not
//               changed), or with force_difference on the desired ones of that loop (below FootCopParams)
//   desired torque  tau_d = (c_y f_z, -c_x f_z)  (the measured f_z: only the CoP is controlled)
//   error       e = tau_m - tau_d = f_z (CoP_m,y - c_y, -(CoP_m,x - c_x))              [N m], then low-passed:
//               e_f += beta (e - e_f),  beta = 1 - exp(-2 pi cutoff_hz dt)  (beta = 1 when cutoff_hz = 0)
//   admittance  thetadot = A e_f - theta / leak_time   (active);   thetadot = -theta / swing_leak_time (not)
//               theta <- clamp(theta + dt thetadot, +-max_angle)    theta = (roll, pitch) [rad], sole frame
// The IK then takes the planned sole angular velocity plus the offset's rate, W_omega*_i = W_omega_plan,i +
// W_R_plan,i (rolldot, pitchdot, 0) (apply()), and:
//   position-controlled IK: the sole orientation reference turned by the offset, W_R*_i = W_R_plan,i
//     exp([roll, pitch, 0]x) (sole axes). The IK is evaluated at its integrated desired state, whose sole then
//     follows the turned reference exactly (hard task, the rate as feed-forward); the joint command carries the
//     offset and the stiff servo presses the sole against the floor.
//   velocity-controlled IK: the rate alone (the orientation reference stays the plan's). The IK is evaluated at
//     the measured state, where a sole pressed on the floor stays flat, so its orientation term K_o e stays ~0
//     and the offset's rate passes to the joint velocity command; the velocity servo's integral term integrates
//     it into the same offset. (Turning the reference too would add K_o theta to the rate every tick, a second
//     integrator in the loop.)
// Sign: a CoP measured ahead of the desired one (tau_y more negative) gives a
// negative pitch rate (toe up, heel pressed), which moves the CoP back; likewise for roll.
//
// Discrete loop (dt = 10 ms, stiff position servos kp = 20000 N m/rad, kd = 200, MuJoCo soft foot contacts with
// time constant 5 ms, F/T averaged over the tick). Plant measured by an open-loop step of +2 mrad on one ankle
// joint command of the standing robot (sim::Plant, home posture held by the servos, both feet down): the sole
// torque per rad of command is K1 = 7410 N m/rad (pitch) and 2980 N m/rad (roll) in the first tick that sees it
// (the servo pressing the foot before the body moves), 5500 / ~0 in the second, settling to K_inf = 1610 / 890
// N m/rad after ~10 ticks (the body has moved). The first tick that sees it is the next one under `ideal`
// (d = 1 tick of delay in the loop) and the one after under `nominal` (d = 2: one tick of actuation delay). The IK
// adds no lag (its foot task is a hard constraint with the offset's rate as feed-forward). Per-tick loop gain
// L = A dt K1; with a pure d-tick delay the loop theta_k = theta_{k-1} - L theta_{k-d} has the characteristic
// polynomial z^d - z^(d-1) + L, stable for L < 2 (d = 1), L < 1 (d = 2), L < 0.618 (d = 3). Closing the loop on
// the measured step responses (their impulse responses as an FIR plant), the admittance at which it goes
// unstable is 0.009 (pitch) / 0.014 (roll) rad/(N m s) under `nominal` and 0.026 / 0.038 under `ideal`.
// That double-support plant bounds A from above only loosely: in single support the whole weight is on one sole and
// the loop is stiffer. Measured closed loop (dcmwalk walk, mpc+position, 2 m at 0.2 m/s, nominal, seed 0, with
// estimation.zmp_cutoff_hz = 2 on HEAD f96e3f1, where it still filtered the ZMP-CoM loop's input, so that the
// loop of eq. 13 does not limit-cycle by itself): the stance sole's true CoP (zmp_*_true) stays >= 5 mm inside
// the sole on every single-support tick for A = 0.0003, 0.001, 0.0015; at A = 0.002 0.4 % of the ticks are within 5 mm of an edge, at 0.0025 6.8 %, at 0.003 17 %: a pitch
// limit cycle of period 4 ticks (25 Hz, toe edge <-> heel edge; a pure-delay integrator loop would ring at 6-10
// ticks, so it is a resonance of the servo-body-contact plant that the loop gain crosses). Onset A_crit ~ 0.002.
// Chosen A = 0.001: gain margin ~2 (6 dB) against that onset; per-tick loop gain on the double-support plant
// L = A dt K1 = 0.074 (pitch) / 0.030 (roll), margin 9 / 14 there; the slow loop 1 / (A K_inf) = 0.62 s (pitch) /
// 1.1 s (roll). Refusal (initialize, enabled only): the double-support model above with the configured plant
// (plant_stiffness K1 [N m/rad], plant_delay_ticks d, a = 1 - dt / leak_time), z^d - a z^(d-1) + m A dt K1 = 0, must
// keep every root inside the unit circle for m = 1 (footCopLoopGainMargin: the largest such factor m); below margin
// 1 a ConfigError names foot_cop.admittance and the largest stable value (iCub: 0.0135 for d = 2, K1 = 7410; the
// default 0.001 has margin 13.5 there). It bounds the model's loop only: the single-support limit cycle measured
// above sets in at about 1/7 of that bound. leak_time = 1 s: a steady CoP error is reduced to
// 1 / (1 + A T K_inf) = 38 % (pitch) / 53 % (roll) by this loop alone (the ZMP-CoM loop acts on the rest). No
// filter: a first-order low-pass adds phase lag at the 25 Hz crossover, and the integrator's own gain at the
// Nyquist rate is L / 2.
// Measured, nominal, back to back on one build with the switch foot_cop.enabled off -> on (A = 0.001):
// (a) HEAD d252058 (the ZMP-CoM loop's automatic 2.47 Hz filter, margin 1.2):
//   pushes (dcmwalk pushes --phase single_support --direction forward --direction left, seeds 0-1), largest
//   impulse survived [N s], forward / left: mpc+position 3.0 / 1.5 -> 3.5 / 2.0; mpc+velocity 2.0 / 4.0 ->
//   2.0 / 4.0; instantaneous+position 2.0 / 2.0 -> 3.0 / 2.0; instantaneous+velocity 1.5 / 3.0 -> 2.0 / 3.5.
//   plain walks (dcmwalk walk --speed 0.2 --distance 10, seeds 0 / 1): single-support ticks with the true CoP
//   within 5 mm of the sole edge 0.000 / 0.001 -> 0.000 / 0.000 (mpc+position), 0.076 / 0.088 -> 0.027 / 0.033
//   (instantaneous+position), 0.36-0.53 either way (velocity architectures); ZMP error RMS 3.17 / 3.16 -> 2.99 /
//   3.00 cm (mpc+position), 3.56 / 3.56 -> 3.14 / 3.18 cm (instantaneous+position); true DCM error max 6.0 / 6.2
//   -> 5.3 / 6.9 cm (mpc+position), 6.4 / 6.6 -> 7.8 / 10.2 cm (instantaneous+position, with the true drift
//   5.5 / 5.8 -> 6.8 / 9.7 cm); instantaneous+velocity seed 1 falls at 47.4 s with it on (walks off).
//   Table I style (dcmwalk benchmark --arch mpc+position --v-min 0.3 --v-max 0.5 --tol 0.05, seed 0, on the
//   build of HEAD f96e3f1): 0.40 m/s off and on (0.45 falls both).
// (b) HEAD f96e3f1 (the old 10 Hz ZMP filter, whose loop limit-cycles by itself): pushes as in (a) but
//   mpc+position 3.0 / 3.0 -> 3.5 / 3.5; the plain walks' edge fraction of mpc+position 0.10 / 0.12 -> 0.23 / 0.22.
// So `enabled` defaults to false: it helps single-support pushes by 0.5-1 N s (one or two bisection steps) and
// keeps the CoP off the edges, but the plain 10 m walks are not better on every metric (true DCM max of
// instantaneous+position, the instantaneous+velocity fall) over two seeds.
// Inputs (FootCopIn): measured sole wrenches (6 x 1, (f; tau) in sole coordinates), estimated sole poses W_H_L,
// W_H_R (to put the desired ZMP into the sole frames), the desired ZMP W_zmp_des (2 x 1, W) [m], the planned
// stance flags. Outputs (FootCopOut): per foot theta, thetadot (2 x 1) [rad, rad/s], the desired and measured CoP
// in sole coordinates (2 x 1) [m], the active flags. advance() allocates nothing.
#pragma once

#include <Eigen/Core>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/planner/planner_params.hpp"

namespace dcmwalk::wholebody {

struct FootCopParams {
  bool enabled = false;  ///< off: theta = 0, the IK gets the plan's feet references unchanged
  /// A [rad/(N m s)]: gain margin ~2 against the single-support limit cycle at A ~ 0.002 (measured, see above).
  double admittance = 0.001;
  double cutoff_hz = 0.0;         ///< [Hz] first-order low-pass on the torque error, 0 = off
  double leak_time = 1.0;         ///< [s] return of the offset to flat while in contact
  double swing_leak_time = 0.05;  ///< [s] return to flat when the foot carries no weight (swing)
  double max_angle_deg = 4.0;     ///< [deg] bound of |roll|, |pitch| of the offset
  double margin = 0.01;           ///< [m] the desired CoP stays this far inside the sole rectangle
  double min_normal_force = 30.0; ///< [N] a foot with less normal force is not controlled
  /// [N m/rad] K1 of the loop model: sole torque per rad of ankle command in the first tick (iCub pitch, measured)
  double plant_stiffness = 7410.0;
  /// d of the loop model: the tick in which an ankle command first shows in the sole torque. 2 under `nominal` and
  /// `harsh` (their one-tick actuation delay), 1 under `ideal`: measured by test_foot_cop_plant.py's +2 mrad step.
  int plant_delay_ticks = 2;
  // Foot force-difference control (double support; see the block comment above FootCopOut).
  bool force_difference = false;          ///< off: the feet's height references are the plan's
  /// K_f [m/(N s)]: gain margin ~2 against the closed-loop onset at ~6e-6 (measured, docs/pushes.md session 10)
  double force_difference_gain = 3.0e-6;
  double force_difference_leak_time = 0.5;  ///< [s] return of the offset to zero while both feet are loaded
  double force_difference_max = 0.005;      ///< [m] bound of |dz|
  double force_difference_min_share = 0.05; ///< [-] each foot's desired share of the total normal force, at least
  /// [N/m] k_z of the loop model: the largest change of f_L - f_R per m of dz in the ticks after an open-loop step
  /// (iCub standing, nominal: 3.41e6 in the fourth tick; 4.45e6 in the second under `ideal`)
  double force_difference_plant_stiffness = 3.4e6;
  /// d of the force-difference loop model: the first tick whose answer reaches half of k_z (3 nominal, 2 ideal)
  int force_difference_plant_delay_ticks = 3;

  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "Foot CoP control: stance ankles comply to the desired CoP (Caron et al. 2019)");
    v.num("admittance", admittance, "rad/(N m s)", ge(0.0),
          "Foot angular velocity per ankle torque error (per-tick loop gain = admittance dt K_ankle)");
    v.num("cutoff_hz", cutoff_hz, "Hz", ge(0.0), "Low-pass cut-off on the ankle torque error (0 = off)");
    v.num("leak_time", leak_time, "s", gt(0.0), "Time constant of the return to flat while in contact");
    v.num("swing_leak_time", swing_leak_time, "s", gt(0.0), "Time constant of the return to flat in swing");
    v.num("max_angle_deg", max_angle_deg, "deg", closed(0.0, 15.0), "Bound of the foot roll/pitch offset");
    v.num("margin", margin, "m", ge(0.0), "Desired CoP kept this far inside the sole rectangle");
    v.num("min_normal_force", min_normal_force, "N", gt(0.0), "Normal force below which a foot is not controlled");
    v.num("plant_stiffness", plant_stiffness, "N m/rad", gt(0.0),
          "Loop model: sole torque per rad of ankle command in the first tick (the gain margin check)");
    v.num("plant_delay_ticks", plant_delay_ticks, "", closed(1, 8),
          "Loop model: ticks from an ankle command to the sole torque it causes (the gain margin check)");
    v.flag("force_difference", force_difference,
           "Foot force-difference control in double support: a vertical offset between the feet's height references "
           "(Kajita et al. 2010, Caron et al. 2019)");
    v.num("force_difference_gain", force_difference_gain, "m/(N s)", ge(0.0),
          "Offset rate per N of error of the measured against the desired f_L - f_R");
    v.num("force_difference_leak_time", force_difference_leak_time, "s", gt(0.0),
          "Time constant of the offset's return to zero while both feet are loaded");
    v.num("force_difference_max", force_difference_max, "m", closed(0.0, 0.02), "Bound of the offset |z_L - z_R|");
    v.num("force_difference_min_share", force_difference_min_share, "", closed(0.0, 0.5),
          "Least share of the total normal force each foot is asked to carry");
    v.num("force_difference_plant_stiffness", force_difference_plant_stiffness, "N/m", gt(0.0),
          "Loop model: largest change of f_L - f_R per m of offset after a step (the gain margin check)");
    v.num("force_difference_plant_delay_ticks", force_difference_plant_delay_ticks, "", closed(1, 8),
          "Loop model: ticks from an offset command to the force difference it causes (the gain margin check)");
  }
};

struct FootCopIn {
  model::Vector6d L_wrench = model::Vector6d::Zero();  ///< measured (f; tau about L) in L [N, N m]
  model::Vector6d R_wrench = model::Vector6d::Zero();  ///< measured, in R
  model::Pose W_H_L, W_H_R;                             ///< estimated sole poses
  Eigen::Vector2d W_zmp_des = Eigen::Vector2d::Zero();  ///< desired ZMP on the ground (W) [m]
  bool L_stance = true, R_stance = true;                ///< the plan has the foot on the ground
};

struct FootCopFoot {
  Eigen::Vector2d theta = Eigen::Vector2d::Zero();      ///< (roll, pitch) offset, sole axes [rad]
  Eigen::Vector2d theta_dot = Eigen::Vector2d::Zero();  ///< its rate this tick [rad/s]
  Eigen::Vector2d cop_des = Eigen::Vector2d::Zero();    ///< desired CoP, sole coordinates [m] (active only)
  Eigen::Vector2d cop_meas = Eigen::Vector2d::Zero();   ///< measured CoP, sole coordinates [m] (active only)
  Eigen::Vector2d err_f = Eigen::Vector2d::Zero();      ///< low-passed torque error e_f [N m]
  bool active = false;
};

// Foot force-difference control (force_difference; Kajita et al. 2010, "Biped walking stabilization based on linear
// inverted pendulum tracking", IROS; the "foot force difference control" of Caron et al. 2019). In double support
// the ankle admittance above moves each foot's CoP but keeps the measured split of the normal forces; this loop
// controls the split. Both feet planned in contact and loaded (f_z >= min_normal_force):
//   desired split   alpha = clamp(((r - a_R) . (a_L - a_R)) / |a_L - a_R|^2, s_min, 1 - s_min)  (r the desired ZMP,
//                   a_i the sole rectangles' centres in W, s_min = force_difference_min_share),
//                   f_L,d = alpha F, f_R,d = (1 - alpha) F, F = f_L + f_R (measured); the CoP distribution above
//                   then uses these desired forces instead of the measured ones;
//   error           e = (f_L - f_R) - (f_L,d - f_R,d)   [N]
//   law             dzdot = K_f e - dz / force_difference_leak_time,   dz <- clamp(dz + dt dzdot, +-force_difference_max)
//   applied         z*_L = z_L,plan + dz / 2,  z*_R = z_R,plan - dz / 2 (and the rates; applyHeight()): the foot
//                   that must carry more is pressed into the floor. Not both loaded: dz -> 0 with swing_leak_time.
// Sign: too much force on the left (e > 0) raises the left reference and lowers the right one.
// Discrete loop: the plant answers an offset dz in the d-th tick (d = force_difference_plant_delay_ticks) with
// d(f_L - f_R) = -k_z dz, k_z = force_difference_plant_stiffness, so dz_{k+1} = a dz_k - K_f dt k_z dz_{k+1-d},
// a = 1 - dt / leak_time: the same characteristic polynomial z^d - a z^(d-1) + L as the admittance loop, with
// L = K_f dt k_z (footCopLoopGainMargin). initialize() refuses a gain whose margin is below 1 (naming
// foot_cop.force_difference_gain and the largest stable value).
// Plant, measured (python/tests/test_foot_cop_plant.py): the standing iCub held by the controller with this loop off,
// a 20 um offset added to its joint command along the IK's own joint direction of dz (mostly the ankle and hip rolls,
// -82 / +75 rad/m and +11 / -10 rad/m left / right), against the same run without it (same seed): f_L - f_R moves
// by -0.42, -2.45, -3.41, -1.58, -0.41, -1.32, -2.09 ... -> -1.38 (x 1e6 N/m) in ticks 2, 3, 4, ... under nominal
// (-0.39, -4.45, -1.41 ... -> -1.68 in ticks 1, 2, 3, ... under ideal): k_z = 3.4e6 (the largest answer) and d = 3
// (nominal: the first tick with half of it; a pure delay of 3 ticks and k_z bound the FIR). The FIR closes
// unstable at K_f = 2.4e-5 (nominal) / 2.1e-5 (ideal); the model (d = 3) at 1.8e-5. In the walk the onset comes
// sooner: the standing buzz check (dcmwalk walk --goal 0 0 0 --set scenario.stand_before=4, mpc+position, nominal,
// seed 0, true-CoP y peak-to-peak from t = 1 s) 1.50 cm off, 1.57 / 2.00 / 3.04 / 10.2 cm at K_f 3e-6 / 5e-6 / 7e-6
// / 1e-5, the growth setting in when the walking gains take over at 4 s. Default K_f = 3e-6: gain margin ~2 against
// that onset, 6.1 on the model; per-tick loop gain 0.10, a time constant of ~0.1 s.
// What it does to the net CoP: the same step moves the ZMP of the two sole wrenches by +2.9, -1.2, -2.7, +0.1, +1.0 cm (ticks 2-6)
// per 20 um, the ankle rolls' torque first, against the split's sign; its mean over the first 10 ticks is -0.09 cm
// (the split's sign, a seventh of the -0.67 cm that the split alone, 0.08 m x -27.6 N / 330 N, would give with the
// foot CoPs fixed), and the steady shift (+0.06 cm) has the other sign: the CoM's (statics: a split changed at a
// fixed CoM is a self-equilibrated internal load, the foot CoPs move against it). So it moves no net CoP towards the
// loaded foot faster than the CoM does. Measured on the pushes (docs/pushes.md, session 10): no cell gains; off by default.
struct FootCopOut {
  FootCopFoot foot[2];  ///< [0] left, [1] right
  double dz = 0.0;       ///< force-difference offset z_L - z_R added to the references [m]
  double dz_dot = 0.0;   ///< its rate this tick [m/s]
  double df_des = 0.0;   ///< desired f_L - f_R [N] (force-difference control active only)
  double df_meas = 0.0;  ///< measured f_L - f_R [N]
  bool force_difference_active = false;
};

using planner::SoleBox;  // the sole rectangle, shrunk by a margin: planner/planner_params.hpp
using planner::soleBox;

/// The desired CoP of each foot in its sole coordinates (the distribution of the header). `active` says which
/// feet carry weight; f_z their measured normal forces [N]. Inactive feet get their box centre.
void distributeZmp(const Eigen::Vector2d& W_zmp_des, const model::Pose W_H[2], const SoleBox box[2],
                   const bool active[2], const double f_z[2], Eigen::Vector2d cop_des[2]);

/// Gain margin of the admittance loop on the model of the header: the largest factor m in [0, 100] (bisection to
/// 1e-6 relative) for which z^d - a z^(d-1) + m A dt K = 0, a = 1 - dt / leak_time, has every root inside the unit
/// circle; < 1: the loop as configured is unstable on that model. admittance A [rad/(N m s)], dt [s], plant K
/// [N m/rad], delay_ticks d >= 1, leak_time [s].
double footCopLoopGainMargin(double admittance, double dt, double plant_stiffness, int delay_ticks, double leak_time);

class FootCop {
 public:
  /// Validates (ConfigError "foot_cop.<field>: ...") and stores the parameters; dt [s] the control period.
  /// Enabled, refuses an admittance whose loop has a gain margin below 1 (footCopLoopGainMargin), naming
  /// foot_cop.admittance and the largest stable value.
  void initialize(const FootCopParams& p, const planner::FootGeometry& g, double dt);
  void reset();  ///< both offsets flat, filters cleared
  void setInput(const FootCopIn& in) { in_ = in; }
  void advance();
  const FootCopOut& output() const { return out_; }
  /// Foot i's offset on its planned sole reference, in place (see the header): omega (W) gets the offset's rate;
  /// R is turned by the offset when `turn_reference` (the position-controlled IK), else left as planned.
  void apply(int i, Eigen::Matrix3d& W_R_ref, Eigen::Vector3d& W_omega_ref, bool turn_reference = true) const;
  /// Foot i's share of the force-difference offset on its planned sole reference, in place: +dz/2 (left) or -dz/2
  /// (right) on W_p's z, the rate on W_v's z when `move_reference` (position IK), else the rate only (velocity IK,
  /// as apply()).
  void applyHeight(int i, Eigen::Vector3d& W_p_ref, Eigen::Vector3d& W_v_ref, bool move_reference = true) const;
  const FootCopParams& params() const { return p_; }

 private:
  /// The force-difference law of the block comment above FootCopOut; f_share gets the desired forces when active.
  void forceDifference(const bool loaded[2], const double f_z[2], double f_share[2]);
  FootCopParams p_;
  SoleBox box_[2];
  double dt_ = 0.01, beta_ = 1.0, max_angle_ = 0.0, ffd_decay_ = 1.0;
  FootCopIn in_;
  FootCopOut out_;
};

}  // namespace dcmwalk::wholebody
