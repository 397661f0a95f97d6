#include <gtest/gtest.h>

#include "dcmwalk/common/params.hpp"

using namespace dcmwalk;

namespace {
struct Inner {
  double gain = 2.0;
  template <class V>
  void visit(V& v) {
    v.num("gain", gain, "1/s", gt(0.0), "A gain");
  }
};
struct Outer {
  double length = 0.2;
  int count = 3;
  std::string mode = "a";
  Inner inner;
  template <class V>
  void visit(V& v) {
    v.num("length", length, "m", gt(0.0), "A length");
    v.num("count", count, "", ge(1), "A count");
    v.choice("mode", mode, {"a", "b"}, "A mode");
    v.section("inner", inner);
  }
};

std::string errorOf(const std::string& yaml) {
  Outer o;
  try {
    readParams(o, ConfigTree::fromString(yaml), "sec");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, ReadsValuesAndKeepsDefaults) {
  Outer o;
  readParams(o, ConfigTree::fromString("length: 0.3\ninner: {gain: 5}"), "sec");
  EXPECT_DOUBLE_EQ(o.length, 0.3);
  EXPECT_DOUBLE_EQ(o.inner.gain, 5.0);
  EXPECT_EQ(o.count, 3);
}

TEST(Params, OutOfRangeErrorNamesFieldRangeUnitAndValue) {
  EXPECT_EQ(errorOf("length: -0.1"), "sec.length: expected > 0 m, got -0.1");
  EXPECT_EQ(errorOf("inner: {gain: 0}"), "sec.inner.gain: expected > 0 1/s, got 0");
}

TEST(Params, NanUnknownFieldWrongTypeAndBadChoiceAreRejected) {
  EXPECT_NE(errorOf("length: .nan").find("sec.length: expected > 0 m, got nan"), std::string::npos);
  EXPECT_NE(errorOf("lenght: 1").find("sec.lenght: unknown field"), std::string::npos);
  EXPECT_NE(errorOf("length: abc").find("sec.length: expected a number"), std::string::npos);
  EXPECT_NE(errorOf("mode: c").find("sec.mode: expected one of a | b, got 'c'"), std::string::npos);
  EXPECT_NE(errorOf("count: 1.5").find("sec.count: expected an integer"), std::string::npos);
}

TEST(Params, OverrideCreatesNestedValue) {
  ConfigTree t;
  t.applyOverride("inner.gain=7");
  Outer o;
  readParams(o, t, "");
  EXPECT_DOUBLE_EQ(o.inner.gain, 7.0);
}

TEST(Params, DumpThenReadRoundTripsDefaults) {
  Outer o;
  o.length = 0.45;
  const std::string text = dumpParams(o);
  EXPECT_NE(text.find("length: 0.45  # A length [m] (> 0)"), std::string::npos);
  Outer back;
  readParams(back, ConfigTree::fromString(text), "");
  EXPECT_DOUBLE_EQ(back.length, 0.45);
}

namespace {
struct Deep {
  Outer outer;
  Inner other;
  double top = 1.0;
  template <class V>
  void visit(V& v) {
    v.num("top", top, "", anyValue(), "A top-level number");
    v.section("outer", outer);
    v.section("other", other);
  }
};
}  // namespace

TEST(Params, ThreeLevelOverridesMergeIntoAFileTreeWithoutTouchingSiblings) {
  ConfigTree base = ConfigTree::fromString("top: 2\nouter: {length: 0.4, inner: {gain: 3}}\nother: {gain: 4}");
  ConfigTree user;
  user.applyOverride("outer.inner.gain=9");
  user.applyOverride("outer.count=5");
  user.applyOverride("other.gain=6");
  Deep probe;  // reading a tree must leave it unchanged (yaml-cpp's non-const operator[] inserts keys)
  readParams(probe, user, "");
  base.merge(user);
  Deep d;
  readParams(d, base, "");
  EXPECT_DOUBLE_EQ(d.top, 2.0);
  EXPECT_DOUBLE_EQ(d.outer.length, 0.4);
  EXPECT_DOUBLE_EQ(d.outer.inner.gain, 9.0);
  EXPECT_EQ(d.outer.count, 5);
  EXPECT_DOUBLE_EQ(d.other.gain, 6.0);
}
