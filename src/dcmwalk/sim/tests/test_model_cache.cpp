// The compiled-model cache (sim/model_cache.hpp) gives the plant the model it would have compiled: bit-identical
// physics from a cache hit, a new entry for a changed parameter or asset, a recompile over a corrupt entry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "dcmwalk/sim/model_cache.hpp"
#include "dcmwalk/sim/plant.hpp"
#include "biped_fixture.hpp"

using namespace dcmwalk;
using namespace dcmwalk::sim;
namespace fs = std::filesystem;

namespace {

// A cache directory of the test's own, set through DCMWALK_MODEL_CACHE for the test's lifetime.
struct CacheDir {
  std::string path;
  explicit CacheDir(const std::string& name) {
    path = (fs::temp_directory_path() / ("dcmwalk_model_cache_" + name + "_" + std::to_string(::getpid()))).string();
    fs::remove_all(path);
    ::setenv("DCMWALK_MODEL_CACHE", path.c_str(), 1);
  }
  ~CacheDir() {
    ::unsetenv("DCMWALK_MODEL_CACHE");
    fs::remove_all(path);
  }
  int entries() const {
    int k = 0;
    if (fs::exists(path))
      for (const auto& e : fs::directory_iterator(path)) k += e.path().extension() == ".mjb";
    return k;
  }
};

// 300 ticks (3 s) holding the home posture with a push at 1 s; the base and joint positions at the end.
Eigen::VectorXd episode(const model::RobotConfig& cfg, const SimParams& sp) {
  Plant p(cfg, sp, 7);
  p.addPush({cfg.torso_frame, Eigen::Vector3d(0, 30, 0), 1.0, 0.2});
  JointCommand c;
  c.mode = JointCommand::Mode::Position;
  c.s_des = p.homePosture();
  c.s_dot_des = Eigen::VectorXd::Zero(p.nJoints());
  for (int k = 0; k < 300; ++k) EXPECT_TRUE(p.step(c)) << p.fallReason();
  return p.qpos();
}

SimParams nominal(bool cache) {
  SimParams sp;
  sp.profile = "nominal";
  sp.model_cache = cache;
  return sp;
}

}  // namespace

TEST(ModelCache, APlantFromACacheHitStepsBitForBitAsOneCompiledFromTheDescription) {
  CacheDir dir("hit");
  EXPECT_EQ(modelCacheDir(), dir.path);
  const model::RobotConfig cfg = model::RobotConfig::load("icub_v2_5");
  const Eigen::VectorXd compiled = episode(cfg, nominal(false));
  EXPECT_EQ(dir.entries(), 0);  // sim.model_cache=false neither reads nor writes
  const Eigen::VectorXd miss = episode(cfg, nominal(true));
  EXPECT_EQ(dir.entries(), 1);
  const Eigen::VectorXd hit = episode(cfg, nominal(true));
  EXPECT_EQ(dir.entries(), 1);
  ASSERT_EQ(compiled.size(), hit.size());
  EXPECT_EQ((compiled - miss).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((compiled - hit).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ModelCache, AChangedParameterIsANewEntryAndACorruptEntryIsRecompiled) {
  CacheDir dir("param");
  const model::RobotConfig cfg = model::RobotConfig::load("icub_v2_5");
  SimParams thick = nominal(true);
  thick.foot_box_height = 0.03;  // changes the compiled model (the foot boxes)
  const Eigen::VectorXd a = episode(cfg, nominal(true));
  const Eigen::VectorXd b = episode(cfg, thick);
  EXPECT_EQ(dir.entries(), 2);
  EXPECT_GT((a - b).cwiseAbs().maxCoeff(), 1e-6);  // the two entries are not the same model
  for (const auto& e : fs::directory_iterator(dir.path)) fs::resize_file(e.path(), 100);  // corrupt both
  EXPECT_EQ((episode(cfg, nominal(true)) - episode(cfg, nominal(false))).cwiseAbs().maxCoeff(), 0.0);
  int whole = 0;
  for (const auto& e : fs::directory_iterator(dir.path)) whole += fs::file_size(e.path()) > 100u;
  EXPECT_EQ(dir.entries(), 2);
  EXPECT_EQ(whole, 1);  // the nominal entry was rewritten whole; the thick one is rewritten when next used
}

TEST(ModelCache, AChangedMeshFileIsANewEntry) {
  CacheDir dir("asset");
  const std::string base = dir.path + "_robot";
  fs::create_directories(base);
  const std::string mesh = base + "/shell.obj";
  auto writeMesh = [&](double s) {
    std::ofstream(mesh) << "v 0 0 0\nv " << s << " 0 0\nv 0 " << s << " 0\nv 0 0 " << s
                        << "\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  };
  writeMesh(0.1);
  const std::string file = base + "/biped.xml";
  std::ofstream(file) << fixtures::bipedMjcf(R"(<mesh name="shell" file="shell.obj"/>)",
                                            R"(<geom type="mesh" mesh="shell" contype="0" conaffinity="0" mass="0"/>)");
  const model::RobotConfig c = fixtures::bipedConfig(file);
  { Plant p(c, nominal(true), 1); }
  { Plant p(c, nominal(true), 1); }
  EXPECT_EQ(dir.entries(), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // a later modification time
  writeMesh(0.2);
  { Plant p(c, nominal(true), 1); }
  EXPECT_EQ(dir.entries(), 2);
  fs::remove_all(base);
}
