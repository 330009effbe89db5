// Whole-string number parsing for command-line flags and config values: "12x", "", "nan" and
// out-of-range values are refused with a message naming the flag (std::stod alone throws
// "stod", or reads "12x" as 12).
#pragma once

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace hqp::cli {

/// A finite decimal number spanning the whole text, or nullopt.
inline std::optional<double> parse_double(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A decimal integer in int's range spanning the whole text, or nullopt.
inline std::optional<int> parse_int(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max())
    return std::nullopt;
  return static_cast<int>(v);
}

/// parse_double, or std::invalid_argument "<what>: expected a number, got '<text>'" (no
/// "<what>: " when what is empty: a caller that prefixes the flag itself).
inline double number_arg(const std::string& what, const std::string& text) {
  if (auto v = parse_double(text)) return *v;
  throw std::invalid_argument((what.empty() ? "" : what + ": ") + "expected a number, got '" + text + "'");
}

/// parse_int, or std::invalid_argument "<what>: expected an integer, got '<text>'".
inline int integer_arg(const std::string& what, const std::string& text) {
  if (auto v = parse_int(text)) return *v;
  throw std::invalid_argument((what.empty() ? "" : what + ": ") + "expected an integer, got '" + text + "'");
}

/// The shortest text that reads back as v, exponents without '+' and leading zeros: "1e9",
/// "0.02", "-5", "1e300", "nan"; whole numbers in full below 1e6 ("100000") and below 1e15
/// unless one digit and an exponent say them ("2500000", "4294967297", but "1e9"). For
/// messages: std::ostream prints 1e9 as "1e+09".
inline std::string format_number(double v) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char text[32];
  if (v == std::floor(v) && std::fabs(v) < 1e6) {  // 100000, not the shorter "1e5"
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, v);
    if (std::strtod(text, nullptr) == v) break;
  }
  std::string s = text;
  const auto e = s.find('e');
  if (e == std::string::npos) return s;
  // A whole number whose short form needs more than one digit before its exponent reads better
  // in full: 4294967297, not 4.294967297e9 (1e9 stays 1e9).
  if (v == std::floor(v) && std::fabs(v) < 1e15 && s.find('.') != std::string::npos) {
    std::snprintf(text, sizeof text, "%.0f", v);
    return text;
  }
  std::string exponent = s.substr(e + 1);
  const bool negative = exponent[0] == '-';
  if (exponent[0] == '+' || negative) exponent.erase(0, 1);
  exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
  return s.substr(0, e + 1) + (negative ? "-" : "") + exponent;
}

/// The values a flag or key accepts: lo to hi, either end open or closed.
struct Interval {
  double lo;
  double hi;
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string text() const {
    return (lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + (hi_open ? ")" : "]");
  }
};
/// (lo, hi]: a duration, a period, a rate, where 0 means nothing.
inline Interval above(double lo, double hi) { return {lo, hi, true, false}; }
/// [lo, hi].
inline Interval within(double lo, double hi) { return {lo, hi, false, false}; }

/// "" when v is inside range, else "must be in (lo, hi] <unit>, got <v>" (NaN is never inside):
/// the words of require_in, for a caller that names the place its own way (a file's key).
inline std::string range_problem(double v, const Interval& range, const std::string& unit = "") {
  if (range.contains(v)) return "";
  return "must be in " + range.text() + (unit.empty() ? "" : " " + unit) + ", got " + format_number(v);
}

/// "" when v is a whole number in [lo, hi], else "must be a whole number in [lo, hi], got <v>"
/// (a count read as a double: -3 must not wrap around, 2.5 must not be truncated, 1e30 must not
/// reach an int).
inline std::string whole_problem(double v, double lo, double hi) {
  if (v >= lo && v <= hi && v == std::floor(v)) return "";
  return "must be a whole number in " + within(lo, hi).text() + ", got " + format_number(v);
}

/// Nothing, or std::invalid_argument "<what> must be in (lo, hi] <unit>, got <v>". One wording
/// for every tool; what names the flag and, where there is one, the key ("--lease-ms (lease_ms)").
inline void require_in(const std::string& what, double v, const Interval& range, const std::string& unit = "") {
  const std::string problem = range_problem(v, range, unit);
  if (!problem.empty()) throw std::invalid_argument(what + " " + problem);
}

/// Nothing, or std::invalid_argument "<what> must be a whole number in [lo, hi], got <v>".
inline void require_whole(const std::string& what, double v, double lo, double hi) {
  const std::string problem = whole_problem(v, lo, hi);
  if (!problem.empty()) throw std::invalid_argument(what + " " + problem);
}

}  // namespace hqp::cli
