#include "dcmwalk/app/walk_runner.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "dcmwalk/app/run_log.hpp"
#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/estimation/state_estimator.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/plant.hpp"
#include "dcmwalk/simplified/dcm_instantaneous.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"
#include "dcmwalk/simplified/zmp_com.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"

namespace dcmwalk::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

planner::FootGeometry footGeometry(const model::RobotConfig& r) {
  planner::FootGeometry g;
  g.length = r.foot_length;
  g.width = r.foot_width;
  g.offset_x = r.foot_offset_x;
  g.offset_y = r.foot_offset_y;
  return g;
}

planner::FootPose flat(const model::Pose& P) {
  planner::FootPose f;
  f.W_p = P.p;
  f.W_p.z() = 0.0;
  f.yaw = yawOf(P.R);
  return f;
}

model::Pose poseOf(const planner::FootSample& f) {
  model::Pose P;
  P.p = f.W_p;
  P.R = f.W_R;
  return P;
}

void footCorners(const model::RobotConfig& rc, const model::Pose& P, bool left, std::array<Eigen::Vector2d, 8>& pts,
                 int& n) {
  const double oy = left ? rc.foot_offset_y : -rc.foot_offset_y;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1}) {
      const Eigen::Vector3d c(rc.foot_offset_x + 0.5 * sx * rc.foot_length, oy + 0.5 * sy * rc.foot_width, 0.0);
      pts[n++] = (P.p + P.R * c).head<2>();
    }
}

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

simplified::HalfPlanes halfplanes(const planner::SupportPolygon& p) {
  return simplified::HalfPlanes::fromVertices(p.W_v.data(), p.n, "support polygon");
}

}  // namespace

void readSensors(const sim::SensorReadings& sr, estimation::SensorInput& in) {
  in.s = sr.s;
  in.s_dot = sr.s_dot;
  in.W_R_imu = sr.W_R_imu;
  in.imu_omega = sr.imu_omega;
  in.L_wrench = sr.L_f_left;
  in.R_wrench = sr.R_f_right;
}

planner::WalkCommand scenarioCommand(const Config& c) {
  const auto& s = c.scenario;
  planner::WalkCommand cmd;
  if (s.mode == "goal") {
    cmd = planner::WalkCommand::goal(s.goal_x, s.goal_y, s.goal_yaw_deg * M_PI / 180.0);
  } else {
    if (!(s.speed > 0) && s.distance > 0)
      throw PlanError(expectedGot("scenario.speed", "> 0 m/s for a walk of scenario.distance > 0", s.speed));
    const double duration = s.distance > 0 ? s.distance / s.speed : s.duration;
    cmd = planner::WalkCommand::velocity(s.speed, s.yaw_rate_deg * M_PI / 180.0, duration);
  }
  checkScenarioCommand(c.planner, cmd, "scenario.");
  return cmd;
}

// ------------------------------------------------------------------------------------------------- plan
std::string runPlan(const Config& c, const std::string& out_dir) {
  const auto cmd = scenarioCommand(c);
  model::RobotModel m(c.robot_config);
  model::RobotData d(m);
  // Home stance with the base such that the mid-feet point is the world origin.
  model::update(m, d, model::Pose::identity(), m.homePosture());
  const model::Pose L = model::framePose(m, d, m.leftSoleFrame()), R = model::framePose(m, d, m.rightSoleFrame());
  // Turn the stance so that the robot faces +x with the middle of the feet at the origin.
  planner::FootPose fl = flat(L), fr = flat(R);
  const Eigen::Vector3d mid = 0.5 * (fl.W_p + fr.W_p);
  const double heading = std::atan2(std::sin(fl.yaw) + std::sin(fr.yaw), std::cos(fl.yaw) + std::cos(fr.yaw));
  const Eigen::Matrix3d Rz = rotZ(-heading);
  for (planner::FootPose* f : {&fl, &fr}) {
    f->W_p = Rz * (f->W_p - mid);
    f->W_p.z() = 0.0;
    f->yaw = wrapAngle(f->yaw - heading);
  }
  const auto t0 = Clock::now();
  const auto plan = planner::planWalk(c.planner, footGeometry(c.robot_config), fl, fr, cmd);
  const double t_plan = us(t0, Clock::now());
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

// ------------------------------------------------------------------------------------------------ stand
std::string runStand(const Config& c, double duration_s, const std::string& servo, const std::string& out_dir,
                     const Progress& progress) {
  if (!(duration_s > 0) || !std::isfinite(duration_s))
    throw ConfigError(expectedGot("--stand", "a duration > 0 s", duration_s));
  if (servo != "position" && servo != "velocity")
    throw ConfigError(expectedGot("--servo", "position or velocity", servo));
  ensureDir(out_dir);
  (void)progress;
  sim::runStandingEpisode(c.robot_config, c.sim, static_cast<std::uint64_t>(c.scenario.seed), duration_s, out_dir,
                          {}, servo == "position" ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity);
  std::ifstream f(out_dir + "/summary.json");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// ------------------------------------------------------------------------------------------------- walk
WalkResult runWalk(const Config& c, const std::string& out_dir, const Progress& progress) {
  // ---- set-up (validates everything before the loop; throws ConfigError / PlanError) ----
  const auto cmd = scenarioCommand(c);
  const double dt = c.sim.control_dt;
  const double omega = c.planner.omega();
  model::RobotModel m(c.robot_config);
  const int n = m.nJoints();
  sim::Plant plant(c.robot_config, c.sim, static_cast<std::uint64_t>(c.scenario.seed));
  if (c.scenario.push_time >= 0) {
    sim::Push p;
    p.body = c.scenario.push_body;
    p.W_force = c.scenario.push_force;
    p.t_start = c.scenario.push_time;
    p.duration = c.scenario.push_duration;
    plant.addPush(p);
  }
  plant.reset();
  {  // one tick holding the home posture, so that every sensor has been sampled once
    sim::JointCommand hold;
    hold.s_des = plant.homePosture();
    hold.s_dot_des = Eigen::VectorXd::Zero(n);
    plant.step(hold);
  }
  const double t0_plant = plant.time();
  const model::Pose L0 = plant.leftSolePose(), R0 = plant.rightSolePose();
  const planner::FootGeometry geom = footGeometry(c.robot_config);
  planner::WalkCommand wcmd = cmd;
  if (wcmd.mode == planner::WalkCommand::Mode::Goal) {  // the goal is given in the frame of the start stance
    const planner::FootPose fl0 = flat(L0), fr0 = flat(R0);
    const Eigen::Vector3d mid = 0.5 * (fl0.W_p + fr0.W_p);
    const double h = std::atan2(std::sin(fl0.yaw) + std::sin(fr0.yaw), std::cos(fl0.yaw) + std::cos(fr0.yaw));
    const Eigen::Vector3d g = rotZ(h) * Eigen::Vector3d(cmd.goal_x, cmd.goal_y, 0.0);
    wcmd = planner::WalkCommand::goal(mid.x() + g.x(), mid.y() + g.y(), wrapAngle(cmd.goal_yaw + h));
  }
  planner::WalkingPlan plan = planner::planWalk(c.planner, geom, flat(L0), flat(R0), wcmd);
  // A command change while walking (scenario.change_*): checked now, merged by replanning when its time comes.
  const bool has_change = c.scenario.change_time >= 0.0;
  const planner::WalkCommand change_cmd = planner::WalkCommand::velocity(
      c.scenario.change_speed, c.scenario.change_yaw_rate_deg * M_PI / 180.0, c.scenario.change_duration);
  if (has_change) checkScenarioCommand(c.planner, change_cmd, "scenario.change_");
  std::vector<planner::Footstep> all_steps = plan.footsteps();  // in walk time (plan time of the first plan)

  estimation::StateEstimator est;
  est.initialize(c.estimation, m, omega, dt);
  {
    model::Pose A = L0;
    A.p.z() = 0.0;
    A.R = rotZ(yawOf(L0.R));
    est.reset(estimation::Anchor::left, A);
  }
  const bool use_mpc = c.dcm_controller.type == "mpc";
  simplified::DcmInstantaneous inst;
  inst.initialize(c.dcm_controller.instantaneous, omega);
  simplified::DcmMpc mpc;
  simplified::DcmMpcIn mpc_in;
  const int N = c.dcm_controller.mpc.horizon;
  const double T = c.dcm_controller.mpc.T;
  if (use_mpc) {
    mpc.initialize(c.dcm_controller.mpc);
    mpc_in = mpc.makeInput();
    mpc_in.omega = omega;
  }
  simplified::ZmpCom zc;
  zc.initialize(c.zmp_com, omega);
  wholebody::WholeBodyParams wbp = c.wholebody;
  wbp.dt = dt;
  wholebody::WholeBodyIk ik;
  ik.initialize(wbp, m);
  const bool position_mode = wbp.mode == "position";

  ensureDir(out_dir);
  writeFootsteps(all_steps, out_dir + "/footsteps.csv");
  {
    std::ofstream f(out_dir + "/config.yaml");
    f << dumpConfig(c);
  }

  // ---- log columns ----
  CsvLog log;
  const int c_t = log.column("t"), c_phase = log.column("phase"), c_walking = log.column("walking");
  auto xy = [&](const std::string& base, const char* suffix) {
    return std::array<int, 2>{log.column(base + "_x_" + suffix), log.column(base + "_y_" + suffix)};
  };
  auto xyz = [&](const std::string& base, const char* suffix) {
    return std::array<int, 3>{log.column(base + "_x_" + suffix), log.column(base + "_y_" + suffix),
                              log.column(base + "_z_" + suffix)};
  };
  const auto c_dcm_des = xy("dcm", "des"), c_dcm_meas = xy("dcm", "meas");
  const auto c_zmp_ref = xy("zmp", "ref"), c_zmp_des = xy("zmp", "des"), c_zmp_meas = xy("zmp", "meas");
  const auto c_com_des = xyz("com", "des"), c_com_meas = xyz("com", "meas");
  const auto c_com_cmd = xy("com", "cmd");
  const auto c_lf_des = xyz("lfoot", "des"), c_lf_meas = xyz("lfoot", "meas");
  const auto c_rf_des = xyz("rfoot", "des"), c_rf_meas = xyz("rfoot", "meas");
  const int c_sxmin = log.column("support_x_min"), c_sxmax = log.column("support_x_max");
  const int c_symin = log.column("support_y_min"), c_symax = log.column("support_y_max");
  const auto c_base_true = xyz("base", "true"), c_base_est = xyz("base", "est");
  const auto c_lf_true = xyz("lfoot", "true"), c_rf_true = xyz("rfoot", "true");
  const auto c_com_true = xyz("com", "true");
  const auto c_cop_true = xy("zmp", "true");
  const int c_lf_roll = log.column("lfoot_roll_true_deg"), c_lf_pitch = log.column("lfoot_pitch_true_deg");
  const int c_rf_roll = log.column("rfoot_roll_true_deg"), c_rf_pitch = log.column("rfoot_pitch_true_deg");
  const int c_tilt_true = log.column("base_tilt_true_deg"), c_tilt_est = log.column("base_tilt_est_deg");
  const int c_roll_true = log.column("base_roll_true_deg"), c_pitch_true = log.column("base_pitch_true_deg");
  const int c_roll_des = log.column("base_roll_des_deg"), c_pitch_des = log.column("base_pitch_des_deg");
  const int c_lc = log.column("contact_left"), c_rc = log.column("contact_right");
  const int c_ikst = log.column("ik_status"), c_dcmst = log.column("dcm_status");
  const int c_t_est = log.column("t_est_us"), c_t_plan = log.column("t_plan_us"), c_t_dcm = log.column("t_dcm_us"),
            c_t_zc = log.column("t_zmpcom_us"), c_t_ik = log.column("t_ik_us"), c_t_tot = log.column("t_total_us");
  std::vector<int> c_s_des, c_s_meas;
  if (c.scenario.log_joints)
    for (const auto& j : m.jointNames()) {
      c_s_des.push_back(log.column("s_" + j + "_des"));
      c_s_meas.push_back(log.column("s_" + j + "_meas"));
    }
  log.open(out_dir + "/log.csv");
  std::FILE* qlog = std::fopen((out_dir + "/qpos.csv").c_str(), "w");
  plant.saveModel(out_dir + "/model.mjb");
  if (qlog) {
    std::fprintf(qlog, "t");
    for (int i = 0; i < plant.nq(); ++i) std::fprintf(qlog, ",q%d", i);
    std::fprintf(qlog, "\n");
  }

  // ---- loop state (all allocated here) ----
  estimation::SensorInput sin;
  sin.s = Eigen::VectorXd::Zero(n);
  sin.s_dot = Eigen::VectorXd::Zero(n);
  sim::JointCommand jc;
  jc.mode = position_mode ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity;
  jc.s_des = plant.homePosture();
  jc.s_dot_des = Eigen::VectorXd::Zero(n);
  wholebody::WholeBodyIn wbin;
  wbin.s = Eigen::VectorXd::Zero(n);
  wbin.s_dot = Eigen::VectorXd::Zero(n);
  planner::PlanSample ps;
  simplified::DcmInstantaneousIn iin;
  iin.dt = dt;
  simplified::ZmpComIn zin;
  zin.dt = dt;
  Eigen::Vector2d zmp_des_prev = Eigen::Vector2d::Zero();
  bool first = true;
  // Torso orientation reference: the torso's orientation at the start relative to the feet heading, turned
  // with the planned feet heading (the torso frame of a description need not be aligned with the world).
  Eigen::Matrix3d F_R_T = Eigen::Matrix3d::Identity();
  model::RobotData md(m);
  const bool open_loop = c.scenario.feedforward_only;
  const bool odometry_anchor = c.estimation.anchor == "odometry";
  const int torso_frame =
      wbp.torso_frame.empty() ? m.torsoFrame() : m.frameIndex(wbp.torso_frame, "wholebody.torso_frame");

  const double t_walk0 = c.scenario.stand_before;  // walk start (time 0 of the first plan)
  double t_start = t_walk0;                         // time 0 of the current plan
  double t_total = t_start + plan.duration() + c.scenario.stand_after;
  bool replanned = false;
  const int ticks = static_cast<int>(std::ceil(
      (t_total + (has_change ? c.scenario.change_duration + 10.0 : 0.0)) / dt - 1e-9));  // reserve bound
  std::vector<double> e_dcm, e_com, e_zmp, e_foot, tt_est, tt_plan, tt_dcm, tt_zc, tt_ik, tt_tot;
  e_dcm.reserve(ticks);
  e_com.reserve(ticks);
  e_zmp.reserve(ticks);
  e_foot.reserve(2 * ticks);
  for (auto* v : {&tt_est, &tt_plan, &tt_dcm, &tt_zc, &tt_ik, &tt_tot}) v->reserve(ticks);
  int in_polygon = 0, polygon_samples = 0, ik_warnings = 0, dcm_fallbacks = 0;
  WalkResult result;
  const auto wall0 = Clock::now();
  double t = 0.0;
  const Eigen::Vector3d base0 = plant.basePose().p;

  auto finish = [&](const std::string& reason) {
    log.flush();
    log.close();
    if (qlog) std::fclose(qlog);
    qlog = nullptr;
    const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
    const Eigen::Vector3d base1 = plant.basePose().p;
    const double dist = (base1 - base0).head<2>().norm();
    double t_walk = 0.0;
    if (!all_steps.empty()) {  // walk time of the first lift-off and of the last touchdown
      const double t_first = all_steps.front().t_liftoff, t_last = all_steps.back().t_touchdown;
      const double t_reached = std::min(t - t_walk0, t_last);
      t_walk = std::max(0.0, t_reached - t_first);
    }
    auto rms = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s += x * x;
      return v.empty() ? 0.0 : std::sqrt(s / v.size());
    };
    auto mx = [](const std::vector<double>& v) {
      double s = 0;
      for (double x : v) s = std::max(s, x);
      return s;
    };
    auto st = [](const std::vector<double>& v) {
      const Stats s = stats(v);
      Json j;
      j.num("median", s.median).num("p99", s.p99).num("mean", s.mean).num("max", s.max);
      return j;
    };
    Json arch;
    arch.str("dcm_controller", c.dcm_controller.type).str("wholebody", wbp.mode);
    Json ct;
    ct.obj("estimation", st(tt_est))
        .obj("planner", st(tt_plan))
        .obj("dcm_controller", st(tt_dcm))
        .obj("zmp_com", st(tt_zc))
        .obj("wholebody", st(tt_ik))
        .obj("total", st(tt_tot));
    Json j;
    j.flag("fell", plant.fell())
        .str("fall_reason", plant.fell() ? plant.fallReason() : reason)
        .num("fall_time_s", plant.fell() ? plant.fallTime() : NAN)
        .flag("interrupted", result.interrupted)
        .obj("architecture", arch)
        .str("robot", c.robot_config.name)
        .str("realism", c.sim.profile)
        .num("seed", c.scenario.seed)
        .str("command", c.scenario.mode)
        .num("commanded_speed_mps", c.scenario.mode == "velocity" ? c.scenario.speed : NAN)
        .num("n_steps", static_cast<double>(all_steps.size()))
        .flag("replanned", replanned)
        .num("duration_s", t)
        .num("distance_m", dist)
        .num("mean_speed_mps", t_walk > 0 ? dist / t_walk : 0.0)
        .num("dcm_error_rms_m", rms(e_dcm))
        .num("dcm_error_max_m", mx(e_dcm))
        .num("com_error_rms_m", rms(e_com))
        .num("com_error_max_m", mx(e_com))
        .num("zmp_error_rms_m", rms(e_zmp))
        .num("zmp_error_max_m", mx(e_zmp))
        .num("foot_error_rms_m", rms(e_foot))
        .num("foot_error_max_m", mx(e_foot))
        .num("zmp_in_polygon_ratio", polygon_samples ? double(in_polygon) / polygon_samples : 0.0)
        .num("ik_warnings", ik_warnings)
        .num("dcm_fallbacks", dcm_fallbacks)
        .obj("cycle_time_us", ct)
        .num("real_time_factor", wall > 0 ? t / wall : 0.0)
        .nums("foot_geometry", {c.robot_config.foot_length, c.robot_config.foot_width, c.robot_config.foot_offset_x,
                                c.robot_config.foot_offset_y});
    result.fell = plant.fell();
    result.fall_reason = plant.fell() ? plant.fallReason() : reason;
    result.summary_json = j.text();
    std::ofstream f(out_dir + "/summary.json");
    f << result.summary_json << "\n";
  };

  try {
    for (int k = 0; k * dt < t_total - 1e-9; ++k) {
      t = k * dt;
      // ---- coordinator: merge a new command by replanning from the current plan state ----
      if (has_change && !replanned && t >= t_walk0 + c.scenario.change_time) {
        const double shift = t - t_walk0;  // walk time of the new plan's time 0
        plan = planner::replan(plan, t - t_start, change_cmd);
        t_start = t;
        t_total = t_start + plan.duration() + c.scenario.stand_after;
        while (!all_steps.empty() && all_steps.back().t_touchdown > shift) all_steps.pop_back();
        for (planner::Footstep f : plan.footsteps()) {
          f.t_liftoff += shift;
          f.t_touchdown += shift;
          if (f.t_touchdown > shift) all_steps.push_back(f);
        }
        writeFootsteps(all_steps, out_dir + "/footsteps.csv");
        replanned = true;
      }
      const sim::SensorReadings& sr = plant.sensors();
      const auto tick0 = Clock::now();
      // ---- estimation ----
      readSensors(sr, sin);
      const double tp = std::max(0.0, t - t_start);
      plan.sample(tp, ps);
      // The new stance foot becomes the anchor at its planned footstep pose, not at its odometry estimate.
      // Measured (10 m, 0.2 m/s): with the odometry anchor both feet drift ~1 mm inward per step in the
      // estimate (and in truth: left sole y 0.080 -> 0.059 m after 25 steps) while the position-mode IK keeps
      // them on the plan in its own integrated world; layers 2-3 then disagree by the accumulated drift and
      // the robot falls sideways after 20-30 steps. Anchoring on the plan keeps the estimate, the DCM/ZMP
      // references and the IK in one frame (the jump at each switch is one step's landing error, mm).
      // estimation.anchor = odometry restores the odometry anchor (diagnostics).
      if (odometry_anchor) {
        if (ps.phase == planner::Phase::LeftStance) est.setAnchor(estimation::Anchor::left);
        if (ps.phase == planner::Phase::RightStance) est.setAnchor(estimation::Anchor::right);
      } else {
        if (ps.phase == planner::Phase::LeftStance) est.setAnchor(estimation::Anchor::left, poseOf(ps.feet[0]));
        if (ps.phase == planner::Phase::RightStance) est.setAnchor(estimation::Anchor::right, poseOf(ps.feet[1]));
      }
      est.setInput(sin);
      est.advance();
      const auto& es = est.output();
      const auto tick1 = Clock::now();
      // ---- coordinator / plan previews ----
      const bool walking = t >= t_start && tp < plan.duration();
      if (use_mpc) {
        Eigen::Vector2d xi, xid;
        for (int i = 0; i <= N; ++i) {
          plan.dcmAt(tp + i * T, xi, xid);
          mpc_in.W_xi_ref.col(i) = xi;
        }
        if (c.dcm_controller.mpc.constrain_horizon) {
          planner::SupportPolygon sp;
          for (int i = 0; i < N; ++i) {
            plan.supportAt(tp + i * T, sp);
            mpc_in.support[i] = halfplanes(sp);
          }
        } else {
          mpc_in.support[0] = halfplanes(ps.support);
        }
      }
      const auto tick2 = Clock::now();
      // ---- layer 2: DCM controller ----
      Eigen::Vector2d zmp_des;
      if (first) zmp_des_prev = es.zmp_valid ? es.W_zmp : ps.W_zmp;
      if (use_mpc) {
        mpc_in.W_xi = es.W_xi;
        mpc_in.W_r_prev = zmp_des_prev;
        mpc.setInput(mpc_in);
        const auto st = mpc.advance();
        if (st == simplified::DcmStatus::fallback || st == simplified::DcmStatus::failed) ++dcm_fallbacks;
        zmp_des = mpc.output().W_r_zmp;
        log.set(c_dcmst, static_cast<double>(st));
      } else {
        iin.W_xi = es.W_xi;
        iin.W_xi_ref = ps.W_xi;
        iin.W_xi_ref_dot = ps.W_xi_dot;
        iin.support = halfplanes(ps.support);
        inst.setInput(iin);
        const auto st = inst.advance();
        if (st == simplified::DcmStatus::fallback || st == simplified::DcmStatus::failed) ++dcm_fallbacks;
        zmp_des = inst.output().W_r_zmp;
        log.set(c_dcmst, static_cast<double>(st));
      }
      zmp_des_prev = zmp_des;
      const auto tick3 = Clock::now();
      // ---- layer 2: ZMP-CoM controller ----
      if (first) zc.reset(es.W_p_com.head<2>(), false);
      zin.W_x = es.W_p_com.head<2>();
      zin.W_x_ref = ps.W_p_com.head<2>();
      zin.W_x_dot_ref = ps.W_v_com.head<2>();
      zin.W_r_ref = zmp_des;
      zin.W_r = es.zmp_valid ? es.W_zmp : zmp_des;
      zin.walking = walking;
      zc.setInput(zin);
      zc.advance();
      const auto& zo = zc.output();
      const auto tick4 = Clock::now();
      // ---- layer 3: whole-body QP-IK ----
      wbin.W_H_B = es.W_H_B;
      wbin.W_v_B = es.nu.head<6>();
      wbin.s = es.s;
      wbin.s_dot = es.s_dot;
      wbin.W_H_L_ref = poseOf(ps.feet[0]);
      wbin.W_H_R_ref = poseOf(ps.feet[1]);
      wbin.W_v_L_ref << ps.feet[0].W_v, ps.feet[0].W_omega;
      wbin.W_v_R_ref << ps.feet[1].W_v, ps.feet[1].W_omega;
      wbin.W_p_com_ref << zo.W_x_des, ps.W_p_com.z();
      wbin.W_v_com_ref << zo.W_x_dot_des, ps.W_v_com.z();
      if (open_loop) {
        wbin.W_p_com_ref = ps.W_p_com;
        wbin.W_v_com_ref = ps.W_v_com;
      }
      if (first) {
        model::update(m, md, es.W_H_B, es.s);
        const double yaw0 = 0.5 * (yawOf(es.W_H_L.R) + yawOf(es.W_H_R.R));
        F_R_T = rotZ(-yaw0) * model::framePose(m, md, torso_frame).R;
      }
      wbin.W_R_T_ref = rotZ(0.5 * (yawOf(ps.feet[0].W_R) + yawOf(ps.feet[1].W_R))) * F_R_T;
      ik.setInput(wbin);
      const auto ist = ik.advance();
      if (ik.output().warning) ++ik_warnings;
      const auto& io = ik.output();
      if (position_mode) {
        jc.s_des = io.s_des;
        jc.s_dot_des = io.s_dot_cmd;
      } else {
        jc.s_des = es.s;
        jc.s_dot_des = io.s_dot_cmd;
      }
      const auto tick5 = Clock::now();
      first = false;

      // ---- timing and metrics ----
      tt_est.push_back(us(tick0, tick1));
      tt_plan.push_back(us(tick1, tick2));
      tt_dcm.push_back(us(tick2, tick3));
      tt_zc.push_back(us(tick3, tick4));
      tt_ik.push_back(us(tick4, tick5));
      tt_tot.push_back(us(tick0, tick5));
      e_dcm.push_back((es.W_xi - ps.W_xi).norm());
      e_com.push_back((es.W_p_com - ps.W_p_com).norm());
      if (es.zmp_valid) e_zmp.push_back((es.W_zmp - zmp_des).norm());
      e_foot.push_back((es.W_H_L.p - ps.feet[0].W_p).norm());
      e_foot.push_back((es.W_H_R.p - ps.feet[1].W_p).norm());
      {  // measured ZMP inside the polygon of the feet in contact (true poses)
        std::array<Eigen::Vector2d, 8> pts;
        int np = 0;
        if (sr.left_contact) footCorners(c.robot_config, plant.leftSolePose(), true, pts, np);
        if (sr.right_contact) footCorners(c.robot_config, plant.rightSolePose(), false, pts, np);
        if (np > 0 && sr.zmp_valid) {
          ++polygon_samples;
          if (planner::SupportPolygon::convexHull(pts, np).margin(sr.W_p_zmp.head<2>()) >= -1e-3) ++in_polygon;
        }
      }

      // ---- log ----
      log.set(c_t, t);
      log.set(c_phase, static_cast<double>(ps.phase));
      log.set(c_walking, walking ? 1.0 : 0.0);
      for (int a = 0; a < 2; ++a) {
        log.set(c_dcm_des[a], ps.W_xi[a]);
        log.set(c_dcm_meas[a], es.W_xi[a]);
        log.set(c_zmp_ref[a], ps.W_zmp[a]);
        log.set(c_zmp_des[a], zmp_des[a]);
        log.set(c_zmp_meas[a], es.zmp_valid ? es.W_zmp[a] : NAN);
        log.set(c_com_cmd[a], zo.W_x_des[a]);
      }
      for (int a = 0; a < 3; ++a) {
        log.set(c_com_des[a], ps.W_p_com[a]);
        log.set(c_com_meas[a], es.W_p_com[a]);
        log.set(c_lf_des[a], ps.feet[0].W_p[a]);
        log.set(c_lf_meas[a], es.W_H_L.p[a]);
        log.set(c_rf_des[a], ps.feet[1].W_p[a]);
        log.set(c_rf_meas[a], es.W_H_R.p[a]);
        log.set(c_base_est[a], es.W_H_B.p[a]);
      }
      const Eigen::Vector3d bt = plant.basePose().p;
      for (int a = 0; a < 3; ++a) log.set(c_base_true[a], bt[a]);
      {  // ground truth: MuJoCo CoM and the CoP of the floor contact forces
        const Eigen::Vector3d ct = plant.comPosition(), pt = plant.contactCoP();
        const bool cop_ok = plant.contactNormalForce() > 1.0;
        for (int a = 0; a < 3; ++a) log.set(c_com_true[a], ct[a]);
        for (int a = 0; a < 2; ++a) log.set(c_cop_true[a], cop_ok ? pt[a] : NAN);
      }
      {
        const Eigen::Vector3d lt = plant.leftSolePose().p, rt = plant.rightSolePose().p;
        for (int a = 0; a < 3; ++a) {
          log.set(c_lf_true[a], lt[a]);
          log.set(c_rf_true[a], rt[a]);
        }
        auto rp = [](const Eigen::Matrix3d& R, int col_roll, int col_pitch, CsvLog& lg) {
          const Eigen::Matrix3d R0 = rotZ(-yawOf(R)) * R;
          lg.set(col_roll, std::atan2(R0(2, 1), R0(2, 2)) * 180.0 / M_PI);
          lg.set(col_pitch, std::asin(std::clamp(-R0(2, 0), -1.0, 1.0)) * 180.0 / M_PI);
        };
        rp(plant.leftSolePose().R, c_lf_roll, c_lf_pitch, log);
        rp(plant.rightSolePose().R, c_rf_roll, c_rf_pitch, log);
      }
      {
        const Eigen::Matrix3d Rt = plant.basePose().R, Re = es.W_H_B.R;
        const Eigen::Matrix3d Rt0 = rotZ(-yawOf(Rt)) * Rt;  // heading removed
        log.set(c_tilt_true, std::acos(std::clamp(Rt(2, 2), -1.0, 1.0)) * 180.0 / M_PI);
        log.set(c_tilt_est, std::acos(std::clamp(Re(2, 2), -1.0, 1.0)) * 180.0 / M_PI);
        log.set(c_roll_true, std::atan2(Rt0(2, 1), Rt0(2, 2)) * 180.0 / M_PI);
        log.set(c_pitch_true, std::asin(std::clamp(-Rt0(2, 0), -1.0, 1.0)) * 180.0 / M_PI);
        const Eigen::Matrix3d Rd = ik.output().W_H_B_des.R, Rd0 = rotZ(-yawOf(Rd)) * Rd;
        log.set(c_roll_des, std::atan2(Rd0(2, 1), Rd0(2, 2)) * 180.0 / M_PI);
        log.set(c_pitch_des, std::asin(std::clamp(-Rd0(2, 0), -1.0, 1.0)) * 180.0 / M_PI);
      }
      double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
      for (int i = 0; i < ps.support.n; ++i) {
        xmin = std::min(xmin, ps.support.W_v[i].x());
        xmax = std::max(xmax, ps.support.W_v[i].x());
        ymin = std::min(ymin, ps.support.W_v[i].y());
        ymax = std::max(ymax, ps.support.W_v[i].y());
      }
      log.set(c_sxmin, xmin);
      log.set(c_sxmax, xmax);
      log.set(c_symin, ymin);
      log.set(c_symax, ymax);
      log.set(c_lc, sr.left_contact);
      log.set(c_rc, sr.right_contact);
      log.set(c_ikst, static_cast<double>(ist));
      log.set(c_t_est, tt_est.back());
      log.set(c_t_plan, tt_plan.back());
      log.set(c_t_dcm, tt_dcm.back());
      log.set(c_t_zc, tt_zc.back());
      log.set(c_t_ik, tt_ik.back());
      log.set(c_t_tot, tt_tot.back());
      for (size_t i = 0; i < c_s_des.size(); ++i) {
        log.set(c_s_des[i], jc.s_des[i]);
        log.set(c_s_meas[i], sr.s[i]);
      }
      log.commit();
      if (qlog && k % 4 == 0) {
        const Eigen::VectorXd q = plant.qpos();
        std::fprintf(qlog, "%.4f", t);
        for (int i = 0; i < q.size(); ++i) std::fprintf(qlog, ",%.6g", q[i]);
        std::fprintf(qlog, "\n");
      }

      // ---- plant ----
      if (!plant.step(jc)) break;
      if (progress && k % 10 == 0 && !progress(t, t_total)) {
        result.interrupted = true;
        break;
      }
    }
    t = plant.time() - t0_plant;
    if (progress && !result.interrupted) progress(t_total, t_total);
  } catch (...) {
    result.interrupted = true;
    finish("exception");
    throw;
  }
  finish(result.interrupted ? "interrupted" : "");
  return result;
}

}  // namespace dcmwalk::app
