// Planner benchmark: plans a 20-step straight walk many times; prints median and p99 (markdown + one JSON line).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include "bench_args.hpp"
#include "dcmwalk/planner/walking_plan.hpp"

using namespace dcmwalk::planner;

int main(int argc, char** argv) {
  dcmwalk::bench::Args args("dcmwalk-bench-planner",
                            "Time to plan a 20-step straight walk (0.15 m/s) and to sample 200 DCM/support previews "
                            "(one MPC tick); median and p99, a markdown table and one JSON line on stdout.");
  args.opt("reps", "200", "timed repetitions of each measurement");
  args.parse(argc, argv);
  PlannerParams p;
  FootGeometry g;
  FootPose l, r;
  l.W_p << 0, 0.08, 0;
  r.W_p << 0, -0.08, 0;
  const WalkCommand c = WalkCommand::velocity(0.15, 0.0, 12.0);
  const int reps = args.integer("reps", 1);
  std::vector<double> ms;
  size_t nsteps = 0;
  for (int i = 0; i < reps + 5; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const WalkingPlan w = planWalk(p, g, l, r, c);
    const auto t1 = std::chrono::steady_clock::now();
    nsteps = w.footsteps().size();
    if (i >= 5) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  // Preview cost: 200 dcmAt + supportAt samples (one MPC tick).
  const WalkingPlan w = planWalk(p, g, l, r, c);
  std::vector<double> us;
  Eigen::Vector2d xi, xid;
  SupportPolygon poly;
  double sink = 0;
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 200; ++k) {
      w.dcmAt(0.01 * k + 0.001 * i, xi, xid);
      w.supportAt(0.01 * k + 0.001 * i, poly);
      sink += xi.x() + poly.n;
    }
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  auto pct = [](std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
  };
  std::printf("| quantity | median | p99 |\n|---|---|---|\n");
  std::printf("| plan %zu-step walk [ms] | %.3f | %.3f |\n", nsteps, pct(ms, 0.5), pct(ms, 0.99));
  std::printf("| 200 x (dcmAt + supportAt) [us] | %.2f | %.2f |\n", pct(us, 0.5), pct(us, 0.99));
  std::printf("{\"bench\":\"planner\",\"steps\":%zu,\"reps\":%d,\"plan_median_ms\":%.4f,\"plan_p99_ms\":%.4f,"
              "\"preview200_median_us\":%.3f,\"preview200_p99_us\":%.3f,\"goal_ms\":2.0,\"sink\":%g}\n",
              nsteps, reps, pct(ms, 0.5), pct(ms, 0.99), pct(us, 0.5), pct(us, 0.99), sink > 0 ? 1.0 : 0.0);
  return 0;
}
