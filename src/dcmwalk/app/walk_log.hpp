// The per-tick log of a closed-loop walk (log.csv): what the controller computed (its output: references,
// estimates, commands, statuses) beside the simulator's ground truth (`*_true` columns, world frame W of the
// plant). Columns are registered once; record() writes one row without allocating. Angles in degrees (columns
// ending in _deg), everything else SI. Wall-clock tick times go to a separate file (timing.csv), so that log.csv
// is a deterministic function of the config and the seed.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "dcmwalk/app/run_log.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/sim/plant.hpp"

namespace dcmwalk::app {

class WalkLog {
 public:
  /// Registers the columns (joint columns for `joint_names` when log_joints) and opens out_dir/log.csv and
  /// out_dir/timing.csv. Throws ConfigError naming --out when a file cannot be written.
  WalkLog(const std::string& out_dir, const std::vector<std::string>& joint_names, bool log_joints);
  /// One row: the controller's tick and the plant's state and readings at the same instant.
  void record(const controller::ControllerOutput& o, const sim::Plant& plant, const sim::SensorReadings& sr);
  void flush();
  void close();

 private:
  using XY = std::array<int, 2>;
  using XYZ = std::array<int, 3>;
  XY xy(const std::string& base, const char* suffix);
  XYZ xyz(const std::string& base, const char* suffix);
  void recordTruth(const sim::Plant& plant, const sim::SensorReadings& sr);
  CsvLog log_, timing_;
  int c_t_, c_phase_, c_walking_;
  XY c_dcm_des_, c_dcm_meas_, c_dcm_edge_, c_zmp_ref_, c_zmp_des_, c_zmp_meas_, c_com_cmd_, c_cop_true_;
  XYZ c_com_des_, c_com_meas_, c_lf_des_, c_lf_meas_, c_rf_des_, c_rf_meas_, c_base_true_, c_base_est_, c_lf_true_,
      c_rf_true_, c_com_true_;
  int c_sxmin_, c_sxmax_, c_symin_, c_symax_;
  int c_lf_roll_, c_lf_pitch_, c_rf_roll_, c_rf_pitch_, c_tilt_true_, c_tilt_est_, c_roll_true_, c_pitch_true_,
      c_roll_des_, c_pitch_des_, c_yaw_des_, c_yaw_est_, c_yaw_true_;
  int c_anchor_;  // the estimator's odometry anchor: 0 left, 1 right
  int c_lf_yaw_des_, c_lf_yaw_meas_, c_lf_yaw_true_, c_rf_yaw_des_, c_rf_yaw_meas_, c_rf_yaw_true_;  // sole yaws [deg]
  int c_lc_, c_rc_, c_ikst_, c_dcmst_;
  int c_tt_t_, c_tt_est_, c_tt_plan_, c_tt_dcm_, c_tt_zc_, c_tt_ik_, c_tt_tot_;
  std::vector<int> c_s_des_, c_s_meas_;
};

}  // namespace dcmwalk::app
