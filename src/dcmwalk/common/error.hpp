// Error types shared by every layer.
//
// ConfigError: bad user input (a config field out of range, a NaN, an unknown frame). The message names the
//              field, what was expected and what was given, e.g.
//              "planner.step_length_max: expected > 0 m, got -0.1". The CLI maps it to exit status 2.
// PlanError:   a request the planner cannot satisfy (unreachable goal, infeasible limits). Exit status 2.
// Invariants that must hold regardless of input are checked with DCMWALK_CHECK (always on) and throw
// std::logic_error; DCMWALK_DEBUG_ASSERT is for hot loops only and vanishes in release builds.
#pragma once

#include <cassert>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dcmwalk {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class PlanError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A value as an error message echoes it: at most max_chars characters, a longer one cut and its length given (the
/// fuzz test's 5000-character robot name made a 5000-character error line).
inline std::string abbreviated(const std::string& s, std::size_t max_chars = 120) {
  if (s.size() <= max_chars) return s;
  return s.substr(0, max_chars) + "... (" + std::to_string(s.size()) + " characters)";
}

/// Formats "field: expected <what>, got <value>" (the one shape every input error takes).
template <class T>
std::string expectedGot(const std::string& field, const std::string& what, const T& got) {
  std::ostringstream os;
  os << field << ": expected " << what << ", got " << got;
  return os.str();
}

}  // namespace dcmwalk

#define DCMWALK_CHECK(cond, msg)                                                              \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::ostringstream dcmwalk_os_;                                                         \
      dcmwalk_os_ << __FILE__ << ":" << __LINE__ << ": invariant '" #cond "' failed: " << msg; \
      throw std::logic_error(dcmwalk_os_.str());                                              \
    }                                                                                         \
  } while (0)

#define DCMWALK_DEBUG_ASSERT(cond) assert(cond)
