// Python bindings of the walking controller as a component and of our MuJoCo plant (nanobind), registered into
// dcmwalk._core by bindings.cpp:
//   WalkingController(config=None, robot=None, overrides=[])   one tick per step(...) from any Python loop
//   Plant(config=None, robot=None, overrides=[], seed=0)         sim::Plant, stepped with the controller's command
// Arrays are NumPy float64 vectors (nb::ndarray): inputs are read in place (a float64 contiguous array is not
// copied; anything else is converted once), outputs are new arrays. Frames and units as in
// estimation::SensorInput and controller::ControllerOutput (SI, radians, W = the controller's world, z up).
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/tuple.h>
#include <nanobind/stl/vector.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dcmwalk/app/config.hpp"
#include "dcmwalk/app/walk_runner.hpp"
#include "dcmwalk/common/error.hpp"
#include "dcmwalk/controller/walking_controller.hpp"
#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/plant.hpp"

namespace nb = nanobind;
using namespace dcmwalk;

namespace {

using InVec = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;
using InMat = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using OutArr = nb::ndarray<nb::numpy, double>;

/// A new NumPy array (rows x cols, row-major; cols = 0: a vector) owning a copy of `src`.
OutArr newArray(const double* src, size_t rows, size_t cols = 0) {
  const size_t n = cols ? rows * cols : rows;
  double* data = new double[n];
  std::copy(src, src + n, data);
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  if (cols) return OutArr(data, {rows, cols}, owner);
  return OutArr(data, {rows}, owner);
}
template <class Derived>
OutArr vec(const Eigen::MatrixBase<Derived>& v) {
  const Eigen::VectorXd c = v;  // contiguous
  return newArray(c.data(), static_cast<size_t>(c.size()));
}
/// 4x4 homogeneous transform of a pose.
OutArr homogeneous(const model::Pose& P) {
  Eigen::Matrix<double, 4, 4, Eigen::RowMajor> H = Eigen::Matrix<double, 4, 4, Eigen::RowMajor>::Identity();
  H.topLeftCorner<3, 3>() = P.R;
  H.topRightCorner<3, 1>() = P.p;
  return newArray(H.data(), 4, 4);
}

/// Checks the length of an input vector (ConfigError "name: expected N values, got M").
const double* checked(const InVec& a, size_t n, const char* name) {
  if (a.shape(0) != n)
    throw ConfigError(expectedGot(name, std::to_string(n) + " values", std::to_string(a.shape(0)) + " values"));
  return a.data();
}

/// config: None, one path, or a list of paths; robot: None or a robot name/file (the override robot=...).
app::Config loadConfigOf(nb::handle config, const std::optional<std::string>& robot,
                         std::vector<std::string> overrides) {
  std::vector<std::string> files;
  if (!config.is_none()) {
    if (nb::isinstance<nb::str>(config) || nb::hasattr(config, "__fspath__")) {
      files.push_back(nb::cast<std::string>(nb::str(config)));
    } else {
      for (nb::handle f : config) files.push_back(nb::cast<std::string>(nb::str(f)));
    }
  }
  if (robot) overrides.insert(overrides.begin(), "robot=" + *robot);
  return app::loadConfig(files, overrides);
}

/// A pose from a 4x4 homogeneous transform (rotation re-orthonormalized).
model::Pose poseOf(const InMat& H, const char* name) {
  if (H.shape(0) != 4 || H.shape(1) != 4)
    throw ConfigError(expectedGot(name, "a 4x4 homogeneous transform", std::to_string(H.shape(0)) + "x" +
                                                                             std::to_string(H.shape(1))));
  Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> M(H.data());
  if (!M.allFinite()) throw ConfigError(expectedGot(name, "finite values", "a non-finite value"));
  model::Pose P;
  P.p = M.topRightCorner<3, 1>();
  P.R = Eigen::Quaterniond(Eigen::Matrix3d(M.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  return P;
}

const char* phaseName(planner::Phase p) {
  switch (p) {
    case planner::Phase::LeftStance: return "left_stance";
    case planner::Phase::RightStance: return "right_stance";
    default: return "double_support";
  }
}

/// The resolved config as a dict (via the documented YAML dump and Python's yaml), robot config included.
nb::dict configDict(const app::Config& c) {
  nb::object load = nb::module_::import_("yaml").attr("safe_load");
  nb::dict d = nb::cast<nb::dict>(load(app::dumpConfig(c)));
  nb::dict robot = nb::cast<nb::dict>(load(dumpParams(c.robot_config)));
  robot["description_path"] = model::RobotConfig::resolvePath(c.robot_config.description);
  d["robot_config"] = robot;
  return d;
}

// ------------------------------------------------------------------------------------------ WalkingController
class PyWalkingController {
 public:
  PyWalkingController(nb::handle config, const std::optional<std::string>& robot,
                      const std::vector<std::string>& overrides)
      : cfg_(loadConfigOf(config, robot, overrides)), model_(std::make_unique<model::RobotModel>(cfg_.robot_config)) {
    ctrl_.initialize(app::controllerParams(cfg_), *model_);
    const int n = model_->nJoints();
    in_.s = Eigen::VectorXd::Zero(n);
    in_.s_dot = Eigen::VectorXd::Zero(n);
  }

  /// One tick: readings at time t -> (q_des, dq_des).
  std::tuple<OutArr, OutArr> step(double t, const InVec& q, const InVec& dq, const InVec& imu_quat,
                                  const InVec& imu_gyro, const InVec& wrench_left, const InVec& wrench_right,
                                  std::optional<InVec> imu_acc) {
    const size_t n = static_cast<size_t>(model_->nJoints());
    in_.s = Eigen::Map<const Eigen::VectorXd>(checked(q, n, "q_joints"), n);
    in_.s_dot = Eigen::Map<const Eigen::VectorXd>(checked(dq, n, "dq_joints"), n);
    const double* qw = checked(imu_quat, 4, "imu_quat");
    const Eigen::Quaterniond quat(qw[0], qw[1], qw[2], qw[3]);  // (w, x, y, z)
    const double norm = quat.norm();
    // A zero or non-finite quaternion is passed on as NaN: the controller then holds its previous command.
    in_.W_R_imu = norm > 1e-9 && std::isfinite(norm) ? quat.normalized().toRotationMatrix()
                                                     : Eigen::Matrix3d::Constant(NAN);
    in_.imu_omega = Eigen::Map<const Eigen::Vector3d>(checked(imu_gyro, 3, "imu_gyro"));
    in_.L_wrench = Eigen::Map<const model::Vector6d>(checked(wrench_left, 6, "wrench_left"));
    in_.R_wrench = Eigen::Map<const model::Vector6d>(checked(wrench_right, 6, "wrench_right"));
    in_.imu_acc = imu_acc ? Eigen::Vector3d(Eigen::Map<const Eigen::Vector3d>(checked(*imu_acc, 3, "imu_acc")))
                          : Eigen::Vector3d::Constant(NAN);
    ctrl_.setInput(in_, t);
    ok_ = ctrl_.advance();
    const auto& o = ctrl_.output();
    return {vec(o.s_des), vec(o.s_dot_des)};
  }

  void setCommand(std::optional<double> speed, std::optional<double> yaw_rate, std::optional<double> duration,
                  std::optional<std::tuple<double, double, double>> goal) {
    if (goal) {
      if (speed || yaw_rate || duration)
        throw ConfigError("set_command: expected either goal or speed/yaw_rate/duration, got both");
      const auto [x, y, yaw] = *goal;
      ctrl_.setGoalInStanceFrame(x, y, yaw);
      return;
    }
    const auto& s = cfg_.scenario;
    const double v = speed.value_or(s.speed);
    const double w = yaw_rate.value_or(s.yaw_rate_deg * M_PI / 180.0);
    double T = s.distance > 0 && v > 0 ? s.distance / v : s.duration;
    if (duration) T = *duration;
    if (!(T > 0) || !std::isfinite(T)) throw ConfigError(expectedGot("set_command.duration", "> 0 s", T));
    ctrl_.setCommand(planner::WalkCommand::velocity(v, w, T));
  }

  void reset(std::optional<InMat> left_sole) {
    ctrl_.reset(left_sole ? poseOf(*left_sole, "left_sole") : model::Pose::identity());
  }

  nb::dict state() const {
    const auto& o = ctrl_.output();
    const auto& e = o.estimate;
    nb::dict d;
    d["t"] = o.t;
    d["plan_time"] = o.plan_time;
    d["walking"] = o.walking;
    d["started"] = ctrl_.started();
    d["tick_ok"] = ok_;
    d["position_mode"] = o.position_mode;
    d["phase"] = phaseName(o.ref.phase);
    d["step_index"] = o.ref.step_index;
    // References (the plan at plan_time) and the layer-2 outputs.
    d["dcm_ref"] = vec(o.ref.W_xi);
    d["dcm_dot_ref"] = vec(o.ref.W_xi_dot);
    d["zmp_ref"] = vec(o.ref.W_zmp);
    d["com_ref"] = vec(o.ref.W_p_com);
    d["com_vel_ref"] = vec(o.ref.W_v_com);
    d["heading_ref"] = o.ref.heading;
    d["left_foot_ref"] = vec(o.ref.feet[0].W_p);
    d["right_foot_ref"] = vec(o.ref.feet[1].W_p);
    d["left_foot_yaw_ref"] = o.ref.feet[0].yaw;
    d["right_foot_yaw_ref"] = o.ref.feet[1].yaw;
    d["left_in_contact_ref"] = o.ref.feet[0].in_contact;
    d["right_in_contact_ref"] = o.ref.feet[1].in_contact;
    std::vector<double> poly;
    for (int i = 0; i < o.ref.support.n; ++i) poly.insert(poly.end(), {o.ref.support.W_v[i].x(), o.ref.support.W_v[i].y()});
    d["support_polygon"] = newArray(poly.data(), static_cast<size_t>(o.ref.support.n), 2);
    d["zmp_des"] = vec(o.W_zmp_des);
    d["com_des"] = vec(o.W_com_des);
    d["com_vel_des"] = vec(o.W_com_dot_des);
    d["base_des"] = homogeneous(o.W_H_B_des);
    d["q_des"] = vec(o.s_des);
    d["dq_des"] = vec(o.s_dot_des);
    // Estimates (*_meas: the estimator's output from the readings of this tick).
    d["dcm_meas"] = vec(e.W_xi);
    d["zmp_meas"] = vec(e.W_zmp);
    d["zmp_meas_valid"] = e.zmp_valid;
    d["com_meas"] = vec(e.W_p_com);
    d["com_vel_meas"] = vec(e.W_v_com);
    d["base_meas"] = homogeneous(e.W_H_B);
    d["base_twist_meas"] = e.nu.size() >= 6 ? vec(e.nu.head<6>()) : vec(Eigen::VectorXd::Zero(6));
    d["left_foot_meas"] = homogeneous(e.W_H_L);
    d["right_foot_meas"] = homogeneous(e.W_H_R);
    d["anchor"] = e.anchor == estimation::Anchor::left ? "left" : "right";
    // Statuses and tick times [us].
    d["dcm_status"] = simplified::toString(o.dcm_status);
    d["ik_status"] = wholebody::toString(o.ik_status);
    d["ik_warning"] = o.ik_warning;
    d["force_difference_active"] = o.foot_cop.force_difference_active;  // foot_cop.hpp, force-difference control
    d["force_difference_dz"] = o.foot_cop.dz;                           // z_L - z_R offset [m]
    d["force_difference_des"] = o.foot_cop.df_des;                      // desired f_L - f_R [N]
    d["force_difference_meas"] = o.foot_cop.df_meas;                    // measured f_L - f_R [N]
    nb::dict times;
    times["estimation"] = o.times.estimation;
    times["previews"] = o.times.previews;
    times["dcm"] = o.times.dcm;
    times["zmp_com"] = o.times.zmp_com;
    times["wholebody"] = o.times.wholebody;
    times["total"] = o.times.total;
    d["tick_times_us"] = times;
    d["replans"] = ctrl_.replans();
    d["n_footsteps"] = static_cast<int>(ctrl_.footsteps().size());
    return d;
  }

  nb::list footsteps() const {
    nb::list l;
    for (const auto& f : ctrl_.footsteps()) {
      nb::dict d;
      d["foot"] = f.foot == planner::Foot::Left ? "left" : "right";
      d["position"] = vec(f.pose.W_p);
      d["yaw"] = f.pose.yaw;
      d["t_liftoff"] = f.t_liftoff;
      d["t_touchdown"] = f.t_touchdown;
      l.append(d);
    }
    return l;
  }

  controller::WalkingController& ctrl() { return ctrl_; }
  const app::Config& config() const { return cfg_; }
  const model::RobotModel& model() const { return *model_; }

 private:
  app::Config cfg_;
  std::unique_ptr<model::RobotModel> model_;
  controller::WalkingController ctrl_;
  estimation::SensorInput in_;
  bool ok_ = false;
};

// ---------------------------------------------------------------------------------------------------- Plant
class PyPlant {
 public:
  PyPlant(nb::handle config, const std::optional<std::string>& robot, const std::vector<std::string>& overrides,
          std::uint64_t seed)
      : cfg_(loadConfigOf(config, robot, overrides)), plant_(cfg_.robot_config, cfg_.sim, seed) {
    cmd_.mode = cfg_.wholebody.mode == "velocity" ? sim::JointCommand::Mode::Velocity
                                                  : sim::JointCommand::Mode::Position;
  }

  bool step(const InVec& q_des, const InVec& dq_des) {
    const size_t n = static_cast<size_t>(plant_.nJoints());
    cmd_.s_des = Eigen::Map<const Eigen::VectorXd>(checked(q_des, n, "q_des"), n);
    cmd_.s_dot_des = Eigen::Map<const Eigen::VectorXd>(checked(dq_des, n, "dq_des"), n);
    return plant_.step(cmd_);
  }

  nb::dict sensors() const {
    const auto& s = plant_.sensors();
    const Eigen::Quaterniond q(s.W_R_imu);
    const Eigen::Vector4d wxyz(q.w(), q.x(), q.y(), q.z());
    nb::dict d;
    d["t"] = s.t;
    d["q_joints"] = vec(s.s);
    d["dq_joints"] = vec(s.s_dot);
    d["imu_quat"] = vec(wxyz);
    d["imu_gyro"] = vec(s.imu_omega);
    d["imu_acc"] = vec(s.imu_acc);
    d["wrench_left"] = vec(s.L_f_left);
    d["wrench_right"] = vec(s.R_f_right);
    d["zmp"] = vec(s.W_p_zmp);
    d["zmp_valid"] = s.zmp_valid;
    d["left_contact"] = s.left_contact;
    d["right_contact"] = s.right_contact;
    return d;
  }

  sim::Plant& plant() { return plant_; }
  const app::Config& config() const { return cfg_; }

 private:
  app::Config cfg_;
  sim::Plant plant_;
  sim::JointCommand cmd_;
};

}  // namespace

void bindComponents(nb::module_& m) {
  nb::class_<PyWalkingController>(
      m, "WalkingController",
      "The walking controller as one component (estimation, coordinator, DCM controller, ZMP-CoM controller, "
      "whole-body QP-IK), ticked from any loop.\n\n"
      "config: None, a config file or a list of them; robot: a robot name or file (the override robot=...); "
      "overrides: KEY=VALUE strings. Builds the robot model and the controller from the resolved config. "
      "Raises ConfigError / PlanError (ValueError subclasses) naming the field on bad input.")
      .def(nb::init<nb::handle, const std::optional<std::string>&, const std::vector<std::string>&>(),
           nb::arg("config") = nb::none(), nb::arg("robot") = nb::none(),
           nb::arg("overrides") = std::vector<std::string>{})
      .def("step", &PyWalkingController::step, nb::arg("t"), nb::arg("q_joints"), nb::arg("dq_joints"),
           nb::arg("imu_quat"), nb::arg("imu_gyro"), nb::arg("wrench_left"), nb::arg("wrench_right"),
           nb::arg("imu_acc") = nb::none(),
           "One tick at time t [s] (t advances by dt every call). q_joints, dq_joints (n,) [rad, rad/s] in the "
           "order of joint_names; imu_quat (4,) (w, x, y, z): world orientation of the IMU frame; imu_gyro (3,) "
           "[rad/s] in the IMU frame; wrench_left/right (6,) (fx, fy, fz [N], tx, ty, tz [N m]): the ground's "
           "wrench on each sole about its origin, in sole coordinates; imu_acc (3,) [m/s^2], optional: the "
           "accelerometer's proper acceleration (a - g, +9.81 up at rest) in the IMU frame, which tells the F/T "
           "monitor a hop from a sensor dropout (estimation.sensor_monitor.accelerometer_cutoff_hz). Returns "
           "(q_des, dq_des), each (n,): "
           "desired joint positions [rad] and velocities [rad/s] (velocity mode: q_des = the measured q).")
      .def("set_command", &PyWalkingController::setCommand, nb::arg("speed") = nb::none(),
           nb::arg("yaw_rate") = nb::none(), nb::arg("duration") = nb::none(), nb::arg("goal") = nb::none(),
           "A new command: velocity (speed [m/s], yaw_rate [rad/s], duration [s]; missing values from the "
           "config's scenario) or goal=(x [m], y [m], yaw [rad]) in the frame of the current stance (x forward). "
           "Standing: plans from the feet; walking: merges by replanning. Raises PlanError / ConfigError.")
      .def("stop", [](PyWalkingController& c) { c.ctrl().stop(); },
           "Stops walking as soon as the planner can (feet side by side).")
      .def("reset", &PyWalkingController::reset, nb::arg("left_sole") = nb::none(),
           "Forgets the state; the next step() starts again with the left sole at left_sole (4x4 world pose, put "
           "flat on the ground; default: the world origin). Drops pending commands.")
      .def("state", &PyWalkingController::state,
           "The references and estimates of the last tick as a dict of floats, strings and NumPy arrays (world "
           "frame W of the controller, SI units): *_ref the plan at plan_time (dcm, zmp, com, feet, support "
           "polygon), *_des the layer-2/3 outputs (zmp, com, base, q, dq), *_meas the estimates (dcm, zmp, com, "
           "base, feet), phase, walking, dcm_status, ik_status, ik_warning, tick_times_us.")
      .def("footsteps", &PyWalkingController::footsteps,
           "Every footstep executed and planned so far (foot, position, yaw, t_liftoff, t_touchdown [s]).")
      .def_prop_ro("joint_names", [](const PyWalkingController& c) { return c.config().robot_config.controlled_joints; })
      .def_prop_ro("dt", [](const PyWalkingController& c) { return c.config().sim.control_dt; },
                   "Control period [s] (sim.control_dt).")
      .def_prop_ro("home_posture", [](const PyWalkingController& c) { return vec(c.model().homePosture()); },
                   nb::rv_policy::move, "Home joint positions (n,) [rad].")
      .def_prop_ro("walking", [](PyWalkingController& c) { return c.ctrl().walking(); })
      .def_prop_ro("started", [](PyWalkingController& c) { return c.ctrl().started(); })
      .def_prop_ro("position_mode", [](PyWalkingController& c) { return c.ctrl().output().position_mode; },
                   "True: the whole-body QP is the position variant (q_des tracked); False: velocity variant.")
      .def_prop_ro("plan_end_time", [](PyWalkingController& c) { return c.ctrl().planEndTime(); },
                   "Time [s] at which the current plan ends (NaN before the first tick).")
      .def_prop_ro("config", [](const PyWalkingController& c) { return configDict(c.config()); },
                   "The resolved config as a dict, with the robot config under 'robot_config'.");

  nb::class_<PyPlant>(m, "Plant",
                      "dcmwalk's MuJoCo plant (sim::Plant) in its home posture, built from the resolved config; the "
                      "servo mode (position or velocity) is the config's wholebody.mode.")
      .def(nb::init<nb::handle, const std::optional<std::string>&, const std::vector<std::string>&, std::uint64_t>(),
           nb::arg("config") = nb::none(), nb::arg("robot") = nb::none(),
           nb::arg("overrides") = std::vector<std::string>{}, nb::arg("seed") = 0)
      .def("step", &PyPlant::step, nb::arg("q_des"), nb::arg("dq_des"),
           "One control tick with the command held; False once the robot has fallen.")
      .def("sensors", &PyPlant::sensors,
           "The readings of the last tick: t, q_joints, dq_joints, imu_quat (w, x, y, z), imu_gyro, imu_acc, "
           "wrench_left, wrench_right (as WalkingController.step takes them), zmp, zmp_valid, contacts.")
      .def("reset", [](PyPlant& p) { p.plant().reset(); }, "Home posture, t = 0, random draws from the seed again.")
      .def_prop_ro("time", [](PyPlant& p) { return p.plant().time(); })
      .def_prop_ro("fell", [](PyPlant& p) { return p.plant().fell(); })
      .def_prop_ro("fall_reason", [](PyPlant& p) { return p.plant().fallReason(); })
      .def_prop_ro("fall_time", [](PyPlant& p) { return p.plant().fallTime(); })
      .def_prop_ro("joint_names", [](PyPlant& p) { return p.plant().jointNames(); })
      .def_prop_ro("home_posture", [](PyPlant& p) { return vec(p.plant().homePosture()); }, nb::rv_policy::move)
      .def("base_position", [](PyPlant& p) { return vec(p.plant().basePose().p); }, "Ground truth W_p_B [m].")
      .def("base_pose", [](PyPlant& p) { return homogeneous(p.plant().basePose()); }, "Ground truth W_H_B (4x4).")
      .def("com_position", [](PyPlant& p) { return vec(p.plant().comPosition()); }, "Ground truth CoM [m].")
      .def("left_sole_pose", [](PyPlant& p) { return homogeneous(p.plant().leftSolePose()); })
      .def("right_sole_pose", [](PyPlant& p) { return homogeneous(p.plant().rightSolePose()); });
}
