// seek-agent: the FRI remote that runs search plans on the robot (or seek-sim) and records every
// trial.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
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
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "seek-agent: the FRI remote beside a KUKA LWR4+ (or seek-sim). It asks seek-planner for a "
      "plan per\n"
      "trial, runs it in the 1 kHz Cartesian impedance loop with the plan's feed-forward wrenches, "
      "detects\n"
      "success, aborts safely, and journals every trial. Flags override the configuration file.",
      "seek-agent"};
  std::string config_path, log_level = "info";
  seek::v1::AgentConfig overrides;
  std::string robot_id, fri_listen, planner, skill, journal, flight_recorder, record, planner_type,
      trace, plan_folder, label;
  int samples = 0, match_samples = 0, max_trials = -1, max_continuations = -1;
  long long seed = -1;
  bool no_feed_forward = false, no_reflex = false, realtime = false, constant_stiffness = false,
       walk_unconfined = false;
  app.add_option("-c,--config", config_path,
                 "Configuration file (JSON of seek.v1.AgentConfig, proto/seek/v1/agent.proto)");
  app.add_option("--robot-id", robot_id, "Names this robot in every record");
  app.add_option("--label", label,
                 "Free text on every record (an experiment's name); seekctl stats --by label");
  app.add_option("--fri-listen", fri_listen,
                 "HOST:PORT of the FRI remote (default 127.0.0.1:49938)");
  app.add_option("--planner", planner,
                 "seek-planner HOST:PORT, several replicas joined by commas (called in turn; a "
                 "failed call goes to the next), or a gRPC target such as dns:///planner:50051 "
                 "resolving to several (balanced round robin); default: plan in-process");
  double planner_timeout = 0, planner_patience = 0, chamfer = 0, sweep_width = 0;
  app.add_option("--planner-timeout", planner_timeout, "s per PlanSearch call (default 10)")
      ->check(CLI::Range(0.01, 3600.0));
  app.add_option("--planner-patience", planner_patience,
                 "s of retries over every replica before a trial is given up (default 60)")
      ->check(CLI::Range(0.01, 86400.0));
  bool reuse_last_plan = false;
  app.add_flag("--reuse-last-plan", reuse_last_plan,
               "When no planner replica answers within the patience, run the last first plan "
               "again instead of giving the trial up");
  std::string planner_tls_ca, planner_tls_cert, planner_tls_key;
  app.add_option("--planner-tls-ca", planner_tls_ca,
                 "Talk TLS to seek-planner, trusting this CA certificate (PEM)");
  app.add_option("--planner-tls-cert", planner_tls_cert,
                 "Client certificate (PEM) for mTLS to seek-planner");
  app.add_option("--planner-tls-key", planner_tls_key,
                 "Client private key (PEM) for mTLS to seek-planner");
  app.add_option("--skill", skill, "Skill JSON to plan with");
  app.add_option("--planner-type", planner_type,
                 seek::planner_summary_list() + " (overrides the file's plan)")
      ->check(CLI::IsMember(seek::planner_names()));
  app.add_option("--samples", samples, "TSHIX samples per plan");
  app.add_option(
      "--match-samples", match_samples,
      "Ergodic and random-walk plans as long as a TSHIX plan of this many samples (default 300)");
  app.add_flag("--walk-unconfined", walk_unconfined,
               "Random-walk plans not held inside the skill's region (a searcher without "
               "demonstrations)");
  app.add_option("--seed", seed, "Base of the per-trial seeds");
  app.add_flag("--no-feed-forward", no_feed_forward,
               "No superposed wrench (the paper's controller analysis)");
  app.add_option("--sweep-width", sweep_width,
                 "m: twice the catch radius at the plans' speed; coverage, TSHIX at_sweep_width "
                 "and optimal-effort ergodic plans need it, every plan then forecasts P(found).\n"
                 "With no planner named (--planner-type, the config's plan), the plans are "
                 "coverage at this width");
  app.add_flag("--no-reflex", no_reflex,
               "Run every plan to its end without the hole-found reflex (the paper's robot; "
               "config reflex.disabled)");
  app.add_option("--chamfer", chamfer,
                 "m, the hole's edge chamfer: the reflex triggers 0.4 of it below the surface "
                 "(default 0.0005, h9-d9)");
  app.add_flag("--constant-stiffness", constant_stiffness,
               "The same planar stiffness in every direction");
  app.add_option("--journal", journal, "Outcome journal file (default seek-agent.journal)");
  app.add_option("--flight-recorder", flight_recorder,
                 "Folder for flight records of aborted trials");
  app.add_option("--trace", trace,
                 "Folder for a CSV trace of every trial (pose, setpoint, wrenches at 100 Hz)");
  app.add_option("--keep-plans", plan_folder,
                 "Folder to keep every plan run in, as <plan id>.json");
  app.add_option("--max-continuations", max_continuations,
                 "Further plans from where one ran out without success (default 2; the paper: 0)");
  app.add_option("--max-trials", max_trials,
                 "Stop after this many trials (0: until the program stops)");
  app.add_option("--record", record,
                 "Recording mode: zero stiffness, write demonstrations into this folder");
  seek::telemetry::FleetSettings fleet;
  fleet.fleet.clear();
  double state_rate = 0;
  seek::telemetry::add_fleet_flags(
      app, fleet,
      "Publish outcomes, state and status to this fleet (seek-aggregator's --fleet); "
      "off without one");
  app.add_option("--state-rate", state_rate, "RobotState samples per second, 10-100 (default 50)")
      ->group("Fleet telemetry (Cyclone DDS)");
  std::optional<double> ack_wait;
  app.add_option("--ack-wait", ack_wait,
                 "s to wait at a clean stop for the aggregator to acknowledge what is pending,\n"
                 "0-600 (default 2); what is left is published again at the next start")
      ->group("Fleet telemetry (Cyclone DDS)");
  app.add_flag("--realtime-priority", realtime, "SCHED_FIFO and locked memory for the FRI thread");
  unsigned fri_spin_us = 0;
  app.add_option("--fri-spin", fri_spin_us,
                 "us to poll for the next measurement before sleeping, 0-500: for a simulator in "
                 "lockstep (default 0)")
      ->check(CLI::Range(0u, 500u));
  std::string fri_trace;
  bool fri_busy_poll = false;
  app.add_option("--fri-trace", fri_trace,
                 "Trace every FRI cycle into this CSV (arrival, wake-up, answer, core, context "
                 "switches, page faults) and log where the time went; adds one getrusage per "
                 "cycle");
  app.add_flag("--fri-busy-poll", fri_busy_poll,
               "Poll for each measurement without sleeping (a whole core for the FRI thread). "
               "With SCHED_FIFO the kernel throttles a thread that never sleeps (50 ms of every "
               "second by default): on a 2-core machine that ends trials; prefer --fri-wake-early");
  unsigned fri_wake_early = 0;
  app.add_option("--fri-wake-early", fri_wake_early,
                 "Timed receive: sleep until this many us before the next measurement is due, "
                 "then poll for it (0: sleep until it comes)")
      ->check(CLI::Range(0u, 5000u));
  int fri_cpu = -1;
  app.add_option("--fri-cpu", fri_cpu,
                 "With --realtime-priority: pin the FRI thread to this core (0-based; unpinned "
                 "by default)")
      ->check(CLI::NonNegativeNumber);
  std::string skill_family, skill_registry, continuation, catch_map;
  app.add_option("--skill-family", skill_family,
                 "Follow this skill family: before each trial, its newest version from the "
                 "registry (--skill, if given, is the version to start with)")
      ->group("Fleet learning");
  app.add_option("--skill-registry", skill_registry,
                 "HOST:PORT of the seek-aggregator that keeps the family's versions")
      ->group("Fleet learning");
  app.add_option("--continuation", continuation,
                 "repeat: a continuation plans the skill's distribution again (default); bayes: "
                 "the posterior after not finding the hole along the plans so far")
      ->check(CLI::IsMember({"repeat", "bayes"}))
      ->group("Fleet learning");
  app.add_option("--catch-map", catch_map,
                 "seek-sim --catch-map CSV: the detection probability for bayes continuations")
      ->group("Fleet learning");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.footer("Exit codes: 0 done, 2 bad configuration, 1 a failure at run time.");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%e %l %v");

  std::unique_ptr<seek::agent::Agent> agent;
  try {
    seek::v1::AgentConfig config;
    if (!config_path.empty()) config = seek::agent::read_config(config_path);
    if (!robot_id.empty()) config.set_robot_id(robot_id);
    if (!label.empty()) config.set_label(label);
    if (!fri_listen.empty()) config.set_fri_listen(fri_listen);
    if (!planner.empty()) config.set_planner(planner == "in-process" ? "" : planner);
    if (reuse_last_plan) config.set_reuse_last_plan(true);
    if (planner_timeout > 0) config.set_planner_timeout(planner_timeout);
    if (planner_patience > 0) config.set_planner_patience(planner_patience);
    if (!planner_tls_ca.empty()) config.mutable_planner_tls()->set_ca(planner_tls_ca);
    if (!planner_tls_cert.empty()) config.mutable_planner_tls()->set_cert(planner_tls_cert);
    if (!planner_tls_key.empty()) config.mutable_planner_tls()->set_key(planner_tls_key);
    if (!skill.empty()) config.set_skill(skill);
    if (!journal.empty()) config.set_journal(journal);
    if (!flight_recorder.empty()) config.set_flight_recorder(flight_recorder);
    if (!record.empty()) config.set_record_demonstrations(record);
    if (!trace.empty()) config.set_trace_folder(trace);
    if (!plan_folder.empty()) config.set_plan_folder(plan_folder);
    if (max_trials >= 0) config.set_max_trials(static_cast<std::uint32_t>(max_trials));
    if (max_continuations >= 0) {
      config.mutable_trial()->set_max_continuations(static_cast<std::uint32_t>(max_continuations));
    }
    if (seed >= 0) config.set_seed(static_cast<std::uint64_t>(seed));
    if (!fleet.fleet.empty()) config.mutable_telemetry()->set_fleet(fleet.fleet);
    if (fleet.domain != 0) config.mutable_telemetry()->set_domain(fleet.domain);
    if (!fleet.config.empty()) config.mutable_telemetry()->set_dds_config(fleet.config);
    if (!fleet.credentials.empty()) config.mutable_telemetry()->set_credentials(fleet.credentials);
    if (state_rate != 0) config.mutable_telemetry()->set_state_rate(state_rate);
    if (ack_wait) config.mutable_telemetry()->set_ack_wait(*ack_wait);
    if (realtime) config.set_realtime_priority(true);
    if (fri_spin_us > 0) config.set_fri_spin_us(fri_spin_us);
    if (fri_cpu >= 0) config.set_fri_cpu(fri_cpu);
    if (!fri_trace.empty()) config.set_fri_trace(fri_trace);
    if (fri_busy_poll) config.set_fri_busy_poll(true);
    if (fri_wake_early > 0) config.set_fri_wake_early_us(fri_wake_early);
    if (constant_stiffness) config.mutable_controller()->set_motion_aligned_stiffness(false);
    if (no_reflex) config.mutable_reflex()->set_disabled(true);
    if (chamfer != 0) config.mutable_reflex()->set_chamfer(chamfer);
    if (no_feed_forward) config.mutable_plan()->set_without_feed_forward(true);
    if (const auto kind = seek::planner_kind(planner_type))
      seek::convert::select_planner(*kind, config.mutable_plan());
    if (samples > 0) {
      if (config.plan().planner_case() != seek::v1::PlanOptions::kTshix &&
          config.plan().planner_case() != seek::v1::PlanOptions::PLANNER_NOT_SET) {
        throw seek::InputError("--samples",
                               "applies to TSHIX plans; for ergodic and random-walk plans give "
                               "--match-samples (their length)");
      }
      config.mutable_plan()->mutable_tshix()->set_samples(static_cast<std::uint32_t>(samples));
    }
    if (match_samples > 0) {
      auto* plan = config.mutable_plan();
      if (!plan->has_ergodic() && !plan->has_random_walk()) {
        throw seek::InputError(
            "--match-samples",
            "applies to ergodic and random-walk plans; TSHIX plans take --samples");
      }
      if (plan->has_ergodic())
        plan->mutable_ergodic()->set_match_samples(static_cast<std::uint32_t>(match_samples));
      if (plan->has_random_walk()) {
        plan->mutable_random_walk()->set_match_samples(static_cast<std::uint32_t>(match_samples));
      }
    }
    if (sweep_width != 0) config.mutable_plan()->set_sweep_width(sweep_width);
    if (walk_unconfined) {
      if (!config.plan().has_random_walk()) {
        throw seek::InputError("--walk-unconfined", "applies to random-walk plans only");
      }
      config.mutable_plan()->mutable_random_walk()->set_unconfined(true);
    }

    if (!skill_family.empty()) config.set_skill_family(skill_family);
    if (!skill_registry.empty()) config.set_skill_registry(skill_registry);
    if (!continuation.empty()) config.set_continuation(continuation);
    if (!catch_map.empty()) config.set_catch_map(catch_map);

    // Following a family without a starting version: the registry's newest, before anything.
    std::optional<seek::v1::Skill> registered;
    if (!config.skill_family().empty() && config.skill().empty() &&
        config.record_demonstrations().empty()) {
      if (config.skill_registry().empty()) seek::agent::settle(config, nullptr);  // says why
      const auto& t = config.registry_tls();
      auto registry = seek::v1::Aggregator::NewStub(
          seek::rpc::open_client_channel(config.skill_registry(), {t.ca(), t.cert(), t.key()}));
      registered = seek::agent::fetch_skill_version(
          *registry, config.skill_family(),
          config.planner_timeout() > 0 ? config.planner_timeout() : 10);
    }
    seek::learn::Skill loaded;
    seek::agent::AgentSettings settings =
        seek::agent::settle(config, &loaded, registered ? &*registered : nullptr);
    std::unique_ptr<seek::agent::PlanClient> plans;
    if (!settings.trial.recording) {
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
      plans = std::make_unique<seek::agent::PlanClient>(std::move(options));
    }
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
