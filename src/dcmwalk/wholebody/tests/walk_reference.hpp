// Synthetic walking reference for the kinematic IK tests and the IK benchmark: the robot starts standing in the
// home posture, then 10 steps (right first), each a 0.3 s double support and a 0.9 s swing in which the swing
// foot moves forward by cubic splines (x: 0.2 m, 0.1 m on the first step; z: 2 cm apex); the CoM moves
// smoothly from feet midpoint to feet midpoint with a 2 cm lateral sway towards the stance foot.
#pragma once

#include <cmath>

#include "dcmwalk/model/robot_model.hpp"
#include "dcmwalk/wholebody/qp_ik.hpp"

namespace dcmwalk::wholebody::walkref {

/// iCub's model, loaded once per test binary.
inline const model::RobotModel& icubModel() {
  static model::RobotModel m(model::RobotConfig::load("icub_v2_5"));
  return m;
}

struct Standing {
  model::Pose W_H_B;
  Eigen::VectorXd s;
  model::Pose W_H_L, W_H_R;
  Eigen::Vector3d W_p_com;
  Eigen::Matrix3d W_R_T;
};

/// Home posture with the soles flat on the ground (z = 0), their midpoint at the world origin, x forward.
inline Standing standingAtHome(const model::RobotModel& m) {
  model::RobotData d(m);
  Standing st;
  st.s = m.homePosture();
  model::update(m, d, model::Pose::identity(), st.s);
  const model::Pose L = model::framePose(m, d, m.leftSoleFrame());
  const model::Pose R = model::framePose(m, d, m.rightSoleFrame());
  // Base rotation making the left sole frame world-aligned; position putting the soles' midpoint at 0.
  st.W_H_B.R = L.R.transpose();
  st.W_H_B.p = -st.W_H_B.R * (0.5 * (L.p + R.p));
  model::update(m, d, st.W_H_B, st.s);
  st.W_H_L = model::framePose(m, d, m.leftSoleFrame());
  st.W_H_R = model::framePose(m, d, m.rightSoleFrame());
  st.W_p_com = model::comPosition(m, d);
  st.W_R_T = model::framePose(m, d, m.torsoFrame()).R;
  return st;
}

inline double smooth(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

class WalkReference {
 public:
  static constexpr int kSteps = 10;
  static constexpr double kDouble = 0.3, kSwing = 0.9, kStep = kDouble + kSwing, kStart = 1.0;
  explicit WalkReference(const Standing& st) : st_(st) {}
  double duration() const { return kStart + kSteps * kStep + 1.0; }

  /// Positions at t (feet, CoM); orientations stay those of the standing pose.
  void positions(double t, Eigen::Vector3d& pL, Eigen::Vector3d& pR, Eigen::Vector3d& c) const {
    double xL = st_.W_H_L.p.x(), xR = st_.W_H_R.p.x();
    pL = st_.W_H_L.p;
    pR = st_.W_H_R.p;
    const double c0x = st_.W_p_com.x() - 0.5 * (xL + xR);  // CoM offset ahead of the feet midpoint
    c = st_.W_p_com;
    if (t < kStart) return;
    const double tau = t - kStart;
    const int k = std::min(static_cast<int>(tau / kStep), kSteps);
    // Feet x after k completed steps: right first, each landing 0.1 m ahead of the other foot.
    for (int j = 0; j < k; ++j) (j % 2 == 0 ? xR : xL) = (j % 2 == 0 ? xL : xR) + 0.1;
    double mid0 = 0.5 * (xL + xR), mid1 = mid0;
    double sway = 0.0;
    if (k < kSteps) {
      const double ts = tau - k * kStep;
      const bool right_swing = (k % 2 == 0);
      double& xs = right_swing ? xR : xL;
      const double target = (right_swing ? xL : xR) + 0.1;
      mid1 = 0.5 * ((right_swing ? xL : xR) + target);
      const double x0 = xs;
      Eigen::Vector3d& p = right_swing ? pR : pL;
      if (ts > kDouble) {
        const double u = (ts - kDouble) / kSwing;
        xs = x0 + (target - x0) * smooth(u);
        p.z() += 0.02 * (u < 0.5 ? smooth(2.0 * u) : smooth(2.0 - 2.0 * u));
      }
      const double sgn = right_swing ? 1.0 : -1.0;  // sway towards the stance (left: +y) foot
      sway = 0.02 * sgn * std::sin(M_PI * ts / kStep);
      c.x() = mid0 + (mid1 - mid0) * smooth(ts / kStep) + c0x;
    } else {
      c.x() = mid0 + c0x;
    }
    c.y() += sway;
    pL.x() = xL;
    pR.x() = xR;
  }

  /// The IK input at t: references (velocities by central differences) and `measured` state.
  void fill(double t, WholeBodyIn& in) const {
    Eigen::Vector3d pL, pR, c, pLp, pRp, cp, pLm, pRm, cm;
    const double h = 1e-5;
    positions(t, pL, pR, c);
    positions(t + h, pLp, pRp, cp);
    positions(t - h, pLm, pRm, cm);
    in.W_H_L_ref.p = pL;
    in.W_H_L_ref.R = st_.W_H_L.R;
    in.W_H_R_ref.p = pR;
    in.W_H_R_ref.R = st_.W_H_R.R;
    in.W_v_L_ref.setZero();
    in.W_v_R_ref.setZero();
    in.W_v_L_ref.head<3>() = (pLp - pLm) / (2 * h);
    in.W_v_R_ref.head<3>() = (pRp - pRm) / (2 * h);
    in.W_p_com_ref = c;
    in.W_v_com_ref = (cp - cm) / (2 * h);
    in.W_R_T_ref = st_.W_R_T;
  }

 private:
  Standing st_;
};

}  // namespace dcmwalk::wholebody::walkref
