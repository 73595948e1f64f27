#pragma once
// Unix time as records and telemetry carry it.

#include <chrono>

namespace seek {

// Seconds since the Unix epoch, from the system clock (not for measuring intervals).
inline double unix_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace seek
