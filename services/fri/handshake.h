#pragma once
// The robot-program contract of seek over FRI's KRL data fields: how the controller (the KRL
// program on a real KRC, or seek-sim) and seek-agent sequence trials. FRI itself only carries
// the fields; this is seek's convention, implemented alike by seek-sim, seek-agent and the KRL
// program in deploy/krc/.
//
// Measurement ($FRI_TO_INT[i] is ints[i-1]):
//   $FRI_TO_INT[1]  program state (ProgramState)
//   $FRI_TO_INT[2]  trial number the program is on (1, 2, ...)
//   $FRI_TO_INT[3]  trials in the campaign (0: open-ended)
//   $FRI_TO_INT[4]  campaign id: unique per campaign (seek-sim: its start time, unix s), so that
//                   robot/campaign/trial names a trial for good
// Command ($FRI_FRM_INT[i] is ints[i-1]):
//   $FRI_FRM_INT[1] remote state (RemoteState)
//   $FRI_FRM_INT[2] trial number the remote state refers to
//   $FRI_FRM_INT[3] outcome of that trial (TrialOutcome), with kDone
//
// A trial:
//   program: kTrialReady(n), robot holding still in monitor mode
//   remote:  fetches a plan (the robot keeps holding), then kReady(n)
//   program: once the link has been good for a while, friStart: command mode, kTrialRunning(n)
//   remote:  runs the plan, ramps to a hold, then kDone(n, outcome)
//   program: friStop: monitor mode, kTrialDone(n); resets for n + 1 or ends with kStopped
// The remote may send kDone(n, outcome) while the program offers trial n (kTrialReady): the trial
// is given up without command mode (no plan came). kStop ends the campaign after the current
// trial. A remote that finds a trial running it did not start (it restarted mid-trial) holds
// the commanded pose and sends kDone(n, kInterrupted).

#include <cstdint>

namespace seek::fri {

enum class ProgramState : std::int32_t {
  kIdle = 0,
  kTrialReady = 1,
  kTrialRunning = 2,
  kTrialDone = 3,
  kStopped = 4,
};

enum class RemoteState : std::int32_t {
  kIdle = 0,
  kReady = 1,
  kRunning = 2,
  kDone = 3,
  kStop = 4,
};

enum class TrialOutcome : std::int32_t {
  kNone = 0,
  kSuccess = 1,
  kPlanExhausted = 2,  // every plan (and continuation) ran out without success
  kForceLimit = 3,
  kDeviation = 4,  // the tool strayed too far from its setpoint
  kTimeout = 5,
  kLinkQuality = 6,
  kPlannerUnavailable = 7,
  kStopped = 8,          // stopped by the operator
  kControllerFault = 9,  // the controller left command mode on its own
  kInterrupted = 10,     // the remote restarted during the trial and ended it on return
  kNoContact = 11,       // no surface within the touch travel below the start
  // The cell's safety envelope (the agent stops before the KRC's own limits would trip):
  kSpeedLimit = 12,        // the measured tool faster than the envelope allows (or a pose jump)
  kOutsideWorkspace = 13,  // the measured tool outside the cell's workspace box
  kSensorFault = 14,       // the force/torque reading frozen while the tool moves in contact
  kDryRun = 15,            // seek-agent --dry-run: the plan ran in the air as asked (not a search)
};
inline constexpr TrialOutcome kLastTrialOutcome = TrialOutcome::kDryRun;

const char* to_string(ProgramState state);
const char* to_string(RemoteState state);
const char* to_string(TrialOutcome outcome);

namespace krl {
inline constexpr int kProgramState = 0;  // $FRI_TO_INT[1]
inline constexpr int kTrial = 1;         // $FRI_TO_INT[2]
inline constexpr int kTrials = 2;        // $FRI_TO_INT[3]
inline constexpr int kCampaign = 3;      // $FRI_TO_INT[4]
inline constexpr int kRemoteState = 0;   // $FRI_FRM_INT[1]
inline constexpr int kRemoteTrial = 1;   // $FRI_FRM_INT[2]
inline constexpr int kOutcome = 2;       // $FRI_FRM_INT[3]
}  // namespace krl

}  // namespace seek::fri
