// seekctl verify: two witnesses of every trial agree. seek-agent's journal says what the robot
// side saw (success: seated below the contact height it touched); seek-sim's truth.jsonl says
// what happened (seated to the engagement depth, why not). Every journalled outcome must have
// its truth and agree with it, or the command names the trial and fails. It then tabulates the
// campaign by label: success with 95 % Wilson intervals over all starts and over the starts
// outside the catch radius, the failure classes, and success against time.

#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>

#include "clients/plot/figures.h"
#include "clients/seekctl/commands.h"
#include "clients/seekctl/tables.h"
#include "robot_agent/agent/journal.h"
#include "seek/v1/campaign.pb.h"
#include "services/aggregator/statistics.h"
#include "services/base/error.h"
#include "services/base/files.h"

namespace seek::cli {
namespace {

struct VerifyArguments {
  std::vector<std::string> journals;
  std::vector<std::string> truths;
  std::string format = "table";
  std::string curves;            // SVG of success against time
  double force_tolerance = 0.5;  // N between the two peak forces
};

using TrialKey = std::pair<std::int64_t, std::uint32_t>;  // campaign, trial

std::map<TrialKey, v1::TrialTruth> read_truths(const std::vector<std::string>& paths) {
  std::map<TrialKey, v1::TrialTruth> truths;
  for (const std::string& path : paths) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot be read; expected seek-sim's truth.jsonl");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.empty()) continue;
      v1::TrialTruth truth;
      google::protobuf::util::JsonParseOptions options;
      const auto status = google::protobuf::util::JsonStringToMessage(line, &truth, options);
      const std::string where = path + ":" + std::to_string(number);
      if (!status.ok()) {
        throw InputError(where, "is not a TrialTruth line (" + status.ToString() + ")");
      }
      if (!truths.emplace(TrialKey{truth.campaign(), truth.trial()}, truth).second) {
        throw InputError(where, "repeats campaign " + std::to_string(truth.campaign()) + " trial " +
                                    std::to_string(truth.trial()));
      }
    }
  }
  return truths;
}

struct Pair {
  v1::TrialRecord record;
  v1::TrialTruth truth;
};

// Why a journalled outcome and its truth disagree; empty if they agree.
std::string disagreement(const Pair& p, double force_tolerance) {
  const v1::TrialRecord& r = p.record;
  const v1::TrialTruth& t = p.truth;
  if (t.reason() == "campaign ended") {
    // Cut short by seek-sim's --duration: the agent never gave a verdict the program saw, so
    // only a success the simulator did not see is a disagreement.
    if (r.success() && !t.inserted())
      return "the journal says success, the simulator ended the campaign before any seating";
    return {};
  }
  if (r.success() != t.inserted()) {
    return std::string("the journal says ") + (r.success() ? "success" : r.outcome()) +
           ", the simulator says " + (t.inserted() ? "seated" : t.reason());
  }
  if (r.outcome() != t.agent_outcome()) {
    return "the journal's outcome '" + r.outcome() + "' is not the '" + t.agent_outcome() +
           "' the simulator received";
  }
  const double tolerance = std::max(force_tolerance, 0.05 * t.max_force());
  if (std::abs(r.max_force() - t.max_force()) > tolerance) {
    char text[160];
    std::snprintf(text, sizeof text, "peak force %.2f N in the journal, %.2f N in the truth",
                  r.max_force(), t.max_force());
    return text;
  }
  return {};
}

std::string rate(unsigned k, unsigned n) {
  const aggregate::Interval ci = aggregate::wilson_interval(k, n);
  char text[64];
  std::snprintf(text, sizeof text, "%u/%u [%.0f%%, %.0f%%]", k, n, 100 * ci.low, 100 * ci.high);
  return text;
}

struct LabelSummary {
  unsigned trials = 0, seated = 0, within_catch = 0, seated_within_catch = 0;
  std::map<std::string, unsigned> failures;  // truth reason -> count
  std::vector<double> times;                 // s to success
};

std::string failure_text(const LabelSummary& s) {
  std::vector<std::pair<std::string, unsigned>> sorted(s.failures.begin(), s.failures.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
    return a.second != b.second ? a.second > b.second : a.first < b.first;
  });
  std::string text;
  for (const auto& [reason, n] : sorted) {
    text += (text.empty() ? "" : ", ") + reason + " " + std::to_string(n);
  }
  return text.empty() ? "-" : text;
}

std::string median_time(std::vector<double> times) {
  if (times.empty()) return "-";
  std::sort(times.begin(), times.end());
  char text[64];
  const auto interval = aggregate::median_interval(times);
  if (interval) {
    std::snprintf(text, sizeof text, "%.1f [%.1f, %.1f]", aggregate::quantile(times, 0.5),
                  interval->low, interval->high);
  } else {
    std::snprintf(text, sizeof text, "%.1f", aggregate::quantile(times, 0.5));
  }
  return text;
}

// Over every trial, a failure counting as never seated: the time by which half had seated (the
// lower median), with the median's order-statistic interval. What a fleet waits for, where the
// median over the successes alone favours whatever seats rarely but early.
std::string half_seated_by(std::vector<double> times, unsigned trials) {
  if (trials == 0 || 2 * times.size() < trials) return "never";
  times.resize(trials, std::numeric_limits<double>::infinity());
  std::sort(times.begin(), times.end());
  const double median = times[(times.size() - 1) / 2];
  char text[64];
  const auto interval = aggregate::median_interval(times);
  if (!interval) {
    std::snprintf(text, sizeof text, "%.1f", median);
  } else if (std::isinf(interval->high)) {
    std::snprintf(text, sizeof text, "%.1f [%.1f, never]", median, interval->low);
  } else {
    std::snprintf(text, sizeof text, "%.1f [%.1f, %.1f]", median, interval->low, interval->high);
  }
  return text;
}

void run_verify(const VerifyArguments& args) {
  std::map<TrialKey, v1::TrialTruth> truths = read_truths(args.truths);
  std::vector<Pair> pairs;
  std::vector<std::string> problems;
  for (const std::string& path : args.journals) {
    const std::vector<v1::JournalEntry> entries = agent::read_journal(path);
    if (entries.empty()) throw InputError(path, "holds no journal entries");
    for (const v1::JournalEntry& e : entries) {
      if (!e.has_outcome()) continue;
      const v1::TrialRecord& r = e.outcome();
      auto found = truths.find({r.campaign(), r.trial()});
      if (found == truths.end()) {
        problems.push_back(r.trial_id() + " (" + r.label() +
                           "): journalled, but no truth.jsonl line has campaign " +
                           std::to_string(r.campaign()) + " trial " + std::to_string(r.trial()));
        continue;
      }
      pairs.push_back({r, found->second});
      truths.erase(found);
    }
  }
  for (const auto& [key, truth] : truths) {
    problems.push_back("campaign " + std::to_string(key.first) + " trial " +
                       std::to_string(key.second) + ": in the truth (" + truth.reason() +
                       ") but not in any journal");
  }
  std::map<std::string, LabelSummary> labels;
  for (const Pair& p : pairs) {
    const std::string why = disagreement(p, args.force_tolerance);
    if (!why.empty())
      problems.push_back(p.record.trial_id() + " (" + p.record.label() + "): " + why);
    LabelSummary& s = labels[p.record.label()];
    ++s.trials;
    const bool within = p.truth.started_within_catch();
    s.within_catch += within;
    if (p.truth.inserted()) {
      ++s.seated;
      s.seated_within_catch += within;
      s.times.push_back(p.record.time_to_success());
    } else {
      ++s.failures[p.truth.reason()];
    }
  }

  Table table;
  table.header({"label", "seated", "starts within catch", "seated, other starts",
                "median s to seat [95 %]", "half seated by s [95 %]", "failures"});
  for (const auto& [label, s] : labels) {
    table.row(
        {label, rate(s.seated, s.trials),
         std::to_string(s.within_catch) + " (" + std::to_string(s.seated_within_catch) + " seated)",
         rate(s.seated - s.seated_within_catch, s.trials - s.within_catch), median_time(s.times),
         half_seated_by(s.times, s.trials), failure_text(s)});
  }
  if (args.format == "csv") {
    std::printf("%s", table.csv().c_str());
  } else if (args.format == "markdown") {
    std::printf("%s", table.markdown().c_str());
  } else {
    std::printf("%s", table.text().c_str());
  }
  if (!args.curves.empty()) {
    std::vector<plot::TimedGroup> groups;
    for (const auto& [label, s] : labels) groups.push_back({label, s.trials, s.times});
    write_text_file(args.curves, plot::success_time_figure(groups, "Success against time"));
  }

  if (!problems.empty()) {
    for (const std::string& p : problems)
      std::fprintf(stderr, "seekctl: disagreement: %s\n", p.c_str());
    throw InputError("verify", std::to_string(problems.size()) + " of " +
                                   std::to_string(pairs.size() + truths.size()) +
                                   " trials disagree between journal and truth (listed above); "
                                   "the simulator or the agent is wrong, not the campaign");
  }
  std::fprintf(stderr, "seekctl: journal and truth agree on all %zu trials\n", pairs.size());
}

}  // namespace

void add_verify_command(CLI::App& app, Action& run) {
  auto args = std::make_shared<VerifyArguments>();
  CLI::App* verify = app.add_subcommand(
      "verify",
      "Check every journalled trial against seek-sim's ground truth (fails naming any that "
      "disagree), then tabulate by label: seated with 95 % Wilson intervals, starts within the "
      "catch radius apart, failure classes.");
  verify->add_option("--journal", args->journals, "seek-agent journals")
      ->required()
      ->check(CLI::ExistingFile);
  verify->add_option("--truth", args->truths, "seek-sim truth.jsonl files")
      ->required()
      ->check(CLI::ExistingFile);
  verify->add_option("--format", args->format, "table, csv or markdown")
      ->check(CLI::IsMember({"table", "csv", "markdown"}))
      ->capture_default_str();
  verify->add_option("--curves", args->curves, "Also draw success against time as SVG here");
  verify
      ->add_option("--force-tolerance", args->force_tolerance,
                   "N the two peak forces may differ by (or 5 %)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  verify->callback([&run, args] { run = [args] { run_verify(*args); }; });
}

}  // namespace seek::cli
