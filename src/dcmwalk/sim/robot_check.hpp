// `dcmwalk robot check`: a robot file loaded in both the model layer (Pinocchio) and the plant (MuJoCo), compared,
// and stood in the plant.
//
// Cross-checks (home posture, the plant's base pose): total mass (the two must agree to 1e-6 relative: MuJoCo's
// URDF import can drop bodies), CoM position (world) and the sole poses. Reports the joints with their limits, the
// foot rectangle, the CoM height above the soles and its horizontal offset from the feet rectangles' centre, then
// stands the robot `stand_s` seconds with the position servo holding the home posture and reports fell/reason and
// the drift of the base and of the CoM (horizontal distance between start and end [m]) and the largest base tilt.
#pragma once

#include <cstdint>
#include <string>

#include "dcmwalk/model/robot_config.hpp"
#include "dcmwalk/sim/sim_params.hpp"

namespace dcmwalk::sim {

struct RobotCheckResult {
  double mass_model_kg = 0.0, mass_plant_kg = 0.0;
  double mass_rel_diff = 0.0;       ///< |m_plant - m_model| / m_model
  double com_diff_m = 0.0;          ///< |W_p_com(plant) - W_p_com(model)| at the home posture
  double sole_diff_m = 0.0;         ///< largest sole position difference between the two
  double com_height_m = 0.0;        ///< CoM height above the mean sole height (home posture)
  double com_offset_x_m = 0.0;      ///< CoM ahead of the centre of the two foot rectangles (home posture)
  double com_offset_y_m = 0.0;      ///< CoM left of it
  double feet_spacing_m = 0.0;      ///< lateral distance of the sole frames
  bool fell = false;
  std::string fall_reason;
  double stand_s = 0.0;             ///< simulated standing time reached [s]
  double base_drift_m = 0.0, com_drift_m = 0.0, max_tilt_deg = 0.0;
  std::string json;                 ///< everything above plus joints and foot geometry, as JSON
};

/// Throws ConfigError naming the field on a bad robot file or description.
RobotCheckResult checkRobot(const model::RobotConfig& robot, const SimParams& params, double stand_s,
                            std::uint64_t seed = 0);

}  // namespace dcmwalk::sim
