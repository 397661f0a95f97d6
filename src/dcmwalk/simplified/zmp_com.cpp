#include "dcmwalk/simplified/zmp_com.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/common/loop_margin.hpp"
#include "dcmwalk/common/low_pass.hpp"

namespace dcmwalk::simplified {

double zmpLoopSpectralRadius(double k_zmp, double omega, double dt, double cutoff_hz, int delay_ticks) {
  DCMWALK_CHECK(omega > 0 && dt > 0 && k_zmp >= 0 && cutoff_hz >= 0 && delay_ticks >= 0 && delay_ticks < 32,
                "zmpLoopSpectralRadius: arguments out of range");
  const double a = k_zmp / (omega * omega * dt);
  const double alpha = cutoff_hz > 0 ? lowPassAlpha(cutoff_hz, dt) : 1.0;
  // (1 - (1 - alpha) z^-1) + a alpha z^(-1-n) (1 - z^-1) = 0, times z^(n+2): monic, degree N = n + 2.
  const int N = delay_ticks + 2;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(N + 1);  // c[i]: coefficient of z^(N - i)
  c[0] += 1.0;
  c[1] += -(1.0 - alpha);
  c[1 + delay_ticks] += a * alpha;
  c[2 + delay_ticks] += -a * alpha;
  return monicSpectralRadius(c);
}

double zmpLoopGainMargin(double k_zmp, double omega, double dt, double cutoff_hz, int delay_ticks) {
  return gainMarginByBisection(
      [&](double m) { return zmpLoopSpectralRadius(m * k_zmp, omega, dt, cutoff_hz, delay_ticks) < 1.0; });
}

double zmpCutoffForMargin(double k_zmp, double omega, double dt, double margin, int delay_ticks) {
  auto ok = [&](double fc) { return zmpLoopGainMargin(k_zmp, omega, dt, fc, delay_ticks) >= margin; };
  if (ok(50.0)) return 50.0;
  double lo = 0.0, hi = 50.0;
  while (hi - lo > 1e-4) {
    const double m = 0.5 * (lo + hi);
    (ok(m) ? lo : hi) = m;
  }
  return lo;
}

void checkZmpLoopMargin(const ZmpComParams& p, double omega, double dt, double cutoff_hz,
                        const std::string& cutoff_field) {
  if (p.law != "velocity") return;
  const std::pair<const ZmpComGains*, const char*> sets[] = {{&p.walking, "walking"}, {&p.standing, "standing"}};
  for (const auto& [g, name] : sets) {
    const double k = g->k_zmp.maxCoeff();
    if (zmpLoopGainMargin(k, omega, dt, cutoff_hz) >= 1.0) continue;
    const double lo = zmpCutoffForMargin(k, omega, dt, 1.0);  // the largest stable cutoff
    std::ostringstream w;
    w.precision(3);
    w << "a cutoff below " << lo << " Hz: with zmp_com." << name << ".k_zmp = " << k << " 1/s, omega = " << omega
      << " 1/s and dt = " << dt << " s the ZMP-CoM loop (eq. 13) through the position servo is unstable above it "
      << "(gain margin " << zmpLoopGainMargin(k, omega, dt, cutoff_hz) << " < 1; see zmp_com.hpp); or a lower k_zmp";
    throw ConfigError(expectedGot(cutoff_field, w.str(), cutoff_hz));
  }
}

void ZmpCom::initialize(const ZmpComParams& p, double omega, double dt, bool stiff_servo) {
  validateParams(p, "zmp_com");
  if (!(omega > 0) || !std::isfinite(omega)) throw ConfigError(expectedGot("omega", "> 0 1/s", omega));
  auto check = [&](const ZmpComGains& g, const std::string& set) {
    for (int i = 0; i < 2; ++i) {
      if (!(g.k_zmp[i] < omega)) {
        std::ostringstream w;
        w << "in (0, omega = " << omega << ") 1/s";
        throw ConfigError(expectedGot("zmp_com." + set + ".k_zmp", w.str(), g.k_zmp[i]));
      }
      if (!(g.k_com[i] > omega)) {
        std::ostringstream w;
        w << "> omega = " << omega << " 1/s";
        throw ConfigError(expectedGot("zmp_com." + set + ".k_com", w.str(), g.k_com[i]));
      }
    }
  };
  check(p.walking, "walking");
  check(p.standing, "standing");
  if (!(dt > 0) || !std::isfinite(dt)) throw ConfigError(expectedGot("dt", "> 0 s", dt));
  p_ = p;
  omega_ = omega;
  cutoff_hz_ = p.zmp_cutoff_hz;
  if (cutoff_hz_ == 0.0) {
    const double k = std::max(p.walking.k_zmp.maxCoeff(), p.standing.k_zmp.maxCoeff());
    cutoff_hz_ = stiff_servo ? zmpCutoffForMargin(k, omega, dt, p.loop_gain_margin) : 10.0;
    if (!(cutoff_hz_ > 0))
      throw ConfigError(expectedGot("zmp_com.loop_gain_margin", "a margin some cutoff reaches with K_zmp = " +
                                                                    std::to_string(k) + " 1/s",
                                    p.loop_gain_margin));
  }
  acceleration_ = p.law == "acceleration";
  reset(Eigen::Vector2d::Zero(), true);
}

void ZmpCom::reset(const Eigen::Vector2d& W_x_des, bool walking) {
  out_ = {};
  out_.W_x_des = W_x_des;
  a_hist_.fill(Eigen::Vector2d::Zero());
  v_dev_.setZero();
  r_filt_init_ = false;
  a_head_ = 0;
  mode_walking_ = walking;
  blend_t_ = 1e9;
  const ZmpComGains& g = walking ? p_.walking : p_.standing;
  out_.k_zmp = from_kzmp_ = g.k_zmp;
  out_.k_com = from_kcom_ = g.k_com;
}

// Eq. (13) as written: the desired CoM velocity from the measured (filtered) ZMP.
Eigen::Vector2d ZmpCom::velocityLaw() const {
  const ZmpComIn& in = in_;
  return in.W_x_dot_ref - out_.k_zmp.cwiseProduct(in.W_r_ref - r_filt_) + out_.k_com.cwiseProduct(in.W_x_ref - in.W_x);
}

// Eq. (13) through the LIP (see the header): the ZMP target, the ZMP disturbance observer, and the CoM
// acceleration that realizes the target. Returns x_ddot*.
Eigen::Vector2d ZmpCom::accelerationLaw(Eigen::Vector2d& r_target, Eigen::Vector2d& d_hat,
                                        Eigen::Vector2d& v_dev) const {
  const ZmpComIn& in = in_;
  const double w2 = omega_ * omega_;
  v_dev = v_dev_;
  if (p_.velocity_feedback_hz > 0)
    v_dev += lowPassAlpha(p_.velocity_feedback_hz, in.dt) * (in.W_x_dot - out_.W_x_dot_des - v_dev);
  const Eigen::Vector2d x_dot = out_.W_x_dot_des + v_dev;
  r_target = in.W_r_ref - (in.W_x_dot_ref - x_dot + out_.k_com.cwiseProduct(in.W_x_ref - in.W_x))
                              .cwiseQuotient(out_.k_zmp);
  d_hat = out_.W_d_hat;
  if (in.r_valid) {  // the measured ZMP minus the LIP's ZMP of the acceleration commanded last tick
    const int n = p_.command_delay_ticks;  // the acceleration commanded 1 + n ticks ago
    const Eigen::Vector2d& a_old = a_hist_[(a_head_ + kMaxDelayTicks + 1 - n) % (kMaxDelayTicks + 1)];
    const Eigen::Vector2d d_raw = in.W_r - (in.W_x - a_old / w2);
    const double alpha = lowPassAlpha(p_.disturbance_cutoff_hz, in.dt);
    d_hat += alpha * (d_raw - d_hat);
  }
  return w2 * (in.W_x - r_target + p_.disturbance_gain * d_hat);
}

bool ZmpCom::advance() {
  const ZmpComIn& in = in_;
  if (in.walking != mode_walking_) {  // start a blend from the gains in use now
    from_kzmp_ = out_.k_zmp;
    from_kcom_ = out_.k_com;
    mode_walking_ = in.walking;
    blend_t_ = 0.0;
  }
  const ZmpComGains& g = mode_walking_ ? p_.walking : p_.standing;
  blend_t_ += in.dt;
  const double tau = p_.blend_time > 0 ? std::clamp(blend_t_ / p_.blend_time, 0.0, 1.0) : 1.0;
  const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
  out_.k_zmp = from_kzmp_ + s * (g.k_zmp - from_kzmp_);
  out_.k_com = from_kcom_ + s * (g.k_com - from_kcom_);
  Eigen::Vector2d v, r_target = Eigen::Vector2d::Zero(), d_hat = Eigen::Vector2d::Zero(),
                  a = Eigen::Vector2d::Zero(), v_dev = Eigen::Vector2d::Zero();
  if (acceleration_) {
    a = accelerationLaw(r_target, d_hat, v_dev);
    v = out_.W_x_dot_des + a * in.dt;
  } else {
    if (in.r_valid) {  // the measured ZMP's low-pass
      const double alpha = lowPassAlpha(cutoff_hz_, in.dt);
      r_filt_ = r_filt_init_ ? Eigen::Vector2d(r_filt_ + alpha * (in.W_r - r_filt_)) : in.W_r;
      r_filt_init_ = true;
    } else {  // no measurement (feet unloaded, a sensor out): no ZMP feedback, the filter restarts from r_ref
      r_filt_ = in.W_r_ref;
    }
    v = velocityLaw();
  }
  if (!v.allFinite() || !a.allFinite() || !d_hat.allFinite() || !(in.dt >= 0)) {
    out_.ok = false;
    return false;  // keep the previous output
  }
  if (acceleration_) {
    v_dev_ = v_dev;
    a_head_ = (a_head_ + 1) % (kMaxDelayTicks + 1);
    a_hist_[a_head_] = a;
  }
  out_.W_r_target = r_target;
  out_.W_x_ddot_des = a;
  out_.W_d_hat = d_hat;
  out_.W_x_dot_des = v;
  out_.W_x_des += v * in.dt;
  out_.offset_bounded = false;
  // No windup against a CoP saturated on a foot edge (header); walking only, not in a standing recovery plan.
  if (p_.command_offset_max > 0.0 && in.walking && in.bound_offset) {
    for (int i = 0; i < 2; ++i) {  // only an offset beyond the bound is touched (inside it: the law's to the bit)
      const double d = out_.W_x_des(i) - in.W_x(i), m = p_.command_offset_max;
      if (std::abs(d) > m) {
        out_.W_x_des(i) = in.W_x(i) + (d > 0 ? m : -m);
        out_.offset_bounded = true;
      }
    }
  }
  out_.ok = true;
  return true;
}

}  // namespace dcmwalk::simplified
