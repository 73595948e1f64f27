#pragma once
// The SQL both trial stores run. SQLite 3.40 and PostgreSQL 15 read the same text: parameters
// are $1, $2, ... numbered in order of appearance (SQLite binds them by that position), and
// only functions both have are used.
//
// Statistics are grouped and counted by the database in hash aggregates, which PostgreSQL
// also runs in parallel: totals per group, trials per outcome, and, for the quantiles, how many
// trials had each value (time to success and peak force are recorded at the control cycle's
// resolution, so a group holds far fewer distinct values than trials). quantile_of_counts()
// turns those counts into the exact type 7 quantiles. An ordered-set aggregate
// (percentile_cont) would sort every row instead, and cannot run in parallel.

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "seek/v1/aggregator.pb.h"
#include "services/records/statistics.h"

namespace seek::aggregate::sql {

using Value = std::variant<std::string, std::int64_t, double>;

struct Query {
  std::string text;
  std::vector<Value> values;  // $1, $2, ... in order
  std::string next_parameter(Value value);
};

// The indexes that fit TrialFilter's filters and the time range, for both stores.
extern const char* const kIndexes;

// The stored columns besides `record`, in insert order, and their values for a record; the
// record's bytes are the last parameter ($19).
extern const char* const kInsertColumns;
extern const char* const kInsertParameters;  // "($1, ..., $19)", one per column
std::vector<Value> insert_values(const v1::TrialRecord& record, double received_at);

// " WHERE ..." for the filter's set fields and `also` (nothing when there are none).
void add_filter(Query& query, const v1::TrialFilter& filter, const std::string& also = "");

// SELECT record ... in select()'s order.
Query select_records(const v1::TrialFilter& filter, std::uint32_t limit);

// Per group: the keys (k0, k1, ...), trials, successes, mean duration, mean time to success
// (NULL without successes), reflex triggers, seated triggers; groups with no trial are not
// returned.
Query group_totals(const v1::StatsRequest& request);
// Per group and outcome: the keys, the outcome ("unknown" when empty), trials.
Query group_outcomes(const v1::StatsRequest& request);
// Per group and value of `column`: the keys, the value, trials; `successes_only` for time to
// success.
Query value_counts(const v1::StatsRequest& request, const std::string& column, bool successes_only);

// Gathers the groups' totals from the queries' rows, in any order, then finishes them.
class GroupCollector {
 public:
  records::GroupTotals& group(const std::vector<std::string>& key);
  void add_time_to_success(const std::vector<std::string>& key, double value, std::uint64_t count);
  void add_max_force(const std::vector<std::string>& key, double value, std::uint64_t count);
  // The groups with their quantiles computed.
  std::vector<records::GroupTotals> take();

 private:
  struct Counts {
    std::vector<std::pair<double, std::uint64_t>> times, forces;
  };
  std::map<std::vector<std::string>, records::GroupTotals> groups_;
  std::map<std::vector<std::string>, Counts> counts_;
};

}  // namespace seek::aggregate::sql
