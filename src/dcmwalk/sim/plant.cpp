// MuJoCo plant (see plant.hpp). The only translation unit (with stand_episode.cpp not needing it) that includes
// MuJoCo headers.
#include "dcmwalk/sim/plant.hpp"
#include "dcmwalk/sim/mesh_hulls.hpp"
#include "dcmwalk/sim/model_cache.hpp"

#include "dcmwalk/estimation/state_estimator.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>

#include "dcmwalk/common/so3.hpp"

namespace dcmwalk::sim {

namespace {

struct Realism {
  double enc_pos_sigma = 0, enc_pos_bias = 0, enc_vel_sigma = 0;
  double ft_force_sigma = 0, ft_torque_sigma = 0, ft_force_bias = 0, ft_torque_bias = 0;
  double gyro_sigma = 0, acc_sigma = 0;
  int delay_ticks = 0;
  double mass_pct = 0;
  double fric_lo = 1, fric_hi = 1;  // multipliers of floor_friction
  // IMU orientation error W_R_imu = W_R_true exp(skew(b + w)): per-episode bias b ~ U[-bias, bias] per axis and
  // white noise w ~ N(0, sigma^2) per axis and sample [rad] (of the order of a MEMS attitude filter's: nominal
  // 0.1 deg bias, 0.06 deg noise; harsh 0.6 / 0.3 deg). Drawn from their own stream (seed-derived), so the other
  // draws of an episode are those they were before the IMU had errors.
  double imu_orient_bias = 0, imu_orient_sigma = 0;
};

Realism realismOf(const std::string& profile) {
  Realism r;
  if (profile == "nominal") {
    r = {1e-4, 2e-4, 2e-3, 0.5, 0.02, 1.0, 0.05, 1e-3, 0.02, 1, 0.02, 0.8, 1.2, 2e-3, 1e-3};
  } else if (profile == "harsh") {
    r = {5e-4, 2e-3, 1e-2, 2.0, 0.1, 5.0, 0.3, 5e-3, 0.1, 1, 0.05, 0.5, 0.8, 1e-2, 5e-3};
  }
  return r;
}

Eigen::Matrix3d mat3(const mjtNum* m9) {  // MuJoCo row-major 3x3
  Eigen::Matrix3d R;
  R << m9[0], m9[1], m9[2], m9[3], m9[4], m9[5], m9[6], m9[7], m9[8];
  return R;
}

Eigen::Matrix3d quatToMat(const mjtNum* q) {
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
}

struct SpecGuard {
  mjSpec* s = nullptr;
  ~SpecGuard() {
    if (s) mj_deleteSpec(s);
  }
};

}  // namespace

struct Plant::Impl {
  model::RobotConfig cfg;
  SimParams prm;
  Realism real;
  std::uint64_t seed = 0;
  std::mt19937_64 rng;
  std::mt19937_64 rng_imu;  // IMU orientation errors (own stream)
  std::string desc_path;

  mjModel* m = nullptr;
  mjData* d = nullptr;

  int n = 0;
  std::vector<int> qadr, dadr;
  Eigen::VectorXd home, kp, ki, kd, kv, kvi, tau_max;
  int base_body = -1, base_qadr = 0, base_dadr = 0;
  int site_l = -1, site_r = -1, site_imu = -1, site_torso = -1;
  int foot_body_l = -1, foot_body_r = -1;
  int box_l = -1, box_r = -1, floor_geom = -1;
  int gyro_adr = -1, acc_adr = -1;
  std::vector<char> fall_geom;  // per geom: a non-foot link geom whose floor contact means a fall
  std::vector<int> fall_geoms;  // their ids (body_contact_check = distance: tested by bodyGeomOnFloor)
  bool fall_by_distance = true;
  std::vector<double> mass0, inertia0;
  double friction = 1.0;

  // state of the episode
  JointCommand active, pending;
  bool have_mode = false;
  JointCommand::Mode last_mode = JointCommand::Mode::Position;
  Eigen::VectorXd integ;
  Eigen::VectorXd s_ref_from;  // position reference at the start of the tick (interpolation)
  double ramp = 1.0;           // fraction of the tick reached at the current physics step
  bool step1_fresh = false;
  double z0 = 0.0;
  bool fallen = false;
  std::string fall_reason;
  double fall_time = std::numeric_limits<double>::quiet_NaN();
  std::vector<Push> pushes;
  std::vector<int> push_body;

  // biases of this episode
  Eigen::VectorXd enc_bias;
  Vector6d ft_bias_l = Vector6d::Zero(), ft_bias_r = Vector6d::Zero();
  Eigen::Vector3d imu_bias = Eigen::Vector3d::Zero();  // [rad] rotation vector, IMU frame

  // samples
  SensorReadings sens;
  Vector6d true_l = Vector6d::Zero(), true_r = Vector6d::Zero();
  Eigen::Vector3d cop = Eigen::Vector3d::Zero();
  double cop_fz = 0.0;
  Eigen::Vector3d cop_mean = Eigen::Vector3d::Zero();  // tick average of the contact CoP (diagnostics)
  Vector6d mean_l = Vector6d::Zero(), mean_r = Vector6d::Zero();  // tick averages of the true wrenches
  Eigen::Vector3d acc_raw = Eigen::Vector3d::Zero();

  // physics profile (setProfiling): sums per physics step, and the geom pairs in contact (steps)
  bool profiling = false;
  Plant::PhysicsProfile prof;
  std::map<std::pair<int, int>, long> prof_pairs;
  void recordProfile();

  std::normal_distribution<double> normal{0.0, 1.0};
  double gauss(double sigma) { return sigma > 0 ? sigma * normal(rng) : 0.0; }
  std::normal_distribution<double> normal_imu{0.0, 1.0};
  double gaussImu(double sigma) { return sigma > 0 ? sigma * normal_imu(rng_imu) : 0.0; }
  double uniform(double lo, double hi) {
    if (hi <= lo) return lo;
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  std::map<std::string, double> effort;  // effort limits of the description's controlled joints [N m]

  void build();
  void prepareGeoms(mjSpec* s);
  void prepareJoints(mjSpec* s);
  void addConfigFrames(mjSpec* s);
  mjsBody* addFrameSite(mjSpec* s, const std::string& frame, const char* field, const std::string& site_name);
  void addFreeJoint(mjSpec* s);
  void addFootBox(mjsBody* b, double sign, const char* name);
  void addFloorAndImu(mjSpec* s);
  void setOptions(mjSpec* s);
  std::string cacheInputs() const;
  void indexJoints();
  void indexFramesAndGeoms();
  void setGains();
  void placeHome();
  void resetEpisode();
  void physicsStep(bool last);
  int bodyGeomOnFloor();
  int bodyGeomContact() const;
  void sensorsOn(bool on) {
    if (on) m->opt.disableflags &= ~mjDSBL_SENSOR;
    else m->opt.disableflags |= mjDSBL_SENSOR;
  }
  void sampleForces();
  void sampleState();
  void checkFall();
  void applyServoDamping(JointCommand::Mode mode) {
    for (int i = 0; i < n; ++i)
      m->dof_damping[dadr[i]] = cfg.joint_damping + (mode == JointCommand::Mode::Position ? kd[i] : kv[i]);
  }
  Pose sitePose(int id) const {
    Pose P;
    P.p = Eigen::Vector3d(d->site_xpos[3 * id], d->site_xpos[3 * id + 1], d->site_xpos[3 * id + 2]);
    P.R = mat3(d->site_xmat + 9 * id);
    return P;
  }
};

// ---------------------------------------------------------------------------------------------------- model build
// The description: a URDF is read as text, its mesh URIs resolved to absolute paths (package://, relative to the
// URDF's folder) and checked to exist, and MuJoCo's URDF options set so that no link and no mass is lost:
// fusestatic="false" (MuJoCo would merge the static root link into the world: Talos loses 13.5 kg that way),
// strippath="false" (meshes live in nested folders with repeated file names), balanceinertia="true". Fixed links
// are fused into their parents at compile time, after the free joint is added, which keeps every mass.
std::string urdfForMujoco(const std::string& urdf_path, bool load_meshes) {
  namespace fs = std::filesystem;
  std::ifstream in(urdf_path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string xml = ss.str();
  const std::string base_dir = fs::path(urdf_path).parent_path().string();
  // Mesh file names: <mesh filename="..."/>.
  static const std::regex mesh_re("(<mesh\\s+[^>]*filename\\s*=\\s*\")([^\"]*)(\")");
  std::string out;
  auto it = std::sregex_iterator(xml.begin(), xml.end(), mesh_re);
  size_t last = 0;
  for (; it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    std::string file = m[2].str();
    if (load_meshes) {
      file = model::RobotConfig::resolvePath(file, "robot.description (mesh)", base_dir);
      std::string ext = fs::path(file).extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
      if (!fs::exists(file))
        throw ConfigError("robot.description: expected every mesh of " + urdf_path + " to exist, got '" +
                          m[2].str() + "' -> '" + file + "' (no such file; sim.load_meshes=false runs without meshes)");
      if (ext != ".stl" && ext != ".obj" && ext != ".msh")
        throw ConfigError("robot.description: expected meshes MuJoCo reads (.stl, .obj, .msh), got '" + file +
                          "' in " + urdf_path + " (convert it, or sim.load_meshes=false)");
    }
    out += xml.substr(last, m.position(0) - last) + m[1].str() + file + m[3].str();
    last = m.position(0) + m.length(0);
  }
  out += xml.substr(last);
  static const std::regex robot_re("<robot\\b[^>]*>");
  std::smatch rm;
  if (!std::regex_search(out, rm, robot_re))
    throw ConfigError("robot.description: expected a URDF <robot> element in " + urdf_path + ", got none");
  const std::string opts =
      "<mujoco><compiler fusestatic=\"false\" strippath=\"false\" balanceinertia=\"true\" "
      "discardvisual=\"false\"/></mujoco>";
  out.insert(rm.position(0) + rm.length(0), opts);
  return out;
}

namespace {
bool isUrdf(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".urdf";
}
}  // namespace

mjSpec* parseDescription(const model::RobotConfig& cfg, const std::string& desc_path, bool load_meshes) {
  if (!std::filesystem::exists(desc_path))
    throw ConfigError(expectedGot("robot.description", "an existing URDF or MJCF file", "'" + desc_path + "'"));
  char err[1024] = {0};
  mjSpec* s = isUrdf(desc_path) ? mj_parseXMLString(urdfForMujoco(desc_path, load_meshes).c_str(), nullptr, err,
                                                    sizeof(err))
                                : mj_parseXML(desc_path.c_str(), nullptr, err, sizeof(err));
  if (!s)
    throw ConfigError("robot.description: expected a URDF or MJCF file MuJoCo can load, got '" + desc_path +
                      "' (" + err + ")");
  (void)cfg;
  return s;
}

void writeDescriptionMjcf(const model::RobotConfig& robot, const std::string& path) {
  // mj_loadXML of the description (a URDF as given to the plant: resolved mesh paths, no mass lost), then
  // mj_saveLastXML: the MJCF MuJoCo itself writes.
  const std::string desc = robot.descriptionPath();
  if (!std::filesystem::exists(desc))
    throw ConfigError(expectedGot("robot.description", "an existing URDF or MJCF file", "'" + desc + "'"));
  std::string src = desc;
  if (isUrdf(desc)) {
    src = path + ".src.urdf";
    std::ofstream(src) << urdfForMujoco(desc, true);
  }
  char err[1024] = {0};
  mjModel* m = mj_loadXML(src.c_str(), nullptr, err, sizeof(err));
  if (src != desc) std::filesystem::remove(src);
  if (!m) throw ConfigError("robot.description: MuJoCo cannot load '" + desc + "' (" + err + ")");
  const int ok = mj_saveLastXML(path.c_str(), m, err, sizeof(err));
  mj_deleteModel(m);
  if (!ok) throw ConfigError("out: cannot write the MJCF '" + path + "' (" + err + ")");
}

void Plant::Impl::prepareGeoms(mjSpec* s) {
  // Meshes are visual; the description's collision geoms (any type) only signal falls (contype 2, floor
  // affinity); without meshes (sim.load_meshes=false) every mesh geom is removed.
  std::vector<mjsElement*> dead;
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_GEOM); e; e = mjs_nextElement(s, e)) {
    mjsGeom* geom = mjs_asGeom(e);
    if (geom->type == mjGEOM_MESH && !prm.load_meshes) {
      dead.push_back(e);
      continue;
    }
    const bool collision = geom->contype != 0 || geom->conaffinity != 0;
    geom->contype = prm.fall_on_body_contact && collision ? 2 : 0;
    geom->conaffinity = 0;
    geom->group = collision ? 0 : 1;
  }
  for (auto* e : dead) mjs_delete(s, e);
  if (!prm.load_meshes) {
    std::vector<mjsElement*> meshes;
    for (mjsElement* e = mjs_firstElement(s, mjOBJ_MESH); e; e = mjs_nextElement(s, e)) meshes.push_back(e);
    for (auto* e : meshes) mjs_delete(s, e);
  }
}

void Plant::Impl::prepareJoints(mjSpec* s) {
  // Controlled joints get damping/armature, the others are removed (rigid at 0).
  std::set<std::string> controlled(cfg.controlled_joints.begin(), cfg.controlled_joints.end());
  std::set<std::string> found;
  std::vector<mjsElement*> dead_joints;
  for (mjsElement* e = mjs_firstElement(s, mjOBJ_JOINT); e; e = mjs_nextElement(s, e)) {
    mjsJoint* j = mjs_asJoint(e);
    const std::string name = mjs_getString(mjs_getName(e));
    if (j->type == mjJNT_FREE) continue;
    if (!controlled.count(name)) {
      dead_joints.push_back(e);
      continue;
    }
    if (j->type != mjJNT_HINGE && j->type != mjJNT_SLIDE)
      throw ConfigError("robot.controlled_joints: expected 1-DOF joints, got '" + name + "' of another type");
    found.insert(name);
    for (double& c : j->damping) c = 0.0;
    j->damping[0] = cfg.joint_damping;
    j->armature = cfg.joint_armature;
    j->frictionloss = 0.0;
    if (j->actfrcrange[1] > 0) effort[name] = j->actfrcrange[1];
  }
  for (const auto& name : cfg.controlled_joints)
    if (!found.count(name))
      throw ConfigError("robot.controlled_joints: expected joints of " + desc_path + ", got unknown joint '" +
                        name + "'");
  for (auto* e : dead_joints) mjs_delete(s, e);
}

void Plant::Impl::addConfigFrames(mjSpec* s) {
  // Frames of the robot file: sites at a fixed offset in their parent link.
  for (const auto& f : cfg.frames) {
    mjsBody* parent = mjs_findBody(s, f.parent.c_str());
    if (!parent)
      throw ConfigError("robot.frames." + f.name + ".parent: expected a link of " + desc_path +
                        ", got unknown link '" + f.parent + "'");
    if (mjs_findBody(s, f.name.c_str()) || mjs_findElement(s, mjOBJ_SITE, f.name.c_str()))
      throw ConfigError("robot.frames." + f.name + ": expected a new frame name, got one that " + desc_path +
                        " already has");
    mjsSite* site = mjs_addSite(parent, nullptr);
    mjs_setName(site->element, f.name.c_str());
    const Eigen::Quaterniond q(f.rotation());
    for (int k = 0; k < 3; ++k) site->pos[k] = f.xyz[k];
    site->quat[0] = q.w(), site->quat[1] = q.x(), site->quat[2] = q.y(), site->quat[3] = q.z();
    site->size[0] = 0.005;
    site->group = 3;
  }
}

mjsBody* Plant::Impl::addFrameSite(mjSpec* s, const std::string& frame, const char* field,
                                   const std::string& site_name) {
  // Frames: links (bodies) of the description, or sites (of an MJCF, or of the robot file's frames).
  mjsBody* b = mjs_findBody(s, frame.c_str());
  if (!b) {
    mjsElement* e = mjs_findElement(s, mjOBJ_SITE, frame.c_str());
    if (!e)
      throw ConfigError(std::string("robot.") + field + ": expected a frame of " + desc_path +
                        ", got unknown frame '" + frame + "'");
    // A static child body at the site's pose (fused back at compile time) carries our site and, for the soles,
    // the foot box.
    mjsSite* src = mjs_asSite(e);
    b = mjs_addBody(mjs_getParent(e), nullptr);
    mjs_setName(b->element, ("dcm_frame_" + frame).c_str());
    for (int k = 0; k < 3; ++k) b->pos[k] = src->pos[k];
    for (int k = 0; k < 4; ++k) b->quat[k] = src->quat[k];
    b->alt = src->alt;
  }
  mjsSite* site = mjs_addSite(b, nullptr);
  mjs_setName(site->element, site_name.c_str());
  site->size[0] = 0.005;
  site->group = 3;
  return b;
}

void Plant::Impl::addFreeJoint(mjSpec* s) {
  mjsBody* base = mjs_findBody(s, cfg.base_frame.c_str());
  if (!base)
    throw ConfigError("robot.base_frame: expected a link of " + desc_path + ", got unknown frame '" +
                      cfg.base_frame + "'");
  for (mjsElement* e = mjs_firstChild(base, mjOBJ_JOINT, 0); e; e = mjs_nextChild(base, e, 0))
    if (mjs_asJoint(e)->type == mjJNT_FREE) return;  // the description's own floating joint
  mjsJoint* fj = mjs_addFreeJoint(base);
  mjs_setName(fj->element, "dcm_floating_base");
}

void Plant::Impl::addFootBox(mjsBody* b, double sign, const char* name) {
  // Foot collision box: bottom face on the sole plane.
  const double h = prm.foot_box_height;
  mjsGeom* box = mjs_addGeom(b, nullptr);
  mjs_setName(box->element, name);
  box->type = mjGEOM_BOX;
  box->size[0] = 0.5 * cfg.foot_length;
  box->size[1] = 0.5 * cfg.foot_width;
  box->size[2] = 0.5 * h;
  box->pos[0] = cfg.foot_offset_x;
  box->pos[1] = sign * cfg.foot_offset_y;
  box->pos[2] = 0.5 * h;
  box->quat[0] = 1;
  box->quat[1] = box->quat[2] = box->quat[3] = 0;
  box->contype = 1;
  box->conaffinity = 0;
  box->condim = prm.torsional_friction > 0 ? 4 : 3;  // 4: sliding and torsional friction (SimParams)
  if (prm.torsional_friction > 0) box->friction[1] = prm.torsional_friction;
  box->solref[0] = prm.contact_timeconst;  // contact stiffness: the sole's compliance
  box->solref[1] = prm.contact_dampratio;
  box->mass = 0;
  box->density = 0;
  box->group = 2;
  box->rgba[0] = 0.2f, box->rgba[1] = 0.6f, box->rgba[2] = 0.9f, box->rgba[3] = 0.4f;
}

void Plant::Impl::addFloorAndImu(mjSpec* s) {
  mjsBody* world = mjs_findBody(s, "world");
  mjsGeom* floor = mjs_addGeom(world, nullptr);
  mjs_setName(floor->element, "dcm_floor");
  floor->type = mjGEOM_PLANE;
  floor->size[0] = floor->size[1] = 0;
  floor->size[2] = 0.05;
  floor->contype = 0;
  floor->conaffinity = 3;
  floor->condim = prm.torsional_friction > 0 ? 4 : 3;
  floor->friction[0] = prm.floor_friction;
  if (prm.torsional_friction > 0) floor->friction[1] = prm.torsional_friction;
  mjsSensor* gyro = mjs_addSensor(s);
  gyro->type = mjSENS_GYRO;
  gyro->objtype = mjOBJ_SITE;
  mjs_setString(gyro->objname, "dcm_imu");
  mjs_setName(gyro->element, "dcm_gyro");
  mjsSensor* acc = mjs_addSensor(s);
  acc->type = mjSENS_ACCELEROMETER;
  acc->objtype = mjOBJ_SITE;
  mjs_setString(acc->objname, "dcm_imu");
  mjs_setName(acc->element, "dcm_acc");
}

void Plant::Impl::setOptions(mjSpec* s) {
  s->compiler.inertiafromgeom = mjINERTIAFROMGEOM_FALSE;
  s->compiler.fusestatic = 1;  // after the free joint: fixed links merge into their parents with their masses
  s->compiler.balanceinertia = 1;
  s->compiler.discardvisual = 0;
  s->strippath = 0;
  s->option.timestep = prm.physics_dt;
  // Friction: elliptic cones with a high impedance ratio make MuJoCo's soft contacts stick instead of creeping
  // (with the defaults, a loaded foot creeps by millimetres per step, which a stiff position-controlled robot
  // turns into internal forces between its feet); optional no-slip iterations remove the residual creep.
  s->option.cone = prm.contact_cone == "elliptic" ? mjCONE_ELLIPTIC : mjCONE_PYRAMIDAL;
  s->option.impratio = prm.contact_impratio;
  s->option.noslip_iterations = prm.noslip_iterations;
}

void Plant::Impl::indexJoints() {
  n = static_cast<int>(cfg.controlled_joints.size());
  qadr.resize(n);
  dadr.resize(n);
  tau_max.resize(n);
  for (int i = 0; i < n; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, cfg.controlled_joints[i].c_str());
    DCMWALK_CHECK(j >= 0, "joint lost in compilation: " << cfg.controlled_joints[i]);
    qadr[i] = m->jnt_qposadr[j];
    dadr[i] = m->jnt_dofadr[j];
    if (!cfg.torque_limits.empty()) {
      tau_max[i] = cfg.torque_limits[i];
    } else if (effort.count(cfg.controlled_joints[i])) {
      tau_max[i] = effort[cfg.controlled_joints[i]];
    } else {
      throw ConfigError("robot.torque_limits: expected limits (the description has no effort limit for '" +
                        cfg.controlled_joints[i] + "'), got none");
    }
  }
  base_body = mj_name2id(m, mjOBJ_BODY, cfg.base_frame.c_str());
  DCMWALK_CHECK(base_body >= 0 && m->body_jntadr[base_body] >= 0, "base body has no free joint");
  const int fj = m->body_jntadr[base_body];
  DCMWALK_CHECK(m->jnt_type[fj] == mjJNT_FREE, "first joint of the base is not free");
  base_qadr = m->jnt_qposadr[fj];
  base_dadr = m->jnt_dofadr[fj];
}

void Plant::Impl::indexFramesAndGeoms() {
  site_l = mj_name2id(m, mjOBJ_SITE, "dcm_l_sole");
  site_r = mj_name2id(m, mjOBJ_SITE, "dcm_r_sole");
  site_imu = mj_name2id(m, mjOBJ_SITE, "dcm_imu");
  site_torso = mj_name2id(m, mjOBJ_SITE, "dcm_torso");
  box_l = mj_name2id(m, mjOBJ_GEOM, "dcm_l_foot_box");
  box_r = mj_name2id(m, mjOBJ_GEOM, "dcm_r_foot_box");
  floor_geom = mj_name2id(m, mjOBJ_GEOM, "dcm_floor");
  foot_body_l = m->site_bodyid[site_l];
  foot_body_r = m->site_bodyid[site_r];
  gyro_adr = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "dcm_gyro")];
  acc_adr = m->sensor_adr[mj_name2id(m, mjOBJ_SENSOR, "dcm_acc")];
  fall_geom.assign(m->ngeom, 0);
  fall_geoms.clear();
  fall_by_distance = prm.body_contact_check == "distance";
  for (int gi = 0; gi < m->ngeom; ++gi) {
    if (m->geom_contype[gi] != 2) continue;
    const int b = m->geom_bodyid[gi];
    if (b == foot_body_l || b == foot_body_r) {
      m->geom_contype[gi] = 0;
    } else {
      fall_geom[gi] = 1;
      fall_geoms.push_back(gi);
      if (fall_by_distance) m->geom_contype[gi] = 0;  // out of MuJoCo's collision: tested by bodyGeomOnFloor
    }
  }
  mass0.assign(m->body_mass, m->body_mass + m->nbody);
  inertia0.assign(m->body_inertia, m->body_inertia + 3 * m->nbody);
}

void Plant::Impl::setGains() {
  // Per-joint lists override the scalar defaults.
  auto gains = [&](const std::vector<double>& per_joint, double scalar) {
    Eigen::VectorXd k = Eigen::VectorXd::Constant(n, scalar);
    if (!per_joint.empty()) k = Eigen::Map<const Eigen::VectorXd>(per_joint.data(), n);
    return k;
  };
  kp = gains(cfg.position_kp, prm.position_kp);
  ki = gains(cfg.position_ki, prm.position_ki);
  kd = gains(cfg.position_kd, prm.position_kd);
  kv = gains(cfg.velocity_kp, prm.velocity_kp);
  kvi = gains(cfg.velocity_ki, prm.velocity_ki);
  home.resize(n);
  for (int i = 0; i < n; ++i) home[i] = cfg.home_posture_deg[i] * M_PI / 180.0;
}

// Hull meshes are kept only if no body's mass, centre of mass or inertia moved (a description whose geoms give
// the inertia keeps its meshes as decoded).
static bool sameInertias(const mjModel* a, const mjModel* b) {
  if (a->nbody != b->nbody) return false;
  auto same = [](const mjtNum* x, const mjtNum* y, int n) { return std::equal(x, x + n, y); };
  return same(a->body_mass, b->body_mass, a->nbody) && same(a->body_inertia, b->body_inertia, 3 * a->nbody) &&
         same(a->body_ipos, b->body_ipos, 3 * a->nbody) && same(a->body_iquat, b->body_iquat, 4 * a->nbody);
}

// What made the spec, for the model cache (sim/model_cache.hpp): this file's build and mesh_hulls.cpp's (their
// code edits the spec), the description's path and text, every field of the robot file (its schema and its frames)
// and of the sim parameters.
std::string Plant::Impl::cacheInputs() const {
  std::ifstream in(desc_path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf() << "\n" << dumpParams(cfg) << "\n" << dumpParams(prm) << "\n";
  text.precision(17);
  for (const auto& f : cfg.frames)
    text << f.name << " " << f.parent << " " << f.xyz.transpose() << " " << f.rpy_deg.transpose() << "\n";
  return std::string("dcmwalk " DCMWALK_VERSION ", plant.cpp built " __DATE__ " " __TIME__ ", ") + meshHullsBuild() +
         "\n" + desc_path + "\n" + text.str();
}

void Plant::Impl::build() {
  desc_path = cfg.descriptionPath();
  SpecGuard g;
  g.s = parseDescription(cfg, desc_path, prm.load_meshes);
  mjSpec* s = g.s;
  prepareGeoms(s);
  prepareJoints(s);
  addConfigFrames(s);
  addFreeJoint(s);
  mjsBody* lb = addFrameSite(s, cfg.left_sole_frame, "left_sole_frame", "dcm_l_sole");
  mjsBody* rb = addFrameSite(s, cfg.right_sole_frame, "right_sole_frame", "dcm_r_sole");
  addFrameSite(s, cfg.imu_frame, "imu_frame", "dcm_imu");
  addFrameSite(s, cfg.torso_frame, "torso_frame", "dcm_torso");
  addFootBox(lb, +1.0, "dcm_l_foot_box");
  addFootBox(rb, -1.0, "dcm_r_foot_box");
  addFloorAndImu(s);
  setOptions(s);
  if (prm.mesh_shapes == "auto") prm.mesh_shapes = "hulls";  // one cache entry for both names of the same model
  SpecRefinement hulls;
  if (prm.mesh_shapes == "hulls")
    hulls = {[](mjSpec* spec, const mjModel* full) { replaceMeshesByHulls(spec, full); }, sameInertias};
  m = compileCached(s, prm.model_cache ? modelCacheDir() : std::string(), cacheInputs(), hulls);
  if (!m)
    throw ConfigError("robot.description: expected a model MuJoCo can compile, got '" + desc_path + "' (" +
                      mjs_getError(s) + ")");
  d = mj_makeData(m);
  indexJoints();
  indexFramesAndGeoms();
  setGains();
}

void Plant::Impl::placeHome() {
  mju_zero(d->qvel, m->nv);
  for (int k = 0; k < m->nq; ++k) d->qpos[k] = m->qpos0[k];
  double* qb = d->qpos + base_qadr;
  qb[0] = qb[1] = qb[2] = 0;
  qb[3] = 1;
  qb[4] = qb[5] = qb[6] = 0;
  for (int i = 0; i < n; ++i) d->qpos[qadr[i]] = home[i];
  mj_kinematics(m, d);
  // Level the left sole (heading kept along x): R_B' = Rz(yaw_L) R_L^T R_B.
  const Eigen::Matrix3d R_L = mat3(d->site_xmat + 9 * site_l);
  const Eigen::Matrix3d R_B = mat3(d->xmat + 9 * base_body);
  const Eigen::Matrix3d R_B_new = rotZ(0.0) * R_L.transpose() * R_B;
  Eigen::Quaterniond qn(R_B_new);
  qb[3] = qn.w(), qb[4] = qn.x(), qb[5] = qn.y(), qb[6] = qn.z();
  mj_kinematics(m, d);
  // Lowest corner of the foot boxes at z = 0, soles centred on the origin in x, y.
  double zmin = std::numeric_limits<double>::infinity();
  for (int gid : {box_l, box_r}) {
    const Eigen::Matrix3d R = mat3(d->geom_xmat + 9 * gid);
    const Eigen::Vector3d c(d->geom_xpos[3 * gid], d->geom_xpos[3 * gid + 1], d->geom_xpos[3 * gid + 2]);
    const Eigen::Vector3d hs(m->geom_size[3 * gid], m->geom_size[3 * gid + 1], m->geom_size[3 * gid + 2]);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner(k & 1 ? hs.x() : -hs.x(), k & 2 ? hs.y() : -hs.y(), k & 4 ? hs.z() : -hs.z());
      zmin = std::min(zmin, (c + R * corner).z());
    }
  }
  const Eigen::Vector3d mid = 0.5 * (Eigen::Vector3d(d->site_xpos + 3 * site_l) + Eigen::Vector3d(d->site_xpos + 3 * site_r));
  qb[0] -= mid.x();
  qb[1] -= mid.y();
  qb[2] -= zmin;
}

void Plant::Impl::resetEpisode() {
  rng.seed(seed);
  normal.reset();
  rng_imu.seed(seed ^ 0x494d552d6f726965ULL);
  normal_imu.reset();
  for (int k = 0; k < 3; ++k)
    imu_bias[k] = real.imu_orient_bias > 0
                      ? std::uniform_real_distribution<double>(-real.imu_orient_bias, real.imu_orient_bias)(rng_imu)
                      : 0.0;
  mj_resetData(m, d);
  // Model perturbations (the controller keeps the nominal model).
  friction = prm.floor_friction * uniform(real.fric_lo, real.fric_hi);
  for (int gid : {floor_geom, box_l, box_r}) {
    m->geom_friction[3 * gid] = friction;
    if (prm.torsional_friction > 0)
      m->geom_friction[3 * gid + 1] = prm.torsional_friction * friction / prm.floor_friction;
  }
  for (int b = 1; b < m->nbody; ++b) {
    const double f = 1.0 + uniform(-real.mass_pct, real.mass_pct);
    m->body_mass[b] = mass0[b] * f;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] = inertia0[3 * b + k] * f;
  }
  mj_setConst(m, d);
  enc_bias.resize(n);
  for (int i = 0; i < n; ++i) enc_bias[i] = uniform(-real.enc_pos_bias, real.enc_pos_bias);
  for (int k = 0; k < 3; ++k) {
    ft_bias_l[k] = uniform(-real.ft_force_bias, real.ft_force_bias);
    ft_bias_r[k] = uniform(-real.ft_force_bias, real.ft_force_bias);
    ft_bias_l[3 + k] = uniform(-real.ft_torque_bias, real.ft_torque_bias);
    ft_bias_r[3 + k] = uniform(-real.ft_torque_bias, real.ft_torque_bias);
  }

  placeHome();
  mj_forward(m, d);
  step1_fresh = true;
  z0 = d->xpos[3 * base_body + 2];
  fallen = false;
  fall_reason.clear();
  fall_time = std::numeric_limits<double>::quiet_NaN();
  active.mode = JointCommand::Mode::Position;
  active.s_des = home;
  active.s_dot_des = Eigen::VectorXd::Zero(n);
  pending = active;
  last_mode = active.mode;
  applyServoDamping(active.mode);
  integ = Eigen::VectorXd::Zero(n);
  s_ref_from = home;
  ramp = 1.0;
  sens = SensorReadings{};
  sens.s.resize(n);
  sens.s_dot.resize(n);
  sampleForces();
  mean_l = true_l;
  mean_r = true_r;
  cop_mean = cop;
  sampleState();
}

void Plant::Impl::physicsStep(bool last) {
  // Sensors only where sampled (sim.sensors_every_step = false): the accelerometer at the tick's last mj_step2,
  // the gyro at the end-of-tick mj_step1 (Plant::step); they do not act on the dynamics.
  if (!step1_fresh) {
    sensorsOn(prm.sensors_every_step);
    mj_step1(m, d);
  }
  step1_fresh = false;
  // Pushes.
  for (int b : push_body) mju_zero(d->xfrc_applied + 6 * b, 6);
  for (size_t k = 0; k < pushes.size(); ++k) {
    const Push& p = pushes[k];
    if (d->time >= p.t_start - 1e-12 && d->time < p.t_start + p.duration - 1e-12)
      for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * push_body[k] + a] += p.W_force[a];
  }
  // Servo torques at the physics rate. The velocity-feedback part (-kd s_dot, resp. -kv s_dot) is applied
  // through MuJoCo's implicit joint damping (dof_damping = joint_damping + gain, see applyServoDamping), which
  // keeps stiff servos stable on light joints; the explicit part is saturated so that the total stays within
  // the torque limit at the current velocity.
  const double dt = m->opt.timestep;
  const bool pos_mode = active.mode == JointCommand::Mode::Position;
  for (int i = 0; i < n; ++i) {
    const double q = d->qpos[qadr[i]], qd = d->qvel[dadr[i]];
    double tau, damp;
    if (pos_mode) {
      const double s_ref = prm.position_interpolation && s_ref_from.size() == n
                               ? s_ref_from[i] + ramp * (active.s_des[i] - s_ref_from[i])
                               : active.s_des[i];
      const double e = s_ref - q;
      integ[i] += e * dt;
      if (ki[i] > 0) integ[i] = std::clamp(integ[i], -tau_max[i] / ki[i], tau_max[i] / ki[i]);
      tau = kp[i] * e + ki[i] * integ[i] + kd[i] * active.s_dot_des[i];
      damp = kd[i] * qd;
    } else {
      const double e = active.s_dot_des[i] - qd;
      integ[i] += e * dt;
      if (kvi[i] > 0) integ[i] = std::clamp(integ[i], -tau_max[i] / kvi[i], tau_max[i] / kvi[i]);
      tau = kv[i] * active.s_dot_des[i] + kvi[i] * integ[i];
      damp = kv[i] * qd;
    }
    d->qfrc_applied[dadr[i]] = std::clamp(tau, -tau_max[i] + damp, tau_max[i] + damp);
  }
  const int bad_before = d->warning[mjWARN_BADQACC].number;
  sensorsOn(prm.sensors_every_step || last);
  mj_step2(m, d);
  sensorsOn(true);
  if (profiling) recordProfile();
  if (d->warning[mjWARN_BADQACC].number != bad_before && !fallen) {
    fallen = true;
    fall_reason = "numerical instability";
    fall_time = d->time;
  }
  if (!fallen && prm.fall_on_body_contact) {
    const int g = fall_by_distance ? bodyGeomOnFloor() : bodyGeomContact();
    if (g >= 0) {
      fallen = true;
      fall_reason = std::string("link '") + mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]) + "' touched the floor";
      fall_time = d->time;
    }
  }
}

// A description collision geom in contact with the floor among MuJoCo's contacts of this step (-1: none).
int Plant::Impl::bodyGeomContact() const {
  for (int c = 0; c < d->ncon; ++c) {
    const int g0 = d->contact[c].geom[0], g1 = d->contact[c].geom[1];
    if (g0 < 0 || g1 < 0) continue;
    if (g0 == floor_geom && fall_geom[g1]) return g1;
    if (g1 == floor_geom && fall_geom[g0]) return g0;
  }
  return -1;
}

// The same test without MuJoCo's collision pipeline, at the positions of this step's contacts (the geom poses of
// mj_step1's kinematics; mj_step2 does not recompute them): MuJoCo's bounding-sphere filter against the floor
// plane, then the signed distance of the geom to the floor (mj_geomDistance, MuJoCo's own narrow phase); a touch
// is a distance below the pair's margin, as for a contact.
int Plant::Impl::bodyGeomOnFloor() {
  const mjtNum* p0 = d->geom_xpos + 3 * floor_geom;
  const mjtNum* R = d->geom_xmat + 9 * floor_geom;  // row-major: the plane's normal is the third column
  for (int g : fall_geoms) {
    const mjtNum margin = std::max(m->geom_margin[g], m->geom_margin[floor_geom]);
    const mjtNum* c = d->geom_xpos + 3 * g;
    const mjtNum h = R[2] * (c[0] - p0[0]) + R[5] * (c[1] - p0[1]) + R[8] * (c[2] - p0[2]);
    if (h - m->geom_rbound[g] > margin) continue;
    if (mj_geomDistance(m, d, g, floor_geom, margin, nullptr) < margin) return g;
  }
  return -1;
}

void Plant::Impl::recordProfile() {
  ++prof.steps;
  int iters = 0;
  for (int k = 0; k < std::max(1, static_cast<int>(d->nisland)) && k < mjNISLAND; ++k) iters += d->solver_niter[k];
  prof.contacts += d->ncon, prof.efc_rows += d->nefc, prof.solver_iterations += iters;
  prof.max_contacts = std::max(prof.max_contacts, static_cast<int>(d->ncon));
  prof.max_efc_rows = std::max(prof.max_efc_rows, static_cast<int>(d->nefc));
  prof.max_solver_iterations = std::max(prof.max_solver_iterations, iters);
  for (int c = 0; c < d->ncon; ++c) {
    const int g0 = d->contact[c].geom[0], g1 = d->contact[c].geom[1];
    ++prof_pairs[{std::min(g0, g1), std::max(g0, g1)}];
  }
}

void Plant::Impl::sampleForces() {
  // Ground wrenches on the feet from the contact forces of the last step (consistent contact set/positions).
  Eigen::Vector3d fL = Eigen::Vector3d::Zero(), tL = Eigen::Vector3d::Zero();
  Eigen::Vector3d fR = Eigen::Vector3d::Zero(), tR = Eigen::Vector3d::Zero();
  const Eigen::Vector3d pL(d->site_xpos + 3 * site_l), pR(d->site_xpos + 3 * site_r);
  Eigen::Vector3d cop_num = Eigen::Vector3d::Zero();
  double fz_sum = 0.0;
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.efc_address < 0) continue;
    const int g0 = con.geom[0], g1 = con.geom[1];
    int foot = -1;
    double sign = 0;
    if (g0 == floor_geom && (g1 == box_l || g1 == box_r)) foot = g1, sign = +1;  // force on geom[1]
    else if (g1 == floor_geom && (g0 == box_l || g0 == box_r)) foot = g0, sign = -1;
    if (foot < 0) continue;
    mjtNum f6[6];
    mj_contactForce(m, d, c, f6);
    const Eigen::Matrix3d F = mat3(con.frame);  // rows: normal, tangent 1, tangent 2
    const Eigen::Vector3d f = sign * (F.transpose() * Eigen::Vector3d(f6[0], f6[1], f6[2]));
    const Eigen::Vector3d tq = sign * (F.transpose() * Eigen::Vector3d(f6[3], f6[4], f6[5]));
    const Eigen::Vector3d p(con.pos);
    if (foot == box_l) {
      fL += f;
      tL += (p - pL).cross(f) + tq;
    } else {
      fR += f;
      tR += (p - pR).cross(f) + tq;
    }
    cop_num += f.z() * p;
    fz_sum += f.z();
  }
  const Eigen::Matrix3d RL = mat3(d->site_xmat + 9 * site_l), RR = mat3(d->site_xmat + 9 * site_r);
  true_l << RL.transpose() * fL, RL.transpose() * tL;
  true_r << RR.transpose() * fR, RR.transpose() * tR;
  cop_fz = fz_sum;
  if (fz_sum > 1e-6) cop = cop_num / fz_sum;
  acc_raw = Eigen::Vector3d(d->sensordata + acc_adr);
}

void Plant::Impl::sampleState() {
  sens.t = d->time;
  for (int i = 0; i < n; ++i) {
    sens.s[i] = d->qpos[qadr[i]] + enc_bias[i] + gauss(real.enc_pos_sigma);
    sens.s_dot[i] = d->qvel[dadr[i]] + gauss(real.enc_vel_sigma);
  }
  const Eigen::Vector3d imu_err(imu_bias.x() + gaussImu(real.imu_orient_sigma),
                                imu_bias.y() + gaussImu(real.imu_orient_sigma),
                                imu_bias.z() + gaussImu(real.imu_orient_sigma));
  sens.W_R_imu = mat3(d->site_xmat + 9 * site_imu) * model::expSO3(imu_err);
  for (int k = 0; k < 3; ++k) {
    sens.imu_omega[k] = d->sensordata[gyro_adr + k] + gauss(real.gyro_sigma);
    sens.imu_acc[k] = acc_raw[k] + gauss(real.acc_sigma);
  }
  for (int k = 0; k < 6; ++k) {
    const double sig = k < 3 ? real.ft_force_sigma : real.ft_torque_sigma;
    const double wl = prm.ft_tick_average ? mean_l[k] : true_l[k];
    const double wr = prm.ft_tick_average ? mean_r[k] : true_r[k];
    sens.L_f_left[k] = wl + ft_bias_l[k] + gauss(sig);
    sens.R_f_right[k] = wr + ft_bias_r[k] + gauss(sig);
  }
  // Contacts with hysteresis on the measured normal force.
  auto hyst = [&](bool was, double fz) {
    if (was) return fz >= prm.contact_off_force;
    return fz > prm.contact_on_force;
  };
  sens.left_contact = hyst(sens.left_contact, sens.L_f_left[2]);
  sens.right_contact = hyst(sens.right_contact, sens.R_f_right[2]);
  // ZMP on the floor plane z = 0 from the measured wrenches (the estimator's function).
  Eigen::Vector2d z;
  sens.zmp_valid = estimation::zmpFromWrenches(sitePose(site_l), sens.L_f_left, sitePose(site_r), sens.R_f_right, 0.0,
                                               std::max(1.0, prm.contact_off_force), z);
  if (sens.zmp_valid) sens.W_p_zmp = Eigen::Vector3d(z.x(), z.y(), 0.0);
  checkFall();
}

void Plant::Impl::checkFall() {
  if (fallen) return;
  const double z = d->xpos[3 * base_body + 2];
  const double tilt = std::acos(std::clamp(d->xmat[9 * base_body + 8], -1.0, 1.0)) * 180.0 / M_PI;
  bool finite = true;
  for (int k = 0; k < m->nq; ++k) finite = finite && std::isfinite(d->qpos[k]);
  if (!finite) {
    fallen = true;
    fall_reason = "numerical instability";
  } else if (z < z0 - prm.fall_height_drop) {
    fallen = true;
    fall_reason = "base height " + std::to_string(z) + " m below " + std::to_string(z0 - prm.fall_height_drop) + " m";
  } else if (tilt > prm.fall_tilt_deg) {
    fallen = true;
    fall_reason = "base tilt " + std::to_string(tilt) + " deg above " + std::to_string(prm.fall_tilt_deg) + " deg";
  }
  if (fallen) fall_time = d->time;
}

// ---------------------------------------------------------------------------------------------------------------

Plant::Plant(const model::RobotConfig& robot, const SimParams& params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  validateParams(params, "sim");
  validateParams(robot, "robot");
  impl_->cfg = robot;
  impl_->prm = params;
  impl_->real = realismOf(params.profile);
  impl_->seed = seed;
  impl_->build();
  impl_->resetEpisode();
}
Plant::~Plant() = default;
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;

void Plant::reset() { impl_->resetEpisode(); }

bool Plant::step(const JointCommand& cmd) {
  Impl& I = *impl_;
  if (I.fallen) return false;
  if (cmd.s_des.size() != I.n)
    throw ConfigError(expectedGot("command.s_des", std::to_string(I.n) + " values", cmd.s_des.size()));
  if (cmd.s_dot_des.size() != I.n)
    throw ConfigError(expectedGot("command.s_dot_des", std::to_string(I.n) + " values", cmd.s_dot_des.size()));
  const bool finite = cmd.s_des.allFinite() && cmd.s_dot_des.allFinite();
  // The reference ramp starts from where the last one ended (the held command's s_des; in velocity mode the
  // measured position it carried).
  I.s_ref_from = I.active.s_des;
  if (finite) {
    if (I.real.delay_ticks > 0) {
      I.active = I.pending;
      I.pending = cmd;
    } else {
      I.active = cmd;
    }
  } else if (I.real.delay_ticks > 0) {
    I.active = I.pending;  // a NaN command is dropped: hold the last good one
  }
  if (I.active.mode != I.last_mode) {
    I.integ.setZero();
    I.last_mode = I.active.mode;
    I.applyServoDamping(I.active.mode);
  }
  const int substeps = I.prm.substeps();
  Vector6d sum_l = Vector6d::Zero(), sum_r = Vector6d::Zero();
  Eigen::Vector3d cop_num = Eigen::Vector3d::Zero();
  double fz_num = 0.0;
  int ns = 0;
  if (I.active.mode != JointCommand::Mode::Position) I.s_ref_from = I.active.s_des;
  for (int k = 0; k < substeps && !I.fallen; ++k) {
    I.ramp = static_cast<double>(k + 1) / substeps;
    I.physicsStep(k + 1 == substeps);
    I.sampleForces();
    sum_l += I.true_l;
    sum_r += I.true_r;
    cop_num += I.cop_fz * I.cop;
    fz_num += I.cop_fz;
    ++ns;
  }
  if (ns > 0) {
    I.mean_l = sum_l / ns;
    I.mean_r = sum_r / ns;
    if (fz_num > 1e-6) I.cop_mean = cop_num / fz_num;
  }
  I.sampleForces();
  mj_step1(I.m, I.d);
  I.step1_fresh = true;
  I.sampleState();
  return !I.fallen;
}

const SensorReadings& Plant::sensors() const { return impl_->sens; }

void Plant::addPush(const Push& p) {
  const int b = mj_name2id(impl_->m, mjOBJ_BODY, p.body.c_str());
  if (b < 0)
    throw ConfigError("push.body: expected a moving link of " + impl_->desc_path + ", got unknown body '" + p.body +
                      "'");
  if (!(p.duration >= 0.0) || !std::isfinite(p.t_start) || !p.W_force.allFinite())
    throw ConfigError(expectedGot("push.duration", ">= 0 s with finite force and start time", p.duration));
  impl_->pushes.push_back(p);
  impl_->push_body.push_back(b);
}
void Plant::clearPushes() {
  for (int b : impl_->push_body) mju_zero(impl_->d->xfrc_applied + 6 * b, 6);
  impl_->pushes.clear();
  impl_->push_body.clear();
}

bool Plant::fell() const { return impl_->fallen; }
const std::string& Plant::fallReason() const { return impl_->fall_reason; }
double Plant::fallTime() const { return impl_->fall_time; }
double Plant::time() const { return impl_->d->time; }
int Plant::nJoints() const { return impl_->n; }
const std::vector<std::string>& Plant::jointNames() const { return impl_->cfg.controlled_joints; }
const Eigen::VectorXd& Plant::homePosture() const { return impl_->home; }

Pose Plant::basePose() const {
  const Impl& I = *impl_;
  Pose P;
  const double* q = I.d->qpos + I.base_qadr;
  P.p = Eigen::Vector3d(q[0], q[1], q[2]);
  P.R = quatToMat(q + 3);
  return P;
}
Vector6d Plant::baseTwist() const {
  const Impl& I = *impl_;
  const double* v = I.d->qvel + I.base_dadr;
  Vector6d t;
  t << Eigen::Vector3d(v[0], v[1], v[2]), basePose().R * Eigen::Vector3d(v[3], v[4], v[5]);
  return t;
}
Eigen::VectorXd Plant::jointPositions() const {
  Eigen::VectorXd s(impl_->n);
  for (int i = 0; i < impl_->n; ++i) s[i] = impl_->d->qpos[impl_->qadr[i]];
  return s;
}
Eigen::VectorXd Plant::jointVelocities() const {
  Eigen::VectorXd s(impl_->n);
  for (int i = 0; i < impl_->n; ++i) s[i] = impl_->d->qvel[impl_->dadr[i]];
  return s;
}
Eigen::Vector3d Plant::comPosition() const { return Eigen::Vector3d(impl_->d->subtree_com); }
Eigen::Vector3d Plant::comVelocity() const {
  mj_subtreeVel(impl_->m, impl_->d);  // fills subtree_linvel from the current state (not done by mj_step)
  return Eigen::Vector3d(impl_->d->subtree_linvel);
}
double Plant::totalMass() const { return impl_->m->body_subtreemass[0]; }
Pose Plant::leftSolePose() const { return impl_->sitePose(impl_->site_l); }
Pose Plant::rightSolePose() const { return impl_->sitePose(impl_->site_r); }
Pose Plant::framePose(const std::string& frame) const {
  const Impl& I = *impl_;
  if (frame == I.cfg.base_frame) return basePose();
  if (frame == I.cfg.left_sole_frame) return I.sitePose(I.site_l);
  if (frame == I.cfg.right_sole_frame) return I.sitePose(I.site_r);
  if (frame == I.cfg.imu_frame) return I.sitePose(I.site_imu);
  if (frame == I.cfg.torso_frame) return I.sitePose(I.site_torso);
  const int b = mj_name2id(I.m, mjOBJ_BODY, frame.c_str());
  if (b < 0) throw ConfigError("frame: expected a kept frame or a moving link, got unknown frame '" + frame + "'");
  Pose P;
  P.p = Eigen::Vector3d(I.d->xpos + 3 * b);
  P.R = mat3(I.d->xmat + 9 * b);
  return P;
}
Eigen::Vector3d Plant::bodyComPosition(const std::string& body) const {
  const int b = mj_name2id(impl_->m, mjOBJ_BODY, body.c_str());
  if (b < 0)
    throw ConfigError("body: expected a moving link of " + impl_->desc_path + ", got unknown body '" + body + "'");
  return Eigen::Vector3d(impl_->d->xipos + 3 * b);
}
Eigen::Vector3d Plant::contactCoP() const { return impl_->prm.ft_tick_average ? impl_->cop_mean : impl_->cop; }
double Plant::contactNormalForce() const { return impl_->cop_fz; }
void Plant::setConfiguration(const Pose& W_H_B, const Eigen::Ref<const Eigen::VectorXd>& s) {
  Impl& I = *impl_;
  if (s.size() != I.n) throw ConfigError(expectedGot("s", std::to_string(I.n) + " values", s.size()));
  mju_zero(I.d->qvel, I.m->nv);
  double* q = I.d->qpos + I.base_qadr;
  const Eigen::Quaterniond qu(W_H_B.R);
  q[0] = W_H_B.p.x(), q[1] = W_H_B.p.y(), q[2] = W_H_B.p.z();
  q[3] = qu.w(), q[4] = qu.x(), q[5] = qu.y(), q[6] = qu.z();
  for (int i = 0; i < I.n; ++i) I.d->qpos[I.qadr[i]] = s[i];
  mj_forward(I.m, I.d);
  I.step1_fresh = true;
}
const SimParams& Plant::params() const { return impl_->prm; }
double Plant::frictionCoefficient() const { return impl_->friction; }
Eigen::VectorXd Plant::qpos() const {
  return Eigen::Map<const Eigen::VectorXd>(impl_->d->qpos, impl_->m->nq);
}
int Plant::nq() const { return impl_->m->nq; }
void Plant::saveModel(const std::string& path) const {
  // Into a buffer first: mj_saveModel to a file name only warns when the file cannot be written.
  const auto n = static_cast<std::size_t>(mj_sizeModel(impl_->m));
  std::vector<char> buf(n);
  mj_saveModel(impl_->m, nullptr, buf.data(), static_cast<mjtSize>(n));
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(buf.data(), static_cast<std::streamsize>(n));
  f.close();
  if (!f) throw std::runtime_error("saveModel: cannot write " + path);
}
namespace {
mjtNum steadyClockUs() {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
std::string geomLabel(const mjModel* m, int g) {
  if (g < 0) return "(none)";
  const char* body = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
  const char* geom = mj_id2name(m, mjOBJ_GEOM, g);
  return std::string(body ? body : "world") + "/" + (geom ? geom : "geom" + std::to_string(g));
}
}  // namespace

void Plant::enableStageTimers(bool on) { mjcb_time = on ? steadyClockUs : nullptr; }

void Plant::setProfiling(bool on) {
  Impl& I = *impl_;
  I.profiling = on;
  if (!on) return;
  I.prof = PhysicsProfile{};
  I.prof_pairs.clear();
  for (int k = 0; k < mjNTIMER; ++k) I.d->timer[k].duration = 0, I.d->timer[k].number = 0;
}

Plant::PhysicsProfile Plant::physicsProfile() const {
  const Impl& I = *impl_;
  PhysicsProfile p = I.prof;
  for (int k = 0; k < mjNTIMER; ++k) p.timer_us.emplace_back(mjTIMERSTRING[k], I.d->timer[k].duration);
  for (const auto& [pair, steps] : I.prof_pairs)
    p.pairs_in_contact.emplace_back(geomLabel(I.m, pair.first) + " | " + geomLabel(I.m, pair.second), steps);
  for (int g = 0; g < I.m->ngeom; ++g) p.n_collision_geoms += I.m->geom_contype[g] != 0 || I.m->geom_conaffinity[g] != 0;
  return p;
}

Plant::ModelInfo Plant::modelInfo() const {
  const mjModel* m = impl_->m;
  ModelInfo info;
  info.n_meshes = static_cast<int>(m->nmesh);
  info.n_bodies = static_cast<int>(m->nbody);
  info.n_geoms = static_cast<int>(m->ngeom);
  info.nv = static_cast<int>(m->nv);
  info.n_mesh_vertices = static_cast<int>(m->nmeshvert);
  return info;
}

}  // namespace dcmwalk::sim
