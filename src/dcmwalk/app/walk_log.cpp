#include "dcmwalk/app/walk_log.hpp"

#include <algorithm>
#include <cmath>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/common/so3.hpp"

namespace dcmwalk::app {

namespace {
constexpr double kDeg = 180.0 / M_PI;
double rollOf(const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d R0 = rotZ(-yawOf(R)) * R;  // heading removed
  return std::atan2(R0(2, 1), R0(2, 2)) * kDeg;
}
double pitchOf(const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d R0 = rotZ(-yawOf(R)) * R;
  return std::asin(std::clamp(-R0(2, 0), -1.0, 1.0)) * kDeg;
}
double tiltOf(const Eigen::Matrix3d& R) { return std::acos(std::clamp(R(2, 2), -1.0, 1.0)) * kDeg; }
void openOrThrow(CsvLog& log, const std::string& path) {
  try {
    log.open(path);
  } catch (const std::exception& e) {
    throw ConfigError("--out: cannot write " + path);
  }
}
}  // namespace

WalkLog::XY WalkLog::xy(const std::string& base, const char* suffix) {
  return {log_.column(base + "_x_" + suffix), log_.column(base + "_y_" + suffix)};
}
WalkLog::XYZ WalkLog::xyz(const std::string& base, const char* suffix) {
  return {log_.column(base + "_x_" + suffix), log_.column(base + "_y_" + suffix), log_.column(base + "_z_" + suffix)};
}

WalkLog::WalkLog(const std::string& out_dir, const std::vector<std::string>& joint_names, bool log_joints) {
  c_t_ = log_.column("t");
  c_phase_ = log_.column("phase");
  c_walking_ = log_.column("walking");
  c_dcm_des_ = xy("dcm", "des");
  c_dcm_meas_ = xy("dcm", "meas");
  c_dcm_edge_ = xy("dcm", "edge");
  c_zmp_ref_ = xy("zmp", "ref");
  c_zmp_des_ = xy("zmp", "des");
  c_zmp_meas_ = xy("zmp", "meas");
  c_com_des_ = xyz("com", "des");
  c_com_meas_ = xyz("com", "meas");
  c_com_cmd_ = xy("com", "cmd");
  c_lf_des_ = xyz("lfoot", "des");
  c_lf_meas_ = xyz("lfoot", "meas");
  c_rf_des_ = xyz("rfoot", "des");
  c_rf_meas_ = xyz("rfoot", "meas");
  c_sxmin_ = log_.column("support_x_min");
  c_sxmax_ = log_.column("support_x_max");
  c_symin_ = log_.column("support_y_min");
  c_symax_ = log_.column("support_y_max");
  c_base_true_ = xyz("base", "true");
  c_base_est_ = xyz("base", "est");
  c_lf_true_ = xyz("lfoot", "true");
  c_rf_true_ = xyz("rfoot", "true");
  c_com_true_ = xyz("com", "true");
  c_cop_true_ = xy("zmp", "true");
  c_lf_roll_ = log_.column("lfoot_roll_true_deg");
  c_lf_pitch_ = log_.column("lfoot_pitch_true_deg");
  c_rf_roll_ = log_.column("rfoot_roll_true_deg");
  c_rf_pitch_ = log_.column("rfoot_pitch_true_deg");
  c_tilt_true_ = log_.column("base_tilt_true_deg");
  c_tilt_est_ = log_.column("base_tilt_est_deg");
  c_roll_true_ = log_.column("base_roll_true_deg");
  c_pitch_true_ = log_.column("base_pitch_true_deg");
  c_roll_des_ = log_.column("base_roll_des_deg");
  c_pitch_des_ = log_.column("base_pitch_des_deg");
  c_yaw_des_ = log_.column("base_yaw_des_deg");
  c_yaw_est_ = log_.column("base_yaw_est_deg");
  c_yaw_true_ = log_.column("base_yaw_true_deg");
  c_lf_yaw_des_ = log_.column("lfoot_yaw_des_deg");
  c_lf_yaw_meas_ = log_.column("lfoot_yaw_meas_deg");
  c_lf_yaw_true_ = log_.column("lfoot_yaw_true_deg");
  c_rf_yaw_des_ = log_.column("rfoot_yaw_des_deg");
  c_rf_yaw_meas_ = log_.column("rfoot_yaw_meas_deg");
  c_rf_yaw_true_ = log_.column("rfoot_yaw_true_deg");
  c_anchor_ = log_.column("anchor");
  c_lc_ = log_.column("contact_left");
  c_rc_ = log_.column("contact_right");
  c_ikst_ = log_.column("ik_status");
  c_dcmst_ = log_.column("dcm_status");
  if (log_joints)
    for (const auto& j : joint_names) {
      c_s_des_.push_back(log_.column("s_" + j + "_des"));
      c_s_meas_.push_back(log_.column("s_" + j + "_meas"));
    }
  c_tt_t_ = timing_.column("t");
  c_tt_est_ = timing_.column("t_est_us");
  c_tt_plan_ = timing_.column("t_plan_us");
  c_tt_dcm_ = timing_.column("t_dcm_us");
  c_tt_zc_ = timing_.column("t_zmpcom_us");
  c_tt_ik_ = timing_.column("t_ik_us");
  c_tt_tot_ = timing_.column("t_total_us");
  openOrThrow(log_, out_dir + "/log.csv");
  openOrThrow(timing_, out_dir + "/timing.csv");
}

void WalkLog::record(const controller::ControllerOutput& o, const sim::Plant& plant, const sim::SensorReadings& sr) {
  const auto& ps = o.ref;
  const auto& es = o.estimate;
  log_.set(c_t_, o.t);
  log_.set(c_phase_, static_cast<double>(ps.phase));
  log_.set(c_walking_, o.walking ? 1.0 : 0.0);
  for (int a = 0; a < 2; ++a) {
    log_.set(c_dcm_des_[a], ps.W_xi[a]);
    log_.set(c_dcm_meas_[a], es.W_xi[a]);
    log_.set(c_dcm_edge_[a], es.W_xi_edge[a]);
    log_.set(c_zmp_ref_[a], ps.W_zmp[a]);
    log_.set(c_zmp_des_[a], o.W_zmp_des[a]);
    log_.set(c_zmp_meas_[a], es.zmp_valid ? es.W_zmp[a] : NAN);
    log_.set(c_com_cmd_[a], o.W_com_des[a]);
  }
  for (int a = 0; a < 3; ++a) {
    log_.set(c_com_des_[a], ps.W_p_com[a]);
    log_.set(c_com_meas_[a], es.W_p_com[a]);
    log_.set(c_lf_des_[a], ps.feet[0].W_p[a]);
    log_.set(c_lf_meas_[a], es.W_H_L.p[a]);
    log_.set(c_rf_des_[a], ps.feet[1].W_p[a]);
    log_.set(c_rf_meas_[a], es.W_H_R.p[a]);
    log_.set(c_base_est_[a], es.W_H_B.p[a]);
  }
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (int i = 0; i < ps.support.n; ++i) {
    xmin = std::min(xmin, ps.support.W_v[i].x());
    xmax = std::max(xmax, ps.support.W_v[i].x());
    ymin = std::min(ymin, ps.support.W_v[i].y());
    ymax = std::max(ymax, ps.support.W_v[i].y());
  }
  log_.set(c_sxmin_, xmin);
  log_.set(c_sxmax_, xmax);
  log_.set(c_symin_, ymin);
  log_.set(c_symax_, ymax);
  log_.set(c_tilt_est_, tiltOf(es.W_H_B.R));
  log_.set(c_roll_des_, rollOf(o.W_H_B_des.R));
  log_.set(c_pitch_des_, pitchOf(o.W_H_B_des.R));
  log_.set(c_yaw_des_, yawOf(o.W_H_B_des.R) * kDeg);
  log_.set(c_yaw_est_, yawOf(es.W_H_B.R) * kDeg);
  log_.set(c_lf_yaw_des_, ps.feet[0].yaw * kDeg);  // unwrapped (continuous) like the plan's
  log_.set(c_rf_yaw_des_, ps.feet[1].yaw * kDeg);
  log_.set(c_lf_yaw_meas_, yawOf(es.W_H_L.R) * kDeg);
  log_.set(c_rf_yaw_meas_, yawOf(es.W_H_R.R) * kDeg);
  log_.set(c_anchor_, es.anchor == estimation::Anchor::left ? 0.0 : 1.0);
  log_.set(c_ikst_, static_cast<double>(o.ik_status));
  log_.set(c_dcmst_, static_cast<double>(o.dcm_status));
  for (size_t i = 0; i < c_s_des_.size(); ++i) {
    log_.set(c_s_des_[i], o.s_des[i]);
    log_.set(c_s_meas_[i], sr.s[i]);
  }
  recordTruth(plant, sr);
  log_.commit();
  timing_.set(c_tt_t_, o.t);
  timing_.set(c_tt_est_, o.times.estimation);
  timing_.set(c_tt_plan_, o.times.previews);
  timing_.set(c_tt_dcm_, o.times.dcm);
  timing_.set(c_tt_zc_, o.times.zmp_com);
  timing_.set(c_tt_ik_, o.times.wholebody);
  timing_.set(c_tt_tot_, o.times.total);
  timing_.commit();
}

void WalkLog::recordTruth(const sim::Plant& plant, const sim::SensorReadings& sr) {
  const model::Pose B = plant.basePose(), L = plant.leftSolePose(), R = plant.rightSolePose();
  const Eigen::Vector3d ct = plant.comPosition(), pt = plant.contactCoP();
  const bool cop_ok = plant.contactNormalForce() > 1.0;
  for (int a = 0; a < 3; ++a) {
    log_.set(c_base_true_[a], B.p[a]);
    log_.set(c_com_true_[a], ct[a]);
    log_.set(c_lf_true_[a], L.p[a]);
    log_.set(c_rf_true_[a], R.p[a]);
  }
  for (int a = 0; a < 2; ++a) log_.set(c_cop_true_[a], cop_ok ? pt[a] : NAN);
  log_.set(c_lf_roll_, rollOf(L.R));
  log_.set(c_lf_pitch_, pitchOf(L.R));
  log_.set(c_rf_roll_, rollOf(R.R));
  log_.set(c_rf_pitch_, pitchOf(R.R));
  log_.set(c_tilt_true_, tiltOf(B.R));
  log_.set(c_roll_true_, rollOf(B.R));
  log_.set(c_pitch_true_, pitchOf(B.R));
  log_.set(c_yaw_true_, yawOf(B.R) * kDeg);
  log_.set(c_lf_yaw_true_, yawOf(L.R) * kDeg);
  log_.set(c_rf_yaw_true_, yawOf(R.R) * kDeg);
  log_.set(c_lc_, sr.left_contact);
  log_.set(c_rc_, sr.right_contact);
}

void WalkLog::flush() {
  log_.flush();
  timing_.flush();
}

void WalkLog::close() {
  log_.close();
  timing_.close();
}

}  // namespace dcmwalk::app
