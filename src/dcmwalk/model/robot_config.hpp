// The robot config: everything dcmwalk needs to know about a humanoid beyond its description file.
// One YAML file per robot under python/dcmwalk/data/robots/ (docs/adding-a-robot.md lists the fields). The
// structs' defaults name no robot: a field the robot file lacks is a ConfigError naming it (see load()).
//
// Paths: "package://PKG/rest" (also "package:///PKG/rest") is looked up as <root>/PKG/rest in, in order, the
// folders of DCMWALK_PACKAGE_PATH and ROS_PACKAGE_PATH (colon-separated), the environment's share/ and the
// share/ of its cmeel wheels (site-packages/cmeel.prefix/share); "share://X" is <environment share>/X.
//
// Frames the description lacks (a sole under an ankle link, a sensor) are defined in the file's `frames:` map
// as a parent link plus a fixed offset (xyz [m], rpy_deg [deg], R = Rz(y) Ry(p) Rx(r), as in URDF):
//   frames:
//     l_sole: {parent: l_ankle_2, xyz: [0, 0, -0.05], rpy_deg: [0, 0, 0]}
// Both the model layer (a Pinocchio frame) and the plant (a MuJoCo site) add them.
//
// The file may also carry config sections (planner, dcm_controller, zmp_com, wholebody, estimation, foot_cop,
// sim, scenario) with the robot's values of those fields, merged below the user's config, and an `architectures:`
// map (<dcm_controller.type>_<wholebody.mode>: sections) merged on top of the architecture's gain preset.
// requiredConfigFields() lists the config fields every robot file must give (the gait and CoM height are the
// robot's, not the controller's).
//
// Frames follow the sole convention: the sole frame of each foot lies on the bottom of the foot, z up when
// the foot is flat on the ground, x forward. The foot rectangle (length along x, width along y) is centred at
// (foot_offset_x, +-foot_offset_y) in the sole frame (the sign is + for the left foot, - for the right one).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::model {

/// A frame defined in the robot file: a fixed offset from a link of the description.
struct FrameDef {
  std::string name;
  std::string parent;                                      ///< link (body) of the description
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();           ///< [m] origin in the parent frame
  Eigen::Vector3d rpy_deg = Eigen::Vector3d::Zero();       ///< [deg] roll, pitch, yaw (R = Rz Ry Rx)
  Eigen::Matrix3d rotation() const;                        ///< parent_R_frame
};

struct RobotConfig {
  std::string name;
  /// URDF or MJCF: package://, share://, "~" and relative paths (relative to the robot file's folder).
  std::string description;
  std::string base_frame;
  std::string left_sole_frame;
  std::string right_sole_frame;
  std::string torso_frame;
  std::string imu_frame;
  double foot_length = 0.0;
  double foot_width = 0.0;
  double foot_offset_x = 0.0;
  double foot_offset_y = 0.0;
  /// Where the foot wrenches are measured. "sole": an ideal six-axis force/torque sensor at each sole frame
  /// (the plant computes it from the contact forces on the foot; use it when the description has no ankle
  /// sensors, as Talos's, or when its ankle sensors are not to be modelled).
  std::string ft_sensors = "sole";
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
  /// Frames defined in the file (`frames:` map), added to the model and the plant.
  std::vector<FrameDef> frames;
  /// The config sections of the robot file (YAML text, "" when none) and the file itself.
  std::string config_yaml;
  std::string architectures_yaml;
  std::string file;

  template <class V>
  void visit(V& v) {
    v.text("name", name, "Robot name (informative)");
    v.text("description", description, "URDF or MJCF file (package://PKG/..., share://..., or a path)");
    v.text("base_frame", base_frame, "Floating-base link");
    v.text("left_sole_frame", left_sole_frame, "Frame on the sole of the left foot (z up, x forward)");
    v.text("right_sole_frame", right_sole_frame, "Frame on the sole of the right foot (z up, x forward)");
    v.text("torso_frame", torso_frame, "Frame whose orientation the torso task regulates");
    v.text("imu_frame", imu_frame, "Frame of the IMU");
    v.num("foot_length", foot_length, "m", gt(0.0), "Length of the foot rectangle along the sole x axis");
    v.num("foot_width", foot_width, "m", gt(0.0), "Width of the foot rectangle along the sole y axis");
    v.num("foot_offset_x", foot_offset_x, "m", anyValue(), "Foot rectangle centre along the sole x axis");
    v.num("foot_offset_y", foot_offset_y, "m", anyValue(), "Foot rectangle centre along y (mirrored for right)");
    v.choice("ft_sensors", ft_sensors, {"sole"},
             "Foot wrench sensors: 'sole' = ideal 6-axis F/T at each sole frame (from the contact forces)");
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

  /// Required strings set, sizes agree: every per-joint list is empty or has one entry per controlled joint.
  void check() const;

  /// Loads <data>/robots/<name>.yaml when `name_or_path` has no '/' and no ".yaml", else the given file.
  /// Every field of requiredFields() and requiredConfigFields() must be in the file: a missing one is a
  /// ConfigError "robot.<field>: required in a robot file, missing in <file>".
  static RobotConfig load(const std::string& name_or_path);
  /// Names of the bundled robot files (<data>/robots/*.yaml), sorted.
  static std::vector<std::string> bundledRobots();
  /// Robot fields without a usable default.
  static const std::vector<std::string>& requiredFields();
  /// Config fields (section.field) a robot file must give.
  static const std::vector<std::string>& requiredConfigFields();
  /// Resolves package://, share:// and ~ in a path (relative paths: against `base_dir` when not empty).
  /// Throws ConfigError naming `field` when a package:// URI's package is found nowhere.
  static std::string resolvePath(const std::string& path, const std::string& field = "robot.description",
                                 const std::string& base_dir = "");
  /// The folders package:// URIs are looked up in (see the header comment), in order.
  static std::vector<std::string> packageRoots();
  /// The description, resolved (relative paths against the robot file's folder).
  std::string descriptionPath() const;
};

}  // namespace dcmwalk::model
