// A two-hinge MJCF biped for plant tests that need a description of their own (10 kg pelvis, two 2 kg legs, sole
// sites 0.5 m below the pelvis): its text and its robot config.
#pragma once

#include <string>

#include "dcmwalk/model/robot_config.hpp"

namespace dcmwalk::sim::fixtures {

/// The MJCF text; `asset` is inserted as the <asset> element's content and `pelvis_geom` into the pelvis body.
inline std::string bipedMjcf(const std::string& asset = "", const std::string& pelvis_geom = "") {
  return std::string(R"(<mujoco model="biped">
  <asset>)") + asset + R"(</asset>
  <worldbody>
    <body name="pelvis" pos="0 0 1">
      <inertial pos="0 0 0" mass="10" diaginertia="0.1 0.1 0.1"/>
      )" + pelvis_geom + R"(
      <body name="l_leg" pos="0 0.1 0">
        <joint name="l_hip" type="hinge" axis="0 1 0" range="-1 1"/>
        <inertial pos="0 0 -0.25" mass="2" diaginertia="0.05 0.05 0.01"/>
        <site name="l_foot_sole" pos="0 0 -0.5" euler="0 0 0"/>
      </body>
      <body name="r_leg" pos="0 -0.1 0">
        <joint name="r_hip" type="hinge" axis="0 1 0" range="-1 1"/>
        <inertial pos="0 0 -0.25" mass="2" diaginertia="0.05 0.05 0.01"/>
        <site name="r_foot_sole" pos="0 0 -0.5"/>
      </body>
    </body>
  </worldbody>
</mujoco>)";
}

/// The robot config of bipedMjcf() written to `file`.
inline model::RobotConfig bipedConfig(const std::string& file) {
  model::RobotConfig c;
  c.description = file;
  c.base_frame = "pelvis";
  c.left_sole_frame = "l_foot_sole";
  c.right_sole_frame = "r_foot_sole";
  c.torso_frame = "pelvis";
  c.imu_frame = "pelvis";
  c.foot_length = 0.2;
  c.foot_width = 0.1;
  c.foot_offset_x = 0.0;
  c.controlled_joints = {"l_hip", "r_hip"};
  c.home_posture_deg = {0, 0};
  c.torque_limits = {100, 100};
  return c;
}

}  // namespace dcmwalk::sim::fixtures
