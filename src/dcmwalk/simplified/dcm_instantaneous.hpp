// Instantaneous DCM controller, paper eq. (7):
//   r_zmp = xi_ref - xi_ref_dot / omega + K_p (xi - xi_ref) + K_i * integral (xi - xi_ref) dt,
// K_p > 1, K_i >= 0 (diagonal, per axis). Closed loop (eq. 8): the DCM error and its integral -> 0.
// Anti-windup: the integral is clamped to +-integral_limit, and it is not integrated further on an axis
// while the output is saturated by the polygon clamp in the direction that would grow it.
// Inputs (world W, ground plane, SI): DCM xi (2) [m], reference xi_ref (2) [m], xi_ref_dot (2) [m/s],
// support polygon (halfplanes, used when clamp_to_polygon or for clampedOutput), dt [s].
// Output: desired ZMP r_zmp (2) [m]. No heap allocation in advance().
#pragma once

#include <Eigen/Core>

#include "dcmwalk/simplified/dcm_params.hpp"
#include "dcmwalk/simplified/polygon.hpp"

namespace dcmwalk::simplified {

enum class DcmStatus { ok, clamped, fallback, failed };
const char* toString(DcmStatus s);

struct DcmInstantaneousIn {
  Eigen::Vector2d W_xi = Eigen::Vector2d::Zero();          ///< measured DCM [m]
  Eigen::Vector2d W_xi_ref = Eigen::Vector2d::Zero();      ///< desired DCM [m]
  Eigen::Vector2d W_xi_ref_dot = Eigen::Vector2d::Zero();  ///< desired DCM velocity [m/s]
  HalfPlanes support;                                      ///< support polygon (n = 0: none)
  double dt = 0.01;                                        ///< control period [s]
};

struct DcmInstantaneousOut {
  Eigen::Vector2d W_r_zmp = Eigen::Vector2d::Zero();  ///< desired ZMP [m]
  Eigen::Vector2d integral = Eigen::Vector2d::Zero();  ///< integral of the DCM error [m s]
  DcmStatus status = DcmStatus::ok;
};

class DcmInstantaneous {
 public:
  /// Validates (ConfigError naming "dcm_controller.instantaneous.<field>") and resets the integral.
  void initialize(const DcmInstantaneousParams& p, double omega);
  void setInput(const DcmInstantaneousIn& in) { in_ = in; }
  DcmStatus advance();
  const DcmInstantaneousOut& output() const { return out_; }
  void reset() { out_.integral.setZero(); }
  /// The law (eq. 7) for given inputs without touching the state, clamped into `P` when P.n > 0.
  Eigen::Vector2d law(const DcmInstantaneousIn& in, bool clamp) const;

 private:
  DcmInstantaneousParams p_;
  double omega_ = 1.0;
  DcmInstantaneousIn in_;
  DcmInstantaneousOut out_;
};

}  // namespace dcmwalk::simplified
