#include "dcmwalk/wholebody/qp_ik.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "dcmwalk/common/loop_margin.hpp"
#include "dcmwalk/common/so3.hpp"

namespace dcmwalk::wholebody {

namespace {
// Time constant of the lateral burst's momentum once its budget is spent (qp_ik.hpp): the trunk stops within
// about 0.1 s; slower, and the momentum's leaky return (tau, 0.3 s) would turn it 2-3 times its budget further.
constexpr double kLateralStopTau = 0.03;  // [s]
}  // namespace

using model::Pose;

const char* toString(IkStatus s) {
  switch (s) {
    case IkStatus::ok: return "ok";
    case IkStatus::relaxed: return "relaxed";
    case IkStatus::held: return "held";
    case IkStatus::least_squares: return "least_squares";
    case IkStatus::not_initialized: return "not_initialized";
  }
  return "unknown";
}

double ikTaskLoopSpectralRadius(double gain, double dt, int delay_ticks, int predict_ticks) {
  DCMWALK_CHECK(gain >= 0 && dt > 0 && delay_ticks >= 0 && delay_ticks <= 8 && (predict_ticks == 0 || predict_ticks == 1),
                "ikTaskLoopSpectralRadius: arguments out of range");
  const double a = gain * dt, ap = a * predict_ticks;
  // (z - 1)(z + a p) z^n + a z: monic of degree N = n + 2; c[i] the coefficient of z^(N - i).
  const int N = delay_ticks + 2;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(N + 1);
  c[0] = 1.0;
  c[1] = ap - 1.0;
  c[2] = -ap;
  c[N - 1] += a;
  return monicSpectralRadius(c);
}

double ikTaskLoopGainMargin(double gain, double dt, int delay_ticks, int predict_ticks) {
  return gainMarginByBisection(
      [&](double m) { return ikTaskLoopSpectralRadius(m * gain, dt, delay_ticks, predict_ticks) < 1.0; });
}

void WholeBodyParams::check() const {
  if (relaxed_task_weight < torso_weight)
    throw ConfigError("wholebody.relaxed_task_weight: expected >= wholebody.torso_weight (" +
                      std::to_string(torso_weight) + "), got " + std::to_string(relaxed_task_weight));
  if (mode == "velocity" && predict_ticks > 0) {  // the predictor's loop on a plant without delay (header)
    const std::pair<const char*, double> gains[] = {{"foot_kp", foot_kp}, {"foot_ko", foot_ko}, {"com_kp", com_kp},
                                                    {"torso_ko", torso_ko}, {"posture_gain", posture_gain}};
    for (const auto& [name, k] : gains) {
      if (ikTaskLoopGainMargin(k, dt, 0, predict_ticks) >= 1.0) continue;
      throw ConfigError(expectedGot("wholebody.predict_ticks",
                                    "0 with wholebody." + std::string(name) + " = " + std::to_string(k) +
                                        " 1/s: with the predictor a task gain of 2 / (3 dt) = " +
                                        std::to_string(2.0 / (3.0 * dt)) +
                                        " 1/s or more is unstable on a plant without actuation delay (qp_ik.hpp); "
                                        "or a lower wholebody." + name,
                                    predict_ticks));
    }
  }
}

void WholeBodyParams::check(const model::RobotModel& m) const {
  validateParams(*this, "wholebody");
  const size_t n = static_cast<size_t>(m.nJoints());
  if (!posture_deg.empty() && posture_deg.size() != n)
    throw ConfigError(expectedGot("wholebody.posture_deg", std::to_string(n) + " values (one per controlled joint) or none",
                                  std::to_string(posture_deg.size()) + " values"));
  if (!posture_weights.empty() && posture_weights.size() != n)
    throw ConfigError(expectedGot("wholebody.posture_weights",
                                  std::to_string(n) + " values (one per controlled joint) or none",
                                  std::to_string(posture_weights.size()) + " values"));
  if (!torso_frame.empty()) m.frameIndex(torso_frame, "wholebody.torso_frame");
  if (angular_momentum_axes.size() != 3)
    throw ConfigError(expectedGot("wholebody.angular_momentum_axes", "3 values (world x, y, z)",
                                  std::to_string(angular_momentum_axes.size()) + " values"));
}

WholeBodyIk::WholeBodyIk() = default;
WholeBodyIk::~WholeBodyIk() = default;

void WholeBodyIk::initialize(const WholeBodyParams& params, const model::RobotModel& model) {
  params.check(model);
  params_ = params;
  model_ = &model;
  n_ = model.nJoints();
  nv_ = model.nv();
  velocity_mode_ = params.mode == "velocity";
  predict_gated_ = params.predict_phases == "walking_double_support";
  torso_frame_ = params.torso_frame.empty() ? model.torsoFrame() : model.frameIndex(params.torso_frame);
  data_ = std::make_unique<model::RobotData>(model);

  qp::QpSettings qs;
  qs.eps_abs = params.eps_abs;
  qs.max_iter = params.max_iter;
  qs.warm_start = true;
  ours_ = params.backend == "ours";
  const std::string generic = ours_ ? "proxqp" : params.backend;  // ours falls back to ProxQP
  qp_ = qp::makeQpSolver(generic, qs, "wholebody.backend");
  qp_->setup({nv_, 15, n_});
  box_.setup(nv_, 15, n_);
  qp_relaxed_ = qp::makeQpSolver(generic, qs, "wholebody.backend");
  qp_relaxed_->setup({nv_, 0, n_});
  ls_.initialize(nv_);
  ls_on_ = params_.fallback == "least_squares";
  dt_ = params_.dt;

  s_d_.resize(n_);
  lambda_.setConstant(n_, params.posture_weight);
  for (int i = 0; i < n_; ++i) {
    s_d_[i] = params.posture_deg.empty() ? model.homePosture()[i] : params.posture_deg[i] * M_PI / 180.0;
    if (!params.posture_weights.empty()) {
      lambda_[i] *= params.posture_weights[i];
    } else if (!model.config().posture_weights.empty()) {
      lambda_[i] *= model.config().posture_weights[i];
    }
  }
  s_eval_.setZero(n_);
  lo_.setZero(n_);
  hi_.setZero(n_);
  prev_sdot_.setZero(n_);
  prev_nu_.setZero(nv_);
  J_L_.setZero(6, nv_);
  J_R_.setZero(6, nv_);
  J_T_.setZero(6, nv_);
  J_C_.setZero(3, nv_);
  A_.setZero(15, nv_);
  A_G_.setZero(6, nv_);
  DA_k_.setZero(3, nv_);
  J_roll_.setZero(nv_);
  int_k_.setZero();
  k_ref_.setZero();
  k_hip_.setZero();
  lat_q_ = 0.0;
  lat_spent_ = false;
  lat_return_ = false;
  // The joints that move neither sole: zero columns of both sole Jacobians (at the home posture; a joint of the
  // tree above the pelvis has none in any posture).
  upper_.setZero(n_);
  {
    model::update(model, *data_, model::Pose(), model.homePosture());
    model::frameJacobian(model, *data_, model.leftSoleFrame(), J_L_);
    model::frameJacobian(model, *data_, model.rightSoleFrame(), J_R_);
    for (int i = 0; i < n_; ++i)
      upper_[i] = J_L_.col(6 + i).isZero(0.0) && J_R_.col(6 + i).isZero(0.0) ? 1 : 0;
    J_L_.setZero();
    J_R_.setZero();
  }
  mass_ = model.totalMass();
  b_.setZero(15);
  in_.s.setZero(n_);
  in_.s_dot.setZero(n_);
  out_ = WholeBodyOut();
  out_.s_dot_cmd.setZero(n_);
  out_.s_des.setZero(n_);
  out_.nu.setZero(nv_);
  have_state_ = false;
  input_ok_ = false;
  int_L_.setZero();
  int_R_.setZero();
  int_C_.setZero();
}

void WholeBodyIk::reset() {
  have_state_ = false;
  have_prev_nu_ = false;
  box_.resetActiveSet();
  int_k_.setZero();
  k_hip_.setZero();
  lat_q_ = 0.0;
  lat_spent_ = false;
  lat_return_ = false;
  int_L_.setZero();
  int_R_.setZero();
  int_C_.setZero();
}

void WholeBodyIk::setInput(const WholeBodyIn& in) {
  DCMWALK_CHECK(model_, "WholeBodyIk::setInput before initialize");
  if (in.s.size() != n_) throw ConfigError(expectedGot("wholebody.input.s", std::to_string(n_) + " values", in.s.size()));
  if (in.s_dot.size() != n_)
    throw ConfigError(expectedGot("wholebody.input.s_dot", std::to_string(n_) + " values", in.s_dot.size()));
  in_.W_H_B = in.W_H_B;
  in_.W_v_B = in.W_v_B;
  in_.s = in.s;
  in_.s_dot = in.s_dot;
  in_.W_H_L_ref = in.W_H_L_ref;
  in_.W_H_R_ref = in.W_H_R_ref;
  in_.W_v_L_ref = in.W_v_L_ref;
  in_.W_v_R_ref = in.W_v_R_ref;
  in_.W_p_com_ref = in.W_p_com_ref;
  in_.W_v_com_ref = in.W_v_com_ref;
  in_.W_R_T_ref = in.W_R_T_ref;
  // A non-finite DCM error (a broken estimate) does not reach the hip strategy's integral.
  in_.W_xi_error = in.W_xi_error.allFinite() ? in.W_xi_error : Eigen::Vector2d::Zero();
  in_.heading = std::isfinite(in.heading) ? in.heading : 0.0;  // likewise the heading (a broken plan)
  in_.B_kinematics = in.B_kinematics;
  in_.predict = in.predict;
  input_ok_ = in.W_H_B.p.allFinite() && in.W_H_B.R.allFinite() && in.W_v_B.allFinite() && in.s.allFinite() &&
              in.s_dot.allFinite() && in.W_H_L_ref.p.allFinite() && in.W_H_L_ref.R.allFinite() &&
              in.W_H_R_ref.p.allFinite() && in.W_H_R_ref.R.allFinite() && in.W_v_L_ref.allFinite() &&
              in.W_v_R_ref.allFinite() && in.W_p_com_ref.allFinite() && in.W_v_com_ref.allFinite() &&
              in.W_R_T_ref.allFinite();
}

// The hip strategies (header): k_h from the DCM error in the heading frame R_h_ (set by prepare), into k* (k_ref_),
// the lateral burst's roll factor into `axes` and its torso roll row into the QP `p`.
void WholeBodyIk::hipStrategy(Eigen::Vector3d& axes, qp::QpProblem& p) {
  const double G = params_.angular_momentum_dcm_gain, G_lat = params_.angular_momentum_dcm_lateral_gain;
  const double ch = R_h_(0, 0), sh = R_h_(1, 0), wT = params_.torso_weight;
  const double d = params_.angular_momentum_dcm_deadband, kmax = params_.angular_momentum_dcm_max;
  auto excess = [d](double e) { return std::copysign(std::max(std::abs(e) - d, 0.0), e); };
  const Eigen::Vector2d e_h(ch * in_.W_xi_error.x() + sh * in_.W_xi_error.y(),
                            -sh * in_.W_xi_error.x() + ch * in_.W_xi_error.y());
  const double g_roll = G_lat > 0.0 ? G_lat : G;  // G alone: both axes, as before the lateral gain
  Eigen::Vector3d rate(-mass_ * 9.81 * g_roll * excess(e_h.y()), mass_ * 9.81 * G * excess(e_h.x()), 0.0);
  Eigen::Vector3d decay = k_hip_ / params_.angular_momentum_dcm_decay;
  const double B = params_.angular_momentum_dcm_lateral_budget;
  if (G_lat > 0.0 && B > 0.0) {  // the lateral burst's budget (header)
    if (k_hip_.x() != 0.0 && !lat_spent_) {
      lat_q_ += R_h_.col(0).dot(out_.W_k_com) * dt_;  // the previous solution's roll momentum
      if (lat_q_ * std::copysign(1.0, k_hip_.x()) >= B) lat_spent_ = true;
    }
    if (lat_spent_) rate.x() = 0.0, decay.x() = k_hip_.x() / kLateralStopTau;
  }
  k_hip_ += dt_ * (rate - decay);
  k_hip_ = k_hip_.cwiseMax(-kmax).cwiseMin(kmax);
  if (G_lat > 0.0 && std::abs(k_hip_.x()) < 1e-9) {  // decayed: the burst is over
    k_hip_.x() = 0.0;
    lat_q_ = 0.0;
    if (std::abs(e_h.y()) <= d) lat_spent_ = false;  // re-armed once the error is back
  }
  k_ref_.noalias() += R_h_ * k_hip_;
  if (G_lat > 0.0 && params_.angular_momentum_dcm_lateral_return_rate > 0.0 && k_hip_.x() != 0.0) lat_return_ = true;
  const double ramp = std::min(1.0, std::abs(k_hip_.x()) / (0.1 * kmax));
  if (G_lat > 0.0 && params_.angular_momentum_dcm_lateral_weight > 0.0 && k_hip_.x() != 0.0)
    axes.x() += params_.angular_momentum_dcm_lateral_weight * ramp;
  const double f_T = params_.angular_momentum_dcm_lateral_torso_factor;
  if (G_lat > 0.0 && f_T > 0.0 && k_hip_.x() != 0.0) {  // the torso frame's roll held level (header)
    const double c = wT * f_T * ramp;  // the roll row about the heading's x axis
    J_roll_.noalias() = ch * J_T_.row(3) + sh * J_T_.row(4);
    p.H.noalias() += c * J_roll_.transpose() * J_roll_;
    p.g.noalias() -= (c * (ch * v_T_.x() + sh * v_T_.y())) * J_roll_.transpose();
  }
}

void WholeBodyIk::prepare() {
  const model::RobotModel& m = *model_;
  model::RobotData& d = *data_;
  const double dt = dt_;
  if (velocity_mode_ || !have_state_) {
    W_H_B_eval_ = in_.W_H_B;
    s_eval_ = in_.s;
    have_state_ = true;
    const bool gate = !predict_gated_ || in_.predict;  // predict_phases (header)
    if (velocity_mode_ && params_.predict_ticks > 0 && have_prev_nu_ && gate)  // the delay predictor (header)
      model::integrate(W_H_B_eval_, s_eval_, prev_nu_, params_.predict_ticks * dt);
  }
  out_.kinematics_shared = velocity_mode_ && params_.share_kinematics && in_.B_kinematics &&
                           model::updateFromIdentityBase(m, d, *in_.B_kinematics, W_H_B_eval_, s_eval_);
  if (!out_.kinematics_shared) model::update(m, d, W_H_B_eval_, s_eval_);

  // Feet tasks (14).
  auto footTask = [&](int frame, const Pose& ref, const model::Vector6d& v_ref, Eigen::Vector3d& integral,
                      Eigen::MatrixXd& J, int row) {
    const Pose P = model::framePose(m, d, frame);
    const Eigen::Vector3d e_p = P.p - ref.p;
    if (params_.foot_ki > 0.0) integral += e_p * dt;
    model::frameJacobian(m, d, frame, J);
    A_.middleRows<6>(row) = J;
    b_.segment<3>(row) = v_ref.head<3>() - params_.foot_kp * e_p - params_.foot_ki * integral;
    b_.segment<3>(row + 3) = v_ref.tail<3>() - params_.foot_ko * skVee(P.R * ref.R.transpose());
  };
  footTask(m.leftSoleFrame(), in_.W_H_L_ref, in_.W_v_L_ref, int_L_, J_L_, 0);
  footTask(m.rightSoleFrame(), in_.W_H_R_ref, in_.W_v_R_ref, int_R_, J_R_, 6);
  // CoM task.
  const Eigen::Vector3d e_c = model::comPosition(m, d) - in_.W_p_com_ref;
  if (params_.com_ki > 0.0) int_C_ += e_c * dt;
  model::comJacobian(m, d, J_C_);
  A_.middleRows<3>(12) = J_C_;
  b_.segment<3>(12) = in_.W_v_com_ref - params_.com_kp * e_c - params_.com_ki * int_C_;

  // Soft tasks (12)-(13): H = J_T^T W_T J_T + S^T Lambda S + eps I_base, g = -J_T^T W_T v_T - S^T Lambda s_dot*.
  model::frameJacobian(m, d, torso_frame_, J_T_);
  const Pose T = model::framePose(m, d, torso_frame_);
  v_T_ = -params_.torso_ko * skVee(T.R * in_.W_R_T_ref.transpose());
  const double wT = params_.torso_weight;
  qp::QpProblem& p = qp_->problem();
  p.H.noalias() = wT * J_T_.bottomRows<3>().transpose() * J_T_.bottomRows<3>();
  p.g.noalias() = -wT * J_T_.bottomRows<3>().transpose() * v_T_;
  for (int i = 0; i < 6; ++i) p.H(i, i) += params_.base_regularization;
  const double r_ret = params_.angular_momentum_dcm_lateral_return_rate;
  bool clipped = false;
  for (int i = 0; i < n_; ++i) {
    double sdot_star = -params_.posture_gain * (s_eval_[i] - s_d_[i]);
    if (lat_return_ && upper_[i] && std::abs(sdot_star) > r_ret) {  // the slow return (header)
      sdot_star = std::copysign(r_ret, sdot_star);
      clipped = true;
    }
    p.H(6 + i, 6 + i) += lambda_[i];
    p.g[6 + i] -= lambda_[i] * sdot_star;
  }
  if (lat_return_ && !clipped && k_hip_.x() == 0.0) lat_return_ = false;
  // Centroidal angular momentum task: H += w_k A_k^T D_k A_k, g -= w_k A_k^T D_k k*.
  if (params_.angular_momentum_weight > 0.0) {
    model::centroidalMomentumMatrix(m, d, A_G_);
    const double wk = params_.angular_momentum_weight;
    k_ref_ = -params_.angular_momentum_gain * int_k_;
    // The axes of the task and of the hip strategy are the heading frame's (x forward, y left, z up; header):
    // R_h = rotZ(heading), D_k = R_h diag(axes) R_h^T, the DCM error's components e_h = R_h^T e and k_h in it.
    const double ch = std::cos(in_.heading), sh = std::sin(in_.heading);
    R_h_ << ch, -sh, 0.0, sh, ch, 0.0, 0.0, 0.0, 1.0;
    Eigen::Vector3d axes(params_.angular_momentum_axes[0], params_.angular_momentum_axes[1],
                         params_.angular_momentum_axes[2]);
    if (params_.angular_momentum_dcm_gain > 0.0 || params_.angular_momentum_dcm_lateral_gain > 0.0)
      hipStrategy(axes, p);  // header
    D_k_.noalias() = R_h_ * axes.asDiagonal() * R_h_.transpose();
    DA_k_.noalias() = D_k_ * A_G_.bottomRows<3>();
    out_.W_k_hip.noalias() = R_h_ * k_hip_;
    p.H.noalias() += wk * A_G_.bottomRows<3>().transpose() * DA_k_;
    p.g.noalias() -= wk * DA_k_.transpose() * k_ref_;
  }
  p.A = A_;
  p.b = b_;

  // Joint velocity and position limits (15).
  const Eigen::VectorXd& vmax = m.jointVelocityLimit();
  for (int i = 0; i < n_; ++i) {
    double lo = std::max(-vmax[i], (m.jointPositionMin()[i] - s_eval_[i]) / dt);
    double hi = std::min(vmax[i], (m.jointPositionMax()[i] - s_eval_[i]) / dt);
    lo = std::clamp(lo, -vmax[i], vmax[i]);
    hi = std::clamp(hi, -vmax[i], vmax[i]);
    if (lo > hi) lo = hi;
    lo_[i] = lo;
    hi_[i] = hi;
  }
  if (p.C.rows() == n_ && p.C(0, 6) != 1.0) {
    p.C.setZero();
    for (int i = 0; i < n_; ++i) p.C(i, 6 + i) = 1.0;
  }
  p.l = lo_;
  p.u = hi_;
}

namespace {
constexpr double kHeldDecay = 0.9;  // speed factor per held tick of the previous solution (position mode)
}  // namespace

void WholeBodyIk::solveAndPost() {
  out_.hard_relaxed = false;
  out_.held = false;
  bool have = false;
  const Eigen::VectorXd* sol = nullptr;
  const bool injected = inject_failures_ > 0;
  if (injected) --inject_failures_;
  if (input_ok_ && injected) {
    out_.qp_status = qp::QpStatus::failed;  // an injected failure of both solves
  } else if (input_ok_) {
    out_.qp_fallback = false;
    out_.active_bounds = -1;
    const qp::QpProblem& p = qp_->problem();
    if (ours_ && box_.solve(p.H, p.g, A_, b_, lo_, hi_)) {
      out_.qp_status = qp::QpStatus::solved;
      out_.qp_iterations = box_.iterations();
      out_.active_bounds = box_.activeBounds();
    } else {
      out_.qp_fallback = ours_;
      if (ours_) box_.resetActiveSet();
      out_.qp_status = qp_->solve();
      out_.qp_iterations = qp_->iterations();
    }
    if (ours_ && !out_.qp_fallback) {
      sol = &box_.x();
      have = true;
    } else if (out_.qp_status == qp::QpStatus::solved && qp_->solution().allFinite()) {
      sol = &qp_->solution();
      have = true;
    } else {
      // Relax the hard tasks into heavily weighted soft ones.
      qp::QpProblem& r = qp_relaxed_->problem();
      const double w = params_.relaxed_task_weight;
      r.H = p.H;
      r.H.noalias() += w * A_.transpose() * A_;
      r.g = p.g;
      r.g.noalias() -= w * A_.transpose() * b_;
      if (r.C.rows() == n_ && r.C(0, 6) != 1.0) {
        r.C.setZero();
        for (int i = 0; i < n_; ++i) r.C(i, 6 + i) = 1.0;
      }
      r.l = lo_;
      r.u = hi_;
      out_.qp_status = qp_relaxed_->solve();
      out_.qp_iterations = qp_relaxed_->iterations();
      if (out_.qp_status == qp::QpStatus::solved && qp_relaxed_->solution().allFinite()) {
        sol = &qp_relaxed_->solution();
        have = true;
        out_.hard_relaxed = true;
      }
    }
  }
  out_.least_squares = false;
  if (!have && input_ok_ && ls_on_ &&
      ls_.solve(qp_->problem().H, qp_->problem().g, A_, b_, lo_, hi_, params_.relaxed_task_weight)) {
    sol = &ls_.x();
    have = true;
    out_.least_squares = true;
  }
  if (have) {
    out_.nu = *sol;
    out_.s_dot_cmd = out_.nu.tail(n_);
  } else {
    out_.held = true;
    if (velocity_mode_) {
      out_.s_dot_cmd = prev_sdot_.cwiseMax(lo_).cwiseMin(hi_);
      out_.nu.head<6>().setZero();
      out_.nu.tail(n_) = out_.s_dot_cmd;
    } else {
      // Position mode: the previous solution (base and joints) continued at 0.9 of its speed per held tick, so
      // that a short solver outage neither freezes the legs mid-step (the plan moves on) nor drifts for long.
      // Measured (mpc+position, 2 m at 0.2 m/s, nominal, QP failing for 5 ticks from 4 s): holding s_des
      // (s_dot_cmd = 0) fell at 5.6 s; see the fault table in the README.
      out_.nu = kHeldDecay * prev_nu_;
      out_.nu.tail(n_) = out_.nu.tail(n_).cwiseMax(lo_).cwiseMin(hi_);
      out_.s_dot_cmd = out_.nu.tail(n_);
    }
  }
  if (!out_.s_dot_cmd.allFinite()) {  // belt and braces: never a NaN to the joints
    out_.s_dot_cmd.setZero();
    out_.nu.setZero();
    out_.held = true;
  }
  prev_sdot_ = out_.s_dot_cmd;
  prev_nu_ = out_.nu;
  have_prev_nu_ = true;
  if (params_.angular_momentum_weight > 0.0) {
    out_.W_k_com.noalias() = A_G_.bottomRows<3>() * out_.nu;
    int_k_ += out_.W_k_com * dt_;
  }
  // Integrate (position mode: the desired state; velocity mode: a one-tick prediction from the measured state).
  out_.W_H_B_des = W_H_B_eval_;
  out_.s_des = s_eval_;
  model::integrate(out_.W_H_B_des, out_.s_des, out_.nu, dt_);
  if (!velocity_mode_) {
    W_H_B_eval_ = out_.W_H_B_des;
    s_eval_ = out_.s_des;
  }
  out_.warning = out_.hard_relaxed || out_.held || out_.least_squares;
  out_.status = out_.held            ? IkStatus::held
                : out_.least_squares ? IkStatus::least_squares
                : out_.hard_relaxed  ? IkStatus::relaxed
                                     : IkStatus::ok;
}

IkStatus WholeBodyIk::advance() {
  DCMWALK_CHECK(model_, "WholeBodyIk::advance before initialize");
  if (!input_ok_ && !have_state_) {
    // NaN input before any valid state: hold zeros of velocity at the measured posture (if finite).
    out_.s_dot_cmd.setZero();
    out_.held = out_.warning = true;
    out_.status = IkStatus::held;
    return out_.status;
  }
  if (input_ok_) prepare();
  else {
    // Keep the bounds of the last tick; do not touch the model with NaNs.
  }
  solveAndPost();
  return out_.status;
}

}  // namespace dcmwalk::wholebody
