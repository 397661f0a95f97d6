// Tests of the MuJoCo plant: standing, sensors, consistency with the model layer, determinism, pushes, errors.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "dcmwalk/common/test_support.hpp"
#include <unistd.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>

#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/sim/plant.hpp"
#include "biped_fixture.hpp"
#include "dcmwalk/sim/robot_check.hpp"

using namespace dcmwalk;
using namespace dcmwalk::sim;

namespace {

model::RobotConfig icub() { return model::RobotConfig::load("icub_v2_5"); }

JointCommand holdHome(const Plant& p) {
  JointCommand c;
  c.mode = JointCommand::Mode::Position;
  c.s_des = p.homePosture();
  c.s_dot_des = Eigen::VectorXd::Zero(p.nJoints());
  return c;
}

std::string slurp(const std::string& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string tmpDir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("dcmwalk_sim_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

using dcmwalk::testing::configErrorOf;

}  // namespace

TEST(Plant, StartsWithFeetBoxesOnTheFloorAndSolesLevel) {
  Plant p(icub(), SimParams{}, 1);
  const Pose L = p.leftSolePose(), R = p.rightSolePose();
  EXPECT_NEAR(L.p.z(), 0.0, 1e-5);  // lowest box corner at 0; the URDF legs differ by microns
  EXPECT_NEAR(R.p.z(), 0.0, 1e-5);
  EXPECT_NEAR(L.R(2, 2), 1.0, 1e-9);
  EXPECT_NEAR(R.R(2, 2), 1.0, 1e-6);
  EXPECT_GT(p.totalMass(), 20.0);
  EXPECT_EQ(p.nJoints(), 23);
}

TEST(Plant, StandsTenSecondsWithPositionServo) {
  Plant p(icub(), SimParams{}, 1);
  const JointCommand c = holdHome(p);
  const Eigen::Vector3d p0 = p.basePose().p;  // drift measured from the initial placement
  while (p.time() < 10.0 - 1e-9) ASSERT_TRUE(p.step(c)) << p.fallReason();
  EXPECT_FALSE(p.fell());
  EXPECT_LT((p.basePose().p - p0).norm(), 5e-3);
  EXPECT_TRUE(p.sensors().left_contact);
  EXPECT_TRUE(p.sensors().right_contact);
  EXPECT_LT((p.jointPositions() - p.homePosture()).cwiseAbs().maxCoeff(), 0.02);
  // At rest the IMU measures gravity's reaction and no rotation.
  const SensorReadings& s = p.sensors();
  EXPECT_LT((s.W_R_imu * s.imu_acc - Eigen::Vector3d(0, 0, 9.81)).norm(), 0.05);
  EXPECT_LT(s.imu_omega.norm(), 1e-2);
  EXPECT_LT((s.W_R_imu - p.framePose(icub().imu_frame).R).norm(), 1e-12);
}

TEST(Plant, StandsTenSecondsWithVelocityServoAndOuterPositionLoop) {
  Plant p(icub(), SimParams{}, 1);
  JointCommand c = holdHome(p);
  c.mode = JointCommand::Mode::Velocity;
  const double K = 10.0;  // [1/s] outer position loop of the "controller"
  const Eigen::Vector3d p0 = p.basePose().p;
  while (p.time() < 10.0 - 1e-9) {
    c.s_dot_des = K * (p.homePosture() - p.sensors().s);
    ASSERT_TRUE(p.step(c)) << p.fallReason();
  }
  EXPECT_FALSE(p.fell());
  EXPECT_LT((p.basePose().p - p0).norm(), 5e-3);
  EXPECT_LT((p.jointPositions() - p.homePosture()).cwiseAbs().maxCoeff(), 0.05);
}

TEST(Plant, ZmpFromFootWrenchesEqualsContactCentreOfPressureInStaticStance) {
  Plant p(icub(), SimParams{}, 1);
  const JointCommand c = holdHome(p);
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(p.step(c));
    if (k < 50) continue;
    const SensorReadings& s = p.sensors();
    ASSERT_TRUE(s.zmp_valid);
    EXPECT_LT((s.W_p_zmp.head<2>() - p.contactCoP().head<2>()).norm(), 2e-3) << "t = " << s.t;
  }
  // Static balance: total normal force = weight, and the CoP is under the CoM.
  const SensorReadings& s = p.sensors();
  EXPECT_NEAR(s.L_f_left[2] + s.R_f_right[2], p.totalMass() * 9.81, 0.02 * p.totalMass() * 9.81);
  EXPECT_LT((s.W_p_zmp.head<2>() - p.comPosition().head<2>()).norm(), 5e-3);
}

TEST(Plant, ComSolePosesAndMassEqualThoseOfTheModelLayer) {
  const auto cfg = icub();
  Plant p(cfg, SimParams{}, 1);
  model::RobotModel rm(cfg);
  model::RobotData rd(rm);
  EXPECT_NEAR(p.totalMass(), rm.totalMass(), 1e-6);
  Pose B;
  B.p = Eigen::Vector3d(0.1, -0.2, 0.6);
  B.R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::VectorXd s = p.homePosture();
  for (int i = 0; i < s.size(); ++i) s[i] += 0.05 * std::sin(1.0 + i);
  for (int trial = 0; trial < 2; ++trial) {
    p.setConfiguration(B, s);
    model::update(rm, rd, B, s);
    EXPECT_LT((p.comPosition() - model::comPosition(rm, rd)).norm(), 1e-6);
    const Pose Lm = model::framePose(rm, rd, rm.leftSoleFrame()), Rm = model::framePose(rm, rd, rm.rightSoleFrame());
    EXPECT_LT((p.leftSolePose().p - Lm.p).norm(), 1e-6);
    EXPECT_LT((p.rightSolePose().p - Rm.p).norm(), 1e-6);
    EXPECT_LT((p.leftSolePose().R - Lm.R).norm(), 1e-6);
    EXPECT_LT((p.rightSolePose().R - Rm.R).norm(), 1e-6);
    B = p.basePose();  // second trial: the home stance the plant starts in
    p.reset();
    B = p.basePose();
    s = p.jointPositions();
  }
}

TEST(Plant, SameSeedGivesIdenticalLogsAndDifferentSeedsDiffer) {
  SimParams sp;
  sp.profile = "nominal";
  const auto cfg = icub();
  const std::string a = tmpDir("a"), b = tmpDir("b"), c = tmpDir("c");
  runStandingEpisode(cfg, sp, 7, 1.0, a);
  runStandingEpisode(cfg, sp, 7, 1.0, b);
  runStandingEpisode(cfg, sp, 8, 1.0, c);
  const std::string la = slurp(a + "/log.csv"), lb = slurp(b + "/log.csv"), lc = slurp(c + "/log.csv");
  EXPECT_GT(la.size(), 1000u);
  EXPECT_EQ(la, lb);
  EXPECT_NE(la, lc);
  EXPECT_NE(slurp(a + "/summary.json").find("\"fell\": false"), std::string::npos);
  for (const auto& d : {a, b, c}) std::filesystem::remove_all(d);
}

TEST(Plant, ResetReplaysTheSameEpisode) {
  SimParams sp;
  sp.profile = "harsh";
  Plant p(icub(), sp, 3);
  const JointCommand c = holdHome(p);
  for (int k = 0; k < 30; ++k) p.step(c);
  const Eigen::VectorXd s1 = p.sensors().s;
  p.reset();
  for (int k = 0; k < 30; ++k) p.step(c);
  EXPECT_EQ(s1, p.sensors().s);
}

TEST(Plant, SurvivesA40NPushOnTheTorsoUnderNominal) {
  SimParams sp;
  sp.profile = "nominal";
  Plant p(icub(), sp, 11);
  p.addPush({icub().torso_frame, Eigen::Vector3d(40, 0, 0), 1.0, 0.2});
  const JointCommand c = holdHome(p);
  while (p.time() < 4.0 - 1e-9) ASSERT_TRUE(p.step(c)) << p.fallReason();
  EXPECT_FALSE(p.fell());
}

TEST(Plant, A400NPushOnTheTorsoIsReportedAsAFall) {
  SimParams sp;
  sp.profile = "nominal";
  const std::string dir = tmpDir("fall");
  const StandResult r =
      runStandingEpisode(icub(), sp, 11, 5.0, dir, {Push{icub().torso_frame, Eigen::Vector3d(400, 0, 0), 1.0, 0.2}});
  EXPECT_TRUE(r.fell);
  EXPECT_FALSE(r.fall_reason.empty());
  EXPECT_GT(r.fall_time, 1.0);
  EXPECT_LT(r.duration_s, 5.0);
  EXPECT_NE(slurp(dir + "/summary.json").find("\"fell\": true"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Plant, ALinkOtherThanTheFeetTouchingTheFloorIsReportedAsAFall) {
  SimParams sp;
  sp.profile = "nominal";
  sp.fall_tilt_deg = 179;  // only the body-contact check can end the episode early
  sp.fall_height_drop = 10;
  Plant p(icub(), sp, 11);
  p.addPush({icub().torso_frame, Eigen::Vector3d(400, 0, 0), 1.0, 0.2});
  const JointCommand c = holdHome(p);
  while (p.time() < 5.0 - 1e-9 && p.step(c)) {
  }
  ASSERT_TRUE(p.fell());
  EXPECT_NE(p.fallReason().find("touched the floor"), std::string::npos) << p.fallReason();
  EXPECT_NEAR(p.fallTime(), p.time(), 1e-2);
}

TEST(Plant, MeshesAreLoadedAsVisualsAndFixedLinksAreFused) {
  Plant p(icub(), SimParams{}, 1);
  const auto info = p.modelInfo();
  EXPECT_GT(info.n_meshes, 20);
  EXPECT_LT(info.n_bodies, 60);      // the URDF's 200+ links, fused across fixed joints
  EXPECT_EQ(info.nv, 6 + 23);        // free base + controlled joints; the others are rigid
}

TEST(Plant, NominalProfileAppliesCommandsOneControlTickLate) {
  for (const char* profile : {"ideal", "nominal"}) {
    SimParams sp;
    sp.profile = profile;
    Plant p(icub(), sp, 5);
    JointCommand c = holdHome(p);
    for (int k = 0; k < 20; ++k) p.step(c);
    const int elbow = 6;  // l_elbow
    ASSERT_EQ(p.jointNames()[elbow], "l_elbow");
    const double q0 = p.jointPositions()[elbow];
    c.s_des[elbow] += 0.3;
    p.step(c);
    const double moved1 = p.jointPositions()[elbow] - q0;
    p.step(c);
    const double moved2 = p.jointPositions()[elbow] - q0;
    if (std::string(profile) == "ideal") {
      EXPECT_GT(moved1, 0.02) << profile;
    } else {
      EXPECT_LT(std::abs(moved1), 2e-3) << profile;
      EXPECT_GT(moved2, 0.02) << profile;
    }
  }
}

TEST(Plant, ControlTickAdvancesControlDtWithAConfigurablePhysicsStep) {
  SimParams sp;
  sp.physics_dt = 0.002;
  sp.control_dt = 0.006;
  Plant p(icub(), sp, 1);
  const JointCommand c = holdHome(p);
  for (int k = 1; k <= 300; ++k) {
    ASSERT_TRUE(p.step(c)) << p.fallReason();
    ASSERT_NEAR(p.sensors().t, k * 0.006, 1e-9);
  }
  EXPECT_TRUE(p.sensors().left_contact && p.sensors().right_contact);
}

TEST(Plant, FloorFrictionIsDrawnFromTheProfileRangeBySeed) {
  SimParams sp;
  sp.profile = "harsh";
  sp.floor_friction = 1.0;
  Plant a(icub(), sp, 1), b(icub(), sp, 2), a2(icub(), sp, 1);
  for (const Plant* p : {&a, &b}) {
    EXPECT_GE(p->frictionCoefficient(), 0.5);
    EXPECT_LE(p->frictionCoefficient(), 0.8);
  }
  EXPECT_NE(a.frictionCoefficient(), b.frictionCoefficient());
  EXPECT_EQ(a.frictionCoefficient(), a2.frictionCoefficient());
  EXPECT_NE(a.totalMass(), b.totalMass());  // masses perturbed per seed
  sp.profile = "ideal";
  EXPECT_EQ(Plant(icub(), sp, 3).frictionCoefficient(), 1.0);
}

// sim.torsional_friction: off (0), the feet's contacts are MuJoCo's point contacts (condim 3) as before; on, the feet
// boxes and the floor get condim 4 with the torsional coefficient scaled like the drawn sliding one. Read back from
// the compiled model the plant saves, under ideal (factor 1) and nominal (a drawn factor), with a nominal
// floor_friction of 0.8 (the torsional coefficient is the configured one times the drawn factor mu / 0.8).
TEST(Plant, TorsionalFrictionIsOptInAndScalesWithTheDrawnFloorFriction) {
  const std::string dir = tmpDir("torsion");
  std::filesystem::create_directories(dir);
  auto model = [&](const SimParams& sp, std::uint64_t seed) {
    Plant p(icub(), sp, seed);
    const std::string f =
        dir + "/m" + std::to_string(seed) + sp.profile + std::to_string(sp.torsional_friction) + ".mjb";
    p.saveModel(f);
    mjModel* m = mj_loadModel(f.c_str(), nullptr);
    EXPECT_NE(m, nullptr) << f;
    return std::make_pair(m, p.frictionCoefficient());
  };
  const char* geoms[] = {"dcm_l_foot_box", "dcm_r_foot_box", "dcm_floor"};
  SimParams sp;
  {
    auto [m, mu] = model(sp, 1);
    ASSERT_NE(m, nullptr);
    for (const char* g : geoms) EXPECT_EQ(m->geom_condim[mj_name2id(m, mjOBJ_GEOM, g)], 3) << g;
    mj_deleteModel(m);
  }
  sp.torsional_friction = 0.01;
  sp.floor_friction = 0.8;
  for (const std::string profile : {"ideal", "nominal"}) {
    sp.profile = profile;
    auto [m, mu] = model(sp, 5);
    ASSERT_NE(m, nullptr);
    if (profile == "ideal") EXPECT_EQ(mu, 0.8);
    else EXPECT_NE(mu, 0.8);
    for (const char* g : geoms) {
      const int id = mj_name2id(m, mjOBJ_GEOM, g);
      EXPECT_EQ(m->geom_condim[id], 4) << g;
      EXPECT_NEAR(m->geom_friction[3 * id], mu, 1e-12) << g;
      EXPECT_NEAR(m->geom_friction[3 * id + 1], 0.01 * mu / 0.8, 1e-12) << g;
    }
    mj_deleteModel(m);
  }
  std::filesystem::remove_all(dir);
}

TEST(Plant, BuildsFromAnMjcfDescriptionWithSoleSites) {
  const std::string file = tmpDir("mjcf") + ".xml";
  std::ofstream(file) << fixtures::bipedMjcf();
  const model::RobotConfig c = fixtures::bipedConfig(file);
  Plant p(c, SimParams{}, 1);
  EXPECT_NEAR(p.leftSolePose().p.z(), 0.0, 1e-9);
  EXPECT_NEAR(p.basePose().p.z(), 0.5, 1e-9);
  EXPECT_NEAR(p.totalMass(), 14.0, 1e-9);
  const JointCommand cmd = holdHome(p);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(p.step(cmd)) << p.fallReason();
  EXPECT_NEAR(p.sensors().L_f_left[2] + p.sensors().R_f_right[2], 14.0 * 9.81, 0.5);
  std::filesystem::remove(file);
}

TEST(Plant, FootContactFlagsHaveHysteresisOnTheNormalForce) {
  // on above 300 N, off below 5 N; standing loads each foot with about 160 N, inside the band.
  SimParams sp;
  sp.contact_on_force = 300;
  sp.contact_off_force = 5;
  Plant still(icub(), sp, 1), dropped(icub(), sp, 1);
  Pose B = dropped.basePose();
  B.p.z() += 0.03;  // 3 cm drop: the impact exceeds 300 N per foot
  dropped.setConfiguration(B, dropped.homePosture());
  const JointCommand c = holdHome(still);
  bool airborne_seen_off = false;
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(still.step(c));
    ASSERT_TRUE(dropped.step(c));
    if (k == 0) airborne_seen_off = !dropped.sensors().left_contact && !dropped.sensors().right_contact;
  }
  EXPECT_TRUE(airborne_seen_off);
  EXPECT_FALSE(still.sensors().left_contact);  // never above the on threshold
  EXPECT_FALSE(still.sensors().right_contact);
  for (const Plant* p : {&still, &dropped}) EXPECT_GT(p->sensors().L_f_left[2], 100.0);
  EXPECT_TRUE(dropped.sensors().left_contact);  // switched on at impact, stays on inside the band
  EXPECT_TRUE(dropped.sensors().right_contact);
}

TEST(Plant, BadInputGivesConfigErrorNamingTheCause) {
  auto cfg = icub();
  {
    auto c = cfg;
    c.controlled_joints[0] = "no_such_joint";
    EXPECT_NE(configErrorOf([&] { Plant p(c, SimParams{}); }).find("no_such_joint"), std::string::npos);
  }
  {
    auto c = cfg;
    c.imu_frame = "no_such_frame";
    const auto e = configErrorOf([&] { Plant p(c, SimParams{}); });
    EXPECT_NE(e.find("robot.imu_frame"), std::string::npos) << e;
    EXPECT_NE(e.find("no_such_frame"), std::string::npos) << e;
  }
  {
    SimParams sp;
    sp.control_dt = 0.0105;
    EXPECT_NE(configErrorOf([&] { Plant p(cfg, sp); }).find("sim.control_dt"), std::string::npos);
  }
  {
    SimParams sp;
    sp.position_kd = -1;
    EXPECT_NE(configErrorOf([&] { Plant p(cfg, sp); }).find("sim.position_kd"), std::string::npos);
  }
  {
    auto c = cfg;
    c.position_kp.assign(c.controlled_joints.size(), 100.0);
    c.position_kp[3] = -5;
    EXPECT_NE(configErrorOf([&] { Plant p(c, SimParams{}); }).find("robot.position_kp"), std::string::npos);
  }
  {
    const std::string bad = tmpDir("bad") + ".urdf";
    std::ofstream(bad) << "<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>"
                          "<child link='nowhere'/></joint></robot>";
    auto c = cfg;
    c.description = bad;
    EXPECT_NE(configErrorOf([&] { Plant p(c, SimParams{}); }).find("robot.description"), std::string::npos);
    std::filesystem::remove(bad);
    c.description = "/nonexistent/model.urdf";
    EXPECT_NE(configErrorOf([&] { Plant p(c, SimParams{}); }).find("robot.description"), std::string::npos);
  }
  {
    Plant p(cfg, SimParams{});
    EXPECT_NE(configErrorOf([&] { p.addPush({"no_body", Eigen::Vector3d::Zero(), 0, 1}); }).find("push.body"),
              std::string::npos);
    JointCommand c = holdHome(p);
    c.s_des.resize(3);
    EXPECT_NE(configErrorOf([&] { p.step(c); }).find("command.s_des"), std::string::npos);
  }
}

TEST(Plant, AMissingMeshIsAConfigErrorNamingItUnlessMeshesAreOff) {
  // A copy of the iCub URDF with one mesh renamed: the plant refuses it (it used to drop the geom silently, which
  // also removed that link's fall detection); with sim.load_meshes=false it builds without any mesh.
  auto cfg = icub();
  std::string urdf = slurp(cfg.descriptionPath());
  const std::string needle = "sim_sea_2-5_r_hip_1_prt-binary.stl";
  ASSERT_NE(urdf.find(needle), std::string::npos);
  urdf.replace(urdf.find(needle), needle.size(), "no_such_mesh.stl");
  const std::string file = tmpDir("missing_mesh") + ".urdf";
  std::ofstream(file) << urdf;
  cfg.description = file;
  const std::string e = configErrorOf([&] { Plant p(cfg, SimParams{}, 1); });
  EXPECT_NE(e.find("robot.description"), std::string::npos) << e;
  EXPECT_NE(e.find("no_such_mesh.stl"), std::string::npos) << e;
  SimParams no_meshes;
  no_meshes.load_meshes = false;
  Plant p(cfg, no_meshes, 1);
  const JointCommand c = holdHome(p);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(p.step(c));
  EXPECT_EQ(p.modelInfo().n_meshes, 0);
  std::filesystem::remove(file);
}

// ------------------------------------------------------------------------------------------- robots from files
namespace {

/// The text of a bundled robot file with `edit` applied (a line replaced or removed), written to a temp file.
std::string editedRobotFile(const std::string& robot, const std::string& name,
                            const std::function<std::string(std::string)>& edit) {
  const auto cfg = model::RobotConfig::load(robot);
  const std::string file = tmpDir(name) + ".yaml";
  std::ofstream(file) << edit(slurp(cfg.file));
  return file;
}

std::string replaceLine(std::string text, const std::string& starts_with, const std::string& by) {
  const size_t a = text.find("\n" + starts_with);
  EXPECT_NE(a, std::string::npos) << starts_with;
  if (a == std::string::npos) return text;
  const size_t b = text.find('\n', a + 1);
  return text.replace(a + 1, b - a - 1, by);
}

}  // namespace

TEST(Robots, EveryBundledRobotHasTheSameMassComAndSolesInModelAndPlant) {
  const auto robots = model::RobotConfig::bundledRobots();
  ASSERT_GE(robots.size(), 2u);
  for (const auto& name : robots) {
    const auto r = checkRobot(model::RobotConfig::load(name), SimParams{}, 0.0);
    EXPECT_LT(r.mass_rel_diff, 1e-6) << name << ": " << r.mass_model_kg << " vs " << r.mass_plant_kg;
    EXPECT_LT(r.com_diff_m, 1e-6) << name;
    EXPECT_LT(r.sole_diff_m, 1e-6) << name;
  }
}

TEST(Robots, TalosLoadsItsFullMassFromPackageUrisAndStandsFiveSeconds) {
  const auto cfg = model::RobotConfig::load("talos");
  EXPECT_NE(cfg.descriptionPath().find("example-robot-data/robots/talos_data"), std::string::npos);
  const auto r = checkRobot(cfg, SimParams{}, 5.0);
  EXPECT_NEAR(r.mass_model_kg, 90.272192, 1e-6);  // the URDF's sum of link masses
  EXPECT_LT(r.mass_rel_diff, 1e-6);
  EXPECT_FALSE(r.fell) << r.fall_reason;
  EXPECT_NEAR(r.stand_s, 5.0, 1e-9);
  EXPECT_LT(r.base_drift_m, 0.01);
  EXPECT_LT(r.max_tilt_deg, 1.0);
  EXPECT_NEAR(r.com_height_m, 0.877, 1e-3);  // the planner.com_height of its robot file
  Plant p(cfg, SimParams{}, 0);
  EXPECT_EQ(p.modelInfo().nv, 6 + 22);
  EXPECT_GT(p.modelInfo().n_meshes, 50);  // every mesh found under the nested folders (no silent drop)
}

TEST(Robots, TalosFromTheMjcfMuJoCoWritesLoadsWithTheSameMassComAndStands) {
  const auto urdf_cfg = model::RobotConfig::load("talos");
  const std::string xml = tmpDir("talos_mjcf") + ".xml";
  writeDescriptionMjcf(urdf_cfg, xml);
  const std::string file = editedRobotFile("talos", "talos_mjcf", [&](std::string t) {
    return replaceLine(t, "description:", "description: " + xml);
  });
  const auto mjcf_cfg = model::RobotConfig::load(file);
  EXPECT_EQ(mjcf_cfg.descriptionPath(), xml);
  const auto a = checkRobot(urdf_cfg, SimParams{}, 0.0);
  const auto b = checkRobot(mjcf_cfg, SimParams{}, 5.0);
  EXPECT_NEAR(b.mass_model_kg, a.mass_model_kg, 1e-6 * a.mass_model_kg);  // Pinocchio's MJCF parser
  EXPECT_NEAR(b.mass_plant_kg, a.mass_plant_kg, 1e-6 * a.mass_plant_kg);  // the plant
  EXPECT_LT(b.com_diff_m, 1e-6);
  EXPECT_NEAR(b.com_height_m, a.com_height_m, 1e-6);
  EXPECT_FALSE(b.fell) << b.fall_reason;
  EXPECT_LT(b.base_drift_m, 0.01);
  std::filesystem::remove(xml);
  std::filesystem::remove(file);
}

TEST(Robots, AFieldTheRobotFileLacksIsAnErrorNamingIt) {
  for (const std::string& field : {"foot_width:", "left_sole_frame:", "  com_height:", "  push_body:"}) {
    const std::string file = editedRobotFile("talos", "lacks", [&](std::string t) { return replaceLine(t, field, ""); });
    const std::string e = configErrorOf([&] { model::RobotConfig::load(file); });
    const std::string name = field.substr(field.find_first_not_of(' '), field.find(':') - field.find_first_not_of(' '));
    EXPECT_NE(e.find(name), std::string::npos) << e;
    EXPECT_NE(e.find("missing in " + file), std::string::npos) << e;
    std::filesystem::remove(file);
  }
}

TEST(Robots, PackageUrisResolveInTheCmeelShareAndAnUnknownPackageIsAnError) {
  const std::string two = model::RobotConfig::resolvePath("package://example-robot-data/robots/talos_data");
  const std::string three = model::RobotConfig::resolvePath("package:///example-robot-data/robots/talos_data");
  EXPECT_EQ(two, three);
  EXPECT_TRUE(std::filesystem::is_directory(two)) << two;
  EXPECT_NE(two.find("cmeel.prefix/share"), std::string::npos) << two;
  const std::string e =
      configErrorOf([] { model::RobotConfig::resolvePath("package://no-such-package/x.urdf", "robot.description"); });
  EXPECT_NE(e.find("robot.description"), std::string::npos) << e;
  EXPECT_NE(e.find("no-such-package"), std::string::npos) << e;
}

TEST(Robots, AFrameDefinedAsParentLinkPlusOffsetEqualsTheDescriptionsOwnFrame) {
  // Talos's left sole is a URDF link 0.107 m below leg_left_6_link (fixed joint leg_left_sole_fix_joint, no
  // rotation). Defined again in the robot file as parent + offset, and used as the sole, it must coincide with the
  // description's frame in both the model layer and the plant.
  auto base = model::RobotConfig::load("talos");
  const std::string urdf = slurp(base.descriptionPath());
  const size_t j = urdf.find("<joint name=\"leg_left_sole_fix_joint\"");
  ASSERT_NE(j, std::string::npos);
  std::smatch m;
  const std::string block = urdf.substr(j, urdf.find("</joint>", j) - j);
  ASSERT_TRUE(std::regex_search(block, m, std::regex("xyz=\"([^\"]*)\"")));
  std::istringstream xs(m[1].str());
  model::FrameDef f;
  f.name = "my_left_sole";
  f.parent = "leg_left_6_link";
  xs >> f.xyz.x() >> f.xyz.y() >> f.xyz.z();
  auto cfg = base;
  cfg.frames = {f};
  cfg.left_sole_frame = f.name;
  const model::RobotModel mb(base), mc(cfg);
  model::RobotData db(mb), dc(mc);
  const Plant pb(base, SimParams{}, 0), pc(cfg, SimParams{}, 0);
  model::update(mb, db, pb.basePose(), pb.homePosture());
  model::update(mc, dc, pb.basePose(), pb.homePosture());
  const auto a = model::framePose(mb, db, mb.leftSoleFrame()), b = model::framePose(mc, dc, mc.leftSoleFrame());
  EXPECT_LT((a.p - b.p).norm(), 1e-12);
  EXPECT_LT((a.R - b.R).norm(), 1e-12);
  EXPECT_LT((pb.leftSolePose().p - pc.leftSolePose().p).norm(), 1e-9);
  EXPECT_LT((pb.leftSolePose().R - pc.leftSolePose().R).norm(), 1e-9);
  EXPECT_LT((pc.leftSolePose().p - b.p).norm(), 1e-9);
  auto bad = cfg;
  bad.frames[0].parent = "no_such_link";
  const std::string e = configErrorOf([&] { model::RobotModel x(bad); });
  EXPECT_NE(e.find("robot.frames.my_left_sole.parent"), std::string::npos) << e;
  const std::string e2 = configErrorOf([&] { Plant x(bad, SimParams{}); });
  EXPECT_NE(e2.find("robot.frames.my_left_sole.parent"), std::string::npos) << e2;
}

TEST(Plant, ImuOrientationCarriesTheProfilesBiasAndNoise) {
  // ideal: the IMU reads the true orientation of its frame. nominal: an error of the profile's size (bias 0.11 deg
  // and noise 0.06 deg per axis), not zero, drawn by seed, with a per-episode bias: the mean error over a second
  // differs between seeds and the sample-to-sample spread is the noise.
  auto angleErr = [](const Plant& p) {
    const Eigen::Matrix3d E = p.framePose(icub().imu_frame).R.transpose() * p.sensors().W_R_imu;
    const Eigen::AngleAxisd aa(E);
    return Eigen::Vector3d(aa.angle() * aa.axis());
  };
  {
    Plant p(icub(), SimParams{}, 3);
    const JointCommand c = holdHome(p);
    for (int k = 0; k < 10; ++k) {
      ASSERT_TRUE(p.step(c));
      EXPECT_LT(angleErr(p).norm(), 1e-12);
    }
  }
  std::vector<Eigen::Vector3d> means;
  for (int seed : {1, 2}) {
    SimParams sp;
    sp.profile = "nominal";
    Plant p(icub(), sp, seed);
    const JointCommand c = holdHome(p);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
    const int n = 100;
    for (int k = 0; k < n; ++k) {
      ASSERT_TRUE(p.step(c));
      const Eigen::Vector3d e = angleErr(p);
      sum += e;
      sq += e.cwiseProduct(e);
    }
    const Eigen::Vector3d mean = sum / n;
    const Eigen::Vector3d sd = (sq / n - mean.cwiseProduct(mean)).cwiseSqrt();
    EXPECT_LT(mean.cwiseAbs().maxCoeff(), 2e-3 + 5e-4);  // |bias| <= 2e-3 rad, plus the noise of the mean
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(sd[k], 1e-3, 3e-4) << k;  // noise sigma 1e-3 rad
    means.push_back(mean);
  }
  EXPECT_GT((means[0] - means[1]).norm(), 5e-4);  // the bias is drawn per episode
}

TEST(Plant, SaveModelWritesTheModelAndThrowsWithThePathWhenItCannot) {
  Plant p(icub(), SimParams{}, 0);
  const std::string dir = tmpDir("save");
  std::filesystem::create_directories(dir);
  p.saveModel(dir + "/model.mjb");
  EXPECT_GT(std::filesystem::file_size(dir + "/model.mjb"), 100000u);
  std::filesystem::create_directories(dir + "/taken.mjb");  // a folder where the file should go
  for (const std::string bad : {dir + "/taken.mjb", dir + "/no/such/folder/model.mjb"}) {
    try {
      p.saveModel(bad);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(Plant, StandingEpisodeStopsWhenItsProgressCallbackSaysSoAndSaysItWasInterrupted) {
  const std::string dir = tmpDir("stop");
  int calls = 0;
  const StandResult r = runStandingEpisode(icub(), SimParams{}, 0, 5.0, dir, {}, JointCommand::Mode::Position,
                                           [&](double t, double total) {
                                             EXPECT_EQ(total, 5.0);
                                             ++calls;
                                             return t < 0.5;
                                           });
  EXPECT_TRUE(r.interrupted);
  // Asked after ticks 1, 11, ..., 51 (t = 0.01, 0.11, ..., 0.51 s): the sixth call stops it.
  EXPECT_NEAR(r.duration_s, 0.51, 1e-9);
  EXPECT_EQ(calls, 6);
  const std::string log = slurp(dir + "/log.csv");
  const auto rows = std::count(log.begin(), log.end(), '\n');
  EXPECT_EQ(rows, 1 + 1 + std::lround(r.duration_s / SimParams{}.control_dt));  // header, start, every tick
  EXPECT_NE(slurp(dir + "/summary.json").find("\"interrupted\": true"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Robots, ADescriptionWithItsOwnWorldLinkAndFloatingJointGivesTheSameRobot) {
  // A small biped URDF, once as usual (root link = pelvis) and once with a `world` link joined to the pelvis by a
  // floating joint: both load in the model layer and the plant with the same mass, CoM and sole poses.
  auto urdf = [](bool world) {
    std::string leg;
    for (const char* side : {"l", "r"}) {
      const std::string y = side[0] == 'l' ? "0.1" : "-0.1";
      leg += std::string("<link name='") + side + "_leg'><inertial><origin xyz='0 0 -0.25'/><mass value='2'/>"
             "<inertia ixx='0.05' iyy='0.05' izz='0.01' ixy='0' ixz='0' iyz='0'/></inertial></link>"
             "<joint name='" + side + "_hip' type='revolute'><parent link='pelvis'/><child link='" + side +
             "_leg'/><origin xyz='0 " + y + " 0'/><axis xyz='0 1 0'/><limit lower='-1' upper='1' effort='100' "
             "velocity='5'/></joint><link name='" + side + "_sole'/><joint name='" + side +
             "_sole_fix' type='fixed'><parent link='" + side + "_leg'/><child link='" + side +
             "_sole'/><origin xyz='0 0 -0.5'/></joint>";
    }
    return std::string("<robot name='biped'>") +
           (world ? "<link name='world'/><joint name='floating' type='floating'><parent link='world'/>"
                    "<child link='pelvis'/></joint>"
                  : "") +
           "<link name='pelvis'><inertial><mass value='10'/><inertia ixx='0.1' iyy='0.1' izz='0.1' ixy='0' "
           "ixz='0' iyz='0'/></inertial></link>" + leg + "</robot>";
  };
  std::vector<RobotCheckResult> r;
  for (bool world : {false, true}) {
    const std::string file = tmpDir(world ? "biped_world" : "biped") + ".urdf";
    std::ofstream(file) << urdf(world);
    model::RobotConfig c;
    c.description = file;
    c.base_frame = "pelvis";
    c.left_sole_frame = "l_sole";
    c.right_sole_frame = "r_sole";
    c.torso_frame = c.imu_frame = "pelvis";
    c.foot_length = 0.2;
    c.foot_width = 0.1;
    c.controlled_joints = {"l_hip", "r_hip"};
    c.home_posture_deg = {0, 0};
    r.push_back(checkRobot(c, SimParams{}, 0.5));
    std::filesystem::remove(file);
  }
  for (const auto& x : r) {
    EXPECT_NEAR(x.mass_model_kg, 14.0, 1e-9);
    EXPECT_NEAR(x.mass_plant_kg, 14.0, 1e-9);
    EXPECT_LT(x.com_diff_m, 1e-9);
    EXPECT_LT(x.sole_diff_m, 1e-9);
    EXPECT_FALSE(x.fell) << x.fall_reason;
  }
  EXPECT_NEAR(r[0].com_height_m, r[1].com_height_m, 1e-9);
}
