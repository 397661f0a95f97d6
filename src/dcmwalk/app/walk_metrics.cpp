#include "dcmwalk/app/walk_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "dcmwalk/common/so3.hpp"

namespace dcmwalk::app {

namespace {

double rms(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / v.size());
}

double maxOf(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s = std::max(s, x);
  return s;
}

Json statsJson(const std::vector<double>& v) {
  const Stats s = stats(v);
  Json j;
  j.num("median", s.median).num("p99", s.p99).num("mean", s.mean).num("max", s.max);
  return j;
}

/// The four corners of a foot's rectangle at sole pose P, appended to pts (ground plane).
void footCorners(const model::RobotConfig& rc, const model::Pose& P, bool left, std::array<Eigen::Vector2d, 8>& pts,
                 int& n) {
  const planner::Foot f = left ? planner::Foot::Left : planner::Foot::Right;
  const planner::SoleBox b = planner::soleBox(planner::footGeometryOf(rc), f, 0.0);
  for (double x : {b.lo.x(), b.hi.x()})
    for (double y : {b.lo.y(), b.hi.y()}) pts[n++] = (P.p + P.R * Eigen::Vector3d(x, y, 0.0)).head<2>();
}

}  // namespace

WalkMetrics::WalkMetrics(const model::RobotConfig& robot, double omega, int ticks) : robot_(robot), omega_(omega) {
  for (auto* v : {&e_dcm_, &e_com_, &e_zmp_, &e_dcm_true_, &e_com_true_, &e_dcm_stance_true_, &e_com_stance_true_, &tt_est_, &tt_plan_, &tt_dcm_, &tt_zc_,
                  &tt_ik_, &tt_tot_})
    v->reserve(ticks);
  e_foot_.reserve(2 * ticks);
}

void WalkMetrics::setGoal(double x, double y, double yaw) {
  has_goal_ = true;
  goal_x_ = x;
  goal_y_ = y;
  goal_yaw_ = yaw;
}

void WalkMetrics::add(const controller::ControllerOutput& o, const sim::Plant& plant, const sim::SensorReadings& sr,
                      const std::vector<planner::Footstep>& footsteps) {
  const auto& ps = o.ref;
  const auto& es = o.estimate;
  // Estimator frame.
  e_dcm_.push_back((es.W_xi - ps.W_xi).norm());
  e_com_.push_back((es.W_p_com - ps.W_p_com).norm());
  if (es.zmp_valid) e_zmp_.push_back((es.W_zmp - o.W_zmp_des).norm());
  e_foot_.push_back((es.W_H_L.p - ps.feet[0].W_p).norm());
  e_foot_.push_back((es.W_H_R.p - ps.feet[1].W_p).norm());
  // Ground truth.
  const Eigen::Vector3d com = plant.comPosition(), vcom = plant.comVelocity();
  e_dcm_true_.push_back((com.head<2>() + vcom.head<2>() / omega_ - ps.W_xi).norm());
  e_com_true_.push_back((com - ps.W_p_com).norm());
  {  // the same in the frame of the stance sole: true robot on the true foot, plan on the planned foot
    const bool left = es.anchor == estimation::Anchor::left;
    const model::Pose S = left ? plant.leftSolePose() : plant.rightSolePose();
    const planner::FootSample& P = ps.feet[left ? 0 : 1];
    const Eigen::Matrix3d R_true = rotZ(yawOf(S.R)), R_plan = rotZ(P.yaw);
    const Eigen::Vector3d xi_true(com.x() + vcom.x() / omega_, com.y() + vcom.y() / omega_, S.p.z());
    const Eigen::Vector3d xi_ref(ps.W_xi.x(), ps.W_xi.y(), P.W_p.z());
    e_dcm_stance_true_.push_back((R_true.transpose() * (xi_true - S.p) - R_plan.transpose() * (xi_ref - P.W_p)).norm());
    e_com_stance_true_.push_back(
        (R_true.transpose() * (com - S.p) - R_plan.transpose() * (ps.W_p_com - P.W_p)).norm());
  }
  while (steps_evaluated_ < footsteps.size()) {
    const auto& f = footsteps[steps_evaluated_];
    double settle = 0.1;
    if (steps_evaluated_ + 1 < footsteps.size())
      settle = std::min(settle, 0.5 * (footsteps[steps_evaluated_ + 1].t_liftoff - f.t_touchdown));
    if (o.t < f.t_touchdown + settle) break;
    const model::Pose P = f.foot == planner::Foot::Left ? plant.leftSolePose() : plant.rightSolePose();
    e_place_true_.push_back((P.p.head<2>() - f.pose.W_p.head<2>()).norm());
    ++steps_evaluated_;
  }
  // The measured (F/T) ZMP inside the polygon of the feet in contact, at their true poses.
  std::array<Eigen::Vector2d, 8> pts;
  int np = 0;
  if (sr.left_contact) footCorners(robot_, plant.leftSolePose(), true, pts, np);
  if (sr.right_contact) footCorners(robot_, plant.rightSolePose(), false, pts, np);
  if (np > 0 && sr.zmp_valid) {
    ++polygon_samples_;
    if (planner::SupportPolygon::convexHull(pts, np).margin(sr.W_p_zmp.head<2>()) >= -1e-3) ++in_polygon_;
  }
  if (o.ik_warning) ++ik_warnings_;
  if (o.dcm_status == simplified::DcmStatus::fallback || o.dcm_status == simplified::DcmStatus::failed)
    ++dcm_fallbacks_;
  tt_est_.push_back(o.times.estimation);
  tt_plan_.push_back(o.times.previews);
  tt_dcm_.push_back(o.times.dcm);
  tt_zc_.push_back(o.times.zmp_com);
  tt_ik_.push_back(o.times.wholebody);
  tt_tot_.push_back(o.times.total);
}

void WalkMetrics::write(Json& j, const controller::ControllerOutput& last, const sim::Plant& plant) const {
  const Eigen::Vector2d mid_true = 0.5 * (plant.leftSolePose().p + plant.rightSolePose().p).head<2>();
  const Eigen::Vector2d mid_plan = 0.5 * (last.ref.feet[0].W_p + last.ref.feet[1].W_p).head<2>();
  j.num("dcm_error_rms_m", rms(e_dcm_))
      .num("dcm_error_max_m", maxOf(e_dcm_))
      .num("com_error_rms_m", rms(e_com_))
      .num("com_error_max_m", maxOf(e_com_))
      .num("zmp_error_rms_m", rms(e_zmp_))
      .num("zmp_error_max_m", maxOf(e_zmp_))
      .num("foot_error_rms_m", rms(e_foot_))
      .num("foot_error_max_m", maxOf(e_foot_))
      .num("dcm_error_true_rms_m", rms(e_dcm_true_))
      .num("dcm_error_true_max_m", maxOf(e_dcm_true_))
      .num("com_error_true_rms_m", rms(e_com_true_))
      .num("com_error_true_max_m", maxOf(e_com_true_))
      .num("dcm_error_stance_true_rms_m", rms(e_dcm_stance_true_))
      .num("dcm_error_stance_true_max_m", maxOf(e_dcm_stance_true_))
      .num("com_error_stance_true_rms_m", rms(e_com_stance_true_))
      .num("com_error_stance_true_max_m", maxOf(e_com_stance_true_))
      .num("foot_placement_error_true_rms_m", rms(e_place_true_))
      .num("foot_placement_error_true_max_m", maxOf(e_place_true_))
      .num("footsteps_evaluated", static_cast<double>(e_place_true_.size()))
      .num("drift_true_m", (mid_true - mid_plan).norm());
  if (has_goal_) {
    const double yl = yawOf(plant.leftSolePose().R), yr = yawOf(plant.rightSolePose().R);
    const double heading = controller::feetHeading(yl, yr);
    j.num("goal_position_error_true_m", (mid_true - Eigen::Vector2d(goal_x_, goal_y_)).norm())
        .num("goal_yaw_error_true_deg", wrapAngle(heading - goal_yaw_) * 180.0 / M_PI);
  }
  j.num("zmp_in_polygon_ratio", polygon_samples_ ? double(in_polygon_) / polygon_samples_ : 0.0)
      .num("ik_warnings", ik_warnings_)
      .num("dcm_fallbacks", dcm_fallbacks_);
}

void WalkMetrics::writeTiming(Json& j) const {
  Json ct;
  ct.obj("estimation", statsJson(tt_est_))
      .obj("planner", statsJson(tt_plan_))
      .obj("dcm_controller", statsJson(tt_dcm_))
      .obj("zmp_com", statsJson(tt_zc_))
      .obj("wholebody", statsJson(tt_ik_))
      .obj("total", statsJson(tt_tot_));
  j.obj("cycle_time_us", ct);
}

}  // namespace dcmwalk::app
