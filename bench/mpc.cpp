// Benchmark of the DCM MPC (paper eqs. 9-12), N = 200, T = 0.01 s, over a 10 s walk from the planner
// (1000 ticks, polygon switching between single and double support; src/dcmwalk/simplified/tests/mpc_instances.hpp):
// the measured DCM gets, on 20 of every 100 ticks, a push-like offset (--push metres) that makes the polygon
// constraint active, so that the constrained path is timed too. Every backend solves the same instance sequence
// (r_prev = ours' r_0 of the previous tick) and is timed per tick (setInput excluded, advance = update + solve);
// ticks are split into unconstrained and constrained ones by ours' answer (status clamped: a constraint active
// at the solution), and each backend's time is reported on both sets, with its largest difference of r_0 (and,
// with the whole-horizon constraint, of the whole plan) from ours. Slow generic backends run on a consecutive
// window of ticks (--dense-ticks from tick 300, which holds pushes).
// --constrain-horizon 1: the polygon on every step of the horizon (per-step polygons of the plan), issue 13; the row
// ours is then the exact active-set solver (iteration_budget 0) and the row ours_budget the same solver with the
// controller's iteration budget (--budget), on ours' instance sequence, with its differences from ours.
// Export format (--export, text, whitespace separated): a header line "N T omega q_x q_y r_x r_y qN_x qN_y S"
// (S = 1 constrained step, or N with --constrain-horizon 1); then one line per tick: xi(2) r_prev(2), S x (n,
// n x (a_x a_y b)), (N+1) x xi_ref(2), ours' r_0 (2) or, with S = N, ours' whole plan r_0..r_{N-1} (2N), then
// ours' active flag (0/1) and the push flag (0/1). r_prev is ours' r_0 of the previous tick.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"
#include "dcmwalk/simplified/tests/mpc_instances.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;

namespace {
struct Stat {
  int n = 0;
  double med = 0, p99 = 0, max = 0;
};
Stat stat(std::vector<double> v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.med = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, static_cast<size_t>(0.99 * v.size()))];
  s.max = v.back();
  return s;
}
/// The thread's CPU time [us] (CLOCK_THREAD_CPUTIME_ID: without the time it waited for a core).
double threadCpuUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}
struct Row {
  std::string name;
  double cpu_max = 0;
  int fallbacks = 0, active = 0, truncated = 0;
  Stat all, free, con;
  double max_dr0 = 0, max_dplan = 0;
};
const char* kBackends[] = {"ours", "ours_budget", "proxqp_sparse", "proxqp_dense", "qpoases"};
}  // namespace

int main(int argc, char** argv) {
  bench::Args args("dcmwalk-bench-mpc",
                   "Solve time per tick of the DCM MPC (paper eqs. 9-12, N = 200, T = 10 ms) over 1000 ticks of a "
                   "planned 10 s walk with push-like DCM offsets on 20 % of the ticks, per backend, on unconstrained "
                   "and constrained ticks apart: ours and ProxQP sparse on all ticks, ProxQP dense and qpOASES "
                   "(slow) on --dense-ticks consecutive ticks from tick 300. Markdown table and one JSON line on "
                   "stdout, progress on stderr.");
  args.opt("dense-ticks", "100", "ticks timed for the slow backends proxqp_dense and qpoases");
  args.opt("export", "", "write the instances (text) to this file, for python -m dcmwalk.bench_osqp");
  args.opt("backends", "ours,proxqp_sparse,proxqp_dense,qpoases",
           "comma-separated backends to time (ours always runs: it is the baseline)");
  args.opt("push", "0.05", "push-like DCM offset on 20 of every 100 ticks [m] (0: none, the unconstrained walk)");
  args.opt("constrain-horizon", "0", "1: the polygon on every step of the horizon (dcm_controller.mpc.constrain_horizon)");
  args.opt("ticks", "1000", "ticks of the walk (10 ms each)");
  args.opt("budget", std::to_string(DcmMpcParams().iteration_budget),
           "with --constrain-horizon 1: the iteration budget of the row ours_budget (dcm_controller.mpc."
           "iteration_budget; the row ours is the exact solver, budget 0)");
  args.opt("eps", "1e-9", "tolerance of the generic backends (dcm_controller.mpc.eps, on the scaled problem; the "
                          "controller's default 1e-9: with 1e-6 ProxQP sparse is 2.6 mm off ours)");
  args.parse(argc, argv);
  const int dense_ticks = args.integer("dense-ticks", 1);
  const std::string export_file = args.str("export");
  const std::string only = "," + args.str("backends") + ",";
  for (size_t a = 0, b; a < only.size(); a = b + 1) {
    b = only.find(',', a);
    const std::string name = only.substr(a, b - a);
    if (!name.empty() && std::none_of(std::begin(kBackends), std::end(kBackends), [&](const char* k) { return name == k; }))
      args.fail("argument --backends: expected names among ours,ours_budget,proxqp_sparse,proxqp_dense,qpoases, got '" +
                name + "'");
  }
  const double eps = args.number("eps", 1e-15);
  const int horizon_mode = args.integer("constrain-horizon", 0);
  if (horizon_mode > 1) args.fail("argument --constrain-horizon: expected 0 or 1, got " + args.str("constrain-horizon"));
  testing::MpcScenario sc;
  sc.push_m = args.number("push", 0.0);
  sc.ticks = args.integer("ticks", 10);
  DcmMpcParams base;
  base.constrain_horizon = horizon_mode == 1;
  base.iteration_budget = 0;  // ours: the exact solver, the baseline of every comparison
  const int budget = args.integer("budget", 0);
  const int N = base.horizon, ticks = sc.ticks;
  std::fprintf(stderr, "mpc: building %d instances (N = %d%s)\n", ticks, N,
               base.constrain_horizon ? ", polygon on every step" : "");
  std::vector<DcmMpcIn> inst = testing::makeWalkInstances(base, sc);
  const double om = inst[0].omega;
  std::vector<Row> rows;
  const int w0 = std::min(300, ticks - 1);  // window start for the slow backends
  std::vector<Eigen::Vector2d> ours_r_prev(ticks), ours_r0(ticks);
  std::vector<Eigen::Matrix<double, 2, Eigen::Dynamic>> ours_plan(ticks);
  std::vector<char> ours_active(ticks, 0);
  std::vector<double> ours_iters;
  for (const std::string be : kBackends) {
    if (be != "ours" && only.find("," + be + ",") == std::string::npos) continue;
    if (be == "ours_budget" && (!base.constrain_horizon || budget == 0)) continue;
    DcmMpcParams p = base;
    p.backend = be == "ours_budget" ? "ours" : be;
    if (be == "ours_budget") p.iteration_budget = budget;
    p.eps = eps;
    DcmMpc m;
    m.initialize(p);
    const bool slow = be == "proxqp_dense" || be == "qpoases";
    const int k0 = slow ? w0 : 0, k1 = slow ? std::min(ticks, w0 + dense_ticks) : ticks;
    std::vector<double> all, free, con;
    Row row;
    row.name = be;
    Eigen::Vector2d r_prev = inst[k0].W_xi_ref.col(0);
    const int every = std::max(1, (k1 - k0) / 10);
    for (int k = k0; k < k1; ++k) {
      if ((k - k0) % every == 0) bench::progress(("mpc " + be).c_str(), k - k0, k1 - k0);
      DcmMpcIn& in = inst[k];
      in.W_r_prev = be == "ours" ? r_prev : ours_r_prev[k];  // the same instance sequence for every backend
      m.setInput(in);
      const double ca = threadCpuUs();
      const auto a = std::chrono::steady_clock::now();
      const DcmStatus st = m.advance();
      const auto b = std::chrono::steady_clock::now();
      row.cpu_max = std::max(row.cpu_max, threadCpuUs() - ca);
      const double us = std::chrono::duration<double, std::micro>(b - a).count();
      row.fallbacks += st == DcmStatus::fallback;
      row.active += st == DcmStatus::clamped;
      row.truncated += m.output().truncated;
      r_prev = m.output().W_r_zmp;
      if (be == "ours") {
        ours_r_prev[k] = in.W_r_prev, ours_r0[k] = r_prev, ours_active[k] = st == DcmStatus::clamped;
        ours_plan[k] = m.output().W_r_plan;
        ours_iters.push_back(m.output().iterations);
      } else {
        row.max_dr0 = std::max(row.max_dr0, (r_prev - ours_r0[k]).cwiseAbs().maxCoeff());
        row.max_dplan = std::max(row.max_dplan, (m.output().W_r_plan - ours_plan[k]).cwiseAbs().maxCoeff());
      }
      all.push_back(us);
      (ours_active[k] ? con : free).push_back(us);
    }
    bench::progress(("mpc " + be).c_str(), k1 - k0, k1 - k0);
    row.all = stat(all), row.free = stat(free), row.con = stat(con);
    rows.push_back(row);
  }
  if (!export_file.empty()) {  // the QP instances (ours' r_prev sequence), one per line
    std::ofstream f(export_file);
    f.precision(17);
    const int S = base.constrain_horizon ? N : 1;
    f << N << " " << base.T << " " << om << " " << base.q.transpose() << " " << base.r.transpose() << " "
      << base.q_final.transpose() << " " << S << "\n";
    for (int k = 0; k < ticks; ++k) {
      const DcmMpcIn& in = inst[k];
      f << in.W_xi.transpose() << " " << ours_r_prev[k].transpose();
      for (int s = 0; s < S; ++s) {
        const HalfPlanes& P = in.support[s];
        f << " " << P.n;
        for (int i = 0; i < P.n; ++i) f << " " << P.A.row(i) << " " << P.b[i];
      }
      for (int j = 0; j <= N; ++j) f << " " << in.W_xi_ref.col(j).transpose();
      for (int j = 0; j < (base.constrain_horizon ? N : 1); ++j) f << " " << ours_plan[k].col(j).transpose();
      f << " " << int(ours_active[k]) << " " << int(sc.pushed(k)) << "\n";
    }
  }
  int pushed = 0, n_con = 0;
  for (int k = 0; k < ticks; ++k) pushed += sc.pushed(k), n_con += ours_active[k];
  std::printf("DCM MPC, N = %d, %s; %d ticks, %d with a push-like DCM offset of %.3f m; constraint active at ours' "
              "solution on %d ticks (%.1f %%)\n\n",
              N, base.constrain_horizon ? "polygon on every step" : "polygon on r_0", ticks, pushed, sc.push_m, n_con,
              100.0 * n_con / ticks);
  std::printf("| backend | ticks | median [us] | p99 [us] | max [us] (thread CPU max) | median / ours | unconstrained ticks: n, median, p99 [us] | "
              "constrained ticks: n, median, p99 [us] | active (own) | fallbacks | max abs r_0 - ours [m] | max abs "
              "plan - ours [m] | truncated (budget) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    std::printf("| %s | %d | %.1f | %.1f | %.0f (%.0f) | %.1f | %d, %.1f, %.1f | %d, %.1f, %.1f | %d | %d | %.1e | %.1e | %d |\n",
                r.name.c_str(), r.all.n, r.all.med, r.all.p99, r.all.max, r.cpu_max, r.all.med / rows[0].all.med, r.free.n, r.free.med,
                r.free.p99, r.con.n, r.con.med, r.con.p99, r.active, r.fallbacks, r.max_dr0, r.max_dplan, r.truncated);
  if (base.constrain_horizon && budget > 0)
    std::printf("\nours_budget: ours with iteration_budget = %d (at the budget a tick returns its feasible iterate and "
                "the next continues from it), on ours' instance sequence, compared with ours (exact)\n", budget);
  const Stat it = stat(ours_iters);
  const double it_max = *std::max_element(ours_iters.begin(), ours_iters.end());
  std::printf("\nours: iterations per tick median %.0f, p99 %.0f, max %.0f%s\n", it.med, it.p99, it_max,
              base.constrain_horizon ? " (active-set iterations, each one O(N) Riccati pass)" : "");
  std::printf("{\"bench\": \"mpc\", \"N\": %d, \"constrain_horizon\": %s, \"push_m\": %g, \"ticks_constrained\": %d, "
              "\"ours_iterations\": {\"median\": %.0f, \"p99\": %.0f, \"max\": %.0f}, \"budget\": %d",
              N, base.constrain_horizon ? "true" : "false", sc.push_m, n_con, it.med, it.p99, it_max, budget);
  for (const auto& r : rows)
    std::printf(", \"%s\": {\"ticks\": %d, \"median_us\": %.2f, \"p99_us\": %.2f, \"max_us\": %.1f, \"cpu_max_us\": %.1f, \"truncated\": %d, \"unconstrained\": {\"ticks\": %d, "
                "\"median_us\": %.2f, \"p99_us\": %.2f}, \"constrained\": {\"ticks\": %d, \"median_us\": %.2f, "
                "\"p99_us\": %.2f}, \"fallbacks\": %d, \"max_r0_diff_m\": %.3e, \"max_plan_diff_m\": %.3e}",
                r.name.c_str(), r.all.n, r.all.med, r.all.p99, r.all.max, r.cpu_max, r.truncated, r.free.n, r.free.med, r.free.p99,
                r.con.n, r.con.med,
                r.con.p99, r.fallbacks, r.max_dr0, r.max_dplan);
  std::printf("}\n");
  return 0;
}
