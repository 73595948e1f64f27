#pragma once
// Success statistics over trial outcomes: filtering, grouping, 95 % Wilson intervals and
// time-to-success quantiles. Pure functions of the records, shared by seek-aggregator (over
// its store) and seekctl stats (over local journals), so both report the same numbers.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "seek/v1/aggregator.pb.h"

namespace seek::records {

struct Interval {
  double low = 0, high = 0;
};

// The 95 % (z = 1.96) Wilson score interval of a binomial proportion; [0, 1] for no trials.
Interval wilson_interval(unsigned successes, unsigned trials, double z = 1.959963984540054);

// Type 7 quantile (linear between order statistics, numpy's default) of sorted values.
double quantile(const std::vector<double>& sorted, double q);

// The same quantile of values given as (value, how many) pairs sorted by value, without
// expanding them: how the stores compute quantiles from counts the database grouped.
double quantile_of_counts(const std::vector<std::pair<double, std::uint64_t>>& sorted, double q);

// The distribution-free interval of the median of sorted values: the order statistics
// x_(j) and x_(n+1-j) with j the largest rank such that P(Binomial(n, 1/2) < j) <= 0.025, which
// covers the median with at least 95 %. Nullopt below 6 values, where no such j exists.
std::optional<Interval> median_interval(const std::vector<double>& sorted);

// The group keys StatsRequest.group_by accepts, in their documented order.
const std::vector<std::string>& group_keys();

// Throws InputError naming group_by[i] for an unknown or repeated key.
void validate(const v1::StatsRequest& request);

bool matches(const v1::TrialRecord& record, const v1::TrialFilter& filter);
// TSHIX samples of a record: its options', or the planner's default where they are unset; 0 for
// other planners. The trial store's `samples` column and the statistics both use it.
std::uint32_t tshix_samples(const v1::TrialRecord& record);
// The record's reflex triggers that seated (of the first 16 it keeps).
std::uint32_t reflex_seated(const v1::TrialRecord& record);

// A record's value of a group key ("tshix", "300", "on", ...).
std::string key_value(const v1::TrialRecord& record, const std::string& key);

// One group's totals, however they were computed (from records here, in SQL by the stores).
struct GroupTotals {
  std::vector<std::string> key;  // in group_by order
  std::uint32_t trials = 0, successes = 0;
  double duration_mean = 0;
  double time_to_success_p10 = 0, time_to_success_median = 0, time_to_success_p90 = 0,
         time_to_success_mean = 0;  // over the successes; 0 without any
  double max_force_median = 0;
  std::map<std::string, std::uint32_t> outcomes;  // "unknown" for an outcome not named
  std::uint32_t reflex_triggers = 0, reflex_seated = 0;
};

// The reply for these groups: sorted by key (numbers as numbers), rates with Wilson intervals.
v1::StatsReply reply_of(const v1::StatsRequest& request, std::vector<GroupTotals> groups);

// One row per group of the records that match the filter: reply_of over the records' totals.
v1::StatsReply summarise(const std::vector<v1::TrialRecord>& records,
                         const v1::StatsRequest& request);

}  // namespace seek::records
