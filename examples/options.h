// Command-line options of the example programs: "--name value" pairs and bare flags, checked
// against the names a program knows, with numbers parsed whole and range-checked before any
// work starts. Errors throw std::runtime_error naming the option.
#ifndef P3DT_EXAMPLES_OPTIONS_H
#define P3DT_EXAMPLES_OPTIONS_H

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

namespace p3dt_examples {

class Options {
public:
  /// `valued`: the options that take a value; `flags`: those that do not.
  Options(int argc, char** argv, const std::set<std::string>& valued, const std::set<std::string>& flags) {
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (flags.count(a)) {
        value_[a] = "1";
      } else if (valued.count(a)) {
        if (i + 1 >= argc || valued.count(argv[i + 1]) || flags.count(argv[i + 1]))
          throw std::runtime_error("option " + a + " needs a value");
        value_[a] = argv[++i];
      } else {
        throw std::runtime_error("unknown argument '" + a + "' (--help lists the options)");
      }
    }
  }
  bool has(const std::string& key) const { return value_.count(key) != 0; }
  const std::string& text(const std::string& key) const { return value_.at(key); }
  std::string text(const std::string& key, const std::string& fallback) const { return has(key) ? text(key) : fallback; }

  /// The option's number in [lo, hi], or `fallback` when it is absent.
  double number(const std::string& key, double fallback, double lo, double hi) const {
    if (!has(key)) return fallback;
    const std::string& s = text(key);
    char* end = nullptr;
    const double x = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(x))
      throw std::runtime_error("option " + key + " needs a number, got '" + s + "'");
    if (!(x >= lo && x <= hi))
      throw std::runtime_error("option " + key + " must lie in [" + shown(lo) + ", " + shown(hi) + "], got " + s);
    return x;
  }
  /// The same for a whole number.
  long long integer(const std::string& key, long long fallback, long long lo, long long hi) const {
    const double x = number(key, double(fallback), double(lo), double(hi));
    if (x != std::floor(x)) throw std::runtime_error("option " + key + " needs a whole number, got " + text(key));
    return static_cast<long long>(x);
  }

private:
  static std::string shown(double x) {
    std::ostringstream s;
    s << x; // 6 significant digits: 4096, 1e+09, 1e-300
    return s.str();
  }
  std::map<std::string, std::string> value_;
};

} // namespace p3dt_examples

#endif // P3DT_EXAMPLES_OPTIONS_H
