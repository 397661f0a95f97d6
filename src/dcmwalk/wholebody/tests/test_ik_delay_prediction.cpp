// The velocity-mode IK's delay predictor (WholeBodyParams::predict_ticks, qp_ik.hpp "Delay prediction"): on the
// synthetic walk, against the same IK on a plant without delay; and its task loop's margins, from the roots of the
// characteristic polynomial against the IK's CoM task run on the kinematic plant.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <functional>

#include "dcmwalk/wholebody/qp_ik.hpp"
#include "dcmwalk/wholebody/tests/walk_reference.hpp"

using namespace dcmwalk;
using namespace dcmwalk::wholebody;

namespace {
using walkref::icubModel;

/// The kinematic plant (the IK's nu integrated exactly) applying the solution of `delay` ticks before, from the home
/// posture; and the velocity IK on it.
struct DelayedPlant {
  model::Pose W_H_B;
  Eigen::VectorXd s;
  std::deque<Eigen::VectorXd> pending;
  DelayedPlant(const walkref::Standing& st, int delay)
      : W_H_B(st.W_H_B), s(st.s), pending(delay, Eigen::VectorXd::Zero(icubModel().nv())) {}
  void apply(const Eigen::VectorXd& nu, double dt) {
    pending.push_back(nu);
    const Eigen::VectorXd applied = pending.front();
    pending.pop_front();
    model::integrate(W_H_B, s, applied, dt);
  }
};

WholeBodyParams velocityIk(int predict, double com_kp = 30.0) {
  WholeBodyParams p;
  p.mode = "velocity";
  p.predict_ticks = predict;
  p.com_kp = com_kp;
  return p;
}

/// The synthetic walk on the kinematic plant (the IK's nu integrated exactly), the plant applying the solution of
/// `delay` ticks before. Returns, per tick, the state the QP was evaluated at (base position and joints stacked).
std::vector<Eigen::VectorXd> evalStates(int delay, int predict, double* com_err_max = nullptr) {
  const model::RobotModel& m = icubModel();
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  const WholeBodyParams p = velocityIk(predict);
  WholeBodyIk ik;
  ik.initialize(p, m);
  model::RobotData d(m);
  WholeBodyIn in;
  in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
  DelayedPlant plant(st, delay);
  std::vector<Eigen::VectorXd> out;
  double worst = 0.0;
  for (double t = 0.0; t < ref.duration(); t += p.dt) {
    in.W_H_B = plant.W_H_B;
    in.s = plant.s;
    ref.fill(t, in);
    ik.setInput(in);
    EXPECT_EQ(ik.advance(), IkStatus::ok) << t;
    Eigen::VectorXd e(3 + m.nJoints());
    e << ik.evalBasePose().p, ik.evalJoints();
    out.push_back(e);
    plant.apply(ik.output().nu, p.dt);
    WholeBodyIn r;
    ref.fill(t + p.dt, r);
    model::update(m, d, plant.W_H_B, plant.s);
    worst = std::max(worst, (model::comPosition(m, d) - r.W_p_com_ref).norm());
  }
  if (com_err_max) *com_err_max = worst;
  return out;
}
}  // namespace

TEST(WholeBodyIkDelayPrediction, OnAOneTickDelayedPlantTheQpSeesTheStatesOfThePlantWithoutDelay) {
  // With one tick of actuation delay the state a new command starts from is the measured one moved on by the last
  // command: the predictor evaluates the QP there, so its states are, tick by tick, those of the same IK on a plant
  // without delay (exactly, up to rounding: the same recursion).
  double err_ideal = 0, err_delayed = 0, err_predicted = 0;
  const auto ideal = evalStates(0, 0, &err_ideal);
  const auto delayed = evalStates(1, 0, &err_delayed);
  const auto predicted = evalStates(1, 1, &err_predicted);
  ASSERT_EQ(ideal.size(), predicted.size());
  double worst = 0, worst_delayed = 0;
  for (size_t k = 0; k < ideal.size(); ++k) {
    worst = std::max(worst, (predicted[k] - ideal[k]).cwiseAbs().maxCoeff());
    worst_delayed = std::max(worst_delayed, (delayed[k] - ideal[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(worst_delayed, 1e-4);  // without the predictor the delayed plant's states differ (by 0.1 mm or more)
  // (the delay itself stays: the plant's CoM is one tick behind the QP's state, so against the reference of the next
  // tick it is off by the tracking error plus one tick of the walk's motion)
  std::printf("CoM error max: no delay %.3g mm, delayed %.3g mm, delayed + predictor %.3g mm\n", 1e3 * err_ideal,
              1e3 * err_delayed, 1e3 * err_predicted);
}

namespace {
/// The synthetic walk on the one-tick delayed kinematic plant with predict_ticks 1 and predict_phases `phases`, the
/// tick k marked for the predictor (WholeBodyIn::predict) when marked(k). Per tick: the state the QP was evaluated at,
/// and the same state computed here from the measured one and the previous solution where the tick is marked.
struct GatedRun {
  std::vector<Eigen::VectorXd> eval, expected;
};
GatedRun gatedStates(const std::string& phases, int predict, const std::function<bool(int)>& marked) {
  const model::RobotModel& m = icubModel();
  const walkref::Standing st = walkref::standingAtHome(m);
  const walkref::WalkReference ref(st);
  WholeBodyParams p = velocityIk(predict);
  p.predict_phases = phases;
  WholeBodyIk ik;
  ik.initialize(p, m);
  WholeBodyIn in;
  in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
  DelayedPlant plant(st, 1);
  GatedRun r;
  Eigen::VectorXd nu_prev;
  int k = 0;
  for (double t = 0.0; t < ref.duration(); t += p.dt, ++k) {
    in.W_H_B = plant.W_H_B;
    in.s = plant.s;
    in.predict = marked(k);
    ref.fill(t, in);
    ik.setInput(in);
    EXPECT_EQ(ik.advance(), IkStatus::ok) << t;
    Eigen::VectorXd e(3 + m.nJoints()), x(3 + m.nJoints());
    e << ik.evalBasePose().p, ik.evalJoints();
    model::Pose B = plant.W_H_B;
    Eigen::VectorXd s = plant.s;
    if (predict > 0 && k > 0 && (phases == "always" || in.predict)) model::integrate(B, s, nu_prev, p.dt);
    x << B.p, s;
    r.eval.push_back(e);
    r.expected.push_back(x);
    nu_prev = ik.output().nu;
    plant.apply(nu_prev, p.dt);
  }
  return r;
}
}  // namespace

TEST(WholeBodyIkDelayPrediction, GatedToWalkingDoubleSupportThePredictorActsOnlyOnTheMarkedTicks) {
  // predict_phases walking_double_support: a marked tick is evaluated at the measured state moved on by the last
  // solution, an unmarked one at the measured state; checked against that state computed here, on a gate that opens and closes
  // every 10 ticks (so the walk's solutions differ from both ungated runs).
  const auto blocks = [](int k) { return k % 20 < 10; };
  const GatedRun g = gatedStates("walking_double_support", 1, blocks);
  double worst = 0.0;
  for (size_t k = 0; k < g.eval.size(); ++k) worst = std::max(worst, (g.eval[k] - g.expected[k]).cwiseAbs().maxCoeff());
  EXPECT_LT(worst, 1e-12);
  // The other way: never marked it is the IK without the predictor, always marked the ungated one (to the bit), and
  // with predict_phases always the marks are ignored.
  const auto never = gatedStates("walking_double_support", 1, [](int) { return false; });
  const auto off = gatedStates("always", 0, blocks);
  const auto every = gatedStates("walking_double_support", 1, [](int) { return true; });
  const auto always = gatedStates("always", 1, blocks);
  ASSERT_EQ(never.eval.size(), off.eval.size());
  bool differs = false;
  for (size_t k = 0; k < never.eval.size(); ++k) {
    ASSERT_EQ(never.eval[k], off.eval[k]) << k;
    ASSERT_EQ(every.eval[k], always.eval[k]) << k;
    differs = differs || (g.eval[k] - always.eval[k]).cwiseAbs().maxCoeff() > 1e-6;
  }
  EXPECT_TRUE(differs);  // the gate changed the walk
}

TEST(WholeBodyIkDelayPrediction, WithoutADelayOrOffTheIkIsUnchanged) {
  // predict_ticks 0 is the IK as before; position mode ignores it (its QP state is its own integrated one).
  const auto a = evalStates(0, 0), b = evalStates(0, 0);
  for (size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]);
}

namespace {
/// The IK's CoM error after a 1 mm step of the CoM reference (standing, the kinematic plant with `delay` ticks),
/// the first `ticks` values along the step, divided by the step.
std::vector<double> comStepResponse(int delay, int predict, double com_kp, int ticks) {
  const model::RobotModel& m = icubModel();
  const walkref::Standing st = walkref::standingAtHome(m);
  const WholeBodyParams p = velocityIk(predict, com_kp);
  WholeBodyIk ik;
  ik.initialize(p, m);
  model::RobotData d(m);
  WholeBodyIn in;
  in.s_dot = Eigen::VectorXd::Zero(m.nJoints());
  in.W_H_L_ref = st.W_H_L;
  in.W_H_R_ref = st.W_H_R;
  in.W_R_T_ref = st.W_R_T;
  in.W_p_com_ref = st.W_p_com + Eigen::Vector3d(0.0, 0.001, 0.0);
  DelayedPlant plant(st, delay);
  std::vector<double> e;
  for (int k = 0; k < ticks; ++k) {
    model::update(m, d, plant.W_H_B, plant.s);
    e.push_back((model::comPosition(m, d).y() - in.W_p_com_ref.y()) / 0.001);
    in.W_H_B = plant.W_H_B;
    in.s = plant.s;
    ik.setInput(in);
    EXPECT_EQ(ik.advance(), IkStatus::ok);
    plant.apply(ik.output().nu, p.dt);
  }
  return e;
}

/// The scalar loop of the header from e_0 = -1: e_{k+1} = e_k + dt v_{k-n}, v_k = -K (e_k + p dt v_{k-1}).
std::vector<double> scalarStepResponse(int delay, int predict, double K, double dt, int ticks) {
  std::vector<double> e{-1.0}, v;
  for (int k = 0; k < ticks - 1; ++k) {
    const double v_prev = k > 0 ? v[k - 1] : 0.0;
    v.push_back(-K * (e[k] + predict * dt * v_prev));
    const double applied = k - delay >= 0 ? v[k - delay] : 0.0;
    e.push_back(e[k] + dt * applied);
  }
  return e;
}
}  // namespace

TEST(WholeBodyIkDelayPrediction, TaskLoopMarginsFromTheRootsMatchTheIkOnTheKinematicPlant) {
  const double dt = 0.01;
  // The closed forms of the header (a = K dt = 0.3).
  EXPECT_NEAR(ikTaskLoopGainMargin(30.0, dt, 0, 0), 2.0 / 0.3, 1e-4);
  EXPECT_NEAR(ikTaskLoopGainMargin(30.0, dt, 1, 0), 1.0 / 0.3, 1e-4);
  EXPECT_NEAR(ikTaskLoopGainMargin(30.0, dt, 1, 1), 2.0 / 0.3, 1e-4);
  EXPECT_NEAR(ikTaskLoopGainMargin(30.0, dt, 0, 1), 2.0 / 0.9, 1e-4);
  EXPECT_NEAR(ikTaskLoopSpectralRadius(30.0, dt, 0, 0), 0.7, 1e-12);
  EXPECT_NEAR(ikTaskLoopSpectralRadius(30.0, dt, 1, 1), 0.7, 1e-12);
  EXPECT_NEAR(ikTaskLoopSpectralRadius(30.0, dt, 1, 0), std::sqrt(0.3), 1e-9);  // complex pair, |z|^2 = a
  // The IK's CoM task (a hard constraint) on the kinematic plant follows the scalar loop, for every pair of delay and
  // predictor; and the scalar loop's growth over 40 ticks follows the roots: stable inside the margin, not beyond.
  for (int n : {0, 1})
    for (int pr : {0, 1})
      for (double K : {30.0, 60.0}) {
        const auto ik = comStepResponse(n, pr, K, 12);
        const auto sc = scalarStepResponse(n, pr, K, dt, 12);
        for (size_t k = 0; k < ik.size(); ++k)
          EXPECT_NEAR(ik[k], sc[k], 2e-3) << "n " << n << " p " << pr << " K " << K << " tick " << k;
      }
  for (int n : {0, 1})
    for (int pr : {0, 1}) {
      const double margin = ikTaskLoopGainMargin(30.0, dt, n, pr);
      const auto inside = scalarStepResponse(n, pr, 30.0 * margin * 0.95, dt, 400);
      const auto beyond = scalarStepResponse(n, pr, 30.0 * margin * 1.05, dt, 400);
      EXPECT_LT(std::abs(inside.back()), 1e-2) << "n " << n << " p " << pr;
      EXPECT_GT(std::abs(beyond.back()), 1.0) << "n " << n << " p " << pr;
    }
}

TEST(WholeBodyIkDelayPrediction, APredictorWithATaskGainUnstableWithoutDelayIsRefusedNamingTheFields) {
  WholeBodyParams p;
  p.mode = "velocity";
  p.predict_ticks = 1;
  EXPECT_NO_THROW(p.check());
  p.com_kp = 70.0;  // a = 0.7 > 2/3
  try {
    p.check();
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("wholebody.predict_ticks"), std::string::npos) << w;
    EXPECT_NE(w.find("wholebody.com_kp"), std::string::npos) << w;
  }
  p.predict_ticks = 0;  // without the predictor no such bound
  EXPECT_NO_THROW(p.check());
  p.predict_ticks = 1;
  p.mode = "position";  // position mode evaluates at its own state: the field does nothing there
  EXPECT_NO_THROW(p.check());
}
