#include "dcmwalk/app/run_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace dcmwalk::app {

CsvLog::~CsvLog() { close(); }

int CsvLog::column(const std::string& name) {
  names_.push_back(name);
  row_.push_back(0.0);
  return static_cast<int>(names_.size()) - 1;
}

void CsvLog::open(const std::string& path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot write " + path);
  for (size_t i = 0; i < names_.size(); ++i) std::fprintf(f_, i ? ",%s" : "%s", names_[i].c_str());
  std::fputc('\n', f_);
  std::fflush(f_);
}

void CsvLog::commit() {
  if (!f_) return;
  // std::to_chars with 9 significant digits writes what "%.9g" writes (the C++ standard specifies it so), in a
  // fifth of fprintf's time here: the log is about 7 % of a closed-loop walk's wall time with fprintf.
  line_.resize(row_.size() * 24 + 1);  // no allocation after the first row: 24 chars hold any %.9g double
  char* p = line_.data();
  char* const end = line_.data() + line_.size();
  for (size_t i = 0; i < row_.size(); ++i) {
    if (i) *p++ = ',';
    p = std::to_chars(p, end, row_[i], std::chars_format::general, 9).ptr;
  }
  *p++ = '\n';
  std::fwrite(line_.data(), 1, static_cast<size_t>(p - line_.data()), f_);
  if (++pending_ >= flushEvery) flush();
}

void CsvLog::flush() {
  if (f_) std::fflush(f_);
  pending_ = 0;
}

void CsvLog::close() {
  if (f_) {
    std::fclose(f_);
    f_ = nullptr;
  }
}

Stats stats(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) { return v[std::min(v.size() - 1, static_cast<size_t>(std::floor(p * (v.size() - 1) + 0.5)))]; };
  s.median = q(0.5);
  s.p99 = q(0.99);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.max = v.back();
  return s;
}

namespace {
std::string jnum(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(8) << v;
  return os.str();
}
std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}
}  // namespace

Json& Json::num(const std::string& k, double v) {
  items_.emplace_back(k, jnum(v));
  return *this;
}
Json& Json::flag(const std::string& k, bool v) {
  items_.emplace_back(k, v ? "true" : "false");
  return *this;
}
Json& Json::str(const std::string& k, const std::string& v) {
  items_.emplace_back(k, jstr(v));
  return *this;
}
Json& Json::obj(const std::string& k, const Json& v) {
  items_.emplace_back(k, "\x01" + v.text(0));  // marker: nested object, re-indented on output
  return *this;
}
Json& Json::nums(const std::string& k, const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + jnum(v[i]);
  items_.emplace_back(k, s + "]");
  return *this;
}

std::string Json::text(int indent) const {
  const std::string pad(indent + 2, ' ');
  std::string o = "{\n";
  for (size_t i = 0; i < items_.size(); ++i) {
    std::string v = items_[i].second;
    if (!v.empty() && v[0] == '\x01') {
      v = v.substr(1);
      std::string r;
      for (char c : v) {  // indent the nested object's lines
        r += c;
        if (c == '\n') r += pad;
      }
      v = r;
    }
    o += pad + jstr(items_[i].first) + ": " + v + (i + 1 < items_.size() ? ",\n" : "\n");
  }
  return o + std::string(indent, ' ') + "}";
}

void Json::write(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << text(0) << "\n";
}

}  // namespace dcmwalk::app
