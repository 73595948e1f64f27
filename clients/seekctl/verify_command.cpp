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

#include "clients/seekctl/commands.h"
#include "clients/seekctl/documents.h"
#include "clients/seekctl/tables.h"
#include "seek/v1/campaign.pb.h"
#include "services/base/error.h"
#include "services/base/files.h"
#include "services/base/number_format.h"
#include "services/planner/plan/optimal_search.h"
#include "services/plot/figures.h"
#include "services/records/journal.h"
#include "services/records/statistics.h"
#include "services/records/witnesses.h"

namespace seek::cli {
namespace {

struct VerifyArguments {
  std::vector<std::string> journals;
  std::vector<std::string> truths;
  std::string format = "table";
  std::string curves;            // SVG of success against time
  double force_tolerance = 0.5;  // N between the two peak forces
  // The bound of optimal search (services/planner/plan/optimal_search.h), drawn and compared
  // with when a sweep width is given: for holes uniform in the campaign's disc, and under the
  // skill's prior.
  double sweep_width_mm = 0;
  double speed_mm_s = 10;
  double disc_radius_mm = 0;
  std::string skill;
};

// P*(t) of the distributions asked for, each with its name.
struct Bound {
  std::string name;
  plan::OptimalSearchBound bound;
};
std::vector<Bound> bounds_of(const VerifyArguments& args) {
  std::vector<Bound> bounds;
  if (args.sweep_width_mm <= 0) return bounds;
  if (args.disc_radius_mm > 0) {
    char name[96];
    std::snprintf(name, sizeof name, "holes uniform in %.0f mm", args.disc_radius_mm);
    bounds.push_back({name, plan::OptimalSearchBound::of_disc(args.disc_radius_mm / 1000)});
  }
  if (!args.skill.empty()) {
    const LoadedSkill skill = load_skill(args.skill);
    try {
      bounds.push_back({"the skill's prior",
                        plan::OptimalSearchBound::of_mixture(skill.skill.exploration.mixture)});
    } catch (const InputError& e) {
      throw InputError(args.skill + ": " + e.where(), e.detail());
    }
  }
  if (bounds.empty()) {
    throw InputError("--sweep-width",
                     "needs a distribution to bound: --disc-radius (the campaign's) or --skill");
  }
  return bounds;
}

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
  const double tolerance = records::peak_force_tolerance(r, t, force_tolerance);
  if (std::abs(r.max_force() - t.max_force()) > tolerance) {
    std::string text = "peak force " + format_fixed(r.max_force(), 2) + " N in the journal, " +
                       format_fixed(t.max_force(), 2) + " N in the truth";
    if (r.timing().missed() > 0) {
      text += " (the agent missed " + std::to_string(r.timing().missed()) + " of " +
              std::to_string(r.timing().missed() + r.timing().cycles()) + " measurements)";
    }
    return text;
  }
  // Each trigger of the hole-found reflex lies in a dip the simulator saw, and seated exactly
  // when the tool seated in that dip. The two clocks both start at command mode, a period or
  // two apart.
  constexpr double kClockTolerance = 0.02;  // s
  for (const v1::ReflexTrigger& trigger : r.triggers()) {
    const v1::Dip* dip = nullptr;
    for (const v1::Dip& d : t.dips()) {
      if (trigger.time() >= d.start() - kClockTolerance &&
          trigger.time() <= d.end() + kClockTolerance) {
        dip = &d;
        break;
      }
    }
    char text[200];
    if (!dip) {
      std::snprintf(text, sizeof text,
                    "the reflex triggered at %.3f s, %.2f mm below the contact height, where the "
                    "simulator saw the tool on the surface",
                    trigger.time(), 1000 * trigger.depth());
      return text;
    }
    if (trigger.seated() != dip->inserted()) {
      std::snprintf(text, sizeof text,
                    "the reflex's trigger at %.3f s %s, the simulator says it %s", trigger.time(),
                    trigger.seated() ? "seated" : "did not seat",
                    dip->inserted() ? "seated" : "did not seat");
      return text;
    }
  }
  return {};
}

std::string rate(unsigned k, unsigned n) {
  const records::Interval ci = records::wilson_interval(k, n);
  char text[64];
  std::snprintf(text, sizeof text, "%u/%u [%.0f%%, %.0f%%]", k, n, 100 * ci.low, 100 * ci.high);
  return text;
}

struct LabelSummary {
  unsigned trials = 0, seated = 0, within_catch = 0, seated_within_catch = 0;
  unsigned triggers = 0, seated_triggers = 0;  // the hole-found reflex's
  std::map<std::string, unsigned> failures;    // truth reason -> count
  std::vector<double> times;                   // s to success
  double longest = 0;                          // s, the longest trial (the time limit reached)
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

std::string reflex_text(const LabelSummary& s) {
  if (s.triggers == 0) return "-";
  return std::to_string(s.triggers) + ": " + std::to_string(s.seated_triggers) + ", " +
         std::to_string(s.triggers - s.seated_triggers);
}

// Seated by t over P*(t), at the median time to seat and at the longest trial.
std::string bound_ratios(const LabelSummary& s, const plan::OptimalSearchBound& bound,
                         double sweep_rate) {
  if (s.trials == 0) return "-";
  auto seated_by = [&](double t) {
    return static_cast<double>(
               std::count_if(s.times.begin(), s.times.end(), [t](double x) { return x <= t; })) /
           s.trials;
  };
  auto ratio = [&](double t) {
    const double best = bound.by(t, sweep_rate);
    return best > 0 ? seated_by(t) / best : 0.0;
  };
  char text[96];
  if (s.times.empty()) {
    std::snprintf(text, sizeof text, "- , 0.00 (P* %.2f at %.0f s)",
                  bound.by(s.longest, sweep_rate), s.longest);
    return text;
  }
  std::vector<double> times = s.times;
  std::sort(times.begin(), times.end());
  const double median = records::quantile(times, 0.5);
  std::snprintf(text, sizeof text, "%.2f, %.2f (P* %.2f at %.0f s)", ratio(median),
                ratio(s.longest), bound.by(s.longest, sweep_rate), s.longest);
  return text;
}

std::string median_time(std::vector<double> times) {
  if (times.empty()) return "-";
  std::sort(times.begin(), times.end());
  char text[64];
  const auto interval = records::median_interval(times);
  if (interval) {
    std::snprintf(text, sizeof text, "%.1f [%.1f, %.1f]", records::quantile(times, 0.5),
                  interval->low, interval->high);
  } else {
    std::snprintf(text, sizeof text, "%.1f", records::quantile(times, 0.5));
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
  const auto interval = records::median_interval(times);
  if (!interval) {
    std::snprintf(text, sizeof text, "%.1f", median);
  } else if (std::isinf(interval->high)) {
    std::snprintf(text, sizeof text, "%.1f [%.1f, never]", median, interval->low);
  } else {
    std::snprintf(text, sizeof text, "%.1f [%.1f, %.1f]", median, interval->low, interval->high);
  }
  return text;
}

// The time by which 90 % of all trials had seated (the ceil(0.9 n)-th seating), or never.
std::string ninety_seated_by(std::vector<double> times, unsigned trials) {
  const auto needed = static_cast<std::size_t>(std::ceil(0.9 * trials));
  if (trials == 0 || times.size() < needed) return "never";
  std::sort(times.begin(), times.end());
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", times[needed - 1]);
  return text;
}

void run_verify(const VerifyArguments& args) {
  std::map<TrialKey, v1::TrialTruth> truths = read_truths(args.truths);
  std::vector<Pair> pairs;
  std::vector<std::string> problems;
  for (const std::string& path : args.journals) {
    const std::vector<v1::JournalEntry> entries = records::read_journal(path);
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
    s.longest = std::max(s.longest, p.record.duration());
    s.triggers += p.record.reflex_triggers();
    for (const v1::ReflexTrigger& t : p.record.triggers()) s.seated_triggers += t.seated();
    if (p.truth.inserted()) {
      ++s.seated;
      s.seated_within_catch += within;
      s.times.push_back(p.record.time_to_success());
    } else {
      ++s.failures[p.truth.reason()];
    }
  }

  const std::vector<Bound> bounds = bounds_of(args);
  const double sweep_rate = args.sweep_width_mm * args.speed_mm_s * 1e-6;  // m^2/s
  Table table;
  std::vector<std::string> header{"label",
                                  "seated",
                                  "starts within catch",
                                  "seated, other starts",
                                  "median s to seat [95 %]",
                                  "half seated by s [95 %]",
                                  "90 % seated by s",
                                  "failures",
                                  "reflex triggers: seated, false"};
  for (const Bound& b : bounds)
    header.push_back("seated / P*, at the median and the limit (" + b.name + ")");
  table.header(header);
  for (const auto& [label, s] : labels) {
    std::vector<std::string> row{
        label,
        rate(s.seated, s.trials),
        std::to_string(s.within_catch) + " (" + std::to_string(s.seated_within_catch) + " seated)",
        rate(s.seated - s.seated_within_catch, s.trials - s.within_catch),
        median_time(s.times),
        half_seated_by(s.times, s.trials),
        ninety_seated_by(s.times, s.trials),
        failure_text(s),
        reflex_text(s)};
    for (const Bound& b : bounds) row.push_back(bound_ratios(s, b.bound, sweep_rate));
    table.row(row);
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
    std::vector<plot::BoundCurve> curves;
    for (const Bound& b : bounds) {
      char name[160];
      std::snprintf(name, sizeof name, "P*(t), %s, W %.2f mm at %.0f mm/s", b.name.c_str(),
                    args.sweep_width_mm, args.speed_mm_s);
      curves.push_back({name, [b, sweep_rate](double t) { return b.bound.by(t, sweep_rate); }});
    }
    write_text_file(args.curves, plot::success_time_figure(groups, "Success against time", curves));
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
                   "N the two peak forces may differ by (or 5 %, plus five times the share of "
                   "the trial's measurements the agent missed)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  verify
      ->add_option("--sweep-width", args->sweep_width_mm,
                   "mm: twice the catch radius at --speed (the catch map's), for the bound of "
                   "optimal search P*(t) = M(W v t), drawn on --curves and compared with")
      ->check(CLI::PositiveNumber);
  verify->add_option("--speed", args->speed_mm_s, "mm/s the plans search at, for the bound")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  verify
      ->add_option("--disc-radius", args->disc_radius_mm,
                   "mm: the campaign's holes lie uniform in a disc this wide about the start "
                   "(seek-sim --start-radius): bound them")
      ->check(CLI::PositiveNumber);
  verify->add_option("--skill", args->skill, "Bound under this skill's prior as well")
      ->check(CLI::ExistingFile);
  verify->callback([&run, args] { run = [args] { run_verify(*args); }; });
}

}  // namespace seek::cli
