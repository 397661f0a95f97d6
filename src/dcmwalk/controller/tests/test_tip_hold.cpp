// The tip hold (controller/tip_hold.hpp): held when a foot is unloaded while standing, released only after both
// feet carry their share for the release time, never while walking; bad parameters refused naming the field.
#include <gtest/gtest.h>

#include <string>

#include "dcmwalk/common/error.hpp"
#include "dcmwalk/controller/tip_hold.hpp"

using dcmwalk::ConfigError;
using dcmwalk::controller::TipHold;
using dcmwalk::controller::TipHoldParams;

namespace {
TipHold made(const TipHoldParams& p = {}) {
  TipHold h;
  h.initialize(p);
  return h;
}
}  // namespace

TEST(TipHold, HoldsWhenOneFootIsUnloadedWhileStandingAndReleasesAfterBothCarryTheirShareForTheReleaseTime) {
  TipHoldParams p;  // trigger 0.05, release 0.25 for 0.5 s
  TipHold h = made(p);
  const double dt = 0.01;
  EXPECT_FALSE(h.update(true, 160.0, 160.0, 0.0, dt));  // both feet loaded
  EXPECT_FALSE(h.update(true, 300.0, 20.0, 0.0, dt));   // 6 %: not yet
  EXPECT_TRUE(h.update(true, 318.0, 2.0, 0.0, dt));     // 0.6 %: the robot rocks on the left foot
  EXPECT_EQ(h.count(), 1);
  // Landing back: both loaded, but a bounce below the release share restarts the count.
  int ticks = 0;
  for (; ticks < 30; ++ticks) EXPECT_TRUE(h.update(true, 160.0, 160.0, 0.0, dt));
  EXPECT_TRUE(h.update(true, 280.0, 40.0, 0.0, dt));  // 12.5 % < 25 %
  ticks = 0;
  while (h.update(true, 170.0, 150.0, 0.0, dt)) ++ticks;
  EXPECT_EQ(ticks + 1, 50);  // released on the tick the calm time reaches 0.5 s
  EXPECT_EQ(h.count(), 1);
  EXPECT_TRUE(h.update(true, 0.0, 320.0, 0.0, dt));  // a second tip counts again
  EXPECT_EQ(h.count(), 2);
}

TEST(TipHold, NeverHoldsWhileWalkingUnlessTheWalkingTiltIsSetOrWhenDisabledOrWithoutContact) {
  TipHold h = made();
  EXPECT_FALSE(h.update(false, 320.0, 0.0, 0.3, 0.01));  // single support while walking is no tip, default
  EXPECT_FALSE(h.update(true, 0.0, 0.0, 0.0, 0.01));     // in the air: nothing measured to judge by
  EXPECT_TRUE(h.update(true, 320.0, 0.0, 0.0, 0.01));
  EXPECT_FALSE(h.update(false, 320.0, 0.0, 0.0, 0.01));  // a walk command ends a hold at once
  TipHoldParams off;
  off.enabled = false;
  TipHold h_off = made(off);
  EXPECT_FALSE(h_off.update(true, 320.0, 0.0, 0.0, 0.01));
  EXPECT_EQ(h_off.count(), 0);
}

TEST(TipHold, RefusesATriggerShareNotBelowTheReleaseShareNamingTheField) {
  TipHoldParams p;
  p.trigger_share = 0.3;
  try {
    made(p);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("tip_hold.trigger_share"), std::string::npos) << e.what();
  }
  p = TipHoldParams();
  p.release_time = -1.0;
  EXPECT_THROW(made(p), ConfigError);
}

TEST(TipHold, WalkingHoldsWhileTheBaseTiltsBeyondTheThresholdAndReleasesBelowHalfOfItAfterTheReleaseTime) {
  TipHoldParams p;
  p.walking_tilt_deg = 2.0;
  p.walking_release_time = 0.1;
  TipHold h = made(p);
  const double deg = 3.14159265358979323846 / 180.0, dt = 0.01;
  EXPECT_FALSE(h.update(false, 320.0, 0.0, 1.9 * deg, dt));  // single support, a normal sway
  EXPECT_TRUE(h.update(false, 320.0, 0.0, 2.1 * deg, dt));
  EXPECT_TRUE(h.update(false, 320.0, 0.0, 1.5 * deg, dt));  // below the threshold, above half of it: held
  int ticks = 1;
  while (h.update(false, 320.0, 0.0, 0.5 * deg, dt)) ++ticks;
  EXPECT_EQ(ticks, 10);  // released on the tick the calm time reaches 0.1 s
  EXPECT_EQ(h.count(), 1);
  EXPECT_TRUE(h.update(false, 320.0, 0.0, 3.0 * deg, dt));
  EXPECT_FALSE(h.update(true, 160.0, 160.0, 3.0 * deg, dt));  // standing: only the load shares count
  EXPECT_EQ(h.count(), 2);
}
