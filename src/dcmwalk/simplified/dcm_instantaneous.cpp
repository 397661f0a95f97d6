#include "dcmwalk/simplified/dcm_instantaneous.hpp"

#include "dcmwalk/common/error.hpp"

namespace dcmwalk::simplified {

const char* toString(DcmStatus s) {
  switch (s) {
    case DcmStatus::ok: return "ok";
    case DcmStatus::clamped: return "clamped";
    case DcmStatus::fallback: return "fallback";
    case DcmStatus::failed: return "failed";
  }
  return "unknown";
}

void DcmInstantaneous::initialize(const DcmInstantaneousParams& p, double omega) {
  validateParams(p, "dcm_controller.instantaneous");
  if (!(omega > 0) || !std::isfinite(omega)) throw ConfigError(expectedGot("omega", "> 0 1/s", omega));
  p_ = p;
  omega_ = omega;
  out_ = {};
}

Eigen::Vector2d DcmInstantaneous::law(const DcmInstantaneousIn& in, bool clamp) const {
  Eigen::Vector2d r = in.W_xi_ref - in.W_xi_ref_dot / omega_ + p_.kp.cwiseProduct(in.W_xi - in.W_xi_ref) +
                      p_.ki.cwiseProduct(out_.integral);
  if (clamp && in.support.n > 0) {
    Eigen::Vector2d rc;
    if (minimizeOverPolygon(Eigen::Vector2d::Ones(), r, in.support, rc)) r = rc;
  }
  return r;
}

DcmStatus DcmInstantaneous::advance() {
  const DcmInstantaneousIn& in = in_;
  if (!in.W_xi.allFinite() || !in.W_xi_ref.allFinite() || !in.W_xi_ref_dot.allFinite() || !(in.dt >= 0)) {
    out_.status = DcmStatus::failed;  // keep the previous output
    return out_.status;
  }
  const Eigen::Vector2d e = in.W_xi - in.W_xi_ref;
  const Eigen::Vector2d r_free = law(in, false);
  Eigen::Vector2d r = r_free;
  bool clamped = false;
  if (p_.clamp_to_polygon && in.support.n > 0 && !in.support.contains(r_free)) {
    Eigen::Vector2d rc;
    if (minimizeOverPolygon(Eigen::Vector2d::Ones(), r_free, in.support, rc)) r = rc, clamped = true;
  }
  // Conditional integration: on an axis where the clamp cut the output, integrate only if that reduces
  // the cut (the error and the saturation have opposite signs).
  for (int i = 0; i < 2; ++i) {
    const double cut = r_free[i] - r[i];
    const bool winding = clamped && std::abs(cut) > 1e-12 && cut * e[i] > 0;
    if (!winding) out_.integral[i] += e[i] * in.dt;
    out_.integral[i] = std::clamp(out_.integral[i], -p_.integral_limit[i], p_.integral_limit[i]);
  }
  out_.W_r_zmp = r;
  out_.status = clamped ? DcmStatus::clamped : DcmStatus::ok;
  return out_.status;
}

}  // namespace dcmwalk::simplified
