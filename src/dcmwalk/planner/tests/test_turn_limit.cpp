// The combined speed / yaw-rate limit of a velocity command (PlannerParams::turnAdmissible, maxYawRate): the
// closed form of the steady turn against the footstep planner itself, which either places the steps of a 10 s
// command or throws PlanError, on a grid of speeds and yaw rates for iCub's and Talos's gaits (their robot files).
#include <gtest/gtest.h>

#include <cmath>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/planner/footstep_planner.hpp"
#include "dcmwalk/planner/planner_params.hpp"

namespace dcmwalk::planner {
namespace {

/// The gait limits of a robot file: step lengths, widths and durations.
PlannerParams gait(double L, double L_back, double w_min, double w_nom, double T_min, double T_max, double T_nom) {
  PlannerParams p;
  p.step_length_max = L;
  p.step_length_backward_max = L_back;
  p.step_width_min = w_min;
  p.step_width_nominal = w_nom;
  p.step_yaw_max_deg = 15.0;
  p.step_duration_min = T_min;
  p.step_duration_max = T_max;
  p.step_duration_nominal = T_nom;
  return p;
}

PlannerParams icub() { return gait(0.20, 0.18, 0.14, 0.16, 0.55, 0.75, 0.65); }  // robots/icub_v2_5.yaml

PlannerParams talos() {  // robots/talos.yaml
  PlannerParams p = gait(0.30, 0.22, 0.15, 0.17, 0.70, 1.00, 0.80);
  p.com_height = 0.877;
  return p;
}

bool planned(const PlannerParams& p, double v, double w) {
  FootPose left, right;
  left.W_p = Eigen::Vector3d(0.0, 0.5 * p.step_width_nominal, 0.0);
  right.W_p = Eigen::Vector3d(0.0, -0.5 * p.step_width_nominal, 0.0);
  try {
    planFootsteps(p, left, right, WalkCommand::velocity(v, w, 10.0));
    return true;
  } catch (const PlanError&) {
    return false;
  }
}

void expectClosedFormMatchesThePlanner(const PlannerParams& p) {
  validateParams(p, "planner");
  int admitted = 0, refused = 0;
  const double w_top = p.stepYawMax() / p.step_duration_min;
  for (double v = -p.backward_speed_max; v <= p.maxSpeed() + 1e-9; v += p.maxSpeed() / 12.0) {
    const double w_lim = p.maxYawRate(v);
    EXPECT_LE(w_lim, w_top + 1e-12);
    for (int k = 0; k <= 24; ++k) {  // up to 1.2 times the step yaw limit
      const double w = w_top * k / 20.0;
      if (std::abs(w - w_lim) < 0.01 * w_top) continue;  // the unicycle's integration error at the boundary
      for (const double s : {1.0, -1.0}) {
        const bool closed_form = p.turnAdmissible(v, s * w);
        EXPECT_EQ(closed_form, w < w_lim) << "v " << v << " w " << s * w << " limit " << w_lim;
        EXPECT_EQ(planned(p, v, s * w), closed_form) << "v " << v << " w " << s * w << " limit " << w_lim;
        (closed_form ? admitted : refused) += 1;
      }
    }
  }
  EXPECT_GT(admitted, 50);
  EXPECT_GT(refused, 10);
}

TEST(TurnLimit, ClosedFormOfTheSteadyTurnAgreesWithTheFootstepPlannerOnIcubsGait) {
  expectClosedFormMatchesThePlanner(icub());
}

TEST(TurnLimit, ClosedFormOfTheSteadyTurnAgreesWithTheFootstepPlannerOnTalossGait) {
  expectClosedFormMatchesThePlanner(talos());
}

TEST(TurnLimit, TalosAt02MetresPerSecondTurnsBelowItsStepYawLimitAndIcubUpToIt) {
  // Talos: 15 deg per 0.7 s step is 21.4 deg/s, but at 0.2 m/s the outer foot's step on the circle comes closer to
  // the stance foot sideways than step_width_min = 0.15 m before that (20.4 deg/s); iCub reaches its 27.3 deg/s.
  const double deg = M_PI / 180.0;
  EXPECT_LT(talos().maxYawRate(0.2), 21.0 * deg);
  EXPECT_GT(talos().maxYawRate(0.2), 20.0 * deg);
  EXPECT_FALSE(talos().turnAdmissible(0.2, 21.0 * deg));
  EXPECT_TRUE(talos().turnAdmissible(0.0, 21.0 * deg));
  EXPECT_NEAR(icub().maxYawRate(0.2), 15.0 / 0.55 * deg, 1e-6);
}

}  // namespace
}  // namespace dcmwalk::planner
