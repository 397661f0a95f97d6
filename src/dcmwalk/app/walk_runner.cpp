#include "dcmwalk/app/walk_runner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>

#include "dcmwalk/app/faults.hpp"
#include "dcmwalk/app/run_log.hpp"
#include "dcmwalk/app/walk_log.hpp"
#include "dcmwalk/app/walk_metrics.hpp"
#include "dcmwalk/common/files.hpp"
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/plant.hpp"
#include "dcmwalk/simplified/capture_bound.hpp"

namespace dcmwalk::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

void writeFootsteps(const std::vector<planner::Footstep>& steps, const std::string& path) {
  std::ofstream f(path);
  if (!f) throw ConfigError("--out: cannot write " + path);
  f << "foot,x,y,yaw,t_touchdown\n";
  for (const auto& s : steps)
    f << planner::footName(s.foot) << "," << s.pose.W_p.x() << "," << s.pose.W_p.y() << "," << s.pose.yaw << ","
      << s.t_touchdown << "\n";
}

/// Renames the planner's command fields in an error to the scenario's (what the user typed).
std::string renameCommandFields(std::string msg, const char* prefix) {
  static const std::pair<const char*, const char*> names[] = {
      {"command.v", "speed"},         {"command.yaw_rate", "yaw_rate_deg"}, {"command.duration", "duration"},
      {"command.goal_x", "goal_x"},   {"command.goal_y", "goal_y"},         {"command.goal_yaw", "goal_yaw_deg"}};
  for (const auto& [from, to] : names)
    if (msg.rfind(from, 0) == 0 && (msg.size() == std::strlen(from) || msg[std::strlen(from)] == ':'))
      return std::string(prefix) + to + msg.substr(std::strlen(from));
  return msg;
}

/// checkCommand with errors naming the scenario fields (prefix such as "scenario." or "scenario.change_").
void checkScenarioCommand(const planner::PlannerParams& p, const planner::WalkCommand& cmd, const char* prefix) {
  try {
    planner::checkCommand(p, cmd);
  } catch (const PlanError& e) {
    throw PlanError(renameCommandFields(e.what(), prefix));
  } catch (const ConfigError& e) {
    throw ConfigError(renameCommandFields(e.what(), prefix));
  }
}

void ensureDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw ConfigError("--out: cannot create the folder " + dir + ": " + ec.message());
}

}  // namespace

void readSensors(const sim::SensorReadings& sr, estimation::SensorInput& in) {
  in.s = sr.s;
  in.s_dot = sr.s_dot;
  in.W_R_imu = sr.W_R_imu;
  in.imu_omega = sr.imu_omega;
  in.imu_acc = sr.imu_acc;
  in.L_wrench = sr.L_f_left;
  in.R_wrench = sr.R_f_right;
}

planner::WalkCommand scenarioCommand(const Config& c) {
  const auto& s = c.scenario;
  planner::WalkCommand cmd;
  if (s.mode == "goal") {
    cmd = planner::WalkCommand::goal(s.goal_x, s.goal_y, s.goal_yaw_deg * M_PI / 180.0);
  } else {
    if (s.speed == 0.0 && s.distance > 0)
      throw PlanError(expectedGot("scenario.speed", "a non-zero speed for a walk of scenario.distance > 0", s.speed));
    const double duration = s.distance > 0 ? s.distance / std::abs(s.speed) : s.duration;
    if (s.distance > 0 && duration > 3600.0)  // the planner's limit on a command's duration, in the user's terms
      throw PlanError(expectedGot("scenario.distance (--distance)",
                                  "a walk of at most 3600 s at scenario.speed = " + std::to_string(s.speed) + " m/s, i.e. <= " +
                                      std::to_string(3600.0 * std::abs(s.speed)) + " m",
                                  s.distance));
    cmd = planner::WalkCommand::velocity(s.speed, s.yaw_rate_deg * M_PI / 180.0, duration);
  }
  checkScenarioCommand(c.planner, cmd, "scenario.");
  return cmd;
}

// ------------------------------------------------------------------------------------------------- plan
namespace {
/// The plan of the scenario's walk from the robot's home stance (the mid-feet point at the origin, facing +x), as
/// `dcmwalk plan` makes it; *mass the robot's total mass [kg] and *plan_us the time planWalk took [us] when not null.
planner::WalkingPlan homeStancePlan(const Config& c, double* mass, double* plan_us = nullptr) {
  const auto cmd = scenarioCommand(c);
  model::RobotModel m(c.robot_config);
  if (mass) *mass = m.totalMass();
  model::RobotData d(m);
  // Home stance with the base such that the mid-feet point is the world origin.
  model::update(m, d, model::Pose::identity(), m.homePosture());
  const model::Pose L = model::framePose(m, d, m.leftSoleFrame()), R = model::framePose(m, d, m.rightSoleFrame());
  // Turn the stance so that the robot faces +x with the middle of the feet at the origin.
  planner::FootPose fl = controller::flatFootPose(L), fr = controller::flatFootPose(R);
  const Eigen::Vector3d mid = 0.5 * (fl.W_p + fr.W_p);
  const double heading = controller::feetHeading(fl.yaw, fr.yaw);
  const Eigen::Matrix3d Rz = rotZ(-heading);
  for (planner::FootPose* f : {&fl, &fr}) {
    f->W_p = Rz * (f->W_p - mid);
    f->W_p.z() = 0.0;
    f->yaw = wrapAngle(f->yaw - heading);
  }
  const auto t0 = Clock::now();
  auto plan = planner::planWalk(c.planner, planner::footGeometryOf(c.robot_config), fl, fr, cmd);
  if (plan_us) *plan_us = us(t0, Clock::now());
  return plan;
}
}  // namespace

std::string runPlan(const Config& c, const std::string& out_dir) {
  double t_plan = 0.0;
  const auto plan = homeStancePlan(c, nullptr, &t_plan);
  ensureDir(out_dir);
  writeFootsteps(plan.footsteps(), out_dir + "/footsteps.csv");
  std::ofstream f(out_dir + "/trajectory.csv");
  f << "t,dcm_x,dcm_y,zmp_x,zmp_y,com_x,com_y,com_z,lfoot_x,lfoot_y,lfoot_z,rfoot_x,rfoot_y,rfoot_z\n";
  planner::PlanSample ps;
  const int n = static_cast<int>(std::floor(plan.duration() / 0.01 + 1e-9));
  char buf[512];
  for (int k = 0; k <= n; ++k) {
    plan.sample(k * 0.01, ps);
    std::snprintf(buf, sizeof buf, "%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                  ps.t, ps.W_xi.x(), ps.W_xi.y(), ps.W_zmp.x(), ps.W_zmp.y(), ps.W_p_com.x(), ps.W_p_com.y(),
                  ps.W_p_com.z(), ps.feet[0].W_p.x(), ps.feet[0].W_p.y(), ps.feet[0].W_p.z(), ps.feet[1].W_p.x(),
                  ps.feet[1].W_p.y(), ps.feet[1].W_p.z());
    f << buf;
  }
  Json j;
  j.num("n_steps", static_cast<double>(plan.footsteps().size()))
      .num("duration_s", plan.duration())
      .num("plan_time_us", t_plan)
      .nums("foot_geometry", {c.robot_config.foot_length, c.robot_config.foot_width, c.robot_config.foot_offset_x,
                              c.robot_config.foot_offset_y});
  return j.text();
}

// ------------------------------------------------------------------------------------------------ capture bound
std::string runCaptureBound(const Config& c, const std::string& phase, double t, double direction_rad,
                            double push_duration, double cop_margin, double width_min) {
  if (phase != "standing" && phase != "single_support" && phase != "double_support")
    throw ConfigError(expectedGot("capture bound: phase", "standing, single_support or double_support", phase));
  double mass = 0.0;
  const auto plan = homeStancePlan(c, &mass);
  const bool standing = phase == "standing";
  if (standing) t = 0.0;  // the plan's initial double support: both feet, the DCM at rest over their middle
  planner::PlanSample ps;
  plan.sample(t, ps);
  const bool ss = ps.phase != planner::Phase::DoubleSupport;
  if (!standing && ss != (phase == "single_support"))
    throw PlanError(expectedGot("capture bound: t", "a time in " + phase, std::to_string(t) + " s"));
  const double ang = ps.heading + direction_rad;
  const Eigen::Vector2d dir(std::cos(ang), std::sin(ang));
  // The push's lever (capture_bound.hpp): the pushed link's CoM height above the soles over the LIP's CoM height,
  // on the plant in its home posture (the standing robot's; walking, the chest moves by < 1 cm).
  double push_height = 0.0;
  {
    sim::SimParams sp = c.sim;
    if (sp.mesh_shapes == "auto") sp.mesh_shapes = "hulls";
    sim::Plant plant(c.robot_config, sp, static_cast<std::uint64_t>(c.scenario.seed));
    plant.reset();
    const double sole_z = 0.5 * (plant.leftSolePose().p.z() + plant.rightSolePose().p.z());
    push_height = plant.bodyComPosition(c.scenario.push_body).z() - sole_z;
  }
  const double com_height = c.planner.gravity / (plan.omega() * plan.omega());
  const double lever = push_height / com_height;
  Json j;
  // What-if knobs beyond the config: a CoP margin inside the feet, a width_min below 0 (crossing steps).
  auto problem = [&](planner::Foot first) {
    simplified::CaptureProblem q =
        simplified::captureProblemAt(plan, t, standing, first, dir, mass, push_duration, c.step_adjustment);
    q.push_lever = lever;
    q.cop_margin = cop_margin;
    if (std::isfinite(width_min)) q.width_min = width_min;
    return q;
  };
  const auto p0 = problem(planner::Foot::Left);
  j.num("omega", p0.omega).num("mass_kg", mass).num("push_duration_s", push_duration)
      .num("push_height_m", push_height).num("com_height_m", com_height).num("push_lever", lever)
      .num("kappa_m_per_Ns", simplified::pushDisplacementPerImpulse(p0.omega, mass, push_duration, lever))
      .nums("xi0", {p0.W_xi.x(), p0.W_xi.y()}).nums("direction", {dir.x(), dir.y()});
  if (!standing)
    j.str("swing1", planner::footName(p0.swing1)).num("t_liftoff_s", p0.t_liftoff).num("td1_min_s", p0.td1_min)
        .num("td1_max_s", p0.td1_max).num("ds_s", p0.ds).num("swing2_min_s", p0.swing2_min)
        .num("swing2_max_s", p0.swing2_max);
  double best = -std::numeric_limits<double>::infinity();
  for (int n = 0; n <= 2; ++n) {
    // Standing, either foot may take the recovery step: the better one.
    simplified::CaptureResult r = simplified::captureBound(p0, n);
    std::string foot = planner::footName(p0.swing1);
    if (standing && n > 0) {
      const auto pr = problem(planner::Foot::Right);
      const simplified::CaptureResult rr = simplified::captureBound(pr, n);
      if (rr.J_max > r.J_max + 1e-9) {
        r = rr;
        foot = "right";
      }
    }
    best = std::max(best, r.J_max);
    Json b;
    b.num("J_max_Ns", r.J_max).num("J_min_Ns", r.J_min).flag("unpushed_capturable", r.unpushed)
        .num("J_at_most_Ns", best).str("binding", r.binding).str("first_foot", n > 0 ? foot : "")
        .nums("normal", {r.W_normal.x(), r.W_normal.y()}).num("td1_s", r.td1).num("td2_s", r.td2)
        .num("lambda1", r.lambda1).num("lambda2", r.lambda2).nums("u1", {r.W_u1.x(), r.W_u1.y()})
        .nums("u2", {r.W_u2.x(), r.W_u2.y()});
    j.obj("steps_" + std::to_string(n), b);
  }
  if (!standing) {  // the plan's own steps, where and when planned (no step adjustment)
    simplified::CaptureProblem pp = p0;
    pp.planned_steps = true;
    for (int n = 1; n <= 2; ++n) {
      const simplified::CaptureResult r = simplified::captureBound(pp, n);
      Json b;
      b.num("J_max_Ns", r.J_max).num("J_min_Ns", r.J_min).flag("unpushed_capturable", r.unpushed)
          .str("binding", r.binding).nums("normal", {r.W_normal.x(), r.W_normal.y()});
      j.obj("planned_" + std::to_string(n), b);
    }
  }
  j.flag("step_adjustment_enabled", c.step_adjustment.enabled)
      .flag("standing_recovery", c.step_adjustment.enabled && c.step_adjustment.standing_recovery)
      .num("cop_margin_m", cop_margin).num("width_min_m", p0.width_min);
  return j.text();
}

// ------------------------------------------------------------------------------------------------ stand
std::string runStand(const Config& c, double duration_s, const std::string& servo, const std::string& out_dir,
                     const Progress& progress) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw ConfigError(expectedGot("--stand", "a duration > 0 s", duration_s));
  if (servo != "position" && servo != "velocity")
    throw ConfigError(expectedGot("--servo", "position or velocity", servo));
  ensureDir(out_dir);
  sim::runStandingEpisode(c.robot_config, c.sim, static_cast<std::uint64_t>(c.scenario.seed), duration_s, out_dir,
                          {}, servo == "position" ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity,
                          progress);
  std::ifstream f(out_dir + "/summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// ------------------------------------------------------------------------------------------------- walk
controller::ControllerParams controllerParams(const Config& c) {
  controller::ControllerParams p;
  p.planner = c.planner;
  p.dcm_controller = c.dcm_controller;
  p.zmp_com = c.zmp_com;
  p.wholebody = c.wholebody;
  p.estimation = c.estimation;
  p.step_adjustment = c.step_adjustment;
  p.step_timing = c.step_timing;
  p.foot_cop = c.foot_cop;
  p.swing_zmp = c.swing_zmp;
  p.tip_hold = c.tip_hold;
  p.dt = c.sim.control_dt;
  p.feedforward_only = c.scenario.feedforward_only;
  p.timing = c.controller;
  p.safe_stop = c.safe_stop;
  return p;
}

namespace {

/// The plant at rest in its home posture, with the scenario's push, after one tick holding the posture (so that
/// every sensor has been sampled once).
std::unique_ptr<sim::Plant> makePlant(const Config& c) {
  sim::SimParams sp = c.sim;
  if (sp.mesh_shapes == "auto") sp.mesh_shapes = c.scenario.save_replay ? "full" : "hulls";  // the replay's visuals
  auto plant = std::make_unique<sim::Plant>(c.robot_config, sp, static_cast<std::uint64_t>(c.scenario.seed));
  if (c.scenario.push_time >= 0) {
    sim::Push p;
    p.body = c.scenario.push_body;
    p.W_force = c.scenario.push_force;
    p.t_start = c.scenario.push_time;
    p.duration = c.scenario.push_duration;
    plant->addPush(p);
  }
  plant->reset();
  sim::JointCommand hold;
  hold.s_des = plant->homePosture();
  hold.s_dot_des = Eigen::VectorXd::Zero(plant->nJoints());
  plant->step(hold);
  return plant;
}

/// The scenario's command with a goal turned from the frame of the start stance into W.
planner::WalkCommand worldCommand(const planner::WalkCommand& cmd, const model::Pose& L0, const model::Pose& R0) {
  if (cmd.mode != planner::WalkCommand::Mode::Goal) return cmd;
  const planner::FootPose fl0 = controller::flatFootPose(L0), fr0 = controller::flatFootPose(R0);
  const Eigen::Vector3d mid = 0.5 * (fl0.W_p + fr0.W_p);
  const double h = controller::feetHeading(fl0.yaw, fr0.yaw);
  const Eigen::Vector3d g = rotZ(h) * Eigen::Vector3d(cmd.goal_x, cmd.goal_y, 0.0);
  return planner::WalkCommand::goal(mid.x() + g.x(), mid.y() + g.y(), wrapAngle(cmd.goal_yaw + h));
}

/// Footsteps in walk time (t = 0 when the walk command is given), as footsteps.csv has them.
void writeWalkFootsteps(const std::vector<planner::Footstep>& steps, double t_walk0, const std::string& path) {
  std::vector<planner::Footstep> w = steps;
  for (auto& f : w) {
    f.t_liftoff -= t_walk0;
    f.t_touchdown -= t_walk0;
  }
  writeFootsteps(w, path);
}

/// The replay files for a video or a viewer (model.mjb, qpos.csv at 25 Hz), written only when asked for.
class ReplayLog {
 public:
  ReplayLog(const sim::Plant& plant, const std::string& out_dir, bool on) {
    if (!on) return;
    plant.saveModel(out_dir + "/model.mjb");
    f_ = std::fopen((out_dir + "/qpos.csv").c_str(), "w");
    if (!f_) throw std::runtime_error("cannot write " + out_dir + "/qpos.csv");  // a failed run, as saveModel's
    std::fprintf(f_, "t");
    for (int i = 0; i < plant.nq(); ++i) std::fprintf(f_, ",q%d", i);
    std::fprintf(f_, "\n");
    q_.resize(plant.nq());
  }
  ~ReplayLog() { close(); }
  void record(int k, double t, const sim::Plant& plant) {
    if (!f_ || k % 4 != 0) return;
    q_ = plant.qpos();
    std::fprintf(f_, "%.4f", t);
    for (int i = 0; i < q_.size(); ++i) std::fprintf(f_, ",%.6g", q_[i]);
    std::fprintf(f_, "\n");
  }
  void close() {
    if (f_) std::fclose(f_);
    f_ = nullptr;
  }

 private:
  std::FILE* f_ = nullptr;
  Eigen::VectorXd q_;
};

/// Everything one walk holds, built (and validated) before the first tick.
struct Walk {
  const Config& c;
  std::string out_dir;
  model::RobotModel model;
  std::unique_ptr<sim::Plant> plant;
  controller::WalkingController ctrl;
  planner::WalkCommand command, change;
  bool has_change = false;
  double t_walk0 = 0.0;  ///< when the walk command is given [s]
  double t_end = 0.0;    ///< when the run ends (the plan's end + stand_after) [s]
  Eigen::Vector3d base0 = Eigen::Vector3d::Zero();  ///< true base position at the start [m]
  std::string config_sha256;  ///< of config.yaml as written (the resolved config's identity)
  estimation::SensorInput sensors;
  sim::JointCommand joints;

  Walk(const Config& cfg, const std::string& dir) : c(cfg), out_dir(dir), model(cfg.robot_config) {
    command = scenarioCommand(c);
    has_change = c.scenario.change_time >= 0.0;
    change = planner::WalkCommand::velocity(c.scenario.change_speed, c.scenario.change_yaw_rate_deg * M_PI / 180.0,
                                            c.scenario.change_duration);
    if (has_change) checkScenarioCommand(c.planner, change, "scenario.change_");
    plant = makePlant(c);
    base0 = plant->basePose().p;
    ctrl.initialize(controllerParams(c), model);
    ctrl.reset(plant->leftSolePose());  // the estimator's world is the plant's at the start
    command = worldCommand(command, plant->leftSolePose(), plant->rightSolePose());
    // Plan once now, so that a command the planner cannot meet is refused before anything runs.
    const auto plan = planner::planWalk(c.planner, planner::footGeometryOf(c.robot_config),
                                        controller::flatFootPose(plant->leftSolePose()),
                                        controller::flatFootPose(plant->rightSolePose()), command);
    t_walk0 = c.scenario.stand_before;
    t_end = t_walk0 + plan.duration() + c.scenario.stand_after;
    const int n = model.nJoints();
    sensors.s = Eigen::VectorXd::Zero(n);
    sensors.s_dot = Eigen::VectorXd::Zero(n);
    joints.mode = c.wholebody.mode == "position" ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity;
    joints.s_des = plant->homePosture();
    joints.s_dot_des = Eigen::VectorXd::Zero(n);
  }

  int tickBound() const {
    return static_cast<int>(std::ceil((t_end + (has_change ? c.scenario.change_duration + 10.0 : 0.0)) /
                                      c.sim.control_dt));
  }

  /// The scenario's commands when their time comes (the walk at stand_before, a change at change_time after
  /// it). Returns false, with the reason, when the planner cannot merge a command (the run has then failed).
  bool coordinate(double t, bool& commanded, bool& changed, std::string& failure) {
    try {
      if (!commanded && t >= t_walk0 - 1e-9) {
        ctrl.setCommand(command);
        commanded = true;
      } else if (has_change && !changed && t >= t_walk0 + c.scenario.change_time - 1e-9) {
        changed = true;
        ctrl.setCommand(change);
      } else {
        return true;
      }
    } catch (const std::exception& e) {  // a replan that fails mid-walk: the run failed (not bad input)
      failure = std::string("replan failed: ") + e.what();
      return false;
    }
    t_end = ctrl.planEndTime() + c.scenario.stand_after;
    writeWalkFootsteps(ctrl.footsteps(), t_walk0, out_dir + "/footsteps.csv");
    return true;
  }
};

std::string summaryJson(const Walk& w, const WalkMetrics& metrics, const FaultInjector& faults, double t,
                        const WalkResult& r) {
  const auto& c = w.c;
  const auto& plant = *w.plant;
  const auto& steps = w.ctrl.footsteps();
  const Eigen::Vector3d base1 = plant.basePose().p;
  double t_walk = 0.0;  // from the first lift-off to the last touchdown reached
  if (!steps.empty()) t_walk = std::max(0.0, std::min(t, steps.back().t_touchdown) - steps.front().t_liftoff);
  Json arch;
  arch.str("dcm_controller", c.dcm_controller.type).str("wholebody", c.wholebody.mode);
  Json j;
  j.flag("fell", plant.fell())
      .str("fall_reason", plant.fell() ? plant.fallReason() : r.fall_reason)
      .num("fall_time_s", plant.fell() ? plant.fallTime() : NAN)
      .flag("interrupted", r.interrupted)
      .flag("failed", !r.failure.empty())
      .str("failure", r.failure)
      .obj("architecture", arch)
      .str("robot", c.robot_config.name)
      .str("realism", c.sim.profile)
      .num("seed", c.scenario.seed)
      .str("version", version())
      .str("config_sha256", w.config_sha256)
      .str("command", c.scenario.mode)
      .num("commanded_speed_mps", c.scenario.mode == "velocity" ? c.scenario.speed : NAN)
      .num("n_steps", static_cast<double>(steps.size()))
      .flag("replanned", w.ctrl.replans() > 0)
      .num("reanchors", w.ctrl.reanchors())
      .num("step_adjustments", w.ctrl.stepAdjustments())
      .num("liftoff_delays", w.ctrl.liftoffDelays())
      .num("recovery_steps", w.ctrl.recoverySteps())
      .num("tip_holds", w.ctrl.tipHolds())
      .num("duration_s", t)
      .num("distance_m", (base1 - w.base0).head<2>().norm())
      .num("mean_speed_mps", t_walk > 0 ? (base1 - w.base0).head<2>().norm() / t_walk : 0.0);
  metrics.write(j, w.ctrl.output(), plant);
  const auto& fault = w.ctrl.output().fault;
  j.flag("safe_hold", fault.active)
      .str("safe_hold_signal", fault.active ? std::string(fault.block) + ": " + fault.signal : "")
      .num("safe_hold_time_s", fault.active ? fault.t : NAN);
  const auto& stop = w.ctrl.output().safe_stop;
  j.flag("safe_stop", stop.active)
      .str("safe_stop_reason", stop.active ? std::string(stop.signal) + " " + stop.reason : "")
      .num("safe_stop_time_s", stop.active ? stop.t : NAN)
      .str("sensor_faults", faults.sensorFaults());
  if (faults.any()) j.obj("faults", faults.json(plant.fell()));
  j.nums("foot_geometry", {c.robot_config.foot_length, c.robot_config.foot_width, c.robot_config.foot_offset_x,
                              c.robot_config.foot_offset_y});
  return j.text();
}

/// timing.json: what the wall clock measured (differs between two runs of the same config, unlike summary.json).
std::string timingJson(const WalkMetrics& metrics, double t, double wall_s) {
  Json j;
  j.num("wall_time_s", wall_s).num("real_time_factor", wall_s > 0 ? t / wall_s : 0.0);
  metrics.writeTiming(j);
  return j.text();
}

}  // namespace

WalkResult runWalk(const Config& c, const std::string& out_dir, const Progress& progress) {
  Walk w(c, out_dir);  // validates everything before the loop; throws ConfigError / PlanError
  ensureDir(out_dir);
  const std::string config_yaml = dumpConfig(c);
  writeFileAtomic(out_dir + "/config.yaml", config_yaml);
  w.config_sha256 = sha256Hex(config_yaml);
  writeWalkFootsteps({}, 0.0, out_dir + "/footsteps.csv");
  WalkLog log(out_dir, w.model.jointNames(), c.scenario.log_joints);
  ReplayLog replay(*w.plant, out_dir, c.scenario.save_replay);
  WalkMetrics metrics(c.robot_config, w.ctrl.omega(), w.tickBound());
  FaultInjector faults(c.scenario.faults, w.model.jointNames(), c.sim.control_dt);
  if (w.command.mode == planner::WalkCommand::Mode::Goal)
    metrics.setGoal(w.command.goal_x, w.command.goal_y, w.command.goal_yaw);
  WalkResult r;
  const double dt = c.sim.control_dt, t0_plant = w.plant->time();
  const auto wall0 = Clock::now();
  bool commanded = false, changed = false;
  double t = 0.0;
  auto finish = [&] {
    log.flush();
    log.close();
    replay.close();
    const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
    r.fell = w.plant->fell();
    if (r.fell) r.fall_reason = w.plant->fallReason();
    else if (r.fall_reason.empty() && r.interrupted) r.fall_reason = "interrupted";
    writeWalkFootsteps(w.ctrl.footsteps(), w.t_walk0, out_dir + "/footsteps.csv");  // as executed (re-anchored)
    r.summary_json = summaryJson(w, metrics, faults, t, r);
    r.timing_json = timingJson(metrics, t, wall);
    writeFileAtomic(out_dir + "/timing.json", r.timing_json + "\n");
    writeFileAtomic(out_dir + "/summary.json", r.summary_json + "\n");
  };
  try {
    for (int k = 0; k * dt < w.t_end - 1e-9; ++k) {  // plant -> sensors -> controller -> command -> plant
      t = k * dt;
      const sim::SensorReadings& sr = w.plant->sensors();
      readSensors(sr, w.sensors);
      if (faults.beforeTick(t, w.sensors, w.ctrl)) {
        w.ctrl.setInput(w.sensors, t);
        if (!w.coordinate(t, commanded, changed, r.failure)) break;
        faults.afterTick(w.ctrl.output(), w.ctrl.advance());
        w.joints.s_des = w.ctrl.output().s_des;
        w.joints.s_dot_des = w.ctrl.output().s_dot_des;
      }  // else a late tick: the plant keeps the previous command
      const auto& o = w.ctrl.output();
      metrics.add(o, *w.plant, sr, w.ctrl.footsteps());
      log.record(o, *w.plant, sr);
      replay.record(k, t, *w.plant);
      if (!w.plant->step(w.joints)) break;
      if (progress && k % 10 == 0 && !progress(t, w.t_end)) {
        r.interrupted = true;
        break;
      }
    }
    t = w.plant->time() - t0_plant;
    if (progress && !r.interrupted) progress(w.plant->fell() ? t : w.t_end, w.plant->fell() ? t : w.t_end);
  } catch (...) {
    r.interrupted = true;
    r.fall_reason = "exception";
    try {
      finish();  // keep what was logged; a failure to write it must not hide the original exception
    } catch (...) {
    }
    throw;
  }
  finish();
  return r;
}

}  // namespace dcmwalk::app
