// ZMP-CoM controller, paper eq. (13):
//   com_dot* = x_dot_ref - K_zmp (r_ref - r) + K_com (x_ref - x),   0 < K_zmp < omega,  K_com > omega
// (diagonal gains, per axis). Two gain sets, walking and standing; on a switch the gains blend from the
// old set to the new one with a minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 over
// blend_time [s]. Inputs (world W, ground plane, SI): CoM x, its velocity x_dot and reference x_ref (2) [m],
// reference CoM velocity x_dot_ref (2) [m/s], desired ZMP r_ref (from the DCM controller) and measured ZMP r
// (filtered, and raw) (2) [m], walking flag, dt [s]. Output: desired CoM velocity com_dot* (2) [m/s] and its
// integral (the desired CoM position, 2) [m]. No heap allocation.
//
// Two discrete laws (`law`):
//  velocity (default; the paper's eq. 13 as written, evaluated each tick on the measured ZMP low-passed here
//    at fc = zmp_cutoff_hz). Closed through a stiff position servo it is a delayed loop:
//    a velocity step dv of the command is a CoM acceleration dv/dt, which the measured ZMP follows at once
//    (LIP: r = x - x_ddot / omega^2, here with n extra ticks of actuation delay and beta times the LIP's
//    response), and eq. 13 feeds it back through the filter F(z) = alpha / (1 - (1 - alpha) z^-1),
//    alpha = 1 - exp(-2 pi fc dt):
//      v_k = -K_zmp F(z) r_k,    r_k = -beta (v_{k-1-n} - v_{k-2-n}) / (omega^2 dt)
//    with the per-tick gain a = beta K_zmp / (omega^2 dt) (a = 5.4 for K_zmp = 1, iCub at 100 Hz). Unfiltered it
//    is stable only for a < 1/2 (Jury), i.e. K_zmp < 0.09 1/s. zmpLoopGainMargin() below gives the factor on beta
//    K_zmp that the loop tolerates for a filter; measured for iCub (omega = 4.30 1/s, dt = 0.01 s, n = 1):
//      K_zmp = 1.0: fc 10 Hz -> 0.31 (unstable: the 15-20 cm limit cycle of the true CoP while standing),
//                   3 Hz -> 0.99, 2.5 Hz -> 1.18, 1.5 Hz -> 1.97;   K_zmp = 0.6: 2.5 Hz -> 1.97;  0.5: 3 Hz -> 1.98.
//    zmp_cutoff_hz = 0 (the default) takes the largest fc with loop_gain_margin on the larger K_zmp of both gain
//    sets. The margin trades the standing buzz against the ZMP feedback's bandwidth, which pushes while walking
//    need (measured, mpc+position, nominal, `dcmwalk pushes`, seeds 0-1, largest impulse survived in single
//    support forward / left: 10 Hz (margin 0.31, the limit cycle) 3.0 / 3.0 N s; 2.5 Hz (1.18) 2.5 / 2.0;
//    2.0 Hz (1.48) 2.0 / 1.5; 1.48 Hz (1.97) 0.5 / 0: the lag of a low cutoff costs more than the margin buys;
//    standing, the true contact CoP peak to peak is 1.2-1.3 cm at 1.5 and 2.5 Hz, 16-19 cm at 10 Hz). Default 1.2:
//    iCub 2.47 Hz (K_zmp 1), 4.15 Hz (0.6, the instantaneous presets); Talos (omega = 3.34 1/s) 1.49 Hz (its
//    automatic cutoff for margin 2, 0.89 Hz, fells mpc+position at 0.66 m). WalkingController::
//    initialize refuses a position-mode configuration whose margin is below 1. A velocity servo realizes the
//    commanded velocity through its own lag, so the stiff-servo model does not hold there: the automatic cutoff
//    is then 10 Hz (measured: 2 m walks at 0.2 m/s, nominal, both velocity architectures walk at 10 Hz and fall
//    at 2.5 Hz) and no margin is checked.
//  acceleration (experimental, off by default). Eq. 13 in continuous time with the LIP r = x - x_ddot/omega^2 is
//    the same closed loop as the ZMP target and the LIP acceleration that realizes it:
//      r_target = r_ref - (x_dot_ref - x_dot + K_com (x_ref - x)) / K_zmp      (eq. 13 solved for the ZMP)
//      d_hat   <- low-pass(disturbance_cutoff_hz) of r_meas - (x - x_ddot*_{k-1-n} / omega^2)  (ZMP observer)
//      x_ddot* = omega^2 (x - r_target + disturbance_gain d_hat)              (the LIP, paper eq. 2)
//    with x_dot the integrated command plus a velocity_feedback_hz low-pass of its deviation from the measured
//    CoM velocity, n = command_delay_ticks (zmp_com.cpp, ZmpCom::accelerationLaw).
//
// Command offset bound (command_offset_max d [m], 0: off; not in the paper). The velocity law's output is
// integrated, x* = int com_dot* dt, and while the contact CoP is saturated on a foot edge the CoM cannot move the
// way the command asks: with r_ref and r both on the edge the ZMP term is zero and K_com (x_ref - x) integrates on
// (x_ref is the plan's CoM, which a push has left behind), so x* runs away from x. A stiff position servo then
// realizes the posture of x* by turning the whole robot about the edge by about |x* - x| / CoM height (the stance
// foot rolls, the landing foot hovers by its distance times the sine of that tilt); a velocity IK gets the same
// offset as K_C (x* - x) in its CoM task. The bound keeps x* within d of the measured CoM per axis after each
// integration step (x* <- x +- d on an axis where |x* - x| > d; inside the bound x* is the law's to the bit),
// while walking (ZmpComIn::walking; standing, the tip hold handles the rocking) and while ZmpComIn::bound_offset
// (the controller clears it in a standing recovery plan).
// Measured (iCub, nominal, HEAD 57747c8, docs/pushes.md session 7): mpc+position, 6 N s to the left in double
// support, x* was 2.8 cm beyond the CoM and the foot rolled 2.8 deg (2.8 cm / 0.53 m = 3.0 deg); in the plain walks
// (0.2 m/s, 10 m, the four architectures) |x* - x| stays below 0.43 cm, so d = 0.01 m never acts there.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::simplified {

struct ZmpComGains {
  Eigen::Vector2d k_zmp{1.0, 1.0};  ///< K_zmp, in (0, omega) [1/s]
  Eigen::Vector2d k_com{4.0, 4.0};  ///< K_com, > omega [1/s]
  template <class V>
  void visit(V& v) {
    v.vec("k_zmp", k_zmp, "1/s", gt(0.0), "ZMP gain K_zmp (x, y), eq. (13); must be below omega");
    v.vec("k_com", k_com, "1/s", gt(0.0), "CoM gain K_com (x, y), eq. (13); must exceed omega");
  }
};

inline constexpr int kMaxDelayTicks = 8;

struct ZmpComParams {
  std::string law = "velocity";  ///< velocity (paper eq. 13 as written) | acceleration (see the header)
  ZmpComGains walking{{1.0, 1.0}, {5.0, 5.0}};
  ZmpComGains standing{{0.5, 0.5}, {6.0, 6.0}};
  double blend_time = 0.1;  ///< [s] minimum-jerk blend between gain sets
  double zmp_cutoff_hz = 0.0;     ///< [Hz] low-pass of the measured ZMP (velocity law); 0: chosen (see header)
  double loop_gain_margin = 1.2;  ///< gain margin the automatic cutoff gives the velocity law's ZMP loop
  double disturbance_gain = 0.5;        ///< g of the ZMP disturbance observer (acceleration law), [0, 1]
  double disturbance_cutoff_hz = 10.0;  ///< [Hz] low-pass of the disturbance estimate (acceleration law)
  int command_delay_ticks = 1;  ///< ticks between a command and the measured ZMP it causes, beyond one tick
  double velocity_feedback_hz = 5.0;  ///< [Hz] x_dot in r_target: command + LPF(measured - command), 0: command
  /// [m] the integrated desired CoM stays within this distance of the measured CoM, per axis (0: no bound). See
  /// "Command offset bound" in the header. 0.01 measured on one build (HEAD 53597a0, iCub, nominal, `dcmwalk pushes
  /// --jobs 2`, seeds 0-1, 0 -> 0.01, docs/pushes.md session 7): 25 of the 32 walking cells gain 0.5-4.0 N s, one
  /// loses 0.5 (instantaneous+velocity single support backward 12.5 -> 12.0), walking cells at 10 N s or more 10 ->
  /// 16 of 32 (standing, where it acted then too: mpc+position forward 11.5 -> 11.0, 15 cells unchanged; it now
  /// acts only while walking, outside a standing recovery plan). Plain walks (0.2 m/s, 2 and 10 m,
  /// the four architectures, seeds 0-1; Talos 2 m, seed 0): never acts (|x* - x| < 0.43 cm on iCub; log.csv
  /// byte-identical with the bound off).
  double command_offset_max = 0.01;
  template <class V>
  void visit(V& v) {
    v.choice("law", law, {"velocity", "acceleration"},
             "Discrete ZMP-CoM law: velocity (eq. 13 as written; unstable through a stiff servo for K_zmp > "
             "omega^2 dt / 2) or acceleration (eq. 13 through the LIP with a ZMP disturbance observer)");
    v.section("walking", walking);
    v.section("standing", standing);
    v.num("blend_time", blend_time, "s", ge(0.0), "Duration of the minimum-jerk gain blend");
    v.num("zmp_cutoff_hz", zmp_cutoff_hz, "Hz", ge(0.0),
          "Velocity law: low-pass cutoff of the measured ZMP; 0: the largest cutoff giving the ZMP loop "
          "loop_gain_margin through a position servo (iCub: 2.47 Hz for K_zmp = 1), 10 Hz for a velocity servo");
    v.num("loop_gain_margin", loop_gain_margin, "", ge(1.0),
          "Velocity law: gain margin of the ZMP loop that the automatic cutoff (zmp_cutoff_hz = 0) gives");
    v.num("disturbance_gain", disturbance_gain, "", closed(0.0, 1.0),
          "Acceleration law: weight g of the measured ZMP disturbance (stable for a plant ZMP response beta "
          "times the LIP's with g |1 - beta| < 1)");
    v.num("disturbance_cutoff_hz", disturbance_cutoff_hz, "Hz", gt(0.0),
          "Acceleration law: low-pass cutoff of the ZMP disturbance estimate");
    v.num("command_delay_ticks", command_delay_ticks, "", closed(0, kMaxDelayTicks),
              "Acceleration law: actuation and sensing delay, in ticks beyond the one-tick step, between a "
              "commanded CoM acceleration and the measured ZMP it causes (the observer's alignment)");
    v.num("velocity_feedback_hz", velocity_feedback_hz, "Hz", ge(0.0),
          "Acceleration law: the CoM velocity of eq. 13's velocity error is the last command plus the measured "
          "deviation from it low-passed at this cutoff (0: the command alone)");
    v.num("command_offset_max", command_offset_max, "m", closed(0.0, 0.2),
          "The integrated desired CoM is kept within this distance of the measured CoM, per axis: no windup of "
          "the CoM command while the CoP is saturated on a foot edge (0: no bound)");
  }
};

struct ZmpComIn {
  Eigen::Vector2d W_x = Eigen::Vector2d::Zero();          ///< CoM [m]
  Eigen::Vector2d W_x_ref = Eigen::Vector2d::Zero();      ///< CoM reference [m]
  Eigen::Vector2d W_x_dot_ref = Eigen::Vector2d::Zero();  ///< CoM velocity reference [m/s]
  Eigen::Vector2d W_r_ref = Eigen::Vector2d::Zero();      ///< desired ZMP [m]
  Eigen::Vector2d W_r = Eigen::Vector2d::Zero();          ///< measured ZMP, unfiltered [m] (the block filters it)
  bool r_valid = true;                                    ///< W_r is a measurement (feet loaded)
  Eigen::Vector2d W_x_dot = Eigen::Vector2d::Zero();      ///< CoM velocity [m/s] (acceleration law)
  bool walking = true;
  /// command_offset_max applies this tick (it does only while walking too); the controller clears it during a
  /// standing recovery plan (measured: with it, a 13 N s backward push that one recovery step saves fell).
  bool bound_offset = true;
  double dt = 0.01;  ///< [s]
};

struct ZmpComOut {
  Eigen::Vector2d W_x_dot_des = Eigen::Vector2d::Zero();  ///< com_dot* [m/s]
  Eigen::Vector2d W_x_des = Eigen::Vector2d::Zero();      ///< integral of com_dot* [m]
  Eigen::Vector2d k_zmp = Eigen::Vector2d::Zero(), k_com = Eigen::Vector2d::Zero();  ///< gains in use
  Eigen::Vector2d W_r_target = Eigen::Vector2d::Zero();   ///< acceleration law: ZMP target [m]
  Eigen::Vector2d W_x_ddot_des = Eigen::Vector2d::Zero(); ///< acceleration law: x_ddot* [m/s^2]
  Eigen::Vector2d W_d_hat = Eigen::Vector2d::Zero();      ///< acceleration law: ZMP disturbance estimate [m]
  bool offset_bounded = false;  ///< this tick's W_x_des was moved to within command_offset_max of W_x
  bool ok = true;
};

/// Gain margin of the velocity law's ZMP loop through a stiff position servo (the model in the header): the
/// largest factor m such that the loop with m * k_zmp is stable (spectral radius < 1), searched in [0, 100] to
/// 1e-6 relative; < 1 means the loop as configured is unstable. k_zmp [1/s], omega [1/s], dt [s], cutoff_hz [Hz]
/// (0: unfiltered), delay_ticks >= 0 (actuation delay beyond the tick).
double zmpLoopGainMargin(double k_zmp, double omega, double dt, double cutoff_hz, int delay_ticks = 1);
/// Refuses (ConfigError naming `cutoff_field` and the gain) a velocity-law configuration whose ZMP loop through a
/// stiff position servo has a gain margin below 1 for either gain set and axis, saying the largest stable cutoff.
/// A no-op for the acceleration law.
void checkZmpLoopMargin(const ZmpComParams& p, double omega, double dt, double cutoff_hz,
                        const std::string& cutoff_field);
/// [Hz] the largest cutoff in (0, 50] whose loop has at least `margin` (bisection to 1e-4 Hz); 0 if none.
double zmpCutoffForMargin(double k_zmp, double omega, double dt, double margin, int delay_ticks = 1);
/// Spectral radius of that loop (the largest root modulus of its characteristic polynomial).
double zmpLoopSpectralRadius(double k_zmp, double omega, double dt, double cutoff_hz, int delay_ticks = 1);

class ZmpCom {
 public:
  /// Validates (ConfigError naming "zmp_com.<set>.<gain>" against omega), resolves the automatic cutoff for the
  /// control period dt [s] and the servo kind (stiff_servo: position-controlled joints), and resets.
  void initialize(const ZmpComParams& p, double omega, double dt = 0.01, bool stiff_servo = true);
  /// [Hz] the measured-ZMP cutoff in use (the automatic one resolved).
  double cutoffHz() const { return cutoff_hz_; }
  /// Sets the integrated desired CoM (velocity and acceleration at rest) and the gain set without a blend.
  void reset(const Eigen::Vector2d& W_x_des, bool walking);
  void setInput(const ZmpComIn& in) { in_ = in; }
  bool advance();
  const ZmpComOut& output() const { return out_; }

 private:
  Eigen::Vector2d velocityLaw() const;
  Eigen::Vector2d accelerationLaw(Eigen::Vector2d& r_target, Eigen::Vector2d& d_hat, Eigen::Vector2d& v_dev) const;

  ZmpComParams p_;
  double omega_ = 1.0;
  bool acceleration_ = false;
  double cutoff_hz_ = 10.0;
  bool r_filt_init_ = false;
  Eigen::Vector2d r_filt_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d v_dev_ = Eigen::Vector2d::Zero();  ///< low-passed (measured - commanded) CoM velocity
  std::array<Eigen::Vector2d, kMaxDelayTicks + 1> a_hist_{};  ///< x_ddot* of the last ticks, ring buffer
  int a_head_ = 0;
  ZmpComIn in_;
  ZmpComOut out_;
  bool mode_walking_ = true;
  double blend_t_ = 1e9;
  Eigen::Vector2d from_kzmp_, from_kcom_;
};

}  // namespace dcmwalk::simplified
