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
//               each then clamped into its shrunk rectangle (the measured force split is not changed: no
//               vertical force-difference control)
//   desired torque  tau_d = (c_y f_z, -c_x f_z)  (the measured f_z: only the CoP is controlled)
//   error       e = tau_m - tau_d = f_z (CoP_m,y - c_y, -(CoP_m,x - c_x))              [N m], then low-passed:
//               e_f += beta (e - e_f),  beta = 1 - exp(-2 pi cutoff_hz dt)  (beta = 1 when cutoff_hz = 0)
//   admittance  thetadot = A e_f - theta / leak_time   (active);   thetadot = -theta / swing_leak_time (not)
//               theta <- clamp(theta + dt thetadot, +-max_angle)    theta = (roll, pitch) [rad], sole frame
// The IK then takes the planned sole reference turned by theta about the sole axes and the planned angular
// velocity plus the offset's rate (apply()): W_R*_i = W_R_plan,i exp([roll, pitch, 0]x) (sole axes),
// W_omega*_i = W_omega_plan,i + W_R_plan,i (rolldot, pitchdot, 0). The position-controlled IK integrates that
// reference into its joint command (the servo then presses the sole against the floor); the velocity-controlled
// IK gets the same term as a foot angular-velocity reference (its orientation error term uses the same offset, so
// it does not pull the foot back). Sign: a CoP measured ahead of the desired one (tau_y more negative) gives a
// negative pitch rate (toe up, heel pressed), which moves the CoP back; likewise for roll.
//
// Discrete loop (dt = 10 ms, stiff position servos kp = 20000 N m/rad, MuJoCo soft foot contacts with time
// constant 5 ms, one tick of actuation delay under nominal realism, F/T averaged over the tick): see the
// analysis next to FootCopParams::admittance below, measured by an open-loop step of the ankle command.
//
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
  /// A [rad/(N m s)]. See the loop analysis in foot_cop.cpp (kFootCopAnalysis) and the header note.
  double admittance = 0.003;
  double cutoff_hz = 0.0;         ///< [Hz] first-order low-pass on the torque error, 0 = off
  double leak_time = 1.0;         ///< [s] return of the offset to flat while in contact
  double swing_leak_time = 0.05;  ///< [s] return to flat when the foot carries no weight (swing)
  double max_angle_deg = 4.0;     ///< [deg] bound of |roll|, |pitch| of the offset
  double margin = 0.01;           ///< [m] the desired CoP stays this far inside the sole rectangle
  double min_normal_force = 30.0; ///< [N] a foot with less normal force is not controlled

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

struct FootCopOut {
  FootCopFoot foot[2];  ///< [0] left, [1] right
};

/// The sole rectangle of one foot in its sole coordinates, shrunk by `margin` on every side (never below a point).
struct SoleBox {
  Eigen::Vector2d lo, hi;
  Eigen::Vector2d centre() const { return 0.5 * (lo + hi); }
  Eigen::Vector2d clamp(const Eigen::Vector2d& p) const { return p.cwiseMax(lo).cwiseMin(hi); }
};
SoleBox soleBox(const planner::FootGeometry& g, planner::Foot f, double margin);

/// The desired CoP of each foot in its sole coordinates (the distribution of the header). `active` says which
/// feet carry weight; f_z their measured normal forces [N]. Inactive feet get their box centre.
void distributeZmp(const Eigen::Vector2d& W_zmp_des, const model::Pose W_H[2], const SoleBox box[2],
                   const bool active[2], const double f_z[2], Eigen::Vector2d cop_des[2]);

class FootCop {
 public:
  /// Validates (ConfigError "foot_cop.<field>: ...") and stores the parameters; dt [s] the control period.
  void initialize(const FootCopParams& p, const planner::FootGeometry& g, double dt);
  void reset();  ///< both offsets flat, filters cleared
  void setInput(const FootCopIn& in) { in_ = in; }
  void advance();
  const FootCopOut& output() const { return out_; }
  /// The planned sole reference turned by foot i's offset (see the header): R and omega (W) in place.
  void apply(int i, Eigen::Matrix3d& W_R_ref, Eigen::Vector3d& W_omega_ref) const;
  const FootCopParams& params() const { return p_; }

 private:
  FootCopParams p_;
  SoleBox box_[2];
  double dt_ = 0.01, beta_ = 1.0, max_angle_ = 0.0;
  FootCopIn in_;
  FootCopOut out_;
};

}  // namespace dcmwalk::wholebody
