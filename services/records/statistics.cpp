#include "services/records/statistics.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "services/base/error.h"
#include "services/base/planner_names.h"
#include "services/records/outcome_classes.h"

namespace seek::records {

Interval wilson_interval(unsigned successes, unsigned trials, double z) {
  if (trials == 0) return {0, 1};
  const double n = trials, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  return sorted[below] + (h - static_cast<double>(below)) * (sorted[above] - sorted[below]);
}

double quantile_of_counts(const std::vector<std::pair<double, std::uint64_t>>& sorted, double q) {
  std::uint64_t n = 0;
  for (const auto& [value, count] : sorted) n += count;
  if (n == 0) return 0;
  const double h = q * static_cast<double>(n - 1);
  const auto below = static_cast<std::uint64_t>(std::floor(h));
  const std::uint64_t above = std::min(below + 1, n - 1);
  // The values at ranks `below` and `above` (0-based), by walking the counts.
  double at_below = 0, at_above = 0;
  std::uint64_t seen = 0;
  for (const auto& [value, count] : sorted) {
    if (seen <= below && below < seen + count) at_below = value;
    if (seen <= above && above < seen + count) {
      at_above = value;
      break;
    }
    seen += count;
  }
  return at_below + (h - static_cast<double>(below)) * (at_above - at_below);
}

std::optional<Interval> median_interval(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  // P(B < j) for j = 1, 2, ...: the binomial cdf at j - 1, summed in logs.
  double cdf = 0;
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double log_p =
        std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(k) + 1) -
        std::lgamma(static_cast<double>(n - k) + 1) - static_cast<double>(n) * std::log(2.0);
    cdf += std::exp(log_p);
    if (cdf > 0.025) break;
    j = k + 1;  // P(B <= k) = P(B < k + 1) <= 0.025
  }
  if (j == 0) return std::nullopt;
  return Interval{sorted[j - 1], sorted[n - j]};
}

const std::vector<std::string>& group_keys() {
  static const std::vector<std::string> kKeys = {"label",        "skill", "planner",  "samples",
                                                 "feed_forward", "robot", "campaign", "outcome"};
  return kKeys;
}

void validate(const v1::StatsRequest& request) {
  const auto& keys = group_keys();
  for (int i = 0; i < request.group_by_size(); ++i) {
    const std::string& key = request.group_by(i);
    const std::string where = "group_by[" + std::to_string(i) + "]";
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string expected;
      for (const std::string& k : keys) expected += (expected.empty() ? "" : ", ") + k;
      throw InputError(where, "unknown key '" + key + "'; expected one of " + expected);
    }
    for (int j = 0; j < i; ++j) {
      if (request.group_by(j) == key)
        throw InputError(where, "'" + key + "' is already grouped by");
    }
  }
}

std::uint32_t reflex_seated(const v1::TrialRecord& r) {
  return static_cast<std::uint32_t>(
      std::count_if(r.triggers().begin(), r.triggers().end(),
                    [](const v1::ReflexTrigger& t) { return t.seated(); }));
}

std::uint32_t tshix_samples(const v1::TrialRecord& r) {
  if (r.planner() != planner_name(PlannerKind::kTshix)) return 0;
  return r.options().tshix().samples() ? r.options().tshix().samples()
                                       : static_cast<std::uint32_t>(kDefaultTshixSamples);
}

namespace {

// Keys that hold numbers sort as numbers.
bool key_less(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    if (a[i] == b[i]) continue;
    long long x = 0, y = 0;
    const auto ax = std::from_chars(a[i].data(), a[i].data() + a[i].size(), x);
    const auto by = std::from_chars(b[i].data(), b[i].data() + b[i].size(), y);
    const bool numbers = ax.ec == std::errc() && ax.ptr == a[i].data() + a[i].size() &&
                         by.ec == std::errc() && by.ptr == b[i].data() + b[i].size();
    return numbers ? x < y : a[i] < b[i];
  }
  return a.size() < b.size();
}

}  // namespace

bool matches(const v1::TrialRecord& r, const v1::TrialFilter& f) {
  if (!f.skill_id().empty() && r.skill_id().compare(0, f.skill_id().size(), f.skill_id()) != 0)
    return false;
  if (!f.planner().empty() && r.planner() != f.planner()) return false;
  if (!f.robot_id().empty() && r.robot_id() != f.robot_id()) return false;
  if (f.samples() && tshix_samples(r) != f.samples()) return false;
  if (f.since() > 0 && r.finished_at() < f.since()) return false;
  if (f.until() > 0 && r.finished_at() >= f.until()) return false;
  if (f.campaign() && r.campaign() != f.campaign()) return false;
  if (!f.label().empty() && r.label() != f.label()) return false;
  if (!f.skill_family().empty() && r.skill_family() != f.skill_family()) return false;
  return true;
}

std::string key_value(const v1::TrialRecord& r, const std::string& key) {
  if (key == "label") return r.label().empty() ? "-" : r.label();
  if (key == "skill") return r.skill_id();
  if (key == "planner") return r.planner().empty() ? "-" : r.planner();
  if (key == "samples")
    return r.planner() == planner_name(PlannerKind::kTshix) ? std::to_string(tshix_samples(r))
                                                            : "-";
  if (key == "feed_forward") return r.options().without_feed_forward() ? "off" : "on";
  if (key == "robot") return r.robot_id();
  if (key == "campaign") return std::to_string(r.campaign());
  if (key == "outcome") return r.outcome();
  return "?";
}

v1::StatsReply reply_of(const v1::StatsRequest& request, std::vector<GroupTotals> groups) {
  std::sort(groups.begin(), groups.end(),
            [](const GroupTotals& a, const GroupTotals& b) { return key_less(a.key, b.key); });
  v1::StatsReply reply;
  *reply.mutable_group_by() = request.group_by();
  std::uint32_t total = 0;
  for (const GroupTotals& g : groups) {
    v1::StatsRow* row = reply.add_rows();
    for (const std::string& k : g.key) row->add_key(k);
    const Interval ci = wilson_interval(g.successes, g.trials);
    row->set_trials(g.trials);
    row->set_successes(g.successes);
    row->set_success_rate(g.trials ? static_cast<double>(g.successes) / g.trials : 0);
    row->set_rate_low(ci.low);
    row->set_rate_high(ci.high);
    row->set_time_to_success_p10(g.time_to_success_p10);
    row->set_time_to_success_median(g.time_to_success_median);
    row->set_time_to_success_p90(g.time_to_success_p90);
    row->set_time_to_success_mean(g.time_to_success_mean);
    row->set_duration_mean(g.duration_mean);
    row->set_max_force_median(g.max_force_median);
    for (const auto& [outcome, n] : g.outcomes) (*row->mutable_outcomes())[outcome] = n;
    row->set_reflex_triggers(g.reflex_triggers);
    row->set_reflex_seated(g.reflex_seated);
    total += g.trials;
  }
  reply.set_trials(total);
  return reply;
}

v1::StatsReply summarise(const std::vector<v1::TrialRecord>& records,
                         const v1::StatsRequest& request) {
  validate(request);
  std::vector<std::vector<const v1::TrialRecord*>> members;
  std::vector<GroupTotals> groups;
  std::map<std::vector<std::string>, std::size_t> index;
  for (const v1::TrialRecord& r : records) {
    if (!matches(r, request.filter()) || !counts_in_statistics(r.outcome())) continue;
    std::vector<std::string> key;
    for (const std::string& k : request.group_by()) key.push_back(key_value(r, k));
    const auto [it, inserted] = index.try_emplace(key, groups.size());
    if (inserted) {
      groups.push_back({});
      groups.back().key = std::move(key);
      members.emplace_back();
    }
    members[it->second].push_back(&r);
  }
  for (std::size_t i = 0; i < groups.size(); ++i) {
    GroupTotals& g = groups[i];
    std::vector<double> times, forces;
    double duration = 0;
    for (const v1::TrialRecord* r : members[i]) {
      if (r->success()) {
        ++g.successes;
        times.push_back(r->time_to_success());
      }
      forces.push_back(r->max_force());
      duration += r->duration();
      ++g.outcomes[r->outcome().empty() ? "unknown" : r->outcome()];
      g.reflex_triggers += r->reflex_triggers();
      g.reflex_seated += reflex_seated(*r);
    }
    g.trials = static_cast<std::uint32_t>(members[i].size());
    std::sort(times.begin(), times.end());
    std::sort(forces.begin(), forces.end());
    g.time_to_success_p10 = quantile(times, 0.1);
    g.time_to_success_median = quantile(times, 0.5);
    g.time_to_success_p90 = quantile(times, 0.9);
    double sum = 0;
    for (double t : times) sum += t;
    g.time_to_success_mean = times.empty() ? 0 : sum / static_cast<double>(times.size());
    g.duration_mean = g.trials ? duration / g.trials : 0;
    g.max_force_median = quantile(forces, 0.5);
  }
  return reply_of(request, std::move(groups));
}

}  // namespace seek::records
