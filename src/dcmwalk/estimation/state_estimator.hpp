// State estimation for walking (the "measured" quantities of the paper's loops).
//
//   base orientation  W_R_B = W_R_imu * R_c * (B_R_imu)^T       (IMU orientation, kinematics B_R_imu(s); R_c the
//                                                                tilt correction from the soles while both feet
//                                                                are loaded, or from the stance sole alone while
//                                                                it is flat and loaded; tilt_correction.hpp; I off)
//   base position     W_p_B = W_p_A - W_R_B B_p_A(s)            (leg odometry: the anchor foot A, the stance
//                                                                foot, is held fixed in the world)
//   base velocity     W_omega_B = W_R_imu imu_omega             (gyro)
//                     W_pdot_B from J_A,lin nu = 0              (the anchor foot does not slide)
//   CoM               W_p_com(q), W_v_com = J_com nu
//   DCM               xi = W_p_com,xy + W_v_com,xy / omega      (paper Sec. II-C, omega = sqrt(g / z_com))
//   ZMP               from the two foot wrenches (force/torque at the sole frames, sole coordinates), with the
//                     soles' estimated poses: the point of the ground plane z = 0 where the total moment of the
//                     contact wrenches has no horizontal component.
//   F/T faults        the sensor monitor (sensor_monitor.hpp) checks both readings first; a faulty sensor's wrench
//                     is replaced (reaction: estimate, hold; zero in swing), left out of the tilt correction, and
//                     when that foot carries the robot alone the ZMP is the LIP's of the CoM estimate
//                     (single_support_zmp = lip: W_p_com,xy - a_com / omega^2, a_com the CoM velocity's
//                     difference low-passed at lip_cutoff_hz) or none.
// The anchor switches when the caller says the other foot became the stance foot; its pose is then taken
// from the current estimate, projected on the ground (z = 0, flat), so the estimate has no horizontal jump. With
// anchor_unloaded_share > 0 the odometry holds the other foot (at its estimated pose, no jump) while the anchor's
// share of the two F/T normal forces f_z,A / (f_z,L + f_z,R) is below it, and the anchor again once its share reaches
// anchor_reloaded_share (hysteresis); no change while the total is below min_normal_force or a sensor is faulty
// (the anchor is then held).
#pragma once

#include <Eigen/Core>
#include <limits>

#include "dcmwalk/estimation/sensor_monitor.hpp"
#include "dcmwalk/estimation/tilt_correction.hpp"
#include "dcmwalk/model/robot_model.hpp"

namespace dcmwalk::estimation {

struct EstimatorParams {
  double min_normal_force = 5.0;  ///< below it a foot carries no weight for the ZMP [N]
  double joint_velocity_cutoff_hz = 0.0;  ///< first-order low-pass on s_dot, 0 = off (the paper: unfiltered)
  /// The gyro's rate in the base and CoM velocities through the same low-pass as the joint velocities (with
  /// joint_velocity_cutoff_hz > 0; the orientation's propagation keeps the raw gyro). Why: with the stance foot
  /// still, the CoM velocity is the sum of a base-rotation term (gyro x lever) and a joint term that cancel each
  /// other for a rotation of the whole robot about the foot; with only the joint term lagged, a base that rocks
  /// leaves the difference of the two in the estimate. Measured (instantaneous+velocity, planner.com_height 0.52,
  /// seed 0, 2 m at 0.2 m/s, log.csv, ground truth from com_y_true): 0.09 s after the first left lift-off the pelvis
  /// rolls 1.5 deg in 0.08 s and back; the estimated lateral CoM velocity swings -0.36 / +0.09 m/s about the true
  /// -0.14 / -0.08 m/s, a DCM 5 cm off the true one on single ticks. Off by default (the paper's estimator has no
  /// joint filter); on in iCub's instantaneous+velocity (its robot file, with the measurements: the plain walks'
  /// estimator-frame DCM error max 3.2 -> 1.3 cm; docs/pushes.md, session 9).
  bool joint_velocity_cutoff_gyro = false;
  /// Pose given to a new stance foot when it becomes the odometry anchor: "planned" (its planned footstep: the
  /// estimate, the references and the position-mode IK stay in one frame; measured: with "odometry" the estimated
  /// soles drift ~1 mm/step from the plan), "odometry" (its current estimate, projected on the ground) or
  /// "reanchor" (its current estimate, and the controller moves the remaining plan and the IK's integrated world
  /// rigidly onto it: WalkingController::reanchorPlan). The estimator treats "reanchor" as "odometry".
  /// Measured (10 m at 0.2 m/s, nominal, seed 0, four architectures, docs/history.md "Re-anchoring"): with "planned" the
  /// true robot drifts from its plan by every landing error (true CoM error max: Talos 4.4-21.1 cm, iCub 3.6-11.1
  /// cm); with "reanchor" it is 1.2-1.8 cm on Talos and 4.8-9.3 cm on iCub, whose stance foot slides (0.6-1.1 mm
  /// a step, which leg odometry cannot see).
  std::string anchor = "reanchor";
  /// With anchor = reanchor, the foot that landed becomes the anchor this long before the other foot lifts off
  /// [s]. Measured (Talos, 10 m at 0.2 m/s, nominal, seed 0, all four architectures, commit 4a453cd): the true
  /// sole origin of the anchor moves while it is the anchor, which the odometry cannot see; switched at the
  /// lift-off (0), the foot that lifts has started to move (Talos velocity mode: 3.3-3.6 cm forward over 10 m)
  /// and the true CoM error max is 1.5-3.1 cm; at 0.03 s it is 1.1-1.5 cm (seed 1: 1.4-1.7 cm); at 0.06 s,
  /// 1.3-2.1 cm; in the middle of the double support 1.2-2.7 cm (the front foot slides while the rear one pushes
  /// off).
  double anchor_switch_lead = 0.03;
  /// With anchor = reanchor, when the landed foot becomes the odometry's anchor: "planned" (at anchor_switch_lead
  /// before the other foot's planned lift-off, loaded or not) or "load": the plan still moves onto the landed foot
  /// at that planned time (WalkingController::reanchorPlan, the references as with planned), but the estimator keeps
  /// the old anchor until the landed foot carries load: its share of the two feet's normal force (the estimate's
  /// F/T wrenches, FootLoad) has reached anchor_load_on and not fallen below anchor_load_off since (hysteresis); at
  /// the latest anchor_load_wait_max after the planned time, and at the planned time while an F/T sensor is faulty.
  /// Off (planned) everywhere: measured (docs/pushes.md, session 10; instantaneous+velocity, the push out over the
  /// stance foot, 7.0-9.0 N s, seeds 0-3) the foot that still carries the load is being lifted, rolling on its
  /// edge, and moves more than the hovering landed foot: the estimate's lateral DCM error (ground truth, the frame
  /// offset removed) in the 8 runs that survive either way 0.83 -> 1.85 cm RMS, 3.5 -> 8.5 cm max; survived 11 ->
  /// 10 of 20; the other architectures within a run of each other.
  std::string anchor_switch = "planned";
  double anchor_load_on = 0.5;     ///< anchor_switch = load: share of the normal force that loads a foot [-]
  double anchor_load_off = 0.3;    ///< anchor_switch = load: share below which a loaded foot is unloaded again [-]
  double anchor_load_wait_max = 0.3;  ///< anchor_switch = load: the longest wait past the planned switch [s]
  /// First-order low-pass on the estimate's measured ZMP W_zmp [Hz], 0 = off: what the logs and the user see.
  /// The ZMP-CoM controller no longer takes it: it filters the raw ZMP (W_zmp_raw) itself, with a cutoff chosen
  /// from the analysis of its loop (zmp_com.zmp_cutoff_hz, simplified/zmp_com.hpp). 10 Hz was that loop's filter
  /// before issue 11: a gain margin of 0.31 at K_zmp = 1, i.e. a 15-20 cm peak-to-peak limit cycle of the true CoP.
  double zmp_cutoff_hz = 10.0;
  /// Complementary filter on the IMU orientation [Hz], 0 = off (the IMU's orientation taken as it is): the
  /// orientation is propagated by the gyro and pulled towards the IMU's orientation with this cut-off, so that
  /// sample-to-sample noise of the attitude does not reach the base pose. Measured (nominal realism, whose IMU
  /// orientation has 0.11 deg bias and 0.06 deg white noise per sample): unfiltered, instantaneous+velocity falls
  /// on the 1.5 m-radius quarter arc for seeds 0 and 1 (walks with the IMU noise switched off); at 1, 2 and 5 Hz
  /// it walks for seeds 0-2 (DCM max 3.5-4.2 cm), and the 10 m walks of all four architectures, seeds 0-2, walk
  /// with estimator-frame DCM max 1.6-3.4 cm (unfiltered 1.9-3.9 cm).
  double imu_orientation_cutoff_hz = 2.0;
  /// Tilt correction of the IMU orientation from leg kinematics in double support (and, tilt_correction_single_share,
  /// single support) [Hz], 0 = off (tilt_correction.hpp).
  /// Measured (2 m at 0.2 m/s, nominal, seed 0, a 2 deg IMU roll bias step at 4 s): off, every architecture fell
  /// (6.6-7.0 s); 0.5 Hz: mpc+velocity and instantaneous+velocity walk on; 2 Hz: instantaneous+position too;
  /// mpc+position fell at 6.5 s either way on that build; on 6c7d744 (after the ZMP-CoM loop's redesign) it walks
  /// on with seeds 0-1 at 2 Hz, the estimated tilt within 0.1 deg of the true one by 5.6 s (README fault table).
  /// Without a fault the 2 m walks of the four architectures give the same DCM max at 2 Hz as at 0.5 Hz (1.3-3.4
  /// cm).
  double tilt_correction_hz = 2.0;
  double tilt_correction_min_share = 0.1;  ///< share of the total normal force each foot needs for it
  /// The tilt correction also in single support, from the stance sole alone while it carries at least this share of
  /// the weight and its CoP is more than tilt_edge_margin from its sole's edge (0 = double support only). On (0.5)
  /// in instantaneous+position only (architectures/instantaneous_position.yaml, what was measured there): for all
  /// four it removed the 2 deg IMU bias within single support, but in mpc+velocity Table I fell from 0.553 to
  /// 0.537 m/s with it (seed 0 at 0.553 m/s fell at 9.4 m of 10, the estimated tilt up to 3.5 deg off the true
  /// one over its last 2 s while the true soles rolled 1-2.6 deg: a rolled sole's vertical is not the world's).
  double tilt_correction_single_share = 0.0;
  /// The edge-aware DCM (EstimatedState::W_xi_edge) keeps a second tilt correction that does not run while a
  /// foot's CoP (its F/T wrench) is within this distance of its sole rectangle's edge [m]: a foot that rotates
  /// about an edge is not flat. Only the standing recovery trigger reads it (step_adjustment.recovery_dcm).
  /// 0.01 (the one value tried): at 13 N s forward standing (mpc+position, seed 0) W_xi_edge stays within 2.3 mm
  /// of the true DCM over the 0.1 s after the push, and equal to W_xi to 6 um while the feet stand flat.
  double tilt_edge_margin = 0.01;
  /// The tilt correction (double and single support) leaves out a foot whose CoP is within tilt_edge_margin of its
  /// sole's edge, as the edge-aware one does (W_xi = W_xi_edge then): a foot that rolls about an edge, or that its
  /// leg lifts while an edge still carries it, is not flat. Off (false): every loaded foot counts as flat.
  /// Measured (docs/pushes.md, session 11; single support right, mpc+velocity 8.0 N s, seed 0, ground truth): after
  /// the push both F/T CoPs sit on the soles' edges through the double support and the late lift-off while the true
  /// soles roll 1.4-2.6 deg, and the correction makes a 1.5 deg base roll error (0.1 deg before) that the next
  /// single support keeps: the estimated CoM 1.6-2.2 cm off relative to the anchor sole. Off everywhere: with it
  /// the base roll error in those runs falls 0.50 -> 0.11 deg RMS (mpc+position) and 1.02 -> 0.16 (mpc+velocity), but
  /// the lateral DCM error does not (its larger part is the anchor in the air, below), and the cell loses 0.5 N s in
  /// both (seeds 0-3: 7.0 -> 6.5, 7.5 -> 7.0); the plain walks move by at most 0.15 cm (ground truth). Session 13:
  /// it does not take a 2 deg step of the IMU's orientation bias (instantaneous+velocity, 2 m at 0.2 m/s, the bias
  /// at 4 s: falls at 0.73 / 0.64 m on seeds 0 / 1, against 1.99 m walked without it; not traced; docs/pushes.md).
  bool tilt_correction_edge = false;
  /// The odometry's anchor foot when it carries nothing (0 = off): while the anchor foot (the caller's: the plan's
  /// stance foot, or the landed one after the switch) carries less than this share of the two feet's F/T normal
  /// force, the two together more than min_normal_force and both sensors trusted, leg odometry holds the other
  /// foot still instead (at its current estimated pose, not put on the ground: no jump in the base position); it
  /// goes back to the anchor foot once that one carries anchor_reloaded_share (at its estimated pose too). The
  /// caller's anchor and the plan do not change (EstimatedState::anchor; the foot held is odometry_foot).
  /// Why: leg odometry takes the anchor as still (J_A nu = 0), so while the anchor is in the air the base velocity
  /// is minus that foot's true velocity. Measured (docs/pushes.md, session 11; single support right, mpc+position and
  /// mpc+velocity, seeds 0-3, ground truth): the lateral DCM errors above 3 cm come mostly with the plan's stance
  /// foot out of contact while the swing foot, landed early on its edge, carries the robot (7.6-47 cm). With 0.02
  /// the estimate's lateral DCM error there (relative to the anchor sole, the runs that survive either way) falls
  /// 1.02 -> 0.66 cm RMS and 7.7 -> 4.8 cm max (mpc+position), 1.12 -> 0.85 and 7.4 -> 5.4 (mpc+velocity), and the
  /// MPC architectures' plain walks are byte-identical (it never fires there; 0.05 fires in double supports where a
  /// foot reads 9-16 N); but no push survives more: the cell is 7.0 / 7.5 N s on seeds 0-3 either way and the
  /// survived runs of an 8-seed grid fall 13 -> 10 (mpc+position) and 15 -> 14 (mpc+velocity), the falls moving to
  /// the rebound towards the left foot. Off everywhere.
  double anchor_unloaded_share = 0.0;
  double anchor_reloaded_share = 0.2;  ///< anchor_unloaded_share > 0: share that gives the anchor back [-]
  SensorMonitorParams sensor_monitor;      ///< F/T fault detection (section estimation.sensor_monitor)
  void check() const;
  template <class V>
  void visit(V& v) {
    v.num("min_normal_force", min_normal_force, "N", gt(0.0), "Normal force below which a foot is ignored");
    v.num("joint_velocity_cutoff_hz", joint_velocity_cutoff_hz, "Hz", ge(0.0),
          "Low-pass cut-off on measured joint velocities (0 = unfiltered, as in the paper)");
    v.flag("joint_velocity_cutoff_gyro", joint_velocity_cutoff_gyro,
           "The gyro's rate in the base and CoM velocities through the same low-pass as the joint velocities "
           "(joint_velocity_cutoff_hz > 0), so that a base rocking about the stance foot cancels in the CoM velocity");
    v.num("zmp_cutoff_hz", zmp_cutoff_hz, "Hz", ge(0.0),
          "Low-pass cut-off on the estimate's measured ZMP, as logged (0 = unfiltered); the ZMP-CoM loop uses "
          "zmp_com.zmp_cutoff_hz");
    v.num("imu_orientation_cutoff_hz", imu_orientation_cutoff_hz, "Hz", ge(0.0),
          "Complementary filter of the IMU orientation with the gyro (0 = the IMU orientation as it is)");
    v.num("tilt_correction_hz", tilt_correction_hz, "Hz", ge(0.0),
          "Cut-off of the IMU tilt correction from leg kinematics while both feet are loaded (0 = off)");
    v.num("tilt_correction_min_share", tilt_correction_min_share, "-", closed(0.0, 0.5),
          "Share of the total normal force each foot needs for the tilt correction to run");
    v.num("tilt_correction_single_share", tilt_correction_single_share, "-", closed(0.0, 2.0),
          "Tilt correction in single support from the stance sole while it carries this share of the weight and its "
          "CoP is off its edge by tilt_edge_margin (0 = double support only)");
    v.num("tilt_edge_margin", tilt_edge_margin, "m", closed(0.0, 0.05),
          "Edge-aware DCM: its tilt correction pauses while a foot's CoP is this close to its sole's edge");
    v.flag("tilt_correction_edge", tilt_correction_edge,
           "The tilt correction leaves out a foot whose CoP is within tilt_edge_margin of its sole's edge (not flat)");
    v.num("anchor_unloaded_share", anchor_unloaded_share, "-", closed(0.0, 0.5),
          "Leg odometry holds the other foot while the anchor foot carries less than this share of the two feet's "
          "normal force (0 = off)");
    v.num("anchor_reloaded_share", anchor_reloaded_share, "-", closed(0.0, 1.0),
          "anchor_unloaded_share > 0: the share at which the anchor foot is held again (>= anchor_unloaded_share)");
    v.choice("anchor", anchor, {"planned", "odometry", "reanchor"},
             "Pose of a new stance foot in leg odometry: its planned footstep, its current estimate, or its current "
             "estimate with the remaining plan moved onto it");
    v.num("anchor_switch_lead", anchor_switch_lead, "s", ge(0.0),
          "anchor = reanchor: the foot that landed becomes the anchor this long before the other lifts off");
    v.choice("anchor_switch", anchor_switch, {"planned", "load"},
             "anchor = reanchor: the landed foot becomes the odometry's anchor at the planned time (planned), or the "
             "plan moves onto it then and the anchor only once it carries anchor_load_on of the normal force (load)");
    v.num("anchor_load_on", anchor_load_on, "-", leftOpen(0.0, 1.0),
          "anchor_switch = load: share of the two feet's normal force at which a foot counts as loaded");
    v.num("anchor_load_off", anchor_load_off, "-", closed(0.0, 1.0),
          "anchor_switch = load: share below which a loaded foot counts as unloaded again (<= anchor_load_on)");
    v.num("anchor_load_wait_max", anchor_load_wait_max, "s", ge(0.0),
          "anchor_switch = load: the longest the switch waits for the load past its planned time");
    v.section("sensor_monitor", sensor_monitor);
  }
};

/// Readings of one controller tick.
struct SensorInput {
  Eigen::VectorXd s;              ///< joint positions (n x 1) [rad]
  Eigen::VectorXd s_dot;          ///< joint velocities (n x 1) [rad/s]
  Eigen::Matrix3d W_R_imu = Eigen::Matrix3d::Identity();  ///< IMU orientation in world
  Eigen::Vector3d imu_omega = Eigen::Vector3d::Zero();     ///< gyro, IMU coordinates [rad/s]
  /// Accelerometer: proper acceleration a - g, IMU coordinates [m/s^2] (+9.81 up when still). Optional: all NaN
  /// (the default) is "not measured"; the F/T monitor then takes the support force as m g (sensor_monitor.hpp).
  Eigen::Vector3d imu_acc = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  model::Vector6d L_wrench = model::Vector6d::Zero();       ///< (f, tau) on the left sole, sole coordinates
  model::Vector6d R_wrench = model::Vector6d::Zero();       ///< (f, tau) on the right sole, sole coordinates
};

/// The ZMP on the ground plane z = 0 of W from the two foot wrenches (force; torque about the sole origin, in sole
/// coordinates) at the sole poses W_H_L, W_H_R: the point where the horizontal part of the total moment of the
/// contact wrenches vanishes, r = (-tau_y / f_z, tau_x / f_z) with the moments taken about the world origin. A
/// foot whose normal force (world z) is below min_foot_force [N] is left out; returns false (zmp untouched) when
/// the total normal force is at most min_total_force [N] or the result is not finite. The one implementation,
/// used by the estimator and by the plant's measured-ZMP reading.
bool zmpFromWrenches(const model::Pose& W_H_L, const model::Vector6d& L_wrench, const model::Pose& W_H_R,
                     const model::Vector6d& R_wrench, double min_foot_force, double min_total_force,
                     Eigen::Vector2d& W_zmp);

/// Whether the centre of pressure of a sole wrench w ((f, tau) about the sole origin, sole coordinates) lies
/// within margin [m] of the sole rectangle's edge (or outside it): the sole rectangle of the robot file (foot_length,
/// foot_width, foot_offset_x, sign_y foot_offset_y with sign_y = +1 left, -1 right). A foot can turn about an edge
/// only with its CoP on that edge: a foot with its CoP inside is flat. f_z <= 0 (no load): false.
bool copAtSoleEdge(const model::Vector6d& w, const model::RobotConfig& rc, double sign_y, double margin);

enum class Anchor { left, right };

/// Which feet carry load, for the odometry's anchor switch (estimation.anchor_switch = load): a foot becomes loaded
/// when its share of the two feet's normal force f_z,F / (f_z,L + f_z,R) (negative readings as 0) reaches `on`, and
/// unloaded when the share falls below `off` (off <= on: hysteresis), or when the two carry no more than min_total
/// [N] together (nothing carries the robot). No heap allocation.
struct FootLoad {
  bool loaded[2] = {false, false};  ///< left (0), right (1)
  void update(double fz_L, double fz_R, double on, double off, double min_total);
  void reset() { loaded[0] = loaded[1] = false; }
};

struct EstimatedState {
  model::Pose W_H_B;
  Eigen::VectorXd nu;  ///< (6+n x 1) world-aligned (see robot_model.hpp)
  Eigen::VectorXd s, s_dot;
  Eigen::Vector3d W_p_com = Eigen::Vector3d::Zero();
  Eigen::Vector3d W_v_com = Eigen::Vector3d::Zero();
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero();   ///< DCM on the ground plane
  /// The DCM from the same kinematics with the edge-aware tilt correction (paused while a foot's CoP is at its
  /// sole's edge, estimation.tilt_edge_margin): when both feet rotate onto their toes or heels together, the
  /// flat-foot correction pulls the base tilt to the soles' (measured, 13 N s forward standing: 2 deg estimated,
  /// 4 deg true at the push's end) and W_xi lags the truth; W_xi_edge follows the IMU. Equal to W_xi while the
  /// CoPs stay inside.
  Eigen::Vector2d W_xi_edge = Eigen::Vector2d::Zero();
  Eigen::Vector2d W_zmp = Eigen::Vector2d::Zero();  ///< measured ZMP, low-passed at zmp_cutoff_hz
  Eigen::Vector2d W_zmp_raw = Eigen::Vector2d::Zero();  ///< measured ZMP of this tick's wrenches, unfiltered
  bool zmp_valid = false;
  model::Pose W_H_L, W_H_R;  ///< estimated sole poses
  Anchor anchor = Anchor::left;
  /// The foot leg odometry holds still this tick: the anchor, or the other foot while the anchor carries nothing
  /// (estimation.anchor_unloaded_share).
  Anchor odometry_foot = Anchor::left;
  /// The F/T faults of the left (0) and right (1) sensor this tick (sensor_monitor.hpp); none: trusted.
  FtFault ft_fault[2] = {FtFault::none, FtFault::none};
  /// The wrenches the estimate used (a faulty sensor's: zero), sole coordinates.
  model::Vector6d L_wrench = model::Vector6d::Zero(), R_wrench = model::Vector6d::Zero();
};

class StateEstimator {
 public:
  /// omega = sqrt(g / z_com) [1/s] of the DCM definition.
  void initialize(const EstimatorParams& p, const model::RobotModel& m, double omega, double dt);
  /// Starts odometry with the anchor foot at a known world pose.
  void reset(Anchor anchor, const model::Pose& W_H_anchor);
  /// Makes `a` the anchor (no-op if it already is); its pose comes from the current estimate, on the ground.
  void setAnchor(Anchor a);
  /// Makes `a` the anchor (no-op if it already is) at a given world pose (e.g. the planned footstep), put flat
  /// on the ground: the estimate then lives in the frame of the plan instead of accumulating odometry drift.
  void setAnchor(Anchor a, const model::Pose& W_H_anchor);
  void setInput(const SensorInput& in) { in_ = &in; }
  /// The contact the plan says for this tick (a foot in swing), for the sensor monitor's contact tests.
  void setPlannedSwing(bool left, bool right) {
    contact_.planned_swing[0] = left;
    contact_.planned_swing[1] = right;
  }
  /// Runs one estimate. No heap allocation.
  void advance();
  const EstimatedState& output() const { return out_; }
  /// The tick's kinematics pass, at the identity base and the measured joint positions output().s (for the
  /// velocity-mode IK, which works at the same configuration: model::updateFromIdentityBase).
  const model::RobotData& kinematics() const { return *d_; }
  double omega() const { return omega_; }
  /// The IMU tilt correction (its angle, whether it ran this tick).
  const TiltCorrection& tiltCorrection() const { return tilt_; }
  /// The edge-aware tilt correction (estimation.tilt_edge_margin), behind W_xi_edge.
  const TiltCorrection& edgeTiltCorrection() const { return tilt_edge_; }
  /// From the next tick on (on) the whole estimate uses the edge-aware tilt correction, W_xi = W_xi_edge; off
  /// again, the main correction goes on from the edge-aware one (no jump). The standing recovery step turns it
  /// on as it starts from W_xi_edge (the plan and the estimate agree) and off when the robot stands again.
  void useEdgeTilt(bool on) {
    if (use_edge_ && !on) tilt_.setCorrection(tilt_edge_.correction());
    use_edge_ = on;
  }
  bool usingEdgeTilt() const { return use_edge_; }

 private:
  EstimatorParams p_;
  const model::RobotModel* m_ = nullptr;
  model::RobotData* d_ = nullptr;
  std::unique_ptr<model::RobotData> data_;
  const SensorInput* in_ = nullptr;
  EstimatedState out_;
  model::Pose W_H_anchor_;
  Eigen::MatrixXd J_, Jcom_;
  Eigen::VectorXd s_dot_filt_;
  Eigen::Vector3d gyro_filt_ = Eigen::Vector3d::Zero();  ///< joint_velocity_cutoff_gyro: the low-passed gyro
  int imu_frame_ = 0;
  double omega_ = 4.3, dt_ = 0.01;
  bool filt_init_ = false;
  bool zmp_filt_init_ = false;
  bool a_com_init_ = false;  // the CoM acceleration's low-pass (sensor_monitor.single_support_zmp = lip)
  bool acc_z_init_ = false;  // the accelerometer's vertical proper acceleration, low-passed (sensor monitor)
  double acc_z_filt_ = 0.0;
  /// [m/s^2] world z of the accelerometer's proper acceleration, low-passed; NaN when not measured or not used.
  double supportAcceleration(const SensorInput& in);
  Eigen::Vector2d v_com_prev_ = Eigen::Vector2d::Zero(), a_com_filt_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d zmp_filt_ = Eigen::Vector2d::Zero();
  bool imu_filt_init_ = false;
  Eigen::Matrix3d W_R_imu_filt_ = Eigen::Matrix3d::Identity();
  TiltCorrection tilt_, tilt_edge_;
  bool use_edge_ = false;
  /// anchor_unloaded_share: moves the odometry onto the loaded foot while the anchor carries nothing, and back.
  void holdLoadedFoot();
  /// The pose of foot a from the current estimate, flat on the ground (z = 0, the yaw only): an anchor's.
  model::Pose groundPose(Anchor a) const;
  bool estimated_ = false;  ///< an estimate exists since reset() (groundPose needs one)
  SensorMonitor monitor_;
  ContactExpectation contact_;
  Eigen::Matrix3d imuOrientation(const SensorInput& in);
};

}  // namespace dcmwalk::estimation
