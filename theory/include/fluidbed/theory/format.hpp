#pragma once
// Numbers in messages: one formatting rule for every error and report text.
#include <charconv>
#include <sstream>
#include <string>

namespace fluidbed::theory {

/// x with `digits` significant digits (default 10: enough to tell a value from its limit).
inline std::string format_number(double x, int digits = 10) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

/// The shortest text that reads back as exactly x (files that are read again: scene TOML,
/// time series, so that a re-read or resumed analysis sees the same numbers bitwise).
inline std::string format_exact(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

}  // namespace fluidbed::theory
