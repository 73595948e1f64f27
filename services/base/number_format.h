#pragma once
// Text forms of numbers that read back bit for bit.

#include <charconv>
#include <cstdio>
#include <string>

namespace seek {

// The shortest decimal that parses back to exactly `value` ("0.1", "1e-05").
inline void append_double(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

inline std::string format_double(double value) {
  std::string out;
  append_double(out, value);
  return out;
}

// `digits` after the point, for tables and figures ("12.30").
inline std::string format_fixed(double value, int digits) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, value);
  return buffer;
}

}  // namespace seek
