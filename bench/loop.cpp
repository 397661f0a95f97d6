// Where the time of a closed-loop walk goes (issue 13): the loop of app::runWalk (plant -> sensors -> controller ->
// command -> plant, with its log.csv / timing.csv rows (WalkLog) and metrics (WalkMetrics), into a temporary
// folder), rebuilt here with each part timed per tick, for the 2 m demo walk (0.2 m/s, nominal realism, seed 0)
// of each architecture. Every part is timed in the thread's CPU time (CLOCK_THREAD_CPUTIME_ID: the time the thread
// ran, without the time it waited for a core), the controller (setInput + advance) also in wall time; plus the
// involuntary context switches of the run (getrusage RUSAGE_THREAD). A tick whose wall time is far above its CPU
// time was preempted: on a loaded machine that, not the code, sets the wall-clock p99. The CPU real-time factor
// (simulated time / CPU time of the loop) is what the walk runs at on a core of its own; the wall one is what it
// ran at here. Prints a markdown table and one JSON line; progress on stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "bench_clock.hpp"
#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_log.hpp"
#include "dcmwalk/app/walk_metrics.hpp"
#include "dcmwalk/app/walk_runner.hpp"

using namespace dcmwalk;
using bench::involuntarySwitches;
using bench::threadCpuUs;

namespace {
using Clock = std::chrono::steady_clock;
double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

struct Stat {
  double med = 0, p99 = 0, max = 0, sum = 0;
};
Stat stat(std::vector<double> v) {
  Stat s;
  if (v.empty()) return s;
  for (double x : v) s.sum += x;
  std::sort(v.begin(), v.end());
  s.med = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<size_t>(0.99 * v.size()))];
  s.max = v.back();
  return s;
}

struct Result {
  std::string arch;
  Stat ctrl_wall, ctrl_cpu, plant_wall, plant_cpu, log_cpu, metrics_cpu;
  double sim_s = 0, loop_s = 0, loop_cpu_s = 0;
  long nivcsw = 0;
  int ticks = 0, ticks_over_100us = 0, ticks_over_100us_cpu = 0;
  bool fell = false;
  sim::Plant::PhysicsProfile prof;  // with --profile 1
};

/// The loop of app::runWalk (its order: sensors, setInput, command, advance, metrics, log, plant step).
Result timedLoop(const app::Config& c, const std::string& dir, bool profile) {
  Result r;
  const model::RobotModel model(c.robot_config);
  sim::Plant plant(c.robot_config, c.sim, static_cast<std::uint64_t>(c.scenario.seed));
  plant.reset();
  sim::Plant::enableStageTimers(profile);
  plant.setProfiling(profile);
  controller::WalkingController ctrl;
  ctrl.initialize(app::controllerParams(c), model);
  ctrl.reset(plant.leftSolePose());
  const planner::WalkCommand cmd = app::scenarioCommand(c);  // velocity: no frame to convert
  std::filesystem::create_directories(dir);
  app::WalkLog log(dir, model.jointNames(), c.scenario.log_joints);
  estimation::SensorInput in;
  in.s = Eigen::VectorXd::Zero(model.nJoints());
  in.s_dot = Eigen::VectorXd::Zero(model.nJoints());
  sim::JointCommand joints;
  joints.mode = c.wholebody.mode == "position" ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity;
  joints.s_des = plant.homePosture();
  joints.s_dot_des = Eigen::VectorXd::Zero(model.nJoints());
  const double dt = c.sim.control_dt;
  double t_end = 1e9;
  bool commanded = false;
  std::vector<double> cw, cc, pw, pc, lc, mc;
  const int bound = static_cast<int>(120.0 / dt);
  app::WalkMetrics metrics(c.robot_config, ctrl.omega(), bound);
  cw.reserve(bound), cc.reserve(bound), pw.reserve(bound), pc.reserve(bound), lc.reserve(bound), mc.reserve(bound);
  const long sw0 = involuntarySwitches();
  const auto wall0 = Clock::now();
  const double cpu0 = threadCpuUs();
  for (int k = 0; k < bound && k * dt < t_end - 1e-9; ++k) {
    const double t = k * dt;
    const sim::SensorReadings& sr = plant.sensors();
    app::readSensors(sr, in);
    const auto a = Clock::now();
    const double ca = threadCpuUs();
    ctrl.setInput(in, t);
    if (!commanded && t >= c.scenario.stand_before - 1e-9) {
      ctrl.setCommand(cmd);
      commanded = true;
      t_end = ctrl.planEndTime() + c.scenario.stand_after;
    }
    ctrl.advance();
    const double cb = threadCpuUs();
    const auto b = Clock::now();
    joints.s_des = ctrl.output().s_des;
    joints.s_dot_des = ctrl.output().s_dot_des;
    metrics.add(ctrl.output(), plant, sr, ctrl.footsteps());
    const double cm = threadCpuUs();
    log.record(ctrl.output(), plant, sr);
    const double cl = threadCpuUs();
    const auto pa = Clock::now();
    const bool ok = plant.step(joints);
    const auto e = Clock::now();
    const double cp = threadCpuUs();
    if (k > 0) {  // the first tick plans and starts the estimator
      cw.push_back(us(a, b)), cc.push_back(cb - ca);
      r.ticks_over_100us += us(a, b) > 100.0;
      r.ticks_over_100us_cpu += cb - ca > 100.0;
    }
    pw.push_back(us(pa, e)), pc.push_back(cp - cl), lc.push_back(cl - cm), mc.push_back(cm - cb);
    if (!ok) break;
  }
  log.flush();
  r.loop_cpu_s = (threadCpuUs() - cpu0) * 1e-6;
  r.loop_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  r.nivcsw = involuntarySwitches() - sw0;
  r.sim_s = plant.time();
  r.fell = plant.fell();
  if (profile) r.prof = plant.physicsProfile();
  sim::Plant::enableStageTimers(false);
  r.ticks = static_cast<int>(cw.size());
  r.ctrl_wall = stat(cw), r.ctrl_cpu = stat(cc), r.plant_wall = stat(pw), r.plant_cpu = stat(pc);
  r.log_cpu = stat(lc), r.metrics_cpu = stat(mc);
  return r;
}
/// With --profile 1: per architecture, MuJoCo's stage timers per physics step and the contact statistics.
void printProfiles(const std::vector<Result>& res) {
  for (const auto& r : res) {
    const auto& p = r.prof;
    const double n = std::max(1L, p.steps);
    std::printf("\n%s: %ld physics steps; per step (mean): %.2f contacts (max %d), %.1f constraint rows (max %d), "
                "%.2f solver iterations (max %d); %d geoms can collide\n\n| MuJoCo stage | us / physics step | "
                "share of step [%%] |\n|---|---|---|\n",
                r.arch.c_str(), p.steps, p.contacts / n, p.max_contacts, p.efc_rows / n, p.max_efc_rows,
                p.solver_iterations / n, p.max_solver_iterations, p.n_collision_geoms);
    double step_sum = 0;  // the plant splits mj_step into mj_step1 + mj_step2: no "step" timer, sum the parts
    for (const auto& [name, us] : p.timer_us)
      if (name == "position" || name == "velocity" || name == "actuation" || name == "constraint" || name == "advance")
        step_sum += us;
    for (const auto& [name, us] : p.timer_us)
      if (us > 0) std::printf("| %s | %.2f | %.1f |\n", name.c_str(), us / n, 100 * us / std::max(1e-9, step_sum));
    std::printf("| (position + velocity + actuation + constraint + advance) | %.2f | 100 |\n\n| geom pair in contact "
                "| contact points, summed over the steps |\n|---|---|\n", step_sum / n);
    for (const auto& [pair, steps] : p.pairs_in_contact) std::printf("| %s | %ld |\n", pair.c_str(), steps);
  }
}
}  // namespace

int main(int argc, char** argv) {
  bench::Args args("dcmwalk-bench-loop",
                   "Where the time of a closed-loop walk goes: per architecture, the loop of app::runWalk (plant, "
                   "controller, log.csv rows, metrics) timed per part and tick in thread-CPU time (the controller also "
                   "in wall time); the 2 m walk at 0.2 m/s, nominal, seed 0. Markdown table and one JSON line on "
                   "stdout.");
  args.opt("distance", "2", "walk length [m] (scenario.distance)");
  args.opt("archs", "mpc_position,mpc_velocity,instantaneous_position,instantaneous_velocity",
           "comma-separated architectures <dcm_controller>_<wholebody>");
  args.opt("set", "", "extra config overrides KEY=VALUE, separated by ';'");
  args.opt("profile", "0",
           "1: also where the physics time goes (MuJoCo's stage timers per physics step, contacts, constraint rows, "
           "solver iterations, the geom pairs in contact); the timers' clock reads add to the plant's time");
  args.parse(argc, argv);
  const bool profile = args.integer("profile", 0) > 0;
  const std::vector<std::string> archs = args.list("archs"), extra = args.list("set", ';');
  std::vector<Result> res;
  for (const auto& a : archs) {
    const size_t u = a.find('_');
    if (u == std::string::npos) args.fail("argument --archs: expected <dcm_controller>_<wholebody>, got '" + a + "'");
    std::vector<std::string> ov = {"dcm_controller.type=" + a.substr(0, u), "wholebody.mode=" + a.substr(u + 1),
                                   "scenario.speed=0.2", "scenario.distance=" + args.str("distance"),
                                   "scenario.log_joints=false"};
    ov.insert(ov.end(), extra.begin(), extra.end());
    const app::Config c = app::loadConfig({}, ov, {"sim.profile=nominal"});
    std::fprintf(stderr, "loop: %s\n", a.c_str());
    const std::string dir = (std::filesystem::temp_directory_path() / ("dcmwalk-bench-loop-" + a)).string();
    Result r = timedLoop(c, dir, profile);
    std::filesystem::remove_all(dir);
    r.arch = a;
    res.push_back(r);
  }
  double la[3] = {0, 0, 0};
  if (getloadavg(la, 3) < 0) la[0] = -1;
  std::printf("load average at the end: %.2f %.2f %.2f\n\n", la[0], la[1], la[2]);
  std::printf("| architecture | ticks | controller wall median / p99 / max [us] | controller CPU median / p99 / max "
              "[us] | ticks > 100 us wall / CPU | CPU per tick, median [us]: plant / log / metrics | CPU share of the "
              "loop [%%]: plant / controller / log / metrics / rest | involuntary switches | real-time factor: CPU / "
              "wall | fell |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : res) {
    const double cpu_us = r.loop_cpu_s * 1e6;
    const double rest = cpu_us - r.plant_cpu.sum - r.ctrl_cpu.sum - r.log_cpu.sum - r.metrics_cpu.sum;
    std::printf("| %s | %d | %.1f / %.1f / %.0f | %.1f / %.1f / %.0f | %d / %d | %.0f / %.1f / %.1f | %.0f / %.0f / "
                "%.1f / %.1f / %.1f | %ld | %.1f / %.1f | %s |\n",
                r.arch.c_str(), r.ticks, r.ctrl_wall.med, r.ctrl_wall.p99, r.ctrl_wall.max, r.ctrl_cpu.med,
                r.ctrl_cpu.p99, r.ctrl_cpu.max, r.ticks_over_100us, r.ticks_over_100us_cpu, r.plant_cpu.med,
                r.log_cpu.med, r.metrics_cpu.med, 100 * r.plant_cpu.sum / cpu_us, 100 * r.ctrl_cpu.sum / cpu_us,
                100 * r.log_cpu.sum / cpu_us, 100 * r.metrics_cpu.sum / cpu_us, 100 * rest / cpu_us, r.nivcsw,
                r.sim_s / r.loop_cpu_s, r.sim_s / r.loop_s, r.fell ? "yes" : "no");
  }
  std::printf("{\"bench\": \"loop\", \"loadavg\": [%.2f, %.2f, %.2f], \"results\": [", la[0], la[1], la[2]);
  for (size_t i = 0; i < res.size(); ++i) {
    const auto& r = res[i];
    std::printf("%s{\"arch\": \"%s\", \"ticks\": %d, \"ctrl_wall_us\": {\"median\": %.2f, \"p99\": %.2f, \"max\": %.1f}, "
                "\"ctrl_cpu_us\": {\"median\": %.2f, \"p99\": %.2f, \"max\": %.1f}, \"plant_cpu_median_us\": %.1f, "
                "\"log_cpu_median_us\": %.2f, \"metrics_cpu_median_us\": %.2f, \"loop_wall_s\": %.4f, "
                "\"loop_cpu_s\": %.4f, \"plant_cpu_s\": %.4f, \"ctrl_cpu_s\": %.4f, \"log_cpu_s\": %.4f, "
                "\"metrics_cpu_s\": %.4f, \"sim_s\": %.3f, \"rtf_cpu\": %.2f, \"rtf_wall\": %.2f, \"nivcsw\": %ld, "
                "\"fell\": %s}",
                i ? ", " : "", r.arch.c_str(), r.ticks, r.ctrl_wall.med, r.ctrl_wall.p99, r.ctrl_wall.max,
                r.ctrl_cpu.med, r.ctrl_cpu.p99, r.ctrl_cpu.max, r.plant_cpu.med, r.log_cpu.med, r.metrics_cpu.med,
                r.loop_s, r.loop_cpu_s, r.plant_cpu.sum * 1e-6, r.ctrl_cpu.sum * 1e-6, r.log_cpu.sum * 1e-6,
                r.metrics_cpu.sum * 1e-6, r.sim_s, r.sim_s / r.loop_cpu_s, r.sim_s / r.loop_s, r.nivcsw,
                r.fell ? "true" : "false");
  }
  std::printf("]}\n");
  if (profile) printProfiles(res);
  return 0;
}
