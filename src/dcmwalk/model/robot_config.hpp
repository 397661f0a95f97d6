// The robot config: everything dcmwalk needs to know about a humanoid beyond its description file.
// One YAML file per robot under config/robots/ (the default: icub_v2_5.yaml, the paper's iCub v2.5).
//
// Frames follow the sole convention: the sole frame of each foot lies on the bottom of the foot, z up when
// the foot is flat on the ground, x forward. The foot rectangle (length along x, width along y) is centred at
// (foot_offset_x, +-foot_offset_y) in the sole frame (the sign is + for the left foot, - for the right one).
#pragma once

#include <string>
#include <vector>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::model {

struct RobotConfig {
  std::string name = "iCubGazeboV2_5";
  /// URDF or MJCF. "share://X" is resolved against the environment's share directory
  /// (DCMWALK_SHARE env variable, else the build's virtual environment), "~" and relative paths as usual.
  std::string description = "share://iCub/robots/iCubGazeboV2_5/model.urdf";
  /// Directory in which the simulator looks up the mesh files of the description ("" = no meshes, primitives).
  std::string mesh_dir = "share://iCub/meshes/simmechanics";
  std::string base_frame = "root_link";
  std::string left_sole_frame = "l_sole";
  std::string right_sole_frame = "r_sole";
  std::string torso_frame = "chest";
  std::string imu_frame = "root_link";
  double foot_length = 0.16;
  double foot_width = 0.072;
  double foot_offset_x = 0.0265;
  double foot_offset_y = 0.0;
  /// Joints the controller drives, in this order (the order of every joint vector, s and s_dot, (n x 1)).
  std::vector<std::string> controlled_joints;
  /// Home posture, one value per controlled joint [deg]. Joints of the description not listed are held at 0.
  std::vector<double> home_posture_deg;
  /// Per-joint factors on the IK's postural weight (empty: all 1): how much moving a joint away from the home
  /// posture costs relative to the others (e.g. torso and arms stiffer than the legs).
  std::vector<double> posture_weights;
  /// Joint velocity limit used by the whole-body QP [deg/s] (the paper's simulations: 100).
  double joint_velocity_limit_deg = 100.0;
  /// Low-level servo gains, one value per controlled joint (empty: use the scalar default for all).
  std::vector<double> position_kp;  ///< [N m / rad]
  std::vector<double> position_ki;  ///< [N m / (rad s)]
  std::vector<double> position_kd;  ///< [N m s / rad]
  std::vector<double> velocity_kp;  ///< [N m s / rad]
  std::vector<double> velocity_ki;  ///< [N m / rad]
  /// Motor torque limits per controlled joint [N m] (empty: the description's effort limits).
  std::vector<double> torque_limits;
  double joint_damping = 0.1;   ///< [N m s / rad] viscous friction of every joint in the plant
  double joint_armature = 0.01; ///< [kg m^2] reflected rotor inertia of every joint in the plant

  template <class V>
  void visit(V& v) {
    v.text("name", name, "Robot name (informative)");
    v.text("description", description, "URDF or MJCF file; share:// resolves in the environment's share dir");
    v.text("mesh_dir", mesh_dir, "Directory of the description's meshes for the simulator (\"\" = none)");
    v.text("base_frame", base_frame, "Floating-base link");
    v.text("left_sole_frame", left_sole_frame, "Frame on the sole of the left foot (z up, x forward)");
    v.text("right_sole_frame", right_sole_frame, "Frame on the sole of the right foot (z up, x forward)");
    v.text("torso_frame", torso_frame, "Frame whose orientation the torso task regulates");
    v.text("imu_frame", imu_frame, "Frame of the IMU");
    v.num("foot_length", foot_length, "m", gt(0.0), "Length of the foot rectangle along the sole x axis");
    v.num("foot_width", foot_width, "m", gt(0.0), "Width of the foot rectangle along the sole y axis");
    v.num("foot_offset_x", foot_offset_x, "m", anyValue(), "Foot rectangle centre along the sole x axis");
    v.num("foot_offset_y", foot_offset_y, "m", anyValue(), "Foot rectangle centre along y (mirrored for right)");
    v.list("controlled_joints", controlled_joints, "Joints the controller drives, in order");
    v.nums("home_posture_deg", home_posture_deg, "deg", anyValue(), "Home posture per controlled joint");
    v.nums("posture_weights", posture_weights, "-", ge(0.0), "IK postural weight factor per joint (empty: 1)");
    v.num("joint_velocity_limit_deg", joint_velocity_limit_deg, "deg/s", gt(0.0), "Joint speed limit of the IK");
    v.nums("position_kp", position_kp, "N m/rad", ge(0.0), "Position servo P gain per joint");
    v.nums("position_ki", position_ki, "N m/(rad s)", ge(0.0), "Position servo I gain per joint");
    v.nums("position_kd", position_kd, "N m s/rad", ge(0.0), "Position servo D gain per joint");
    v.nums("velocity_kp", velocity_kp, "N m s/rad", ge(0.0), "Velocity servo P gain per joint");
    v.nums("velocity_ki", velocity_ki, "N m/rad", ge(0.0), "Velocity servo I gain per joint");
    v.nums("torque_limits", torque_limits, "N m", gt(0.0), "Motor torque limit per joint (empty: description)");
    v.num("joint_damping", joint_damping, "N m s/rad", ge(0.0), "Joint viscous friction in the plant");
    v.num("joint_armature", joint_armature, "kg m^2", ge(0.0), "Joint armature (rotor inertia) in the plant");
  }

  /// Sizes agree: every per-joint list is empty or has one entry per controlled joint.
  void check() const;

  /// Loads config/robots/<name>.yaml when `name_or_path` has no '/' and no ".yaml", else the given file.
  static RobotConfig load(const std::string& name_or_path);
  /// Resolves share:// and ~ in a path of this config.
  static std::string resolvePath(const std::string& path);
};

}  // namespace dcmwalk::model
