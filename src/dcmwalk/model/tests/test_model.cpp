#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "dcmwalk/common/so3.hpp"
#include "dcmwalk/model/robot_model.hpp"

using namespace dcmwalk;
using namespace dcmwalk::model;

namespace {

const RobotModel& icub() {
  static RobotModel m(RobotConfig::load("icub_v2_5"));
  return m;
}

Eigen::Vector3d logSO3(const Eigen::Matrix3d& R) {
  Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

struct State {
  Pose W_H_B;
  Eigen::VectorXd s;
};

State randomState(std::mt19937& rng, const RobotModel& m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State x;
  x.W_H_B.p = Eigen::Vector3d(u(rng), u(rng), u(rng));
  x.W_H_B.R = expSO3(Eigen::Vector3d(u(rng), u(rng), u(rng)) * 1.5);
  x.s.resize(m.nJoints());
  for (int i = 0; i < m.nJoints(); ++i) {
    const double a = 0.5 * (u(rng) + 1.0);
    x.s[i] = m.jointPositionMin()[i] + a * (m.jointPositionMax()[i] - m.jointPositionMin()[i]);
  }
  return x;
}

std::string jointBlock(const std::string& urdf, const std::string& joint) {
  const size_t a = urdf.find("<joint name=\"" + joint + "\"");
  EXPECT_NE(a, std::string::npos) << joint;
  return urdf.substr(a, urdf.find("</joint>", a) - a);
}

std::string urdfLink(const std::string& urdf, const std::string& joint, const std::string& which) {
  const std::string b = jointBlock(urdf, joint);
  std::smatch m;
  std::regex_search(b, m, std::regex("<" + which + " link=\"([^\"]*)\""));
  return m[1].str();
}

std::string urdfJointWithChild(const std::string& urdf, const std::string& link) {
  const size_t c = urdf.find("<child link=\"" + link + "\"");
  const size_t a = urdf.rfind("<joint name=\"", c);
  const size_t q = a + 13;
  return urdf.substr(q, urdf.find('"', q) - q);
}

// Homogeneous transform from a URDF origin element (xyz, rpy: R = Rz(y) Ry(p) Rx(r)).
Eigen::Isometry3d urdfOrigin(const std::string& urdf, const std::string& joint) {
  const std::string b = jointBlock(urdf, joint);
  std::smatch m;
  EXPECT_TRUE(std::regex_search(b, m, std::regex("<origin xyz=\"([^\"]*)\" rpy=\"([^\"]*)\""))) << joint;
  std::istringstream xs(m[1].str()), rs(m[2].str());
  Eigen::Vector3d xyz, rpy;
  xs >> xyz.x() >> xyz.y() >> xyz.z();
  rs >> rpy.x() >> rpy.y() >> rpy.z();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = xyz;
  return T;
}

}  // namespace

TEST(RobotModel, TotalMassMatchesDescription) {
  EXPECT_NEAR(icub().totalMass(), 33.0617, 1e-3);
  EXPECT_EQ(icub().nJoints(), 23);
  EXPECT_EQ(icub().nv(), 29);
}

TEST(RobotModel, FrameJacobiansMatchFiniteDifferencesOfPoses) {
  const RobotModel& m = icub();
  RobotData d(m);
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  const int frames[] = {m.leftSoleFrame(), m.rightSoleFrame(), m.torsoFrame(), m.baseFrame(),
                        m.frameIndex("r_hand")};
  Eigen::MatrixXd J(6, m.nv());
  for (int trial = 0; trial < 5; ++trial) {
    const State x = randomState(rng, m);
    Eigen::VectorXd nu(m.nv());
    for (int i = 0; i < m.nv(); ++i) nu[i] = g(rng);
    const double h = 1e-6;
    State xp = x, xm = x;
    integrate(xp.W_H_B, xp.s, nu, h);
    integrate(xm.W_H_B, xm.s, nu, -h);
    for (int f : frames) {
      update(m, d, x.W_H_B, x.s);
      frameJacobian(m, d, f, J);
      const Vector6d v = J * nu;
      update(m, d, xp.W_H_B, xp.s);
      const Pose Pp = framePose(m, d, f);
      update(m, d, xm.W_H_B, xm.s);
      const Pose Pm = framePose(m, d, f);
      const Eigen::Vector3d pdot_fd = (Pp.p - Pm.p) / (2 * h);
      const Eigen::Vector3d w_fd = logSO3(Pp.R * Pm.R.transpose()) / (2 * h);  // world angular velocity
      EXPECT_LT((v.head<3>() - pdot_fd).norm(), 1e-6 * std::max(1.0, pdot_fd.norm())) << "frame " << f;
      EXPECT_LT((v.tail<3>() - w_fd).norm(), 1e-6 * std::max(1.0, w_fd.norm())) << "frame " << f;
      // frameVelocity agrees with J nu.
      update(m, d, x.W_H_B, x.s, nu.head<6>(), nu.tail(m.nJoints()));
      EXPECT_LT((frameVelocity(m, d, f) - v).norm(), 1e-12);
    }
  }
}

TEST(RobotModel, ComJacobianMatchesFiniteDifferencesOfCom) {
  const RobotModel& m = icub();
  RobotData d(m);
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  Eigen::MatrixXd J(3, m.nv());
  for (int trial = 0; trial < 5; ++trial) {
    const State x = randomState(rng, m);
    Eigen::VectorXd nu(m.nv());
    for (int i = 0; i < m.nv(); ++i) nu[i] = g(rng);
    const double h = 1e-6;
    State xp = x, xm = x;
    integrate(xp.W_H_B, xp.s, nu, h);
    integrate(xm.W_H_B, xm.s, nu, -h);
    update(m, d, x.W_H_B, x.s);
    comJacobian(m, d, J);
    const Eigen::Vector3d v = J * nu;
    update(m, d, xp.W_H_B, xp.s);
    const Eigen::Vector3d cp = comPosition(m, d);
    update(m, d, xm.W_H_B, xm.s);
    const Eigen::Vector3d cm = comPosition(m, d);
    EXPECT_LT((v - (cp - cm) / (2 * h)).norm(), 1e-6 * std::max(1.0, v.norm()));
  }
}

TEST(RobotModel, CentroidalMomentumMatrixMatchesBodyVelocityForwardPass) {
  // A_G nu (composite-inertia map, computeCentroidalMap) against the momentum summed from the body velocities
  // (computeCentroidalMomentum with our nu converted to Pinocchio's base-local twist); linear rows against m J_com.
  const RobotModel& m = icub();
  RobotData d(m);
  std::mt19937 rng(5);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(6, m.nv()), Jc(3, m.nv());
  for (int trial = 0; trial < 8; ++trial) {
    const State x = randomState(rng, m);
    Eigen::VectorXd nu(m.nv());
    for (int i = 0; i < m.nv(); ++i) nu[i] = g(rng);
    update(m, d, x.W_H_B, x.s, nu.head<6>(), nu.tail(m.nJoints()));
    centroidalMomentumMatrix(m, d, A);
    comJacobian(m, d, Jc);
    const Vector6d h_fwd = centroidalMomentum(m, d);
    const Vector6d h_map = A * nu;
    EXPECT_LT((h_map - h_fwd).norm(), 1e-10 * std::max(1.0, h_fwd.norm())) << trial;
    EXPECT_LT((A.topRows<3>() - m.totalMass() * Jc).norm(), 1e-10) << trial;
    // The extra kinematics pass leaves the CoM and frame placements of the update unchanged.
    update(m, d, x.W_H_B, x.s);
    const Eigen::Vector3d c = comPosition(m, d);
    centroidalMomentumMatrix(m, d, A);
    EXPECT_LT((comPosition(m, d) - c).norm(), 1e-12);
  }
}

TEST(RobotModel, CentroidalMomentumIsWorldAlignedAndAboutTheCom) {
  // (1) A pure base translation carries no angular momentum about the CoM and linear momentum m v.
  // (2) Rotating the whole robot and its velocity by R_w (world-aligned nu: base velocities rotate, joint ones
  //     do not) rotates both momenta by R_w; translating it changes nothing (momentum about the CoM).
  const RobotModel& m = icub();
  RobotData d(m);
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  Eigen::MatrixXd A(6, m.nv());
  for (int trial = 0; trial < 5; ++trial) {
    const State x = randomState(rng, m);
    update(m, d, x.W_H_B, x.s);
    centroidalMomentumMatrix(m, d, A);
    Eigen::VectorXd nu = Eigen::VectorXd::Zero(m.nv());
    nu.head<3>() = Eigen::Vector3d(g(rng), g(rng), g(rng));
    const Vector6d h_t = A * nu;
    EXPECT_LT(h_t.tail<3>().norm(), 1e-10);
    EXPECT_LT((h_t.head<3>() - m.totalMass() * nu.head<3>()).norm(), 1e-10);

    for (int i = 0; i < m.nv(); ++i) nu[i] = g(rng);
    const Vector6d h = A * nu;
    const Eigen::Matrix3d Rw = expSO3(Eigen::Vector3d(g(rng), g(rng), g(rng)));
    Pose B2;
    B2.R = Rw * x.W_H_B.R;
    B2.p = Rw * x.W_H_B.p + Eigen::Vector3d(g(rng), g(rng), g(rng));
    Eigen::VectorXd nu2 = nu;
    nu2.head<3>() = Rw * nu.head<3>();
    nu2.segment<3>(3) = Rw * nu.segment<3>(3);
    update(m, d, B2, x.s);
    centroidalMomentumMatrix(m, d, A);
    const Vector6d h2 = A * nu2;
    EXPECT_LT((h2.head<3>() - Rw * h.head<3>()).norm(), 1e-10 * std::max(1.0, h.norm())) << trial;
    EXPECT_LT((h2.tail<3>() - Rw * h.tail<3>()).norm(), 1e-10 * std::max(1.0, h.norm())) << trial;
  }
}

TEST(RobotModel, BaseVelocityIsWorldAligned) {
  // A pure base translation (world x) moves every frame by the same world velocity; a pure base rotation about
  // world z moves the base origin not at all.
  const RobotModel& m = icub();
  RobotData d(m);
  Pose B;
  B.R = expSO3(Eigen::Vector3d(0.3, -0.2, 1.0));
  update(m, d, B, m.homePosture());
  Eigen::MatrixXd J(6, m.nv());
  frameJacobian(m, d, m.leftSoleFrame(), J);
  EXPECT_TRUE((J.block<3, 3>(0, 0)).isIdentity(1e-12));
  EXPECT_TRUE((J.block<3, 3>(3, 3)).isIdentity(1e-12));
  frameJacobian(m, d, m.baseFrame(), J);
  EXPECT_TRUE((J.block<3, 3>(0, 3)).isZero(1e-12));
}

TEST(RobotModel, LegLengthsMatchUrdfJointOrigins) {
  const RobotModel& m = icub();
  RobotData d(m);
  std::ifstream f(m.descriptionFile());
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string urdf = ss.str();
  update(m, d, Pose::identity(), Eigen::VectorXd::Zero(m.nJoints()));
  for (const std::string side : {"l", "r"}) {
    // Hip pitch axis origin to ankle pitch axis origin, composed by hand from the URDF text (joints at 0):
    // walk from the ankle pitch joint up the parent links to the hip pitch joint's child link.
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    std::string joint = side + "_ankle_pitch";
    const std::string hip_child = urdfLink(urdf, side + "_hip_pitch", "child");
    for (int guard = 0; guard < 20; ++guard) {
      T = urdfOrigin(urdf, joint) * T;
      const std::string parent = urdfLink(urdf, joint, "parent");
      if (parent == hip_child) break;
      joint = urdfJointWithChild(urdf, parent);
    }
    const double expected = T.translation().norm();
    const Pose hip = framePose(m, d, m.frameIndex(side + "_hip_pitch"));
    const Pose ankle = framePose(m, d, m.frameIndex(side + "_ankle_pitch"));
    EXPECT_NEAR((ankle.p - hip.p).norm(), expected, 1e-9) << side;
    EXPECT_GT(expected, 0.3);
    // And the hip joint origin itself sits where the URDF puts it in the root link.
    EXPECT_LT((hip.p - urdfOrigin(urdf, side + "_hip_pitch").translation()).norm(), 1e-9);
  }
}

TEST(RobotModel, UnknownFrameIsAConfigErrorNamingFieldAndFile) {
  RobotConfig c = RobotConfig::load("icub_v2_5");
  c.left_sole_frame = "xyz";
  try {
    RobotModel m(c);
    FAIL();
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("robot.left_sole_frame: unknown frame 'xyz' in "), std::string::npos) << w;
    EXPECT_NE(w.find("model.urdf"), std::string::npos) << w;
  }
  EXPECT_THROW(icub().frameIndex("nope", "wholebody.torso_frame"), ConfigError);
}

TEST(RobotModel, UnknownJointAndMissingFileAreConfigErrors) {
  RobotConfig c = RobotConfig::load("icub_v2_5");
  c.controlled_joints[3] = "l_shoulder_bogus";
  try {
    RobotModel m(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.controlled_joints: unknown joint 'l_shoulder_bogus'"),
              std::string::npos)
        << e.what();
  }
  RobotConfig c2 = RobotConfig::load("icub_v2_5");
  c2.description = "/nonexistent/robot.urdf";
  try {
    RobotModel m(c2);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, JointLimitsAndHomePostureComeFromDescriptionAndConfig) {
  const RobotModel& m = icub();
  const int knee = 14;
  ASSERT_EQ(m.jointNames()[knee], "l_knee");
  EXPECT_NEAR(m.jointPositionMin()[knee], -2.1642082724729685, 1e-12);
  EXPECT_NEAR(m.jointPositionMax()[knee], 0.06981317007977318, 1e-12);
  EXPECT_NEAR(m.jointVelocityLimit()[0], m.config().joint_velocity_limit_deg * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(m.homePosture()[knee], m.config().home_posture_deg[knee] * M_PI / 180.0, 1e-12);
}
