#pragma once
// seek-agent's telemetry: its own thread, never the FRI thread, publishes to the fleet
//  - every outcome of the journal until seek-aggregator acknowledges it: at start those the
//    journal holds and the ack file (<journal>.acked) does not, then each new one at once as
//    the event thread journals it; unacknowledged ones are republished every few seconds (the
//    aggregator stores idempotently on the trial id and acknowledges again);
//  - RobotState at a set rate, from the FRI thread's latest-value hand-off (never blocks it);
//  - AgentStatus once a second (version, current trial, outcomes not yet acknowledged).
// The ack file is appended to without fsync: losing its tail only causes a republication.
// In a secure fleet the credentials must be a robot's whose CN is robot_id; each outcome is
// signed with its key (services/telemetry/outcome_signature.h).

#include <atomic>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_set>

#include "robot_agent/agent/latest_value.h"
#include "seek/v1/agent.pb.h"
#include "services/telemetry/dds.h"
#include "services/telemetry/fleet_credentials.h"
#include "services/telemetry/fleet_identity.h"
#include "services/telemetry/outcome.h"

namespace seek::agent {

// What the FRI thread hands over every cycle: plain data only.
struct StateSnapshot {
  double time = 0;  // controller clock
  double pose[4] = {}, setpoint[4] = {}, wrench[4] = {};
  std::int16_t fri_state = 0, quality = -1;
  std::uint8_t phase = 0;
  std::int32_t campaign = 0;
  std::int32_t trial = 0;     // 0: idle
  double latency_max_us = 0;  // worst answer latency over the last 100 cycles
  std::uint64_t cycles = 0, missed = 0;
};

struct TelemetrySettings {
  telemetry::FleetSettings fleet;
  std::string robot_id;
  std::string journal;     // its outcomes are published; <journal>.acked is kept beside it
  double state_rate = 50;  // Hz, 10-100
  double republish_seconds = 5;
  // On stop, s to wait for the aggregator to acknowledge what is still pending (while one
  // listens), so a clean stop leaves nothing for the next start to republish.
  double stop_grace_seconds = 2;
  // Called on the telemetry thread when seek-aggregator acknowledges an outcome, with the unix
  // time it was first published (for latency figures); may be empty.
  std::function<void(const std::string& trial_id, double first_published_at)> on_acknowledged;
};

class TelemetryPublisher {
 public:
  // Joins the fleet, loads the journal's unacknowledged outcomes, starts the thread.
  // Throws telemetry::DdsError or std::runtime_error naming the file.
  explicit TelemetryPublisher(const TelemetrySettings& settings);
  ~TelemetryPublisher();  // publishes what is queued, then stops
  TelemetryPublisher(const TelemetryPublisher&) = delete;
  TelemetryPublisher& operator=(const TelemetryPublisher&) = delete;

  // After the outcome is in the journal (event thread). Thread-safe.
  void publish(const v1::TrialRecord& outcome);
  // The FRI thread's side: lock-free.
  LatestValue<StateSnapshot>& state() { return state_; }
  void set_trials_done(int n) { trials_done_ = n; }
  std::size_t unacknowledged() const { return unacknowledged_.load(); }

 private:
  void run();
  void add_pending(v1::TrialRecord record);  // logs (and leaves out) what DDS cannot carry
  void acknowledge(const std::string& trial_id);
  void publish_state(double now);
  void publish_status(double now);

  TelemetrySettings settings_;
  std::unique_ptr<telemetry::IdentitySigner> signer_;  // a secure fleet's; else null
  telemetry::Participant participant_;
  telemetry::Writer<seek_telemetry_TrialOutcome> outcomes_;
  telemetry::Reader<seek_telemetry_OutcomeAck> acks_;
  telemetry::Writer<seek_telemetry_RobotState> states_;
  telemetry::Writer<seek_telemetry_AgentStatus> statuses_;
  telemetry::WaitSet waitset_;  // wakes the thread on an acknowledgement or a new outcome
  std::ofstream ack_file_;
  double started_at_ = 0;

  struct Pending {
    std::unique_ptr<telemetry::OutcomeSample> sample;
    double published_at = 0;  // unix s of the latest publication, 0: not yet
    double first_published_at = 0;
  };
  std::map<std::string, Pending> pending_;  // publisher thread only
  std::mutex queue_mutex_;                  // event thread -> publisher thread
  std::deque<v1::TrialRecord> queue_;
  LatestValue<StateSnapshot> state_;
  StateSnapshot last_state_;
  std::string current_trial_;  // trial_id() of last_state_, empty when idle
  std::atomic<int> trials_done_{0};
  std::atomic<std::size_t> unacknowledged_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace seek::agent
