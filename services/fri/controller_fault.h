#pragma once
// Why a controller left command mode on its own, as its measurements report it in the robot
// state's error field (0: none). The codes are seek's convention, shared by seek-sim (which
// raises them) and seek-agent (which journals them by name); a real KRC reports its own
// numbers there, which seek-agent journals as "controller error N".

#include <cstdint>
#include <string_view>

namespace seek::fri {

enum class ControllerFault : std::uint16_t {
  kNone = 0,
  kLinkQuality = 1,  // the graded quality fell below the controller's stop threshold
  kFlagsChanged = 2,
  kUninitialisedSetpoint = 3,
  kSetpointJump = 4,
  kLimitsExceeded = 5,
  kAnswersLost = 6,  // more consecutive answers missing than extrapolation may bridge
};

// One of the codes above (another controller's own numbers are not).
constexpr bool is_known(ControllerFault fault) {
  return static_cast<std::uint16_t>(fault) <=
         static_cast<std::uint16_t>(ControllerFault::kAnswersLost);
}

constexpr std::string_view to_string(ControllerFault fault) {
  switch (fault) {
    case ControllerFault::kNone:
      return "none";
    case ControllerFault::kLinkQuality:
      return "link quality below the stop threshold in command mode";
    case ControllerFault::kFlagsChanged:
      return "cmdFlags changed during command mode";
    case ControllerFault::kUninitialisedSetpoint:
      return "FRI interpolation error: uninitialised Cartesian setpoint";
    case ControllerFault::kSetpointJump:
      return "Cartesian setpoint jump";
    case ControllerFault::kLimitsExceeded:
      return "stiffness, damping or wrench outside limits";
    case ControllerFault::kAnswersLost:
      return "answers lost for longer than extrapolation bridges";
  }
  return "unknown controller error";
}

}  // namespace seek::fri
