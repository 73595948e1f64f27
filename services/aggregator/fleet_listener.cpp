#include "services/aggregator/fleet_listener.h"

#include <prometheus/counter.h>
#include <prometheus/histogram.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "services/base/error.h"
#include "services/base/wall_clock.h"
#include "services/telemetry/outcome.h"

namespace seek::aggregate {
namespace {

prometheus::Counter& counter(prometheus::Registry& registry, const std::string& name,
                             const std::string& help) {
  return prometheus::BuildCounter().Name(name).Help(help).Register(registry).Add({});
}

std::unique_ptr<telemetry::OutcomeVerifier> verifier_for(const telemetry::FleetSettings& fleet) {
  if (!fleet.secure()) return nullptr;
  const telemetry::FleetCredentials credentials(fleet.credentials);
  credentials.require_role("aggregator", "seek-aggregator");
  return std::make_unique<telemetry::OutcomeVerifier>(credentials);
}

}  // namespace

FleetListener::FleetListener(const ListenerSettings& settings, TrialStore& store,
                             prometheus::Registry& metrics)
    : settings_(settings),
      store_(store),
      verifier_(verifier_for(settings.fleet)),
      participant_(settings.fleet),
      outcomes_(participant_),
      states_(participant_),
      statuses_(participant_),
      acks_(participant_),
      waitset_(participant_),
      received_metric_(
          counter(metrics, "seek_outcomes_received_total", "TrialOutcome samples taken")),
      stored_metric_(
          counter(metrics, "seek_outcomes_stored_total", "Trials stored for the first time")),
      duplicate_metric_(counter(metrics, "seek_outcomes_duplicate_total",
                                "Outcomes already stored (republished)")),
      rejected_metric_(
          counter(metrics, "seek_outcomes_rejected_total", "Malformed outcomes, not acknowledged")),
      states_metric_(
          counter(metrics, "seek_robot_states_received_total", "RobotState samples taken")),
      refused_metric_(prometheus::BuildCounter()
                          .Name("seek_outcomes_refused_total")
                          .Help("Secure fleet: outcomes not signed by the robot they name, by "
                                "reason; not stored, not acknowledged")
                          .Register(metrics)),
      outcome_metric_(prometheus::BuildCounter()
                          .Name("seek_trial_outcomes_total")
                          .Help("Trials stored, by skill (its family if it follows one, else its "
                                "id) and outcome class")
                          .Register(metrics)),
      latency_metric_(
          prometheus::BuildHistogram()
              .Name("seek_outcome_latency_seconds")
              .Help("From an outcome's (re)publication to its durable storage")
              .Register(metrics)
              .Add({}, prometheus::Histogram::BucketBoundaries{0.001, 0.002, 0.005, 0.01, 0.02,
                                                               0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10})) {
  waitset_.attach(outcomes_);
  waitset_.attach(states_);
  waitset_.attach(statuses_);
  thread_ = std::thread([this] { run(); });
}

FleetListener::~FleetListener() {
  stop_ = true;
  waitset_.wake();
  thread_.join();
}

void FleetListener::run() {
  while (!stop_) {
    try {
      waitset_.wait(std::chrono::milliseconds(500));
      std::vector<double> published;
      outcomes_.take(
          [&](const seek_telemetry_TrialOutcome& s) {
            ++received_;
            received_metric_.Increment();
            try {
              v1::TrialRecord record = telemetry::to_record(s);
              if (verifier_) {
                const telemetry::Verdict verdict = verifier_->verify(s, record);
                if (verdict != telemetry::Verdict::kValid) {
                  ++refused_;
                  refused_metric_.Add({{"reason", telemetry::verdict_name(verdict)}}).Increment();
                  spdlog::warn(
                      "refused trial {} from robot '{}': {} (not stored, not acknowledged)",
                      record.trial_id(), record.robot_id(), telemetry::verdict_name(verdict));
                  return;
                }
              }
              batch_.push_back(std::move(record));
              published.push_back(s.published_at);
            } catch (const InputError& e) {
              ++rejected_;
              rejected_metric_.Increment();
              spdlog::error("rejected an outcome (not acknowledged; the agent keeps it): {}",
                            e.what());
            }
          },
          4096);
      if (!batch_.empty()) {
        store_and_acknowledge();
        const double now = unix_seconds();
        for (double p : published) {
          if (p > 0) latency_metric_.Observe(now - p);
        }
      }
      const double now = unix_seconds();
      std::lock_guard lock(robots_mutex_);
      states_.take(
          [&](const seek_telemetry_RobotState& s) {
            ++states_count_;
            states_metric_.Increment();
            v1::RobotStatus& r = robots_[telemetry::text_of(s.robot_id)];
            r.set_robot_id(telemetry::text_of(s.robot_id));
            r.set_last_heard(now);
            r.set_current_trial(telemetry::text_of(s.current_trial));
            r.set_phase(telemetry::text_of(s.phase));
            r.clear_pose();
            r.clear_wrench();
            for (int i = 0; i < 4; ++i) {
              r.add_pose(s.pose[i]);
              r.add_wrench(s.wrench[i]);
            }
            r.set_fri_state(telemetry::text_of(s.fri_state));
            r.set_fri_quality(telemetry::text_of(s.fri_quality));
            r.set_latency_max_us(s.latency_max_us);
            r.set_missed_cycles(s.missed);
            r.set_states_received(r.states_received() + 1);
          },
          4096);
      statuses_.take(
          [&](const seek_telemetry_AgentStatus& s) {
            v1::RobotStatus& r = robots_[telemetry::text_of(s.robot_id)];
            r.set_robot_id(telemetry::text_of(s.robot_id));
            r.set_last_heard(now);
            r.set_agent_version(telemetry::text_of(s.agent_version));
            r.set_current_trial(telemetry::text_of(s.current_trial));
            r.set_trials_done(s.trials_done);
            r.set_outcomes_unacknowledged(s.outcomes_unacknowledged);
          },
          4096);
    } catch (const std::exception& e) {
      // The store or DDS failed: nothing taken is acknowledged; try again shortly.
      spdlog::error("{}; retrying in 1 s ({} outcome(s) waiting)", e.what(), batch_.size());
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
}

void FleetListener::store_and_acknowledge() {
  const std::vector<bool> is_new = store_.insert(batch_, unix_seconds());
  int added = 0;
  for (std::size_t i = 0; i < batch_.size(); ++i) {
    if (!is_new[i]) continue;
    ++added;
    const v1::TrialRecord& r = batch_[i];
    outcome_metric_
        .Add({{"skill", r.skill_family().empty() ? r.skill_id() : r.skill_family()},
              {"outcome", r.outcome().empty() ? "unknown" : r.outcome()}})
        .Increment();
  }
  stored_ += static_cast<std::uint64_t>(added);
  duplicates_ += batch_.size() - static_cast<std::uint64_t>(added);
  stored_metric_.Increment(added);
  duplicate_metric_.Increment(static_cast<double>(batch_.size()) - added);
  seek_telemetry_OutcomeAck ack{};
  ack.aggregator_id = telemetry::sample_string(settings_.aggregator_id);
  for (const v1::TrialRecord& r : batch_) {
    ack.trial_id = telemetry::sample_string(r.trial_id());
    acks_.write(ack);
  }
  {
    std::lock_guard lock(robots_mutex_);
    for (const v1::TrialRecord& r : batch_) {
      v1::RobotStatus& robot = robots_[r.robot_id()];
      robot.set_robot_id(r.robot_id());
      robot.set_last_outcome(r.outcome().empty() ? "unknown" : r.outcome());
      robot.set_last_trial(r.trial_id());
    }
  }
  if (added > 0) spdlog::info("stored {} new outcome(s), {} in all", added, stored_.load());
  batch_.clear();
}

std::vector<v1::RobotStatus> FleetListener::robots() const {
  const double now = unix_seconds();
  std::lock_guard lock(robots_mutex_);
  std::vector<v1::RobotStatus> out;
  for (const auto& [id, status] : robots_) {
    out.push_back(status);
    out.back().set_alive(now - status.last_heard() <= settings_.alive_seconds);
  }
  return out;
}

FleetListener::Counts FleetListener::counts() const {
  return Counts{received_.load(), stored_.load(),  duplicates_.load(),
                rejected_.load(), refused_.load(), states_count_.load()};
}

}  // namespace seek::aggregate
