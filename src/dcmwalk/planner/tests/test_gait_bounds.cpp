// The gait bounds a robot file sets (planner.com_height_min/max, swing_height_max, double_support_ratio_max,
// step_duration_shortest; planner_params.cpp check()): a value beyond one is refused naming the field and the bound,
// a value at the bound is accepted, and the built-in defaults bound nothing inside the schema's ranges.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/planner/planner_params.hpp"

namespace dcmwalk::planner {
namespace {

PlannerParams boundedGait() {
  PlannerParams p;  // the bounds of iCub's robot file of session 4 (8d67611)
  p.com_height_min = 0.52;
  p.com_height_max = 0.55;
  p.swing_height_max = 0.03;
  p.double_support_ratio_max = 0.35;
  p.step_duration_shortest = 0.45;
  return p;
}

std::string refusal(const PlannerParams& p) {
  try {
    validateParams(p, "planner");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  const char* field;
  std::function<void(PlannerParams&, bool)> set;  // beyond the bound (true) or at it (false)
};

TEST(GaitBounds, AValueBeyondABoundIsRefusedNamingTheFieldAndAValueAtItIsAccepted) {
  const Case cases[] = {
      {"planner.swing_height: expected <= planner.swing_height_max = 0.03 m",
       [](PlannerParams& p, bool beyond) { p.swing_height = beyond ? 0.031 : 0.03; }},
      {"planner.double_support_ratio: expected <= planner.double_support_ratio_max = 0.35",
       [](PlannerParams& p, bool beyond) { p.double_support_ratio = beyond ? 0.36 : 0.35; }},
      {"planner.step_duration_min: expected >= planner.step_duration_shortest = 0.45 s",
       [](PlannerParams& p, bool beyond) { p.step_duration_min = beyond ? 0.44 : 0.45; }},
      {"planner.com_height: expected in [planner.com_height_min, planner.com_height_max] = [0.52, 0.55] m",
       [](PlannerParams& p, bool beyond) { p.com_height = beyond ? 0.56 : 0.55; }},
  };
  EXPECT_EQ(refusal(boundedGait()), "");
  for (const Case& c : cases) {
    PlannerParams at = boundedGait(), beyond = boundedGait();
    c.set(at, false);
    c.set(beyond, true);
    EXPECT_EQ(refusal(at), "") << c.field;
    EXPECT_EQ(refusal(beyond).rfind(c.field, 0), 0u) << refusal(beyond);
    EXPECT_NE(refusal(beyond).find("robot file"), std::string::npos) << "the reason: " << refusal(beyond);
  }
}

TEST(GaitBounds, TheDefaultsBoundNothingInsideTheSchemasRanges) {
  PlannerParams p;  // no robot file: the schema's extremes walk past the check
  p.swing_height = 0.5;
  p.double_support_ratio = 0.99;
  p.step_duration_min = p.step_duration_nominal = p.step_duration_max = 0.11;
  p.unicycle_dt = 0.01;
  p.nominal_speed = 0.01;
  p.nominal_yaw_rate = 0.01;
  p.backward_speed_max = 0.0;
  EXPECT_EQ(refusal(p), "");
}

}  // namespace
}  // namespace dcmwalk::planner
