// Tip hold: standing, while the robot rocks on one foot's edge, the desired CoM is held (beyond the paper, whose
// LIP assumes flat feet, eq. 1; issue 11 "standing recovery").
//
// Why. A lateral push at the chest tips iCub about the outer edge of one foot as a rigid body: the other foot
// lifts (measured, mpc+position, nominal, 60 N for 0.2 s to the left, seed 0: the right foot's contact is lost
// 40 ms after the push starts and the feet roll 4 deg). While a foot pivots on its edge the ZMP is pinned there,
// the LIP (paper eq. 2) no longer describes the robot, and eq. 13's CoM command, which the edge contact cannot
// realize, turns the legs instead (the commanded CoM ran 7-11 cm from the measured one): the rocking grows
// (foot roll 4 -> 10 -> 22 deg) and the robot falls 1.9 s after a 12 N s push that left its estimated DCM
// 4.6 cm from the centre of the feet, inside the support polygon. The same push with layer 2 bypassed
// (scenario.feedforward_only: the IK holds the planned CoM, the robot a stiff block) rocks once and settles, up to
// 80 N (16 N s) laterally for both servo kinds; forward, where both feet tip together, the feedback is what
// saves the robot (feedforward only falls at 12 N s forward, the closed loop survives 11 N s).
//
// Law (per tick, dt [s]): with s_L, s_R the shares of the total normal force of the soles (sole z) in the
// estimator's wrenches (the F/T readings, or the sensor monitor's substitutes for a faulty sensor),
//   standing at rest and min(s_L, s_R) < trigger_share                   -> held;
//   held and min(s_L, s_R) >= release_share for release_time in a row     -> released (or no longer standing).
// Walking (off by default, walking_tilt_deg = 0), with theta the estimated base tilt (IMU, angle of the base z
// axis from the vertical; below 0.4 deg on a plain 2 m walk at 0.2 m/s):
//   theta > walking_tilt_deg -> held;   held and theta < walking_tilt_deg / 2 for walking_release_time -> released.
// While held, the controller feeds eq. 13 its references in place of the measured CoM and ZMP, so that
// com_dot* = x_dot_ref: the desired CoM keeps its offset from the reference and moves with the reference's
// velocity (standing: it stays where it was); the command is continuous at both ends and eq. 13 takes over
// again from where it was (its ZMP filter restarting from the reference). The DCM controller runs on. Fixed
// size, no heap allocation. Parameters: shares in [0, 0.5], trigger_share < release_share, times [s] >= 0.
//
// Measured (dcmwalk pushes' standing protocol, 0.2 s lateral push at 2 s, nominal, seeds 0 and 1, hold off -> on
// on one build): 15 N s (75 N) to the left and to the right is survived by all four architectures with the hold
// (one hold per run, no recovery step), and fell for mpc+position without it (60 N, seed 0, at 3.9 s). Walking,
// walking_tilt_deg = 1 or 2 (mpc+position, 3 N s in single support, left/right x seeds 0-1) saved 1 of 4 runs at
// 1 deg and none at 2: the stance foot's roll there is not a rigid rocking of the whole robot; it stays off.
#pragma once

#include <algorithm>
#include <string>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/common/params.hpp"

namespace dcmwalk::controller {

/// Config section "tip_hold".
struct TipHoldParams {
  bool enabled = true;
  double trigger_share = 0.05;  ///< a foot with less than this share of the total normal force: held
  double release_share = 0.25;  ///< both feet at least this share ...
  double release_time = 0.5;    ///< [s] ... for this long: released
  double walking_tilt_deg = 0.0;      ///< [deg] walking: held while the base tilts more than this (0: off)
  double walking_release_time = 0.1;  ///< [s] walking: released after the tilt stays below half of it this long
  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled,
           "Standing: hold the desired CoM while a foot is unloaded (the robot rocking on the other foot's edge)");
    v.num("trigger_share", trigger_share, "", closed(0.0, 0.5),
          "Hold when a foot carries less than this share of the total normal force, standing");
    v.num("release_share", release_share, "", closed(0.0, 0.5),
          "Release when both feet carry at least this share of the total normal force ...");
    v.num("release_time", release_time, "s", closed(0.0, 10.0), "... for this long");
    v.num("walking_tilt_deg", walking_tilt_deg, "deg", closed(0.0, 45.0),
          "Walking: hold while the estimated base tilt exceeds this (0: no hold while walking)");
    v.num("walking_release_time", walking_release_time, "s", closed(0.0, 10.0),
          "Walking: release after the base tilt stays below half of walking_tilt_deg this long");
  }
  /// trigger_share < release_share. Throws ConfigError naming both fields.
  void check() const {
    if (!(trigger_share < release_share))
      throw ConfigError("tip_hold.trigger_share: expected below tip_hold.release_share (" +
                        std::to_string(release_share) + "), got " + std::to_string(trigger_share));
  }
};

class TipHold {
 public:
  /// Validates (ConfigError naming "tip_hold.<field>").
  void initialize(const TipHoldParams& p) {
    validateParams(p, "tip_hold");
    p_ = p;
    reset();
  }
  void reset() {
    held_ = false;
    calm_ = 0.0;
    count_ = 0;
  }
  /// One tick: standing at rest, the soles' normal forces [N], the tick's period [s]. Returns whether the CoM is
  /// held this tick.
  bool update(bool standing, double fz_left, double fz_right, double tilt_rad, double dt) {
    if (!p_.enabled || standing != standing_) {
      held_ = false;
      calm_ = 0.0;
      standing_ = standing;
      if (!p_.enabled) return false;
    }
    if (!standing) return updateWalking(tilt_rad, dt);
    const double total = std::max(fz_left, 0.0) + std::max(fz_right, 0.0);
    const double share = total > 0.0 ? std::min(std::max(fz_left, 0.0), std::max(fz_right, 0.0)) / total : 0.0;
    return step(total > 0.0 && share < p_.trigger_share, share >= p_.release_share, p_.release_time, dt);
  }
  bool held() const { return held_; }
  /// Number of holds since reset().
  int count() const { return count_; }

 private:
  bool updateWalking(double tilt_rad, double dt) {
    const double on = p_.walking_tilt_deg * 3.14159265358979323846 / 180.0;
    if (!(on > 0.0)) return false;
    return step(tilt_rad > on, tilt_rad < 0.5 * on, p_.walking_release_time, dt);
  }
  /// Not held: held from a tick that triggers. Held: released once `calm` has held for release_time [s].
  bool step(bool trigger, bool calm, double release_time, double dt) {
    if (!held_) {
      if (trigger) {
        held_ = true;
        calm_ = 0.0;
        ++count_;
      }
      return held_;
    }
    calm_ = calm ? calm_ + dt : 0.0;
    if (calm_ + 1e-9 >= release_time) held_ = false;  // 1e-9: a sum of ticks reaches the time exactly
    return held_;
  }

  TipHoldParams p_;
  bool standing_ = true;
  bool held_ = false;
  double calm_ = 0.0;
  int count_ = 0;
};

}  // namespace dcmwalk::controller
