// Python bindings of the dcmwalk core (nanobind). Python drives and reports; every computation runs in C++.
#include <nanobind/nanobind.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "dcmwalk/app/config.hpp"

namespace nb = nanobind;

NB_MODULE(_core, m) {
  m.doc() = "dcmwalk C++ core";
  nb::exception<dcmwalk::ConfigError>(m, "ConfigError", PyExc_ValueError);
  nb::exception<dcmwalk::PlanError>(m, "PlanError", PyExc_ValueError);
  m.def("version", [] { return std::string("0.1.0"); });
  m.def("default_config_yaml", &dcmwalk::app::defaultConfigYaml,
        "The full default config as documented YAML (every field: value, unit, range, description).");
  m.def("resolve_config", &dcmwalk::app::resolveConfigYaml, nb::arg("files"), nb::arg("overrides"),
        "Reads and validates config files and KEY=VALUE overrides; returns the resolved config as YAML. "
        "Raises ConfigError naming the field on bad input.");
}
