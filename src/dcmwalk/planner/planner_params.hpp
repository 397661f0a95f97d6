// Parameters and inputs of the trajectory-optimization layer (paper Sec. III-A): unicycle footstep planner
// (after Dafarra et al. 2018), cubic-spline feet trajectories, DCM trajectory (eqs. 4-6 plus the cubic
// double-support blend of Englsberger 2014) and the LIP CoM reference (eq. 3).
//
// Units: SI (m, s, rad) except the fields ending in _deg. Frames: W world (z up, flat ground), L/R soles.
// Time convention: a "step duration" T_k is the time between two consecutive touchdowns; it is split into a
// double support of double_support_ratio * T_k (right after the previous touchdown) and a swing of
// (1 - double_support_ratio) * T_k.
// "Step length" is the distance between the two feet (swing foot at touchdown vs. stance foot), as in the
// unicycle planner of Dafarra et al.: it is at least the feet width, hence step_length_max > step_width_nominal.
// A step is "backward" when the swing foot lands behind the stance foot (negative x in the stance sole frame);
// backward steps have their own, shorter, length limit and the backward unicycle speed its own bound.
// Yaws [rad] are unwrapped: the planner's footstep yaws follow the unicycle heading continuously (they may leave
// (-pi, pi]), and every yaw difference it checks or interpolates is wrapped to (-pi, pi].
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::model {
struct RobotConfig;
}

namespace dcmwalk::planner {

/// Config section "planner".
struct PlannerParams {
  // LIP
  double com_height = 0.53;  ///< z0 [m], constant CoM height above the ground (omega = sqrt(g / z0))
  double gravity = 9.81;     ///< g [m/s^2]
  /// [m] the CoM heights the robot walks at (its robot file; by default no bound): com_height outside is refused
  double com_height_min = 0.05;
  double com_height_max = 3.0;
  /// the gait limits the robot walks with (its robot file, which says what was measured; by default none): a
  /// swing_height above swing_height_max, a double_support_ratio above double_support_ratio_max and a
  /// step_duration_min below step_duration_shortest are refused
  double swing_height_max = 0.5;          ///< [m]
  double double_support_ratio_max = 1.0;  ///< [-]
  double step_duration_shortest = 0.1;    ///< [s]
  /// [m/s] peak vertical CoM speed of the controller's minimum-jerk move from the height the robot stands at to
  /// com_height, before the first step (controller/com_height_transition.hpp); 0: the reference jumps.
  double com_height_speed = 0.05;
  // Unicycle and its person-following controller
  double unicycle_ref_distance = 0.10;  ///< D [m], reference point placed D ahead of the unicycle
  double unicycle_gain = 5.0;           ///< K [1/s], gain of the reference-point tracking
  double unicycle_dt = 0.01;            ///< [s] integration step = resolution of the impact times
  double nominal_speed = 0.15;          ///< [m/s] forward speed used in goal mode
  double nominal_yaw_rate = 0.3;        ///< [rad/s] yaw rate used in goal mode
  double speed_ramp_time = 0.0;  ///< [s] rise and fall of a velocity command's reference (speed_ramp.hpp); 0: off
  // Footstep constraints
  double step_length_max = 0.20;     ///< [m] max distance between the feet at touchdown
  // Backward steps of a slow walk: 0.18 m between the feet = 8.2 cm behind the stance foot at the nominal width.
  double step_length_backward_max = 0.18;  ///< [m] max distance between the feet after a backward step
  double backward_speed_max = 0.10;        ///< [m/s] max backward speed |v| of the unicycle (v < 0)
  double step_width_min = 0.14;      ///< [m] min lateral distance of the feet (in the stance sole frame)
  double step_width_nominal = 0.16;  ///< [m] lateral distance of the feet from the unicycle path (+-w/2)
  double step_yaw_max_deg = 15.0;    ///< [deg] max yaw difference between the two feet
  double step_duration_min = 0.55;   ///< T_min [s] touchdown to touchdown
  double step_duration_max = 0.75;   ///< T_max [s]
  double step_duration_nominal = 0.65;  ///< [s] preferred step duration (cost on time)
  double double_support_ratio = 0.30;   ///< fraction of a step spent in double support
  double cost_weight_time = 1.0;        ///< weight of ((T - T_nom) / T_nom)^2
  double cost_weight_position = 1.0;    ///< weight of ((L_max - L) / L_max)^2 (prefers long steps)
  // Swing
  double swing_height = 0.02;      ///< [m] apex height of the swing foot above the ground
  double swing_apex_ratio = 0.5;   ///< apex time as a fraction of the swing duration
  double landing_velocity = 0.0;   ///< [m/s] downward sole speed at touchdown (>= 0)
  double swing_horizontal_ratio = 0.8;  ///< fraction of the swing over which x, y, yaw move (then straight down)
  /// time law of the swing foot's horizontal motion (x, y, yaw) over its swing_horizontal_ratio of the swing:
  /// "cubic" h(u) = 3u^2 - 2u^3 (zero velocity at both ends; the acceleration jumps to 6 d / Th^2 at lift-off and
  /// from -6 d / Th^2 to zero where the horizontal motion ends, at touchdown only when swing_horizontal_ratio = 1),
  /// "quintic" h(u) = 10u^3 - 15u^4 + 6u^5 (zero velocity and acceleration at both ends, peak 5.77 d / Th^2 at
  /// u = 0.21 and 0.79). The swing leg's inertial force on the stance foot
  /// then rises from zero after lift-off instead of stepping to its peak while the new stance foot takes weight.
  /// A retargeted swing (step adjustment) keeps its own cubic law (evalRetargeted).
  std::string swing_profile = "cubic";
  /// toe-down pitch of the rising swing foot: the toe stays (1 - ratio) of the sole's height above the ground
  /// (walking_plan.cpp swingPitch; relieves the trailing ankle's dorsiflexion at lift-off); 0: flat swing foot
  /// (the default; the position-controlled architecture presets set 0.5)
  double swing_pitch_ratio = 0.0;
  // Start and stop
  double initial_double_support_duration = 1.0;  ///< [s] from rest to the first lift-off
  double final_double_support_duration = 1.0;    ///< [s] from the last touchdown to rest

  template <class V>
  void visit(V& v) {
    v.num("com_height", com_height, "m", open(0.05, 3.0), "Constant CoM height z0 of the LIP (eq. 1)");
    v.num("com_height_speed", com_height_speed, "m/s", closed(0.0, 1.0),
          "Peak vertical CoM speed of the minimum-jerk move, while standing before the first step, from the "
          "height the robot starts at (its home posture) to com_height; 0: none (the CoM reference jumps)");
    v.num("com_height_min", com_height_min, "m", open(0.0, 3.0),
          "Lowest CoM height the robot walks at (set by its robot file, as measured by `dcmwalk robustness`); "
          "a lower com_height is refused");
    v.num("com_height_max", com_height_max, "m", leftOpen(0.0, 3.0),
          "Highest CoM height the robot walks at (set by its robot file); a higher com_height is refused");
    v.num("swing_height_max", swing_height_max, "m", closed(0.0, 0.5),
          "Highest swing apex the robot walks with (set by its robot file, as measured by `dcmwalk robustness`); "
          "a higher swing_height is refused");
    v.num("double_support_ratio_max", double_support_ratio_max, "", leftOpen(0.0, 1.0),
          "Highest double-support fraction the robot walks with (set by its robot file); a higher "
          "double_support_ratio is refused");
    v.num("step_duration_shortest", step_duration_shortest, "s", closed(0.1, 10.0),
          "Shortest step the robot walks with (set by its robot file); a lower step_duration_min is refused");
    v.num("gravity", gravity, "m/s^2", open(0.0, 100.0), "Gravity g; omega = sqrt(g / z0)");
    v.num("unicycle_ref_distance", unicycle_ref_distance, "m", open(0.0, 2.0),
          "Distance D ahead of the unicycle of the point that follows the reference (person following)");
    v.num("unicycle_gain", unicycle_gain, "1/s", open(0.0, 1000.0), "Gain K of the reference-point tracking");
    v.num("unicycle_dt", unicycle_dt, "s", closed(1e-4, 0.05), "Unicycle integration step = impact-time grid");
    v.num("nominal_speed", nominal_speed, "m/s", open(0.0, 2.0), "Forward speed of the unicycle in goal mode");
    v.num("nominal_yaw_rate", nominal_yaw_rate, "rad/s", open(0.0, 3.0), "Yaw rate of the unicycle in goal mode");
    v.num("speed_ramp_time", speed_ramp_time, "s", closed(0.0, 20.0),
          "Velocity commands: the reference speed and yaw rate rise linearly from rest over this time (a walk "
          "from rest) and fall to rest over it at the command's end, keeping its distance and turn "
          "(planner/speed_ramp.hpp); 0: the command's speed at once");
    v.num("step_length_max", step_length_max, "m", open(0.0, 1.0), "Max distance between the feet at touchdown");
    v.num("step_length_backward_max", step_length_backward_max, "m", open(0.0, 1.0),
          "Max distance between the feet at the touchdown of a backward step (swing foot behind the stance foot)");
    v.num("backward_speed_max", backward_speed_max, "m/s", closed(0.0, 1.0),
          "Max backward speed of the unicycle (velocity command v < 0); 0 refuses backward walking");
    v.num("step_width_min", step_width_min, "m", open(0.0, 1.0),
          "Min lateral distance of the swing foot in the stance sole frame");
    v.num("step_width_nominal", step_width_nominal, "m", open(0.0, 1.0),
          "Feet placed at +-width/2 laterally from the unicycle path");
    v.num("step_yaw_max_deg", step_yaw_max_deg, "deg", open(0.0, 90.0), "Max yaw difference between the feet");
    v.num("step_duration_min", step_duration_min, "s", open(0.1, 10.0), "Min time between touchdowns");
    v.num("step_duration_max", step_duration_max, "s", open(0.1, 10.0), "Max time between touchdowns");
    v.num("step_duration_nominal", step_duration_nominal, "s", open(0.1, 10.0), "Preferred step duration");
    v.num("double_support_ratio", double_support_ratio, "", open(0.0, 1.0),
          "Fraction of each step duration spent in double support");
    v.num("cost_weight_time", cost_weight_time, "", ge(0.0), "Cost weight on the step-duration error");
    v.num("cost_weight_position", cost_weight_position, "", ge(0.0), "Cost weight on the step-length shortfall");
    v.num("swing_height", swing_height, "m", closed(0.0, 0.5), "Apex height of the swing foot");
    v.num("swing_apex_ratio", swing_apex_ratio, "", open(0.0, 1.0), "Apex time as a fraction of the swing");
    v.num("landing_velocity", landing_velocity, "m/s", closed(0.0, 2.0), "Downward sole speed at touchdown");
    v.num("swing_horizontal_ratio", swing_horizontal_ratio, "", leftOpen(0.1, 1.0),
          "Fraction of the swing over which the foot moves horizontally; it then comes straight down");
    v.choice("swing_profile", swing_profile, {"cubic", "quintic"},
             "Time law of the swing foot's horizontal motion: cubic (acceleration steps at lift-off and touchdown) "
             "or quintic (zero acceleration at both ends)");
    v.num("swing_pitch_ratio", swing_pitch_ratio, "", closed(0.0, 0.9),
          "Toe-down pitch of the swing foot while it rises: the toe keeps (1 - ratio) of the sole's height above "
          "the ground, flat again halfway down (relieves the trailing ankle at lift-off); 0: a flat swing foot");
    v.num("initial_double_support_duration", initial_double_support_duration, "s", closed(0.1, 20.0),
          "Double support from rest to the first lift-off");
    v.num("final_double_support_duration", final_double_support_duration, "s", closed(0.1, 20.0),
          "Double support from the last touchdown to rest");
  }
  /// Cross-field conditions; throws ConfigError naming the fields.
  void check() const;

  double omega() const { return std::sqrt(gravity / com_height); }
  double stepYawMax() const { return step_yaw_max_deg * M_PI / 180.0; }
  /// Highest straight-walking speed the footstep limits allow: sqrt(L_max^2 - w^2) / T_min [m/s].
  double maxSpeed() const;
  /// Same for backward steps: sqrt(L_back_max^2 - w^2) / T_min [m/s] (an upper bound for backward_speed_max).
  double maxBackwardStepSpeed() const;
  /// Whether the footstep planner can place the steps of a velocity command (forward speed v [m/s], yaw rate
  /// w [rad/s]) once it turns steadily. The unicycle then runs on a circle of radius R = |v| / |w| and every
  /// foot sits w_n / 2 (w_n = step_width_nominal) to its side; a step of duration T turns by a = |w| T. In the
  /// stance sole's frame the swing foot lands (R +- w_n / 2) sin a ahead and
  ///   (w_n / 2)(1 + cos a) -+ R (1 - cos a)
  /// to the side (upper signs: the foot on the outside of the turn, whose side distance shrinks), both at the
  /// distance L^2 = (R + w_n / 2)^2 sin^2 a + ((w_n / 2)(1 + cos a) - R (1 - cos a))^2 (the two are equal). The
  /// planner's limits (a <= step_yaw_max, side >= step_width_min, L <= step_length_max, or
  /// step_length_backward_max for a foot landing behind) get harder as T grows (the turn grows, the side distance
  /// shrinks, and the length grows but when turning almost in place, where it stays below 2 (w_n / 2) = w_n), so
  /// the steps can be placed iff they hold at the shortest step the planner tries, T = step_duration_min rounded
  /// up to unicycle_dt (test_turn_limit.cpp checks it against the planner on iCub's and Talos's gaits). For
  /// w -> 0 the conditions become maxSpeed()'s. Not checked: the start from rest (the first step from the
  /// standing feet), which the planner itself checks.
  bool turnAdmissible(double v, double w) const;
  /// The largest |yaw rate| [rad/s] turnAdmissible() admits at forward speed v [m/s] (bisection to 1e-6 rad/s,
  /// at most step_yaw_max / step_duration_min; 0 if even walking straight at v is not admissible).
  double maxYawRate(double v) const;
};

/// Foot rectangle in the sole frame (same convention as model::RobotConfig): length along x, width along y,
/// centred at (offset_x, +offset_y) for the left sole and (offset_x, -offset_y) for the right one. [m]
struct FootGeometry {
  double length = 0.16;
  double width = 0.072;
  double offset_x = 0.0265;
  double offset_y = 0.0;
};

enum class Foot : int { Left = 0, Right = 1 };
inline Foot other(Foot f) { return f == Foot::Left ? Foot::Right : Foot::Left; }
inline const char* footName(Foot f) { return f == Foot::Left ? "left" : "right"; }

/// The sole rectangle of one foot in its sole coordinates [m], (lo, hi) corners. The one sole rectangle: the foot
/// CoP control, the capture bound and the estimator's "CoP at the sole edge" all take it from soleBox().
struct SoleBox {
  Eigen::Vector2d lo, hi;
  Eigen::Vector2d centre() const { return 0.5 * (lo + hi); }
  Eigen::Vector2d clamp(const Eigen::Vector2d& p) const { return p.cwiseMax(lo).cwiseMin(hi); }
  /// Whether p lies in the box, its boundary included.
  bool contains(const Eigen::Vector2d& p) const {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  }
};
/// Foot f's sole rectangle shrunk by margin [m] on every side (never below its centre point).
SoleBox soleBox(const FootGeometry& g, Foot f, double margin);

/// Pose of a sole flat on the ground: W_p (3) [m] and yaw about W z [rad].
struct FootPose {
  Eigen::Vector3d W_p = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

/// The centre of foot f's sole rectangle in W (x, y) [m] with its sole at `pose`.
Eigen::Vector2d soleCentre(const FootGeometry& g, Foot f, const FootPose& pose);

/// Yaw halfway between a and b along the shorter arc [rad]: a + wrap(b - a) / 2 (within pi/2 of a, continuous
/// in a and b as long as they stay less than pi apart). The mean of two feet yaws; never (a + b) / 2, which is off
/// by pi when a and b straddle +-pi.
inline double midYaw(double a, double b) { return a + 0.5 * std::remainder(b - a, 2.0 * M_PI); }

/// A walking request. Velocity mode: unicycle forward speed v [m/s] (v < 0 walks backward, |v| <=
/// planner.backward_speed_max), yaw rate [rad/s] for `duration` [s].
/// Goal mode: reach the pose (x, y, yaw) [m, m, rad] of the unicycle (middle of the feet) in W.
struct WalkCommand {
  enum class Mode { Velocity, Goal } mode = Mode::Velocity;
  double v = 0.0, yaw_rate = 0.0, duration = 0.0;
  double goal_x = 0.0, goal_y = 0.0, goal_yaw = 0.0;
  static WalkCommand velocity(double v, double yaw_rate, double duration) {
    WalkCommand c;
    c.mode = Mode::Velocity;
    c.v = v;
    c.yaw_rate = yaw_rate;
    c.duration = duration;
    return c;
  }
  static WalkCommand goal(double x, double y, double yaw) {
    WalkCommand c;
    c.mode = Mode::Goal;
    c.goal_x = x;
    c.goal_y = y;
    c.goal_yaw = yaw;
    return c;
  }
};

/// The foot rectangle of a robot file (foot_length, foot_width, foot_offset_x, foot_offset_y).
FootGeometry footGeometryOf(const model::RobotConfig& robot);

/// Throws ConfigError for a bad foot geometry (field names "foot.length" ...).
void checkFootGeometry(const FootGeometry& g);

}  // namespace dcmwalk::planner
