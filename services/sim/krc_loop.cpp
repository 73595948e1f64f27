#include "services/sim/krc_loop.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "services/base/wall_clock.h"

namespace seek::sim {
namespace {

constexpr std::size_t kLatenessSamples = 1 << 22;  // ~70 min at 1 ms

double translation_step(const fri::Frame& a, const fri::Frame& b) {
  return std::hypot(static_cast<double>(a[3] - b[3]), static_cast<double>(a[7] - b[7]),
                    static_cast<double>(a[11] - b[11]));
}

}  // namespace

KrcLoop::KrcLoop(KrcController& krc, RobotProgram& program, fri::FriControllerSocket& socket,
                 FaultInjector faults, KrcLoopOptions options)
    : krc_(krc),
      program_(program),
      socket_(socket),
      faults_(std::move(faults)),
      options_(options),
      start_(Clock::now()),
      deadline_(start_),
      finished_at_(start_),
      period_(static_cast<long>(std::llround(krc.period() * 1e9))) {
  if (options_.realtime) {
    lateness_.resize(kLatenessSamples);
    // Answers are judged by when they reached the kernel, not when this thread got to them.
    kernel_times_ = socket_.enable_arrival_times();
  }
  link_.injected = faults_.description();
}

double KrcLoop::wall_seconds() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

double KrcLoop::now() const { return options_.realtime ? wall_seconds() : krc_.cell().time(); }

bool KrcLoop::period() {
  if (options_.realtime) {
    // Sleep to just before the deadline, then spin: wake-up latency stays out of the period.
    std::this_thread::sleep_until(deadline_ - std::chrono::microseconds(300));
    while (Clock::now() < deadline_) {
    }
    lateness_[lateness_next_] =
        static_cast<float>(std::chrono::duration<double>(Clock::now() - deadline_).count());
    lateness_next_ = (lateness_next_ + 1) % lateness_.size();
    lateness_full_ = lateness_full_ || lateness_next_ == 0;
  }
  faults_.begin_period(command_time_, krc_.period());
  const double sent_time = now();
  krc_.measure(&measurement_, ++sequence_, sent_time);
  watch_trial(measurement_);
  fri::encode(measurement_, out_);
  const int copies = faults_.outgoing(out_);
  for (int i = 0; i < copies; ++i) socket_.send_datagram(out_);
  if (const auto held = faults_.held(); !held.empty()) socket_.send_datagram(held);
  const auto sent_at = Clock::now();
  sent_ns_ = wall_clock_ns();
  // Lockstep: a measurement that never went out, or went out damaged, has no answer to wait
  // for. Waiting the answer timeout would only stretch wall time, and would make the outcome
  // depend on how long this machine's stalls are against the timeout. An answer the remote
  // sends to a damaged one anyway arrives stale in the next period's wait, and is dropped.
  answered_ = false;
  answer_delay_ = 0;
  if ((copies > 0 && !faults_.damaged()) || options_.realtime)
    wait_for_answer(sequence_, sent_at, sent_time);
  ++figures_.periods;
  if (answered_) {
    ++figures_.answered;
  } else {
    ++figures_.missed;
    if (krc_.state() == fri::State::kCommand) ++link_.answers_missed;
  }
  krc_.advance(answered_ ? &command_ : nullptr, sent_time + answer_delay_);
  const bool commanding = krc_.state() == fri::State::kCommand;
  program_.tick(krc_);
  command_time_ = commanding ? command_time_ + krc_.period() : 0;
  if (options_.realtime) {
    deadline_ += period_;
    if (Clock::now() > deadline_ + period_) {
      deadline_ = Clock::now();  // more than a period behind: start afresh rather than burst
      ++figures_.overruns;
    }
  }
  // After the campaign, keep streaming a moment (0.5 s simulated) so the remote sees the
  // program stopped; at most 2 s of wall time, though: a remote that has gone makes every
  // lockstep measurement wait a whole answer timeout.
  if (program_.finished()) {
    if (linger_ == 0) finished_at_ = Clock::now();
    linger_ += krc_.period();
    if (linger_ > 0.5 || Clock::now() - finished_at_ > std::chrono::seconds(2)) return false;
  }
  return !(options_.duration > 0 && krc_.cell().time() >= options_.duration);
}

void KrcLoop::wait_for_answer(std::uint16_t sequence, Clock::time_point sent_at, double sent_time) {
  // The remote has a period from when the measurement actually left: a simulator late by its
  // own scheduling (a busy or virtual machine) is not a bad link, and is counted apart.
  answered_ = false;
  answer_delay_ = 0;
  const auto wait_until =
      options_.realtime
          ? sent_at + period_ - std::chrono::microseconds(200)
          : sent_at + std::chrono::microseconds(std::llround(options_.answer_timeout * 1e6));
  // Lockstep: the answer is usually due within tens of microseconds, less than waking up from
  // a sleep costs; spin for it a while first.
  const auto spin =
      options_.realtime ? std::chrono::microseconds(0) : std::chrono::microseconds(300);
  bool last_look = false;
  while (!answered_ && !last_look) {
    auto left = std::chrono::duration_cast<std::chrono::microseconds>(wait_until - Clock::now());
    // Realtime: one look without waiting once the window has closed - an answer that arrived
    // in time while this thread was not running (a busy or virtual machine) still counts.
    if (left.count() <= 0) {
      if (!options_.realtime) return;
      left = std::chrono::microseconds(0);
      last_look = true;
    }
    std::int64_t arrived_ns = 0;
    const long n = socket_.receive_datagram(in_, left, spin, kernel_times_ ? &arrived_ns : nullptr);
    if (n <= 0) continue;
    double delay = 0;
    const std::size_t size =
        faults_.incoming(in_, std::min(static_cast<std::size_t>(n), in_.size()), &delay);
    // Lockstep: the remote answers each measurement once; an answer silenced or damaged on the
    // way is this period's, and no other will come.
    if (delay < 0) {  // the remote is silent
      if (options_.realtime) continue;
      return;
    }
    if (!socket_.decode(std::span<const std::uint8_t>(in_.data(), size), &command_)) {
      if (options_.realtime) continue;
      return;
    }
    if (command_.header.reflected_sequence != sequence) continue;  // an older one: stale
    // An injected delay that carries the answer past the next measurement makes it a miss.
    const double wire = !options_.realtime ? 0
                        : arrived_ns > 0   ? static_cast<double>(arrived_ns - sent_ns_) * 1e-9
                                           : wall_seconds() - sent_time;
    const double latency = wire + delay;
    if (latency > krc_.period()) return;
    answer_delay_ = latency;
    answered_ = true;
  }
}

void KrcLoop::watch_trial(const fri::Measurement& m) {
  if (have_last_) {
    link_.max_measured_step = std::max(link_.max_measured_step,
                                       translation_step(m.measured_cartesian_pose, last_measured_));
    // The program's motion: in command mode the commanded pose is the remote's setpoint.
    if (m.interface.state == fri::State::kMonitor && last_state_ == fri::State::kMonitor)
      link_.max_commanded_step = std::max(
          link_.max_commanded_step, translation_step(m.commanded_cartesian_pose, last_commanded_));
  }
  last_state_ = m.interface.state;
  have_last_ = true;
  last_measured_ = m.measured_cartesian_pose;
  last_commanded_ = m.commanded_cartesian_pose;
  if (krc_.state() == fri::State::kCommand)
    link_.worst_quality = std::min(link_.worst_quality, krc_.quality());
}

std::vector<TrialTruth> KrcLoop::take_completed() {
  std::vector<TrialTruth> done = program_.take_completed();
  for (TrialTruth& t : done) {
    link_.answers_bridged = krc_.bridged() - bridged_before_;
    link_.faults_injected = faults_.injected() - faults_before_;
    t.link = link_;
    bridged_before_ = krc_.bridged();
    faults_before_ = faults_.injected();
    link_ = TrialLink{};
    link_.injected = faults_.description();
  }
  return done;
}

KrcLoopFigures KrcLoop::figures() const {
  KrcLoopFigures f = figures_;
  if (lateness_.empty()) return f;
  std::vector<float> samples(lateness_.begin(),
                             lateness_full_
                                 ? lateness_.end()
                                 : lateness_.begin() + static_cast<std::ptrdiff_t>(lateness_next_));
  if (samples.empty()) return f;
  std::sort(samples.begin(), samples.end());
  auto at = [&](double q) {
    return static_cast<double>(
        samples[static_cast<std::size_t>(q * static_cast<double>(samples.size() - 1))]);
  };
  f.lateness_p50 = at(0.5);
  f.lateness_p99 = at(0.99);
  f.lateness_p999 = at(0.999);
  f.lateness_max = at(1.0);
  return f;
}

}  // namespace seek::sim
