#include "dcmwalk/model/robot_model.hpp"

#include <pinocchio/algorithm/center-of-mass.hpp>
#include <pinocchio/algorithm/centroidal.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#include <pinocchio/parsers/mjcf.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "dcmwalk/common/so3.hpp"

namespace dcmwalk::model {

struct RobotModel::Impl {
  RobotConfig config;
  std::string file;
  pinocchio::Model model;  // reduced, free-flyer root (joint 1)
  std::vector<int> idx_q;  // our joint i -> Pinocchio q index
  std::vector<int> idx_v;  // our joint i -> Pinocchio v index
  double mass = 0.0;
  int base_frame = -1, left_sole = -1, right_sole = -1, torso = -1;
  Eigen::VectorXd s_min, s_max, sdot_max, s_home;
};

struct RobotData::Impl {
  pinocchio::Data data;
  Eigen::VectorXd q;                      // (nq) Pinocchio configuration
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_pin;  // (6 x nv) Pinocchio-convention frame Jacobian
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_tmp;  // (6 x nv) ours
  Eigen::VectorXd nu;                     // (nv) our convention
  Eigen::VectorXd v_pin;                  // (nv) Pinocchio convention
  Eigen::Matrix3d W_R_B = Eigen::Matrix3d::Identity();
  explicit Impl(const pinocchio::Model& m) : data(m), q(pinocchio::neutral(m)), J_pin(6, m.nv), J_tmp(6, m.nv), nu(Eigen::VectorXd::Zero(m.nv)), v_pin(Eigen::VectorXd::Zero(m.nv)) {
    J_pin.setZero();
    J_tmp.setZero();
  }
};

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                                                 [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

// A description that carries its own floating base: a URDF whose root link is "world" (joined to the robot's root
// by a floating joint), or an MJCF with a free joint. Pinocchio then builds without an added root joint.
bool hasOwnFloatingBase(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  if (xml.find("<robot") != std::string::npos)
    return std::regex_search(xml, std::regex("<joint\\s+[^>]*type\\s*=\\s*\"floating\"")) &&
           std::regex_search(xml, std::regex("<link\\s+name\\s*=\\s*\"world\""));
  return std::regex_search(xml, std::regex("<freejoint\\b|<joint\\s+[^>]*type\\s*=\\s*\"free\""));
}

// The robot file's frames: fixed offsets from links of the description (before the reduction, which keeps them).
void addConfigFrames(const RobotConfig& config, const std::string& file, pinocchio::Model& full) {
  for (const auto& f : config.frames) {
    const std::string field = "robot.frames." + f.name;
    if (full.existFrame(f.name))
      throw ConfigError(field + ": expected a new frame name, got one that " + file + " already has");
    if (!full.existBodyName(f.parent))
      throw ConfigError(field + ".parent: expected a link of " + file + ", got unknown link '" + f.parent + "'");
    const auto parent_id = full.getBodyId(f.parent);
    const auto& parent = full.frames[parent_id];
    const pinocchio::SE3 offset(f.rotation(), f.xyz);
    full.addFrame(pinocchio::Frame(f.name, parent.parentJoint, parent_id, parent.placement * offset,
                                   pinocchio::OP_FRAME));
  }
}

}  // namespace

RobotModel::RobotModel(const RobotConfig& config) : impl_(std::make_unique<Impl>()) {
  config.check();
  Impl& I = *impl_;
  I.config = config;
  I.file = config.descriptionPath();
  if (!std::filesystem::exists(I.file))
    throw ConfigError("robot.description: cannot load '" + I.file + "': no such file");
  pinocchio::Model full;
  try {
    const bool own_floating = hasOwnFloatingBase(I.file);
    if (endsWith(I.file, ".xml") || endsWith(I.file, ".mjcf")) {
      if (own_floating) pinocchio::mjcf::buildModel(I.file, full);
      else pinocchio::mjcf::buildModel(I.file, pinocchio::JointModelFreeFlyer(), full);
    } else {
      if (own_floating) pinocchio::urdf::buildModel(I.file, full);
      else pinocchio::urdf::buildModel(I.file, pinocchio::JointModelFreeFlyer(), full);
    }
    if (own_floating && (full.njoints < 2 || full.joints[1].nq() != 7))
      throw ConfigError("robot.description: expected the floating joint of " + I.file +
                        " (a 'world' link or a free joint) to be its first joint, got " +
                        (full.njoints < 2 ? std::string("no joint") : "'" + full.names[1] + "'"));
  } catch (const std::exception& e) {
    throw ConfigError("robot.description: cannot load '" + I.file + "': " + e.what());
  }
  addConfigFrames(config, I.file, full);
  // Controlled joints exist and have one degree of freedom.
  for (const auto& name : config.controlled_joints) {
    if (!full.existJointName(name))
      throw ConfigError("robot.controlled_joints: unknown joint '" + name + "' in " + I.file);
    const auto jid = full.getJointId(name);
    if (full.joints[jid].nq() != 1 || full.joints[jid].nv() != 1)
      throw ConfigError("robot.controlled_joints: expected one-degree-of-freedom joints, got '" + name + "' with " +
                        std::to_string(full.joints[jid].nv()) + " in " + I.file);
  }
  // Lock every other joint at 0 (neutral).
  std::vector<pinocchio::JointIndex> locked;
  for (pinocchio::JointIndex j = 2; j < static_cast<pinocchio::JointIndex>(full.njoints); ++j) {
    const auto& nm = full.names[j];
    if (std::find(config.controlled_joints.begin(), config.controlled_joints.end(), nm) ==
        config.controlled_joints.end())
      locked.push_back(j);
  }
  const Eigen::VectorXd q0 = pinocchio::neutral(full);
  pinocchio::buildReducedModel(full, locked, q0, I.model);

  const int n = static_cast<int>(config.controlled_joints.size());
  I.idx_q.resize(n);
  I.idx_v.resize(n);
  I.s_min.resize(n);
  I.s_max.resize(n);
  for (int i = 0; i < n; ++i) {
    const auto jid = I.model.getJointId(config.controlled_joints[i]);
    I.idx_q[i] = I.model.joints[jid].idx_q();
    I.idx_v[i] = I.model.joints[jid].idx_v();
    I.s_min[i] = I.model.lowerPositionLimit[I.idx_q[i]];
    I.s_max[i] = I.model.upperPositionLimit[I.idx_q[i]];
    if (!(I.s_min[i] < I.s_max[i]) || !std::isfinite(I.s_min[i]) || !std::isfinite(I.s_max[i])) {
      I.s_min[i] = -M_PI;  // unlimited joint: +-pi
      I.s_max[i] = M_PI;
    }
  }
  I.sdot_max = Eigen::VectorXd::Constant(n, config.joint_velocity_limit_deg * M_PI / 180.0);
  I.s_home.resize(n);
  for (int i = 0; i < n; ++i) I.s_home[i] = config.home_posture_deg[i] * M_PI / 180.0;
  I.mass = pinocchio::computeTotalMass(I.model);

  auto frame = [&](const std::string& name, const char* field) {
    if (!I.model.existFrame(name))
      throw ConfigError(std::string("robot.") + field + ": unknown frame '" + name + "' in " + I.file);
    return static_cast<int>(I.model.getFrameId(name));
  };
  I.base_frame = frame(config.base_frame, "base_frame");
  I.left_sole = frame(config.left_sole_frame, "left_sole_frame");
  I.right_sole = frame(config.right_sole_frame, "right_sole_frame");
  I.torso = frame(config.torso_frame, "torso_frame");
  frame(config.imu_frame, "imu_frame");
  const auto& bf = I.model.frames[I.base_frame];
  if (bf.parentJoint != 1 || !bf.placement.isIdentity(1e-9))
    throw ConfigError("robot.base_frame: expected the root link of " + I.file + ", got '" + config.base_frame + "'");
  for (int i = 0; i < n; ++i)
    if (I.s_home[i] < I.s_min[i] - 1e-9 || I.s_home[i] > I.s_max[i] + 1e-9)
      throw ConfigError(expectedGot("robot.home_posture_deg[" + std::to_string(i) + "] (" +
                                        config.controlled_joints[i] + ")",
                                    "a value in [" + std::to_string(I.s_min[i] * 180 / M_PI) + ", " +
                                        std::to_string(I.s_max[i] * 180 / M_PI) + "] deg",
                                    config.home_posture_deg[i]));
}

RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;

const RobotConfig& RobotModel::config() const { return impl_->config; }
std::string RobotModel::descriptionFile() const { return impl_->file; }
int RobotModel::nJoints() const { return static_cast<int>(impl_->idx_q.size()); }
double RobotModel::totalMass() const { return impl_->mass; }
bool RobotModel::hasFrame(const std::string& name) const { return impl_->model.existFrame(name); }
int RobotModel::frameIndex(const std::string& name, const std::string& field) const {
  if (!impl_->model.existFrame(name))
    throw ConfigError(field + ": unknown frame '" + name + "' in " + impl_->file);
  return static_cast<int>(impl_->model.getFrameId(name));
}
int RobotModel::baseFrame() const { return impl_->base_frame; }
int RobotModel::leftSoleFrame() const { return impl_->left_sole; }
int RobotModel::rightSoleFrame() const { return impl_->right_sole; }
int RobotModel::torsoFrame() const { return impl_->torso; }
const std::vector<std::string>& RobotModel::jointNames() const { return impl_->config.controlled_joints; }
const Eigen::VectorXd& RobotModel::jointPositionMin() const { return impl_->s_min; }
const Eigen::VectorXd& RobotModel::jointPositionMax() const { return impl_->s_max; }
const Eigen::VectorXd& RobotModel::jointVelocityLimit() const { return impl_->sdot_max; }
const Eigen::VectorXd& RobotModel::homePosture() const { return impl_->s_home; }

RobotData::RobotData(const RobotModel& model) : impl_(std::make_unique<Impl>(model.impl().model)) {}
RobotData::~RobotData() = default;
RobotData::RobotData(RobotData&&) noexcept = default;
RobotData& RobotData::operator=(RobotData&&) noexcept = default;

void update(const RobotModel& m, RobotData& d, const Pose& W_H_B, const Eigen::Ref<const Eigen::VectorXd>& s) {
  const auto& M = m.impl();
  auto& D = d.impl();
  DCMWALK_DEBUG_ASSERT(s.size() == m.nJoints());
  D.q.head<3>() = W_H_B.p;
  Eigen::Quaterniond quat(W_H_B.R);
  quat.normalize();
  D.q.segment<4>(3) = quat.coeffs();
  for (int i = 0; i < m.nJoints(); ++i) D.q[M.idx_q[i]] = s[i];
  D.W_R_B = quat.toRotationMatrix();
  // One forward pass: joint placements oMi, joint Jacobians data.J and the CoM with its Jacobian. The frame
  // placements are not updated here (an SE3 product per frame of the description, ~2/3 of this function's
  // instructions on iCub, measured with callgrind): framePose() and getFrameJacobian() compose oMi with the
  // frame's fixed placement for the one frame they are asked for.
  pinocchio::jacobianCenterOfMass(M.model, D.data, D.q, false);
  D.nu.setZero();
}

void update(const RobotModel& m, RobotData& d, const Pose& W_H_B, const Eigen::Ref<const Eigen::VectorXd>& s,
            const Vector6d& W_v_B, const Eigen::Ref<const Eigen::VectorXd>& s_dot) {
  update(m, d, W_H_B, s);
  auto& D = d.impl();
  D.nu.head<6>() = W_v_B;
  D.nu.tail(m.nJoints()) = s_dot;
}

bool updateFromIdentityBase(const RobotModel& m, RobotData& d, const RobotData& at_identity, const Pose& W_H_B,
                            const Eigen::Ref<const Eigen::VectorXd>& s) {
  const auto& M = m.impl();
  const auto& S = at_identity.impl();
  auto& D = d.impl();
  DCMWALK_DEBUG_ASSERT(s.size() == m.nJoints());
  // The source pass: identity base (position 0, quaternion (0, 0, 0, 1) in Pinocchio's x, y, z, w order) at s.
  if (!S.q.head<6>().isZero(0.0) || S.q[6] != 1.0) return false;
  for (int i = 0; i < m.nJoints(); ++i)
    if (S.q[M.idx_q[i]] != s[i]) return false;
  D.q = S.q;
  D.q.head<3>() = W_H_B.p;
  Eigen::Quaterniond quat(W_H_B.R);
  quat.normalize();
  D.q.segment<4>(3) = quat.coeffs();
  D.W_R_B = quat.toRotationMatrix();
  const pinocchio::SE3 X(D.W_R_B, W_H_B.p);
  auto& dd = D.data;
  const auto& sd = S.data;
  dd.oMi[0] = sd.oMi[0];
  for (size_t i = 1; i < sd.oMi.size(); ++i) dd.oMi[i] = X * sd.oMi[i];
  // Spatial motion columns (linear; angular) at the world origin: (R v + p x R w; R w).
  const Eigen::Matrix3d& R = D.W_R_B;
  for (Eigen::Index j = 0; j < sd.J.cols(); ++j) {
    const Eigen::Vector3d w = R * sd.J.col(j).tail<3>();
    dd.J.col(j).head<3>() = R * sd.J.col(j).head<3>() + W_H_B.p.cross(w);
    dd.J.col(j).tail<3>() = w;
  }
  dd.com[0] = R * sd.com[0] + W_H_B.p;
  dd.Jcom.noalias() = R * sd.Jcom;
  D.nu.setZero();
  return true;
}

Pose framePose(const RobotModel& m, const RobotData& d, int frame) {
  const pinocchio::Frame& f = m.impl().model.frames[static_cast<size_t>(frame)];
  const pinocchio::SE3 oMf = d.impl().data.oMi[f.parentJoint] * f.placement;
  Pose P;
  P.p = oMf.translation();
  P.R = oMf.rotation();
  return P;
}

namespace {
// Our columns from Pinocchio's: base block times blockdiag(R^T, R^T), joints permuted.
template <class Src, class Dst>
void convertColumns(const RobotModel& m, const Eigen::Matrix3d& W_R_B, const Src& Jp, Dst& J) {
  const auto& M = m.impl();
  const Eigen::Matrix3d Rt = W_R_B.transpose();
  J.template leftCols<3>() = Jp.template leftCols<3>().lazyProduct(Rt);
  J.template middleCols<3>(3) = Jp.template middleCols<3>(3).lazyProduct(Rt);
  for (int i = 0; i < m.nJoints(); ++i) J.col(6 + i) = Jp.col(M.idx_v[i]);
}
}  // namespace

void frameJacobian(const RobotModel& m, RobotData& d, int frame, Eigen::Ref<Eigen::MatrixXd> J) {
  auto& D = d.impl();
  DCMWALK_DEBUG_ASSERT(J.rows() == 6 && J.cols() == m.nv());
  D.J_pin.setZero();
  pinocchio::getFrameJacobian(m.impl().model, D.data, static_cast<pinocchio::FrameIndex>(frame),
                              pinocchio::LOCAL_WORLD_ALIGNED, D.J_pin);
  convertColumns(m, D.W_R_B, D.J_pin, J);
}

Vector6d frameVelocity(const RobotModel& m, RobotData& d, int frame) {
  auto& D = d.impl();
  D.J_pin.setZero();
  pinocchio::getFrameJacobian(m.impl().model, D.data, static_cast<pinocchio::FrameIndex>(frame),
                              pinocchio::LOCAL_WORLD_ALIGNED, D.J_pin);
  convertColumns(m, D.W_R_B, D.J_pin, D.J_tmp);
  return D.J_tmp * D.nu;
}

Eigen::Vector3d comPosition(const RobotModel&, const RobotData& d) { return d.impl().data.com[0]; }

void comJacobian(const RobotModel& m, const RobotData& d, Eigen::Ref<Eigen::MatrixXd> J) {
  DCMWALK_DEBUG_ASSERT(J.rows() == 3 && J.cols() == m.nv());
  convertColumns(m, d.impl().W_R_B, d.impl().data.Jcom, J);
}

void centroidalMomentumMatrix(const RobotModel& m, RobotData& d, Eigen::Ref<Eigen::MatrixXd> A) {
  auto& D = d.impl();
  DCMWALK_DEBUG_ASSERT(A.rows() == 6 && A.cols() == m.nv());
  // data.Ag: h_G = Ag v_pin, at the CoM with world-aligned axes; its base columns act on the base-local twist.
  pinocchio::computeCentroidalMap(m.impl().model, D.data, D.q);
  convertColumns(m, D.W_R_B, D.data.Ag, A);
}

Vector6d centroidalMomentum(const RobotModel& m, RobotData& d) {
  const auto& M = m.impl();
  auto& D = d.impl();
  // nu_pin = blockdiag(W_R_B^T, W_R_B^T, I) nu, joints permuted into Pinocchio's order.
  D.v_pin.setZero();
  D.v_pin.head<3>() = D.W_R_B.transpose() * D.nu.head<3>();
  D.v_pin.segment<3>(3) = D.W_R_B.transpose() * D.nu.segment<3>(3);
  for (int i = 0; i < m.nJoints(); ++i) D.v_pin[M.idx_v[i]] = D.nu[6 + i];
  const auto& hg = pinocchio::computeCentroidalMomentum(M.model, D.data, D.q, D.v_pin);
  Vector6d h;
  h.head<3>() = hg.linear();
  h.tail<3>() = hg.angular();
  return h;
}

Eigen::Matrix3d expSO3(const Eigen::Vector3d& w) {
  const double th = w.norm();
  const Eigen::Matrix3d W = skew(w);
  if (th < 1e-8) return Eigen::Matrix3d::Identity() + W + 0.5 * W * W;
  return Eigen::Matrix3d::Identity() + std::sin(th) / th * W + (1.0 - std::cos(th)) / (th * th) * W * W;
}

void integrate(Pose& W_H_B, Eigen::Ref<Eigen::VectorXd> s, const Eigen::Ref<const Eigen::VectorXd>& nu, double dt) {
  W_H_B.p += nu.head<3>() * dt;
  W_H_B.R = expSO3(nu.segment<3>(3) * dt) * W_H_B.R;
  // Re-orthonormalise (keeps R in SO(3) over long integrations).
  Eigen::Quaterniond q(W_H_B.R);
  q.normalize();
  W_H_B.R = q.toRotationMatrix();
  s += nu.tail(s.size()) * dt;
}

}  // namespace dcmwalk::model
