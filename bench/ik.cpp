// Time of one whole-body IK tick (model update, task Jacobians, QP update and solve, integration) for the
// default robot following a walking-like reference (10 steps, position mode), per backend in one run (ours: the
// structured active set of wholebody/box_eq_qp.hpp; ProxQP and qpOASES dense). Also the median of prepare() alone
// (model update, task Jacobians, QP filled in place: the part before the solve), timed on the same inputs just
// before each advance(), so that "solve + integration" = advance - prepare. Prints a markdown table, one JSON line.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"
#include "dcmwalk/wholebody/tests/walk_reference.hpp"

using namespace dcmwalk;

namespace {
struct Stats {
  double median_us = 0, p99_us = 0, mean_iter = 0, prepare_median_us = 0;
  int ticks = 0, not_ok = 0, fallbacks = 0, ticks_with_active_bounds = 0;
};

Stats run(const model::RobotModel& m, const std::string& backend, int repeats) {
  const auto st = wholebody::walkref::standingAtHome(m);
  const wholebody::walkref::WalkReference ref(st);
  std::vector<double> us, prep;
  Stats s;
  double iters = 0;
  for (int r = 0; r < repeats; ++r) {
    wholebody::WholeBodyParams p;
    p.backend = backend;
    wholebody::WholeBodyIk ik;
    ik.initialize(p, m);
    wholebody::WholeBodyIn in;
    in.W_H_B = st.W_H_B;
    in.s = st.s;
    in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
    for (double t = 0.0; t < ref.duration(); t += p.dt) {
      ref.fill(t, in);
      ik.setInput(in);
      const auto tp = std::chrono::steady_clock::now();
      ik.prepare();
      const auto t0 = std::chrono::steady_clock::now();
      prep.push_back(std::chrono::duration<double, std::micro>(t0 - tp).count());
      const auto status = ik.advance();
      const auto t1 = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      s.not_ok += status != wholebody::IkStatus::ok;
      iters += ik.output().qp_iterations;
      s.fallbacks += ik.output().qp_fallback;
      s.ticks_with_active_bounds += ik.output().active_bounds > 0;
      in.W_H_B = ik.output().W_H_B_des;
      in.s = ik.output().s_des;
      in.s_dot = ik.output().s_dot_cmd;
    }
  }
  std::sort(us.begin(), us.end());
  s.ticks = static_cast<int>(us.size());
  s.median_us = us[us.size() / 2];
  s.p99_us = us[std::min(us.size() - 1, static_cast<size_t>(0.99 * us.size()))];
  s.mean_iter = iters / s.ticks;
  std::sort(prep.begin(), prep.end());
  s.prepare_median_us = prep[prep.size() / 2];
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  bench::Args args("dcmwalk-bench-ik",
                   "Time of one whole-body QP-IK tick (model update, Jacobians, QP update and solve, integration) "
                   "of the default robot following a 10-step walking reference in position mode, per QP backend "
                   "(ours, proxqp, qpoases), with the median of the part before the solve (prepare); a markdown "
                   "table and one JSON line on stdout.");
  args.opt("repeats", "3", "times the reference walk is replayed per backend");
  args.opt("robot", "icub_v2_5", "robot name (python/dcmwalk/data/robots/) or robot YAML path");
  args.parse(argc, argv);
  const int repeats = args.integer("repeats", 1);
  const model::RobotModel m(model::RobotConfig::load(args.str("robot")));
  std::vector<std::string> backends = {"ours", "proxqp", "qpoases"};
  std::vector<Stats> res;
  for (const auto& b : backends) {
    std::fprintf(stderr, "ik: %s, %d x the reference walk\n", b.c_str(), repeats);
    try {
      res.push_back(run(m, b, repeats));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", b.c_str(), e.what());
      res.push_back(Stats{});
    }
  }
  std::printf("| backend | ticks | median [us] | p99 [us] | prepare median [us] | mean QP iterations | ticks not ok | "
              "ours: fallbacks to ProxQP | ours: ticks with active bounds |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < backends.size(); ++i)
    std::printf("| %s | %d | %.1f | %.1f | %.1f | %.1f | %d | %d | %d |\n", backends[i].c_str(), res[i].ticks,
                res[i].median_us, res[i].p99_us, res[i].prepare_median_us, res[i].mean_iter, res[i].not_ok,
                res[i].fallbacks, res[i].ticks_with_active_bounds);
  std::printf("{\"bench\": \"ik\", \"robot\": \"%s\", \"n\": %d", args.str("robot").c_str(), m.nJoints());
  for (size_t i = 0; i < backends.size(); ++i)
    std::printf(", \"%s\": {\"median_us\": %.2f, \"p99_us\": %.2f, \"prepare_median_us\": %.2f, \"ticks\": %d, "
                "\"not_ok\": %d, \"fallbacks\": %d}",
                backends[i].c_str(), res[i].median_us, res[i].p99_us, res[i].prepare_median_us, res[i].ticks,
                res[i].not_ok, res[i].fallbacks);
  std::printf(", \"ratio_proxqp_over_ours\": %.3f, \"ratio_qpoases_over_proxqp\": %.3f}\n",
              res[0].median_us > 0 ? res[1].median_us / res[0].median_us : 0.0,
              res[1].median_us > 0 ? res[2].median_us / res[1].median_us : 0.0);
  return 0;
}
