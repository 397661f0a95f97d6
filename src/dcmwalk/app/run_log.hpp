// Run logs: a CSV written row by row as the run goes (columns registered once, values written into a fixed
// row buffer each tick, so logging does not allocate in the loop), flushed periodically, at the end, on a fall
// and on an interrupt; plus small helpers for summary statistics and JSON.
#pragma once

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace dcmwalk::app {

class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  /// Registers a column; returns its index. All columns are registered before open().
  int column(const std::string& name);
  /// Opens the file and writes the header. Throws std::runtime_error when the file can't be written.
  void open(const std::string& path);
  void set(int col, double value) { row_[col] = value; }
  /// Writes the row buffer (and keeps it: unset values repeat). Flushes every `flush_every` rows.
  void commit();
  void flush();
  void close();
  bool isOpen() const { return f_ != nullptr; }
  int flushEvery = 50;

 private:
  std::vector<std::string> names_;
  std::vector<double> row_;
  std::vector<char> line_;  ///< the formatted row
  std::FILE* f_ = nullptr;
  int pending_ = 0;
};

/// Median and 99th percentile of a sample (copies and sorts; for summaries, not for the loop).
struct Stats {
  double median = 0, p99 = 0, mean = 0, max = 0;
};
Stats stats(std::vector<double> v);

/// A flat JSON object writer for summaries (numbers, bools, strings, nested objects).
class Json {
 public:
  Json& num(const std::string& k, double v);
  Json& flag(const std::string& k, bool v);
  Json& str(const std::string& k, const std::string& v);
  Json& obj(const std::string& k, const Json& v);
  Json& nums(const std::string& k, const std::vector<double>& v);
  std::string text(int indent = 0) const;
  void write(const std::string& path) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;  // key, raw JSON value
};

}  // namespace dcmwalk::app
