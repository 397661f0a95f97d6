#include "dcmwalk/sim/robot_check.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/plant.hpp"

namespace dcmwalk::sim {

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}

void crossCheck(const model::RobotModel& model, Plant& plant, RobotCheckResult& r) {
  r.mass_model_kg = model.totalMass();
  r.mass_plant_kg = plant.totalMass();
  r.mass_rel_diff = std::abs(r.mass_plant_kg - r.mass_model_kg) / r.mass_model_kg;
  model::RobotData data(model);
  const model::Pose W_H_B = plant.basePose();
  model::update(model, data, W_H_B, plant.homePosture());
  const Eigen::Vector3d com = model::comPosition(model, data);
  r.com_diff_m = (com - plant.comPosition()).norm();
  const model::Pose L = model::framePose(model, data, model.leftSoleFrame());
  const model::Pose R = model::framePose(model, data, model.rightSoleFrame());
  r.sole_diff_m = std::max((L.p - plant.leftSolePose().p).norm(), (R.p - plant.rightSolePose().p).norm());
  const auto& c = model.config();
  const Eigen::Vector3d off_l(c.foot_offset_x, c.foot_offset_y, 0.0), off_r(c.foot_offset_x, -c.foot_offset_y, 0.0);
  const Eigen::Vector3d centre = 0.5 * (L.p + L.R * off_l + R.p + R.R * off_r);
  r.com_height_m = com.z() - 0.5 * (L.p.z() + R.p.z());
  r.com_offset_x_m = com.x() - centre.x();
  r.com_offset_y_m = com.y() - centre.y();
  r.feet_spacing_m = std::abs((L.R.transpose() * (L.p - R.p)).y());
}

void stand(Plant& plant, double stand_s, RobotCheckResult& r) {
  JointCommand cmd;
  cmd.mode = JointCommand::Mode::Position;
  cmd.s_des = plant.homePosture();
  cmd.s_dot_des = Eigen::VectorXd::Zero(plant.nJoints());
  const Eigen::Vector3d base0 = plant.basePose().p, com0 = plant.comPosition();
  const int ticks = static_cast<int>(std::lround(stand_s / plant.params().control_dt));
  for (int k = 0; k < ticks; ++k) {
    if (!plant.step(cmd)) break;
    const double tilt = std::acos(std::clamp(plant.basePose().R(2, 2), -1.0, 1.0)) * 180.0 / M_PI;
    r.max_tilt_deg = std::max(r.max_tilt_deg, tilt);
  }
  r.fell = plant.fell();
  r.fall_reason = plant.fallReason();
  r.stand_s = plant.time();
  r.base_drift_m = (plant.basePose().p - base0).head<2>().norm();
  r.com_drift_m = (plant.comPosition() - com0).head<2>().norm();
}

std::string toJson(const model::RobotModel& model, const Plant& plant, const RobotCheckResult& r) {
  const auto& c = model.config();
  std::ostringstream js;
  js.precision(10);
  js << "{\"robot\": \"" << esc(c.name) << "\", \"file\": \"" << esc(c.file) << "\", \"description\": \""
     << esc(model.descriptionFile()) << "\", \"mass_model_kg\": " << r.mass_model_kg
     << ", \"mass_plant_kg\": " << r.mass_plant_kg << ", \"mass_rel_diff\": " << r.mass_rel_diff
     << ", \"com_diff_m\": " << r.com_diff_m << ", \"sole_diff_m\": " << r.sole_diff_m
     << ", \"com_height_m\": " << r.com_height_m << ", \"com_offset_x_m\": " << r.com_offset_x_m
     << ", \"com_offset_y_m\": " << r.com_offset_y_m << ", \"feet_spacing_m\": " << r.feet_spacing_m
     << ", \"foot_geometry\": [" << c.foot_length << ", " << c.foot_width << ", " << c.foot_offset_x << ", "
     << c.foot_offset_y << "], \"ft_sensors\": \"" << esc(c.ft_sensors) << "\", \"n_meshes\": "
     << plant.modelInfo().n_meshes << ", \"joints\": [";
  for (int i = 0; i < model.nJoints(); ++i)
    js << (i ? ", " : "") << "{\"name\": \"" << esc(model.jointNames()[i]) << "\", \"min_deg\": "
       << model.jointPositionMin()[i] * 180 / M_PI << ", \"max_deg\": " << model.jointPositionMax()[i] * 180 / M_PI
       << ", \"home_deg\": " << model.homePosture()[i] * 180 / M_PI << "}";
  js << "], \"stand\": {\"fell\": " << (r.fell ? "true" : "false") << ", \"fall_reason\": \"" << esc(r.fall_reason)
     << "\", \"duration_s\": " << r.stand_s << ", \"base_drift_m\": " << r.base_drift_m
     << ", \"com_drift_m\": " << r.com_drift_m << ", \"max_tilt_deg\": " << r.max_tilt_deg << "}}";
  return js.str();
}

}  // namespace

RobotCheckResult checkRobot(const model::RobotConfig& robot, const SimParams& params, double stand_s,
                            std::uint64_t seed) {
  if (!(stand_s >= 0.0) || !std::isfinite(stand_s)) throw ConfigError(expectedGot("stand", ">= 0 s", stand_s));
  const model::RobotModel model(robot);
  SimParams ideal = params;
  ideal.profile = "ideal";  // nominal masses for the cross-check
  Plant plant(robot, ideal, seed);
  RobotCheckResult r;
  crossCheck(model, plant, r);
  if (params.profile != "ideal") plant = Plant(robot, params, seed);
  stand(plant, stand_s, r);
  r.json = toJson(model, plant, r);
  return r;
}

}  // namespace dcmwalk::sim
