#pragma once
// seek-agent: the FRI remote beside the robot. Three threads:
//  - the FRI thread (optionally SCHED_FIFO, memory locked): receive the newest measurement,
//    run the trial runner, answer at once. Nothing in it allocates, locks or logs; it talks to
//    the others through lock-free queues only.
//  - the plan client's thread (plan_client.h): plans from seek-planner.
//  - the event thread: journal entries (fsynced), log lines, flight records of aborted trials,
//    recorded demonstrations.
//  - with a fleet, the telemetry thread (telemetry_publisher.h): outcomes, state and status
//    over DDS; the FRI thread hands it the state through a lock-free latest-value slot.
// Setup - sockets, the journal, the skill, queues, buffers - all happens before the first packet.

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "robot_agent/agent/journal.h"
#include "robot_agent/agent/plan_client.h"
#include "robot_agent/agent/spsc_queue.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "robot_agent/control/trial_runner.h"
#include "robot_agent/fri/udp.h"
#include "seek/v1/agent.pb.h"

namespace seek::agent {

// A complete, validated configuration (config.h fills the defaults and checks every field).
struct AgentSettings {
  v1::AgentConfig config;
  control::ControllerSettings controller;
  control::CommandLimits limits;
  control::TrialSettings trial;
  std::string skill_id;
  std::string planner_name;
};

// Latency of answering, per trial: 1 us bins to 5 ms.
struct LatencyHistogram {
  static constexpr int kBins = 5000;
  std::array<std::uint32_t, kBins + 1> bins{};
  std::uint64_t cycles = 0, missed = 0;
  double max_us = 0;
  void add(double us);
  struct Summary {
    std::uint64_t cycles = 0, missed = 0;
    double p50_us = 0, p99_us = 0, p999_us = 0, max_us = 0;
  };
  Summary summary() const;
  void reset() { *this = LatencyHistogram{}; }
};

struct CycleRecord {  // one line of a flight record
  double time;
  float pose[4], setpoint[4], wrench[4], command_wrench[4];
  std::uint8_t phase, fri_state, quality;
};

struct AgentEvent {
  control::TrialEvent trial;
  LatencyHistogram::Summary timing;  // for outcomes
  bool flight_record = false;
};

class Agent {
 public:
  explicit Agent(AgentSettings settings);
  ~Agent();
  // Plans for the trials (none in recording mode).
  void set_plan_client(std::unique_ptr<PlanClient> plans);

  // Runs until the controller's program stops, max_trials are done, or stop() is called.
  // Returns the process exit code.
  int run();
  void stop() { stop_requested_ = true; }

 private:
  class Io;
  void fri_loop();
  // FRI thread, per cycle: no allocation, no lock.
  void hand_off_state(const control::RobotState& state, const control::ToolVector& setpoint,
                      double latency_us);
  void record_cycle(const control::RobotState& state, const control::ToolVector& setpoint,
                    const fri::Command& command);
  void event_loop();
  void handle(const AgentEvent& event);
  v1::TrialBegin begin_of(const control::TrialEvent& event, const std::string& id) const;
  void write_flight_record(const std::string& trial_id);
  void write_trace(const std::string& trial_id, int trial);
  void write_recording(int trial, std::int32_t campaign);

  AgentSettings settings_;
  std::unique_ptr<fri::FriRemoteSocket> socket_;
  std::unique_ptr<Journal> journal_;
  std::unique_ptr<PlanClient> plans_;
  std::unique_ptr<Io> io_;
  std::unique_ptr<control::TrialRunner> runner_;
  std::unique_ptr<TelemetryPublisher> telemetry_;
  SpscQueue<AgentEvent, 64> events_;
  SpscQueue<control::RecordingSample, 8192> recording_;
  std::vector<CycleRecord> flight_;           // ring, preallocated
  std::vector<CycleRecord> flight_snapshot_;  // copy for the writer
  std::size_t flight_next_ = 0;
  std::atomic<bool> snapshot_busy_{false};
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> fri_done_{false};
  std::atomic<int> trials_finished_{0};
  LatencyHistogram latency_;
  StateSnapshot snapshot_;    // FRI thread: the state handed to telemetry
  double window_max_us_ = 0;  // worst answer latency of the current 100 cycles
  int window_cycles_ = 0;
  std::vector<control::RecordingSample> recorded_;
  v1::TrialBegin open_trial_;  // the begin of the trial under way (event thread only)
};

}  // namespace seek::agent
