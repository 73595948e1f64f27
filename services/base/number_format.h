#pragma once
// Text forms of numbers that read back bit for bit.

#include <charconv>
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

}  // namespace seek
