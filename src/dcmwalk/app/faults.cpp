#include "dcmwalk/app/faults.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "dcmwalk/app/run_log.hpp"
#include "dcmwalk/common/error.hpp"

namespace dcmwalk::app {

namespace {
bool at(double t, double t_fault, double dt) { return t_fault >= 0.0 && t >= t_fault - 1e-9 && t < t_fault + dt - 1e-9; }
bool within(double t, double t0, double dur) { return t0 >= 0.0 && t >= t0 - 1e-9 && t < t0 + dur - 1e-9; }
std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

FaultInjector::FaultInjector(const FaultParams& p, const std::vector<std::string>& joints, double dt) : p_(p), dt_(dt) {
  validateParams(p_, "scenario.faults");
  any_ = p.ik_fail_time >= 0 || p.ft_time >= 0 || p.encoder_spike_time >= 0 || p.imu_bias_step_time >= 0 ||
         p.late_tick_time >= 0;
  if (!p.encoder_spike_joint.empty()) {
    joint_ = -1;
    for (size_t i = 0; i < joints.size(); ++i)
      if (joints[i] == p.encoder_spike_joint) joint_ = static_cast<int>(i);
    if (joint_ < 0)
      throw ConfigError(expectedGot("scenario.faults.encoder_spike_joint", "one of the controlled joints",
                                    "'" + p.encoder_spike_joint + "'"));
  }
}

bool FaultInjector::beforeTick(double t, estimation::SensorInput& in, controller::WalkingController& ctrl) {
  if (!any_) return true;
  if (!ik_done_ && p_.ik_fail_time >= 0 && t >= p_.ik_fail_time - 1e-9) {
    ctrl.injectIkFailures(p_.ik_fail_ticks);
    events_.push_back(fmt("ik_fail at %.2f s for %.0f ticks", t, p_.ik_fail_ticks));
    ik_done_ = true;
  }
  if (within(t, p_.ft_time, p_.ft_duration)) {
    model::Vector6d& w = p_.ft_foot == "left" ? in.L_wrench : in.R_wrench;
    if (!stuck_init_) {
      stuck_ = w;
      stuck_init_ = true;
      events_.push_back(fmt(("ft_" + p_.ft_mode + " (" + p_.ft_foot + ") at %.2f s for %.2f s").c_str(), t,
                            p_.ft_duration));
    }
    if (p_.ft_mode == "dropout") w.setZero();
    else w = stuck_;
  }
  if (!spike_done_ && at(t, p_.encoder_spike_time, dt_)) {
    in.s[joint_] += p_.encoder_spike_rad;
    events_.push_back(fmt("encoder_spike at %.2f s of %.3f rad", t, p_.encoder_spike_rad));
    spike_done_ = true;
  }
  if (p_.imu_bias_step_time >= 0 && t >= p_.imu_bias_step_time - 1e-9) {
    const Eigen::Vector3d r = p_.imu_bias_step_deg * M_PI / 180.0;
    if (r.norm() > 0) in.W_R_imu = in.W_R_imu * Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix();
    if (at(t, p_.imu_bias_step_time, dt_))
      events_.push_back(fmt("imu_bias_step at %.2f s of %.2f deg", t, p_.imu_bias_step_deg.norm()));
  }
  if (late_left_ < 0 && at(t, p_.late_tick_time, dt_)) {
    late_left_ = p_.late_tick_count;
    events_.push_back(fmt("late_tick at %.2f s: command held %.0f ticks", t, p_.late_tick_count));
  }
  if (late_left_ > 0) {
    --late_left_;
    ++skipped_ticks_;
    return false;
  }
  return true;
}

void FaultInjector::afterTick(const controller::ControllerOutput& o, bool ran) {
  static const char* const names[2] = {"L_wrench", "R_wrench"};
  for (int f = 0; f < 2; ++f) {  // the sensor monitor's verdicts as they change (estimation/sensor_monitor.hpp)
    const estimation::FtFault now = o.estimate.ft_fault[f];
    if (now == ft_state_[f]) continue;
    if (now != estimation::FtFault::none) {
      ft_since_[f] = o.t;
      sensor_events_.push_back(fmt((std::string(names[f]) + " " + estimation::ftFaultName(now) +
                                    " at %.2f s").c_str(), o.t));
    } else {
      sensor_events_.push_back(fmt((std::string(names[f]) + " trusted again at %.2f s (faulty for %.2f s)").c_str(),
                                   o.t, o.t - ft_since_[f]));
    }
    ft_state_[f] = now;
  }
  if (o.safe_stop.active && !safe_stop_) {
    safe_stop_ = true;
    safe_stop_t_ = o.safe_stop.t;
    sensor_events_.push_back(fmt((std::string("safe stop at %.2f s: ") + o.safe_stop.signal + " " + o.safe_stop.reason +
                                  " too long; the step in progress lands, then standing in double support").c_str(),
                                 o.safe_stop.t));
  }
  if (!ran) ++rejected_ticks_;
  if (ran && o.ik_warning) ++ik_warning_ticks_;
  if (o.fault.active && !safe_hold_) {
    safe_hold_ = true;
    safe_hold_what_ = std::string(o.fault.block) + ": " + o.fault.signal;
    safe_hold_t_ = o.fault.t;
  }
}

Json FaultInjector::json(bool fell) const {
  Json j;
  std::string ev;
  for (size_t i = 0; i < events_.size(); ++i) ev += (i ? "; " : "") + events_[i];
  Json reaction;
  reaction.num("ik_fallback_ticks", ik_warning_ticks_)
      .num("ticks_not_run_late", skipped_ticks_)
      .num("ticks_refused_by_the_controller", rejected_ticks_)
      .flag("safe_hold", safe_hold_)
      .str("safe_hold_signal", safe_hold_what_)
      .num("safe_hold_time_s", safe_hold_t_)
      .str("sensor_faults", sensorFaults())
      .flag("safe_stop", safe_stop_)
      .num("safe_stop_time_s", safe_stop_t_);
  j.str("injected", ev)
      .obj("reaction", reaction)
      .str("outcome", fell ? "fell" : safe_hold_ || safe_stop_ ? "stopped safely" : "walked on");
  return j;
}

std::string FaultInjector::sensorFaults() const {
  std::string s;
  for (size_t i = 0; i < sensor_events_.size(); ++i) s += (i ? "; " : "") + sensor_events_[i];
  return s;
}

}  // namespace dcmwalk::app
