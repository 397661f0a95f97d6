// Walks the default robot a few seconds in dcmwalk's MuJoCo plant through the WalkingController component,
// linked from the installed CMake package (dcmwalk::dcmwalk).
//
//   walk_example [--speed V] [--walk-time T] [--config FILE]... [--set section.field=value]...
//
// The loop is the paper's Fig. 2 from the outside: plant sensors -> WalkingController::setInput -> advance ->
// joint command -> plant step, every control tick (sim.control_dt). The robot stands 1 s, walks T s (default 3 s)
// at V m/s (default 0.2 m/s), and stands until the plan has ended plus 1 s. Prints the distance walked by the
// base (ground truth, along the world x axis) and whether the robot fell. Exit status: 0 walked, 1 fell,
// 2 bad input.
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_runner.hpp"  // app::controllerParams, app::readSensors
#include "dcmwalk/common/error.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/plant.hpp"

using namespace dcmwalk;

namespace {

int run(int argc, char** argv) {
  double speed = 0.2, walk_time = 3.0;
  std::vector<std::string> files, overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) throw ConfigError("arguments: expected a value after " + a + ", got none");
    if (a == "--speed") {
      speed = std::atof(argv[++i]);
    } else if (a == "--walk-time") {
      walk_time = std::atof(argv[++i]);
    } else if (a == "--config") {
      files.emplace_back(argv[++i]);
    } else if (a == "--set") {
      overrides.emplace_back(argv[++i]);
    } else {
      throw ConfigError("arguments: expected --speed, --walk-time, --config or --set, got '" + a + "'");
    }
  }
  if (!(walk_time > 0)) throw ConfigError(expectedGot("--walk-time", "> 0 s", walk_time));

  const app::Config cfg = app::loadConfig(files, overrides);
  const model::RobotModel model(cfg.robot_config);
  sim::Plant plant(cfg.robot_config, cfg.sim, static_cast<std::uint64_t>(cfg.scenario.seed));
  controller::WalkingController ctrl;
  ctrl.initialize(app::controllerParams(cfg), model);
  ctrl.reset(plant.leftSolePose());  // the controller's world = the plant's (up to the sole's flattening)

  sim::JointCommand cmd;
  cmd.mode = ctrl.output().position_mode ? sim::JointCommand::Mode::Position : sim::JointCommand::Mode::Velocity;
  estimation::SensorInput in;
  const double dt = cfg.sim.control_dt, stand_before = 1.0, stand_after = 1.0;
  const double x0 = plant.basePose().p.x();
  bool commanded = false;
  double t_end = stand_before + walk_time + 30.0;  // refined once the plan is known
  int ticks = 0;
  for (double t = 0.0; t < t_end; t = (++ticks) * dt) {
    if (!commanded && t >= stand_before - 1e-9) {
      ctrl.setCommand(planner::WalkCommand::velocity(speed, 0.0, walk_time));
      commanded = true;
    }
    app::readSensors(plant.sensors(), in);
    ctrl.setInput(in, t);
    ctrl.advance();
    if (commanded && ctrl.started()) t_end = std::min(t_end, ctrl.planEndTime() + stand_after);
    cmd.s_des = ctrl.output().s_des;
    cmd.s_dot_des = ctrl.output().s_dot_des;
    if (!plant.step(cmd)) break;
  }
  const double distance = plant.basePose().p.x() - x0;
  std::cout << "walked " << distance << " m in " << plant.time() << " s of simulated time ("
            << ctrl.footsteps().size() << " footsteps); fell: " << (plant.fell() ? "yes" : "no");
  if (plant.fell()) std::cout << " (" << plant.fallReason() << " at " << plant.fallTime() << " s)";
  std::cout << std::endl;
  return plant.fell() ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  setenv("DCMWALK_DATA_DIR", WALK_EXAMPLE_DATA_DIR, 0);  // keeps a DCMWALK_DATA_DIR set by the caller
  try {
    return run(argc, argv);
  } catch (const ConfigError& e) {
    std::cerr << "walk_example: " << e.what() << std::endl;
    return 2;
  } catch (const PlanError& e) {
    std::cerr << "walk_example: " << e.what() << std::endl;
    return 2;
  }
}
