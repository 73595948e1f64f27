#pragma once
// seek-aggregator's DDS side: one thread takes the fleet's outcomes, stores each batch in one
// durable transaction, and only then acknowledges them (OutcomeAck), so an outcome is either
// stored or still held by its agent for republication. Duplicates are acknowledged too.
// RobotState and AgentStatus samples become the live robot table.
// In a secure fleet (aggregator credentials) an outcome is stored only if its robot signed it
// (services/telemetry/outcome_signature.h); any other is refused, counted by reason
// (seek_outcomes_refused_total) and not acknowledged.

#include <prometheus/counter.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "seek/v1/aggregator.pb.h"
#include "services/aggregator/trial_store.h"
#include "services/telemetry/dds.h"
#include "services/telemetry/outcome_signature.h"

namespace seek::aggregate {

struct ListenerSettings {
  telemetry::FleetSettings fleet;
  std::string aggregator_id = "seek-aggregator";
  double alive_seconds = 3;  // a robot heard from within this is alive
};

class FleetListener {
 public:
  // Joins the fleet and starts the thread. Throws telemetry::DdsError.
  FleetListener(const ListenerSettings& settings, TrialStore& store, prometheus::Registry& metrics);
  ~FleetListener();
  FleetListener(const FleetListener&) = delete;
  FleetListener& operator=(const FleetListener&) = delete;

  std::vector<v1::RobotStatus> robots() const;

  struct Counts {
    std::uint64_t received = 0;    // outcome samples taken
    std::uint64_t stored = 0;      // new trials stored
    std::uint64_t duplicates = 0;  // already stored: acknowledged again
    std::uint64_t rejected = 0;    // malformed: logged, not acknowledged
    std::uint64_t refused = 0;     // secure fleet: not signed by its robot; not acknowledged
    std::uint64_t states = 0;      // RobotState samples
  };
  Counts counts() const;

 private:
  void run();
  void store_and_acknowledge();

  ListenerSettings settings_;
  TrialStore& store_;
  std::unique_ptr<telemetry::OutcomeVerifier> verifier_;  // a secure fleet's; else null
  telemetry::Participant participant_;
  telemetry::Reader<seek_telemetry_TrialOutcome> outcomes_;
  telemetry::Reader<seek_telemetry_RobotState> states_;
  telemetry::Reader<seek_telemetry_AgentStatus> statuses_;
  telemetry::Writer<seek_telemetry_OutcomeAck> acks_;
  telemetry::WaitSet waitset_;

  std::vector<v1::TrialRecord> batch_;  // taken, not yet stored (kept across a failing store)
  std::atomic<std::uint64_t> received_{0}, stored_{0}, duplicates_{0}, rejected_{0}, refused_{0},
      states_count_{0};
  prometheus::Counter& received_metric_;
  prometheus::Counter& stored_metric_;
  prometheus::Counter& duplicate_metric_;
  prometheus::Counter& rejected_metric_;
  prometheus::Counter& states_metric_;
  prometheus::Family<prometheus::Counter>& refused_metric_;  // {reason}
  // seek_trial_outcomes_total{skill, outcome}: trials this aggregator stored first, so the sum
  // over aggregators sharing a store counts each trial once.
  prometheus::Family<prometheus::Counter>& outcome_metric_;
  prometheus::Histogram& latency_metric_;

  mutable std::mutex robots_mutex_;
  std::map<std::string, v1::RobotStatus> robots_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace seek::aggregate
