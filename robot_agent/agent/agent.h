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
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "robot_agent/agent/flight_recorder.h"
#include "robot_agent/agent/fri_cycle.h"
#include "robot_agent/agent/fri_trace.h"
#include "robot_agent/agent/plan_client.h"
#include "robot_agent/agent/realtime_io.h"
#include "robot_agent/agent/skill_admission.h"
#include "robot_agent/agent/spsc_queue.h"
#include "robot_agent/agent/telemetry_publisher.h"
#include "robot_agent/control/trial_runner.h"
#include "seek/v1/agent.pb.h"
#include "services/fri/udp.h"
#include "services/records/journal.h"

namespace seek::agent {

// A complete, validated configuration (config.h fills the defaults and checks every field).
struct AgentSettings {
  v1::AgentConfig config;
  control::ControllerSettings controller;
  control::CommandLimits limits;
  control::TrialSettings trial;
  std::optional<kinematics::PathLimits> arm;  // unset: plans are not walked through the arm
  std::string skill_id;
  std::uint32_t skill_version = 0;  // the registry's number for it (its signature's); 0: none
  SkillTrust skill_trust;           // who vouches for skills here (unset when recording)
  std::string planner_name;
  std::string fri_thread_choice;  // the FRI thread defaults settle() chose, and why (logged)
};

class Agent {
 public:
  explicit Agent(AgentSettings settings);
  ~Agent();
  // Plans for the trials (none in recording mode).
  void set_plan_client(std::unique_ptr<PlanClient> plans);  // before run()

  // Runs until the controller's program stops, max_trials are done, or stop() is called.
  // Returns the process exit code.
  int run();
  void stop() { stop_requested_ = true; }

 private:
  void fri_loop();  // the shell: receive, FriCycle, send
  void event_loop();
  void handle(const AgentEvent& event);
  v1::TrialBegin begin_of(const control::TrialEvent& event, const std::string& id) const;
  void write_flight_record(const std::string& trial_id);
  void write_trace(const std::string& trial_id, int trial);
  void write_recording(int trial, std::int32_t campaign);
  void report_trace(const CpuTimes& after, const CpuTimes& before) const;

  AgentSettings settings_;
  std::unique_ptr<fri::FriRemoteSocket> socket_;
  std::unique_ptr<records::Journal> journal_;
  std::unique_ptr<PlanClient> plans_;
  std::unique_ptr<TelemetryPublisher> telemetry_;
  std::unique_ptr<FlightRecorder> flight_;  // null unless configured
  EventQueue events_;
  RecordingQueue recording_;
  LatencyHistogram latency_;
  std::unique_ptr<RealTimeIo> io_;
  std::unique_ptr<control::TrialRunner> runner_;
  std::unique_ptr<FriCycle> cycle_;
  std::unique_ptr<FriTrace> trace_;  // null unless configured
  std::atomic<bool> stop_requested_{false};
  std::atomic<bool> fri_done_{false};
  std::atomic<int> trials_finished_{0};
  std::vector<control::RecordingSample> recorded_;
  v1::TrialBegin open_trial_;  // the begin of the trial under way (event thread only)
};

}  // namespace seek::agent
