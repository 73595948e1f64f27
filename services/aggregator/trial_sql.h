#pragma once
// The SQL both trial stores run. SQLite 3.40 and PostgreSQL 15 read the same text: parameters
// are $1, $2, ... numbered in order of appearance (SQLite binds them by that position), and
// only functions both have are used.
//
// Statistics are grouped and counted by the database in hash aggregates, which PostgreSQL
// also runs in parallel: totals per group and outcome, and, for the quantiles, how many trials
// had each value (time to success and peak force are recorded at the control cycle's
// resolution). quantile_of_counts() turns those counts into the exact type 7 quantiles. An
// ordered-set aggregate (percentile_cont) would sort every row instead, and cannot run in
// parallel. The value counts bound what rollups save: a key's hour holds as many value rows as
// distinct values, so times to success, nearly all distinct, compress little.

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

// Rows per multi-row statement: PostgreSQL takes at most 65535 parameters in one.
constexpr int kBatchRows = 1000;

// "INSERT INTO trials (...) VALUES" with `rows` tuples of parameters, and a record's values for
// one tuple; its bytes are the tuple's last.
std::string insert_trials(int rows);
std::vector<Value> insert_values(const v1::TrialRecord& record, double received_at);

// " WHERE ..." for the filter's set fields and `also` (nothing when there are none).
void add_filter(Query& query, const v1::TrialFilter& filter, const std::string& also = "");

// SELECT record ... in select()'s order.
Query select_records(const v1::TrialFilter& filter, std::uint32_t limit);

// Statistics read hourly rollups for the whole hours of a request's time range, and the raw
// trials only for the partial hours at its edges; they stay exact because counts and value
// counts add. Both rollups are kept in the insert's transaction, for the trials that count in
// statistics (records::counts_in_statistics), keyed by the columns filters and groups read:
//   trial_hours        the hour's trials, successes, sums of duration and time to success, and
//                      reflex counts, per key and outcome;
//   trial_hour_values  how many trials had each value of a quantity (time to success of the
//                      successes, peak force of all), per key and hour.
// Hour h holds the trials finished in [3600 h, 3600 (h + 1)) unix seconds, exactly.
std::int64_t hour_of(double unix_seconds);

enum class Quantity : std::int64_t { kTimeToSuccess = 0, kMaxForce = 1 };

// Where the two stores' SQL differs.
enum class Dialect { kSqlite, kPostgres };

// The rollups' tables (PostgreSQL's text columns sort bytewise, as SQLite's do).
std::string rollup_tables(Dialect dialect);
// What new trials add to the rollups: one row per key and hour for trial_hours, one per key,
// hour, quantity and value for trial_hour_values, summed over those of the trials that count.
struct RollupRows {
  std::vector<std::vector<Value>> hours, values;
};
RollupRows rollup_rows(const std::vector<const v1::TrialRecord*>& added);
// The upserts adding `rows` of them.
std::string hour_upsert(int rows);
std::string value_upsert(int rows);
// The rollups filled from the stored trials (a migration, or a benchmark's generated rows),
// into the tables named (temporary ones, for a check).
std::string rollup_backfill(Dialect dialect, const std::string& hours = "trial_hours",
                            const std::string& values = "trial_hour_values");

// seek-aggregator --check-rollups: the rollups as the stored trials give them go into the
// temporary tables expected_hours and expected_hour_values. Each count query gives how many
// keys disagree: a row missing on either side, or different (sums compared to 1e-6 s, since
// additions in another order round apart). rebuild replaces the kept rollups with those.
std::string expected_rollups(Dialect dialect);
std::string disagreeing_hour_rows();
std::string disagreeing_value_rows();
std::string rebuild_rollups();

// Per group and outcome: the keys (k0, k1, ...), the outcome ("unknown" when empty), trials,
// successes, sum of durations, sum of the successes' times to success, reflex triggers, seated
// triggers. Groups with no trial are not returned.
Query group_outcome_totals(const v1::StatsRequest& request);
// Per group and value of the quantity: the keys, the value, trials.
Query value_counts(const v1::StatsRequest& request, Quantity quantity);

// Gathers the groups' totals from the queries' rows, in any order, then finishes them.
class GroupCollector {
 public:
  struct OutcomeTotals {
    std::uint64_t trials = 0, successes = 0;
    double duration_sum = 0, time_to_success_sum = 0;
    std::uint64_t reflex_triggers = 0, reflex_seated = 0;
  };
  void add_outcome(const std::vector<std::string>& key, const std::string& outcome,
                   const OutcomeTotals& totals);
  void add_value(const std::vector<std::string>& key, Quantity quantity, double value,
                 std::uint64_t count);
  // The groups with their means and quantiles computed.
  std::vector<records::GroupTotals> take();

 private:
  struct Sums {
    records::GroupTotals totals;
    double duration = 0, time_to_success = 0;
    std::vector<std::pair<double, std::uint64_t>> times, forces;
  };
  std::map<std::vector<std::string>, Sums> groups_;
};

}  // namespace seek::aggregate::sql
