// Benchmark of the DCM MPC (paper eqs. 8-10), N = 200, T = 0.01 s, over a 10 s walk from the planner
// (1000 ticks, polygon switching between single and double support): median and 99th percentile solve
// time per backend, measured in one run. Slow generic backends run on a consecutive window of ticks.
// Usage: dcmwalk-bench-mpc [--dense-ticks K] [--export FILE] [--backends LIST]   (--help for all options)
//   --export: the instances, for the OSQP script; --backends: comma-separated subset of
//   ours,proxqp_sparse,proxqp_dense,qpoases (default all; ours always runs first: it is the baseline).
// Export format (text, whitespace separated): a header line "N T omega q_x q_y r_x r_y qN_x qN_y"; then one line
// per tick: xi(2) r_prev(2) n, n x (a_x a_y b), (N+1) x xi_ref(2), r0_ours(2). r_prev is ours' r_0 of the
// previous tick (the sequence ours solved), r0_ours ours' solution of that instance.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "dcmwalk/planner/walking_plan.hpp"
#include "dcmwalk/simplified/dcm_mpc.hpp"

using namespace dcmwalk;
using namespace dcmwalk::simplified;

int main(int argc, char** argv) {
  bench::Args args("dcmwalk-bench-mpc",
                   "Solve time per tick of the DCM MPC (paper eqs. 8-10, N = 200, T = 10 ms) over 1000 ticks of a "
                   "planned 10 s walk, per backend: ours and ProxQP sparse on all ticks, ProxQP dense and qpOASES "
                   "(slow) on --dense-ticks consecutive ticks from tick 300. Markdown table and one JSON line on "
                   "stdout, progress on stderr.");
  args.opt("dense-ticks", "100", "ticks timed for the slow backends proxqp_dense and qpoases");
  args.opt("export", "", "write the instances (text) to this file, for python -m dcmwalk.bench_osqp");
  args.opt("backends", "ours,proxqp_sparse,proxqp_dense,qpoases",
           "comma-separated backends to time (ours always runs: it is the baseline)");
  args.parse(argc, argv);
  const int dense_ticks = args.integer("dense-ticks", 1);
  const std::string export_file = args.str("export");
  const std::string only = "," + args.str("backends") + ",";
  for (size_t a = 0, b; a < only.size(); a = b + 1) {
    b = only.find(',', a);
    const std::string name = only.substr(a, b - a);
    if (!name.empty() && name != "ours" && name != "proxqp_sparse" && name != "proxqp_dense" && name != "qpoases")
      args.fail("argument --backends: expected names among ours,proxqp_sparse,proxqp_dense,qpoases, got '" + name + "'");
  }
  planner::FootPose l, r;
  l.W_p = {0, 0.08, 0};
  r.W_p = {0, -0.08, 0};
  const auto plan = planner::planWalk(planner::PlannerParams(), planner::FootGeometry(), l, r,
                                      planner::WalkCommand::velocity(0.2, 0.0, 9.0));
  const double om = plan.omega();
  DcmMpcParams base;
  const int N = base.horizon, ticks = 1000;
  // Instances: reference and polygon at t = k T; measured DCM = reference + a small deterministic offset.
  std::vector<DcmMpcIn> inst;
  {
    DcmMpc tmp;
    tmp.initialize(base);
    for (int k = 0; k < ticks; ++k) {
      DcmMpcIn in = tmp.makeInput();
      const double t = k * base.T;
      in.omega = om;
      for (int j = 0; j <= N; ++j) {
        Eigen::Vector2d x, xd;
        plan.dcmAt(t + j * base.T, x, xd);
        in.W_xi_ref.col(j) = x;
      }
      in.W_xi = in.W_xi_ref.col(0) + Eigen::Vector2d(0.004 * std::sin(3 * t), 0.006 * std::cos(2 * t));
      planner::SupportPolygon sp;
      plan.supportAt(t, sp);
      sp.halfplanes(in.support[0].A, in.support[0].b);
      in.support[0].n = sp.n;
      inst.push_back(in);
    }
  }
  struct Row {
    std::string name;
    int n = 0, fallbacks = 0, active = 0;
    double med = 0, p99 = 0;
  };
  std::vector<Row> rows;
  const int w0 = 300;  // window start for the slow backends
  std::vector<Eigen::Vector2d> ours_r_prev(ticks), ours_r0(ticks);  // for the export (not timed)
  for (const std::string be : {"ours", "proxqp_sparse", "proxqp_dense", "qpoases"}) {
    if (be != "ours" && !only.empty() && only.find("," + be + ",") == std::string::npos) continue;
    DcmMpcParams p = base;
    p.backend = be;
    p.eps = 1e-6;
    DcmMpc m;
    m.initialize(p);
    const bool slow = be == "proxqp_dense" || be == "qpoases";
    const int k0 = slow ? w0 : 0, k1 = slow ? std::min(ticks, w0 + dense_ticks) : ticks;
    std::vector<double> us;
    Row row;
    row.name = be;
    Eigen::Vector2d r_prev = inst[k0].W_xi_ref.col(0);
    const int every = std::max(1, (k1 - k0) / 10);
    for (int k = k0; k < k1; ++k) {
      if ((k - k0) % every == 0) bench::progress(("mpc " + be).c_str(), k - k0, k1 - k0);
      DcmMpcIn& in = inst[k];
      in.W_r_prev = r_prev;
      m.setInput(in);
      const auto a = std::chrono::steady_clock::now();
      const DcmStatus st = m.advance();
      const auto b = std::chrono::steady_clock::now();
      us.push_back(std::chrono::duration<double, std::micro>(b - a).count());
      row.fallbacks += st == DcmStatus::fallback;
      row.active += st == DcmStatus::clamped;
      r_prev = m.output().W_r_zmp;
      if (be == "ours") ours_r_prev[k] = in.W_r_prev, ours_r0[k] = r_prev;
    }
    bench::progress(("mpc " + be).c_str(), k1 - k0, k1 - k0);
    std::sort(us.begin(), us.end());
    row.n = static_cast<int>(us.size());
    row.med = us[us.size() / 2];
    row.p99 = us[std::min(us.size() - 1, static_cast<size_t>(0.99 * us.size()))];
    rows.push_back(row);
  }
  if (!export_file.empty()) {  // the first-step QP instances (ours' r_prev sequence), one per line
    std::ofstream f(export_file);
    f.precision(17);
    f << N << " " << base.T << " " << om << " " << base.q.transpose() << " " << base.r.transpose() << " "
      << base.q_final.transpose() << "\n";
    for (int k = 0; k < ticks; ++k) {
      const DcmMpcIn& in = inst[k];
      f << in.W_xi.transpose() << " " << ours_r_prev[k].transpose() << " " << in.support[0].n;
      for (int i = 0; i < in.support[0].n; ++i) f << " " << in.support[0].A.row(i) << " " << in.support[0].b[i];
      for (int j = 0; j <= N; ++j) f << " " << in.W_xi_ref.col(j).transpose();
      f << " " << ours_r0[k].transpose() << "\n";
    }
  }
  std::printf("| backend | ticks | median [us] | p99 [us] | median / ours | constraint active | fallbacks |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& r : rows)
    std::printf("| %s | %d | %.1f | %.1f | %.1f | %d | %d |\n", r.name.c_str(), r.n, r.med, r.p99, r.med / rows[0].med,
                r.active, r.fallbacks);
  std::printf("{\"bench\": \"mpc\", \"N\": %d", N);
  for (const auto& r : rows)
    std::printf(", \"%s\": {\"ticks\": %d, \"median_us\": %.2f, \"p99_us\": %.2f}", r.name.c_str(), r.n, r.med, r.p99);
  std::printf("}\n");
  return 0;
}
