// Time of one whole-body IK tick (model update, task Jacobians, QP update and solve, integration) for the
// default robot following a walking-like reference (10 steps, position mode), per backend in one run (ours: the
// structured active set of wholebody/box_eq_qp.hpp; ProxQP and qpOASES dense). Also the median of prepare() alone
// (model update, task Jacobians, QP filled in place: the part before the solve), timed on the same inputs just
// before each advance(), so that "solve + integration" = advance - prepare. Prints a markdown table, one JSON line.
// --export FILE writes the QPs of ours' first run with ours' answers and solve times (exportQps below), from which
// `dcmwalk bench export` makes qpsolvers files and `dcmwalk bench qp` compares the generic solvers.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_args.hpp"
#include "dcmwalk/wholebody/box_eq_qp.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"
#include "dcmwalk/wholebody/tests/walk_reference.hpp"

using namespace dcmwalk;

namespace {
struct Stats {
  double median_us = 0, p99_us = 0, mean_iter = 0, prepare_median_us = 0;
  int ticks = 0, not_ok = 0, fallbacks = 0, ticks_with_active_bounds = 0;
};

/// One QP (19) of the reference walk as WholeBodyIk built it, with ours' answer (the IK's nu).
struct RecordedQp {
  Eigen::MatrixXd H, A;
  Eigen::VectorXd g, b, lo, hi, x;
  bool fallback = false;
};

/// Export file (--export, for `dcmwalk bench export`, python/dcmwalk/bench_qp.py): float64 little-endian, a header
/// (n, m, nb, count) then per QP: H (n x n, row-major), g (n), A (m x n, row-major), b (m), lo (nb), hi (nb) (bounds
/// on the last nb variables), ours' x (n), ours' solve time [us] (BoxEqQp::solve on the recorded sequence,
/// warm-started from the previous QP's active set as in the IK), its active bounds, 1 if ours fell back to ProxQP.
void exportQps(const std::vector<RecordedQp>& qps, const std::string& path) {
  const int n = static_cast<int>(qps[0].H.rows()), m = static_cast<int>(qps[0].A.rows()),
            nb = static_cast<int>(qps[0].lo.size());
  wholebody::BoxEqQp box;
  box.setup(n, m, nb);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("--export: cannot write " + path);
  auto put = [&](const double* p, size_t k) { std::fwrite(p, sizeof(double), k, f); };
  const double head[4] = {double(n), double(m), double(nb), double(qps.size())};
  put(head, 4);
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (const auto& q : qps) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = box.solve(q.H, q.g, q.A, q.b, q.lo, q.hi);
    const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) box.resetActiveSet();
    const RowMat H = q.H, A = q.A;
    put(H.data(), H.size()), put(q.g.data(), n), put(A.data(), A.size()), put(q.b.data(), m);
    put(q.lo.data(), nb), put(q.hi.data(), nb), put(q.x.data(), n);
    const double tail[3] = {us, double(ok ? box.activeBounds() : -1), double(q.fallback)};
    put(tail, 3);
  }
  std::fclose(f);
}

Stats run(const model::RobotModel& m, const std::string& backend, int repeats,
          std::vector<RecordedQp>* record = nullptr) {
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
      if (record && r == 0 && status == wholebody::IkStatus::ok) {
        const qp::QpProblem& q = ik.qpProblem();
        record->push_back({q.H, q.A, q.g, q.b, q.l, q.u, ik.output().nu, ik.output().qp_fallback});
      }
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
/// Where the time of one IK tick (backend ours) goes, per stage, each timed on the tick's own data (medians over
/// the ticks of the reference walk): the kinematics pass (model::update at the evaluation state), the same from
/// a pass at the identity base moved to the base (model::updateFromIdentityBase, what the velocity-mode IK does
/// with the estimator's pass), the task poses and Jacobians (three frames and the CoM), the QP set-up (prepare()
/// minus the pass and the Jacobians), the solve (BoxEqQp on the tick's QP, warm-started along the walk as in
/// the IK), and the rest of advance() (fallback checks, integration). Velocity mode: the robot is the kinematic
/// model integrated with the IK's nu; the identity-base pass is made (untimed) as the estimator makes it.
struct Breakdown {
  double tick = 0, tick_p99 = 0, prepare = 0, pass = 0, moved = 0, jac = 0, solve = 0;
  int ticks = 0, shared = 0;
};
Breakdown breakdown(const model::RobotModel& m, const std::string& mode, bool share, int repeats) {
  const auto st = wholebody::walkref::standingAtHome(m);
  const wholebody::walkref::WalkReference ref(st);
  using C = std::chrono::steady_clock;
  const auto us = [](C::time_point a, C::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); };
  std::vector<double> tick, prep, pass, moved, jac, solve;
  model::RobotData d_id(m), d2(m), d3(m);
  Eigen::MatrixXd J(6, m.nv()), Jc(3, m.nv());
  Breakdown b;
  for (int r = 0; r < repeats; ++r) {
    wholebody::WholeBodyParams p;
    p.mode = mode;
    p.share_kinematics = share;
    wholebody::WholeBodyIk ik;
    ik.initialize(p, m);
    wholebody::BoxEqQp box;
    box.setup(m.nv(), 15, m.nJoints());
    wholebody::WholeBodyIn in;
    in.W_H_B = st.W_H_B;
    in.s = st.s;
    in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
    for (double t = 0.0; t < ref.duration(); t += p.dt) {
      ref.fill(t, in);
      model::update(m, d_id, model::Pose::identity(), in.s);
      in.B_kinematics = &d_id;
      ik.setInput(in);
      const auto t0 = C::now();
      ik.prepare();
      const auto t1 = C::now();
      model::update(m, d2, ik.evalBasePose(), ik.evalJoints());
      const auto t2 = C::now();
      model::updateFromIdentityBase(m, d3, d_id, ik.evalBasePose(), ik.evalJoints());
      const auto t3 = C::now();
      for (int f : {m.leftSoleFrame(), m.rightSoleFrame(), ik.params().torso_frame.empty() ? m.torsoFrame()
                                                                                           : m.frameIndex(ik.params().torso_frame)}) {
        volatile double sink = model::framePose(m, d2, f).p.x();
        (void)sink;
        model::frameJacobian(m, d2, f, J);
      }
      model::comJacobian(m, d2, Jc);
      const auto t4 = C::now();
      const qp::QpProblem& q = ik.qpProblem();
      if (!box.solve(q.H, q.g, q.A, q.b, q.l, q.u)) box.resetActiveSet();
      const auto t5 = C::now();
      ik.advance();
      const auto t6 = C::now();
      prep.push_back(us(t0, t1)), pass.push_back(us(t1, t2)), moved.push_back(us(t2, t3)), jac.push_back(us(t3, t4));
      solve.push_back(us(t4, t5)), tick.push_back(us(t5, t6));
      b.shared += ik.output().kinematics_shared;
      if (mode == "position") {
        in.W_H_B = ik.output().W_H_B_des;
        in.s = ik.output().s_des;
      } else {
        model::integrate(in.W_H_B, in.s, ik.output().nu, p.dt);
      }
      in.s_dot = ik.output().s_dot_cmd;
      in.W_v_B = ik.output().nu.head<6>();
    }
  }
  auto med = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  b.ticks = static_cast<int>(tick.size());
  b.tick = med(tick), b.prepare = med(prep), b.pass = med(pass), b.moved = med(moved), b.jac = med(jac);
  b.solve = med(solve);
  std::sort(tick.begin(), tick.end());
  b.tick_p99 = tick[std::min(tick.size() - 1, static_cast<size_t>(0.99 * tick.size()))];
  return b;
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
  args.opt("export", "", "write the QPs of the first ours run with ours' answers and solve times to this binary "
                         "file (layout: exportQps in bench/ik.cpp), for `dcmwalk bench export`");
  args.opt("joint-velocity-limit-deg", "0",
           "> 0: the robot's joint velocity limit [deg/s] (robot.joint_velocity_limit_deg) for this run, low enough "
           "for the bounds (18) to become active on the reference walk (constrained IK instances)");
  args.parse(argc, argv);
  const int repeats = args.integer("repeats", 1);
  const std::string export_file = args.str("export");
  std::vector<RecordedQp> recorded;
  model::RobotConfig robot_cfg = model::RobotConfig::load(args.str("robot"));
  if (const double v = args.number("joint-velocity-limit-deg", 0.0); v > 0) robot_cfg.joint_velocity_limit_deg = v;
  const model::RobotModel m(robot_cfg);
  std::vector<std::string> backends = {"ours", "proxqp", "qpoases"};
  std::vector<Stats> res;
  for (const auto& b : backends) {
    std::fprintf(stderr, "ik: %s, %d x the reference walk\n", b.c_str(), repeats);
    try {
      res.push_back(run(m, b, repeats, b == "ours" && !export_file.empty() ? &recorded : nullptr));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", b.c_str(), e.what());
      res.push_back(Stats{});
    }
  }
  if (!export_file.empty() && !recorded.empty()) exportQps(recorded, export_file);
  struct Case {
    const char* mode;
    bool share;
    Breakdown b;
  } cases[] = {{"position", false, {}}, {"velocity", false, {}}, {"velocity", true, {}}};
  for (auto& c : cases) {
    std::fprintf(stderr, "ik: breakdown, %s mode, share_kinematics %d\n", c.mode, c.share);
    c.b = breakdown(m, c.mode, c.share, repeats);
  }
  std::printf("| backend | ticks | median [us] | p99 [us] | prepare median [us] | mean QP iterations | ticks not ok | "
              "ours: fallbacks to ProxQP | ours: ticks with active bounds |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < backends.size(); ++i)
    std::printf("| %s | %d | %.1f | %.1f | %.1f | %.1f | %d | %d | %d |\n", backends[i].c_str(), res[i].ticks,
                res[i].median_us, res[i].p99_us, res[i].prepare_median_us, res[i].mean_iter, res[i].not_ok,
                res[i].fallbacks, res[i].ticks_with_active_bounds);
  std::printf("\nWhere the tick of backend ours goes (medians per tick [us]; QP set-up = prepare - pass - Jacobians, "
              "rest = tick - prepare - solve)\n\n| mode | kinematics | ticks | tick median / p99 | prepare | pass "
              "(model::update) | moved identity pass | task poses + Jacobians | QP set-up | solve (ours) | rest |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : cases) {
    const Breakdown& b = c.b;
    const double own = c.share && b.shared > 0 ? b.moved : b.pass;
    std::printf("| %s | %s | %d | %.1f / %.1f | %.1f | %.2f | %.2f | %.2f | %.1f | %.1f | %.1f |\n", c.mode,
                c.share ? "shared (estimator's pass moved)" : "own pass", b.ticks, b.tick, b.tick_p99, b.prepare,
                b.pass, b.moved, b.jac, b.prepare - own - b.jac, b.solve, b.tick - b.prepare - b.solve);
  }
  std::printf("{\"bench\": \"ik\", \"robot\": \"%s\", \"n\": %d", args.str("robot").c_str(), m.nJoints());
  for (const auto& c : cases)
    std::printf(", \"breakdown_%s%s\": {\"tick_median_us\": %.2f, \"prepare_us\": %.2f, \"pass_us\": %.2f, "
                "\"moved_pass_us\": %.2f, \"jacobians_us\": %.2f, \"solve_us\": %.2f, \"shared_ticks\": %d}",
                c.mode, c.share ? "_shared" : "", c.b.tick, c.b.prepare, c.b.pass, c.b.moved, c.b.jac, c.b.solve,
                c.b.shared);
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
