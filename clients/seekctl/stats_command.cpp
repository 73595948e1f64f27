// seekctl stats: success rates with 95 % Wilson intervals and time to success, from
// seek-aggregator or from agents' local journals.

#include <cstdio>
#include <memory>

#include "clients/seekctl/aggregator_options.h"
#include "clients/seekctl/commands.h"
#include "clients/seekctl/dashboard_client.h"
#include "clients/seekctl/remote.h"
#include "clients/seekctl/tables.h"
#include "seek/v1/aggregator.grpc.pb.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/planner/convert/json.h"
#include "services/plot/figures.h"
#include "services/records/journal.h"
#include "services/records/statistics.h"

namespace seek::cli {
namespace {

struct StatsArguments {
  RemoteOptions remote = aggregator_remote();
  std::vector<std::string> journals;
  std::vector<std::string> by;
  v1::TrialFilter filter;
  std::string format = "table";
  std::string svg;                   // also draw the table here
  unsigned seated_within_plans = 0;  // 0: however many plans a trial ran
};

std::string percent(double p) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%.1f%%", 100 * p);
  return buffer;
}

std::string seconds(double s) {
  char buffer[24];
  std::snprintf(buffer, sizeof buffer, "%.1f", s);
  return buffer;
}

std::string outcome_summary(const v1::StatsRow& row) {
  // Failures first by count: what went wrong, at a glance.
  std::vector<std::pair<std::string, std::uint32_t>> failures;
  for (const auto& [outcome, n] : row.outcomes()) {
    if (outcome != "success") failures.emplace_back(outcome, n);
  }
  std::sort(failures.begin(), failures.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  std::string text;
  for (const auto& [outcome, n] : failures)
    text += (text.empty() ? "" : ", ") + outcome + " " + std::to_string(n);
  return text.empty() ? "-" : text;
}

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  return buffer;
}

// For people: a rate with its interval, time to success as median and p10-p90.
Table text_table(const v1::StatsReply& reply) {
  Table table;
  std::vector<std::string> header(reply.group_by().begin(), reply.group_by().end());
  for (const char* column :
       {"successes", "rate", "95% CI", "time to success", "p10-p90", "max force", "failures"}) {
    header.emplace_back(column);
  }
  table.header(header);
  for (const v1::StatsRow& row : reply.rows()) {
    std::vector<std::string> cells(row.key().begin(), row.key().end());
    const bool any = row.successes() > 0;
    cells.push_back(std::to_string(row.successes()) + "/" + std::to_string(row.trials()));
    cells.push_back(percent(row.success_rate()));
    cells.push_back("[" + percent(row.rate_low()) + ", " + percent(row.rate_high()) + "]");
    cells.push_back(any ? seconds(row.time_to_success_median()) + " s" : "-");
    cells.push_back(any ? seconds(row.time_to_success_p10()) + "-" +
                              seconds(row.time_to_success_p90()) + " s"
                        : "-");
    cells.push_back(seconds(row.max_force_median()) + " N");
    cells.push_back(outcome_summary(row));
    table.row(cells);
  }
  return table;
}

// For programs: plain numbers in SI units.
Table csv_table(const v1::StatsReply& reply) {
  Table table;
  std::vector<std::string> header(reply.group_by().begin(), reply.group_by().end());
  for (const char* column :
       {"trials", "successes", "success_rate", "rate_low", "rate_high", "time_to_success_p10",
        "time_to_success_median", "time_to_success_p90", "time_to_success_mean", "duration_mean",
        "max_force_median", "failures"}) {
    header.emplace_back(column);
  }
  table.header(header);
  for (const v1::StatsRow& row : reply.rows()) {
    std::vector<std::string> cells(row.key().begin(), row.key().end());
    for (double v : {double(row.trials()), double(row.successes()), row.success_rate(),
                     row.rate_low(), row.rate_high(), row.time_to_success_p10(),
                     row.time_to_success_median(), row.time_to_success_p90(),
                     row.time_to_success_mean(), row.duration_mean(), row.max_force_median()}) {
      cells.push_back(number(v));
    }
    cells.push_back(outcome_summary(row));
    table.row(cells);
  }
  return table;
}

void print_stats(const v1::StatsReply& reply, const std::string& format) {
  if (format == "json") {
    std::printf("%s\n", convert::to_json(reply).c_str());
  } else if (format == "csv") {
    std::printf("%s", csv_table(reply).csv().c_str());
  } else {
    std::printf("%s%u trials\n", text_table(reply).text().c_str(), reply.trials());
  }
}

v1::StatsReply local_stats(const StatsArguments& args, const v1::StatsRequest& request) {
  std::vector<v1::TrialRecord> records;
  for (const std::string& path : args.journals) {
    std::vector<v1::JournalEntry> entries;
    try {
      entries = records::read_journal(path);
    } catch (const std::exception& e) {
      throw InputError(path, e.what());
    }
    for (const v1::JournalEntry& e : entries) {
      if (e.has_outcome()) records.push_back(e.outcome());
    }
  }
  if (args.seated_within_plans > 0) {
    const std::string later = "seated after plan " + std::to_string(args.seated_within_plans);
    for (v1::TrialRecord& r : records) {
      if (r.success() && r.plans() > args.seated_within_plans) {
        r.set_success(false);
        r.clear_time_to_success();
        r.set_outcome(later);
      }
    }
  }
  return records::summarise(records, request);
}

v1::StatsReply remote_stats(const StatsArguments& args, const v1::StatsRequest& request) {
  if (!args.remote.dashboard.empty()) {
    std::string keys;
    for (const std::string& k : request.group_by()) keys += (keys.empty() ? "" : ",") + k;
    const std::string filter = filter_query(request.filter());
    v1::StatsReply reply;
    read_dashboard(args.remote, "/api/stats",
                   "group_by=" + keys + (filter.empty() ? "" : "&" + filter), &reply);
    return reply;
  }
  return call<v1::Aggregator>(args.remote, &v1::Aggregator::Stub::GetStats, request, "GetStats");
}

void run_stats(const StatsArguments& args) {
  if (args.journals.empty() == !args.remote.remote()) {
    throw InputError("--server",
                     "give seek-aggregator's address (--server HOST:PORT) or agents' journals "
                     "(--journal FILE ...), one of the two");
  }
  if (args.seated_within_plans > 0 && args.journals.empty()) {
    throw InputError("--seated-within-plans",
                     "reads the plans of each trial from journals: give --journal FILE ...");
  }
  v1::StatsRequest request;
  *request.mutable_filter() = args.filter;
  for (const std::string& key : args.by) request.add_group_by(key);
  try {
    records::validate(request);
  } catch (const InputError& e) {
    throw InputError("--by", e.detail());
  }
  const v1::StatsReply reply =
      args.journals.empty() ? remote_stats(args, request) : local_stats(args, request);
  print_stats(reply, args.format);
  if (!args.svg.empty()) {
    std::vector<plot::SuccessGroup> groups;
    for (const v1::StatsRow& row : reply.rows()) {
      plot::SuccessGroup& g = groups.emplace_back();
      for (const std::string& k : row.key()) g.label += (g.label.empty() ? "" : " ") + k;
      if (g.label.empty()) g.label = "all";
      g.successes = row.successes();
      g.trials = row.trials();
      g.rate = row.success_rate();
      g.low = row.rate_low();
      g.high = row.rate_high();
      g.time_to_success_median = row.time_to_success_median();
      g.time_to_success_p10 = row.time_to_success_p10();
      g.time_to_success_p90 = row.time_to_success_p90();
    }
    std::string title = "success by ";
    for (const std::string& k : reply.group_by())
      title += k + (k == reply.group_by().rbegin()[0] ? "" : ", ");
    write_text_file(args.svg,
                    plot::success_figure(groups, reply.group_by().empty() ? "success" : title));
    // Beside a table for people; to stderr when stdout is CSV or JSON for a program.
    std::fprintf(args.format == "table" ? stdout : stderr, "success figure: %s\n",
                 args.svg.c_str());
  }
}

}  // namespace

void add_stats_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<StatsArguments>();
  CLI::App* stats = app.add_subcommand("stats",
                                       "Success rates (95 % Wilson intervals) and time to success, "
                                       "grouped, from seek-aggregator or journals.");
  stats
      ->add_option("--journal", args->journals,
                   "Read these seek-agent journals instead of asking seek-aggregator")
      ->check(CLI::ExistingFile);
  std::string keys;
  for (const std::string& k : records::group_keys()) keys += (keys.empty() ? "" : ", ") + k;
  stats->add_option("--by", args->by, "Group by these keys, comma separated: " + keys)
      ->delimiter(',');
  add_trial_filter_options(stats, args->filter);
  stats->add_option("--format", args->format, "table, csv or json")
      ->check(CLI::IsMember({"table", "csv", "json"}))
      ->capture_default_str();
  stats
      ->add_option("--seated-within-plans", args->seated_within_plans,
                   "Count a trial as seated only if it seated within its first N plans (N - 1 "
                   "continuations); journals only")
      ->check(CLI::PositiveNumber);
  stats->add_option("--svg", args->svg,
                    "Also draw the rates and times to success as an SVG figure here");
  add_aggregator_options(stats, args->remote);
  stats->callback([&run, args] { run = [args] { run_stats(*args); }; });
}

}  // namespace seek::cli
