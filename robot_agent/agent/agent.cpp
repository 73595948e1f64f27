#include "robot_agent/agent/agent.h"

#include <google/protobuf/util/json_util.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>

#include "robot_agent/agent/realtime_thread.h"
#include "services/base/wall_clock.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/records/trace_csv.h"

namespace seek::agent {
namespace {

// An outcome's record as far as its trial's begin says: the one place both a finished and an
// interrupted trial's record start from.
v1::TrialRecord record_of(const v1::TrialBegin& begin) {
  v1::TrialRecord r;
  r.set_trial_id(begin.trial_id());
  r.set_robot_id(begin.robot_id());
  r.set_campaign(begin.campaign());
  r.set_trial(begin.trial());
  *r.mutable_start_pose() = begin.start_pose();
  r.set_skill_id(begin.skill_id());
  r.set_planner(begin.planner());
  *r.mutable_options() = begin.options();
  r.set_started_at(begin.started_at());
  r.set_agent_version(begin.agent_version());
  r.set_label(begin.label());
  return r;
}

using Clock = std::chrono::steady_clock;

}  // namespace

Agent::Agent(AgentSettings settings) : settings_(std::move(settings)) {
  const v1::AgentConfig& c = settings_.config;
  const auto [host, port] = fri::split_address(c.fri_listen());
  socket_ = std::make_unique<fri::FriRemoteSocket>(host, port);
  journal_ = std::make_unique<records::Journal>(c.journal());
  // Trials an earlier run began and never finished: they were interrupted. The newest one may
  // still be on the controller (running, or offered again): the runner ends it there too.
  std::optional<v1::TrialBegin> interrupted;
  for (const v1::TrialBegin& begin : journal_->unfinished()) {
    interrupted = begin;
    v1::JournalEntry entry;
    v1::TrialRecord* r = entry.mutable_outcome();
    *r = record_of(begin);
    r->set_success(false);
    r->set_outcome(fri::to_string(fri::TrialOutcome::kInterrupted));  // the log says why
    r->set_finished_at(unix_seconds());
    journal_->append(entry);
    spdlog::warn("trial {} was interrupted by a restart; recorded as such", begin.trial_id());
  }
  if (!c.telemetry().fleet().empty()) {
    TelemetrySettings t;
    t.fleet.fleet = c.telemetry().fleet();
    t.fleet.domain = c.telemetry().domain();
    t.fleet.config = c.telemetry().dds_config();
    t.fleet.credentials = c.telemetry().credentials();
    t.robot_id = c.robot_id();
    t.journal = c.journal();
    t.state_rate = c.telemetry().state_rate();
    t.republish_seconds = c.telemetry().republish_period();
    t.stop_grace_seconds = c.telemetry().ack_wait();
    telemetry_ = std::make_unique<TelemetryPublisher>(t);
  }
  if (journal_->torn_bytes_dropped() > 0) {
    spdlog::warn("journal {}: dropped {} bytes of a torn last line", c.journal(),
                 journal_->torn_bytes_dropped());
  }
  if (c.flight_recorder_cycles() > 0 && !c.flight_recorder().empty())
    flight_ = std::make_unique<FlightRecorder>(c.flight_recorder_cycles());
  recorded_.reserve(100000);
  // The real-time side, with no plan client yet (set_plan_client adds it).
  io_ = std::make_unique<RealTimeIo>(nullptr, events_, recording_, flight_.get(), latency_);
  runner_ = std::make_unique<control::TrialRunner>(settings_.controller, settings_.limits,
                                                   settings_.trial, *io_);
  if (interrupted)
    runner_->set_interrupted_trial(static_cast<std::int32_t>(interrupted->campaign()),
                                   static_cast<int>(interrupted->trial()));
  if (!c.fri_trace().empty()) {
    trace_ = std::make_unique<FriTrace>(1'200'000);  // 20 minutes at 1 kHz
    if (!socket_->enable_arrival_times())
      spdlog::warn("--fri-trace: the kernel refused SO_TIMESTAMPNS; no arrival times");
  }
  FriCycleSettings cycle;
  cycle.max_trials = c.max_trials();
  cycle_ = std::make_unique<FriCycle>(*runner_, latency_, cycle,
                                      telemetry_ ? &telemetry_->state() : nullptr, flight_.get(),
                                      &stop_requested_, &trials_finished_);
}

void Agent::set_plan_client(std::unique_ptr<PlanClient> plans) {
  plans_ = std::move(plans);
  io_->set_plans(plans_.get());
}

Agent::~Agent() {
  runner_.reset();  // retires its plan first
  plans_.reset();
  telemetry_.reset();  // publishes the last outcomes and status
}

int Agent::run() {
  // The bound port, not the configured one: with port 0 the system chose it, and tests and
  // scripts read it from this line.
  const std::string fri_host = fri::split_address(settings_.config.fri_listen()).first;
  spdlog::info("seek-agent {}: FRI remote on {}:{}, {}; journal {}", settings_.config.robot_id(),
               fri_host, socket_->port(),
               settings_.trial.recording
                   ? "recording demonstrations into " + settings_.config.record_demonstrations()
                   : "planner " + (settings_.config.planner().empty() ? std::string("in-process")
                                                                      : settings_.config.planner()),
               settings_.config.journal());
  if (!settings_.fri_thread_choice.empty()) spdlog::info("{}", settings_.fri_thread_choice);
  const CpuTimes before = read_cpu_times();
  std::thread events([this] { event_loop(); });
  std::thread fri([this] { fri_loop(); });
  fri.join();
  events.join();
  if (trace_) report_trace(read_cpu_times(), before);
  spdlog::info("seek-agent stopped after {} trial(s)", trials_finished_.load());
  return 0;
}

void Agent::fri_loop() {
  if (settings_.config.realtime_priority()) {
    AgentEvent warning;
    warning.kind = AgentEvent::Kind::kNoRealtimePriority;
    warning.problem =
        prepare_realtime_thread(settings_.config.has_fri_cpu() ? settings_.config.fri_cpu() : -1);
    if (warning.problem[0] != 0) events_.push(warning);
  }
  fri::Measurement measurement;
  fri::Command command;
  int silent = 0;  // receive timeouts in a row
  std::uint64_t dropped = socket_->dropped();
  const std::chrono::microseconds spin(
      settings_.config.fri_busy_poll() ? std::chrono::microseconds(std::chrono::seconds(1))
                                       : std::chrono::microseconds(settings_.config.fri_spin_us()));
  // Timed receive: sleep until shortly before the next measurement is due, then poll for it,
  // so that its arrival does not have to wake an idle core (tens of microseconds on a VM).
  const std::chrono::microseconds wake_early(settings_.config.fri_wake_early_us());
  Clock::time_point next_due{};
  while (true) {
    bool got = false;
    if (wake_early.count() > 0 && next_due > Clock::now() + wake_early) {
      got = socket_->receive(&measurement, std::chrono::duration_cast<std::chrono::microseconds>(
                                               next_due - wake_early - Clock::now()));
    }
    if (!got) {
      got = socket_->receive(&measurement, std::chrono::milliseconds(100),
                             wake_early.count() > 0 ? 3 * wake_early : spin);
    }
    if (!got) {
      if (socket_->dropped() != dropped) {  // a malformed datagram, not silence
        dropped = socket_->dropped();
        cycle_->malformed();
        continue;
      }
      // Half a second without a measurement: the controller is gone; the trial cannot go on.
      if (++silent == 5) cycle_->silent();
      if (stop_requested_ && runner_->phase() == control::Phase::kIdle) break;
      continue;
    }
    silent = 0;
    const auto received = Clock::now();
    next_due = received + std::chrono::microseconds(std::llround(cycle_->period() * 1e6));
    const std::int64_t received_ns = trace_ ? wall_clock_ns() : 0;
    if (!cycle_->answer(measurement, &command)) continue;  // stale: no answer
    socket_->send(command);
    cycle_->sent(std::chrono::duration<double, std::micro>(Clock::now() - received).count());
    if (trace_) {
      trace_->record(socket_->last_arrival_ns(), received_ns, measurement.header.send_sequence,
                     static_cast<std::uint8_t>(runner_->phase()),
                     static_cast<std::uint8_t>(measurement.interface.state));
    }
    if (cycle_->done()) break;
  }
  fri_done_ = true;
}

void Agent::event_loop() {
  AgentEvent event;
  control::RecordingSample sample;
  while (true) {
    bool idle = true;
    while (events_.pop(event)) {
      idle = false;
      handle(event);
    }
    // Traces are written with their trial's outcome; demonstrations end with their last sample.
    while (recording_.pop(sample)) {
      idle = false;
      recorded_.push_back(sample);
      if (sample.last && settings_.trial.recording) write_recording(sample.trial, 0);
    }
    if (idle) {
      if (fri_done_ && events_.empty() && recording_.empty()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

v1::TrialBegin Agent::begin_of(const control::TrialEvent& e, const std::string& id) const {
  const v1::AgentConfig& c = settings_.config;
  v1::TrialBegin b;
  b.set_trial_id(id);
  b.set_robot_id(c.robot_id());
  b.set_campaign(e.campaign);
  b.set_trial(static_cast<std::uint32_t>(e.trial));
  for (int i = 0; i < 4; ++i) b.add_start_pose(e.start_pose[i]);
  b.set_started_at(unix_seconds());
  b.set_skill_id(settings_.skill_id);
  b.set_planner(settings_.planner_name);
  *b.mutable_options() = c.plan();
  b.set_agent_version(SEEK_VERSION);
  b.set_label(c.label());
  return b;
}

void Agent::handle(const AgentEvent& event) {
  const v1::AgentConfig& c = settings_.config;
  const control::TrialEvent& e = event.trial;
  if (event.kind == AgentEvent::Kind::kNoRealtimePriority) {
    spdlog::warn(
        "the FRI thread runs without some of its real-time setup ({}): run as root or with "
        "CAP_SYS_NICE and CAP_IPC_LOCK, and give --fri-cpu a core that exists",
        event.problem.data());
    return;
  }
  const std::string id = records::trial_id(c.robot_id(), e.campaign, e.trial);
  v1::JournalEntry entry;
  if (e.kind == control::TrialEvent::Kind::kBegin) {
    *entry.mutable_begin() = open_trial_ = begin_of(e, id);
    journal_->append(entry);
    spdlog::info("trial {}: started at ({:.1f}, {:.1f}) mm", id, 1000 * e.start_pose[0],
                 1000 * e.start_pose[1]);
    return;
  }
  // The outcome repeats what its begin said (a trial given up before it began has none yet).
  v1::TrialRecord* r = entry.mutable_outcome();
  *r = record_of(open_trial_.trial_id() == id ? open_trial_ : begin_of(e, id));
  for (int i = 0; i < std::min(e.plans, control::kMaxPlansPerTrial); ++i) {
    if (e.plan_ids[static_cast<std::size_t>(i)][0])
      r->add_plan_ids(e.plan_ids[static_cast<std::size_t>(i)].data());
  }
  r->mutable_options()->set_seed(e.seed);
  r->set_seed(e.seed);
  r->set_success(e.outcome == fri::TrialOutcome::kSuccess);
  r->set_outcome(fri::to_string(e.outcome));
  r->set_time_to_success(e.time_to_success);
  r->set_duration(e.duration);
  r->set_path_covered(e.path_covered);
  r->set_max_force(e.max_force);
  r->set_contact_height(e.contact_height);
  r->set_plans(static_cast<std::uint32_t>(e.plans));
  if (e.skill_id[0]) r->set_skill_id(e.skill_id.data());  // the version its plans came from
  if (e.found && plans_) {
    for (double v : plans_->motion_coordinates(e.found_position)) r->add_found_position(v);
  }
  r->set_plan_progress(e.plan_time);
  r->set_skill_family(c.skill_family());
  if (plans_) {
    for (v1::SkillRefusal& refusal : plans_->skill_refusals(e.trial))
      *r->add_skill_refusals() = std::move(refusal);
  }
  if (e.tared)
    for (double v : e.tare) r->add_tare(v);
  if (e.refusal.plan >= 0) {
    v1::PlanRefusal* refused = r->mutable_plan_refusal();
    refused->set_plan(static_cast<std::uint32_t>(e.refusal.plan));
    refused->set_waypoint(static_cast<std::uint32_t>(e.refusal.waypoint));
    refused->set_limit(control::config_key(e.refusal.limit));
    refused->set_value(e.refusal.value);
    refused->set_bound(e.refusal.bound);
    const int joint = e.refusal.joint;
    if (joint >= 0) refused->set_joint(static_cast<std::uint32_t>(joint + 1));
    spdlog::warn(
        "trial {}: plan {} refused before it ran: waypoint {}{} at {:.4f} is past {} {:.4f}", id,
        e.refusal.plan, e.refusal.waypoint,
        joint >= 0 ? ", joint A" + std::to_string(joint + 1) : std::string(), e.refusal.value,
        control::config_key(e.refusal.limit), e.refusal.bound);
  }
  r->set_reflex_triggers(static_cast<std::uint32_t>(e.triggers));
  for (int i = 0; i < std::min(e.triggers, control::kMaxRecordedTriggers); ++i) {
    const control::ReflexTrigger& t = e.trigger[static_cast<std::size_t>(i)];
    v1::ReflexTrigger* out = r->add_triggers();
    out->set_time(t.time);
    out->set_depth(t.depth);
    out->set_seated(t.seated);
    for (double v : plans_ ? plans_->motion_coordinates(t.position) : std::vector<double>{})
      out->add_position(v);
  }
  v1::LoopTiming* timing = r->mutable_timing();
  timing->set_cycles(event.timing.cycles);
  timing->set_missed(event.timing.missed);
  timing->set_latency_p50_us(event.timing.p50_us);
  timing->set_latency_p99_us(event.timing.p99_us);
  timing->set_latency_p999_us(event.timing.p999_us);
  timing->set_latency_max_us(event.timing.max_us);
  timing->set_dropped(event.timing.dropped);
  timing->set_stale(event.timing.stale);
  if (e.controller_error != 0) {
    const auto fault = static_cast<fri::ControllerFault>(e.controller_error);
    r->set_controller_error(fri::is_known(fault)
                                ? std::string(fri::to_string(fault))
                                : "controller error " + std::to_string(e.controller_error));
  }
  r->set_finished_at(unix_seconds());
  journal_->append(entry);
  ++trials_finished_;
  if (telemetry_) {
    telemetry_->publish(*r);
    telemetry_->set_trials_done(trials_finished_);
  }
  if (settings_.trial.recording) {
    spdlog::info("trial {}: demonstration recorded ({:.1f} s)", id, e.duration);
    return;
  }
  spdlog::info(
      "trial {}: {}{} after {:.1f} s, {:.0f} mm covered, max force {:.1f} N, answer latency p99 "
      "{:.0f} us",
      id, fri::to_string(e.outcome),
      e.outcome == fri::TrialOutcome::kSuccess
          ? " in " + std::to_string(e.time_to_success).substr(0, 5) + " s"
          : "",
      e.duration, 1000 * e.path_covered, e.max_force, event.timing.p99_us);
  if (event.flight_record) write_flight_record(id);
  if (event.flight_record_refused)
    spdlog::warn("trial {}: no flight record: the last one was still being written", id);
  if (settings_.trial.trace) write_trace(id, e.trial);
}

void Agent::report_trace(const CpuTimes& after, const CpuTimes& before) const {
  try {
    trace_->write_csv(settings_.config.fri_trace());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
  const TraceSummary s = trace_->summary(cycle_->period());
  spdlog::info(
      "FRI trace of {} cycles in {} (period {:.1f} ms): wake-up after arrival p50 {:.0f} us, p99 "
      "{:.0f} us, p99.9 {:.0f} us, max {:.0f} us; answer p50 {:.0f} us, p99 {:.0f} us, p99.9 "
      "{:.0f} us, max {:.0f} us; largest gap between measurements {:.1f} ms ({} over two "
      "periods)",
      s.cycles, settings_.config.fri_trace(), cycle_->period() * 1000, s.wake_p50, s.wake_p99,
      s.wake_p999, s.wake_max, s.answer_p50, s.answer_p99, s.answer_p999, s.answer_max,
      s.gap_max / 1000, s.gaps_over_two_periods);
  spdlog::info(
      "FRI thread: {} migrations, {} involuntary and {} voluntary context switches, {} minor and "
      "{} major page faults; {} cycles took over half a period from arrival to answer, of them "
      "{} with an involuntary switch, {} with a migration, {} with a page fault; the machine "
      "lost {:.2f} s to the hypervisor (steal) and {:.2f} s to interrupts meanwhile",
      s.migrations, s.involuntary, s.voluntary, s.minor_faults, s.major_faults, s.slow,
      s.slow_switched, s.slow_migrated, s.slow_faulted, after.steal - before.steal,
      (after.irq + after.softirq) - (before.irq + before.softirq));
}

namespace {

// Flight records and traces share one CSV layout (seekctl plot trace reads both).
template <typename ForEach>
void write_cycles(const std::filesystem::path& file, ForEach&& for_each) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file);
  records::write_trace_header(out);
  for_each([&](const CycleRecord& r) {
    records::TraceRow row;
    row.t = r.time;
    for (int i = 0; i < 4; ++i) {
      row.pose[i] = r.pose[i];
      row.setpoint[i] = r.setpoint[i];
      row.wrench[i] = r.wrench[i];
      row.command[i] = r.command_wrench[i];
    }
    row.phase = control::to_string(static_cast<control::Phase>(r.phase));
    row.fri_state = r.fri_state;
    row.quality = r.quality;
    records::write_trace_row(out, row);
  });
  if (!out.flush()) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace

void Agent::write_flight_record(const std::string& id) {
  const std::filesystem::path file = std::filesystem::path(settings_.config.flight_recorder()) /
                                     records::trial_file_name("flight", id);
  const std::size_t cycles = flight_->frozen_size();
  try {
    write_cycles(file, [&](const auto& row) { flight_->read_frozen(row); });
    spdlog::warn("trial {}: flight record of the last {} cycles in {}", id, cycles, file.string());
  } catch (const std::exception& e) {
    spdlog::error("trial {}: {}", id, e.what());
  }
  flight_->release();
}

void Agent::write_trace(const std::string& id, int trial) {
  // Every sample of the trial was queued before its outcome.
  control::RecordingSample sample;
  while (recording_.pop(sample)) recorded_.push_back(sample);
  std::vector<CycleRecord> cycles;
  std::vector<control::RecordingSample> later;  // a next trial's first samples, if any
  for (const control::RecordingSample& s : recorded_) {
    if (s.trial != trial) {
      later.push_back(s);
      continue;
    }
    CycleRecord r{};
    r.time = s.time;
    for (int i = 0; i < 4; ++i) {
      r.pose[i] = static_cast<float>(s.pose[i]);
      r.setpoint[i] = static_cast<float>(s.setpoint[i]);
      r.wrench[i] = static_cast<float>(s.wrench[i]);
      r.command_wrench[i] = static_cast<float>(s.command_wrench[i]);
    }
    r.phase = static_cast<std::uint8_t>(s.phase);
    r.fri_state = static_cast<std::uint8_t>(fri::State::kCommand);
    r.quality = static_cast<std::uint8_t>(s.quality);
    cycles.push_back(r);
  }
  recorded_ = std::move(later);
  if (cycles.empty()) return;  // never in command mode
  const std::filesystem::path file = std::filesystem::path(settings_.config.trace_folder()) /
                                     records::trial_file_name("trace", id);
  try {
    write_cycles(file, [&](const auto& row) {
      for (const CycleRecord& r : cycles) row(r);
    });
  } catch (const std::exception& e) {
    spdlog::error("trial {}: {}", id, e.what());
  }
}

void Agent::write_recording(int trial, std::int32_t) {
  Demonstration demo;
  demo.channels = {Channel::kX,  Channel::kY,  Channel::kZ,  Channel::kRz,
                   Channel::kFx, Channel::kFy, Channel::kFz, Channel::kTz};
  demo.t.resize(static_cast<Eigen::Index>(recorded_.size()));
  demo.values.resize(static_cast<Eigen::Index>(recorded_.size()), 8);
  for (size_t i = 0; i < recorded_.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    demo.t[k] = recorded_[i].time;
    demo.values.row(k) << recorded_[i].pose.transpose(), recorded_[i].wrench.transpose();
  }
  recorded_.clear();
  const std::filesystem::path dir(settings_.config.record_demonstrations());
  std::filesystem::create_directories(dir);
  char name[64];
  std::snprintf(name, sizeof name, "%s_demo_%03d.csv", settings_.config.robot_id().c_str(), trial);
  if (demo.samples() < kMinDemonstrationSamples) {
    spdlog::warn("trial {}: only {} samples recorded; not written", trial, demo.samples());
    return;
  }
  std::ofstream(dir / name) << format_demonstration_csv(demo);
  spdlog::info("trial {}: demonstration of {:.1f} s written to {}", trial,
               demo.t[demo.samples() - 1], (dir / name).string());
}

}  // namespace seek::agent
