// SensorMonitor (sensor_monitor.hpp) on hand-made readings: a noisy loaded sensor that sticks is caught after
// frozen_ticks, the same repeats of a noise-free robot that stands still or of an unloaded foot are not, the
// contact tests catch a loaded foot in the air and an unloaded only stance foot, and a sensor is trusted again
// after recover_ticks good readings.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/estimation/sensor_monitor.hpp"

using namespace dcmwalk;
using namespace dcmwalk::estimation;

namespace {

struct Bench {
  SensorMonitor mon;
  SensorMonitorParams p;
  std::mt19937 rng{1};
  std::normal_distribution<double> noise{0.0, 0.5};
  Eigen::VectorXd s = Eigen::VectorXd::Zero(4);
  ContactExpectation c;  // double support, both soles on the ground
  model::Vector6d L = model::Vector6d::Zero(), R = model::Vector6d::Zero();
  Bench() { mon.initialize(p, 5.0, 320.0, 4); }
  /// One tick; `noisy` adds sensor and encoder noise (the nominal profile), else the readings are exact.
  void tick(double fz_L, double fz_R, bool noisy = true) {
    make(fz_L, fz_R, noisy);
    mon.advance(L, R, s, c);
  }
  void make(double fz_L, double fz_R, bool noisy) {
    L.setZero();
    R.setZero();
    L[2] = fz_L;
    R[2] = fz_R;
    if (noisy) {
      for (int k = 0; k < 6; ++k) L[k] += noise(rng), R[k] += noise(rng);
      s[0] += 1e-4 * noise(rng);
    }
  }
};

}  // namespace

TEST(SensorMonitor, ANoisyLoadedSensorThatSticksIsFrozenAfterFrozenTicksAndTrustedAgainWhenItMovesAgain) {
  Bench b;
  for (int k = 0; k < 50; ++k) b.tick(160.0, 160.0);
  EXPECT_FALSE(b.mon.faulty(0) || b.mon.faulty(1));
  const model::Vector6d stuck = b.R;
  for (int k = 0; k < b.p.frozen_ticks; ++k) {
    EXPECT_FALSE(b.mon.faulty(1)) << "tick " << k;
    b.make(160.0, 160.0, true);
    b.R = stuck;  // the right sensor keeps its last reading
    b.mon.advance(b.L, b.R, b.s, b.c);
  }
  EXPECT_EQ(b.mon.fault(1), FtFault::frozen);
  EXPECT_FALSE(b.mon.faulty(0));
  for (int k = 0; k < b.p.recover_ticks - 1; ++k) b.tick(160.0, 160.0);
  EXPECT_TRUE(b.mon.faulty(1));
  b.tick(160.0, 160.0);
  EXPECT_FALSE(b.mon.faulty(1));
}

TEST(SensorMonitor, ExactRepeatsOfAStillRobotOrOfAnUnloadedFootAreNotAFault) {
  Bench b;
  // The ideal profile: no noise. Standing perfectly still (the encoders repeat too): not frozen.
  for (int k = 0; k < 200; ++k) b.tick(160.0, 160.0, false);
  EXPECT_FALSE(b.mon.faulty(0) || b.mon.faulty(1));
  // Walking (the encoders change), the right foot in the air reading an exact zero, the left one loaded.
  b.c.planned_swing[1] = true;
  b.c.sole_height[1] = 0.05;
  for (int k = 0; k < 200; ++k) {
    b.s[0] += 1e-3;
    b.tick(320.0 + 0.01 * k, 0.0, false);
  }
  EXPECT_FALSE(b.mon.faulty(0) || b.mon.faulty(1));
}

TEST(SensorMonitor, ALoadedFootInTheAirAndAnUnloadedOnlyStanceFootAreInconsistentWithThePlan) {
  Bench b;
  b.c.planned_swing[0] = true;  // left swing, right the only stance foot
  b.c.sole_height[0] = 0.01;    // not yet above swing_height: a load is still possible (lift-off)
  b.tick(200.0, 120.0);
  EXPECT_FALSE(b.mon.faulty(0));
  b.c.sole_height[0] = 0.03;
  b.tick(200.0, 120.0);
  EXPECT_EQ(b.mon.fault(0), FtFault::loaded_in_swing);

  Bench d;
  d.c.planned_swing[0] = true;
  d.c.sole_height[0] = 0.03;
  for (int k = 0; k < d.p.unloaded_ticks - 1; ++k) d.tick(0.0, 0.0);
  EXPECT_FALSE(d.mon.faulty(1));
  d.tick(0.0, 0.0);
  EXPECT_EQ(d.mon.fault(1), FtFault::unloaded_in_stance);
  // In double support an unloaded foot is possible (the weight on the other one): not a fault; a loaded foot
  // that drops out (both read less than weight_share of the weight) is.
  Bench e;
  for (int k = 0; k < 20; ++k) e.tick(320.0, 0.0);
  EXPECT_FALSE(e.mon.faulty(1));
  for (int k = 0; k < 20; ++k) e.tick(160.0, 160.0);
  for (int k = 0; k < e.p.unloaded_ticks; ++k) e.tick(0.0, 160.0);
  EXPECT_EQ(e.mon.fault(0), FtFault::unloaded_in_stance);
  EXPECT_FALSE(e.mon.faulty(1));
  e.tick(150.0, 160.0);  // a dropout ends with the first loaded reading
  EXPECT_FALSE(e.mon.faulty(0));
}

TEST(SensorMonitor, AnUnloadedStanceFootIsADropoutWhenTheAccelerometerSaysTheRobotIsSupportedNotWhenItHops) {
  // The same readings (right foot the only stance foot, both soles reading zero) three ways: the accelerometer at
  // +g (supported: the weight has to be on the right sole, whose sensor reads zero), near free fall (a hop: the
  // soles are truly unloaded) and not measured (NaN: the weight m g, the test as without an accelerometer).
  const auto run = [](double acc_z) {
    Bench b;
    b.c.planned_swing[0] = true;
    b.c.sole_height[0] = 0.03;
    for (int k = 0; k < 2 * b.p.unloaded_ticks; ++k) {
      b.make(0.0, 0.0, true);
      b.mon.advance(b.L, b.R, b.s, b.c, acc_z);
    }
    return b.mon.fault(1);
  };
  EXPECT_EQ(run(9.81), FtFault::unloaded_in_stance);
  EXPECT_EQ(run(std::numeric_limits<double>::quiet_NaN()), FtFault::unloaded_in_stance);
  EXPECT_EQ(run(0.0), FtFault::none);  // free fall: no support force to be read
  EXPECT_EQ(run(-2.0), FtFault::none);  // below free fall (a measurement): the soles carry nothing either
  // The threshold is weight_share of m a_z. Double support, the left sole reading zero, the right one X, the
  // accelerometer at 0.5 g (a support force of 160 N for 320 N of weight): X = 0.4 W = 128 N is consistent (the
  // left foot unloaded, 128 > 0.7 * 160 = 112 N), X = 0.3 W = 96 N is not (a left dropout); with the weight instead
  // both are dropouts (below 0.7 * 320 = 224 N).
  const auto left_dropout = [](double fz_R, double acc_z) {
    Bench b;
    for (int k = 0; k < 2 * b.p.unloaded_ticks; ++k) {
      b.make(0.0, fz_R, true);
      b.mon.advance(b.L, b.R, b.s, b.c, acc_z);
    }
    return b.mon.fault(0) == FtFault::unloaded_in_stance;
  };
  EXPECT_FALSE(left_dropout(128.0, 0.5 * 9.81));
  EXPECT_TRUE(left_dropout(96.0, 0.5 * 9.81));
  EXPECT_TRUE(left_dropout(128.0, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(left_dropout(96.0, std::numeric_limits<double>::quiet_NaN()));
}

TEST(SensorMonitor, DisabledOrWithTheTestsOffNothingIsEverFaulty) {
  for (int variant = 0; variant < 2; ++variant) {
    SensorMonitor mon;
    SensorMonitorParams p;
    if (variant == 0) p.enabled = false;
    else p.frozen_ticks = 0, p.swing_height = 0.0;
    mon.initialize(p, 5.0, 320.0, 2);
    model::Vector6d w = model::Vector6d::Zero();
    w[2] = 300.0;
    Eigen::VectorXd s = Eigen::VectorXd::Zero(2);
    ContactExpectation c;
    c.planned_swing[0] = true;
    c.sole_height[0] = 0.1;
    for (int k = 0; k < 100; ++k) {
      s[1] += 1e-3;
      mon.advance(w, model::Vector6d::Zero(), s, c);
    }
    EXPECT_FALSE(mon.faulty(0) || mon.faulty(1)) << variant;
  }
}

TEST(SensorMonitorParams, ANegativeSwingHeightIsRejectedNamingTheField) {
  SensorMonitor mon;
  SensorMonitorParams p;
  p.swing_height = -0.01;
  try {
    mon.initialize(p, 5.0, 320.0, 2);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("estimation.sensor_monitor.swing_height"), std::string::npos) << e.what();
  }
}

// reaction = estimate: a dropped-out foot in contact carries what the other foot's reading leaves of the weight,
// at the centre of pressure of its last good reading; the two then add up to the weight (checked against the
// sum), and the CoP (-tau_y / f_z, tau_x / f_z) is that of the last good reading (checked from its components).
TEST(SensorMonitor, TheEstimateOfAFaultyFootCarriesTheWeightTheOtherLeavesAtItsLastGoodCentreOfPressure) {
  Bench b;
  b.p.reaction = "estimate";
  b.mon.initialize(b.p, 5.0, 320.0, 4);
  for (int k = 0; k < 20; ++k) b.tick(160.0, 160.0);
  const model::Vector6d good = b.L;  // the last loaded reading that changed
  for (int k = 0; k < b.p.unloaded_ticks; ++k) b.tick(0.0, 150.0);
  ASSERT_EQ(b.mon.fault(0), FtFault::unloaded_in_stance);
  model::Vector6d other = model::Vector6d::Zero();
  for (double fz_other : {0.0, 100.0, 250.0, 400.0}) {
    other[2] = fz_other;
    const model::Vector6d e = b.mon.estimate(0, other);
    EXPECT_NEAR(e[2], std::max(0.0, 320.0 - fz_other), 1e-9) << fz_other;
    if (e[2] > 0.0) {
      EXPECT_NEAR(-e[4] / e[2], -good[4] / good[2], 1e-12);
      EXPECT_NEAR(e[3] / e[2], good[3] / good[2], 1e-12);
    }
  }
  // hold: the last good reading as it was.
  Bench h;
  h.p.reaction = "hold";
  h.mon.initialize(h.p, 5.0, 320.0, 4);
  for (int k = 0; k < 20; ++k) h.tick(160.0, 160.0);
  const model::Vector6d held = h.L;
  for (int k = 0; k < h.p.unloaded_ticks; ++k) h.tick(0.0, 150.0);
  EXPECT_TRUE(h.mon.estimate(0, other).isApprox(held));
}

// reaction = estimate: while one foot's sensor is faulty the weight's total is unknown, so the other foot reading
// no load in contact (landing late) is not a second fault; with hold it is (the total of the raw readings).
TEST(SensorMonitor, WithTheEstimateAnUnloadedFootNextToAFaultyOneIsNotASecondFault) {
  for (const char* reaction : {"estimate", "hold"}) {
    Bench b;
    b.p.reaction = reaction;
    b.mon.initialize(b.p, 5.0, 320.0, 4);
    for (int k = 0; k < 20; ++k) b.tick(160.0, 160.0);
    for (int k = 0; k < b.p.unloaded_ticks; ++k) b.tick(0.0, 160.0);
    ASSERT_EQ(b.mon.fault(0), FtFault::unloaded_in_stance);
    for (int k = 0; k < 10; ++k) b.tick(0.0, 0.0);  // the right foot reads nothing too
    EXPECT_EQ(b.mon.faulty(1), std::string(reaction) == "hold") << reaction;
  }
}
