// Which controller ticks are slow, and is it the code or the machine (issue 13): per architecture, one closed-loop
// walk (the loop of app::runWalk: 2 m at 0.2 m/s, nominal, seed 0) records every tick's sensor input; the
// recorded inputs are then replayed through a fresh WalkingController in isolation, --reps times (no plant, no
// log), each tick (setInput + advance) timed in wall time and in the thread's CPU time (CLOCK_THREAD_CPUTIME_ID,
// the time the thread ran). The replay is checked to give the recorded joint commands bit for bit, so every
// repetition runs the same code path on the same data: a tick that is slow in one repetition only was the
// machine (preemption, cache, frequency), a tick that is slow in all of them is the code. Hence, besides the
// median and p99 of each repetition (and their spread over the repetitions), the median and p99 of the per-tick
// minimum over the repetitions, and the slowest ticks by that minimum with what happened in them (plan phase,
// support switch, replan, re-anchoring, the blocks' own times, TickTimes). Markdown tables and one JSON line on
// stdout; progress on stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "bench_clock.hpp"
#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_runner.hpp"

using namespace dcmwalk;
using bench::involuntarySwitches;
using bench::threadCpuUs;

namespace {
using Clock = std::chrono::steady_clock;
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

/// A closed-loop walk's controller inputs, tick by tick, and the joint commands the controller answered.
struct Recording {
  std::vector<estimation::SensorInput> in;
  std::vector<double> t;
  std::vector<Eigen::VectorXd> s_des, s_dot_des;
  int command_tick = -1;
  model::Pose W_H_left;
  planner::WalkCommand cmd;
};

Recording record(const app::Config& c) {
  Recording rec;
  const model::RobotModel model(c.robot_config);
  sim::Plant plant(c.robot_config, c.sim, static_cast<std::uint64_t>(c.scenario.seed));
  plant.reset();
  controller::WalkingController ctrl;
  ctrl.initialize(app::controllerParams(c), model);
  rec.W_H_left = plant.leftSolePose();
  ctrl.reset(rec.W_H_left);
  rec.cmd = app::scenarioCommand(c);
  estimation::SensorInput in;
  sim::JointCommand joints;
  joints.mode = c.wholebody.mode == "position" ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity;
  const double dt = c.sim.control_dt;
  double t_end = 1e9;
  for (int k = 0; k < static_cast<int>(120.0 / dt) && k * dt < t_end - 1e-9; ++k) {
    const double t = k * dt;
    app::readSensors(plant.sensors(), in);
    ctrl.setInput(in, t);
    if (rec.command_tick < 0 && t >= c.scenario.stand_before - 1e-9) {
      ctrl.setCommand(rec.cmd);
      rec.command_tick = k;
      t_end = ctrl.planEndTime() + c.scenario.stand_after;
    }
    ctrl.advance();
    rec.in.push_back(in), rec.t.push_back(t);
    rec.s_des.push_back(ctrl.output().s_des), rec.s_dot_des.push_back(ctrl.output().s_dot_des);
    joints.s_des = ctrl.output().s_des;
    joints.s_dot_des = ctrl.output().s_dot_des;
    if (!plant.step(joints)) break;
  }
  return rec;
}

/// What happened in a tick (from the replay's controller state).
struct TickInfo {
  bool walking = false, phase_change = false, replan = false, reanchor = false, command = false;
  int phase = 0;
  controller::TickTimes times;
};

struct Replay {
  std::vector<double> cpu, wall;
  std::vector<char> switched;  // the thread was preempted (an involuntary context switch) during the tick
  std::vector<TickInfo> info;
  bool identical = true;
};

/// Evicts the caches (--cold): writes a buffer larger than the core's L2 before a tick.
void evictCaches(std::vector<double>& buf) {
  for (size_t i = 0; i < buf.size(); i += 8) buf[i] += 1.0;
}

Replay replay(const app::Config& c, const model::RobotModel& model, const Recording& rec, std::vector<double>* cold) {
  Replay r;
  controller::WalkingController ctrl;
  ctrl.initialize(app::controllerParams(c), model);
  ctrl.reset(rec.W_H_left);
  const size_t n = rec.in.size();
  r.cpu.reserve(n), r.wall.reserve(n), r.info.reserve(n);
  int replans = 0, reanchors = 0, phase = -1;
  for (size_t k = 0; k < n; ++k) {
    if (cold) evictCaches(*cold);
    const long sw0 = involuntarySwitches();
    const auto w0 = Clock::now();
    const double c0 = threadCpuUs();
    ctrl.setInput(rec.in[k], rec.t[k]);
    if (static_cast<int>(k) == rec.command_tick) ctrl.setCommand(rec.cmd);
    ctrl.advance();
    const double c1 = threadCpuUs();
    const auto w1 = Clock::now();
    r.switched.push_back(involuntarySwitches() != sw0);
    r.cpu.push_back(c1 - c0);
    r.wall.push_back(std::chrono::duration<double, std::micro>(w1 - w0).count());
    const auto& o = ctrl.output();
    TickInfo ti;
    ti.walking = o.walking;
    ti.phase = static_cast<int>(o.ref.phase);
    ti.phase_change = phase >= 0 && ti.phase != phase;
    ti.replan = ctrl.replans() != replans;
    ti.reanchor = ctrl.reanchors() != reanchors;
    ti.command = static_cast<int>(k) == rec.command_tick;
    ti.times = o.times;
    phase = ti.phase, replans = ctrl.replans(), reanchors = ctrl.reanchors();
    r.info.push_back(ti);
    r.identical = r.identical && o.s_des == rec.s_des[k] && o.s_dot_des == rec.s_dot_des[k];
  }
  return r;
}

std::string what(const TickInfo& ti) {
  std::string s = ti.walking ? "walking" : "standing";
  if (ti.command) s += ", command (plan)";
  if (ti.phase_change) s += ", support switch";
  if (ti.replan) s += ", replan";
  if (ti.reanchor) s += ", re-anchoring";
  return s;
}

struct ArchResult {
  std::string arch;
  int ticks = 0, reps = 0;
  bool identical = true;
  std::vector<double> med_cpu, p99_cpu, med_wall, p99_wall, max_cpu, p99_cpu_unswitched;
  std::vector<double> switched_ticks;
  double min_med_cpu = 0, min_p99_cpu = 0, min_max_cpu = 0, min_med_wall = 0, min_p99_wall = 0;
  int over100_min_cpu = 0;
};
}  // namespace

int main(int argc, char** argv) {
  bench::Args args("dcmwalk-bench-replay",
                   "Controller ticks replayed in isolation: per architecture the sensor inputs of one closed-loop walk "
                   "(2 m at 0.2 m/s, nominal, seed 0) are recorded, then replayed through a fresh WalkingController "
                   "--reps times, each tick timed in wall and thread-CPU time; per repetition and for the per-tick "
                   "minimum over the repetitions (the code's own time) the median and p99, and the slowest ticks "
                   "with what happened in them. Markdown tables and one JSON line on stdout.");
  args.opt("distance", "2", "walk length [m] (scenario.distance)");
  args.opt("reps", "5", "replays of the recorded inputs per architecture");
  args.opt("slowest", "8", "slowest ticks listed per architecture (by the per-tick minimum CPU time)");
  args.opt("archs", "mpc_position,mpc_velocity,instantaneous_position,instantaneous_velocity",
           "comma-separated architectures <dcm_controller>_<wholebody>");
  args.opt("set", "", "extra config overrides KEY=VALUE, separated by ';'");
  args.opt("cold", "0", "1: evict the caches before every tick (writes 16 MB): the tick after a preemption");
  args.parse(argc, argv);
  std::vector<double> cold_buf;
  if (args.integer("cold", 0) > 0) cold_buf.assign(2u << 20, 0.0);
  const int reps = args.integer("reps", 1), slowest = args.integer("slowest", 0);
  const std::vector<std::string> archs = args.list("archs"), extra = args.list("set", ';');
  std::vector<ArchResult> results;
  std::string slow_tables;
  for (const auto& a : archs) {
    const size_t u = a.find('_');
    if (u == std::string::npos) args.fail("argument --archs: expected <dcm_controller>_<wholebody>, got '" + a + "'");
    std::vector<std::string> ov = {"dcm_controller.type=" + a.substr(0, u), "wholebody.mode=" + a.substr(u + 1),
                                   "scenario.speed=0.2", "scenario.distance=" + args.str("distance")};
    ov.insert(ov.end(), extra.begin(), extra.end());
    const app::Config c = app::loadConfig({}, ov, {"sim.profile=nominal"});
    std::fprintf(stderr, "replay: %s: recording the walk\n", a.c_str());
    const Recording rec = record(c);
    const model::RobotModel model(c.robot_config);
    ArchResult ar;
    ar.arch = a, ar.reps = reps;
    const size_t n = rec.in.size();
    std::vector<double> min_cpu(n, 1e30), min_wall(n, 1e30);
    std::vector<TickInfo> info;
    for (int r = 0; r < reps; ++r) {
      std::fprintf(stderr, "replay: %s: repetition %d of %d\n", a.c_str(), r + 1, reps);
      Replay rp = replay(c, model, rec, cold_buf.empty() ? nullptr : &cold_buf);
      ar.identical = ar.identical && rp.identical;
      // Tick 0 starts the estimator and plans the resting stance: timed, but not a walking tick; left out.
      const std::vector<double> cpu(rp.cpu.begin() + 1, rp.cpu.end()), wall(rp.wall.begin() + 1, rp.wall.end());
      ar.med_cpu.push_back(quantile(cpu, 0.5)), ar.p99_cpu.push_back(quantile(cpu, 0.99));
      ar.med_wall.push_back(quantile(wall, 0.5)), ar.p99_wall.push_back(quantile(wall, 0.99));
      ar.max_cpu.push_back(quantile(cpu, 1.0));
      std::vector<double> calm;
      for (size_t k = 1; k < n; ++k)
        if (!rp.switched[k]) calm.push_back(rp.cpu[k]);
      ar.p99_cpu_unswitched.push_back(quantile(calm, 0.99));
      ar.switched_ticks.push_back(static_cast<double>(n - 1 - calm.size()));
      for (size_t k = 0; k < n; ++k) min_cpu[k] = std::min(min_cpu[k], rp.cpu[k]), min_wall[k] = std::min(min_wall[k], rp.wall[k]);
      if (r == 0) info = rp.info;
    }
    const std::vector<double> mc(min_cpu.begin() + 1, min_cpu.end()), mw(min_wall.begin() + 1, min_wall.end());
    ar.ticks = static_cast<int>(mc.size());
    ar.min_med_cpu = quantile(mc, 0.5), ar.min_p99_cpu = quantile(mc, 0.99), ar.min_max_cpu = quantile(mc, 1.0);
    ar.min_med_wall = quantile(mw, 0.5), ar.min_p99_wall = quantile(mw, 0.99);
    ar.over100_min_cpu = static_cast<int>(std::count_if(mc.begin(), mc.end(), [](double x) { return x > 100.0; }));
    // The slowest ticks by their minimum CPU time over the repetitions.
    std::vector<size_t> order(n - 1);
    std::iota(order.begin(), order.end(), size_t{1});
    std::sort(order.begin(), order.end(), [&](size_t i, size_t j) { return min_cpu[i] > min_cpu[j]; });
    char buf[512];
    slow_tables += "\n" + a + ": slowest ticks by the minimum CPU time over the repetitions\n\n| t [s] | min CPU [us] | "
                   "min wall [us] | what happened | estimation / previews / DCM / ZMP-CoM / IK [us] (repetition 1, "
                   "wall) |\n|---|---|---|---|---|\n";
    for (int i = 0; i < std::min<int>(slowest, static_cast<int>(order.size())); ++i) {
      const size_t k = order[static_cast<size_t>(i)];
      const auto& tt = info[k].times;
      std::snprintf(buf, sizeof(buf), "| %.2f | %.1f | %.1f | %s | %.1f / %.1f / %.1f / %.1f / %.1f |\n", rec.t[k],
                    min_cpu[k], min_wall[k], what(info[k]).c_str(), tt.estimation, tt.previews, tt.dcm, tt.zmp_com,
                    tt.wholebody);
      slow_tables += buf;
    }
    // The ticks by what happened in them: count and median of the per-tick minimum.
    struct Cat {
      const char* name;
      bool (*pick)(const TickInfo&);
    } cats[] = {{"standing", [](const TickInfo& t) { return !t.walking; }},
                {"walking, nothing else", [](const TickInfo& t) { return t.walking && !t.phase_change && !t.replan && !t.reanchor && !t.command; }},
                {"support switch", [](const TickInfo& t) { return t.phase_change; }},
                {"replan or command", [](const TickInfo& t) { return t.replan || t.command; }},
                {"re-anchoring", [](const TickInfo& t) { return t.reanchor; }}};
    slow_tables += "\n| ticks of " + a + " | count | min CPU median / p99 / max [us] |\n|---|---|---|\n";
    for (const auto& cat : cats) {
      std::vector<double> v;
      for (size_t k = 1; k < n; ++k)
        if (cat.pick(info[k])) v.push_back(min_cpu[k]);
      std::snprintf(buf, sizeof(buf), "| %s | %zu | %.1f / %.1f / %.1f |\n", cat.name, v.size(), quantile(v, 0.5),
                    quantile(v, 0.99), quantile(v, 1.0));
      slow_tables += buf;
    }
    results.push_back(ar);
  }
  auto range = [](const std::vector<double>& v) {
    char b[64];
    std::snprintf(b, sizeof(b), "%.1f-%.1f", *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()));
    return std::string(b);
  };
  double la[3] = {0, 0, 0};
  if (getloadavg(la, 3) < 0) la[0] = -1;
  std::printf("load average at the end: %.2f %.2f %.2f\n\n", la[0], la[1], la[2]);
  std::printf("| architecture | ticks | reps | replay identical | CPU median, range over reps [us] | CPU p99, range "
              "[us] | wall median, range [us] | wall p99, range [us] | per-tick min over reps: CPU median / p99 / max "
              "[us] | wall median / p99 [us] | ticks > 100 us (min CPU) | preempted ticks per rep, range | CPU p99 of the "
              "ticks not preempted, range [us] |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : results)
    std::printf("| %s | %d | %d | %s | %s | %s | %s | %s | %.1f / %.1f / %.0f | %.1f / %.1f | %d | %s | %s |\n",
                r.arch.c_str(), r.ticks, r.reps, r.identical ? "yes" : "NO", range(r.med_cpu).c_str(),
                range(r.p99_cpu).c_str(), range(r.med_wall).c_str(), range(r.p99_wall).c_str(), r.min_med_cpu,
                r.min_p99_cpu, r.min_max_cpu, r.min_med_wall, r.min_p99_wall, r.over100_min_cpu,
                range(r.switched_ticks).c_str(), range(r.p99_cpu_unswitched).c_str());
  std::printf("%s\n", slow_tables.c_str());
  std::printf("{\"bench\": \"replay\", \"loadavg\": [%.2f, %.2f, %.2f], \"results\": [", la[0], la[1], la[2]);
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    auto list = [](const std::vector<double>& v) {
      std::string s = "[";
      for (size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + std::to_string(v[k]);
      return s + "]";
    };
    std::printf("%s{\"arch\": \"%s\", \"ticks\": %d, \"identical\": %s, \"cpu_median_us\": %s, \"cpu_p99_us\": %s, "
                "\"wall_median_us\": %s, \"wall_p99_us\": %s, \"preempted_ticks\": %s, \"cpu_p99_not_preempted_us\": %s, "
                "\"min_cpu_median_us\": %.2f, \"min_cpu_p99_us\": %.2f, "
                "\"min_cpu_max_us\": %.1f, \"min_wall_median_us\": %.2f, \"min_wall_p99_us\": %.2f}",
                i ? ", " : "", r.arch.c_str(), r.ticks, r.identical ? "true" : "false", list(r.med_cpu).c_str(),
                list(r.p99_cpu).c_str(), list(r.med_wall).c_str(), list(r.p99_wall).c_str(),
                list(r.switched_ticks).c_str(), list(r.p99_cpu_unswitched).c_str(), r.min_med_cpu,
                r.min_p99_cpu, r.min_max_cpu, r.min_med_wall, r.min_p99_wall);
  }
  std::printf("]}\n");
  return 0;
}
