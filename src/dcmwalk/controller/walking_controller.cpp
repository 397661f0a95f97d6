#include "dcmwalk/controller/walking_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/controller/level_landing.hpp"
#include "dcmwalk/planner/liftoff_delay.hpp"

namespace dcmwalk::controller {

namespace {

using Clock = std::chrono::steady_clock;

double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

model::Pose flatPose(const model::Pose& P) {
  model::Pose F;
  F.p = P.p;
  F.p.z() = 0.0;
  F.R = rotZ(yawOf(P.R));
  return F;
}

model::Pose poseOf(const planner::FootSample& f) {
  model::Pose P;
  P.p = f.W_p;
  P.R = f.W_R;
  return P;
}

/// Heading of the feet from their sole orientations.
double meanYaw(const Eigen::Matrix3d& W_R_L, const Eigen::Matrix3d& W_R_R) {
  return feetHeading(yawOf(W_R_L), yawOf(W_R_R));
}

bool allFinite(const estimation::SensorInput& in) {
  return in.s.allFinite() && in.s_dot.allFinite() && in.W_R_imu.allFinite() && in.imu_omega.allFinite() &&
         in.L_wrench.allFinite() && in.R_wrench.allFinite() &&
         (in.imu_acc.allFinite() || in.imu_acc.array().isNaN().all());  // all NaN: no accelerometer
}

}  // namespace

using planner::footGeometryOf;

double feetHeading(double a, double b) { return std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b)); }

planner::FootPose flatFootPose(const model::Pose& P) {
  planner::FootPose f;
  f.W_p = P.p;
  f.W_p.z() = 0.0;
  f.yaw = yawOf(P.R);
  return f;
}

WalkingController::WalkingController() = default;
WalkingController::~WalkingController() = default;

void WalkingController::initialize(const ControllerParams& params, const model::RobotModel& model) {
  if (!(params.dt > 0) || !std::isfinite(params.dt))
    throw ConfigError(expectedGot("sim.control_dt", "a control period > 0 s", params.dt));
  validateParams(params.planner, "planner");
  validateParams(params.timing, "controller");
  p_ = params;
  m_ = &model;
  md_ = std::make_unique<model::RobotData>(model);
  omega_ = p_.planner.omega();
  const int n = model.nJoints();
  est_.initialize(p_.estimation, model, omega_, p_.dt);
  use_mpc_ = p_.dcm_controller.type == "mpc";
  anchor_mode_ = p_.estimation.anchor == "odometry"   ? AnchorMode::odometry
                 : p_.estimation.anchor == "reanchor" ? AnchorMode::reanchor
                                                      : AnchorMode::planned;
  anchor_on_load_ = anchor_mode_ == AnchorMode::reanchor && p_.estimation.anchor_switch == "load";
  inst_.initialize(p_.dcm_controller.instantaneous, omega_);
  if (use_mpc_) {
    mpc_.initialize(p_.dcm_controller.mpc);
    mpc_in_ = mpc_.makeInput();
    mpc_in_.omega = omega_;
  }
  const bool stiff_servo = p_.wholebody.mode == "position";  // the servo model of zmp_com.hpp
  zc_.initialize(p_.zmp_com, omega_, p_.dt, stiff_servo);
  if (stiff_servo && !p_.feedforward_only)
    simplified::checkZmpLoopMargin(p_.zmp_com, omega_, p_.dt, zc_.cutoffHz(), "zmp_com.zmp_cutoff_hz");
  adapter_.initialize(p_.step_adjustment, omega_);
  recovery_edge_ = p_.step_adjustment.recovery_dcm == "edge";
  tip_.initialize(p_.tip_hold);
  p_.wholebody.dt = p_.dt;
  ik_.initialize(p_.wholebody, model);
  foot_geom_ = footGeometryOf(model.config());
  fcop_.initialize(p_.foot_cop, foot_geom_, p_.dt);
  validateParams(p_.swing_zmp, "swing_zmp");
  validateParams(p_.step_timing, "step_timing");
  hip_standing_only_ = p_.wholebody.angular_momentum_dcm_phases == "standing";
  const bool lat_on = p_.wholebody.angular_momentum_dcm_lateral_gain > 0.0;
  const std::string& lw = p_.wholebody.angular_momentum_dcm_lateral_walking;
  hip_lateral_mode_ = !lat_on || lw == "phases" ? LateralHip::phases
                      : lw == "edge"            ? LateralHip::edge
                                                : LateralHip::cmp;
  hip_lateral_ds_ = p_.wholebody.angular_momentum_dcm_lateral_double_support && lat_on;
  swing_zmp_.initialize(p_.swing_zmp, p_.dt);
  torso_frame_ = p_.wholebody.torso_frame.empty()
                     ? model.torsoFrame()
                     : model.frameIndex(p_.wholebody.torso_frame, "wholebody.torso_frame");
  in_.s = Eigen::VectorXd::Zero(n);
  in_.s_dot = Eigen::VectorXd::Zero(n);
  inst_in_.dt = p_.dt;
  zc_in_.dt = p_.dt;
  out_ = ControllerOutput();
  out_.position_mode = p_.wholebody.mode == "position";
  out_.s_des = model.homePosture();
  out_.s_dot_des = Eigen::VectorXd::Zero(n);
  s_safe_ = model.homePosture();
  out_.estimate.nu = Eigen::VectorXd::Zero(6 + n);
  out_.estimate.s = Eigen::VectorXd::Zero(n);
  out_.estimate.s_dot = Eigen::VectorXd::Zero(n);
  footsteps_.reserve(256);
  reset();
}

void WalkingController::reset(const model::Pose& W_H_left) {
  W_H_left0_ = flatPose(W_H_left);
  started_ = false;
  first_tick_ = true;
  have_input_ = false;
  input_ok_ = false;
  replans_ = 0;
  reanchors_ = 0;
  foot_load_.reset();
  anchor_due_ = NAN;
  adjustments_ = recoveries_ = 0;
  swing_seen_ = false;
  liftoff_delays_ = 0;
  ds_delayed_ = 0.0;
  ds_after_adjust_ = in_ss_ = false;
  adj_seen_ = 0;
  recovering_ = recovery_swung_ = recovery_plan_ = false;
  tip_.reset();
  level_c_[0].setZero();
  level_c_[1].setZero();
  t_last_ = NAN;
  pending_.clear();
  footsteps_.clear();
  out_.walking = false;
  out_.fault = ControllerFault();
  out_.safe_stop = SafeStopStatus();
  poison_ = 0;
  ft_faulty_s_[0] = ft_faulty_s_[1] = 0.0;
  if (m_) s_safe_ = m_->homePosture();
  ik_.reset();
  fcop_.reset();
  inst_.reset();
  if (use_mpc_) mpc_.reset();
}

double WalkingController::planEndTime() const { return started_ ? t_plan0_ + plan_.duration() : NAN; }

void WalkingController::setInput(const estimation::SensorInput& in, double t) {
  if (!m_) throw ConfigError("controller: initialize() before setInput()");
  const int n = m_->nJoints();
  if (in.s.size() != n || in.s_dot.size() != n)
    throw ConfigError(expectedGot("sensors.s, sensors.s_dot", "size " + std::to_string(n) + " (the controlled joints)",
                                  std::to_string(in.s.size()) + ", " + std::to_string(in.s_dot.size())));
  input_ok_ = allFinite(in) && std::isfinite(t);
  if (!input_ok_) return;  // the previous readings and command are kept
  if (!started_) s_safe_ = in.s;  // until the first command, the safe posture is where the robot stands
  in_.s = in.s;
  in_.s_dot = in.s_dot;
  in_.W_R_imu = in.W_R_imu;
  in_.imu_omega = in.imu_omega;
  in_.imu_acc = in.imu_acc;
  in_.L_wrench = in.L_wrench;
  in_.R_wrench = in.R_wrench;
  t_ = t;
  have_input_ = true;
  if (!started_) start();
}

void WalkingController::start() {
  // The left sole anchors the odometry at its given pose; one estimate gives the right sole by kinematics.
  est_.reset(estimation::Anchor::left, W_H_left0_);
  est_.setInput(in_);
  est_.advance();
  const auto& es = est_.output();
  const planner::FootPose fl = flatFootPose(es.W_H_L), fr = flatFootPose(es.W_H_R);
  // At rest until a command arrives: a plan to where the robot stands (no footsteps), sampled at its start.
  const Eigen::Vector3d mid = 0.5 * (fl.W_p + fr.W_p);
  const double heading = meanYaw(es.W_H_L.R, es.W_H_R.R);
  // The rest stance is the feet as they stand: with the planner's own step_width_nominal, a width other than the
  // feet's (planner.step_width_nominal=0.14, iCub's feet 0.16 m apart) made this goal plan take corrective steps,
  // the resting references shifted the CoM 6 cm over one foot, and the first command's plan (from rest, CoM at
  // the centre) met it with a DCM error that saturated the ZMP: the robot rocked and fell at its first step.
  planner::PlannerParams rest_params = p_.planner;
  const double w_feet = std::abs((rotZ(-heading) * (fl.W_p - fr.W_p)).y());
  if (w_feet < rest_params.step_length_max && w_feet < rest_params.step_length_backward_max && w_feet > 0.0) {
    rest_params.step_width_min = std::min(rest_params.step_width_min, w_feet);
    rest_params.step_width_nominal = w_feet;
  }
  try {
    plan_ = planner::planWalk(rest_params, footGeometryOf(m_->config()), fl, fr,
                              planner::WalkCommand::goal(mid.x(), mid.y(), heading));
  } catch (const std::exception&) {  // that width breaks another gait limit: the configured one, as before
    plan_ = planner::planWalk(p_.planner, footGeometryOf(m_->config()), fl, fr,
                              planner::WalkCommand::goal(mid.x(), mid.y(), heading));
  }
  t_plan0_ = t_;
  resting_ = true;
  started_ = true;
  planner::PlanSample ps0;  // from the CoM height the robot stands at to the plan's (com_height_transition.hpp)
  plan_.sample(0.0, ps0);
  com_height_.start(t_, es.W_p_com.z(), ps0.W_p_com.z(), p_.planner.com_height_speed);
  for (const auto& c : pending_) planCommand(c);
  pending_.clear();
}

void WalkingController::setCommand(const planner::WalkCommand& command) {
  planner::checkCommand(p_.planner, command);
  if (out_.safe_stop.active)
    throw PlanError(std::string("safe_stop: the walk was stopped at ") + std::to_string(out_.safe_stop.t) +
                    " s after a fault of " + out_.safe_stop.signal + " (" + out_.safe_stop.reason +
                    "); a stopped controller takes no new command until it is reset");
  if (!started_) {
    pending_.push_back(command);
    return;
  }
  planCommand(command);
}

void WalkingController::planCommand(const planner::WalkCommand& cmd) {
  const double tp = std::clamp(t_ - t_plan0_, 0.0, plan_.duration());
  planner::WalkingPlan next;
  if (resting_) {  // from rest: a fresh plan from the feet where they stand
    planner::PlanSample ps;
    plan_.sample(tp, ps);
    planner::FootPose fl, fr;
    fl.W_p = ps.feet[0].W_p;
    fl.yaw = yawOf(ps.feet[0].W_R);
    fr.W_p = ps.feet[1].W_p;
    fr.yaw = yawOf(ps.feet[1].W_R);
    planner::PlannerParams pp = p_.planner;  // the first lift-off waits for the CoM height transition
    pp.initial_double_support_duration =
        std::max(pp.initial_double_support_duration, std::min(20.0, com_height_.endTime() - t_));
    next = planner::planWalk(pp, footGeometryOf(m_->config()), fl, fr, cmd);
  } else {
    next = planner::replan(plan_, tp, cmd);
    ++replans_;
  }
  installPlan(std::move(next));
}

void WalkingController::installPlan(planner::WalkingPlan&& next) {
  // Footsteps: those landed (and a swing in progress, which the new plan keeps first) stay in the history.
  while (!footsteps_.empty() && footsteps_.back().t_touchdown > t_) footsteps_.pop_back();
  for (planner::Footstep f : next.footsteps()) {
    f.t_liftoff += t_;
    f.t_touchdown += t_;
    if (f.t_touchdown > t_) footsteps_.push_back(f);
  }
  plan_ = std::move(next);
  t_plan0_ = t_;
  resting_ = false;
}

void WalkingController::setGoalInStanceFrame(double x, double y, double yaw) {
  if (!started_) throw ConfigError("controller: a goal in the stance frame needs a first tick (setInput)");
  planner::PlanSample ps;
  plan_.sample(std::clamp(t_ - t_plan0_, 0.0, plan_.duration()), ps);
  const double h = meanYaw(ps.feet[0].W_R, ps.feet[1].W_R);
  const Eigen::Vector3d mid = 0.5 * (ps.feet[0].W_p + ps.feet[1].W_p);
  const Eigen::Vector3d g = rotZ(h) * Eigen::Vector3d(x, y, 0.0);
  setCommand(planner::WalkCommand::goal(mid.x() + g.x(), mid.y() + g.y(), wrapAngle(yaw + h)));
}

void WalkingController::stop() {
  if (!started_) {
    pending_.clear();
    return;
  }
  if (resting_ || t_ - t_plan0_ >= plan_.duration()) return;  // already at rest
  setCommand(planner::WalkCommand::velocity(0.0, 0.0, 0.0));
}

// ------------------------------------------------------------------------------------------------ the tick
bool WalkingController::advance() {
  if (!have_input_ || !input_ok_) return false;
  if (out_.fault.active) {
    holdSafePosture();
    return false;
  }
  const auto& es = out_.estimate;
  const auto& ps = out_.ref;
  const auto t0 = Clock::now();
  inst_in_.dt = zc_in_.dt = tickPeriod(p_.timing, p_.dt, t_, t_last_);  // a late tick: the elapsed time
  pausePlan(lateTickPause(p_.timing, p_.dt, t_, t_last_));               // or the plan waits (pause)
  ik_.setPeriod(zc_in_.dt);
  estimate();
  if (!guard(es.W_xi.allFinite() && es.W_p_com.allFinite() && es.nu.allFinite() && es.W_H_B.p.allFinite() &&
                 es.W_H_B.R.allFinite() && es.W_zmp.allFinite(),
             "estimation", "estimate (W_xi, W_p_com, nu, W_H_B, W_zmp)"))
    return false;
  checkSafeStop();
  const auto t1 = Clock::now();
  adjustSteps();
  trackAdjustedSwing();
  delayLiftoff();
  sampleReferences();
  if (poison_ == 1) out_.ref.W_xi.x() = NAN, poison_ = 0;  // injectNonFinite (tests)
  if (!guard(ps.W_xi.allFinite() && ps.W_p_com.allFinite() && ps.W_v_com.allFinite() &&
                 (!use_mpc_ || mpc_in_.W_xi_ref.allFinite()),
             "references", "plan sample (W_xi, W_p_com, W_v_com, MPC previews)"))
    return false;
  const auto t2 = Clock::now();
  runDcmController();
  if (poison_ == 2) out_.W_zmp_des.x() = NAN, poison_ = 0;
  if (!guard(out_.W_zmp_des.allFinite(), "dcm_controller", "W_zmp_des")) return false;
  const auto t3 = Clock::now();
  runZmpCom();
  if (poison_ == 3) out_.W_com_des.x() = NAN, poison_ = 0;
  if (!guard(out_.W_com_des.allFinite() && out_.W_com_dot_des.allFinite(), "zmp_com", "W_com_des, W_com_dot_des"))
    return false;
  const auto t4 = Clock::now();
  runWholeBody();
  if (poison_ == 4) out_.s_dot_des[0] = NAN, poison_ = 0;
  if (!guard(out_.s_des.allFinite() && out_.s_dot_des.allFinite(), "wholebody", "s_des, s_dot_des")) return false;
  const auto t5 = Clock::now();
  first_tick_ = false;
  t_last_ = t_;
  s_safe_ = out_.s_des;
  out_.times = {us(t0, t1), us(t1, t2), us(t2, t3), us(t3, t4), us(t4, t5), us(t0, t5)};
  return true;
}

void WalkingController::injectNonFinite(const std::string& block) {
  const char* names[] = {"references", "dcm_controller", "zmp_com", "wholebody"};
  for (int k = 0; k < 4; ++k)
    if (block == names[k]) {
      poison_ = k + 1;
      return;
    }
  throw ConfigError(expectedGot("injectNonFinite", "references, dcm_controller, zmp_com or wholebody", block));
}

bool WalkingController::guard(bool finite, const char* block, const char* signal) {
  if (finite) return true;
  out_.fault.active = true;
  out_.fault.block = block;
  out_.fault.signal = signal;
  out_.fault.t = t_;
  holdSafePosture();
  return false;
}

// Safe stop (safe_stop.hpp): a F/T sensor faulty too long (or both at once) while walking stops the walk. stop()
// replans once (the planner allocates, on that tick only, as a step adjustment does).
void WalkingController::checkSafeStop() {
  const auto& es = out_.estimate;
  for (int f = 0; f < 2; ++f) ft_faulty_s_[f] = es.ft_fault[f] != estimation::FtFault::none ? ft_faulty_s_[f] + p_.dt : 0.0;
  const bool walking = planRunning();
  if (out_.safe_stop.active || out_.safe_stop.refused || !walking || !safeStopDue(p_.safe_stop, ft_faulty_s_))
    return;
  const int f = ft_faulty_s_[0] >= ft_faulty_s_[1] ? 0 : 1;
  try {
    if (p_.safe_stop.gait == "beside") {  // the back foot steps up beside the front one (safe_stop.hpp)
      const auto& ps = out_.ref;
      planner::FootPose ft[2] = {{ps.feet[0].W_p, ps.feet[0].yaw}, {ps.feet[1].W_p, ps.feet[1].yaw}};
      if (ps.phase != planner::Phase::DoubleSupport) {  // the swing in progress lands where it was planned
        const auto& sw = plan_.footsteps()[ps.step_index];
        ft[static_cast<int>(sw.foot)] = sw.pose;
      }
      const Eigen::Vector3d g =
          besideGoal(ft[0].W_p.head<2>(), ft[0].yaw, ft[1].W_p.head<2>(), ft[1].yaw, ps.heading);
      setCommand(planner::WalkCommand::goal(g.x(), g.y(), g.z()));
    } else {
      stop();
    }
  } catch (const std::exception&) {  // PlanError: no stop from this state (e.g. the robot already falling)
    out_.safe_stop.refused = true;
    return;
  }
  out_.safe_stop = {true, f == 0 ? "L_wrench" : "R_wrench", estimation::ftFaultName(es.ft_fault[f]), t_};
  out_.plan_time = 0.0;
  plan_.sample(0.0, out_.ref);
  com_height_.apply(t_, out_.ref.W_p_com.z(), out_.ref.W_v_com.z());
}

// controller.integration = pause (tick_period.hpp): after a late tick the plan's clock is delayed by the lost
// periods, so the references resume where the held robot stopped; the footsteps not yet landed move with it.
void WalkingController::pausePlan(double lost) {
  if (!(lost > 0.0) || resting_) return;
  t_plan0_ += lost;
  for (auto it = footsteps_.rbegin(); it != footsteps_.rend() && it->t_touchdown > t_last_; ++it) {
    it->t_liftoff += lost;
    it->t_touchdown += lost;
  }
}

void WalkingController::holdSafePosture() {
  out_.s_dot_des.setZero();
  if (out_.position_mode) out_.s_des = s_safe_;
  else out_.s_des = in_.s;  // velocity servo: zero velocities; s_des is only reported
}

void WalkingController::estimate() {
  // How a new stance foot enters the leg odometry (estimation.anchor):
  //  - reanchor (default): at its estimated pose, the remaining plan and the IK's world moved onto it
  //    (reanchorPlan): plan, estimate and IK stay in one frame, and the plan follows where the feet land.
  //  - planned: at its planned footstep pose. The estimate jumps back onto the plan at each switch (by one step's
  //    landing error, mm) and the true robot drifts from the plan by the sum of them (see reanchorPlan).
  //  - odometry (diagnostics): at its estimated pose, the plan unchanged. Measured (10 m, 0.2 m/s): the estimated
  //    feet drift ~1 mm inward per step from the plan while the position-mode IK keeps them on it in its own
  //    integrated world; layers 2-3 then disagree by the accumulated drift and the robot falls sideways after
  //    20-30 steps.
  out_.t = t_;
  out_.plan_time = std::clamp(t_ - t_plan0_, 0.0, plan_.duration());
  plan_.sample(out_.plan_time, out_.ref);
  com_height_.apply(t_, out_.ref.W_p_com.z(), out_.ref.W_v_com.z());
  const auto& ps = out_.ref;
  if (anchor_mode_ == AnchorMode::reanchor) {
    switchAnchor(ps);
  } else if (ps.phase != planner::Phase::DoubleSupport) {
    const auto a = ps.phase == planner::Phase::LeftStance ? estimation::Anchor::left : estimation::Anchor::right;
    if (anchor_mode_ == AnchorMode::planned) est_.setAnchor(a, poseOf(ps.feet[a == estimation::Anchor::left ? 0 : 1]));
    else est_.setAnchor(a);
  }
  est_.setPlannedSwing(!ps.feet[0].in_contact, !ps.feet[1].in_contact);
  est_.setInput(in_);
  est_.advance();
  out_.estimate = est_.output();
}

// The foot that carries the robot, for re-anchoring: the stance foot in single support; in double support, the
// foot that landed last, from estimation.anchor_switch_lead before the other foot lifts off (but not before it has
// taken weight: touchdown + min(0.1 s, half the double support), as the foot-placement metric). False in the
// initial double support and in one that follows a replan's merge (the landed footstep belongs to the previous
// plan): the stance foot takes over at the next single support.
bool WalkingController::landedFoot(const planner::PlanSample& ps, estimation::Anchor& a) const {
  if (ps.phase != planner::Phase::DoubleSupport) {
    a = ps.phase == planner::Phase::LeftStance ? estimation::Anchor::left : estimation::Anchor::right;
    return true;
  }
  const auto& steps = plan_.footsteps();
  const int k = ps.step_index - 1, n = static_cast<int>(steps.size());
  if (k < 0 || k >= n) return false;
  const double ds = ps.step_index < n ? steps[ps.step_index].t_liftoff - steps[k].t_touchdown : 0.2;
  const double t_td = steps[k].t_touchdown;
  if (ps.t < std::max(t_td + std::min(0.1, 0.5 * ds), t_td + ds - p_.estimation.anchor_switch_lead)) return false;
  a = steps[k].foot == planner::Foot::Left ? estimation::Anchor::left : estimation::Anchor::right;
  return true;
}

// estimation.anchor = reanchor: the landed foot (landedFoot) becomes the anchor when it is due, and the plan moves
// onto it (reanchorPlan). With estimation.anchor_switch = load the plan still moves when the switch is due (the
// references as with planned), but the estimator's anchor moves only once the landed foot carries load (FootLoad on
// the previous estimate's F/T normal forces, anchor_load_on / _off), anchor_load_wait_max after it came due at the
// latest, and at once while an F/T sensor is faulty (its force is a substitute). Measured: moving the plan at the
// late switch instead changed the desired DCM by 0.7-5.5 cm in one tick (instantaneous+velocity, 7.5-8.0 N s out
// over the stance foot, seeds 0-1), against 0.24-0.40 cm at the planned time (0.27 cm a tick anyway).
void WalkingController::switchAnchor(const planner::PlanSample& ps) {
  if (anchor_on_load_) {
    const Eigen::Vector2d f = normalForces();
    const auto& e = p_.estimation;
    foot_load_.update(f(0), f(1), e.anchor_load_on, e.anchor_load_off, e.min_normal_force);
  }
  estimation::Anchor landed;
  if (!landedFoot(ps, landed) || landed == est_.output().anchor) {
    anchor_due_ = NAN;
    return;
  }
  if (!anchor_on_load_) {
    est_.setAnchor(landed);
    reanchorPlan(landed);
    return;
  }
  const int f = landed == estimation::Anchor::left ? 0 : 1;
  if (!std::isfinite(anchor_due_)) {  // due: the plan moves onto the landed foot now, as with planned
    anchor_due_ = t_;
    reanchorPlan(landed);
  }
  if (!foot_load_.loaded[f] && ftTrusted() && t_ - anchor_due_ < p_.estimation.anchor_load_wait_max) return;
  anchor_due_ = NAN;
  est_.setAnchor(landed);
}

// Re-anchoring (estimation.anchor = reanchor): the new stance foot `a` has entered the leg odometry at its estimated
// pose (no jump in the estimate). The plan, the footsteps still to land and the position-mode IK's integrated
// world are moved by the rigid motion of the ground plane T that takes the foot's planned pose onto its
// estimated one (x, y and yaw; the yaw is the IMU's). The remaining footsteps are then placed from where the foot
// landed, and plan, estimate and IK stay in one frame: the joint command is continuous, the references move by
// T (the landing error, mm), which is what the controller measured of it. The ZMP-CoM block's integrated CoM is
// in the estimator's world, which does not move.
void WalkingController::reanchorPlan(estimation::Anchor a) {
  const int f = a == estimation::Anchor::left ? 0 : 1;
  const model::Pose& E = f == 0 ? est_.output().W_H_L : est_.output().W_H_R;  // where the foot landed
  const planner::FootSample& P = out_.ref.feet[f];                             // where it was planned
  const double dyaw = wrapAngle(yawOf(E.R) - P.yaw);
  model::Pose T;
  T.R = rotZ(dyaw);
  const Eigen::Matrix2d R2 = T.R.topLeftCorner<2, 2>();
  T.p.head<2>() = E.p.head<2>() - R2 * P.W_p.head<2>();
  plan_.moveRigidly(T.p.head<2>(), dyaw);
  for (auto it = footsteps_.rbegin(); it != footsteps_.rend() && it->t_touchdown > t_; ++it) {
    it->pose.W_p.head<2>() = R2 * it->pose.W_p.head<2>() + T.p.head<2>();
    it->pose.yaw += dyaw;
  }
  ik_.moveWorld(T);
  zmp_des_prev_ = R2 * zmp_des_prev_ + T.p.head<2>();
  plan_.sample(out_.plan_time, out_.ref);
  ++reanchors_;
}

void WalkingController::sampleReferences() {
  out_.walking = planRunning();
  swing_zmp_.update(plan_, out_.plan_time, out_.ref);  // zero when off (swing_zmp.hpp)
  if (!use_mpc_) return;
  const double tp = out_.plan_time, T = p_.dcm_controller.mpc.T;
  const int N = p_.dcm_controller.mpc.horizon;
  Eigen::Vector2d xi, xid;
  for (int i = 0; i <= N; ++i) {
    plan_.dcmAt(tp + i * T, xi, xid);
    mpc_in_.W_xi_ref.col(i) = xi;
  }
  if (p_.dcm_controller.mpc.constrain_horizon) {
    for (int i = 0; i < N; ++i) {
      plan_.supportAt(tp + i * T, sp_);
      mpc_in_.support[i] = sp_.halfPlanes();
    }
  } else {
    mpc_in_.support[0] = out_.ref.support.halfPlanes();
  }
  widenForHip(mpc_in_.support[0]);
  holdSagittalZmp(mpc_in_.support[0]);
}

// step_adjustment.hold_lateral_error (step_adapter.hpp): in the double support after a retargeted swing, while the
// measured DCM is off the plan sideways by more than that, the MPC's ZMP r_0 gets one more half-plane,
// h' r >= min(h' xi - hold_behind, max over the polygon of h' v - 5 mm): no ZMP far behind the DCM along the heading
// (which drives it forward), and the polygon non-empty. No-op when off, outside that double support, or when the
// polygon has no free row (HalfPlanes::kMax).
void WalkingController::holdSagittalZmp(planner::HalfPlanes& hp) const {
  const auto& sa = p_.step_adjustment;
  const auto& ps = out_.ref;
  if (!(sa.hold_lateral_error > 0.0) || !ds_after_adjust_ || recovery_plan_ || !out_.walking ||
      ps.phase != planner::Phase::DoubleSupport || hp.n >= planner::HalfPlanes::kMax)
    return;
  const Eigen::Vector2d h(std::cos(ps.heading), std::sin(ps.heading));
  const Eigen::Vector2d lat(-h.y(), h.x());
  const Eigen::Vector2d& xi = out_.estimate.W_xi;
  if (std::abs(lat.dot(xi - ps.W_xi)) <= sa.hold_lateral_error) return;
  double front = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < ps.support.n; ++i) front = std::max(front, h.dot(ps.support.W_v[i]));
  hp.A.row(hp.n) = -h.transpose();
  hp.b[hp.n] = -std::min(h.dot(xi) - sa.hold_behind, front - 0.005);
  ++hp.n;
}

// angular_momentum_dcm_lateral_cmp_margin m (with the lateral hip strategy's edge or cmp gate): in
// single support the stance polygon of the MPC and of the step adapter reaches m beyond the stance sole's outer edge
// (each half-plane moved by max(0, a_i' w), w = m along the sole's outward axis: the polygon swept by w), so that
// their ZMP, a centroidal moment pivot, may use the hip strategy's offset past the CoP: a plan the step adapter
// installs then counts on it, and the estimate falls behind that plan, which opens the edge gate. Without it the
// replans plan the DCM's return with the CoP on the edge alone, and the MPC, tracking them, moves its ZMP inward as
// the strategy pulls the DCM back (session 10, docs/pushes.md).
// With angular_momentum_dcm_lateral_double_support also in double support, beyond the outer edge of the foot on the
// DCM's side (lateralSide).
void WalkingController::widenForHip(planner::HalfPlanes& hp) const {
  const double m = p_.wholebody.angular_momentum_dcm_lateral_cmp_margin;
  const auto& ps = out_.ref;
  const bool ds = ps.feet[0].in_contact == ps.feet[1].in_contact;
  if (m <= 0.0 || hip_lateral_mode_ == LateralHip::phases || (ds && !(hip_lateral_ds_ && ps.feet[0].in_contact)))
    return;
  const OuterEdge st = outerEdge(ds ? lateralSide() : ps.feet[0].in_contact);
  const Eigen::Vector2d w = m * st.out;
  // angular_momentum_dcm_lateral_cmp_outward: only while the DCM is outward of the sole's origin (without it a push
  // that does not go out over the stance foot got the widened polygon too: mpc+position double support backward
  // 13.0 -> 11.0 N s, seeds 0-3; 14.0 with it; docs/pushes.md session 10)
  const bool outward = w.dot(out_.estimate.W_xi - st.origin) > 0.0;
  if (p_.wholebody.angular_momentum_dcm_lateral_cmp_outward && !outward) return;
  for (int i = 0; i < hp.n; ++i) hp.b[i] += std::max(0.0, hp.A.row(i).dot(w));
}

void WalkingController::runDcmController() {
  const auto& es = out_.estimate;
  const auto& ps = out_.ref;
  if (first_tick_) zmp_des_prev_ = es.zmp_valid ? es.W_zmp : ps.W_zmp;
  if (use_mpc_) {
    mpc_in_.W_xi = es.W_xi;
    mpc_in_.W_r_prev = zmp_des_prev_;
    swing_zmp_.shrink(mpc_in_.support[0]);  // r + Delta in the polygon too (a no-op when off)
    mpc_.setInput(mpc_in_);
    out_.dcm_status = mpc_.advance();
    out_.W_zmp_des = mpc_.output().W_r_zmp;
  } else {
    inst_in_.W_xi = es.W_xi;
    inst_in_.W_xi_ref = ps.W_xi;
    inst_in_.W_xi_ref_dot = ps.W_xi_dot;
    inst_in_.support = ps.support.halfPlanes();
    swing_zmp_.shrink(inst_in_.support);
    inst_.setInput(inst_in_);
    out_.dcm_status = inst_.advance();
    out_.W_zmp_des = inst_.output().W_r_zmp;
  }
  zmp_des_prev_ = out_.W_zmp_des;
}

void WalkingController::runZmpCom() {
  const auto& es = out_.estimate;
  const auto& ps = out_.ref;
  if (first_tick_) zc_.reset(es.W_p_com.head<2>(), false);
  zc_in_.W_x = es.W_p_com.head<2>();
  zc_in_.W_x_ref = ps.W_p_com.head<2>();
  zc_in_.W_x_dot_ref = ps.W_v_com.head<2>();
  zc_in_.W_r_ref = out_.W_zmp_des + swing_zmp_.delta();  // the CoP expected with the swing leg (swing_zmp.hpp)
  zc_in_.W_r = es.W_zmp_raw;  // unfiltered: the block's own low-pass is part of its loop design
  zc_in_.r_valid = es.zmp_valid;
  zc_in_.W_x_dot = es.W_v_com.head<2>();
  zc_in_.walking = out_.walking;
  zc_in_.bound_offset = !recovery_plan_;
  // Tip hold (tip_hold.hpp): while the robot rocks on a foot edge eq. 13 sees no error (the measured CoM and
  // ZMP replaced by their references), so the desired CoM moves with the reference velocity only (standing: it
  // stays); continuous at both ends. Off (tip_hold.enabled = false): eq. 13 on the measurements every tick.
  const double tilt = std::acos(std::clamp(es.W_H_B.R(2, 2), -1.0, 1.0));
  if (!first_tick_ && tip_.update(!out_.walking, es.L_wrench(2), es.R_wrench(2), tilt, zc_in_.dt)) {
    zc_in_.W_x = zc_in_.W_x_ref;
    zc_in_.W_r = zc_in_.W_r_ref;
    zc_in_.r_valid = true;
    zc_in_.W_x_dot = zc_in_.W_x_dot_ref;
  }
  zc_.setInput(zc_in_);
  zc_.advance();
  out_.W_com_des = zc_.output().W_x_des;
  out_.W_com_dot_des = zc_.output().W_x_dot_des;
}

void WalkingController::runWholeBody() {
  const auto& es = out_.estimate;
  const auto& ps = out_.ref;
  wb_in_.W_H_B = es.W_H_B;
  wb_in_.W_v_B = es.nu.head<6>();
  wb_in_.s = es.s;
  wb_in_.s_dot = es.s_dot;
  wb_in_.B_kinematics = &est_.kinematics();  // at (identity base, es.s): the velocity-mode IK reuses it
  wb_in_.W_H_L_ref = poseOf(ps.feet[0]);
  wb_in_.W_H_R_ref = poseOf(ps.feet[1]);
  wb_in_.W_v_L_ref << ps.feet[0].W_v, ps.feet[0].W_omega;
  wb_in_.W_v_R_ref << ps.feet[1].W_v, ps.feet[1].W_omega;
  runFootCop();
  levelLanding();
  if (p_.feedforward_only) {
    wb_in_.W_p_com_ref = ps.W_p_com;
    wb_in_.W_v_com_ref = ps.W_v_com;
  } else {
    wb_in_.W_p_com_ref << out_.W_com_des, ps.W_p_com.z();
    wb_in_.W_v_com_ref << out_.W_com_dot_des, ps.W_v_com.z();
  }
  if (first_tick_) {  // the torso keeps its initial orientation relative to the feet heading
    model::update(*m_, *md_, es.W_H_B, es.s);
    F_R_T_ = rotZ(-meanYaw(es.W_H_L.R, es.W_H_R.R)) * model::framePose(*m_, *md_, torso_frame_).R;
  }
  wb_in_.W_R_T_ref = rotZ(ps.heading) * F_R_T_;  // the plan's continuous heading (no average of wrapped yaws)
  // The IK's hip strategy (wholebody.angular_momentum_dcm_*). Standing only (angular_momentum_dcm_phases =
  // standing): on the edge-aware DCM, which follows the truth when both feet tip onto their toes (the estimate's
  // lags it by 2.5-4.6 cm, docs/pushes.md session 6), and no error while a plan runs. Measured (mpc+position, 13 N s
  // forward standing, seeds 0-1, gain 3): on the estimate's DCM seed 0 took a recovery step and fell; on the
  // edge-aware one both stand without a step (docs/pushes.md, session 8).
  if (hip_standing_only_)
    wb_in_.W_xi_error = out_.walking ? Eigen::Vector2d::Zero() : Eigen::Vector2d(es.W_xi_edge - ps.W_xi);
  else
    wb_in_.W_xi_error = es.W_xi - ps.W_xi;
  wb_in_.heading = ps.heading;  // the frame of the IK's momentum axes and hip strategies (qp_ik.hpp)
  if (hip_lateral_mode_ != LateralHip::phases && out_.walking) {  // the lateral part (heading y): the gated one
    const Eigen::Vector2d y_h(-std::sin(ps.heading), std::cos(ps.heading));
    wb_in_.W_xi_error += y_h * (lateralHipError(y_h) - y_h.dot(wb_in_.W_xi_error));
  }
  // wholebody.predict_phases walking_double_support: the velocity IK's delay predictor only while a plan runs with
  // both feet in contact (qp_ik.hpp "Delay prediction"); ignored by the IK with predict_phases always.
  wb_in_.predict = out_.walking && ps.feet[0].in_contact && ps.feet[1].in_contact;
  ik_.setInput(wb_in_);
  out_.ik_status = ik_.advance();
  const auto& io = ik_.output();
  out_.ik_warning = io.warning;
  out_.W_H_B_des = io.W_H_B_des;
  out_.s_des = out_.position_mode ? io.s_des : es.s;
  out_.s_dot_des = io.s_dot_cmd;
}

// The lateral hip strategy's error while a plan runs (angular_momentum_dcm_lateral_walking edge or cmp): the
// lateral part (along y_h, the heading's left axis) of the error the IK's hip strategy gets.
double WalkingController::lateralHipError(const Eigen::Vector2d& y_h) const {
  const auto& ps = out_.ref;
  const bool l = ps.feet[0].in_contact, r = ps.feet[1].in_contact;
  if (l == r) return l && hip_lateral_ds_ ? lateralDoubleSupportError(y_h) : 0.0;
  if (hip_lateral_mode_ == LateralHip::cmp) return lateralCmpError(y_h);
  return lateralEdgeError(y_h);
}

// edge: the estimate's lateral DCM error against the plan along y_h, only while the ankle has no more to give
// sideways: single support, the desired ZMP or the measured CoP (low-passed, es.W_zmp) within kEdge of the stance
// sole's outer edge or beyond it (outerEdge: in the sole's own lateral axis), and the error pointing out over that
// edge; zero otherwise, so that the IK's momentum decays with its tau. Why: a push out over the stance foot holds the CoP on that edge for the whole single support (session 9,
// docs/pushes.md), while plain walks never open the gate, and acting in every phase the strategy fell in the
// robustness grid (session 8: planner.com_height 0.55).
double WalkingController::lateralEdgeError(const Eigen::Vector2d& y_h) const {
  constexpr double kEdge = 0.005;  // [m]
  const auto& es = out_.estimate;
  const OuterEdge st = outerEdge(out_.ref.feet[0].in_contact);
  const double edge = st.dist - kEdge;
  // the desired ZMP, or the measured CoP (the desired ZMP of a clamped controller stays inside the edge)
  const bool at_edge = st.outward(out_.W_zmp_des) >= edge || (es.zmp_valid && st.outward(es.W_zmp) >= edge);
  const double e = y_h.dot(es.W_xi - out_.ref.W_xi);
  return at_edge && st.out.dot(y_h) * e > 0.0 ? e : 0.0;  // the error pointing out over the stance edge
}

// cmp: the desired ZMP's reach beyond the stance sole's outer edge (along its outward axis), which the MPC and the
// step adapter plan with angular_momentum_dcm_lateral_cmp_margin (widenForHip): a centroidal moment pivot the CoP
// cannot give, so the hip strategy has to; plus angular_momentum_dcm_lateral_capture_lead, along y_h; 0 inside.
double WalkingController::lateralCmpError(const Eigen::Vector2d& y_h) const {
  const auto& ps = out_.ref;
  const OuterEdge st = outerEdge(ps.feet[0].in_contact == ps.feet[1].in_contact ? lateralSide() : ps.feet[0].in_contact);
  const double beyond = st.outward(out_.W_zmp_des) - st.dist;
  if (beyond <= 0.0) return 0.0;
  return (beyond + p_.wholebody.angular_momentum_dcm_lateral_capture_lead) * st.out.dot(y_h);
}

WalkingController::OuterEdge WalkingController::outerEdge(bool left) const {
  const model::Pose& f = left ? out_.estimate.W_H_L : out_.estimate.W_H_R;
  const planner::SoleBox b = planner::soleBox(foot_geom_, left ? planner::Foot::Left : planner::Foot::Right, 0.0);
  return {f.p.head<2>(), (left ? 1.0 : -1.0) * f.R.col(1).head<2>().normalized(), left ? b.hi.y() : -b.lo.y()};
}

// In double support: the DCM is on the left foot's side of the feet's midpoint, along the heading's left axis.
bool WalkingController::lateralSide() const {
  const auto& es = out_.estimate;
  const Eigen::Vector2d y_h(-std::sin(out_.ref.heading), std::cos(out_.ref.heading));
  return y_h.dot(es.W_xi - 0.5 * (es.W_H_L.p + es.W_H_R.p).head<2>()) >= 0.0;
}

// angular_momentum_dcm_lateral_double_support: in double support, the DCM beyond the support polygon's outer edge
// sideways, i.e. the outer sole edge (its own lateral axis) of the foot on the DCM's side (y_h from the feet's
// midpoint), where the ankles cannot capture it. edge: the estimate's lateral error against the plan when it points
// out over that edge; cmp: as lateralCmpError on that foot.
double WalkingController::lateralDoubleSupportError(const Eigen::Vector2d& y_h) const {
  if (hip_lateral_mode_ == LateralHip::cmp) return lateralCmpError(y_h);
  const auto& es = out_.estimate;
  const OuterEdge f = outerEdge(lateralSide());
  if (f.outward(es.W_xi) - f.dist < 0.0) return 0.0;
  const double e = y_h.dot(es.W_xi - out_.ref.W_xi);
  return f.out.dot(y_h) * e > 0.0 ? e : 0.0;
}

// Foot CoP control (wholebody/foot_cop.hpp): the stance soles' references turned so that each foot's measured
// CoP follows its share of the desired ZMP. Off (foot_cop.enabled = false): the plan's references unchanged.
void WalkingController::runFootCop() {
  if (!p_.foot_cop.enabled && !p_.foot_cop.force_difference) return;
  const auto& es = out_.estimate;
  fcop_in_.L_wrench = es.L_wrench;  // a faulty sensor's: zero (sensor_monitor.hpp)
  fcop_in_.R_wrench = es.R_wrench;
  fcop_in_.W_H_L = es.W_H_L;
  fcop_in_.W_H_R = es.W_H_R;
  fcop_in_.W_zmp_des = out_.W_zmp_des;
  fcop_in_.L_stance = out_.ref.feet[0].in_contact;
  fcop_in_.R_stance = out_.ref.feet[1].in_contact;
  fcop_.setInput(fcop_in_);
  fcop_.advance();
  out_.foot_cop = fcop_.output();
  Eigen::Vector3d w_L = wb_in_.W_v_L_ref.tail<3>(), w_R = wb_in_.W_v_R_ref.tail<3>();
  fcop_.apply(0, wb_in_.W_H_L_ref.R, w_L, out_.position_mode);  // velocity IK: the rate only (foot_cop.hpp)
  fcop_.apply(1, wb_in_.W_H_R_ref.R, w_R, out_.position_mode);
  wb_in_.W_v_L_ref.tail<3>() = w_L;
  wb_in_.W_v_R_ref.tail<3>() = w_R;
  if (!p_.foot_cop.force_difference) return;
  // force-difference control (foot_cop.hpp): the feet's height references apart by dz; velocity IK: the rate only
  Eigen::Vector3d v_L = wb_in_.W_v_L_ref.head<3>(), v_R = wb_in_.W_v_R_ref.head<3>();
  fcop_.applyHeight(0, wb_in_.W_H_L_ref.p, v_L, out_.position_mode);
  fcop_.applyHeight(1, wb_in_.W_H_R_ref.p, v_R, out_.position_mode);
  wb_in_.W_v_L_ref.head<3>() = v_L;
  wb_in_.W_v_R_ref.head<3>() = v_R;
}

// Level landing (step_adjustment.level_landing: position-controlled IK; velocity IK only with
// level_landing_velocity_ik). The position-mode IK integrates its own model, in which the stance foot is where its
// reference puts it (flat). When the real stance foot is rolled or pitched on an edge by theta, the whole robot is
// turned by theta about it, and a foot that lands at the plan's height in the model hovers above the floor in the
// world: measured (mpc+position, nominal, seed 0, 6 N s push to the left in double support, foot CoP control on), the
// left stance foot rolled 2.8 deg on its outer edge and the right foot, planned down at 6.00 s, hovered 9.9 mm (ground
// truth; the estimate 8.1 mm; 0.16 m x sin 2.8 deg = 7.8 mm) and touched at 6.16 s, the end of the double support; the
// DCM overshot over it and the robot fell on the next step. The correction: the reference of the foot not carrying the
// robot (the swing foot in single support, the foot landed last in double support) is rotated about the stance sole's
// reference by the inverse of the stance foot's estimated tilt (its estimated sole orientation, the estimator's IMU
// tilt times the kinematics, against its reference: the yaw dropped) beyond a deadband, so that it meets the floor
// where the real stance foot has turned it, while the stance foot's measured CoP is at its sole's edge (a foot can turn
// only about an edge; with the CoP inside, the estimated tilt is the IMU's error). Per foot, the correction's rotation
// vector moves towards its target at most `level_landing_rate`, so the references stay continuous when the stance foot
// changes or the walk ends (target zero).
void WalkingController::levelLanding() {
  const auto& sa = p_.step_adjustment;
  if (!sa.level_landing || (!out_.position_mode && !sa.level_landing_velocity_ik)) return;
  const auto& ps = out_.ref;
  const auto& es = out_.estimate;
  Eigen::Vector3d target[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  int st = -1;
  if (out_.walking && ps.phase != planner::Phase::DoubleSupport) {
    st = ps.phase == planner::Phase::LeftStance ? 0 : 1;
  } else if (out_.walking) {
    const auto& steps = plan_.footsteps();
    const int k = ps.step_index - 1;
    if (k >= 0 && k < static_cast<int>(steps.size())) st = 1 - static_cast<int>(steps[k].foot);
  }
  const auto& w_st = st == 0 ? es.L_wrench : es.R_wrench;
  if (st >= 0 && estimation::copAtSoleEdge(w_st, m_->config(), st == 0 ? 1.0 : -1.0, sa.level_landing_edge_margin)) {
    const double deg = M_PI / 180.0;
    target[1 - st] = landingTilt((st == 0 ? es.W_H_L : es.W_H_R).R, (st == 0 ? wb_in_.W_H_L_ref : wb_in_.W_H_R_ref).R,
                                 sa.level_landing_deadband_deg * deg, sa.level_landing_max_deg * deg);
  }
  const double step = sa.level_landing_rate * zc_in_.dt;
  for (int f = 0; f < 2; ++f) {
    const Eigen::Vector3d d = target[f] - level_c_[f];
    const double dn = d.norm();
    level_c_[f] += dn > step ? Eigen::Vector3d(d * (step / dn)) : d;
    untilt(level_c_[f], (f == 0 ? wb_in_.W_H_R_ref : wb_in_.W_H_L_ref).p, f == 0 ? wb_in_.W_H_L_ref : wb_in_.W_H_R_ref,
           f == 0 ? wb_in_.W_v_L_ref : wb_in_.W_v_R_ref);
  }
}

// ------------------------------------------------------------------------------------------ step adjustment
// Online step adjustment (simplified/step_adapter.hpp). Walking, in single support: when the measured DCM has
// left the capture region of the stance foot, the swing in progress retargets (planner::adjustStep: the plan
// restarts from the measured DCM with the ZMP held where the adapter counts on it, so the DCM controller's
// error and its ZMP command carry on without a jump; the feet and CoM references are continuous). Standing:
// when the DCM leaves the support polygon, a recovery step and the other foot beside it (planner::recoverySteps).
// Replanning allocates, inside the planner only, and only on a tick that adjusts (a walk whose DCM stays
// capturable never does: test_controller's no-allocation test walks with step adjustment on).
void WalkingController::adjustSteps() {
  if (!p_.step_adjustment.enabled || first_tick_ || p_.feedforward_only) return;
  const bool walking = planRunning();
  // A recovery step started from the edge-aware DCM (step_adjustment.recovery_dcm = edge): the estimate uses the
  // edge-aware tilt correction until the recovery foot lands, then the flat-foot one again; no swing of the
  // recovery plan is adjusted (the estimate jumps by several cm at the anchor switch onto a foot tipped on its
  // toes, and the adapter, fed those jumps, moved the second step 0.3-0.5 m ahead: mpc+position, 12 N s forward).
  if (!walking) {
    recovering_ = recovery_plan_ = false;
    if (est_.usingEdgeTilt()) est_.useEdgeTilt(false);
  } else if (est_.usingEdgeTilt()) {
    if (out_.ref.phase != planner::Phase::DoubleSupport) recovery_swung_ = true;
    else if (recovery_swung_) est_.useEdgeTilt(false);
  }
  if (!walking || out_.ref.phase == planner::Phase::DoubleSupport) swing_seen_ = false;
  if (walking && out_.ref.phase != planner::Phase::DoubleSupport && !recovering_) adjustSwing();
  else if (!walking && p_.step_adjustment.standing_recovery) recoverStanding();
}

void WalkingController::adjustSwing() {
  const auto& sa = p_.step_adjustment;
  const auto& ps = out_.ref;
  const planner::Footstep& step = plan_.footsteps()[ps.step_index];
  const double tp = out_.plan_time, T_nom = step.t_touchdown - tp;
  if (!swing_seen_) {  // the swing's touchdown as planned at its lift-off (after any lift-off delay)
    swing_seen_ = true;
    td_first_ = t_plan0_ + step.t_touchdown;
  }
  if (T_nom < sa.remaining_min) return;  // too late to move the foot
  const int st = 1 - static_cast<int>(step.foot);
  // Not while the swing foot still carries the robot (step_adjustment.swing_unloaded_share; both F/T sensors
  // trusted): the adapter's law has the stance foot's CoP alone drive the DCM from now on, and the plan it installs
  // runs the DCM away from that CoP, which the DCM controller then enforces.
  const Eigen::Vector2d fz = normalForces();
  if (sa.swing_unloaded_share > 0.0 && ftTrusted() && fz[1 - st] > sa.swing_unloaded_share * fz.sum()) return;
  Eigen::Vector2d xi_td, xid_td;
  plan_.dcmAt(step.t_touchdown, xi_td, xid_td);
  adapter_in_.W_xi = out_.estimate.W_xi;
  adapter_in_.W_xi_td_nom = xi_td;
  adapter_in_.W_u_nom = step.pose.W_p.head<2>();
  adapter_in_.W_p_stance = ps.feet[st].W_p.head<2>();
  adapter_in_.stance_yaw = ps.feet[st].yaw;
  adapter_in_.swing_left = step.foot == planner::Foot::Left;
  adapter_in_.stance_foot = ps.support.halfPlanes();
  widenForHip(adapter_in_.stance_foot);
  adapter_in_.T_nom = T_nom;
  adapter_in_.T_min = std::min(T_nom, std::max(sa.remaining_min, sa.swing_min - (tp - step.t_liftoff)));
  adapter_in_.T_max = T_nom + sa.delay_max;
  if (sa.delay_from_first_plan)  // the delays of successive retargets add up to delay_max at most
    adapter_in_.T_max = std::max(T_nom, std::min(adapter_in_.T_max, td_first_ + sa.delay_max - (t_plan0_ + tp)));
  adapter_in_.W_p_swing = ps.feet[step.foot == planner::Foot::Left ? 0 : 1].W_p.head<2>();  // eq. (3)'s swing state
  adapter_in_.W_v_swing = ps.feet[step.foot == planner::Foot::Left ? 0 : 1].W_v.head<2>();
  adapter_in_.swing_elapsed = tp - step.t_liftoff;
  adapter_in_.horizontal_ratio = plan_.params().swing_horizontal_ratio;
  const simplified::StepAdapterOut& o = adapter_.solve(adapter_in_);
  if (o.capturable) return;
  if (sa.outward_only) {  // only steps that move the swing foot out towards its own side (step_adapter.hpp)
    const Eigen::Vector2d lat(-std::sin(adapter_in_.stance_yaw), std::cos(adapter_in_.stance_yaw));
    const Eigen::Vector2d fwd(lat.y(), -lat.x());
    const double side = adapter_in_.swing_left ? 1.0 : -1.0;
    const Eigen::Vector2d du = o.W_u - adapter_in_.W_u_nom;
    const double out = side * lat.dot(du);
    if (out < sa.replan_distance) return;
    // ... and pointing within outward_cone_deg of the outward direction (not a step back or ahead with a side part).
    if (sa.outward_cone_deg < 90.0 && std::abs(fwd.dot(du)) > out * std::tan(sa.outward_cone_deg * M_PI / 180.0))
      return;
  }
  if ((o.W_u - adapter_in_.W_u_nom).norm() < sa.replan_distance && std::abs(o.T - T_nom) < sa.replan_time) return;
  planner::StepAdjustment adj;
  adj.W_xi = adapter_in_.W_xi;
  adj.W_zmp = o.W_r;
  adj.W_u = o.W_u;
  adj.time_to_touchdown = o.T;
  try {
    installPlan(planner::adjustStep(plan_, tp, adj));
  } catch (const std::exception&) {
    return;  // the planner refused it (PlanError): the current plan goes on
  }
  ++adjustments_;
  out_.plan_time = 0.0;
  plan_.sample(0.0, out_.ref);
}

// Step timing (simplified/liftoff_timing.hpp): on the last tick of a double support before a lift-off, the
// lift-off waits delay_step more while the measured DCM is not capturable by the next stance foot and still inside
// the double-support polygon (planner::delayLiftoff regenerates the plan from its own state: no reference jumps).
// Independent of step_adjustment.enabled; not in a standing recovery plan. Replanning allocates, only on a tick
// that delays.
void WalkingController::delayLiftoff() {
  const auto& p = p_.step_timing;
  if (!p.enabled || first_tick_ || p_.feedforward_only) return;
  const auto& ps = out_.ref;
  const bool walking = planRunning();
  if (!walking || ps.phase != planner::Phase::DoubleSupport) {
    ds_delayed_ = 0.0;
    return;
  }
  if (recovery_plan_) return;
  const auto& steps = plan_.footsteps();
  if (ps.step_index < 0 || ps.step_index >= static_cast<int>(steps.size())) return;
  const planner::Footstep& step = steps[ps.step_index];
  const double tp = out_.plan_time;
  if (step.t_liftoff - tp > std::max(p.lead, p_.dt) + 1e-9) return;  // the lift-off is not near yet
  Eigen::Vector2d xi_td, xid_td;
  plan_.dcmAt(step.t_touchdown, xi_td, xid_td);
  plan_.supportAt(0.5 * (step.t_liftoff + step.t_touchdown), sp_);  // the next single support: its stance foot
  timing_in_.W_xi = out_.estimate.W_xi;
  timing_in_.W_xi_td_nom = xi_td;
  timing_in_.T = step.t_touchdown - tp;
  timing_in_.next_stance = sp_.halfPlanes();
  const int st = 1 - static_cast<int>(step.foot);
  planner::FootPose stance;
  stance.W_p = ps.feet[st].W_p;
  stance.yaw = ps.feet[st].yaw;
  timing_in_.W_c_stance = plan_.rectangleCentre(static_cast<planner::Foot>(st), stance);
  timing_in_.stance_yaw = stance.yaw;
  timing_in_.swing_left = step.foot == planner::Foot::Left;
  timing_in_.support = ps.support.halfPlanes();
  timing_in_.delayed = ds_delayed_;
  const Eigen::Vector2d fz = normalForces();  // the next stance foot's share (step_timing.load_share); 1 untrusted
  timing_in_.stance_load_share = ftTrusted() && fz.sum() > 1e-6 ? fz[st] / fz.sum() : 1.0;
  if (!simplified::liftoffTiming(p, omega_, timing_in_).delay) return;
  try {
    installPlan(planner::delayLiftoff(plan_, tp, p.delay_step));
  } catch (const std::exception&) {
    return;  // the planner refused it (PlanError): the current plan goes on
  }
  ds_delayed_ += p.delay_step;
  ++liftoff_delays_;
  out_.plan_time = 0.0;
  plan_.sample(0.0, out_.ref);
}

// Whether the double support in progress follows a single support whose swing was retargeted.
void WalkingController::trackAdjustedSwing() {
  const bool walking = planRunning();
  if (!walking || out_.ref.phase != planner::Phase::DoubleSupport) {
    if (!in_ss_) adj_seen_ = adjustments_;
    in_ss_ = walking;
    ds_after_adjust_ = walking && adjustments_ != adj_seen_;
    return;
  }
  in_ss_ = false;
}

void WalkingController::recoverStanding() {
  const auto& sa = p_.step_adjustment;
  const auto& ps = out_.ref;
  const bool edge = recovery_edge_;
  const Eigen::Vector2d xi = edge ? out_.estimate.W_xi_edge : out_.estimate.W_xi;
  planner::HalfPlanes shrunk = ps.support.halfPlanes();
  for (int i = 0; i < shrunk.n; ++i) shrunk.b[i] -= sa.zmp_margin;
  if (!(shrunk.violation(xi) > (edge ? sa.recovery_edge_margin : sa.standing_margin))) return;
  Eigen::Vector2d r;  // the ZMP reference starts at the polygon's point nearest to the DCM
  if (!planner::minimizeOverPolygon(Eigen::Vector2d::Ones(), xi, shrunk, r)) return;
  // The foot on the side the DCM went steps; the other one holds the ZMP at its point nearest to the DCM.
  const double h = ps.heading;
  const Eigen::Vector2d left(-std::sin(h), std::cos(h)), fwd(std::cos(h), std::sin(h));
  const Eigen::Vector2d mid = 0.5 * (ps.feet[0].W_p + ps.feet[1].W_p).head<2>();
  const planner::Foot swing = left.dot(xi - mid) >= 0.0 ? planner::Foot::Left : planner::Foot::Right;
  const int f = static_cast<int>(swing), st = 1 - f;
  // Not the foot the robot has tipped onto (the other one unloaded, the tip hold's case, tip_hold.hpp): lifting
  // it drops the robot. Measured (mpc+position, standing, 17.5 N s to the left, seed 0): the step fired 0.56 s after
  // the push with the right foot in the air and the base tilted 11.8 deg, and the robot fell as it lifted the left.
  const Eigen::Vector2d fz = normalForces();
  if (sa.recovery_keeps_loaded_foot && fz[st] < p_.tip_hold.trigger_share * fz.sum()) return;
  planner::FootPose stance_pose;
  stance_pose.W_p = ps.feet[st].W_p;
  stance_pose.yaw = ps.feet[st].yaw;
  const double tau = std::exp(omega_ * (sa.recovery_double_support + sa.recovery_swing));
  const double side = swing == planner::Foot::Left ? 1.0 : -1.0;
  const Eigen::Vector2d c_off = plan_.rectangleCentre(swing, planner::FootPose{ps.feet[f].W_p, ps.feet[f].yaw}) -
                                ps.feet[f].W_p.head<2>();
  double x, y;
  if (edge) {
    // Along the heading: the swing foot's rectangle centre under the DCM predicted with the ZMP held at r (the
    // polygon's point nearest to the DCM: the toes or heels, where a tipping robot's CoP is), eq. 1 of
    // step_adapter.hpp. Sideways: the feet's current width, plus the DCM's lateral run-away beyond the polygon
    // if any; a prediction from the stance foot's centre (below) puts the swing foot at width_max for any forward
    // push, and the plan's DCM then stays between the feet, over the foot that has to lift (measured,
    // mpc+position, 12 N s forward, seed 0: the left foot planned 0.29 m from the right carried the robot at the
    // lift-off and the robot rolled over it).
    const Eigen::Vector2d run = (xi - r) * tau;
    const Eigen::Vector2d d = r + run - c_off - ps.feet[st].W_p.head<2>();
    x = std::clamp(fwd.dot(d), -sa.backward_max, sa.forward_max);
    const double width = side * left.dot((ps.feet[f].W_p - ps.feet[st].W_p).head<2>());
    y = side * std::clamp(width + std::max(0.0, side * left.dot(run)), sa.width_min, sa.width_max);
  } else {
    const Eigen::Vector2d z = plan_.rectangleCentre(static_cast<planner::Foot>(st), stance_pose);
    const Eigen::Vector2d xi_td = z + (xi - z) * tau;
    // The swing foot's rectangle centre under the predicted touchdown DCM, within the reach of the legs.
    const Eigen::Vector2d d = xi_td - c_off - ps.feet[st].W_p.head<2>();
    x = std::clamp(fwd.dot(d), -sa.backward_max, sa.forward_max);
    y = side * std::clamp(side * left.dot(d), sa.width_min, sa.width_max);
  }
  Eigen::Vector2d r_ds = Eigen::Vector2d::Constant(NAN), r_sw = r_ds;
  if (sa.recovery_plan == "hold") {
    // Sideways no step adds to the ankles standing (the LIP bound: 16.7 N s with 0, 1 or 2 steps, docs/pushes.md):
    // a DCM run out more sideways than along the heading is left to the ankles and the tip hold. Measured
    // (mpc+velocity, 17 N s to the left, seed 1): without this a recovery step fired and the robot fell; the tip
    // hold alone stands.
    if (std::abs(left.dot(xi - r)) > std::abs(fwd.dot(xi - r))) return;
    // Nor while the tip hold holds (the robot rocking on one foot's edge, or in the air after it: the estimate's
    // DCM jumps by 10 cm on those ticks; same run: the step fired from such a tick at 2.55 s).
    if (tip_.held()) return;
    // The stance rectangle shrunk by zmp_margin, its inner edge's lateral coordinate (heading frame, from mid).
    const planner::SoleBox box = planner::soleBox(plan_.foot(), static_cast<planner::Foot>(st), sa.zmp_margin);
    const Eigen::Vector2d cs = plan_.rectangleCentre(static_cast<planner::Foot>(st), stance_pose);
    const double hw = 0.5 * (box.hi.y() - box.lo.y());
    std::array<Eigen::Vector2d, planner::SupportPolygon::kMax> q;
    const Eigen::Matrix2d R = rotZ(ps.feet[st].yaw).topLeftCorner<2, 2>();
    const Eigen::Vector2d S_c[4] = {box.lo, {box.hi.x(), box.lo.y()}, box.hi, {box.lo.x(), box.hi.y()}};
    for (int i = 0; i < 4; ++i) q[i] = ps.feet[st].W_p.head<2>() + R * S_c[i];
    const planner::HalfPlanes stance_rect = planner::SupportPolygon::convexHull(q, 4).halfPlanes();
    const double e = std::exp(omega_ * sa.recovery_double_support), e_sw = std::exp(omega_ * sa.recovery_swing);
    // The DCM's lateral coordinate at the lift-off: inside the stance rectangle's inner edge y_in (the swing foot
    // unloaded), where the swing with the ZMP at y_in takes it to the new foot's centre at the feet's current
    // width by the touchdown (at y_in itself the DCM stays behind the stance foot, outside the stride's support).
    const double y_in = left.dot(cs - mid) + side * hw;
    const double width = std::clamp(side * left.dot((ps.feet[f].W_p - ps.feet[st].W_p).head<2>()), sa.width_min,
                                    sa.width_max);
    // ... the DCM aimed (width - width_min) inside the new foot's centre, towards the stance foot.
    const double y_td = left.dot(ps.feet[st].W_p.head<2>() + c_off - mid) + side * sa.width_min;
    const double y_lo = y_in + (y_td - y_in) / e_sw;
    Eigen::Vector2d want = r;  // along the heading: the point nearest the DCM (toes or heels)
    const double lat = (y_lo - left.dot(xi - mid) * e) / (1.0 - e);  // lateral ZMP that shifts it there
    want += (lat - left.dot(r - mid)) * left;
    if (!planner::minimizeOverPolygon(Eigen::Vector2d::Ones(), want, shrunk, r_ds)) return;
    const Eigen::Vector2d xi_lo = r_ds + (xi - r_ds) * e;
    if (!planner::minimizeOverPolygon(Eigen::Vector2d::Ones(), xi_lo, stance_rect, r_sw)) return;
    const Eigen::Vector2d xi_td = r_sw + (xi_lo - r_sw) * e_sw;
    const Eigen::Vector2d d = xi_td - c_off - ps.feet[st].W_p.head<2>();
    x = std::clamp(fwd.dot(d), -sa.backward_max, sa.forward_max);
    y = side * std::max(width, std::clamp(side * left.dot(d), sa.width_min, sa.width_max));
  }
  planner::RecoveryStep rs;
  rs.steps = sa.recovery_steps;
  rs.W_zmp_ds = r_ds;
  rs.W_zmp_swing = r_sw;
  rs.swing = swing;
  rs.W_u = ps.feet[st].W_p.head<2>() + x * fwd + y * left;
  rs.W_xi = xi;
  rs.W_zmp = r;
  rs.double_support = sa.recovery_double_support;
  rs.swing_duration = sa.recovery_swing;
  if (sa.recovery_final_double_support > 0.0) rs.final_double_support = sa.recovery_final_double_support;
  if (sa.recovery_com == "estimate") rs.W_com = out_.estimate.W_p_com.head<2>() + (xi - out_.estimate.W_xi);
  try {
    installPlan(planner::recoverySteps(plan_, out_.plan_time, rs));
  } catch (const std::exception&) {
    return;
  }
  ++recoveries_;
  recovery_plan_ = true;
  if (rs.W_com.allFinite()) zc_.reset(rs.W_com, true);  // eq. 13's integrated CoM starts there too
  if (edge) est_.useEdgeTilt(true);  // the plan starts from W_xi_edge: so does the estimate from the next tick
  recovery_swung_ = false;
  recovering_ = edge;
  out_.plan_time = 0.0;
  plan_.sample(0.0, out_.ref);
}

}  // namespace dcmwalk::controller
