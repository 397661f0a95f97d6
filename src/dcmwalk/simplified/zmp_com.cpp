#include "dcmwalk/simplified/zmp_com.hpp"

#include <sstream>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::simplified {

void ZmpCom::initialize(const ZmpComParams& p, double omega) {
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
  p_ = p;
  omega_ = omega;
  reset(Eigen::Vector2d::Zero(), true);
}

void ZmpCom::reset(const Eigen::Vector2d& W_x_des, bool walking) {
  out_ = {};
  out_.W_x_des = W_x_des;
  mode_walking_ = walking;
  blend_t_ = 1e9;
  const ZmpComGains& g = walking ? p_.walking : p_.standing;
  out_.k_zmp = from_kzmp_ = g.k_zmp;
  out_.k_com = from_kcom_ = g.k_com;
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
  const Eigen::Vector2d v = in.W_x_dot_ref - out_.k_zmp.cwiseProduct(in.W_r_ref - in.W_r) +
                            out_.k_com.cwiseProduct(in.W_x_ref - in.W_x);
  if (!v.allFinite() || !(in.dt >= 0)) {
    out_.ok = false;
    return false;  // keep the previous output
  }
  out_.W_x_dot_des = v;
  out_.W_x_des += v * in.dt;
  out_.ok = true;
  return true;
}

}  // namespace dcmwalk::simplified
