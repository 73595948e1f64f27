#pragma once
// The SQL both trial stores run. SQLite 3.40 and PostgreSQL 15 read the same text: parameters
// are $1, $2, ... numbered in order of appearance (SQLite binds them by that position), and
// only functions both have are used. A store adds only what its dialect lacks or does better
// (PostgreSQL's percentile_cont; SQLite streams sorted columns for the quantiles instead).

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "seek/v1/aggregator.pb.h"
#include "services/aggregator/statistics.h"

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
// record's bytes are the last parameter ($13).
extern const char* const kInsertColumns;
std::vector<Value> insert_values(const v1::TrialRecord& record, double received_at);

// " WHERE ..." for the filter's set fields and `also` (nothing when there are none).
void add_filter(Query& query, const v1::TrialFilter& filter, const std::string& also = "");

// SELECT record ... in select()'s order.
Query select_records(const v1::TrialFilter& filter, std::uint32_t limit);

// Per group: the keys (k0, k1, ...), trials, successes, mean duration, mean time to success
// (NULL without successes), then `extra` columns; groups with no trial are not returned.
Query group_totals(const v1::StatsRequest& request, const std::string& extra = "");
// Per group and outcome: the keys, the outcome ("unknown" when empty), trials.
Query group_outcomes(const v1::StatsRequest& request);
// The keys and one column's values, ascending; `successes_only` for time to success.
Query sorted_values(const v1::StatsRequest& request, const std::string& column,
                    bool successes_only);

// Gathers the groups' totals from the queries' rows, in any order.
class GroupCollector {
 public:
  GroupTotals& group(const std::vector<std::string>& key);
  std::vector<GroupTotals> take();

 private:
  std::map<std::vector<std::string>, GroupTotals> groups_;
};

}  // namespace seek::aggregate::sql
