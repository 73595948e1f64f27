// seek-agent: the FRI remote that runs search plans on the robot (or seek-sim) and records every
// trial.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include "robot_agent/agent/config.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/base/planner_names.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"
#include "services/telemetry/fleet_flags.h"

namespace {

seek::agent::Agent* running = nullptr;
void on_signal(int) {
  if (running) running->stop();
}

// The command line: each flag, when given, overrides its configuration field.
struct AgentFlags {
  std::string config_path, log_level = "info";
  std::string robot_id, fri_listen, planner, skill, journal, flight_recorder, record, planner_type,
      trace, plan_folder, label;
  int samples = 0, match_samples = 0, max_trials = -1, max_continuations = -1;
  long long seed = -1;
  bool no_feed_forward = false, no_reflex = false, realtime = false, constant_stiffness = false,
       walk_unconfined = false, reuse_last_plan = false, fri_busy_poll = false;
  double planner_timeout = 0, planner_patience = 0, chamfer = 0, sweep_width = 0, state_rate = 0;
  std::string planner_tls_ca, planner_tls_cert, planner_tls_key;
  seek::telemetry::FleetSettings fleet = [] {
    seek::telemetry::FleetSettings off;
    off.fleet.clear();  // no fleet unless one is named
    return off;
  }();
  std::optional<double> ack_wait;
  unsigned fri_spin_us = 0, fri_wake_early = 0;
  int fri_cpu = -1;
  std::string fri_trace, skill_family, skill_registry, continuation, catch_map;
};

// Who the robot is, and where its controller and planner are.
void add_connection_options(CLI::App& app, AgentFlags& f) {
  app.add_option("-c,--config", f.config_path,
                 "Configuration file (JSON of seek.v1.AgentConfig, proto/seek/v1/agent.proto)");
  app.add_option("--robot-id", f.robot_id, "Names this robot in every record");
  app.add_option("--label", f.label,
                 "Free text on every record (an experiment's name); seekctl stats --by label");
  app.add_option("--fri-listen", f.fri_listen,
                 "HOST:PORT of the FRI remote (default 127.0.0.1:49938)");
  app.add_option("--planner", f.planner,
                 "seek-planner HOST:PORT, several replicas joined by commas (called in turn; a "
                 "failed call goes to the next), or a gRPC target such as dns:///planner:50051 "
                 "resolving to several (balanced round robin); default: plan in-process");
  app.add_option("--planner-timeout", f.planner_timeout, "s per PlanSearch call (default 10)")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--planner-patience", f.planner_patience,
                 "s of retries over every replica before a trial is given up (default 60)")
      ->check(CLI::Range(0.01, 86400.0));
  app.add_flag("--reuse-last-plan", f.reuse_last_plan,
               "When no planner replica answers within the patience, run the last first plan "
               "again instead of giving the trial up");
  app.add_option("--planner-tls-ca", f.planner_tls_ca,
                 "Talk TLS to seek-planner, trusting this CA certificate (PEM)");
  app.add_option("--planner-tls-cert", f.planner_tls_cert,
                 "Client certificate (PEM) for mTLS to seek-planner");
  app.add_option("--planner-tls-key", f.planner_tls_key,
                 "Client private key (PEM) for mTLS to seek-planner");
}

// How each trial plans and runs.
void add_plan_options(CLI::App& app, AgentFlags& f) {
  app.add_option("--skill", f.skill, "Skill JSON to plan with");
  app.add_option("--planner-type", f.planner_type,
                 seek::planner_summary_list() + " (overrides the file's plan)")
      ->check(CLI::IsMember(seek::planner_names()));
  app.add_option("--samples", f.samples, "TSHIX samples per plan");
  app.add_option(
      "--match-samples", f.match_samples,
      "Ergodic and random-walk plans as long as a TSHIX plan of this many samples (default 300)");
  app.add_flag("--walk-unconfined", f.walk_unconfined,
               "Random-walk plans not held inside the skill's region (a searcher without "
               "demonstrations)");
  app.add_option("--seed", f.seed, "Base of the per-trial seeds");
  app.add_flag("--no-feed-forward", f.no_feed_forward,
               "No superposed wrench (the paper's controller analysis)");
  app.add_option("--sweep-width", f.sweep_width,
                 "m: twice the catch radius at the plans' speed; coverage, TSHIX at_sweep_width "
                 "and optimal-effort ergodic plans need it, every plan then forecasts P(found).\n"
                 "With no planner named (--planner-type, the config's plan), the plans are "
                 "coverage at this width");
  app.add_flag("--no-reflex", f.no_reflex,
               "Run every plan to its end without the hole-found reflex (the paper's robot; "
               "config reflex.disabled)");
  app.add_option("--chamfer", f.chamfer,
                 "m, the hole's edge chamfer: the reflex triggers 0.4 of it below the surface "
                 "(default 0.0005, h9-d9)");
  app.add_flag("--constant-stiffness", f.constant_stiffness,
               "The same planar stiffness in every direction");
}

// Where the trials are written, and the fleet they are published to.
void add_record_options(CLI::App& app, AgentFlags& f) {
  app.add_option("--journal", f.journal, "Outcome journal file (default seek-agent.journal)");
  app.add_option("--flight-recorder", f.flight_recorder,
                 "Folder for flight records of aborted trials");
  app.add_option("--trace", f.trace,
                 "Folder for a CSV trace of every trial (pose, setpoint, wrenches at 100 Hz)");
  app.add_option("--keep-plans", f.plan_folder,
                 "Folder to keep every plan run in, as <plan id>.json");
  app.add_option("--max-continuations", f.max_continuations,
                 "Further plans from where one ran out without success (default 2; the paper: 0)");
  app.add_option("--max-trials", f.max_trials,
                 "Stop after this many trials (0: until the program stops)");
  app.add_option("--record", f.record,
                 "Recording mode: zero stiffness, write demonstrations into this folder");
  seek::telemetry::add_fleet_flags(
      app, f.fleet,
      "Publish outcomes, state and status to this fleet (seek-aggregator's --fleet); "
      "off without one");
  app.add_option("--state-rate", f.state_rate, "RobotState samples per second, 10-100 (default 50)")
      ->group("Fleet telemetry (Cyclone DDS)");
  app.add_option("--ack-wait", f.ack_wait,
                 "s to wait at a clean stop for the aggregator to acknowledge what is pending,\n"
                 "0-600 (default 2); what is left is published again at the next start")
      ->group("Fleet telemetry (Cyclone DDS)");
}

// The FRI thread, fleet learning and the log.
void add_fri_options(CLI::App& app, AgentFlags& f) {
  app.add_flag("--realtime-priority", f.realtime,
               "SCHED_FIFO and locked memory for the FRI thread");
  app.add_option("--fri-spin", f.fri_spin_us,
                 "us to poll for the next measurement before sleeping, 0-500: for a simulator in "
                 "lockstep (default 0)")
      ->check(CLI::Range(0u, 500u));
  app.add_option("--fri-trace", f.fri_trace,
                 "Trace every FRI cycle into this CSV (arrival, wake-up, answer, core, context "
                 "switches, page faults) and log where the time went; adds one getrusage per "
                 "cycle");
  app.add_flag("--fri-busy-poll", f.fri_busy_poll,
               "Poll for each measurement without sleeping (a whole core for the FRI thread). "
               "With SCHED_FIFO the kernel throttles a thread that never sleeps (50 ms of every "
               "second by default): on a 2-core machine that ends trials; prefer --fri-wake-early");
  app.add_option("--fri-wake-early", f.fri_wake_early,
                 "Timed receive: sleep until this many us before the next measurement is due, "
                 "then poll for it (0: sleep until it comes)")
      ->check(CLI::Range(0u, 5000u));
  app.add_option("--fri-cpu", f.fri_cpu,
                 "With --realtime-priority: pin the FRI thread to this core (0-based; unpinned "
                 "by default)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--skill-family", f.skill_family,
                 "Follow this skill family: before each trial, its newest version from the "
                 "registry (--skill, if given, is the version to start with)")
      ->group("Fleet learning");
  app.add_option("--skill-registry", f.skill_registry,
                 "HOST:PORT of the seek-aggregator that keeps the family's versions")
      ->group("Fleet learning");
  app.add_option("--continuation", f.continuation,
                 "repeat: a continuation plans the skill's distribution again (default); bayes: "
                 "the posterior after not finding the hole along the plans so far")
      ->check(CLI::IsMember({"repeat", "bayes"}))
      ->group("Fleet learning");
  app.add_option("--catch-map", f.catch_map,
                 "seek-sim --catch-map CSV: the detection probability for bayes continuations")
      ->group("Fleet learning");
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
}

// The flags given, over the configuration file's values.
void apply_flags(const AgentFlags& f, seek::v1::AgentConfig& config) {
  if (!f.robot_id.empty()) config.set_robot_id(f.robot_id);
  if (!f.label.empty()) config.set_label(f.label);
  if (!f.fri_listen.empty()) config.set_fri_listen(f.fri_listen);
  if (!f.planner.empty()) config.set_planner(f.planner == "in-process" ? "" : f.planner);
  if (f.reuse_last_plan) config.set_reuse_last_plan(true);
  if (f.planner_timeout > 0) config.set_planner_timeout(f.planner_timeout);
  if (f.planner_patience > 0) config.set_planner_patience(f.planner_patience);
  if (!f.planner_tls_ca.empty()) config.mutable_planner_tls()->set_ca(f.planner_tls_ca);
  if (!f.planner_tls_cert.empty()) config.mutable_planner_tls()->set_cert(f.planner_tls_cert);
  if (!f.planner_tls_key.empty()) config.mutable_planner_tls()->set_key(f.planner_tls_key);
  if (!f.skill.empty()) config.set_skill(f.skill);
  if (!f.journal.empty()) config.set_journal(f.journal);
  if (!f.flight_recorder.empty()) config.set_flight_recorder(f.flight_recorder);
  if (!f.record.empty()) config.set_record_demonstrations(f.record);
  if (!f.trace.empty()) config.set_trace_folder(f.trace);
  if (!f.plan_folder.empty()) config.set_plan_folder(f.plan_folder);
  if (f.max_trials >= 0) config.set_max_trials(static_cast<std::uint32_t>(f.max_trials));
  if (f.max_continuations >= 0) {
    config.mutable_trial()->set_max_continuations(static_cast<std::uint32_t>(f.max_continuations));
  }
  if (f.seed >= 0) config.set_seed(static_cast<std::uint64_t>(f.seed));
  if (!f.fleet.fleet.empty()) config.mutable_telemetry()->set_fleet(f.fleet.fleet);
  if (f.fleet.domain != 0) config.mutable_telemetry()->set_domain(f.fleet.domain);
  if (!f.fleet.config.empty()) config.mutable_telemetry()->set_dds_config(f.fleet.config);
  if (!f.fleet.credentials.empty())
    config.mutable_telemetry()->set_credentials(f.fleet.credentials);
  if (f.state_rate != 0) config.mutable_telemetry()->set_state_rate(f.state_rate);
  if (f.ack_wait) config.mutable_telemetry()->set_ack_wait(*f.ack_wait);
  if (f.realtime) config.set_realtime_priority(true);
  if (f.fri_spin_us > 0) config.set_fri_spin_us(f.fri_spin_us);
  if (f.fri_cpu >= 0) config.set_fri_cpu(f.fri_cpu);
  if (!f.fri_trace.empty()) config.set_fri_trace(f.fri_trace);
  if (f.fri_busy_poll) config.set_fri_busy_poll(true);
  if (f.fri_wake_early > 0) config.set_fri_wake_early_us(f.fri_wake_early);
  if (f.constant_stiffness) config.mutable_controller()->set_motion_aligned_stiffness(false);
  if (f.no_reflex) config.mutable_reflex()->set_disabled(true);
  if (f.chamfer != 0) config.mutable_reflex()->set_chamfer(f.chamfer);
  if (f.no_feed_forward) config.mutable_plan()->set_without_feed_forward(true);
  if (!f.skill_family.empty()) config.set_skill_family(f.skill_family);
  if (!f.skill_registry.empty()) config.set_skill_registry(f.skill_registry);
  if (!f.continuation.empty()) config.set_continuation(f.continuation);
  if (!f.catch_map.empty()) config.set_catch_map(f.catch_map);
}

// The planner flags, each checked against the planner it applies to.
void apply_plan_flags(const AgentFlags& f, seek::v1::AgentConfig& config) {
  if (const auto kind = seek::planner_kind(f.planner_type))
    seek::convert::select_planner(*kind, config.mutable_plan());
  if (f.samples > 0) {
    if (config.plan().planner_case() != seek::v1::PlanOptions::kTshix &&
        config.plan().planner_case() != seek::v1::PlanOptions::PLANNER_NOT_SET) {
      throw seek::InputError("--samples",
                             "applies to TSHIX plans; for ergodic and random-walk plans give "
                             "--match-samples (their length)");
    }
    config.mutable_plan()->mutable_tshix()->set_samples(static_cast<std::uint32_t>(f.samples));
  }
  if (f.match_samples > 0) {
    auto* plan = config.mutable_plan();
    if (!plan->has_ergodic() && !plan->has_random_walk()) {
      throw seek::InputError(
          "--match-samples",
          "applies to ergodic and random-walk plans; TSHIX plans take --samples");
    }
    if (plan->has_ergodic())
      plan->mutable_ergodic()->set_match_samples(static_cast<std::uint32_t>(f.match_samples));
    if (plan->has_random_walk()) {
      plan->mutable_random_walk()->set_match_samples(static_cast<std::uint32_t>(f.match_samples));
    }
  }
  if (f.sweep_width != 0) config.mutable_plan()->set_sweep_width(f.sweep_width);
  if (f.walk_unconfined) {
    if (!config.plan().has_random_walk()) {
      throw seek::InputError("--walk-unconfined", "applies to random-walk plans only");
    }
    config.mutable_plan()->mutable_random_walk()->set_unconfined(true);
  }
}

// Following a family without a starting version: the registry's newest, before anything.
std::optional<seek::v1::Skill> registered_skill(const seek::v1::AgentConfig& config) {
  if (config.skill_family().empty() || !config.skill().empty() ||
      !config.record_demonstrations().empty())
    return std::nullopt;
  if (config.skill_registry().empty()) seek::agent::settle(config, nullptr);  // says why
  const auto& t = config.registry_tls();
  auto registry = seek::v1::Aggregator::NewStub(
      seek::rpc::open_client_channel(config.skill_registry(), {t.ca(), t.cert(), t.key()}));
  return seek::agent::fetch_skill_version(
      *registry, config.skill_family(),
      config.planner_timeout() > 0 ? config.planner_timeout() : 10);
}

// Where the trials' plans come from (none in recording mode).
std::unique_ptr<seek::agent::PlanClient> plan_client(const seek::agent::AgentSettings& settings,
                                                     const seek::learn::Skill& loaded) {
  if (settings.trial.recording) return nullptr;
  seek::agent::PlanClientOptions options;
  options.address = settings.config.planner();
  options.timeout = settings.config.planner_timeout();
  options.tls = {settings.config.planner_tls().ca(), settings.config.planner_tls().cert(),
                 settings.config.planner_tls().key()};
  options.patience = settings.config.planner_patience();
  options.reuse_last_plan = settings.config.reuse_last_plan();
  options.skill_message = seek::convert::to_proto(loaded);
  options.skill = loaded;
  options.options = settings.config.plan();
  options.seed = settings.config.seed();
  options.robot_id = settings.config.robot_id();
  options.plan_folder = settings.config.plan_folder();
  options.skill_family = settings.config.skill_family();
  options.registry = settings.config.skill_registry();
  const auto& t = settings.config.registry_tls();
  options.registry_tls = {t.ca(), t.cert(), t.key()};
  if (settings.config.continuation() == "bayes") {
    const std::string& file = settings.config.catch_map();
    options.bayes_detection = seek::plan::DetectionModel::from_catch_map(
        seek::read_text_file(file), file, settings.controller.pressing_force,
        settings.controller.stiffness_perpendicular, settings.controller.feed_forward);
    // The skill must suit it (translations only): found out now, not at the first trial.
    (void)seek::plan::non_detection_posterior(loaded, loaded.exploration.mixture, {},
                                              *options.bayes_detection);
  }
  return std::make_unique<seek::agent::PlanClient>(std::move(options));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seek-agent: the FRI remote beside a KUKA LWR4+ (or seek-sim). It asks seek-planner for a "
      "plan per\n"
      "trial, runs it in the 1 kHz Cartesian impedance loop with the plan's feed-forward wrenches, "
      "detects\n"
      "success, aborts safely, and journals every trial. Flags override the configuration file.",
      "seek-agent"};
  AgentFlags flags;
  add_connection_options(app, flags);
  add_plan_options(app, flags);
  add_record_options(app, flags);
  add_fri_options(app, flags);
  app.footer("Exit codes: 0 done, 2 bad configuration, 1 a failure at run time.");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(flags.log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");

  std::unique_ptr<seek::agent::Agent> agent;
  try {
    seek::v1::AgentConfig config;
    if (!flags.config_path.empty()) config = seek::agent::read_config(flags.config_path);
    apply_flags(flags, config);
    apply_plan_flags(flags, config);
    const std::optional<seek::v1::Skill> registered = registered_skill(config);
    seek::learn::Skill loaded;
    seek::agent::AgentSettings settings =
        seek::agent::settle(config, &loaded, registered ? &*registered : nullptr);
    std::unique_ptr<seek::agent::PlanClient> plans = plan_client(settings, loaded);
    agent = std::make_unique<seek::agent::Agent>(std::move(settings));
    agent->set_plan_client(std::move(plans));
  } catch (const seek::InputError& e) {
    std::fprintf(stderr, "seek-agent: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "seek-agent: error: %s\n", e.what());
    return 1;
  }
  running = agent.get();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  return agent->run();
}
