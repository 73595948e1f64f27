#pragma once
// One period of seek-agent's FRI loop, shaped like libfranka's control loop: a decoded
// measurement in, the trial runner's typed answer, the command out (this is the one writer of
// the wire command: header, impedance fields and KRL handshake); after the send, the answer's
// latency, the state handed to telemetry and a line of the flight recorder. The shell around it
// (agent.cpp) owns the socket: receiving and sending are the only system calls of a period, and
// they are the shell's. Setup - the runner, the recorder, the hand-off slot - is done before the
// first tick; a tick allocates nothing, locks nothing and never blocks
// (tests/integration/realtime_allocation_test.cpp counts).
//
// Measurements are accepted in sequence order only: one older than the newest accepted, or a
// repeat of it (reordered or duplicated on the wire), is dropped unanswered as stale; so is one
// implausibly far ahead (a corrupted counter), unless three in a row agree - then the
// controller has restarted its counter and the cycle follows it.

#include <atomic>
#include <cstdint>

#include "robot_agent/agent/flight_recorder.h"
#include "robot_agent/agent/latest_value.h"
#include "robot_agent/agent/realtime_io.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "robot_agent/control/trial_runner.h"
#include "services/fri/packets.h"

namespace seek::agent {

struct FriCycleSettings {
  std::uint32_t max_trials = 0;    // stop after this many trials (0: no limit)
  double program_over_time = 0.2;  // s the program must stay stopped, runner idle, to end
};

class FriCycle {
 public:
  // Every pointer may be null (no telemetry, no flight recorder); all must outlive the cycle.
  FriCycle(control::TrialRunner& runner, LatencyHistogram& latency, FriCycleSettings settings,
           LatestValue<StateSnapshot>* state_out, FlightRecorder* flight,
           const std::atomic<bool>* stop_requested, const std::atomic<int>* trials_finished);

  // A measurement: false if it is dropped as stale (no answer goes out); otherwise the answer
  // in `out`, its header set.
  bool answer(const fri::Measurement& measurement, fri::Command* out);
  // A datagram the socket dropped as malformed (counted with the trial's timing).
  void malformed() { ++latency_.dropped; }
  // After the answer went out, with its latency from the measurement's arrival.
  void sent(double latency_us);
  // The controller went silent (no measurement for a while).
  void silent() { runner_.connection_lost(); }

  // The loop may end: the runner has stopped, or the program has been over for a while.
  bool done() const { return done_; }
  const control::TrialRunner& runner() const { return runner_; }
  // The controller's command period, as its last measurement said (s).
  double period() const { return period_; }
  // s since the measurement answered before this one: the sequence gap times the period. The
  // runner's clocks (plan, hold, timeouts) advance by it, so measurements the cycle never saw
  // still count as the time they were; the controller's clock and the runner's stay together.
  double elapsed() const { return elapsed_; }

 private:
  bool in_sequence(std::uint16_t sequence);
  void hand_off_state(double latency_us);
  void record_cycle();

  control::TrialRunner& runner_;
  LatencyHistogram& latency_;
  FriCycleSettings settings_;
  LatestValue<StateSnapshot>* state_out_;
  FlightRecorder* flight_;
  const std::atomic<bool>* stop_requested_;
  const std::atomic<int>* trials_finished_;
  // Sequence order.
  bool have_sequence_ = false;
  std::uint16_t last_received_ = 0;
  std::uint16_t suspect_ = 0;  // the last sequence dropped as too far ahead
  int suspect_run_ = 0;
  std::uint16_t sent_sequence_ = 0;
  int periods_ = 1;  // sequence gap to the last accepted measurement
  // This period, for what follows the send.
  control::RobotState state_;
  fri::Command command_;
  double period_ = 0.001;
  double elapsed_ = 0.001;
  double stopped_time_ = 0;
  bool done_ = false;
  StateSnapshot snapshot_;
  double window_max_us_ = 0;  // worst answer latency of the current 100 cycles
  int window_cycles_ = 0;
};

}  // namespace seek::agent
