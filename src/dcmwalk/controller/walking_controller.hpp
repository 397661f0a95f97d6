// The walking controller as one component: everything right of the plant in the paper's Fig. 2.
//
// One tick (dt = params.dt, 100 Hz by default), in this order, inside advance():
//   estimation   sensors (encoders, IMU, foot wrenches) -> base pose and twist, CoM, DCM, ZMP (leg odometry)
//   coordinator  phase (standing | walking), plan time, plan sample and the MPC's previews
//   layer 2      DCM controller: instantaneous (paper eq. 7) or MPC (eqs. 9-12) -> desired ZMP
//                ZMP-CoM controller (eq. 13, walking / standing gains blended) -> desired CoM velocity
//   layer 3      whole-body QP-IK (eqs. 14-19), position or velocity variant -> joint command
// The controller knows nothing of the simulator: the same object runs under our MuJoCo plant, under a user's
// own simulator loop (C++ or Python) or on a robot's control thread.
//
// Usage:
//   WalkingController c;  c.initialize(params, model);      // validates (ConfigError), allocates everything
//   [c.reset(W_H_left_sole);]                                  // optional: world pose of the left sole at start
//   c.setCommand(WalkCommand::velocity(0.2, 0.0, 10.0));      // may come before the first tick, or any time
//   every tick:  c.setInput(sensors, t);  c.advance();  send c.output().s_des / s_dot_des to the servos
// The first setInput() starts the estimator (the left sole is the odometry anchor, at the pose given to reset(),
// by default flat at the world origin) and plans the pending command from the estimated feet; setCommand()
// plans (or merges by replanning) at the time of the last setInput(). Planning allocates; advance() never does.
//
// Frames: W is the estimator's world (z up, ground plane z = 0). Times: t [s] is the caller's clock; it should
// increase by dt per tick. A late tick (t - t_last > dt) is integrated over the elapsed time (tick_period.hpp).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "dcmwalk/controller/tick_period.hpp"
#include "dcmwalk/controller/com_height_transition.hpp"
#include "dcmwalk/controller/safe_stop.hpp"
#include "dcmwalk/controller/swing_zmp.hpp"
#include "dcmwalk/estimation/state_estimator.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "dcmwalk/simplified/dcm_instantaneous.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"
#include "dcmwalk/simplified/liftoff_timing.hpp"
#include "dcmwalk/simplified/step_adapter.hpp"
#include "dcmwalk/simplified/zmp_com.hpp"
#include "dcmwalk/wholebody/foot_cop.hpp"
#include "dcmwalk/controller/tip_hold.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"

namespace dcmwalk::controller {

/// Heading of two feet [rad]: the circular mean of their yaws (a plain average of wrapped angles is wrong by pi
/// when they lie on both sides of +-pi).
double feetHeading(double yaw_left, double yaw_right);
/// A sole pose put flat on the ground (z = 0, yaw only), as the planner takes it.
planner::FootPose flatFootPose(const model::Pose& W_H_sole);

/// Everything the controller is configured with (the config sections of the same names).
struct ControllerParams {
  planner::PlannerParams planner;
  simplified::DcmControllerParams dcm_controller;
  simplified::ZmpComParams zmp_com;
  wholebody::WholeBodyParams wholebody;
  estimation::EstimatorParams estimation;
  simplified::StepAdjustmentParams step_adjustment;  ///< online step adjustment, standing recovery steps
  simplified::StepTimingParams step_timing;  ///< the next lift-off delayed in double support (liftoff_timing.hpp)
  wholebody::FootCopParams foot_cop;
  TipHoldParams tip_hold;  ///< standing: the desired CoM held while a foot is unloaded (tip_hold.hpp)
  double dt = 0.01;               ///< control period [s]
  bool feedforward_only = false;  ///< ablation: layer 2 bypassed, the IK tracks the planned CoM
  TickPeriodParams timing;        ///< the integrators' time step after a late tick (section "controller")
  SafeStopParams safe_stop;       ///< stopping after a fault that cannot be compensated (safe_stop.hpp)
  SwingZmpParams swing_zmp;       ///< swing-leg ZMP compensation (swing_zmp.hpp), off by default
};

/// Wall-clock time of each part of the last tick [us].
struct TickTimes {
  double estimation = 0, previews = 0, dcm = 0, zmp_com = 0, wholebody = 0, total = 0;
};

/// A non-finite signal caught at a block boundary: the controller then holds a safe posture (position variant:
/// the last finite joint positions, zero velocities; velocity variant: zero joint velocities), servos on, until
/// reset(). `block` and `signal` are static strings naming where and what.
struct ControllerFault {
  bool active = false;
  const char* block = "";   ///< estimation | references | dcm_controller | zmp_com | wholebody
  const char* signal = "";  ///< e.g. "W_xi" (the estimated DCM), "s_des"
  double t = NAN;           ///< [s] the tick at which it was caught (the caller's clock)
};

/// A safe stop (safe_stop.hpp): the walk was stopped because of a fault; latched until reset().
struct SafeStopStatus {
  bool active = false;
  const char* signal = "";  ///< static string: the sensor whose fault stopped the walk, e.g. "R_wrench"
  const char* reason = "";  ///< static string: its fault (estimation::ftFaultName)
  double t = NAN;           ///< [s] when the stop was commanded (the caller's clock)
  bool refused = false;     ///< the planner could not plan the stop from that state: the walk went on (not retried)
};

/// The output of one tick: the joint command, and the references and estimates it was computed from.
struct ControllerOutput {
  double t = 0.0;          ///< [s] time of the tick (the caller's clock)
  double plan_time = 0.0;  ///< [s] time in the current plan (clamped to [0, duration])
  bool walking = false;    ///< a plan is being executed (false: standing at rest)
  bool position_mode = true;  ///< the whole-body variant: position (s_des tracked) or velocity (s_dot_des)
  Eigen::VectorXd s_des;      ///< (n x 1) [rad] desired joint positions (velocity mode: the measured ones)
  Eigen::VectorXd s_dot_des;  ///< (n x 1) [rad/s] desired joint velocities
  planner::PlanSample ref;    ///< the plan at plan_time: DCM, ZMP, CoM, feet, support polygon, phase
  Eigen::Vector2d W_zmp_des = Eigen::Vector2d::Zero();      ///< layer-2 desired ZMP [m]
  Eigen::Vector2d W_com_des = Eigen::Vector2d::Zero();      ///< ZMP-CoM desired CoM (integrated) [m]
  Eigen::Vector2d W_com_dot_des = Eigen::Vector2d::Zero();  ///< ZMP-CoM desired CoM velocity [m/s]
  model::Pose W_H_B_des;                  ///< the IK's desired base pose
  estimation::EstimatedState estimate;    ///< the estimator's output this tick
  simplified::DcmStatus dcm_status = simplified::DcmStatus::ok;
  wholebody::IkStatus ik_status = wholebody::IkStatus::not_initialized;
  bool ik_warning = false;  ///< the IK relaxed its hard tasks or held its previous solution
  wholebody::FootCopOut foot_cop;  ///< foot CoP control: per-foot orientation offsets, desired/measured CoP
  ControllerFault fault;    ///< latched: the first non-finite signal and the safe hold it started
  SafeStopStatus safe_stop;  ///< latched: the walk stopped after a fault (the F/T faults: estimate.ft_fault)
  TickTimes times;
};

class WalkingController {
 public:
  WalkingController();
  ~WalkingController();
  WalkingController(const WalkingController&) = delete;
  WalkingController& operator=(const WalkingController&) = delete;

  /// Validates the parameters against the robot (ConfigError naming the field) and allocates every block.
  /// Keeps a reference to `model`, which must outlive the controller.
  void initialize(const ControllerParams& params, const model::RobotModel& model);
  /// Forgets the state; the next setInput() starts again with the left sole at the position of W_H_left, put on
  /// the ground (z = 0). Its heading comes from the IMU (the estimator's base orientation is the IMU's world
  /// orientation), so W is the IMU's world moved to that position. Pending and past commands are dropped.
  void reset(const model::Pose& W_H_left = model::Pose::identity());

  /// A new command: velocity (v, yaw rate, duration) or goal (x, y, yaw in W). Standing: plans from the feet;
  /// walking: merges by replanning from the current plan state (planner::replan). Before the first tick the
  /// command is kept and planned then. Throws PlanError / ConfigError naming the command field when the
  /// planner cannot meet it (the current plan is kept).
  void setCommand(const planner::WalkCommand& command);
  /// A goal given in the frame of the current stance (middle of the feet, their mean heading): x forward,
  /// y left [m], yaw [rad]; converted to W and passed to setCommand. Needs a first tick (else ConfigError).
  void setGoalInStanceFrame(double x, double y, double yaw);
  /// Stops walking as soon as the planner can: the feet come side by side (a zero-velocity replan).
  void stop();

  /// The readings of this tick at time t [s]. Checked: sizes (ConfigError), finite values (a tick whose
  /// readings are not finite holds the previous command). The first call starts the estimator.
  void setInput(const estimation::SensorInput& in, double t);
  /// One tick. No heap allocation. Returns false when the tick could not run normally (input not finite,
  /// no input yet: the output then holds the previous command; or a fault is latched: the safe hold).
  /// Every block's output is checked for non-finite values before the next block takes it (output().fault).
  bool advance();
  /// Fault injection for tests and scenarios: the whole-body QP fails on the next `ticks` ticks (its own
  /// fallbacks then run: relaxed hard tasks, then the previous solution held).
  void injectIkFailures(int ticks) { ik_.injectSolverFailures(ticks); }
  /// Test hook for the guards: on the next tick that runs, the output of `block` ("references",
  /// "dcm_controller", "zmp_com" or "wholebody") gets a NaN just before its guard checks it, as a block that passed
  /// one on would. Any other name: ConfigError.
  void injectNonFinite(const std::string& block);
  const ControllerOutput& output() const { return out_; }

  // Coordinator state.
  bool started() const { return started_; }
  bool walking() const { return out_.walking; }
  /// [s] the caller's time at which the current plan ends (the robot is at rest after it); NaN before start.
  double planEndTime() const;
  /// Every footstep executed and planned so far, with lift-off and touchdown in the caller's time [s]
  /// (a replan keeps the footsteps already landed and the swing in progress).
  const std::vector<planner::Footstep>& footsteps() const { return footsteps_; }
  /// Number of replans (commands merged while walking).
  int replans() const { return replans_; }
  /// Number of times the plan was moved onto a new stance foot's estimated pose (estimation.anchor = reanchor).
  int reanchors() const { return reanchors_; }
  /// Number of step adjustments (swings retargeted) and standing recovery steps since reset().
  int stepAdjustments() const { return adjustments_; }
  /// Double supports extended by step_timing (each extension by delay_step counts once).
  int liftoffDelays() const { return liftoff_delays_; }
  int recoverySteps() const { return recoveries_; }
  /// Number of tip holds (tip_hold.hpp) since reset().
  int tipHolds() const { return tip_.count(); }
  const planner::WalkingPlan& plan() const { return plan_; }
  const ControllerParams& params() const { return p_; }
  const model::RobotModel& model() const { return *m_; }
  double omega() const { return omega_; }

 private:
  void start();
  void planCommand(const planner::WalkCommand& cmd);
  void estimate();
  void reanchorPlan(estimation::Anchor a);
  bool landedFoot(const planner::PlanSample& ps, estimation::Anchor& a) const;
  void switchAnchor(const planner::PlanSample& ps);
  double lateralHipError(const Eigen::Vector2d& y_h) const;
  double lateralEdgeError(const Eigen::Vector2d& y_h) const;
  double lateralCmpError(const Eigen::Vector2d& y_h) const;
  double lateralDoubleSupportError(const Eigen::Vector2d& y_h) const;
  void widenForHip(planner::HalfPlanes& hp) const;
  bool lateralSide() const;
  void sampleReferences();
  void adjustSteps();
  void adjustSwing();
  void delayLiftoff();
  void trackAdjustedSwing();
  void holdSagittalZmp(planner::HalfPlanes& hp) const;
  /// A walk plan is running now (the robot is not at rest after it); computed afresh: a replan this tick moves it.
  bool planRunning() const { return !resting_ && t_ - t_plan0_ < plan_.duration(); }
  /// The estimate's normal forces of the left and right foot [N], negative readings as 0.
  Eigen::Vector2d normalForces() const {
    return {std::max(out_.estimate.L_wrench(2), 0.0), std::max(out_.estimate.R_wrench(2), 0.0)};
  }
  /// Both F/T sensors are trusted (no fault flagged by the sensor monitor), so normalForces() is measured.
  bool ftTrusted() const {
    return out_.estimate.ft_fault[0] == estimation::FtFault::none &&
           out_.estimate.ft_fault[1] == estimation::FtFault::none;
  }
  /// A sole's outer edge sideways, for the lateral hip strategy's gates: the sole frame's origin and outward lateral
  /// axis (its own y axis, pointing away from the other foot; W, unit) at the estimated pose, and the edge's distance
  /// from the origin along that axis [m].
  struct OuterEdge {
    Eigen::Vector2d origin, out;
    double dist;
    double outward(const Eigen::Vector2d& p) const { return out.dot(p - origin); }  ///< [m] along `out`
  };
  OuterEdge outerEdge(bool left) const;
  void recoverStanding();
  void installPlan(planner::WalkingPlan&& next);
  void runDcmController();
  void runZmpCom();
  void runWholeBody();
  void runFootCop();
  void levelLanding();
  bool guard(bool finite, const char* block, const char* signal);
  void checkSafeStop();
  void pausePlan(double lost);
  void holdSafePosture();

  ControllerParams p_;
  const model::RobotModel* m_ = nullptr;
  std::unique_ptr<model::RobotData> md_;
  double omega_ = 1.0;
  bool use_mpc_ = true;
  int torso_frame_ = 0;

  estimation::StateEstimator est_;
  simplified::DcmInstantaneous inst_;
  simplified::DcmMpc mpc_;
  simplified::ZmpCom zc_;
  wholebody::WholeBodyIk ik_;
  wholebody::FootCop fcop_;
  wholebody::FootCopIn fcop_in_;
  estimation::SensorInput in_;
  simplified::DcmMpcIn mpc_in_;
  simplified::DcmInstantaneousIn inst_in_;
  simplified::ZmpComIn zc_in_;
  wholebody::WholeBodyIn wb_in_;
  planner::SupportPolygon sp_;
  simplified::StepAdapter adapter_;
  simplified::StepAdapterIn adapter_in_;
  int adjustments_ = 0, recoveries_ = 0;
  bool swing_seen_ = false;      ///< adjustSwing has seen the single support in progress (delay_from_first_plan)
  double td_first_ = 0.0;        ///< [s] caller's time: that swing's touchdown as first seen
  int liftoff_delays_ = 0;
  double ds_delayed_ = 0.0;  ///< [s] the double support in progress extended so far (step_timing)
  bool ds_after_adjust_ = false;  ///< the double support in progress follows a retargeted swing
  int adj_seen_ = 0;         ///< adjustments_ at the start of the single support in progress
  bool in_ss_ = false;       ///< the previous tick was a walking single support (trackAdjustedSwing)
  simplified::LiftoffTimingIn timing_in_;
  bool recovery_edge_ = false;  ///< step_adjustment.recovery_dcm == "edge"
  bool recovery_swung_ = false;  ///< the recovery step's swing has started
  bool hip_standing_only_ = false;  ///< wholebody.angular_momentum_dcm_phases == standing (set by initialize)
  /// wholebody.angular_momentum_dcm_lateral_walking (phases also when the lateral gain is 0; set by initialize)
  enum class LateralHip { phases, edge, cmp } hip_lateral_mode_ = LateralHip::phases;
  bool hip_lateral_ds_ = false;     ///< wholebody.angular_momentum_dcm_lateral_double_support (set by initialize)
  planner::FootGeometry foot_geom_;  ///< the robot's soles (set by initialize)
  bool recovery_plan_ = false;   ///< a standing recovery plan is in force (no CoM command bound, zmp_com.hpp)
  bool recovering_ = false;      ///< a recovery plan (recovery_dcm = edge) runs: no swing adjustment
  TipHold tip_;
  /// levelLanding's correction per foot (rotation vector, W) [rad]
  Eigen::Vector3d level_c_[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};

  ComHeightTransition com_height_;  ///< standing: from the start height to planner.com_height
  planner::WalkingPlan plan_;
  std::vector<planner::Footstep> footsteps_;
  std::vector<planner::WalkCommand> pending_;
  model::Pose W_H_left0_ = model::Pose::identity();
  double t_ = 0.0;           ///< time of the last setInput
  double t_plan0_ = 0.0;     ///< caller's time of plan time 0
  double t_last_ = NAN;      ///< time of the last tick that ran (NaN: none since reset)
  bool started_ = false;
  bool resting_ = true;      ///< at rest, no command executed yet (the plan is a placeholder at the stance)
  bool first_tick_ = true;   ///< layer-2/3 states are initialized from the first estimate
  int poison_ = 0;  ///< injectNonFinite: 1 references, 2 dcm_controller, 3 zmp_com, 4 wholebody (0: none)
  bool input_ok_ = false;
  bool have_input_ = false;
  int replans_ = 0;
  int reanchors_ = 0;
  enum class AnchorMode { planned, odometry, reanchor } anchor_mode_ = AnchorMode::reanchor;  ///< estimation.anchor
  bool anchor_on_load_ = false;     ///< estimation.anchor_switch = load
  estimation::FootLoad foot_load_;  ///< which feet carry load (anchor_switch = load)
  double anchor_due_ = NAN;         ///< [s] when the planned switch to the landed foot came due (NaN: none pending)
  Eigen::Matrix3d F_R_T_ = Eigen::Matrix3d::Identity();  ///< torso orientation in the feet heading frame
  Eigen::Vector2d zmp_des_prev_ = Eigen::Vector2d::Zero();
  SwingZmp swing_zmp_;       ///< the swing leg's expected CoP offset (swing_zmp.hpp)
  Eigen::VectorXd s_safe_;   ///< (n) last finite joint position command [rad]
  double ft_faulty_s_[2] = {0.0, 0.0};  ///< [s] how long each F/T sensor has been faulty without a break
  ControllerOutput out_;
};

}  // namespace dcmwalk::controller
