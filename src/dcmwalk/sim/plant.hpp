// The simulated humanoid (MuJoCo), seen by the controller through sensors and joint commands.
//
// Model: built at run time from RobotConfig::description (URDF or MJCF): a free joint on the base link (unless
// the description has its own), the controlled joints with the config's damping and armature, every other joint
// removed (rigid at 0), the robot file's frames as sites, the description's meshes (URIs resolved as in
// RobotConfig::resolvePath, full paths kept; a missing or unreadable mesh is a ConfigError unless
// sim.load_meshes=false) as visual geoms, its collision geoms only as fall sensors, fixed links fused into their
// parents with their masses (MuJoCo's URDF options set so that nothing is merged into the world),
// one collision box per foot (foot_length x foot_width x sim.foot_box_height, centred at
// (foot_offset_x, +-foot_offset_y) in the sole frame, bottom face on the sole plane z = 0), a floor plane z = 0.
// Sole, torso and IMU frames are kept as MuJoCo sites.
//
// Timing: step() advances one control tick = control_dt / physics_dt physics steps; the command is held
// over the tick (and, under the nominal/harsh profiles, applied one tick late). Torques are computed at the
// physics rate by the servo of the command's mode (see sim_params.hpp) and saturated at the torque limit
// (RobotConfig::torque_limits, else the description's effort limits).
//
// Sensors (sampled at the end of each tick): encoders s, s_dot (n x 1) [rad, rad/s]; IMU at imu_frame
// (W_R_imu with the profile's bias and noise, angular velocity and proper linear acceleration in the IMU frame);
// foot wrenches (RobotConfig::ft_sensors = "sole": an ideal F/T sensor at each sole frame) = the wrench the
// ground exerts on each foot, about the sole origin, in the sole frame, ordered (force [N]; torque [N m]), from
// MuJoCo's contact forces; the ZMP on the floor plane from the two wrenches (world); contact flags with
// hysteresis on the measured normal force.
//
// Falls: base height drop > sim.fall_height_drop, tilt > sim.fall_tilt_deg, a non-foot link touching the floor,
// or a numerical instability: the episode ends (step() returns false) with fallReason() and fallTime().
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dcmwalk/model/robot_config.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/sim_params.hpp"

namespace dcmwalk::sim {

using model::Pose;
using model::Vector6d;

struct JointCommand {
  enum class Mode { Position, Velocity };
  Mode mode = Mode::Position;
  Eigen::VectorXd s_des;      ///< (n x 1) [rad] desired joint positions (position mode)
  Eigen::VectorXd s_dot_des;  ///< (n x 1) [rad/s] desired joint velocities (feed-forward / velocity mode)
};

struct SensorReadings {
  double t = 0.0;             ///< [s] simulated time of the sample
  Eigen::VectorXd s;          ///< (n x 1) [rad] encoder positions
  Eigen::VectorXd s_dot;      ///< (n x 1) [rad/s] encoder velocities
  Eigen::Matrix3d W_R_imu = Eigen::Matrix3d::Identity();  ///< IMU orientation in world
  Eigen::Vector3d imu_omega = Eigen::Vector3d::Zero();    ///< [rad/s] angular velocity, IMU frame
  Eigen::Vector3d imu_acc = Eigen::Vector3d::Zero();      ///< [m/s^2] proper acceleration (a - g), IMU frame
  Vector6d L_f_left = Vector6d::Zero();   ///< ground wrench on the left foot (force; torque about L) in L
  Vector6d R_f_right = Vector6d::Zero();  ///< ground wrench on the right foot in R
  Eigen::Vector3d W_p_zmp = Eigen::Vector3d::Zero();  ///< [m] measured ZMP on the floor (last valid value)
  bool zmp_valid = false;     ///< total normal force large enough for a ZMP
  bool left_contact = false;  ///< hysteresis on the left normal force
  bool right_contact = false;
};

/// A force applied at the CoM of a body (a link name of the description) during [t_start, t_start + duration).
struct Push {
  std::string body = "chest";
  Eigen::Vector3d W_force = Eigen::Vector3d::Zero();  ///< [N] world frame
  double t_start = 0.0;                               ///< [s]
  double duration = 0.0;                              ///< [s]
};

class Plant {
 public:
  /// Builds the MuJoCo model and resets to the home posture. Throws ConfigError naming the faulty field.
  Plant(const model::RobotConfig& robot, const SimParams& params, std::uint64_t seed = 0);
  ~Plant();
  Plant(Plant&&) noexcept;
  Plant& operator=(Plant&&) noexcept;

  /// Home posture, feet resting on the floor, zero velocity, t = 0; re-draws every random quantity from the
  /// seed (same seed -> same episode). Keeps the pushes.
  void reset();
  /// One control tick. Returns false once the robot has fallen (then the state no longer advances).
  /// Sizes are checked (ConfigError); a command with NaNs is ignored (the previous one is held).
  bool step(const JointCommand& cmd);
  const SensorReadings& sensors() const;

  // Pushes.
  void addPush(const Push& p);  ///< throws ConfigError "push.body: ..." on an unknown body
  void clearPushes();

  // Falls.
  bool fell() const;
  const std::string& fallReason() const;  ///< "" when not fallen
  double fallTime() const;                ///< [s], NaN when not fallen

  // Ground truth (current state).
  double time() const;
  int nJoints() const;
  const std::vector<std::string>& jointNames() const;
  const Eigen::VectorXd& homePosture() const;  ///< (n x 1) [rad]
  Pose basePose() const;                       ///< W_H_B
  Vector6d baseTwist() const;                  ///< (W_pdot_B; W_omega_B), world-aligned (model convention)
  Eigen::VectorXd jointPositions() const;      ///< true s (n x 1)
  Eigen::VectorXd jointVelocities() const;     ///< true s_dot (n x 1)
  Eigen::Vector3d comPosition() const;         ///< W_p_com from MuJoCo [m]
  Eigen::Vector3d comVelocity() const;         ///< W_v_com from MuJoCo (mj_subtreeVel) [m/s]
  double totalMass() const;                    ///< [kg] (perturbed under nominal/harsh)
  Pose leftSolePose() const;                   ///< W_H_L
  Pose rightSolePose() const;                  ///< W_H_R
  Pose framePose(const std::string& frame) const;  ///< a kept frame: sole, torso, imu or base frame names
  /// The centre of mass of a moving link (where a push on it acts: MuJoCo's xfrc_applied), world [m]; throws
  /// ConfigError for an unknown body.
  Eigen::Vector3d bodyComPosition(const std::string& body) const;
  /// Centre of pressure of MuJoCo's contact forces with the floor at the last sample (world) and the total
  /// normal force [N]; computed directly from the contact points (independent of the F/T path). With
  /// sim.ft_tick_average the CoP is averaged over the tick (force-weighted), as the F/T wrenches are.
  Eigen::Vector3d contactCoP() const;
  double contactNormalForce() const;
  /// Sets a configuration (zero velocity) and updates kinematics only: for comparisons with the model layer.
  void setConfiguration(const Pose& W_H_B, const Eigen::Ref<const Eigen::VectorXd>& s);
  const SimParams& params() const;
  double frictionCoefficient() const;  ///< floor friction drawn for this episode
  /// Generalized positions of the MuJoCo model (nq x 1): for replaying a run (video).
  Eigen::VectorXd qpos() const;
  int nq() const;
  /// Writes the compiled MuJoCo model (binary .mjb) for replays; throws std::runtime_error on failure.
  void saveModel(const std::string& path) const;
  /// Sizes of the compiled MuJoCo model (diagnostics): meshes loaded, bodies after fixed-joint fusion, dofs.
  struct ModelInfo {
    int n_meshes = 0, n_bodies = 0, n_geoms = 0, nv = 0;
    int n_mesh_vertices = 0;  ///< over all meshes: as decoded, or only their hulls' (sim.mesh_shapes)
  };
  ModelInfo modelInfo() const;

  /// Where the physics time goes (diagnostics for `dcmwalk bench physics`, issue 13), accumulated over the
  /// physics steps since setProfiling(true): MuJoCo's own stage timers (mjData.timer, [us] of the steady clock;
  /// they run only while enableStageTimers(true), which sets MuJoCo's process-wide mjcb_time), and per step the
  /// contacts, constraint rows, solver iterations and every geom pair that was in contact (named after the
  /// bodies of the two geoms, with its contact points summed over the steps). Off by default: no cost.
  struct PhysicsProfile {
    long steps = 0;
    std::vector<std::pair<std::string, double>> timer_us;  ///< (stage, total [us]) in MuJoCo's mjtTimer order
    long contacts = 0, efc_rows = 0, solver_iterations = 0;
    int max_contacts = 0, max_efc_rows = 0, max_solver_iterations = 0;
    std::vector<std::pair<std::string, long>> pairs_in_contact;  ///< ("body_a/geom_a | body_b/geom_b", points)
    int n_collision_geoms = 0;  ///< geoms that can collide (contype or conaffinity set)
  };
  void setProfiling(bool on);  ///< starts (and clears) or stops the accumulation
  PhysicsProfile physicsProfile() const;
  static void enableStageTimers(bool on);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The URDF text MuJoCo is given for a URDF description: mesh URIs resolved to absolute paths (ConfigError on a
/// missing one when load_meshes), <mujoco><compiler fusestatic="false" strippath="false" balanceinertia="true"/>.
std::string urdfForMujoco(const std::string& urdf_path, bool load_meshes);
/// Writes the MJCF that MuJoCo makes of the robot's description alone (mj_saveLastXML after compiling it with
/// the options above; no plant additions). Throws ConfigError on failure.
void writeDescriptionMjcf(const model::RobotConfig& robot, const std::string& path);

/// Result of a standing episode.
struct StandResult {
  bool fell = false;
  std::string fall_reason;
  double fall_time = 0.0;         ///< [s] (0 when not fallen)
  double duration_s = 0.0;        ///< simulated time reached [s]
  double real_time_factor = 0.0;  ///< simulated time / wall time of the loop
  bool interrupted = false;       ///< stopped by the progress callback (Ctrl-C, SIGTERM)
};

/// Stands the robot in its home posture (position servo: s_des = home, s_dot_des = 0; velocity servo: s_dot_des =
/// 10 (home - s)) for duration_s, with the
/// given pushes, writing out_dir/log.csv as it goes (time, base pose, measured joint positions, F/T readings,
/// measured ZMP; flushed at the end and on a fall), out_dir/summary.json (fell, fall_reason, duration_s,
/// interrupted) and out_dir/timing.json (wall_time_s, real_time_factor). Creates out_dir. Throws ConfigError on bad input.
/// progress(t, duration_s) is called every 10 control ticks; when it returns false the episode stops there (log
/// flushed, summary written with interrupted: true), as a walk does on Ctrl-C.
StandResult runStandingEpisode(const model::RobotConfig& robot, const SimParams& params, std::uint64_t seed,
                               double duration_s, const std::string& out_dir,
                               const std::vector<Push>& pushes = {},
                               JointCommand::Mode servo = JointCommand::Mode::Position,
                               const std::function<bool(double, double)>& progress = {});

}  // namespace dcmwalk::sim
