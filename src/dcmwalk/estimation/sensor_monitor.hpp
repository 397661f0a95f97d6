// Fault detection on the foot force/torque sensors (not in the paper; config section estimation.sensor_monitor).
//
// Each tick, for each foot F (left, right), its wrench reading w_F (f, tau in sole coordinates, f_z = w_F[2]) is
// checked against itself, against the joint encoders and against the contact that the plan and the kinematics say:
//   frozen              w_F is bitwise identical to the previous reading on frozen_ticks consecutive ticks while
//                       the foot is loaded (f_z >= min_normal_force) and the encoders changed (s differs from the
//                       previous tick's bitwise). A real sensor has noise, and a loaded foot of a robot that
//                       moves has a changing load: a reading that repeats exactly is a sensor that stuck. A robot
//                       that stands perfectly still (identical encoders, possible only without encoder noise) and a
//                       foot in the air (f_z about 0, noise-free in the ideal profile) never count.
//   loaded_in_swing     the plan says F is in swing, its sole is more than swing_height above the ground (the
//                       estimate, kinematics) and f_z >= swing_force: a load no foot in the air can carry.
//   unloaded_in_stance  the plan says F is in contact, its sole is on the ground (z < swing_height), it reads
//                       f_z < min_normal_force and both feet together read less than weight_share of the support
//                       force, on unloaded_ticks consecutive ticks: the support force has to be somewhere (a
//                       dropout that reads zero). The support force is m a_z, a_z the accelerometer's vertical
//                       proper acceleration (world z, low-passed at accelerometer_cutoff_hz; +g when still; the
//                       IMU's acceleration stands for the CoM's, the base's rotation adds its centripetal and
//                       tangential terms at the IMU), or the weight m g without an accelerometer: a robot that
//                       hops or bounces (both soles light, the accelerometer near free fall) is not a sensor
//                       fault, nor is a missing load that weight_share of the support force puts below
//                       min_normal_force. In double support an
//                       unloaded foot is normal while the other carries the weight; in single support the total
//                       is the stance foot's own reading. With reaction = estimate the test is not made while the
//                       other foot's sensor is faulty (the total is then unknown: a foot that lands late next to
//                       a dropped-out one is not a second fault).
// A dropout (unloaded_in_stance) ends at the first loaded reading. A frozen or loaded-in-swing sensor stays faulty
// until its reading has changed and been consistent (none of the three) on recover_ticks
// loaded consecutive ticks (a loaded reading that changes from tick to tick and passes the tests; the ticks of a
// foot in the air or unloaded count neither way, so a sensor that reads zero is not trusted again until it reads
// a load). What the estimator does with a faulty sensor is `reaction` (below: estimate, hold or report); the contact
// comes from the plan, as the controller always takes it. Measured (2 m at 0.2 m/s, nominal, seeds 0-1, four
// architectures, README fault table): with the previous session's settings (hold) 18 of the 64 F/T walks fell,
// with the estimate and the LIP's ZMP none.
// Parameters: frozen_ticks in [0, 1000] (0: the frozen test off), swing_height >= 0 [m] (0: both contact tests
// off), swing_force > 0 [N], weight_share in [0, 1], unloaded_ticks in [1, 1000], recover_ticks in [1, 10000].
// No allocation after
// initialize().
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "dcmwalk/common/params.hpp"
#include "dcmwalk/model/robot_model.hpp"

namespace dcmwalk::estimation {

struct SensorMonitorParams {
  bool enabled = true;  ///< false: no test runs, every reading is taken as it is (the behaviour before issue 12)
  /// What the estimator does with a faulty sensor: "hold" (its last good reading while the plan has the foot in
  /// contact, zero in swing; no tilt correction), "estimate" (in contact: its last good reading scaled to the
  /// normal force the other foot's reading leaves of the weight, see estimate() below; zero in swing; no tilt
  /// correction) or "report" (detected and reported only: the reading is used as it is). Measured (README fault
  /// table, 2 m at 0.2 m/s, nominal, seeds 0-1, the eight F/T faults at 4 s, four architectures, one build of
  /// aaa8ab9 + this change): estimate with single_support_zmp = lip and safe_stop (beside, 0.05 s; 0.1 s in the
  /// velocity presets) stops all 64 F/T walks safely; hold (report in the velocity presets, mpc+velocity without
  /// the stop) with the previous session's stop (velocity, 0.1 s) fell in 18.
  std::string reaction = "estimate";
  /// Consecutive bitwise-identical loaded readings that make a sensor frozen. 5 ticks (0.05 s at 100 Hz): with the
  /// nominal profile's F/T noise (0.5 N, 0.02 N m per sample) one repeat already has probability ~0.
  /// reaction = estimate, the faulty foot alone carrying the weight (the other foot unloaded): "cop" (the ZMP at
  /// the estimate's centre of pressure, i.e. its last good reading's), "none" (no measured ZMP: eq. 13 runs
  /// without ZMP feedback, zmp_com.hpp) or "lip" (the LIP's ZMP of the estimated CoM, paper eq. 2:
  /// r = x - x_ddot / omega^2, x_ddot the estimated CoM velocity's difference low-passed at lip_cutoff_hz).
  /// Measured as above (the 64 F/T walks): cop 2 falls (mpc+position, the lasting left faults, seed 0), none 0,
  /// lip 0; on an earlier tree (the stop then after 0.1 s with the velocity gait) none fell in 27 of the 64 and lip
  /// in 20, which is why lip is the default.
  std::string single_support_zmp = "lip";
  double lip_cutoff_hz = 5.0;  ///< [Hz] low-pass of the estimated CoM acceleration (single_support_zmp = lip)
  int frozen_ticks = 5;
  double swing_height = 0.02;   ///< [m] sole height above which a foot in swing cannot be loaded
  double swing_force = 30.0;    ///< [N] normal force that a foot in swing cannot read (iCub weighs ~320 N)
  /// Share of the weight below which both feet's readings together make an unloaded foot in contact a dropout:
  /// walking, the two readings add up to the weight give or take the CoM's vertical acceleration; a foot that
  /// carried half of it in double support and drops out leaves 0.5.
  double weight_share = 0.7;
  /// [Hz] low-pass of the accelerometer's vertical proper acceleration that gives the support force of the
  /// unloaded-in-stance test (0: the weight m g instead). Measured (Talos, instantaneous+velocity, 0.345 m/s for
  /// 10 s, nominal, seed 0, `dcmwalk robustness --robot talos`): with the weight, the robot's hop while stopping (both
  /// soles off the floor at 10.22-10.25 s, ground truth, the base tilting 8-11 deg) read as a right F/T dropout,
  /// the safe stop fired at 10.32 s and the robot fell at 11.91 s; with the monitor off it walked. With the
  /// accelerometer at 10 Hz (the one cutoff tried: a 16 ms time constant against the 30 ms hop, and the impacts'
  /// spikes smoothed) it walks, no sensor is flagged, and the default and long test_faults runs pass (121 walks).
  double accelerometer_cutoff_hz = 10.0;
  int unloaded_ticks = 3;       ///< consecutive unloaded ticks of a foot in contact that make a dropout
  /// Consecutive good loaded ticks after which a frozen (or loaded in swing) sensor is trusted again. Measured (2 m
  /// at 0.2 m/s, nominal, mpc+position, seed 0, the left F/T reading zero 0.5 s): when a dropout also waited
  /// these 10 ticks after the sensor came back, the walk diverged from then on and fell at 7.5 s (it walks when
  /// the load is trusted at once, as a dropout now is).
  int recover_ticks = 10;
  template <class V>
  void visit(V& v) {
    v.flag("enabled", enabled, "Check the foot F/T readings (frozen, loaded in swing, unloaded in stance)");
    v.choice("reaction", reaction, {"hold", "estimate", "report"},
             "A faulty F/T sensor: its last good reading in contact and zero in swing (hold), that reading scaled to "
             "the weight minus the other foot's load (estimate), or only reported");
    v.choice("single_support_zmp", single_support_zmp, {"cop", "none", "lip"},
             "reaction = estimate, only the faulty foot loaded: the ZMP at its last good centre of pressure (cop), "
             "no measured ZMP (none) or the LIP's ZMP of the estimated CoM (lip)");
    v.num("lip_cutoff_hz", lip_cutoff_hz, "Hz", gt(0.0),
          "single_support_zmp = lip: low-pass cutoff of the estimated CoM acceleration");
    v.num("frozen_ticks", frozen_ticks, "ticks", closed(0, 1000),
          "Consecutive bitwise-identical loaded readings that make a F/T sensor frozen (0 = that test off)");
    v.num("swing_height", swing_height, "m", ge(0.0),
          "Sole height above which a foot in swing cannot be loaded (0 = the contact tests off)");
    v.num("swing_force", swing_force, "N", gt(0.0), "Normal force a foot in swing cannot read");
    v.num("weight_share", weight_share, "-", closed(0.0, 1.0),
          "A foot in contact reading no load is a dropout when both feet read less than this share of the support "
          "force (m a_z from the accelerometer, else the weight)");
    v.num("accelerometer_cutoff_hz", accelerometer_cutoff_hz, "Hz", ge(0.0),
          "Low-pass of the accelerometer's vertical proper acceleration giving the support force of the dropout "
          "test (0: the weight m g)");
    v.num("unloaded_ticks", unloaded_ticks, "ticks", closed(1, 1000),
          "Consecutive ticks a foot in contact may read no load (both feet below weight_share) before its sensor "
          "counts as dropped out");
    v.num("recover_ticks", recover_ticks, "ticks", closed(1, 10000),
          "Consecutive good loaded readings after which a frozen (or loaded in swing) F/T sensor is trusted again "
          "(a dropout: at its first loaded reading)");
  }
};

enum class FtFault : std::uint8_t { none, frozen, loaded_in_swing, unloaded_in_stance };
/// "none", "frozen", "loaded in swing", "unloaded in stance" (static strings).
const char* ftFaultName(FtFault f);

/// What the contact should be, from the plan and the kinematics, for the tests above.
struct ContactExpectation {
  bool planned_swing[2] = {false, false};  ///< the plan has foot 0 (left) / 1 (right) in swing
  double sole_height[2] = {0.0, 0.0};      ///< [m] estimated sole heights above the ground plane
};

class SensorMonitor {
 public:
  /// min_normal_force [N]: the estimator's (a foot below it carries no weight); weight [N] the robot's. Throws
  /// ConfigError.
  void initialize(const SensorMonitorParams& p, double min_normal_force, double weight, int n_joints);
  /// Forgets the history (every sensor trusted).
  void reset();
  /// One tick with this tick's readings; acc_z [m/s^2]: the vertical proper acceleration (world z, low-passed;
  /// NaN: not measured, the support force is then the weight). No allocation.
  void advance(const model::Vector6d& L_wrench, const model::Vector6d& R_wrench, const Eigen::VectorXd& s,
               const ContactExpectation& contact, double acc_z = std::numeric_limits<double>::quiet_NaN());
  /// The accelerometer's cutoff (0: not used).
  double accelerometerCutoffHz() const { return p_.accelerometer_cutoff_hz; }
  /// The fault of foot f (0 left, 1 right); none when trusted.
  FtFault fault(int f) const { return st_[f].fault; }
  bool faulty(int f) const { return st_[f].fault != FtFault::none; }
  /// Whether the estimator replaces a faulty sensor's reading (reaction = hold or estimate).
  /// single_support_zmp = lip.
  bool lipZmp() const { return p_.single_support_zmp == "lip"; }
  double lipCutoffHz() const { return p_.lip_cutoff_hz; }
  bool substitutes() const { return p_.enabled && p_.reaction != "report"; }
  /// The wrench of foot f, faulty, in contact (reaction = estimate; otherwise lastGood(f)): walking, the two feet
  /// carry the weight m g give or take m c_ddot_z, so f carries f_z = max(0, m g - f_z,other) of the other foot's
  /// reading (which is trusted), at the centre of pressure of f's last good reading (its force and moments scaled
  /// by f_z over that reading's; a pure normal force at the sole origin when there is none). Both sensors faulty:
  /// lastGood(f). Measured against the held reading (README fault table): the held load of a foot that the robot
  /// rocks on and off standing after a safe stop (ground truth: the ZMP at either foot's outer edge) put the
  /// measured ZMP near the centre and the rocking grew until the robot fell.
  model::Vector6d estimate(int f, const model::Vector6d& other) const;
  /// Whether the measured ZMP is unknown: reaction = estimate, single_support_zmp = none or lip, a faulty foot in
  /// contact and the other one unloaded (other_fz below the minimum normal force) or faulty too.
  bool zmpUnknown(int f, bool in_contact, double other_fz) const {
    return p_.enabled && p_.reaction == "estimate" && p_.single_support_zmp != "cop" && faulty(f) && in_contact &&
           (other_fz < min_force_ || faulty(1 - f));
  }
  /// The last loaded reading of foot f taken while it was trusted (zero before any).
  const model::Vector6d& lastGood(int f) const { return st_[f].last_good; }

 private:
  struct Foot {
    model::Vector6d prev = model::Vector6d::Zero();
    model::Vector6d last_good = model::Vector6d::Zero();
    bool has_prev = false;
    int repeats = 0, unloaded = 0, good = 0;
    FtFault fault = FtFault::none;
  };
  void check(int f, const model::Vector6d& w, bool moved, const ContactExpectation& c, bool light);
  SensorMonitorParams p_;
  double min_force_ = 5.0, weight_ = 0.0;
  Foot st_[2];
  Eigen::VectorXd s_prev_;
  bool has_s_ = false;
};

}  // namespace dcmwalk::estimation
