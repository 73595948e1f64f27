// A load generator for seek's fleet telemetry: N simulated agents in this process, each a real
// TelemetryPublisher with its own journal, publishing RobotState at the agents' rate (handed
// over at 1 kHz, as the FRI thread does) and an outcome every period. It waits until every
// outcome is acknowledged and reports what arrived: outcome acknowledgement latency (publish ->
// stored -> ack back), lost outcomes, and - given the aggregator's address and pid -
// the RobotState rate it took and its CPU. It measures; exit code 1 only if outcomes are missing.
//
//   build/bin/seek-aggregator --listen 127.0.0.1:50052 --dds-config deploy/cyclonedds/loopback.xml
//   & build/bin/fleet_load --agents 32 --state-rate 100 --seconds 30 --aggregator 127.0.0.1:50052
//       --aggregator-pid $! --dds-config deploy/cyclonedds/loopback.xml   (one line)

#include <grpcpp/create_channel.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "robot_agent/agent/telemetry_publisher.h"
#include "seek/v1/aggregator.grpc.pb.h"
#include "services/base/wall_clock.h"
#include "services/records/journal.h"
#include "services/telemetry/fleet_flags.h"

namespace {

using Clock = std::chrono::steady_clock;

// utime + stime of a process, s.
double cpu_seconds(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 2));
  std::string skip;
  for (int i = 0; i < 11; ++i) fields >> skip;  // state .. cmajflt
  double utime = 0, stime = 0;
  fields >> utime >> stime;
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

std::uint64_t states_received(seek::v1::Aggregator::Stub& stub, const std::string& prefix) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  seek::v1::ListRobotsReply reply;
  if (!stub.ListRobots(&context, {}, &reply).ok()) return 0;
  std::uint64_t n = 0;
  for (const auto& r : reply.robots()) {
    if (r.robot_id().rfind(prefix, 0) == 0) n += r.states_received();
  }
  return n;
}

}  // namespace

int run(int argc, char** argv);

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet_load: error: %s\n", e.what());
    return 2;
  }
}

int run(int argc, char** argv) {
  CLI::App app{
      "fleet_load: simulated seek-agents publishing telemetry to a fleet, and what seek-aggregator "
      "took.",
      "fleet_load"};
  int agents = 32, aggregator_pid = 0;
  double state_rate = 100, seconds = 30, outcome_period = 1.0, ack_timeout = 60;
  std::string folder = "fleet-load", aggregator, prefix = "load-" + std::to_string(getpid()) + "-";
  seek::telemetry::FleetSettings fleet;
  app.add_option("--agents", agents, "Simulated agents (one DDS publisher each)")
      ->capture_default_str();
  app.add_option("--state-rate", state_rate, "RobotState per agent per second (10-100)")
      ->capture_default_str();
  app.add_option("--seconds", seconds, "How long to publish")->capture_default_str();
  double warmup = 0;
  app.add_option("--warmup", warmup,
                 "s between joining the fleet and the first outcome, so that the figures are "
                 "of a fleet already joined")
      ->capture_default_str();
  app.add_option("--outcome-period", outcome_period, "s between one agent's outcomes")
      ->capture_default_str();
  app.add_option("--ack-timeout", ack_timeout, "s to wait for the last acknowledgements")
      ->capture_default_str();
  app.add_option("--folder", folder, "Where the agents' journals go (emptied first)")
      ->capture_default_str();
  app.add_option("--robot-prefix", prefix, "Robot ids are <prefix><n>")->capture_default_str();
  app.add_option("--aggregator", aggregator,
                 "seek-aggregator's gRPC address, to read what it took");
  app.add_option("--aggregator-pid", aggregator_pid, "seek-aggregator's pid, to measure its CPU");
  std::string members, claimed_robot, latency_file;
  bool forge_acks = false;
  app.add_option("--latencies", latency_file,
                 "Also write every acknowledgement latency (s), one per line, to this file (to "
                 "merge many fleet_load processes)");
  app.add_option("--members", members,
                 "Secure fleet: each simulated robot joins with DIR/<its robot id>, a member "
                 "folder of deploy/pki/seek-pki");
  app.add_option("--claim-robot-id", claimed_robot,
                 "Hostile: every outcome names this robot instead of its publisher (a secure "
                 "aggregator refuses them)");
  app.add_flag("--forge-acks", forge_acks,
               "Hostile: also acknowledge every outcome published as if it were the aggregator "
               "(a secure fleet's robots may not write acknowledgements)");
  seek::telemetry::add_fleet_flags(app, fleet);
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  if (!members.empty() && agents > 1) {
    // Cyclone 0.10: a second participant with another identity in the same process fails its
    // peers' permission check ("Subject name is invalid").
    std::fprintf(stderr,
                 "fleet_load: error: --members takes one agent per process (--agents 1); run "
                 "one fleet_load per robot (tests/bench/security_figures.sh does)\n");
    return 2;
  }

  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  std::mutex mutex;
  std::vector<double> latencies;
  const auto joined = Clock::now();  // the participants are created below
  std::optional<double> first_ack;   // s after `joined`
  std::vector<std::unique_ptr<seek::records::Journal>> journals;
  std::vector<std::unique_ptr<seek::agent::TelemetryPublisher>> publishers;
  for (int i = 0; i < agents; ++i) {
    seek::agent::TelemetrySettings s;
    s.fleet = fleet;
    s.robot_id = prefix + std::to_string(i);
    if (!members.empty()) s.fleet.credentials = members + "/" + s.robot_id;
    s.journal = folder + "/" + s.robot_id + ".journal";
    s.state_rate = state_rate;
    s.on_acknowledged = [&](const std::string&, double first_published) {
      std::lock_guard lock(mutex);
      latencies.push_back(seek::unix_seconds() - first_published);
      if (!first_ack) first_ack = std::chrono::duration<double>(Clock::now() - joined).count();
    };
    journals.push_back(std::make_unique<seek::records::Journal>(s.journal));
    publishers.push_back(std::make_unique<seek::agent::TelemetryPublisher>(s));
  }
  // The forger joins as the first robot (or, in a plain fleet, as nobody in particular).
  std::unique_ptr<seek::telemetry::Participant> forger;
  std::unique_ptr<seek::telemetry::Writer<seek_telemetry_OutcomeAck>> forged_acks;
  if (forge_acks) {
    seek::telemetry::FleetSettings as_robot = fleet;
    if (!members.empty()) as_robot.credentials = members + "/" + prefix + "0";
    forger = std::make_unique<seek::telemetry::Participant>(as_robot);
    forged_acks = std::make_unique<seek::telemetry::Writer<seek_telemetry_OutcomeAck>>(*forger);
  }
  std::unique_ptr<seek::v1::Aggregator::Stub> stub;
  if (!aggregator.empty()) {
    stub = seek::v1::Aggregator::NewStub(
        grpc::CreateChannel(aggregator, grpc::InsecureChannelCredentials()));
  }
  std::printf(
      "fleet_load: %d agents, RobotState at %.0f Hz, an outcome per agent every %.2f s, for %.0f "
      "s\n",
      agents, state_rate, outcome_period, seconds);

  std::this_thread::sleep_for(std::chrono::duration<double>(warmup));
  const std::uint64_t states_before = stub ? states_received(*stub, prefix) : 0;
  const double cpu_before = aggregator_pid ? cpu_seconds(aggregator_pid) : 0;
  const auto start = Clock::now();
  const auto end = start + std::chrono::duration<double>(seconds);
  std::atomic<bool> done{false};
  // The FRI threads' side: a fresh state every millisecond for every agent.
  std::thread fri([&] {
    seek::agent::StateSnapshot snapshot;
    snapshot.fri_state = 2;
    snapshot.quality = 3;
    auto next = Clock::now();
    while (!done) {
      snapshot.time += 0.001;
      ++snapshot.cycles;
      snapshot.pose[0] = 0.01 * std::sin(snapshot.time);
      for (auto& p : publishers) p->state().publish(snapshot);
      next += std::chrono::milliseconds(1);
      std::this_thread::sleep_until(next);
    }
  });
  int published = 0;
  auto next_outcome = start;
  for (int round = 1; Clock::now() < end; ++round) {
    std::this_thread::sleep_until(next_outcome);
    for (int i = 0; i < agents; ++i) {
      seek::v1::JournalEntry e;
      seek::v1::TrialRecord* r = e.mutable_outcome();
      r->set_robot_id(claimed_robot.empty() ? prefix + std::to_string(i) : claimed_robot);
      r->set_trial_id(seek::records::trial_id(r->robot_id(), 1, round));
      r->set_campaign(1);
      r->set_trial(static_cast<std::uint32_t>(round));
      r->set_planner("tshix");
      r->mutable_options()->mutable_tshix()->set_samples(300);
      r->set_success(round % 4 != 0);
      r->set_outcome(r->success() ? "success" : "plan exhausted");
      r->set_time_to_success(r->success() ? 5.0 + round % 7 : 0);
      // As the reflex reports: a success every other round after a trigger that did not seat.
      if (r->success()) {
        r->set_reflex_triggers(static_cast<std::uint32_t>(1 + round % 2));
        for (std::uint32_t k = 0; k < r->reflex_triggers(); ++k)
          r->add_triggers()->set_seated(k + 1 == r->reflex_triggers());
      }
      r->set_finished_at(seek::unix_seconds());
      r->set_label("fleet_load");
      journals[static_cast<std::size_t>(i)]->append(e);  // fsynced, as the agent does
      publishers[static_cast<std::size_t>(i)]->publish(*r);
      if (forged_acks) {
        seek_telemetry_OutcomeAck ack{};
        ack.trial_id = seek::telemetry::sample_string(r->trial_id());
        ack.aggregator_id = seek::telemetry::sample_string("fleet_load --forge-acks");
        forged_acks->write(ack);
      }
      ++published;
    }
    next_outcome +=
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(outcome_period));
  }
  const double publish_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  const double cpu_after = aggregator_pid ? cpu_seconds(aggregator_pid) : 0;
  const std::uint64_t states_after = stub ? states_received(*stub, prefix) : 0;
  done = true;
  fri.join();

  const auto ack_end = Clock::now() + std::chrono::duration<double>(ack_timeout);
  std::size_t unacknowledged = 0;
  do {
    unacknowledged = 0;
    for (auto& p : publishers) unacknowledged += p->unacknowledged();
    if (unacknowledged > 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  } while (unacknowledged > 0 && Clock::now() < ack_end);

  std::printf("outcomes: %d published, %zu acknowledged, %zu missing\n", published,
              static_cast<std::size_t>(published) - unacknowledged, unacknowledged);
  {
    std::lock_guard lock(mutex);
    std::printf(
        "acknowledgement latency (publish -> store -> ack): p50 %.1f ms, p99 %.1f ms, max %.1f "
        "ms\n",
        1000 * percentile(latencies, 0.5), 1000 * percentile(latencies, 0.99),
        1000 * percentile(latencies, 1.0));
    if (first_ack && warmup == 0) {
      std::printf("first acknowledgement: %.1f ms after joining the fleet\n", 1000 * *first_ack);
    }
    if (!latency_file.empty()) {
      std::ofstream out(latency_file);
      for (double latency : latencies) out << latency << '\n';
    }
  }
  if (stub) {
    const double offered = agents * state_rate * publish_seconds;
    const double delivered = static_cast<double>(states_after - states_before);
    std::printf("RobotState taken by seek-aggregator: %.0f/s of %.0f/s offered (%.1f%%)\n",
                delivered / publish_seconds, offered / publish_seconds, 100 * delivered / offered);
  }
  if (aggregator_pid) {
    std::printf("seek-aggregator CPU: %.1f%% of one core\n",
                100 * (cpu_after - cpu_before) / publish_seconds);
  }
  publishers.clear();
  return unacknowledged == 0 ? 0 : 1;
}
