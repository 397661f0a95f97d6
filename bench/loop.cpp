// Where the time of a closed-loop walk goes (issue 13): the loop plant -> sensors -> controller -> command -> plant
// of app::runWalk, without its log and metrics, timed per tick, for the 2 m demo walk (0.2 m/s, nominal realism,
// seed 0) of each architecture; then the same walk through app::runWalk itself (log.csv, timing.csv, metrics,
// summary into a temporary folder), whose extra wall time over the bare loop is the logging and metrics.
// Per tick: the controller (setInput + advance) in wall time and in the thread's CPU time
// (CLOCK_THREAD_CPUTIME_ID: the time the thread ran, without the time it waited for a core), the plant step in
// wall time; and the involuntary context switches of the run (getrusage RUSAGE_THREAD). A tick whose wall time is
// far above its CPU time was preempted: on a loaded machine that, not the code, sets the wall-clock p99.
// Prints a markdown table and one JSON line; progress on stderr.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_runner.hpp"

using namespace dcmwalk;

namespace {
using Clock = std::chrono::steady_clock;
double us(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }
double threadCpuUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}
long involuntarySwitches() {
  rusage ru;
  getrusage(RUSAGE_THREAD, &ru);
  return ru.ru_nivcsw;
}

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
  Stat ctrl_wall, ctrl_cpu, plant_wall;
  double sim_s = 0, loop_s = 0, run_walk_rtf = 0;
  long nivcsw = 0;
  int ticks = 0, ticks_over_100us = 0, ticks_over_100us_cpu = 0;
  bool fell = false;
};

/// The real-time factor app::runWalk measured around its own loop (timing.json, or summary.json before it).
double runWalkRtf(const std::string& dir) {
  for (const char* f : {"/timing.json", "/summary.json"}) {
    std::ifstream in(dir + f);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t i = text.find("\"real_time_factor\": ");
    if (i != std::string::npos) return std::strtod(text.c_str() + i + 20, nullptr);
  }
  return NAN;
}

/// The bare loop of app::runWalk (its order: sensors, setInput, command, advance, plant step).
Result bareLoop(const app::Config& c) {
  Result r;
  const model::RobotModel model(c.robot_config);
  sim::Plant plant(c.robot_config, c.sim, static_cast<std::uint64_t>(c.scenario.seed));
  plant.reset();
  controller::WalkingController ctrl;
  ctrl.initialize(app::controllerParams(c), model);
  ctrl.reset(plant.leftSolePose());
  const planner::WalkCommand cmd = app::scenarioCommand(c);  // velocity: no frame to convert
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
  std::vector<double> cw, cc, pw;
  const int bound = static_cast<int>(120.0 / dt);
  cw.reserve(bound), cc.reserve(bound), pw.reserve(bound);
  const long sw0 = involuntarySwitches();
  const auto wall0 = Clock::now();
  for (int k = 0; k < bound && k * dt < t_end - 1e-9; ++k) {
    const double t = k * dt;
    app::readSensors(plant.sensors(), in);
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
    const bool ok = plant.step(joints);
    const auto e = Clock::now();
    if (k > 0) {  // the first tick plans and starts the estimator
      cw.push_back(us(a, b)), cc.push_back(cb - ca);
      r.ticks_over_100us += us(a, b) > 100.0;
      r.ticks_over_100us_cpu += cb - ca > 100.0;
    }
    pw.push_back(us(b, e));
    if (!ok) break;
  }
  r.loop_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  r.nivcsw = involuntarySwitches() - sw0;
  r.sim_s = plant.time();
  r.fell = plant.fell();
  r.ticks = static_cast<int>(cw.size());
  r.ctrl_wall = stat(cw), r.ctrl_cpu = stat(cc), r.plant_wall = stat(pw);
  return r;
}
}  // namespace

int main(int argc, char** argv) {
  bench::Args args("dcmwalk-bench-loop",
                   "Where the time of a closed-loop walk goes: per architecture, the bare loop (plant and controller, "
                   "no logs) timed per tick (controller wall and thread-CPU time, plant step), then app::runWalk "
                   "(with log.csv, metrics, summary) for the logging's share; the 2 m walk at 0.2 m/s, nominal, "
                   "seed 0. Markdown table and one JSON line on stdout.");
  args.opt("distance", "2", "walk length [m] (scenario.distance)");
  args.opt("archs", "mpc_position,mpc_velocity,instantaneous_position,instantaneous_velocity",
           "comma-separated architectures <dcm_controller>_<wholebody>");
  args.opt("set", "", "extra config overrides KEY=VALUE, separated by ';'");
  args.parse(argc, argv);
  std::vector<std::string> archs;
  for (std::string s = args.str("archs") + ","; !s.empty();) {
    const size_t i = s.find(',');
    if (i > 0) archs.push_back(s.substr(0, i));
    s = s.substr(i + 1);
  }
  std::vector<std::string> extra;
  for (std::string s = args.str("set") + ";"; !s.empty();) {
    const size_t i = s.find(';');
    if (i > 0) extra.push_back(s.substr(0, i));
    s = s.substr(i + 1);
  }
  std::vector<Result> res;
  for (const auto& a : archs) {
    const size_t u = a.find('_');
    if (u == std::string::npos) args.fail("argument --archs: expected <dcm_controller>_<wholebody>, got '" + a + "'");
    std::vector<std::string> ov = {"dcm_controller.type=" + a.substr(0, u), "wholebody.mode=" + a.substr(u + 1),
                                   "scenario.speed=0.2", "scenario.distance=" + args.str("distance"),
                                   "scenario.log_joints=false"};
    ov.insert(ov.end(), extra.begin(), extra.end());
    const app::Config c = app::loadConfig({}, ov, {"sim.profile=nominal"});
    std::fprintf(stderr, "loop: %s: bare loop\n", a.c_str());
    Result r = bareLoop(c);
    r.arch = a;
    std::fprintf(stderr, "loop: %s: app::runWalk\n", a.c_str());
    const std::string dir = (std::filesystem::temp_directory_path() / ("dcmwalk-bench-loop-" + a)).string();
    app::runWalk(c, dir, nullptr);
    r.run_walk_rtf = runWalkRtf(dir);
    std::filesystem::remove_all(dir);
    res.push_back(r);
  }
  double la[3] = {0, 0, 0};
  if (getloadavg(la, 3) < 0) la[0] = -1;
  std::printf("load average at the end: %.2f %.2f %.2f\n\n", la[0], la[1], la[2]);
  std::printf("| architecture | ticks | controller wall median / p99 / max [us] | controller CPU median / p99 / max [us] "
              "| ticks > 100 us wall / CPU | plant step median [us] | loop: plant / controller [%%] | involuntary "
              "switches | real-time factor: bare loop / runWalk (+ log, metrics) | fell |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : res) {
    const double loop_us = r.loop_s * 1e6;
    std::printf("| %s | %d | %.1f / %.1f / %.0f | %.1f / %.1f / %.0f | %d / %d | %.0f | %.0f / %.0f | %ld | %.1f / %.1f | "
                "%s |\n",
                r.arch.c_str(), r.ticks, r.ctrl_wall.med, r.ctrl_wall.p99, r.ctrl_wall.max, r.ctrl_cpu.med,
                r.ctrl_cpu.p99, r.ctrl_cpu.max, r.ticks_over_100us, r.ticks_over_100us_cpu, r.plant_wall.med,
                100 * r.plant_wall.sum / loop_us, 100 * r.ctrl_wall.sum / loop_us, r.nivcsw, r.sim_s / r.loop_s,
                r.run_walk_rtf, r.fell ? "yes" : "no");
  }
  std::printf("{\"bench\": \"loop\", \"loadavg\": [%.2f, %.2f, %.2f], \"results\": [", la[0], la[1], la[2]);
  for (size_t i = 0; i < res.size(); ++i) {
    const auto& r = res[i];
    std::printf("%s{\"arch\": \"%s\", \"ticks\": %d, \"ctrl_wall_us\": {\"median\": %.2f, \"p99\": %.2f, \"max\": %.1f}, "
                "\"ctrl_cpu_us\": {\"median\": %.2f, \"p99\": %.2f, \"max\": %.1f}, \"plant_step_median_us\": %.1f, "
                "\"loop_s\": %.4f, \"plant_s\": %.4f, \"ctrl_s\": %.4f, \"sim_s\": %.3f, \"rtf_bare\": %.2f, "
                "\"rtf_run_walk\": %.2f, \"nivcsw\": %ld, \"fell\": %s}",
                i ? ", " : "", r.arch.c_str(), r.ticks, r.ctrl_wall.med, r.ctrl_wall.p99, r.ctrl_wall.max,
                r.ctrl_cpu.med, r.ctrl_cpu.p99, r.ctrl_cpu.max, r.plant_wall.med, r.loop_s, r.plant_wall.sum * 1e-6,
                r.ctrl_wall.sum * 1e-6, r.sim_s, r.sim_s / r.loop_s, r.run_walk_rtf,
                r.nivcsw, r.fell ? "true" : "false");
  }
  std::printf("]}\n");
  return 0;
}
