// Walking plan of the trajectory-optimization layer (paper Sec. III-A): footsteps, feet, DCM, ZMP and CoM.
//
// Phases (plan time t [s], t = 0 at the start): initial double support [0, t_lift_1], then for each footstep k
// single support [t_lift_k, t_td_k] and double support [t_td_k, t_lift_k+1], final double support ending at rest.
//
// DCM xi (2) [m] in W, omega = sqrt(g / z0):
//  - single support k: eq. (6)  xi(t) = r_k + exp(omega (t - t_k^eos)) (xi_k^eos - r_k), r_k the centre of the
//    stance foot rectangle (sole frame offset (offset_x, +-offset_y)); xi_k^eos from the backward recursion
//    eq. (5) with xi_N^eos = the middle of the final feet. The virtual step k of eqs. (4-6) spans from the middle
//    of the double support before it to the middle of the one after it.
//  - double support: a cubic a3 t^3 + ... + a0 matching xi and xi_dot of the neighbouring phases at both ends
//    (C1), so r_zmp = xi - xi_dot / omega (eq. 2) is continuous. The initial one starts at rest at the middle
//    of the feet (xi_dot = 0), the final one ends at rest at the middle of the final feet.
//  - after the final double support: constant (rest); the plan lasts until the CoM has settled on it.
// CoM: com_dot = -omega (com - xi) (first row of eq. 3), solved in closed form per phase (exponential
// particular solution in single support, polynomial one in double support), constant height z0 above the
// ground; W_v_com = -omega (com - xi).
// Yaws: the plan unwraps the feet yaws (each foot's yaw is continuous in t and the two stay within pi of each
// other, so footstep yaw differences are plain differences); heading = midYaw(yaw_left, yaw_right).
// Feet: in contact a foot pose is exactly constant; in swing x, y, yaw follow cubics with zero end velocities
// and z a C1 two-piece cubic spline with apex swing_height at swing_apex_ratio of the swing and a downward
// landing_velocity at touchdown.
// Support polygon: stance rectangle in single support, convex hull of both rectangles in double support,
// counter-clockwise.
#pragma once

#include <array>
#include <limits>
#include <vector>

#include "dcmwalk/planner/footstep_planner.hpp"
#include "dcmwalk/planner/polygon.hpp"
#include "dcmwalk/planner/planner_params.hpp"

namespace dcmwalk::planner {

enum class Phase : int { DoubleSupport = 0, LeftStance = 1, RightStance = 2 };

/// Convex polygon in the ground plane of W, counter-clockwise, at most 8 vertices (no heap).
struct SupportPolygon {
  static constexpr int kMax = 8;
  std::array<Eigen::Vector2d, kMax> W_v;  ///< vertices [m]
  int n = 0;
  /// Its H-representation A r <= b (rows [0, n), unit outward normals; the rest zero), from the vertices as they
  /// are (counter-clockwise, convex by construction: no validation, no allocation).
  HalfPlanes halfPlanes() const;
  /// Signed distance of r to the boundary, > 0 inside [m].
  double margin(const Eigen::Vector2d& r) const;
  /// Convex hull of the first n (<= 8) points, counter-clockwise, collinear points dropped.
  static SupportPolygon convexHull(const std::array<Eigen::Vector2d, kMax>& pts, int n);
};

struct FootSample {
  Eigen::Vector3d W_p;      ///< sole origin [m]
  Eigen::Matrix3d W_R;      ///< sole orientation = rotZ(yaw)
  double yaw = 0.0;         ///< sole yaw [rad], unwrapped: continuous in t over the whole plan
  Eigen::Vector3d W_v;      ///< linear velocity of the sole origin [m/s]
  Eigen::Vector3d W_omega;  ///< angular velocity [rad/s]
  bool in_contact = true;
};

struct PlanSample {
  double t = 0.0;            ///< plan time [s] (clamped)
  Eigen::Vector2d W_xi;      ///< DCM [m]
  Eigen::Vector2d W_xi_dot;  ///< DCM velocity [m/s]
  Eigen::Vector2d W_zmp;     ///< ZMP reference xi - xi_dot / omega [m]
  Eigen::Vector3d W_p_com;   ///< CoM [m]
  Eigen::Vector3d W_v_com;   ///< CoM velocity [m/s]
  std::array<FootSample, 2> feet;  ///< [0] left, [1] right
  /// Heading of the walk [rad]: midYaw of the two feet yaws, unwrapped (continuous in t, may leave (-pi, pi]).
  /// The yaw reference of the torso / base; use it (or rotZ(heading)) instead of averaging yawOf() of the feet
  /// rotations, which flips by pi when the feet straddle +-pi.
  double heading = 0.0;
  double heading_rate = 0.0;  ///< d heading / dt [rad/s]
  SupportPolygon support;
  Phase phase = Phase::DoubleSupport;
  int step_index = 0;  ///< footstep in swing (single support), or the next footstep to execute (double support)
};

/// Start of a plan: feet on the ground, DCM and CoM state, an optional swing in progress (from replan).
struct PlanStart {
  FootPose left, right;         ///< current poses (for a foot in swing: its lift-off pose)
  Eigen::Vector2d W_xi, W_xi_dot;
  Eigen::Vector3d W_p_com;
  bool has_swing = false;       ///< a footstep in progress, kept: lands at swing.t_touchdown > 0
  Footstep swing;
  int next_swing = -1;          ///< the foot of the first new step (-1: chosen from the command)
  double first_ds_duration = 1.0;  ///< [s] double support before the first new lift-off (with a kept swing: min of it)
  /// [s] double support from the last touchdown to rest (NaN: planner.final_double_support_duration)
  double final_ds_duration = std::numeric_limits<double>::quiet_NaN();
  bool from_rest = false;       ///< planWalk: a walk from rest (a velocity command's speed ramp rises, speed_ramp.hpp)
  /// Step adjustment (adjustStep): the ZMP of the kept swing's single support [m] (NaN: the stance rectangle
  /// centre), and the swing foot retargeted in flight from its pose and velocity at plan time 0.
  Eigen::Vector2d W_zmp_swing = Eigen::Vector2d::Constant(NAN);
  /// Standing recovery (recoverySteps with RecoveryStep::hold_zmp): the ZMP held at W_zmp_ds through the first
  /// double support and at W_zmp_swing through the first single support, the DCM forward from the current state
  /// (exponential) instead of the backward recursion's (NaN: off).
  Eigen::Vector2d W_zmp_ds = Eigen::Vector2d::Constant(NAN);
  bool retarget = false;
  Eigen::Vector3d swing_W_p = Eigen::Vector3d::Zero(), swing_W_v = Eigen::Vector3d::Zero();  ///< [m], [m/s]
  double swing_yaw = 0.0, swing_yaw_rate = 0.0;  ///< [rad], [rad/s]
};

struct StepAdjustment;
struct RecoveryStep;

class WalkingPlan {
 public:
  double duration() const { return t_end_; }
  double omega() const { return omega_; }
  /// Everything at t (clamped to [0, duration]). No heap allocation.
  void sample(double t, PlanSample& out) const;
  /// DCM and its velocity at t (clamped) [m], [m/s]; cheap (binary search + closed form).
  void dcmAt(double t, Eigen::Vector2d& W_xi, Eigen::Vector2d& W_xi_dot) const;
  /// Support polygon at t (clamped).
  void supportAt(double t, SupportPolygon& polygon) const;
  /// Footsteps in plan time (t_liftoff, t_touchdown); after replan the kept swing is first (t_liftoff < 0).
  const std::vector<Footstep>& footsteps() const { return steps_; }
  /// Phase boundaries: phaseStart(i) for i in [0, numPhases()]; the last one is the time the DCM comes to rest
  /// (end of the final double support); duration() adds the CoM settling (CoM within 1e-6 m of the DCM).
  int numPhases() const { return static_cast<int>(segs_.size()) - 1; }  // the last segment is the rest one
  double phaseStart(int i) const { return segs_[i].t0; }
  Phase phaseKind(int i) const { return segs_[i].phase; }
  const PlannerParams& params() const { return params_; }
  const FootGeometry& foot() const { return geom_; }
  /// Centre of the rectangle of a foot at `pose` [m] (ZMP of its single support).
  Eigen::Vector2d rectangleCentre(Foot f, const FootPose& pose) const;

  /// Moves the whole plan (footsteps, feet, DCM, ZMP, CoM, support polygons) by the rigid motion of the ground
  /// plane x' = R(yaw) x + W_t (z unchanged, yaws + yaw, times unchanged): the plan the same walk would have from
  /// a start pose moved that way (planWalk commutes with it). Used to re-anchor the remaining plan on a measured
  /// stance foot (WalkingController, estimation.anchor = reanchor). No heap allocation.
  void moveRigidly(const Eigen::Vector2d& W_t, double yaw);

  /// Builds a plan (the footsteps from planFootsteps). Throws ConfigError / PlanError.
  static WalkingPlan build(const PlannerParams& p, const FootGeometry& g, const PlanStart& start,
                           const WalkCommand& c);
  /// The same from given footsteps (after the kept swing), in planFootsteps' convention: t_touchdown is
  /// cumulative (each step lasts t_touchdown - the previous one, the first counted from 0); ends at rest.
  static WalkingPlan buildFromSteps(const PlannerParams& p, const FootGeometry& g, const PlanStart& start,
                                    const std::vector<Footstep>& steps);

 private:
  struct Segment {
    double t0 = 0.0, t1 = 0.0;
    int kind = 0;  // 0 exponential, 1 cubic, 2 constant
    Eigen::Vector2d z, c;  // exponential: xi = z + c exp(omega (t - t0))
    Eigen::Matrix<double, 2, 4> a;  // cubic: xi = a0 + a1 s + a2 s^2 + a3 s^3, s = t - t0
    Eigen::Vector2d h;     // CoM: com = xp(t) + h exp(-omega (t - t0))
    Phase phase = Phase::DoubleSupport;
    int step = 0;
    SupportPolygon support;
  };
  struct Swing {
    double t0, t1;
    FootPose from, to;
    // Retargeted in flight (step adjustment): from the state (p0, v0, yaw0, yaw_rate0) at ts to `to` at t1.
    bool retarget = false;
    double ts = 0.0;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero(), v0 = Eigen::Vector3d::Zero();
    double yaw0 = 0.0, yaw_rate0 = 0.0;
  };
  int segmentAt(double t) const;
  void evalDcm(const Segment& s, double t, Eigen::Vector2d& xi, Eigen::Vector2d& xid) const;
  void evalComXp(const Segment& s, double t, Eigen::Vector2d& xp) const;
  void evalFoot(int f, double t, FootSample& out) const;
  void evalRetargeted(const Swing& s, double t, FootSample& out) const;

  PlannerParams params_;
  FootGeometry geom_;
  double omega_ = 1.0, t_end_ = 0.0, z_com_ = 0.0;
  bool quintic_swing_ = false;  ///< params_.swing_profile == "quintic" (evalFoot)
  std::vector<Segment> segs_;
  std::vector<Footstep> steps_;
  FootPose initial_[2];
  std::vector<Swing> swings_[2];
  friend WalkingPlan replan(const WalkingPlan&, double, const WalkCommand&);
  friend WalkingPlan adjustStep(const WalkingPlan&, double, const StepAdjustment&);
  friend WalkingPlan recoverySteps(const WalkingPlan&, double, const RecoveryStep&);
};

/// Plans a walk from both feet at rest (DCM and CoM over the middle of the foot rectangles).
WalkingPlan planWalk(const PlannerParams& p, const FootGeometry& g, const FootPose& W_left, const FootPose& W_right,
                     const WalkCommand& c);

/// A new plan starting from time t of `current` (new plan time 0 = current time t): same DCM, DCM velocity and
/// CoM at 0, same feet. Merge point: the new footsteps start after the next double support begins -- a swing in
/// progress at t is kept (it lands where and when planned); in double support the remaining double support
/// is kept (at least double_support_ratio * step_duration_min, or initial_double_support_duration when the
/// current plan was stopping / at rest; the same after a kept swing that ends the current walk). The foot of
/// the next planned footstep stays the next swing foot. The new command drives the unicycle from the middle of the feet.
WalkingPlan replan(const WalkingPlan& current, double t, const WalkCommand& c);

/// Step adjustment of the swing in progress at time t of `current` (simplified/step_adapter.hpp chooses it):
/// the swing foot lands at W_u (x, y; its planned yaw and height) after time_to_touchdown [s], retargeted from
/// its planned pose and velocity at t (no jump in the foot references); the DCM restarts from W_xi [m] (the
/// measured one) with the ZMP held at W_zmp [m] until the touchdown (eq. 1 of step_adapter.hpp), the CoM from
/// the current plan's. The later footsteps of `current` follow, moved by the same displacement W_u - planned,
/// with their step durations. New plan time 0 = t. Throws PlanError when t is not in single support.
struct StepAdjustment {
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero(), W_zmp = Eigen::Vector2d::Zero(), W_u = Eigen::Vector2d::Zero();
  double time_to_touchdown = 0.3;
};
WalkingPlan adjustStep(const WalkingPlan& current, double t, const StepAdjustment& a);

/// Recovery steps from double support at time t of `current`: `swing` lifts off after double_support [s] and
/// lands at W_u after swing_duration [s] (yaw kept), then the other foot comes beside it (the feet's current
/// relative pose) and the plan ends at rest. The DCM starts from W_xi (measured) with its velocity set so that
/// the ZMP reference starts at W_zmp [m] (inside the support polygon); the CoM from the current plan's.
struct RecoveryStep {
  Foot swing = Foot::Left;
  Eigen::Vector2d W_u = Eigen::Vector2d::Zero(), W_xi = Eigen::Vector2d::Zero(), W_zmp = Eigen::Vector2d::Zero();
  double double_support = 0.1, swing_duration = 0.4;
  double final_double_support = std::numeric_limits<double>::quiet_NaN();  ///< [s] (NaN: the planner's)
  Eigen::Vector2d W_com = Eigen::Vector2d::Constant(NAN);  ///< CoM the plan starts from (NaN: the current plan's)
  /// The ZMP held through the double support (W_zmp_ds) and the swing (W_zmp_swing) of the recovery step, the DCM
  /// run forward from W_xi (PlanStart::W_zmp_ds); NaN: the planner's DCM (the backward recursion, cubic double
  /// support).
  Eigen::Vector2d W_zmp_ds = Eigen::Vector2d::Constant(NAN), W_zmp_swing = Eigen::Vector2d::Constant(NAN);
  int steps = 2;  ///< 2: the other foot then beside the recovery foot; 1: the robot stands on the stride
};
WalkingPlan recoverySteps(const WalkingPlan& current, double t, const RecoveryStep& r);

}  // namespace dcmwalk::planner
