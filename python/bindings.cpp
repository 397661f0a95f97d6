// Python bindings of the dcmwalk core (nanobind). Python drives and reports; every computation runs in C++.
// Results come back as JSON text (the same text the C++ side writes to summary.json).
#include <nanobind/nanobind.h>
#include <nanobind/stl/function.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_runner.hpp"
#include "dcmwalk/common/files.hpp"
#include "dcmwalk/sim/plant.hpp"
#include "dcmwalk/sim/robot_check.hpp"

#include <yaml-cpp/yaml.h>

namespace nb = nanobind;
using namespace dcmwalk;

void bindComponents(nb::module_& m);  // WalkingController and Plant (component_bindings.cpp)
void bindQp(nb::module_& m);          // DenseQp: our QpSolver backends for bench_qp.py (qp_bindings.cpp)

namespace {
/// Wraps a Python progress callable; returns false (stop) once Ctrl-C is pending, leaving the error set.
app::Progress progressOf(nb::object cb, bool& interrupted) {
  return [cb, &interrupted](double t, double total) {
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      return false;
    }
    if (!cb.is_none()) cb(t, total);
    return true;
  };
}
/// Every C++ exception the core can throw, as a Python exception the CLI maps to an exit status (cli.main):
///   ConfigError, PlanError, a YAML parse error (as ConfigError)     -> _core.ConfigError / PlanError (ValueError): 2
///   std::logic_error (DCMWALK_CHECK, an invariant that failed)      -> _core.InternalError (RuntimeError): 1
///   any other std::exception (std::runtime_error, e.g. CsvLog::open) -> _core.RunError (RuntimeError): 1
/// nanobind tries the translators registered last first, so the general ones are registered first.
void registerExceptions(nb::module_& m) {
  nb::exception<std::exception>(m, "RunError", PyExc_RuntimeError);
  nb::exception<std::logic_error>(m, "InternalError", PyExc_RuntimeError);
  nb::exception<ConfigError> config_error(m, "ConfigError", PyExc_ValueError);  // the module keeps the type
  nb::register_exception_translator(
      [](const std::exception_ptr& p, void* config_error_type) {
        try {
          std::rethrow_exception(p);
        } catch (const YAML::Exception& e) {
          PyErr_SetString(static_cast<PyObject*>(config_error_type), (std::string("invalid YAML: ") + e.what()).c_str());
        }
      },
      config_error.ptr());
  nb::exception<PlanError>(m, "PlanError", PyExc_ValueError);
  // Hidden test hook (python/tests/test_errors.py, env DCMWALK_TEST_RAISE in cli.main): throws one of each kind.
  m.def("_raise_for_test", [](const std::string& kind) {
    if (kind == "config") throw ConfigError("scenario.speed: expected a test, got a test");
    if (kind == "plan") throw PlanError("scenario.goal_x: expected a test, got a test");
    if (kind == "yaml") throw YAML::ParserException(YAML::Mark::null_mark(), "a test parse error");
    if (kind == "check") DCMWALK_CHECK(kind.empty(), "a test invariant");
    if (kind == "runtime") throw std::runtime_error("cannot write /test/path");
    if (kind == "bad_alloc") throw std::bad_alloc();
    if (kind == "other") throw 42;  // not a std::exception
    throw ConfigError(expectedGot("DCMWALK_TEST_RAISE", "config|plan|yaml|check|runtime|bad_alloc|other", kind));
  });
}
}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "dcmwalk C++ core";
  registerExceptions(m);
  bindComponents(m);
  bindQp(m);
  m.def("version", [] { return std::string(dcmwalk::version()); });
  m.def("default_config_yaml", &app::defaultConfigYaml,
        "The full default config as documented YAML (every field: value, unit, range, description).");
  m.def("resolve_config", &app::resolveConfigYaml, nb::arg("files"), nb::arg("overrides"),
        nb::arg("defaults") = std::vector<std::string>{},
        "Reads and validates config files and KEY=VALUE overrides (above the architecture preset) and command "
        "defaults (below it); returns the config in force as YAML, each field marked with where its value comes "
        "from. Raises ConfigError naming the field on bad input.");
  m.def("config_fields_json", &app::configFieldsJson,
        "Every config field with its key, unit, range, description and built-in default, as JSON.");
  m.def(
      "plan_json",
      [](const std::vector<std::string>& files, const std::vector<std::string>& overrides, const std::string& out,
         const std::vector<std::string>& defaults) { return app::runPlan(app::loadConfig(files, overrides, defaults), out); },
      nb::arg("files"), nb::arg("overrides"), nb::arg("out_dir"), nb::arg("defaults") = std::vector<std::string>{},
      "Plans the scenario's walk; writes footsteps.csv and trajectory.csv; returns JSON info.");
  m.def(
      "capture_bound_json",
      [](const std::vector<std::string>& files, const std::vector<std::string>& overrides, const std::string& phase,
         double t, double direction_rad, double push_duration, const std::vector<std::string>& defaults,
         double cop_margin, double width_min) {
        return app::runCaptureBound(app::loadConfig(files, overrides, defaults), phase, t, direction_rad,
                                    push_duration, cop_margin, width_min);
      },
      nb::arg("files"), nb::arg("overrides"), nb::arg("phase"), nb::arg("t"), nb::arg("direction_rad"),
      nb::arg("push_duration"), nb::arg("defaults") = std::vector<std::string>{}, nb::arg("cop_margin") = 0.0,
      nb::arg("width_min") = NAN,
      "LIP capture bound (simplified/capture_bound.hpp) of a push at plan time t of the scenario's plan, in the "
      "heading frame direction direction_rad, with 0, 1, 2 steps and the plan's steps; cop_margin [m] and "
      "width_min [m] (NaN: the config's; < 0: crossing) are what-ifs beyond the config; returns JSON.");
  m.def(
      "stand_json",
      [](const std::vector<std::string>& files, const std::vector<std::string>& overrides, double duration,
         const std::string& servo, const std::string& out, nb::object cb, const std::vector<std::string>& defaults) {
        bool interrupted = false;
        std::string s = app::runStand(app::loadConfig(files, overrides, defaults), duration, servo, out,
                                      progressOf(cb, interrupted));
        if (interrupted) throw nb::python_error();
        return s;
      },
      nb::arg("files"), nb::arg("overrides"), nb::arg("duration"), nb::arg("servo"), nb::arg("out_dir"),
      nb::arg("progress") = nb::none(), nb::arg("defaults") = std::vector<std::string>{},
      "Stands the simulated robot; writes log.csv and summary.json.");
  m.def(
      "walk_json",
      [](const std::vector<std::string>& files, const std::vector<std::string>& overrides, const std::string& out,
         nb::object cb, const std::vector<std::string>& defaults) {
        bool interrupted = false;
        app::WalkResult r =
            app::runWalk(app::loadConfig(files, overrides, defaults), out, progressOf(cb, interrupted));
        if (interrupted) throw nb::python_error();  // KeyboardInterrupt; log and summary are on disk
        return r.summary_json;
      },
      nb::arg("files"), nb::arg("overrides"), nb::arg("out_dir"), nb::arg("progress") = nb::none(),
      nb::arg("defaults") = std::vector<std::string>{},
      "One closed-loop walk; writes log.csv, summary.json, footsteps.csv, config.yaml; returns the summary.");
  // Robot files (python/dcmwalk/robots.py: `dcmwalk robot check`, `dcmwalk robots`, `dcmwalk robot mjcf`).
  m.def(
      "robot_check_json",
      [](const std::vector<std::string>& files, const std::vector<std::string>& overrides, double stand_s,
         const std::vector<std::string>& defaults) {
        const app::Config c = app::loadConfig(files, overrides, defaults);
        return sim::checkRobot(c.robot_config, c.sim, stand_s, static_cast<std::uint64_t>(c.scenario.seed)).json;
      },
      nb::arg("files"), nb::arg("overrides"), nb::arg("stand_s"), nb::arg("defaults") = std::vector<std::string>{},
      "Loads the config's robot in Pinocchio and MuJoCo, compares mass/CoM/soles, stands it; returns JSON.");
  m.def("bundled_robots", &model::RobotConfig::bundledRobots, "Names of the bundled robot files.");
  m.def(
      "write_description_mjcf",
      [](const std::string& robot, const std::string& path) {
        sim::writeDescriptionMjcf(model::RobotConfig::load(robot), path);
      },
      nb::arg("robot"), nb::arg("path"), "Writes the MJCF MuJoCo makes of the robot's description (mj_saveLastXML).");
}
