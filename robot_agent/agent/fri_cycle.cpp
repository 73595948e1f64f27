#include "robot_agent/agent/fri_cycle.h"

#include <algorithm>

namespace seek::agent {
namespace {

// A counter more than this far ahead of the last accepted one is taken for corrupted: 1 s of
// lost measurements at 1 ms, far more than any bridged gap.
constexpr int kMaxSequenceGap = 1000;

}  // namespace

FriCycle::FriCycle(control::TrialRunner& runner, LatencyHistogram& latency,
                   FriCycleSettings settings, LatestValue<StateSnapshot>* state_out,
                   FlightRecorder* flight, const std::atomic<bool>* stop_requested,
                   const std::atomic<int>* trials_finished)
    : runner_(runner),
      latency_(latency),
      settings_(settings),
      state_out_(state_out),
      flight_(flight),
      stop_requested_(stop_requested),
      trials_finished_(trials_finished) {}

bool FriCycle::in_sequence(std::uint16_t sequence) {
  periods_ = 1;
  if (!have_sequence_) {
    have_sequence_ = true;
    last_received_ = sequence;
    return true;
  }
  const auto ahead =
      static_cast<std::int16_t>(static_cast<std::uint16_t>(sequence - last_received_));
  if (ahead > 0 && ahead <= kMaxSequenceGap) {
    latency_.missed += static_cast<std::uint64_t>(ahead - 1);
    periods_ = ahead;
    last_received_ = sequence;
    suspect_run_ = 0;
    return true;
  }
  if (ahead > kMaxSequenceGap || ahead < -kMaxSequenceGap) {
    // Far off: corrupted, or a controller that restarted its counter. Three consecutive ones
    // say the latter.
    suspect_run_ = suspect_run_ > 0 && sequence == static_cast<std::uint16_t>(suspect_ + 1)
                       ? suspect_run_ + 1
                       : 1;
    suspect_ = sequence;
    if (suspect_run_ >= 3) {
      last_received_ = sequence;
      suspect_run_ = 0;
      return true;
    }
    ++latency_.dropped;
    return false;
  }
  ++latency_.stale;  // older than, or the same as, one already answered
  return false;
}

bool FriCycle::answer(const fri::Measurement& m, fri::Command* out) {
  if (!in_sequence(m.header.send_sequence)) return false;
  state_ = control::robot_state_of(m);
  const bool stop =
      (stop_requested_ && stop_requested_->load(std::memory_order_relaxed)) ||
      (settings_.max_trials > 0 && trials_finished_ &&
       static_cast<std::uint32_t>(trials_finished_->load(std::memory_order_relaxed)) >=
           settings_.max_trials);
  if (stop) runner_.request_stop();
  // Plan timing follows the controller's command period, whatever it is.
  if (m.interface.desired_command_period > 0)
    period_ = static_cast<double>(m.interface.desired_command_period);
  elapsed_ = period_ * periods_;
  const double dt = elapsed_;
  control::encode(runner_.cycle(state_, dt), state_.pose[3], out);
  out->header.send_sequence = ++sent_sequence_;
  out->header.reflected_sequence = m.header.send_sequence;
  command_ = *out;
  // Done when asked to stop, or when the robot program has ended its campaign.
  const bool program_over =
      state_.program == fri::ProgramState::kStopped && runner_.phase() == control::Phase::kIdle;
  stopped_time_ = program_over ? stopped_time_ + dt : 0;
  done_ = runner_.stopped() || stopped_time_ > settings_.program_over_time;
  return true;
}

void FriCycle::sent(double latency_us) {
  latency_.add(latency_us);
  if (state_out_) hand_off_state(latency_us);
  if (flight_) record_cycle();
}

void FriCycle::hand_off_state(double latency_us) {
  window_max_us_ = std::max(window_max_us_, latency_us);
  if (++window_cycles_ == 100) {
    snapshot_.latency_max_us = window_max_us_;
    window_max_us_ = 0;
    window_cycles_ = 0;
  }
  const control::ToolVector setpoint = control::tool_pose_of(command_.cartesian_pose);
  snapshot_.time = state_.time;
  for (int i = 0; i < 4; ++i) {
    snapshot_.pose[i] = state_.pose[i];
    snapshot_.setpoint[i] = setpoint[i];
    snapshot_.wrench[i] = state_.wrench[i];
  }
  snapshot_.fri_state = static_cast<std::int16_t>(state_.fri_state);
  snapshot_.quality = static_cast<std::int16_t>(state_.quality);
  snapshot_.phase = static_cast<std::uint8_t>(runner_.phase());
  snapshot_.campaign = state_.campaign;
  snapshot_.trial = runner_.phase() == control::Phase::kIdle ? 0 : runner_.trial();
  snapshot_.cycles = latency_.cycles;
  snapshot_.missed = latency_.missed;
  state_out_->publish(snapshot_);
}

void FriCycle::record_cycle() {
  const control::ToolVector setpoint = control::tool_pose_of(command_.cartesian_pose);
  CycleRecord& r = flight_->next();
  r.time = state_.time;
  for (int i = 0; i < 4; ++i) {
    r.pose[i] = static_cast<float>(state_.pose[i]);
    r.setpoint[i] = static_cast<float>(setpoint[i]);
    r.wrench[i] = static_cast<float>(state_.wrench[i]);
    r.command_wrench[i] = command_.additional_wrench[static_cast<size_t>(i)];
  }
  r.phase = static_cast<std::uint8_t>(runner_.phase());
  r.fri_state = static_cast<std::uint8_t>(state_.fri_state);
  r.quality = static_cast<std::uint8_t>(state_.quality);
}

}  // namespace seek::agent
