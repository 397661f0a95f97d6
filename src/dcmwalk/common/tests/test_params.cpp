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

TEST(Params, UnknownFieldOfAFileNamesFileLineAndTheNearestField) {
  const ConfigTree t = ConfigTree::fromString("outer:\n  length: 0.3\n  lenght: 0.4\n", "my.yaml");
  const std::vector<std::string> known = {"top", "outer.length", "outer.count", "outer.mode", "outer.inner.gain",
                                          "other.gain"};
  std::string err;
  try {
    t.checkKnownFields(known, "my.yaml");
  } catch (const ConfigError& e) {
    err = e.what();
  }
  EXPECT_EQ(err, "my.yaml:3: outer.lenght: unknown field; did you mean outer.length?");
  // A section misspelt, and a field put in the wrong section (same name elsewhere).
  try {
    ConfigTree::fromString("top: 1\nouter:\n  inner:\n    gain: 2\nothr:\n  gain: 3\n").checkKnownFields(known, "a");
  } catch (const ConfigError& e) {
    err = e.what();
  }
  EXPECT_EQ(err, "a:5: othr: unknown field; did you mean other?");
  try {
    ConfigTree::fromString("outer:\n  gain: 2\n").checkKnownFields(known, "b");
  } catch (const ConfigError& e) {
    err = e.what();
  }
  EXPECT_EQ(err, "b:2: outer.gain: unknown field; did you mean outer.inner.gain?");
  // Known fields, a list value and an empty section pass.
  EXPECT_NO_THROW(ConfigTree::fromString("top: [1, 2]\nouter:\n  inner:\n").checkKnownFields(known, "c"));
}

TEST(Params, UnknownFieldOfAnOverrideSuggestsTheNearestField) {
  EXPECT_NE(errorOf("lenght: 1").find("sec.lenght: unknown field; did you mean sec.length?"), std::string::npos);
}

TEST(Params, FieldListerListsEveryFieldWithTheDumpsValue) {
  Outer o;
  const auto fields = listFields(o);
  ASSERT_EQ(fields.size(), 4u);
  EXPECT_EQ(fields[0].key, "length");
  EXPECT_EQ(fields[0].value, "0.2");
  EXPECT_EQ(fields[0].unit, "m");
  EXPECT_EQ(fields[0].range, "> 0");
  EXPECT_EQ(fields[2].range, "a | b");
  EXPECT_EQ(fields[2].choices, (std::vector<std::string>{"a", "b"}));  // the same choices, as a list
  EXPECT_TRUE(fields[0].choices.empty());
  EXPECT_EQ(fields[3].key, "inner.gain");
  // The dump writes the same values.
  EXPECT_NE(dumpParams(o).find("  gain: " + fields[3].value), std::string::npos);
}

TEST(Params, AnnotatedDumpCommentsOutTheFieldsItIsAskedTo) {
  Outer o;
  const std::string text = dumpParams(o, [](const std::string& key) {
    return ParamWriter::Note{"from: here", key == "inner.gain"};
  });
  EXPECT_NE(text.find("length: 0.2  # A length [m] (> 0); from: here"), std::string::npos);
  EXPECT_NE(text.find("  # gain: 2  # A gain [1/s] (> 0); from: here"), std::string::npos);
  Outer back;
  back.inner.gain = 9;  // the commented-out line leaves it alone
  readParams(back, ConfigTree::fromString(text), "");
  EXPECT_DOUBLE_EQ(back.inner.gain, 9.0);
}

TEST(Params, AnEmptySectionMergedOnTopSetsNothing) {
  // A dump whose fields of a section are all commented out leaves "inner:" empty: it must not erase the
  // values a lower layer (an architecture preset) put there.
  ConfigTree base = ConfigTree::fromString("inner: {gain: 4}");
  base.merge(ConfigTree::fromString("length: 0.3\ninner:\n"));
  Outer o;
  readParams(o, base, "");
  EXPECT_DOUBLE_EQ(o.inner.gain, 4.0);
  EXPECT_DOUBLE_EQ(o.length, 0.3);
}
