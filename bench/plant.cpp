// Real-time factor of the MuJoCo plant alone: 1 kHz physics, 100 Hz control, sensors on, standing in the home
// posture (position servo). Prints a markdown table and one JSON line.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "bench_args.hpp"
#include "bench_clock.hpp"
#include "dcmwalk/sim/plant.hpp"

int main(int argc, char** argv) {
  using namespace dcmwalk;
  bench::Args args("dcmwalk-bench-plant",
                   "Real-time factor of the MuJoCo plant alone (1 kHz physics, 100 Hz control, sensors on, standing "
                   "in the home posture), realism ideal and nominal; a markdown table and one JSON line on stdout.");
  args.opt("sim-time", "20", "simulated time per realism profile [s]");
  args.opt("robot", "icub_v2_5", "robot name (python/dcmwalk/data/robots/) or robot YAML path");
  args.opt("body-contact-check", "distance", "sim.body_contact_check: distance | contacts (the former test)");
  args.opt("sensors-every-step", "0", "sim.sensors_every_step: 1 = MuJoCo's sensors at every physics step (former)");
  args.parse(argc, argv);
  const std::string body_check = args.str("body-contact-check");
  if (body_check != "distance" && body_check != "contacts")
    args.fail("argument --body-contact-check: expected distance or contacts, got '" + body_check + "'");
  const bool sensors_every_step = args.integer("sensors-every-step", 0) > 0;
  const double sim_time = args.number("sim-time", 0.01);
  const auto cfg = model::RobotConfig::load(args.str("robot"));
  struct Case {
    const char* profile;
    double rtf = 0, us_per_physics_step = 0, rtf_cpu = 0;
    bool fell = false;
  } cases[] = {{"ideal"}, {"nominal"}};
  for (auto& c : cases) {
    std::fprintf(stderr, "plant: %s, %.1f s simulated\n", c.profile, sim_time);
    sim::SimParams sp;
    sp.profile = c.profile;
    sp.body_contact_check = body_check;
    sp.sensors_every_step = sensors_every_step;
    sim::Plant plant(cfg, sp, 1);
    sim::JointCommand cmd;
    cmd.s_des = plant.homePosture();
    cmd.s_dot_des = Eigen::VectorXd::Zero(plant.nJoints());
    const long ticks = std::lround(sim_time / sp.control_dt);
    const auto t0 = std::chrono::steady_clock::now();
    const double cpu0 = bench::threadCpuUs();
    for (long k = 0; k < ticks; ++k)
      if (!plant.step(cmd)) break;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    c.rtf = plant.time() / wall;
    c.rtf_cpu = plant.time() / ((bench::threadCpuUs() - cpu0) * 1e-6);
    c.us_per_physics_step = wall / (plant.time() / sp.physics_dt) * 1e6;
    c.fell = plant.fell();
  }
  std::printf("| profile | simulated [s] | real-time factor (wall) | real-time factor (thread CPU) | us / physics step "
              "(wall) | fell |\n|---|---|---|---|---|---|\n");
  for (const auto& c : cases)
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %s |\n", c.profile, sim_time, c.rtf, c.rtf_cpu,
                c.us_per_physics_step, c.fell ? "yes" : "no");
  std::printf("{\"bench\": \"plant\", \"sim_time_s\": %.1f, \"rtf_ideal\": %.2f, \"rtf_nominal\": %.2f, "
              "\"us_per_step_ideal\": %.2f, \"rtf_cpu_ideal\": %.2f, \"rtf_cpu_nominal\": %.2f, \"goal_rtf\": 20, "
              "\"pass\": %s}\n",
              sim_time, cases[0].rtf, cases[1].rtf, cases[0].us_per_physics_step, cases[0].rtf_cpu, cases[1].rtf_cpu,
              cases[0].rtf >= 20 ? "true" : "false");
  return 0;
}
