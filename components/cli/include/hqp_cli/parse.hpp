// Whole-string number parsing for command-line flags and config values: "12x", "", "nan" and
// out-of-range values are refused with a message naming the flag (std::stod alone throws
// "stod", or reads "12x" as 12).
#pragma once

#include <cctype>
#include <cerrno>
#include <cmath>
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

}  // namespace hqp::cli
