// ZMP-CoM controller, paper eq. (13):
//   com_dot* = x_dot_ref - K_zmp (r_ref - r) + K_com (x_ref - x),   0 < K_zmp < omega,  K_com > omega
// (diagonal gains, per axis). Two gain sets, walking and standing; on a switch the gains blend from the
// old set to the new one with a minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 over
// blend_time [s]. Inputs (world W, ground plane, SI): CoM x and reference x_ref (2) [m], reference CoM
// velocity x_dot_ref (2) [m/s], desired ZMP r_ref (from the DCM controller) and measured ZMP r (2) [m],
// walking flag, dt [s]. Output: desired CoM velocity com_dot* (2) [m/s] and its integral (the desired
// CoM position, 2) [m]. No heap allocation.
#pragma once

#include <Eigen/Core>

#include "dcmwalk/common/params.hpp"

namespace dcmwalk::simplified {

struct ZmpComGains {
  Eigen::Vector2d k_zmp{1.0, 1.0};  ///< K_zmp, in (0, omega) [1/s]
  Eigen::Vector2d k_com{4.0, 4.0};  ///< K_com, > omega [1/s]
  template <class V>
  void visit(V& v) {
    v.vec("k_zmp", k_zmp, "1/s", gt(0.0), "ZMP gain K_zmp (x, y), eq. (13); must be below omega");
    v.vec("k_com", k_com, "1/s", gt(0.0), "CoM gain K_com (x, y), eq. (13); must exceed omega");
  }
};

struct ZmpComParams {
  ZmpComGains walking{{1.0, 1.0}, {5.0, 5.0}};
  ZmpComGains standing{{0.5, 0.5}, {6.0, 6.0}};
  double blend_time = 0.1;  ///< [s] minimum-jerk blend between gain sets
  template <class V>
  void visit(V& v) {
    v.section("walking", walking);
    v.section("standing", standing);
    v.num("blend_time", blend_time, "s", ge(0.0), "Duration of the minimum-jerk gain blend");
  }
};

struct ZmpComIn {
  Eigen::Vector2d W_x = Eigen::Vector2d::Zero();          ///< CoM [m]
  Eigen::Vector2d W_x_ref = Eigen::Vector2d::Zero();      ///< CoM reference [m]
  Eigen::Vector2d W_x_dot_ref = Eigen::Vector2d::Zero();  ///< CoM velocity reference [m/s]
  Eigen::Vector2d W_r_ref = Eigen::Vector2d::Zero();      ///< desired ZMP [m]
  Eigen::Vector2d W_r = Eigen::Vector2d::Zero();          ///< measured ZMP [m]
  bool walking = true;
  double dt = 0.01;  ///< [s]
};

struct ZmpComOut {
  Eigen::Vector2d W_x_dot_des = Eigen::Vector2d::Zero();  ///< com_dot* [m/s]
  Eigen::Vector2d W_x_des = Eigen::Vector2d::Zero();      ///< integral of com_dot* [m]
  Eigen::Vector2d k_zmp = Eigen::Vector2d::Zero(), k_com = Eigen::Vector2d::Zero();  ///< gains in use
  bool ok = true;
};

class ZmpCom {
 public:
  /// Validates (ConfigError naming "zmp_com.<set>.<gain>" against omega) and resets.
  void initialize(const ZmpComParams& p, double omega);
  /// Sets the integrated desired CoM and the gain set without a blend.
  void reset(const Eigen::Vector2d& W_x_des, bool walking);
  void setInput(const ZmpComIn& in) { in_ = in; }
  bool advance();
  const ZmpComOut& output() const { return out_; }

 private:
  ZmpComParams p_;
  double omega_ = 1.0;
  ZmpComIn in_;
  ZmpComOut out_;
  bool mode_walking_ = true;
  double blend_t_ = 1e9;
  Eigen::Vector2d from_kzmp_, from_kcom_;
};

}  // namespace dcmwalk::simplified
