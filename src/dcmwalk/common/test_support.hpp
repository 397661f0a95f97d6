// Helpers shared by the layers' tests (header-only; not part of the library's API).
#pragma once

#include <string>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::testing {

/// The message of the ConfigError that f() throws, or "<no ConfigError>" when it throws none.
template <class F>
std::string configErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no ConfigError>";
}

}  // namespace dcmwalk::testing
