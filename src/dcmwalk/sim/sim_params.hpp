// Parameters of the simulated plant (section "sim" of the config).
//
// Timing: physics at 1/physics_dt (default 1 kHz), controller at 1/control_dt (default 100 Hz);
// control_dt must be an integer multiple of physics_dt.
// Low-level servos (torques computed at the physics rate from the held command, saturated at the torque limit):
//   position: tau = kp (s_des - s) + ki int(s_des - s) dt + kd (s_dot_des - s_dot)
//   velocity: tau = kv (s_dot_des - s_dot) + kvi int(s_dot_des - s_dot) dt
// (the -kd s_dot / -kv s_dot parts act through MuJoCo's implicit joint damping, for stability on light joints)
// The scalar gains here apply to every controlled joint unless RobotConfig's per-joint lists
// (position_kp, position_ki, position_kd, velocity_kp, velocity_ki) are non-empty; those override them.
// Realism profiles (every random draw from the plant's seed):
//   ideal:   no noise, no bias, no delay, nominal masses, floor friction = floor_friction
//   nominal: small encoder/F-T/IMU-orientation noise and bias, one-tick actuation delay, masses/inertias +-2 %,
//            friction floor_friction * U[0.8, 1.2]
//   harsh:   larger noise and bias (also of the IMU orientation), one-tick delay, masses/inertias +-5 %, friction floor_friction * U[0.5, 0.8]
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::sim {

struct SimParams {
  double physics_dt = 0.001;  ///< [s] physics step
  double control_dt = 0.01;   ///< [s] controller period, integer multiple of physics_dt
  std::string profile = "ideal";
  double floor_friction = 1.0;  ///< [-] sliding friction coefficient of the floor (nominal value)
  /// Torsional friction of the feet contacts [m]: the moment about the contact normal each contact point resists,
  /// per newton of its normal force (MuJoCo condim 4), at the nominal floor_friction (scaled with the drawn
  /// friction like the sliding coefficient). 0 (the default): point contacts, condim 3, as before. Why it exists:
  /// MuJoCo reduces a flat sole on the floor to its box's corner points, and a point resists no moment about the
  /// normal; a flat foot still resists yaw through the corners' sliding friction, but a foot rolled onto one corner
  /// (as the stance foot is when the CoP is on the sole's edge at speed) resists none, while a real sole's rubber
  /// touches over a patch there: a disc of radius a under uniform pressure resists (2/3) mu a per newton, 0.01 m for
  /// a 1.5 cm patch at mu = 1. Opt-in: it changes the physics of every walk. Measured, Table I (`dcmwalk benchmark
  /// --workers 2 --seeds 2 --v-min 0.35 --set sim.torsional_friction=0.01`, 10 m, nominal, session 6, before the
  /// fast_gait landing speed), mpc+velocity / mpc+position / instantaneous+velocity / instantaneous+position
  /// 0.506 / 0.459 / 0.412 / 0.459 -> 0.522 / 0.475 / 0.412 / 0.459 m/s (one bisection step for the MPC ones, none
  /// for the others; true stance-frame DCM error max 4.35 / 4.57 / 2.31 / 2.87 -> 4.66 / 6.13 / 2.20 / 2.01 cm), so
  /// it stays off. With 0 the log.csv of a walk is byte-identical to the build before this field (10 m, 0.35 m/s).
  double torsional_friction = 0.0;
  // Stiff position servo (a geared, position-controlled joint). Measured at 0.2 m/s: with kp 1000 / kd 10
  // the stance hip roll sags ~1 deg, the swing foot lands 1.3 cm short/inward and 0.1 s early and every
  // architecture falls after 3-4 steps; with kp 20000 / kd 200 (and the reflected rotor inertia of the robot
  // config's joint_armature) the feet track to ~1 mm and the walk lasts 6-10 m.
  double position_kp = 20000.0;  ///< [N m/rad]
  double position_ki = 200.0;    ///< [N m/(rad s)]
  double position_kd = 200.0;    ///< [N m s/rad]
  // Velocity servo: its integral gain is the stiffness against the integrated velocity command. Measured at
  // 0.2 m/s: with (50, 200) the stance hip sagged and both velocity-controlled architectures fell within 0.6 m;
  // with (100, 5000) both walk 10 m (DCM error max 2.6 / 2.1 cm, CoM error max 1.0 / 0.7 cm).
  double velocity_kp = 100.0;   ///< [N m s/rad]
  double velocity_ki = 5000.0;  ///< [N m/rad]
  double foot_box_height = 0.02;   ///< [m] thickness of the foot collision box (bottom face at the sole frame)
  double contact_on_force = 15.0;  ///< [N] normal force above which a foot becomes in contact
  double contact_off_force = 5.0;  ///< [N] normal force below which a foot leaves contact
  double fall_height_drop = 0.25;  ///< [m] base height loss (w.r.t. the initial height) that counts as a fall
  double fall_tilt_deg = 45.0;     ///< [deg] base tilt (z axis from vertical) that counts as a fall
  bool fall_on_body_contact = true;  ///< a link other than the feet touching the floor counts as a fall
  bool load_meshes = true;           ///< load the description's meshes (visual only) when they can be found
  /// What each loaded mesh becomes in the plant: "full" (as decoded: for a video or a viewer), "hulls" (its convex
  /// hull: the same fall detection, which only ever uses the hull (MuJoCo collides meshes as convex hulls), and the
  /// same physics, since the meshes carry no mass and are out of the contacts, tested bit for bit: test_mesh_hulls;
  /// a compiled model of 12 MB instead of 51 MB for iCub), or "auto" (hulls, unless the run saves a replay:
  /// scenario.save_replay, whose model.mjb a video or a viewer draws).
  std::string mesh_shapes = "auto";
  std::string contact_cone = "elliptic";  ///< friction cone of MuJoCo's contacts: elliptic | pyramidal
  double contact_impratio = 10.0;   ///< [-] ratio of frictional to normal constraint impedance (> 1: less slip)
  int noslip_iterations = 0;        ///< MuJoCo no-slip solver iterations (0: off)
  // 0.005 s (stiffer soles): measured, with 0.02 s the stance foot rocks on the soft contact (+-0.5 deg)
  // and softer values (0.05, 0.1) fell earlier; 0.005 walked 10 m where 0.02 fell at 8 s.
  double contact_timeconst = 0.005;  ///< [s] time constant of the feet contacts (MuJoCo solref; larger: softer sole)
  double contact_dampratio = 1.0;   ///< [-] damping ratio of the feet contacts (MuJoCo solref)
  /// F/T wrenches (and the ZMP from them) averaged over the physics steps of the control tick (an anti-alias
  /// box filter of the sensor boards) instead of the last physics step. Measured: the command changes once
  /// per tick, each change excites a transient of the servos and the contacts that is sampled at the same
  /// phase every tick, so the last-step ZMP is biased: open loop, initial double support, the planned ZMP
  /// goes to -0.01 m, the tick average follows it (-0.008..-0.011) but the last sample reads +0.02..+0.05 m
  /// (run /tmp/a4, t 1.1-1.3 s). The ZMP-CoM controller feeds this ZMP back (eq. 13).
  bool ft_tick_average = true;
  /// Position servo reference ramped linearly over the tick from the previous s_des to the new one (the
  /// reference interpolation of the joint boards) instead of a step every control tick.
  bool position_interpolation = true;
  /// How a non-foot link touching the floor is detected (fall_on_body_contact). "distance": the description's
  /// collision geoms are left out of MuJoCo's collision detection (the broadphase then has the two foot boxes
  /// and the floor) and each physics step tests them against the floor at the same positions MuJoCo's contacts
  /// come from: a geom whose bounding sphere reaches the floor is measured by mj_geomDistance, a distance below
  /// the pair's margin is a touch. "contacts": they stay in MuJoCo's collision and a touch is a MuJoCo contact
  /// (which also pushes back for the one step before the episode ends). Measured (issue 13, `dcmwalk bench loop
  /// --profile 1`): these geoms were never in contact in the 10 m walks of the four architectures, seeds 0-1.
  std::string body_contact_check = "distance";
  /// MuJoCo's sensors (the IMU's gyro and accelerometer) computed at every physics step; else only where they
  /// are sampled: the accelerometer at the tick's last step, the gyro at the end of the tick. Sensors do not
  /// act on the dynamics, so both give the same physics (bit-identical log.csv); off saves the accelerometer's
  /// extra dynamics pass (mj_rnePostConstraint) on the other steps.
  bool sensors_every_step = false;
  /// The compiled model read from the model cache (sim/model_cache.hpp: the same model, bit-identical physics;
  /// measured for iCub: 0.6 s -> 0.1 s of CPU to build the plant) instead of compiled from the description.
  bool model_cache = true;

  template <class V>
  void visit(V& v) {
    v.num("physics_dt", physics_dt, "s", open(0.0, 0.1), "Physics time step");
    v.num("control_dt", control_dt, "s", open(0.0, 1.0), "Controller period (integer multiple of physics_dt)");
    v.choice("profile", profile, {"ideal", "nominal", "harsh"}, "Realism profile (noise, bias, delay, masses)");
    v.num("floor_friction", floor_friction, "-", gt(0.0), "Floor sliding friction coefficient (nominal)");
    v.num("torsional_friction", torsional_friction, "m", closed(0.0, 0.1),
          "Torsional friction of the feet contacts per newton of normal force (0: point contacts, condim 3)");
    v.num("position_kp", position_kp, "N m/rad", ge(0.0), "Position servo P gain (default for every joint)");
    v.num("position_ki", position_ki, "N m/(rad s)", ge(0.0), "Position servo I gain (default)");
    v.num("position_kd", position_kd, "N m s/rad", ge(0.0), "Position servo D gain (default)");
    v.num("velocity_kp", velocity_kp, "N m s/rad", ge(0.0), "Velocity servo P gain (default)");
    v.num("velocity_ki", velocity_ki, "N m/rad", ge(0.0), "Velocity servo I gain (default)");
    v.num("foot_box_height", foot_box_height, "m", gt(0.0), "Thickness of the foot collision box");
    v.num("contact_on_force", contact_on_force, "N", gt(0.0), "Contact hysteresis: on above this normal force");
    v.num("contact_off_force", contact_off_force, "N", ge(0.0), "Contact hysteresis: off below this normal force");
    v.num("fall_height_drop", fall_height_drop, "m", gt(0.0), "Base height loss that counts as a fall");
    v.num("fall_tilt_deg", fall_tilt_deg, "deg", open(0.0, 180.0), "Base tilt that counts as a fall");
    v.flag("fall_on_body_contact", fall_on_body_contact, "Non-foot link touching the floor counts as a fall");
    v.flag("load_meshes", load_meshes, "Load the description's meshes (visual only) when found");
    v.choice("mesh_shapes", mesh_shapes, {"auto", "full", "hulls"},
             "Meshes as decoded (full) or as their convex hulls (hulls; auto: hulls unless a replay is saved)");
    v.choice("contact_cone", contact_cone, {"elliptic", "pyramidal"}, "Friction cone of the contacts");
    v.num("contact_impratio", contact_impratio, "-", closed(1.0, 1000.0),
          "Frictional/normal impedance ratio of the contacts (higher: feet slip less)");
    v.num("noslip_iterations", noslip_iterations, "-", closed(0, 100), "No-slip solver iterations (0: off)");
    v.num("contact_timeconst", contact_timeconst, "s", closed(0.002, 0.5),
          "Time constant of the feet contacts (larger: softer soles)");
    v.num("contact_dampratio", contact_dampratio, "-", closed(0.1, 10.0), "Damping ratio of the feet contacts");
    v.flag("ft_tick_average", ft_tick_average, "F/T wrenches averaged over the control tick (else last physics step)");
    v.flag("position_interpolation", position_interpolation,
           "Position reference ramped over the tick from the previous one (else held)");
    v.choice("body_contact_check", body_contact_check, {"distance", "contacts"},
             "Body-on-floor fall test: own distance test of the description's collision geoms (distance) or "
             "MuJoCo contacts (contacts)");
    v.flag("sensors_every_step", sensors_every_step,
           "MuJoCo's IMU sensors computed every physics step (else only at the steps they are sampled)");
    v.flag("model_cache", model_cache,
           "Compiled model read from the cache directory (DCMWALK_MODEL_CACHE, default ~/.cache/dcmwalk/mujoco) "
           "when the description, parameters and assets are unchanged");
  }

  /// Number of physics steps per control tick (valid after check()).
  int substeps() const { return static_cast<int>(std::lround(control_dt / physics_dt)); }

  void check() const {
    const double r = control_dt / physics_dt;
    if (std::lround(r) < 1 || std::abs(r - std::round(r)) > 1e-9 * std::max(1.0, r))
      throw ConfigError(expectedGot("sim.control_dt", "an integer multiple of sim.physics_dt = " +
                                                          std::to_string(physics_dt) + " s",
                                    control_dt));
    if (contact_off_force >= contact_on_force)
      throw ConfigError(expectedGot("sim.contact_off_force", "< sim.contact_on_force = " +
                                                                 std::to_string(contact_on_force) + " N",
                                    contact_off_force));
  }
};

}  // namespace dcmwalk::sim
