// seek-agent: the FRI remote that runs search plans on the robot (or seek-sim) and records every
// trial.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include "robot_agent/agent/config.h"
#include "robot_agent/agent/options.h"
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

// The command line: each flag, when given, overrides its configuration key. The keys' own
// flags come from the option table (robot_agent/agent/options.h); these are the rest.
struct AgentFlags {
  std::string config_path, log_level = "info";
  seek::agent::OptionFlags keys;
  // The planner's options (its own table: services/planner/plan/planner.h).
  std::string planner_type;
  int samples = 0, match_samples = 0;
  bool walk_unconfined = false;
  seek::telemetry::FleetSettings fleet = [] {
    seek::telemetry::FleetSettings off;
    off.fleet.clear();  // no fleet unless one is named
    return off;
  }();
};

void add_options(CLI::App& app, AgentFlags& f) {
  app.add_option("-c,--config", f.config_path,
                 "Configuration file (JSON of seek.v1.AgentConfig, proto/seek/v1/agent.proto)");
  f.keys.add_to(app);
  app.add_option("--planner-type", f.planner_type,
                 seek::planner_summary_list() + " (overrides the file's plan)")
      ->check(CLI::IsMember(seek::planner_names()))
      ->group("Planning");
  app.add_option("--samples", f.samples, "TSHIX samples per plan")->group("Planning");
  app.add_option(
         "--match-samples", f.match_samples,
         "Ergodic and random-walk plans as long as a TSHIX plan of this many samples (default 300)")
      ->group("Planning");
  app.add_flag("--walk-unconfined", f.walk_unconfined,
               "Random-walk plans not held inside the skill's region (a searcher without "
               "demonstrations)")
      ->group("Planning");
  seek::telemetry::add_fleet_flags(
      app, f.fleet,
      "Publish outcomes, state and status to this fleet (seek-aggregator's --fleet); "
      "off without one");
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
}

// The flags given, over the configuration file's values.
void apply_flags(const AgentFlags& f, seek::v1::AgentConfig& config) {
  f.keys.apply(config);
  seek::v1::TelemetryConfig& telemetry = *config.mutable_telemetry();
  if (!f.fleet.fleet.empty()) telemetry.set_fleet(f.fleet.fleet);
  if (f.fleet.domain != 0) telemetry.set_domain(f.fleet.domain);
  if (!f.fleet.config.empty()) telemetry.set_dds_config(f.fleet.config);
  if (!f.fleet.credentials.empty()) telemetry.set_credentials(f.fleet.credentials);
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
      config.planner_timeout() > 0 ? config.planner_timeout()
                                   : seek::agent::agent_option("planner_timeout").fallback);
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
  options.force_limit = settings.trial.force_limit;
  options.arm = settings.arm;
  const seek::v1::DryRunConfig& dry_run = settings.config.dry_run();
  options.figure_folder = !dry_run.figures().empty()       ? dry_run.figures()
                          : settings.trial.dry_run.enabled ? "seek-dry-run"
                                                           : "";
  options.box_min = settings.trial.envelope.box_min.head<2>();
  options.box_max = settings.trial.envelope.box_max.head<2>();
  options.registry = settings.config.skill_registry();
  options.skill_trust = settings.skill_trust;  // read once, when the skill was checked
  options.skill_version = settings.skill_version;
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
  add_options(app, flags);
  app.footer(
      "Each option names its configuration key; a number left at 0 there takes its default.\n"
      "Exit codes: 0 done, 2 bad configuration, 1 a failure at run time.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // a bad flag is a bad configuration
  }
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
