// Meshes replaced by their convex hulls (sim/mesh_hulls.hpp, sim.mesh_shapes): the same convex shape in the same
// place, and a plant that steps bit for bit as with its meshes as decoded.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "dcmwalk/sim/mesh_hulls.hpp"
#include "dcmwalk/sim/plant.hpp"
#include "dcmwalk/sim/tests/biped_fixture.hpp"

using namespace dcmwalk;
using namespace dcmwalk::sim;

namespace {

// 60 points of a squashed, off-centre cloud (most of them inside its hull), as an MJCF vertex list.
std::string cloudVertices() {
  std::mt19937 rng(7);
  std::normal_distribution<double> n;
  std::ostringstream os;
  os.precision(9);
  for (int k = 0; k < 60; ++k)
    os << 0.3 + 0.1 * n(rng) << " " << -0.2 + 0.05 * n(rng) << " " << 0.1 + 0.02 * n(rng) << " ";
  return os.str();
}

mjSpec* cloudSpec() {
  const std::string xml = fixtures::bipedMjcf(
      "<mesh name=\"cloud\" scale=\"1.5 1 2\" vertex=\"" + cloudVertices() + "\"/>",
      "<geom name=\"shell\" type=\"mesh\" mesh=\"cloud\" pos=\"0.05 0 -0.1\" euler=\"10 20 30\" contype=\"0\" "
      "conaffinity=\"0\"/><geom name=\"floor_probe\" type=\"plane\" size=\"1 1 0.1\" pos=\"0 0 -0.3\" contype=\"0\" "
      "conaffinity=\"0\"/>");
  char err[512] = {0};
  mjSpec* s = mj_parseXMLString(xml.c_str(), nullptr, err, sizeof(err));
  EXPECT_NE(s, nullptr) << err;
  return s;
}

// World positions of the hull vertices of mesh geom `g` (model at qpos0).
std::vector<Eigen::Vector3d> worldHull(const mjModel* m, int g) {
  mjData* d = mj_makeData(m);
  mj_forward(m, d);
  const int id = m->geom_dataid[g];
  const int* graph = m->mesh_graph + m->mesh_graphadr[id];
  const int nv = graph[0];
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < nv; ++k) {
    const float* v = m->mesh_vert + 3 * (m->mesh_vertadr[id] + graph[2 + nv + k]);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R(d->geom_xmat + 9 * g);
    out.push_back(Eigen::Vector3d(d->geom_xpos + 3 * g) + R * Eigen::Vector3d(v[0], v[1], v[2]));
  }
  mj_deleteData(d);
  return out;
}

}  // namespace

TEST(MeshHulls, EachMeshBecomesItsHullInTheSamePlaceWithTheSameFloorDistance) {
  mjSpec* s = cloudSpec();
  mjModel* full = mj_compile(s, nullptr);
  ASSERT_NE(full, nullptr) << mjs_getError(s);
  EXPECT_EQ(replaceMeshesByHulls(s, full), 1);
  mjModel* hull = mj_compile(s, nullptr);
  ASSERT_NE(hull, nullptr) << mjs_getError(s);
  EXPECT_EQ(full->mesh_vertnum[0], 60);
  EXPECT_LT(hull->mesh_vertnum[0], 60);  // the interior points are gone
  const int g = mj_name2id(full, mjOBJ_GEOM, "shell"), floor = mj_name2id(full, mjOBJ_GEOM, "floor_probe");
  ASSERT_EQ(g, mj_name2id(hull, mjOBJ_GEOM, "shell"));
  // The same hull vertices in the world, to the single-precision rounding of mesh vertices.
  const auto a = worldHull(full, g), b = worldHull(hull, g);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& p : a) {
    double nearest = 1e9;
    for (const auto& q : b) nearest = std::min(nearest, (p - q).norm());
    EXPECT_LT(nearest, 1e-6);
  }
  // MuJoCo's narrow phase (the plant's fall test) sees the same distance to a plane; masses are untouched.
  mjData* da = mj_makeData(full);
  mjData* db = mj_makeData(hull);
  for (double tilt : {0.0, 0.4, -0.8, 1.3}) {  // the plane tilted about x, then y: other support points
    for (mjModel* m : {full, hull}) {
      mjtNum q[4], axis[3] = {std::cos(tilt), std::sin(tilt), 0};
      mju_axisAngle2Quat(q, axis, tilt);
      mju_copy(m->geom_quat + 4 * floor, q, 4);
    }
    mj_forward(full, da);
    mj_forward(hull, db);
    const double dist = mj_geomDistance(full, da, g, floor, 1.0, nullptr);
    EXPECT_GT(dist, 0.0);
    EXPECT_LT(dist, 0.9);  // under the distance cap: a real distance
    EXPECT_NEAR(dist, mj_geomDistance(hull, db, g, floor, 1.0, nullptr), 1e-6) << "tilt " << tilt;
  }
  for (int i = 0; i < full->nbody; ++i) EXPECT_EQ(full->body_mass[i], hull->body_mass[i]);
  mj_deleteData(da);
  mj_deleteData(db);
  mj_deleteModel(full);
  mj_deleteModel(hull);
  mj_deleteSpec(s);
}

TEST(MeshHulls, IcubWithHullMeshesStepsBitForBitAsWithItsMeshesAndFallsAtTheSameStep) {
  const model::RobotConfig cfg = model::RobotConfig::load("icub_v2_5");
  std::vector<Eigen::VectorXd> qpos[2];
  double t_fall[2] = {0, 0};
  std::string reason[2];
  int vertices[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    SimParams sp;
    sp.profile = "nominal";
    sp.mesh_shapes = k == 0 ? "full" : "hulls";
    sp.fall_tilt_deg = 179;  // only the body-contact check (on the meshes) ends the episode
    sp.fall_height_drop = 10;
    Plant p(cfg, sp, 11);
    vertices[k] = p.modelInfo().n_mesh_vertices;
    p.addPush({cfg.torso_frame, Eigen::Vector3d(400, 0, 0), 1.0, 0.2});
    JointCommand c;
    c.s_des = p.homePosture();
    c.s_dot_des = Eigen::VectorXd::Zero(p.nJoints());
    while (p.time() < 5.0 - 1e-9 && p.step(c)) qpos[k].push_back(p.qpos());
    ASSERT_TRUE(p.fell()) << sp.mesh_shapes;
    t_fall[k] = p.fallTime();
    reason[k] = p.fallReason();
  }
  // The hulls are in force (a refused refinement would keep the decoded meshes): iCub 135k vertices, 26k in hulls.
  EXPECT_LT(vertices[1], vertices[0] / 3) << vertices[0] << " vs " << vertices[1];
  ASSERT_EQ(qpos[0].size(), qpos[1].size());
  for (std::size_t i = 0; i < qpos[0].size(); ++i) ASSERT_EQ(qpos[0][i], qpos[1][i]) << "tick " << i;
  EXPECT_NE(reason[0].find("touched the floor"), std::string::npos) << reason[0];
  EXPECT_EQ(reason[0], reason[1]);
  EXPECT_EQ(t_fall[0], t_fall[1]);  // the same physics step
}
