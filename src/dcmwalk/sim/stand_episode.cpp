// Standing episode with CSV log and JSON summary (see plant.hpp).
#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dcmwalk/common/files.hpp"
#include "dcmwalk/sim/plant.hpp"

namespace dcmwalk::sim {

namespace {
std::string jsonEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o;
}
}  // namespace

StandResult runStandingEpisode(const model::RobotConfig& robot, const SimParams& params, std::uint64_t seed,
                               double duration_s, const std::string& out_dir, const std::vector<Push>& pushes,
                               JointCommand::Mode servo, const std::function<bool(double, double)>& progress) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s))
    throw ConfigError(expectedGot("duration_s", "> 0 s", duration_s));
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw ConfigError("out: expected a writable directory, got '" + out_dir + "' (" + ec.message() + ")");
  Plant plant(robot, params, seed);
  for (const auto& p : pushes) plant.addPush(p);

  std::ofstream log(fs::path(out_dir) / "log.csv");
  if (!log) throw ConfigError("out: expected a writable directory, got '" + out_dir + "'");
  log << "t,base_x,base_y,base_z,base_qw,base_qx,base_qy,base_qz";
  for (const auto& j : plant.jointNames()) log << ",s_" << j;
  for (const char* foot : {"l", "r"})
    for (const char* c : {"fx", "fy", "fz", "tx", "ty", "tz"}) log << ',' << foot << "_ft_" << c;
  log << ",zmp_x,zmp_y\n";

  char buf[64];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof(buf), ",%.10g", x);
    log << buf;
  };
  auto writeRow = [&]() {
    const SensorReadings& s = plant.sensors();
    std::snprintf(buf, sizeof(buf), "%.6f", s.t);
    log << buf;
    const Pose B = plant.basePose();
    const Eigen::Quaterniond q(B.R);
    for (int k = 0; k < 3; ++k) num(B.p[k]);
    num(q.w()), num(q.x()), num(q.y()), num(q.z());
    for (int i = 0; i < s.s.size(); ++i) num(s.s[i]);
    for (int k = 0; k < 6; ++k) num(s.L_f_left[k]);
    for (int k = 0; k < 6; ++k) num(s.R_f_right[k]);
    num(s.W_p_zmp.x()), num(s.W_p_zmp.y());
    log << '\n';
  };

  JointCommand cmd;
  cmd.mode = servo;
  cmd.s_des = plant.homePosture();
  cmd.s_dot_des = Eigen::VectorXd::Zero(plant.nJoints());
  const double k_hold = 10.0;  // [1/s] velocity servo: s_dot_des = k_hold (s_home - s), as a controller would
  const long ticks = std::lround(duration_s / params.control_dt);
  writeRow();
  const auto t0 = std::chrono::steady_clock::now();
  bool interrupted = false;
  for (long k = 0; k < ticks; ++k) {
    if (servo == JointCommand::Mode::Velocity) cmd.s_dot_des = k_hold * (plant.homePosture() - plant.sensors().s);
    const bool alive = plant.step(cmd);
    writeRow();
    if (!alive) {
      log.flush();
      break;
    }
    if (progress && k % 10 == 0 && !progress(plant.time(), duration_s)) {
      interrupted = true;
      break;
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  log.flush();

  StandResult r;
  r.fell = plant.fell();
  r.fall_reason = plant.fallReason();
  r.fall_time = r.fell ? plant.fallTime() : 0.0;
  r.duration_s = plant.time();
  r.real_time_factor = wall > 0 ? r.duration_s / wall : 0.0;
  r.interrupted = interrupted;
  std::ostringstream js;
  js << "{\"fell\": " << (r.fell ? "true" : "false") << ", \"fall_reason\": \"" << jsonEscape(r.fall_reason)
     << "\", \"fall_time_s\": " << (r.fell ? std::to_string(r.fall_time) : std::string("null"))
     << ", \"duration_s\": " << r.duration_s
     << ", \"interrupted\": " << (r.interrupted ? "true" : "false") << "}\n";
  // The wall clock apart (timing.json), so that summary.json is the same bytes for the same config and seed.
  std::ostringstream tj;
  tj << "{\"wall_time_s\": " << wall << ", \"real_time_factor\": " << r.real_time_factor << "}\n";
  writeFileAtomic((fs::path(out_dir) / "timing.json").string(), tj.str());
  writeFileAtomic((fs::path(out_dir) / "summary.json").string(), js.str());
  return r;
}

}  // namespace dcmwalk::sim
