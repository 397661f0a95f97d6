// One schema for every parameter: each Params struct lists its fields once, in a `visit` member, with
// name, unit, admissible range and a one-line description. The same list drives
//   - reading and validating a YAML tree (ParamReader: unknown keys, wrong types, NaN and out-of-range values
//     throw ConfigError "section.field: expected <range> <unit>, got <value>"),
//   - dumping the documented default config (ParamWriter, `dcmwalk config --dump`),
//   - validating a struct built in code (validateParams).
//
// A Params struct looks like
//   struct FooParams {
//     double gain = 2.0;
//     template <class V> void visit(V& v) { v.num("gain", gain, "1/s", gt(0.0), "Feedback gain"); }
//     void check() const;   // optional: cross-field conditions, throws ConfigError naming the fields
//   };
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "dcmwalk/common/error.hpp"

namespace dcmwalk {

/// Admissible interval of a numeric field; strict ends are open.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_strict = false;
  bool hi_strict = false;
  bool contains(double x) const;
  /// Human text such as "> 0", "in [0, 1]", "any finite value".
  std::string describe() const;
};
inline Bounds anyValue() { return {}; }
inline Bounds gt(double lo) { return {lo, std::numeric_limits<double>::infinity(), true, false}; }
inline Bounds ge(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }
inline Bounds lt(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, true}; }
inline Bounds le(double hi) { return {-std::numeric_limits<double>::infinity(), hi, false, false}; }
inline Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
inline Bounds leftOpen(double lo, double hi) { return {lo, hi, true, false}; }
inline Bounds open(double lo, double hi) { return {lo, hi, true, true}; }

/// A YAML document (or a sub-tree of one). Cheap to copy: copies share the tree.
class ConfigTree {
 public:
  ConfigTree();  ///< empty map
  static ConfigTree fromFile(const std::string& path);
  static ConfigTree fromString(const std::string& text, const std::string& origin = "<string>");
  /// Applies "a.b.c=value" (value parsed as YAML: numbers, lists [1, 2], strings). Throws ConfigError.
  void applyOverride(const std::string& assignment);
  /// Deep-merges `other` into this tree (other wins).
  void merge(const ConfigTree& other);
  bool has(const std::string& key) const;
  ConfigTree child(const std::string& key) const;  ///< empty map when absent
  /// The tree without its top-level key `key` (the other keys and their lines kept; the nodes are shared).
  ConfigTree without(const std::string& key) const;
  /// The top-level keys, in the text's order.
  std::vector<std::string> keys() const;
  std::string toYaml() const;
  /// A value of the tree: its dotted key (a list is one value) and its 1-based line in the text it was read
  /// from (0 when built by applyOverride or merge).
  struct Leaf {
    std::string key;
    int line = 0;
    bool empty = false;  ///< no value ("key:"): an empty section sets nothing
  };
  std::vector<Leaf> leaves() const;
  /// Throws ConfigError "<origin>:<line>: <key>: unknown field; did you mean <nearest>?" for the first key that
  /// is neither one of `known` (dotted field keys, from listFields) nor a section holding some of them.
  /// `with_lines`: the tree was read from a text (a file), so its keys have lines worth naming.
  void checkKnownFields(const std::vector<std::string>& known, const std::string& origin,
                        bool with_lines = true) const;
  struct Impl;
  std::shared_ptr<Impl> impl;
};

template <class P>
concept HasCheck = requires(const P& p) { p.check(); };

/// Reads fields from a ConfigTree into a Params struct, validating each one.
class ParamReader {
 public:
  ParamReader(const ConfigTree& tree, std::string prefix);
  void num(const char* name, double& x, const char* unit, Bounds b, const char* doc);
  void num(const char* name, int& x, const char* unit, Bounds b, const char* doc);
  void flag(const char* name, bool& x, const char* doc);
  void text(const char* name, std::string& x, const char* doc);
  void choice(const char* name, std::string& x, const std::vector<std::string>& choices, const char* doc);
  void list(const char* name, std::vector<std::string>& x, const char* doc);
  void nums(const char* name, std::vector<double>& x, const char* unit, Bounds b, const char* doc);
  template <int N>
  void vec(const char* name, Eigen::Matrix<double, N, 1>& x, const char* unit, Bounds b, const char* doc) {
    std::vector<double> tmp(x.data(), x.data() + N);
    nums(name, tmp, unit, b, doc);
    if (static_cast<int>(tmp.size()) != N)
      throw ConfigError(expectedGot(full(name), std::to_string(N) + " values", tmp.size()));
    for (int i = 0; i < N; ++i) x[i] = tmp[i];
  }
  template <class P>
  void section(const char* name, P& p) {
    seen_.emplace_back(name);
    ParamReader sub(tree_.child(name), full(name));
    p.visit(sub);
    sub.finish();
    if constexpr (HasCheck<P>) p.check();
  }
  /// Throws on keys of this level that no field consumed.
  void finish() const;
  std::string full(const char* name) const;

 private:
  ConfigTree tree_;
  std::string prefix_;
  std::vector<std::string> seen_;
};

/// Writes a Params struct as documented YAML.
class ParamWriter {
 public:
  /// Per field (dotted key): a note appended to its comment (such as where the value came from), and whether
  /// the line is written commented out (a value that follows something else, such as the architecture).
  struct Note {
    std::string text;
    bool commented = false;
  };
  using Annotate = std::function<Note(const std::string& key)>;
  explicit ParamWriter(int indent = 0, Annotate annotate = {}, std::string prefix = "")
      : indent_(indent), annotate_(std::move(annotate)), prefix_(std::move(prefix)) {}
  void num(const char* name, double& x, const char* unit, Bounds b, const char* doc);
  void num(const char* name, int& x, const char* unit, Bounds b, const char* doc);
  void flag(const char* name, bool& x, const char* doc);
  void text(const char* name, std::string& x, const char* doc);
  void choice(const char* name, std::string& x, const std::vector<std::string>& choices, const char* doc);
  void list(const char* name, std::vector<std::string>& x, const char* doc);
  void nums(const char* name, std::vector<double>& x, const char* unit, Bounds b, const char* doc);
  template <int N>
  void vec(const char* name, Eigen::Matrix<double, N, 1>& x, const char* unit, Bounds b, const char* doc) {
    std::vector<double> tmp(x.data(), x.data() + N);
    nums(name, tmp, unit, b, doc);
  }
  template <class P>
  void section(const char* name, P& p) {
    line(std::string(name) + ":", "");
    ParamWriter sub(indent_ + 2, annotate_, prefix_.empty() ? name : prefix_ + "." + name);
    p.visit(sub);
    out_ += sub.out_;
  }
  const std::string& str() const { return out_; }

 private:
  void line(const std::string& body, const std::string& comment);
  void field(const char* name, const std::string& body, const std::string& comment);
  int indent_;
  Annotate annotate_;
  std::string prefix_;
  std::string out_;
};

/// One field of a schema as its `visit` lists it: the source of the dump, of the unknown-field checks and of the
/// command-line help texts.
struct FieldInfo {
  std::string key;    ///< dotted, e.g. "planner.step_length_max"
  std::string unit;   ///< "" when none
  std::string range;  ///< Bounds::describe(), the choices "a | b", or ""
  std::string doc;
  std::string value;  ///< the value as the dump writes it
  std::vector<std::string> choices;  ///< a `choice` field's admissible values, in order; empty for other fields
};

/// Collects FieldInfo of every field (visitor with the interface of ParamReader/ParamWriter).
class FieldLister {
 public:
  FieldLister(std::vector<FieldInfo>& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void num(const char* name, double& x, const char* unit, Bounds b, const char* doc);
  void num(const char* name, int& x, const char* unit, Bounds b, const char* doc);
  void flag(const char* name, bool& x, const char* doc);
  void text(const char* name, std::string& x, const char* doc);
  void choice(const char* name, std::string& x, const std::vector<std::string>& choices, const char* doc);
  void list(const char* name, std::vector<std::string>& x, const char* doc);
  void nums(const char* name, std::vector<double>& x, const char* unit, Bounds b, const char* doc);
  template <int N>
  void vec(const char* name, Eigen::Matrix<double, N, 1>& x, const char* unit, Bounds b, const char* doc) {
    std::vector<double> tmp(x.data(), x.data() + N);
    nums(name, tmp, unit, b, doc);
  }
  template <class P>
  void section(const char* name, P& p) {
    FieldLister sub(out_, full(name));
    p.visit(sub);
  }

 private:
  std::string full(const char* name) const { return prefix_.empty() ? name : prefix_ + "." + name; }
  void add(const char* name, const char* unit, const std::string& range, const char* doc, const std::string& v);
  std::vector<FieldInfo>& out_;
  std::string prefix_;
};

template <class P>
std::vector<FieldInfo> listFields(const P& p) {
  P copy = p;
  std::vector<FieldInfo> out;
  FieldLister l(out, "");
  copy.visit(l);
  return out;
}

/// The entry of `candidates` nearest to `word` by edit distance, or "" when none is plausibly meant
/// (distance above a third of the word's length, at least 2).
std::string nearestName(const std::string& word, const std::vector<std::string>& candidates);

/// Reads `p` from `tree` (fields absent from the tree keep their defaults, which are validated too).
template <class P>
void readParams(P& p, const ConfigTree& tree, const std::string& prefix) {
  ParamReader r(tree, prefix);
  p.visit(r);
  r.finish();
  if constexpr (HasCheck<P>) p.check();
}

/// Validates a struct built in code (same checks as reading it from a file).
template <class P>
void validateParams(const P& p, const std::string& prefix) {
  P copy = p;
  readParams(copy, ConfigTree(), prefix);
}

template <class P>
std::string dumpParams(const P& p, ParamWriter::Annotate annotate = {}) {
  P copy = p;
  ParamWriter w(0, std::move(annotate));
  copy.visit(w);
  return w.str();
}

/// Throws ConfigError "<field>: expected a finite value, got nan" unless every entry is finite.
template <class Derived>
void requireFinite(const Eigen::MatrixBase<Derived>& m, const std::string& field) {
  if (!m.allFinite()) throw ConfigError(field + ": expected finite values, got a NaN or an infinity");
}

}  // namespace dcmwalk
