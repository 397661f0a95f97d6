// Command-line options of the benchmark executables (dcmwalk-bench-<name>): `--name VALUE` or `--name=VALUE`,
// `--help` prints the usage to stdout and exits 0; an unknown option, a missing or malformed value exits 2 with
// a message on stderr naming the option. Progress goes to stderr (progress()), results to stdout.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>
#include <vector>

namespace dcmwalk::bench {

class Args {
 public:
  Args(std::string prog, std::string about) : prog_(std::move(prog)), about_(std::move(about)) {}
  /// Declares an option with its default (the value if not given) and a one-line description.
  Args& opt(const std::string& name, const std::string& def, const std::string& help) {
    opts_.push_back({name, def, help, def});
    return *this;
  }
  /// Parses argv; exits 0 on --help, 2 on a bad command line.
  void parse(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      if (a == "--help" || a == "-h") {
        usage(stdout);
        std::exit(0);
      }
      std::string val;
      bool have_val = false;
      if (const auto eq = a.find('='); a.rfind("--", 0) == 0 && eq != std::string::npos) {
        val = a.substr(eq + 1);
        a = a.substr(0, eq);
        have_val = true;
      }
      Opt* o = find(a.rfind("--", 0) == 0 ? a.substr(2) : "");
      if (o == nullptr) fail("unrecognized argument '" + std::string(argv[i]) + "'");
      if (!have_val) {
        if (i + 1 >= argc) fail("argument --" + o->name + ": expected a value");
        val = argv[++i];
      }
      o->value = val;
    }
  }
  const std::string& str(const std::string& name) const { return findc(name)->value; }
  /// The option's value split at `sep`, empty items dropped.
  std::vector<std::string> list(const std::string& name, char sep = ',') const {
    std::vector<std::string> out;
    for (std::string s = str(name) + sep; !s.empty();) {
      const size_t i = s.find(sep);
      if (i > 0) out.push_back(s.substr(0, i));
      s = s.substr(i + 1);
    }
    return out;
  }
  int integer(const std::string& name, int min) const {
    const std::string& s = str(name);
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < min)
      fail("argument --" + name + ": expected an integer >= " + std::to_string(min) + ", got '" + s + "'");
    return static_cast<int>(v);
  }
  double number(const std::string& name, double min) const {
    const std::string& s = str(name);
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !(v >= min))
      fail("argument --" + name + ": expected a number >= " + std::to_string(min) + ", got '" + s + "'");
    return v;
  }
  [[noreturn]] void fail(const std::string& msg) const {
    usage(stderr, true);
    std::fprintf(stderr, "%s: error: %s\n", prog_.c_str(), msg.c_str());
    std::exit(2);
  }

 private:
  struct Opt {
    std::string name, def, help, value;
  };
  Opt* find(const std::string& n) {
    for (auto& o : opts_)
      if (o.name == n) return &o;
    return nullptr;
  }
  const Opt* findc(const std::string& n) const {
    for (auto& o : opts_)
      if (o.name == n) return &o;
    std::fprintf(stderr, "%s: internal error: no option --%s\n", prog_.c_str(), n.c_str());
    std::exit(70);
  }
  void usage(std::FILE* f, bool short_form = false) const {
    std::fprintf(f, "usage: %s [--help]", prog_.c_str());
    for (const auto& o : opts_) std::fprintf(f, " [--%s VALUE]", o.name.c_str());
    std::fprintf(f, "\n");
    if (short_form) return;
    std::fprintf(f, "\n%s\n\noptions:\n  --help  show this help and exit\n", about_.c_str());
    for (const auto& o : opts_)
      std::fprintf(f, "  --%s  %s (default: %s)\n", o.name.c_str(), o.help.c_str(),
                   o.def.empty() ? "none" : o.def.c_str());
  }
  std::string prog_, about_;
  std::vector<Opt> opts_;
};

/// A progress line on stderr ("\r" updates on a terminal, else one line per call: call it sparsely).
inline void progress(const char* what, int done, int total) {
  static const bool tty = isatty(fileno(stderr)) != 0;
  if (tty) std::fprintf(stderr, "\r%s: %d/%d", what, done, total);
  else std::fprintf(stderr, "%s: %d/%d\n", what, done, total);
  if (tty && done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace dcmwalk::bench
