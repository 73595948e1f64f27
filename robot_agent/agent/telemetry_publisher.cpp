#include "robot_agent/agent/telemetry_publisher.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "robot_agent/control/trial_runner.h"
#include "services/base/error.h"
#include "services/base/wall_clock.h"
#include "services/records/journal.h"

namespace seek::agent {
namespace {

const char* fri_state_name(std::int16_t s) {
  switch (s) {
    case 0:
      return "off";
    case 1:
      return "monitor";
    case 2:
      return "command";
    default:
      return "invalid";
  }
}

const char* quality_name(std::int16_t q) {
  switch (q) {
    case 0:
      return "unacceptable";
    case 1:
      return "bad";
    case 2:
      return "ok";
    case 3:
      return "perfect";
    default:
      return "invalid";
  }
}

std::unique_ptr<telemetry::IdentitySigner> signer_for(const TelemetrySettings& settings) {
  if (!settings.fleet.secure()) return nullptr;
  const telemetry::FleetCredentials credentials(settings.fleet.credentials);
  credentials.require_role("robot", "seek-agent");
  if (credentials.name() != settings.robot_id) {
    throw InputError(credentials.folder(),
                     "holds robot " + credentials.name() + "'s credentials, but this agent is " +
                         settings.robot_id + ": set robot_id to " + credentials.name() +
                         " or give " + settings.robot_id + "'s folder (seek-pki robot PKI_DIR " +
                         settings.robot_id + ")");
  }
  return std::make_unique<telemetry::IdentitySigner>(credentials);
}

}  // namespace

TelemetryPublisher::TelemetryPublisher(const TelemetrySettings& settings)
    : settings_(settings),
      signer_(signer_for(settings)),
      participant_(settings.fleet),
      outcomes_(participant_),
      acks_(participant_),
      states_(participant_),
      statuses_(participant_),
      waitset_(participant_),
      started_at_(unix_seconds()) {
  waitset_.attach(acks_);
  const std::string ack_path = settings.journal + ".acked";
  std::unordered_set<std::string> acked;
  {
    std::ifstream in(ack_path);
    for (std::string line; std::getline(in, line);) {
      if (!line.empty()) acked.insert(line);
    }
  }
  for (const v1::JournalEntry& e : records::read_journal(settings.journal)) {
    if (e.has_outcome() && !acked.count(e.outcome().trial_id())) add_pending(e.outcome());
  }
  ack_file_.open(ack_path, std::ios::app);
  if (!ack_file_)
    throw std::runtime_error("cannot write " + ack_path + " (the agent's acknowledged outcomes)");
  unacknowledged_ = pending_.size();
  if (!pending_.empty()) {
    spdlog::info(
        "telemetry: {} journalled outcome(s) not yet acknowledged by seek-aggregator; publishing "
        "them",
        pending_.size());
  }
  thread_ = std::thread([this] { run(); });
}

TelemetryPublisher::~TelemetryPublisher() {
  stop_ = true;
  waitset_.wake();
  thread_.join();
}

void TelemetryPublisher::publish(const v1::TrialRecord& outcome) {
  {
    std::lock_guard lock(queue_mutex_);
    queue_.push_back(outcome);
  }
  waitset_.wake();
}

void TelemetryPublisher::add_pending(v1::TrialRecord record) {
  const std::string id = record.trial_id();
  try {
    auto sample = std::make_unique<telemetry::OutcomeSample>(std::move(record));
    if (signer_) sample->sign(*signer_);
    pending_[id].sample = std::move(sample);
  } catch (const InputError& e) {
    pending_.erase(id);
    spdlog::error("telemetry: cannot publish trial {} ({}); it stays in the journal only", id,
                  e.what());
  }
}

void TelemetryPublisher::acknowledge(const std::string& trial_id) {
  const auto it = pending_.find(trial_id);
  if (it == pending_.end()) return;  // another robot's, or acknowledged already
  // No more republication; the writer may drop the instance's history.
  outcomes_.unregister(it->second.sample->sample());
  ack_file_ << trial_id << '\n' << std::flush;
  if (settings_.on_acknowledged) settings_.on_acknowledged(trial_id, it->second.first_published_at);
  pending_.erase(it);
  unacknowledged_ = pending_.size();
}

void TelemetryPublisher::run() {
  using Clock = std::chrono::steady_clock;
  const auto state_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / settings_.state_rate));
  auto next_state = Clock::now();
  double last_status = 0;
  bool draining = false, first_drain = false;
  Clock::time_point drain_deadline{};
  while (true) {
    const double now = unix_seconds();
    try {
      acks_.take(
          [&](const seek_telemetry_OutcomeAck& ack) {
            acknowledge(ack.trial_id ? ack.trial_id : "");
          },
          4096);
      std::deque<v1::TrialRecord> fresh;
      {
        std::lock_guard lock(queue_mutex_);
        fresh.swap(queue_);
      }
      for (v1::TrialRecord& r : fresh) add_pending(std::move(r));
      unacknowledged_ = pending_.size();
      // New outcomes at once; unacknowledged ones again after a while, while someone listens.
      const bool listened = outcomes_.matched() > 0;
      for (auto& [id, p] : pending_) {
        if (p.published_at == 0 ||
            (listened && now - p.published_at >= settings_.republish_seconds)) {
          p.sample->set_published_at(now);
          outcomes_.write(p.sample->sample());
          if (p.published_at == 0) p.first_published_at = now;
          p.published_at = now;
        }
      }
      if (Clock::now() >= next_state || first_drain) {
        publish_state(now);
        next_state = std::max(next_state + state_period, Clock::now());
      }
      if (now - last_status >= 1.0 || first_drain) {
        publish_status(now);
        last_status = now;
      }
    } catch (const std::exception& e) {
      spdlog::warn("telemetry: {}", e.what());
    }
    // On stop: one more round, so the last outcome and status go out before the writers close,
    // then a grace for their acknowledgements.
    if (draining) {
      first_drain = false;
      if (pending_.empty() || outcomes_.matched() == 0 || Clock::now() >= drain_deadline) {
        if (!pending_.empty()) {
          spdlog::info(
              "telemetry: {} outcome(s) not acknowledged at stop; the next start "
              "publishes them again",
              pending_.size());
        }
        break;
      }
      waitset_.wait(std::chrono::milliseconds(50));
      continue;
    }
    if (stop_) {
      draining = first_drain = true;
      drain_deadline =
          Clock::now() + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(settings_.stop_grace_seconds));
      continue;
    }
    waitset_.wait(next_state - Clock::now());
  }
}

void TelemetryPublisher::publish_state(double now) {
  StateSnapshot s;
  if (!state_.take(s)) return;
  if (s.trial != last_state_.trial || s.campaign != last_state_.campaign) {
    current_trial_ = s.trial > 0 ? records::trial_id(settings_.robot_id, s.campaign, s.trial) : "";
  }
  last_state_ = s;
  seek_telemetry_RobotState out{};
  out.robot_id = telemetry::sample_string(settings_.robot_id);
  out.time = now;
  for (int i = 0; i < 4; ++i) {
    out.pose[i] = s.pose[i];
    out.setpoint[i] = s.setpoint[i];
    out.wrench[i] = s.wrench[i];
  }
  out.fri_state = telemetry::sample_string(fri_state_name(s.fri_state));
  out.fri_quality = telemetry::sample_string(quality_name(s.quality));
  out.phase = telemetry::sample_string(control::to_string(static_cast<control::Phase>(s.phase)));
  out.current_trial = telemetry::sample_string(current_trial_);
  out.latency_max_us = s.latency_max_us;
  out.cycles = s.cycles;
  out.missed = s.missed;
  states_.write(out);
}

void TelemetryPublisher::publish_status(double now) {
  const std::string version = SEEK_VERSION;
  seek_telemetry_AgentStatus out{};
  out.robot_id = telemetry::sample_string(settings_.robot_id);
  out.agent_version = telemetry::sample_string(version);
  out.fleet = telemetry::sample_string(settings_.fleet.fleet);
  out.started_at = started_at_;
  out.time = now;
  out.current_trial = telemetry::sample_string(current_trial_);
  out.trials_done = static_cast<std::uint32_t>(trials_done_.load());
  out.outcomes_unacknowledged = static_cast<std::uint32_t>(pending_.size());
  statuses_.write(out);
}

}  // namespace seek::agent
