// seekctl robots and seekctl trials: the fleet as seek-aggregator sees it.

#include <chrono>
#include <cstdio>
#include <memory>

#include "clients/seekctl/aggregator_options.h"
#include "clients/seekctl/commands.h"
#include "clients/seekctl/dashboard_client.h"
#include "clients/seekctl/tables.h"
#include "seek/v1/aggregator.grpc.pb.h"
#include "services/base/number_format.h"
#include "services/base/wall_clock.h"
#include "services/planner/convert/json.h"

namespace seek::cli {
namespace {

std::string ago(double unix_s) { return format_fixed(unix_seconds() - unix_s, 1) + " s ago"; }

void print(const Table& table, const std::string& format, const google::protobuf::Message& reply,
           std::size_t rows, const char* noun) {
  if (format == "json") {
    std::printf("%s\n", convert::to_json(reply).c_str());
  } else if (format == "csv") {
    std::printf("%s", table.csv().c_str());
  } else {
    std::printf("%s%zu %s\n", table.text().c_str(), rows, noun);
  }
}

struct RobotsArguments {
  RemoteOptions remote = aggregator_remote();
  std::string format = "table";
};

void run_robots(const RobotsArguments& args) {
  v1::ListRobotsReply reply;
  if (!args.remote.dashboard.empty()) {
    read_dashboard(args.remote, "/api/robots", "", &reply);
  } else {
    reply = call<v1::Aggregator>(args.remote, &v1::Aggregator::Stub::ListRobots,
                                 v1::ListRobotsRequest(), "ListRobots");
  }
  Table table;
  table.header({"robot", "alive", "heard", "fri", "quality", "phase", "trial", "x mm", "y mm",
                "fz N", "latency max us", "missed", "trials done", "unacked", "version"});
  for (const v1::RobotStatus& r : reply.robots()) {
    auto at = [](const auto& values, int i, double scale, int digits) {
      return values.size() > i ? format_fixed(scale * values[i], digits) : std::string("-");
    };
    table.row({r.robot_id(), r.alive() ? "yes" : "no", ago(r.last_heard()), r.fri_state(),
               r.fri_quality(), r.phase(), r.current_trial().empty() ? "-" : r.current_trial(),
               at(r.pose(), 0, 1000, 1), at(r.pose(), 1, 1000, 1), at(r.wrench(), 2, 1, 1),
               format_fixed(r.latency_max_us(), 0), std::to_string(r.missed_cycles()),
               std::to_string(r.trials_done()), std::to_string(r.outcomes_unacknowledged()),
               r.agent_version()});
  }
  print(table, args.format, reply, static_cast<std::size_t>(reply.robots_size()), "robots");
}

struct TrialsArguments {
  RemoteOptions remote = aggregator_remote();
  v1::TrialFilter filter;
  std::uint32_t limit = 20;
  std::string format = "table";
};

void run_trials(const TrialsArguments& args) {
  v1::ListTrialsRequest request;
  *request.mutable_filter() = args.filter;
  request.set_limit(args.limit);
  v1::ListTrialsReply reply;
  if (!args.remote.dashboard.empty()) {
    const std::string filter = filter_query(args.filter);
    read_dashboard(args.remote, "/api/trials",
                   "limit=" + std::to_string(args.limit) + (filter.empty() ? "" : "&" + filter),
                   &reply);
  } else {
    reply =
        call<v1::Aggregator>(args.remote, &v1::Aggregator::Stub::ListTrials, request, "ListTrials");
  }
  Table table;
  table.header({"trial", "label", "planner", "samples", "outcome", "time to success s",
                "duration s", "max force N", "plans", "finished"});
  for (const v1::TrialRecord& r : reply.trials()) {
    const std::uint32_t samples = r.options().tshix().samples();
    table.row({r.trial_id(), r.label().empty() ? "-" : r.label(), r.planner(),
               samples ? std::to_string(samples) : "-", r.outcome(),
               r.success() ? format_fixed(r.time_to_success(), 2) : "-",
               format_fixed(r.duration(), 2), format_fixed(r.max_force(), 1),
               std::to_string(r.plans()), ago(r.finished_at())});
  }
  print(table, args.format, reply, static_cast<std::size_t>(reply.trials_size()), "trials");
}

void add_format_option(CLI::App* command, std::string& format) {
  command->add_option("--format", format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
}

}  // namespace

void add_robots_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<RobotsArguments>();
  CLI::App* robots = app.add_subcommand("robots",
                                        "Live status of the fleet's robots (from their RobotState "
                                        "and AgentStatus, via seek-aggregator).");
  add_format_option(robots, args->format);
  add_aggregator_options(robots, args->remote);
  robots->callback([&run, args] { run = [args] { run_robots(*args); }; });
}

void add_trials_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<TrialsArguments>();
  CLI::App* trials =
      app.add_subcommand("trials", "The most recent trials seek-aggregator stored, newest first.");
  add_trial_filter_options(trials, args->filter);
  trials->add_option("-n,--limit", args->limit, "How many (at most 1000)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  add_format_option(trials, args->format);
  add_aggregator_options(trials, args->remote);
  trials->callback([&run, args] { run = [args] { run_trials(*args); }; });
}

}  // namespace seek::cli
