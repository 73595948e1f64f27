#include "services/fri/handshake.h"

namespace seek::fri {

const char* to_string(ProgramState state) {
  switch (state) {
    case ProgramState::kIdle:
      return "idle";
    case ProgramState::kTrialReady:
      return "trial ready";
    case ProgramState::kTrialRunning:
      return "trial running";
    case ProgramState::kTrialDone:
      return "trial done";
    case ProgramState::kStopped:
      return "stopped";
  }
  return "unknown";
}

const char* to_string(RemoteState state) {
  switch (state) {
    case RemoteState::kIdle:
      return "idle";
    case RemoteState::kReady:
      return "ready";
    case RemoteState::kRunning:
      return "running";
    case RemoteState::kDone:
      return "done";
    case RemoteState::kStop:
      return "stop";
  }
  return "unknown";
}

const char* to_string(TrialOutcome outcome) {
  switch (outcome) {
    case TrialOutcome::kNone:
      return "none";
    case TrialOutcome::kSuccess:
      return "success";
    case TrialOutcome::kPlanExhausted:
      return "plan exhausted";
    case TrialOutcome::kForceLimit:
      return "force limit";
    case TrialOutcome::kDeviation:
      return "deviation from setpoint";
    case TrialOutcome::kTimeout:
      return "timeout";
    case TrialOutcome::kLinkQuality:
      return "link quality";
    case TrialOutcome::kPlannerUnavailable:
      return "planner unavailable";
    case TrialOutcome::kStopped:
      return "stopped";
    case TrialOutcome::kControllerFault:
      return "controller fault";
    case TrialOutcome::kInterrupted:
      return "interrupted";
    case TrialOutcome::kNoContact:
      return "no contact";
    case TrialOutcome::kSpeedLimit:
      return "speed limit";
    case TrialOutcome::kOutsideWorkspace:
      return "outside workspace";
    case TrialOutcome::kSensorFault:
      return "sensor fault";
    case TrialOutcome::kDryRun:
      return "dry run";
  }
  return "unknown";
}

}  // namespace seek::fri
