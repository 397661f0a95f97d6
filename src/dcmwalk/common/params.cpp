#include "dcmwalk/common/params.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace dcmwalk {

struct ConfigTree::Impl {
  YAML::Node node;
};

namespace {

std::string fmt(double x) {
  std::ostringstream os;
  os << std::setprecision(10) << x;
  return os.str();
}

// Deep merge of src into dst (src wins). Written with fresh handles only: assigning one YAML::Node handle to another
// re-points every handle sharing the old node (yaml-cpp's reference semantics), which can create cycles.
void mergeInto(YAML::Node dst, const YAML::Node& src) {
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    const YAML::Node sub = it->second;
    if (sub.IsNull() && dst[key] && dst[key].IsMap()) continue;  // an empty section ("walking:") sets nothing
    if (sub.IsMap() && dst[key] && dst[key].IsMap()) {
      mergeInto(dst[key], sub);
    } else {
      dst[key] = YAML::Clone(sub);
    }
  }
}

/// {parts[i]: {parts[i+1]: ... value}} built from fresh nodes.
YAML::Node nest(const std::vector<std::string>& parts, size_t i, const YAML::Node& value) {
  if (i == parts.size()) return YAML::Clone(value);
  YAML::Node m(YAML::NodeType::Map);
  m[parts[i]] = nest(parts, i + 1, value);
  return m;
}

std::string scalarText(const YAML::Node& n) {
  if (!n) return "nothing";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "null";
}

}  // namespace

bool Bounds::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_strict ? !(x > lo) : !(x >= lo)) return false;
  if (hi_strict ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Bounds::describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "a finite value";
  if (has_lo && !has_hi) return std::string(lo_strict ? "> " : ">= ") + fmt(lo);
  if (!has_lo && has_hi) return std::string(hi_strict ? "< " : "<= ") + fmt(hi);
  return std::string("in ") + (lo_strict ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_strict ? ")" : "]");
}

// ---------------------------------------------------------------------------------------------- ConfigTree
ConfigTree::ConfigTree() : impl(std::make_shared<Impl>()) { impl->node = YAML::Node(YAML::NodeType::Map); }

ConfigTree ConfigTree::fromFile(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw ConfigError(path + ": cannot open the config file");
  std::stringstream ss;
  ss << f.rdbuf();
  return fromString(ss.str(), path);
}

namespace {
/// Every map key of a parsed config is a scalar (a field name), nesting at most 64 levels deep; else ConfigError
/// naming the origin and the line (found by the fuzz test: a list as a key escaped as a yaml-cpp conversion error).
void checkKeys(const YAML::Node& n, const std::string& origin, int depth = 0) {
  const std::string where = origin + ":" + std::to_string(n.Mark().line + 1);
  if (depth > 64) throw ConfigError(where + ": expected at most 64 levels of nesting");
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (!it->first.IsScalar())
        throw ConfigError(origin + ":" + std::to_string(it->first.Mark().line + 1) + ": expected a field name, got " +
                          (it->first.IsSequence() ? "a list" : it->first.IsMap() ? "a map" : "nothing") + " as a key");
      checkKeys(it->second, origin, depth + 1);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) checkKeys(e, origin, depth + 1);
  }
}
}  // namespace

ConfigTree ConfigTree::fromString(const std::string& text, const std::string& origin) {
  ConfigTree t;
  try {
    YAML::Node n = YAML::Load(text);
    checkKeys(n, origin);
    if (n.IsNull()) n = YAML::Node(YAML::NodeType::Map);
    if (!n.IsMap()) throw ConfigError(origin + ": expected a YAML map at the top level");
    t.impl->node = n;
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": invalid YAML: " + e.what());
  }
  return t;
}

void ConfigTree::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(expectedGot("--set", "KEY=VALUE such as planner.step_length_max=0.3", assignment));
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node v;
  try {
    // Parsed as the one element of a flow list: a lone document would let trailing text pass ("'1e3'x" read as
    // 1e3, found by the fuzz test); in a list it is a syntax error, as in a file.
    const YAML::Node list = YAML::Load("[" + value + "\n]");
    if (list.size() > 1) throw ConfigError(expectedGot(key, "one value (a list in brackets: [a, b])", "'" + value + "'"));
    if (list.size() == 1) v = list[0];
  } catch (const YAML::Exception& e) {
    throw ConfigError(key + ": cannot parse value '" + value + "': " + e.what());
  }
  checkKeys(v, "--set " + key);
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  for (const auto& p : parts)
    if (p.empty()) throw ConfigError(expectedGot("--set", "KEY=VALUE with a dotted KEY such as a.b.c", assignment));
  mergeInto(impl->node, nest(parts, 0, v));
}

void ConfigTree::merge(const ConfigTree& other) { mergeInto(impl->node, other.impl->node); }

bool ConfigTree::has(const std::string& key) const {
  const YAML::Node& n = impl->node;  // const operator[] inserts nothing
  return n.IsMap() && n[key];
}

ConfigTree ConfigTree::child(const std::string& key) const {
  ConfigTree t;
  if (impl->node.IsMap()) {
    const YAML::Node& n = impl->node;  // const operator[] inserts nothing
    YAML::Node c = n[key];
    if (c && !c.IsMap() && !c.IsNull()) throw ConfigError(key + ": expected a section (a map), got " + scalarText(c));
    if (c && c.IsMap()) t.impl->node = c;
  }
  return t;
}

ConfigTree ConfigTree::without(const std::string& key) const {
  ConfigTree t;
  if (impl->node.IsMap())
    for (auto it = impl->node.begin(); it != impl->node.end(); ++it)
      if (it->first.as<std::string>() != key) t.impl->node.force_insert(it->first, it->second);
  return t;
}

std::vector<std::string> ConfigTree::keys() const {
  std::vector<std::string> out;
  if (impl->node.IsMap())
    for (auto it = impl->node.begin(); it != impl->node.end(); ++it) out.push_back(it->first.as<std::string>());
  return out;
}

std::string ConfigTree::toYaml() const {
  YAML::Emitter e;
  e << impl->node;
  return e.c_str();
}

namespace {
/// Leaves (and, with `sections`, the keys of the sections too) with their 1-based lines.
void collectLeaves(const YAML::Node& n, const std::string& prefix, std::vector<ConfigTree::Leaf>& out,
                   bool sections = false) {
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = prefix.empty() ? it->first.as<std::string>() : prefix + "." + it->first.as<std::string>();
    const YAML::Mark m = it->first.Mark();
    const int line = m.is_null() ? 0 : m.line + 1;
    if (it->second.IsMap()) {
      if (sections) out.push_back({key, line});
      collectLeaves(it->second, key, out, sections);
    } else {
      out.push_back({key, line, it->second.IsNull()});
    }
  }
}

std::string lastPart(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}
std::string parentOf(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? "" : key.substr(0, dot);
}
}  // namespace

std::vector<ConfigTree::Leaf> ConfigTree::leaves() const {
  std::vector<Leaf> out;
  if (impl->node.IsMap()) collectLeaves(impl->node, "", out);
  return out;
}

void ConfigTree::checkKnownFields(const std::vector<std::string>& known, const std::string& origin,
                                  bool with_lines) const {
  auto isSection = [&](const std::string& k) {
    for (const auto& f : known)
      if (f.size() > k.size() && f.compare(0, k.size(), k) == 0 && f[k.size()] == '.') return true;
    return false;
  };
  for (const auto& leaf : leaves()) {
    // The longest prefix of the leaf's key that is a field or a section decides (a field may hold a map).
    std::string k = leaf.key;
    bool ok = false;
    for (std::string pre = k; !pre.empty(); pre = parentOf(pre)) {
      if (std::find(known.begin(), known.end(), pre) != known.end()) {
        ok = true;
        break;
      }
      if (isSection(pre)) {
        if (pre == leaf.key) {  // an empty section ("walking:" with every field commented out)
          ok = true;
          break;
        }
        // pre is a section: its child on the path to the leaf is the unknown name.
        k = leaf.key.substr(0, leaf.key.find('.', pre.size() + 1));
        break;
      }
      k = pre;
    }
    if (ok) continue;
    // Siblings of the unknown name (fields and sections of its parent), then the same name elsewhere.
    const std::string parent = parentOf(k);
    std::vector<std::string> siblings;
    for (const auto& f : known) {
      if (!parent.empty() && f.compare(0, parent.size() + 1, parent + ".") != 0) continue;
      const std::string rest = parent.empty() ? f : f.substr(parent.size() + 1);
      const std::string first = rest.substr(0, rest.find('.'));
      if (std::find(siblings.begin(), siblings.end(), first) == siblings.end()) siblings.push_back(first);
    }
    std::string near = nearestName(lastPart(k), siblings);
    if (!near.empty()) near = parent.empty() ? near : parent + "." + near;
    if (near.empty()) {  // the same name in another section: the one sharing the longest prefix with k
      size_t best = 0;
      for (const auto& f : known) {
        if (lastPart(f) != lastPart(k)) continue;
        size_t common = 0;
        while (common < f.size() && common < k.size() && f[common] == k[common]) ++common;
        if (near.empty() || common > best) {
          near = f;
          best = common;
        }
      }
    }
    int line = leaf.line;
    std::vector<Leaf> keys;
    collectLeaves(impl->node, "", keys, true);
    for (const auto& e : keys)
      if (e.key == k) line = e.line;
    const std::string where = origin + (with_lines && line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
    throw ConfigError(where + k + ": unknown field" + (near.empty() ? "" : "; did you mean " + near + "?"));
  }
}

std::string nearestName(const std::string& word, const std::vector<std::string>& candidates) {
  auto distance = [](const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
      size_t diag = row[0];
      row[0] = i;
      for (size_t j = 1; j <= b.size(); ++j) {
        const size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    return row[b.size()];
  };
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

// --------------------------------------------------------------------------------------------- ParamReader
ParamReader::ParamReader(const ConfigTree& tree, std::string prefix) : tree_(tree), prefix_(std::move(prefix)) {}

std::string ParamReader::full(const char* name) const { return prefix_.empty() ? name : prefix_ + "." + name; }

namespace {
template <class T>
bool readScalar(const YAML::Node& n, T& out) {
  try {
    out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}
}  // namespace

void ParamReader::num(const char* name, double& x, const char* unit, Bounds b, const char* /*doc*/) {
  seen_.emplace_back(name);
  const YAML::Node n = static_cast<const YAML::Node&>(tree_.impl->node)[name];  // const: no insertion
  const std::string u = std::string(unit).empty() ? "" : std::string(" ") + unit;
  if (n) {
    double v = 0;
    std::string s = n.IsScalar() ? n.Scalar() : "";
    std::transform(s.begin(), s.end(), s.begin(), ::tolower);
    if (s == "nan" || s == ".nan") {
      throw ConfigError(full(name) + ": expected " + b.describe() + u + ", got nan");
    }
    if (!n.IsScalar() || !readScalar(n, v))
      throw ConfigError(full(name) + ": expected a number " + b.describe() + u + ", got " + scalarText(n));
    x = v;
  }
  if (!b.contains(x)) throw ConfigError(full(name) + ": expected " + b.describe() + u + ", got " + fmt(x));
}

void ParamReader::num(const char* name, int& x, const char* unit, Bounds b, const char* doc) {
  double d = x;
  num(name, d, unit, b, doc);
  if (d != std::floor(d)) throw ConfigError(full(name) + ": expected an integer, got " + fmt(d));
  x = static_cast<int>(d);
}

void ParamReader::flag(const char* name, bool& x, const char* /*doc*/) {
  seen_.emplace_back(name);
  const YAML::Node n = static_cast<const YAML::Node&>(tree_.impl->node)[name];  // const: no insertion
  if (n && (!n.IsScalar() || !readScalar(n, x)))
    throw ConfigError(full(name) + ": expected true or false, got " + scalarText(n));
}

void ParamReader::text(const char* name, std::string& x, const char* /*doc*/) {
  seen_.emplace_back(name);
  const YAML::Node n = static_cast<const YAML::Node&>(tree_.impl->node)[name];  // const: no insertion
  if (n) {
    if (!n.IsScalar()) throw ConfigError(full(name) + ": expected a string, got " + scalarText(n));
    x = n.Scalar();
  }
}

void ParamReader::choice(const char* name, std::string& x, const std::vector<std::string>& choices,
                         const char* doc) {
  text(name, x, doc);
  if (std::find(choices.begin(), choices.end(), x) == choices.end()) {
    std::string all;
    for (const auto& c : choices) all += (all.empty() ? "" : " | ") + c;
    throw ConfigError(full(name) + ": expected one of " + all + ", got '" + x + "'");
  }
}

void ParamReader::list(const char* name, std::vector<std::string>& x, const char* /*doc*/) {
  seen_.emplace_back(name);
  const YAML::Node n = static_cast<const YAML::Node&>(tree_.impl->node)[name];  // const: no insertion
  if (!n) return;
  if (!n.IsSequence()) throw ConfigError(full(name) + ": expected a list of names, got " + scalarText(n));
  x.clear();
  for (const auto& e : n) {
    if (!e.IsScalar()) throw ConfigError(full(name) + ": expected a list of names, got an entry " + scalarText(e));
    x.push_back(e.Scalar());
  }
}

void ParamReader::nums(const char* name, std::vector<double>& x, const char* unit, Bounds b, const char* /*doc*/) {
  seen_.emplace_back(name);
  const YAML::Node n = static_cast<const YAML::Node&>(tree_.impl->node)[name];  // const: no insertion
  const std::string u = std::string(unit).empty() ? "" : std::string(" ") + unit;
  if (n) {
    if (!n.IsSequence()) throw ConfigError(full(name) + ": expected a list of numbers, got " + scalarText(n));
    x.clear();
    for (const auto& e : n) {
      double v = 0;
      if (!e.IsScalar() || !readScalar(e, v))
        throw ConfigError(full(name) + ": expected a list of numbers, got an entry " + scalarText(e));
      x.push_back(v);
    }
  }
  for (size_t i = 0; i < x.size(); ++i)
    if (!b.contains(x[i]))
      throw ConfigError(full(name) + "[" + std::to_string(i) + "]: expected " + b.describe() + u + ", got " +
                        fmt(x[i]));
}

void ParamReader::finish() const {
  const YAML::Node& n = tree_.impl->node;
  if (!n.IsMap()) return;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (std::find(seen_.begin(), seen_.end(), key) == seen_.end()) {
      const std::string near = nearestName(key, seen_);
      if (!near.empty()) throw ConfigError(full(key.c_str()) + ": unknown field; did you mean " + full(near.c_str()) + "?");
      std::string known;
      for (const auto& s : seen_) known += (known.empty() ? "" : ", ") + s;
      throw ConfigError(full(key.c_str()) + ": unknown field (known here: " + known + ")");
    }
  }
}

// --------------------------------------------------------------------------------------------- ParamWriter
void ParamWriter::line(const std::string& body, const std::string& comment) {
  out_ += std::string(indent_, ' ') + body;
  if (!comment.empty()) out_ += "  # " + comment;
  out_ += "\n";
}

namespace {
std::string joinChoices(const std::vector<std::string>& choices) {
  std::string all;
  for (const auto& c : choices) all += (all.empty() ? "" : " | ") + c;
  return all;
}
std::string listText(const std::vector<std::string>& x) {
  std::string body = "[";
  for (size_t i = 0; i < x.size(); ++i) body += (i ? ", " : "") + x[i];
  return body + "]";
}
std::string listText(const std::vector<double>& x) {
  std::string body = "[";
  for (size_t i = 0; i < x.size(); ++i) body += (i ? ", " : "") + fmt(x[i]);
  return body + "]";
}
std::string commentOf(const char* unit, const Bounds& b, const char* doc) {
  std::string c = doc;
  if (std::string(unit).size()) c += " [" + std::string(unit) + "]";
  if (std::isfinite(b.lo) || std::isfinite(b.hi)) c += " (" + b.describe() + ")";
  return c;
}
}  // namespace

void ParamWriter::field(const char* name, const std::string& body, const std::string& comment) {
  Note note;
  if (annotate_) note = annotate_(prefix_.empty() ? name : prefix_ + "." + name);
  std::string c = comment;
  if (!note.text.empty()) c += (c.empty() ? "" : "; ") + note.text;
  line((note.commented ? "# " : "") + body, c);
}

void ParamWriter::num(const char* name, double& x, const char* unit, Bounds b, const char* doc) {
  field(name, std::string(name) + ": " + fmt(x), commentOf(unit, b, doc));
}
void ParamWriter::num(const char* name, int& x, const char* unit, Bounds b, const char* doc) {
  field(name, std::string(name) + ": " + std::to_string(x), commentOf(unit, b, doc));
}
void ParamWriter::flag(const char* name, bool& x, const char* doc) {
  field(name, std::string(name) + ": " + (x ? "true" : "false"), doc);
}
void ParamWriter::text(const char* name, std::string& x, const char* doc) {
  field(name, std::string(name) + ": \"" + x + "\"", doc);
}
void ParamWriter::choice(const char* name, std::string& x, const std::vector<std::string>& choices,
                         const char* doc) {
  field(name, std::string(name) + ": " + x, std::string(doc) + " (" + joinChoices(choices) + ")");
}
void ParamWriter::list(const char* name, std::vector<std::string>& x, const char* doc) {
  field(name, std::string(name) + ": " + listText(x), doc);
}
void ParamWriter::nums(const char* name, std::vector<double>& x, const char* unit, Bounds b, const char* doc) {
  field(name, std::string(name) + ": " + listText(x), commentOf(unit, b, doc));
}

// --------------------------------------------------------------------------------------------- FieldLister
void FieldLister::add(const char* name, const char* unit, const std::string& range, const char* doc,
                      const std::string& v) {
  out_.push_back({full(name), unit, range, doc, v, {}});
}
namespace {
std::string rangeOf(const Bounds& b) { return std::isfinite(b.lo) || std::isfinite(b.hi) ? b.describe() : ""; }
}  // namespace
void FieldLister::num(const char* name, double& x, const char* unit, Bounds b, const char* doc) {
  add(name, unit, rangeOf(b), doc, fmt(x));
}
void FieldLister::num(const char* name, int& x, const char* unit, Bounds b, const char* doc) {
  add(name, unit, rangeOf(b), doc, std::to_string(x));
}
void FieldLister::flag(const char* name, bool& x, const char* doc) { add(name, "", "", doc, x ? "true" : "false"); }
void FieldLister::text(const char* name, std::string& x, const char* doc) { add(name, "", "", doc, x); }
void FieldLister::choice(const char* name, std::string& x, const std::vector<std::string>& choices,
                         const char* doc) {
  add(name, "", joinChoices(choices), doc, x);
  out_.back().choices = choices;
}
void FieldLister::list(const char* name, std::vector<std::string>& x, const char* doc) {
  add(name, "", "", doc, listText(x));
}
void FieldLister::nums(const char* name, std::vector<double>& x, const char* unit, Bounds b, const char* doc) {
  add(name, unit, rangeOf(b), doc, listText(x));
}

}  // namespace dcmwalk
