#include "services/aggregator/trial_sql.h"

#include <algorithm>
#include <cmath>

#include "services/base/planner_names.h"
#include "services/records/outcome_classes.h"

namespace seek::aggregate::sql {
namespace {

// A group key's value as statistics.cpp's key_value() gives it, from the stored columns.
std::string key_expression(const std::string& key) {
  if (key == "label") return "CASE WHEN label = '' THEN '-' ELSE label END";
  if (key == "skill") return "skill_id";
  if (key == "planner") return "CASE WHEN planner = '' THEN '-' ELSE planner END";
  if (key == "samples") {
    return "CASE WHEN planner = '" + std::string(planner_name(PlannerKind::kTshix)) +
           "' THEN CAST(samples AS TEXT) ELSE '-' END";
  }
  if (key == "feed_forward") return "CASE WHEN feed_forward = 1 THEN 'on' ELSE 'off' END";
  if (key == "robot") return "robot_id";
  if (key == "campaign") return "CAST(campaign AS TEXT)";
  if (key == "outcome") return "outcome";
  return "'?'";  // records::validate() refuses unknown keys before any query is made
}

// "k0_expr AS k0, k1_expr AS k1, " and "1, 2" for GROUP BY.
std::string key_columns(const v1::StatsRequest& request) {
  std::string columns;
  for (int i = 0; i < request.group_by_size(); ++i)
    columns += key_expression(request.group_by(i)) + " AS k" + std::to_string(i) + ", ";
  return columns;
}

// The columns filters and group keys read, in the trials' and both rollups' order.
constexpr const char* kKeyColumns =
    "robot_id, campaign, skill_id, planner, samples, label, skill_family, success, outcome, "
    "feed_forward";
constexpr int kKeyColumnCount = 10;

std::vector<Value> key_values(const v1::TrialRecord& r) {
  return {r.robot_id(),
          static_cast<std::int64_t>(r.campaign()),
          r.skill_id(),
          r.planner(),
          static_cast<std::int64_t>(records::tshix_samples(r)),
          r.label(),
          r.skill_family(),
          static_cast<std::int64_t>(r.success()),
          r.outcome(),
          static_cast<std::int64_t>(!r.options().without_feed_forward())};
}

std::string positions(int from, int to) {
  std::string out;
  for (int i = from; i <= to; ++i) out += (out.empty() ? "" : ", ") + std::to_string(i);
  return out;
}

// "($1,...,$c),($c+1,...)": `rows` tuples of `columns` parameters.
std::string tuples(int rows, int columns) {
  std::string out;
  for (int r = 0; r < rows; ++r) {
    out += r ? ",(" : "(";
    for (int c = 1; c <= columns; ++c)
      out += (c > 1 ? ",$" : "$") + std::to_string(r * columns + c);
    out += ")";
  }
  return out;
}

std::string joined(const std::vector<std::string>& terms, const std::string& separator) {
  std::string out;
  for (const std::string& term : terms) out += (out.empty() ? "" : separator) + term;
  return out;
}

std::string group_by(int keys, int extra = 0) {
  return keys + extra > 0 ? " GROUP BY " + positions(1, keys + extra) : "";
}

// The first hour that starts at or after t.
std::int64_t first_hour_from(double t) {
  const std::int64_t h = hour_of(t);
  return 3600.0 * static_cast<double>(h) < t ? h + 1 : h;
}

// What a request reads: a rollup over the whole hours of its time range (none when the range
// holds no whole hour) and the raw trials at the range's edges (none when it is unbounded).
// Appends "(SELECT <rollup> UNION ALL SELECT <raw>) AS source" with each part's filter.
void add_source(Query& q, const v1::StatsRequest& request, const std::string& rollup_select,
                const std::string& rollup_condition, const std::string& raw_select,
                const std::string& raw_condition) {
  const v1::TrialFilter& f = request.filter();
  const bool since = f.since() > 0, until = f.until() > 0;
  const std::int64_t first = since ? first_hour_from(f.since()) : 0;
  const std::int64_t end = until ? hour_of(f.until()) : 0;
  const bool rollup = !(since && until && first >= end);
  q.text += "(";
  if (rollup) {
    std::vector<std::string> hours;
    if (!rollup_condition.empty()) hours.push_back(rollup_condition);
    if (since) hours.push_back("hour >= " + q.next_parameter(first));
    if (until) hours.push_back("hour < " + q.next_parameter(end));
    q.text += rollup_select;
    v1::TrialFilter whole_hours = f;
    whole_hours.clear_since();
    whole_hours.clear_until();
    add_filter(q, whole_hours, joined(hours, " AND "));
  }
  if (!rollup || since || until) {
    std::string edges = raw_condition;
    if (rollup) {
      std::vector<std::string> outside;
      if (since)
        outside.push_back("finished_at < " + q.next_parameter(3600.0 * static_cast<double>(first)));
      if (until)
        outside.push_back("finished_at >= " + q.next_parameter(3600.0 * static_cast<double>(end)));
      edges += " AND (" + joined(outside, " OR ") + ")";
    }
    q.text += std::string(rollup ? " UNION ALL " : "") + raw_select;
    add_filter(q, f, edges);
  }
  q.text += ") AS source";
}

// "k0, k1, " for the outer query.
std::string key_names(int keys) {
  std::string names;
  for (int i = 0; i < keys; ++i) names += "k" + std::to_string(i) + ", ";
  return names;
}

}  // namespace

std::string Query::next_parameter(Value value) {
  values.push_back(std::move(value));
  return "$" + std::to_string(values.size());
}

const char* const kIndexes = R"sql(
CREATE INDEX IF NOT EXISTS trials_by_finish ON trials (finished_at);
CREATE INDEX IF NOT EXISTS trials_by_robot ON trials (robot_id, finished_at);
CREATE INDEX IF NOT EXISTS trials_by_skill ON trials (skill_id, finished_at);
CREATE INDEX IF NOT EXISTS trials_by_planner ON trials (planner, samples, finished_at);
CREATE INDEX IF NOT EXISTS trials_by_label ON trials (label, finished_at);
CREATE INDEX IF NOT EXISTS trials_by_family ON trials (skill_family, finished_at);
)sql";

std::string insert_trials(int rows) {
  return std::string("INSERT INTO trials (trial_id, ") + kKeyColumns +
         ", time_to_success, duration, max_force, finished_at, received_at, reflex_triggers, "
         "reflex_seated, record) VALUES " +
         tuples(rows, kKeyColumnCount + 9);
}

std::vector<Value> insert_values(const v1::TrialRecord& r, double received_at) {
  std::vector<Value> values{r.trial_id()};
  const std::vector<Value> keys = key_values(r);
  values.insert(values.end(), keys.begin(), keys.end());
  values.insert(values.end(),
                {r.time_to_success(), r.duration(), r.max_force(), r.finished_at(), received_at,
                 static_cast<std::int64_t>(r.reflex_triggers()),
                 static_cast<std::int64_t>(records::reflex_seated(r)), r.SerializeAsString()});
  return values;
}

void add_filter(Query& q, const v1::TrialFilter& f, const std::string& also) {
  std::vector<std::string> terms;
  if (!also.empty()) terms.push_back(also);
  if (!f.skill_id().empty()) {
    const std::string p = q.next_parameter(f.skill_id());
    terms.push_back("substr(skill_id, 1, length(CAST(" + p + " AS TEXT))) = " + p);
  }
  if (!f.planner().empty()) terms.push_back("planner = " + q.next_parameter(f.planner()));
  if (!f.robot_id().empty()) terms.push_back("robot_id = " + q.next_parameter(f.robot_id()));
  if (f.samples() > 0)
    terms.push_back("samples = " + q.next_parameter(static_cast<std::int64_t>(f.samples())));
  if (f.campaign() != 0)
    terms.push_back("campaign = " + q.next_parameter(static_cast<std::int64_t>(f.campaign())));
  if (!f.label().empty()) terms.push_back("label = " + q.next_parameter(f.label()));
  if (!f.skill_family().empty())
    terms.push_back("skill_family = " + q.next_parameter(f.skill_family()));
  if (f.since() > 0) terms.push_back("finished_at >= " + q.next_parameter(f.since()));
  if (f.until() > 0) terms.push_back("finished_at < " + q.next_parameter(f.until()));
  for (std::size_t i = 0; i < terms.size(); ++i) q.text += (i ? " AND " : " WHERE ") + terms[i];
}

Query select_records(const v1::TrialFilter& filter, std::uint32_t limit) {
  Query q{"SELECT record FROM trials", {}};
  add_filter(q, filter);
  if (limit > 0) {
    q.text += " ORDER BY finished_at DESC, trial_id LIMIT " +
              q.next_parameter(static_cast<std::int64_t>(limit));
  } else {
    q.text += " ORDER BY trial_id";
  }
  return q;
}

std::int64_t hour_of(double t) {
  // Exact, though t / 3600 rounds: just below an hour's start the step to the next double
  // divided by 3600 exceeds half the quotient's step, so the quotient never rounds up onto it.
  return static_cast<std::int64_t>(std::floor(t / 3600));
}

std::string rollup_tables(Dialect dialect) {
  const std::string text = dialect == Dialect::kPostgres ? "TEXT COLLATE \"C\"" : "TEXT";
  const std::string keys =
      "robot_id " + text + " NOT NULL, campaign BIGINT NOT NULL, skill_id " + text +
      " NOT NULL, planner " + text + " NOT NULL, samples BIGINT NOT NULL, label " + text +
      " NOT NULL, skill_family " + text + " NOT NULL, success INTEGER NOT NULL, outcome " + text +
      " NOT NULL, feed_forward INTEGER NOT NULL, hour BIGINT NOT NULL";
  return "CREATE TABLE IF NOT EXISTS trial_hours (" + keys +
         ", trials BIGINT NOT NULL, successes BIGINT NOT NULL, duration_sum DOUBLE PRECISION NOT "
         "NULL, time_to_success_sum DOUBLE PRECISION NOT NULL, reflex_triggers BIGINT NOT NULL, "
         "reflex_seated BIGINT NOT NULL, PRIMARY KEY (hour, " +
         kKeyColumns + "));\nCREATE TABLE IF NOT EXISTS trial_hour_values (" + keys +
         ", quantity INTEGER NOT NULL, value DOUBLE PRECISION NOT NULL, trials BIGINT NOT NULL, "
         "PRIMARY KEY (quantity, hour, " +
         kKeyColumns + ", value));\n";
}

std::string hour_upsert(int rows) {
  return std::string("INSERT INTO trial_hours (") + kKeyColumns +
         ", hour, trials, successes, duration_sum, time_to_success_sum, reflex_triggers, "
         "reflex_seated) VALUES " +
         tuples(rows, kKeyColumnCount + 7) + " ON CONFLICT (hour, " + kKeyColumns +
         ") DO UPDATE SET trials = trial_hours.trials + excluded.trials, "
         "successes = trial_hours.successes + excluded.successes, "
         "duration_sum = trial_hours.duration_sum + excluded.duration_sum, "
         "time_to_success_sum = trial_hours.time_to_success_sum + excluded.time_to_success_sum, "
         "reflex_triggers = trial_hours.reflex_triggers + excluded.reflex_triggers, "
         "reflex_seated = trial_hours.reflex_seated + excluded.reflex_seated";
}

std::string value_upsert(int rows) {
  return std::string("INSERT INTO trial_hour_values (") + kKeyColumns +
         ", hour, quantity, value, trials) VALUES " + tuples(rows, kKeyColumnCount + 4) +
         " ON CONFLICT (quantity, hour, " + kKeyColumns +
         ", value) DO UPDATE SET trials = trial_hour_values.trials + excluded.trials";
}

RollupRows rollup_rows(const std::vector<const v1::TrialRecord*>& added) {
  struct HourSums {
    std::int64_t trials = 0, successes = 0;
    double duration = 0, time_to_success = 0;
    std::int64_t reflex_triggers = 0, reflex_seated = 0;
  };
  // Keyed by the key columns and the hour (then the quantity and value): one upsert row each, as
  // one statement may not update a row twice.
  std::map<std::vector<Value>, HourSums> hours;
  std::map<std::vector<Value>, std::int64_t> values;
  for (const v1::TrialRecord* r : added) {
    if (!records::counts_in_statistics(r->outcome())) continue;
    std::vector<Value> key = key_values(*r);
    key.emplace_back(hour_of(r->finished_at()));
    HourSums& h = hours[key];
    ++h.trials;
    h.successes += r->success();
    h.duration += r->duration();
    h.time_to_success += r->success() ? r->time_to_success() : 0.0;
    h.reflex_triggers += r->reflex_triggers();
    h.reflex_seated += records::reflex_seated(*r);
    const auto count = [&](Quantity quantity, double value) {
      std::vector<Value> at = key;
      at.insert(at.end(), {static_cast<std::int64_t>(quantity), value});
      ++values[at];
    };
    if (r->success()) count(Quantity::kTimeToSuccess, r->time_to_success());
    count(Quantity::kMaxForce, r->max_force());
  }
  RollupRows rows;
  for (const auto& [key, h] : hours) {
    std::vector<Value>& row = rows.hours.emplace_back(key);
    row.insert(row.end(), {h.trials, h.successes, h.duration, h.time_to_success, h.reflex_triggers,
                           h.reflex_seated});
  }
  for (const auto& [key, trials] : values) {
    std::vector<Value>& row = rows.values.emplace_back(key);
    row.emplace_back(trials);
  }
  return rows;
}

std::string rollup_backfill(Dialect dialect, const std::string& hours, const std::string& values) {
  // hour_of() in SQL. SQLite's CAST truncates toward zero: the floor, for times after 1970.
  const std::string hour = dialect == Dialect::kPostgres
                               ? "CAST(floor(finished_at / 3600) AS BIGINT)"
                               : "CAST(finished_at / 3600 AS INTEGER)";
  const std::string counting = " FROM trials WHERE " + records::statistics_condition();
  const std::string keys = std::string(kKeyColumns) + ", ";
  const std::string by_key_and_hour = " GROUP BY " + positions(1, kKeyColumnCount + 1);
  const std::string value_groups = by_key_and_hour + ", " + std::to_string(kKeyColumnCount + 3);
  return "INSERT INTO " + hours + " (" + keys +
         "hour, trials, successes, duration_sum, time_to_success_sum, reflex_triggers, "
         "reflex_seated) SELECT " +
         keys + hour +
         ", count(*), sum(success), sum(duration), "
         "sum(CASE WHEN success = 1 THEN time_to_success ELSE 0 END), sum(reflex_triggers), "
         "sum(reflex_seated)" +
         counting + by_key_and_hour + ";\nINSERT INTO " + values + " (" + keys +
         "hour, quantity, value, trials) SELECT " + keys + hour + ", 0, time_to_success, count(*)" +
         counting + " AND success = 1" + value_groups + ";\nINSERT INTO " + values + " (" + keys +
         "hour, quantity, value, trials) SELECT " + keys + hour + ", 1, max_force, count(*)" +
         counting + value_groups + ";\n";
}

std::string expected_rollups(Dialect dialect) {
  // Named in the temporary schema, so that no permanent table of the name can be dropped.
  const std::string temp = dialect == Dialect::kPostgres ? "pg_temp." : "temp.";
  return "DROP TABLE IF EXISTS " + temp + "expected_hours;\nDROP TABLE IF EXISTS " + temp +
         "expected_hour_values;\n"
         "CREATE TEMP TABLE expected_hours AS SELECT * FROM trial_hours WHERE 1 = 0;\n"
         "CREATE TEMP TABLE expected_hour_values AS SELECT * FROM trial_hour_values WHERE 1 = "
         "0;\n" +
         rollup_backfill(dialect, "expected_hours", "expected_hour_values");
}

namespace {

// Rows of `a` that `b` lacks, in the columns given.
std::string rows_missing(const std::string& columns, const std::string& a, const std::string& b) {
  return "SELECT " + columns + " FROM " + a + " EXCEPT SELECT " + columns + " FROM " + b;
}

// The keys in either table that the other lacks or holds otherwise: a row that differs counts
// once.
std::string disagreeing(const std::string& key, const std::string& columns, const std::string& kept,
                        const std::string& expected) {
  return "SELECT count(*) FROM (SELECT " + key + " FROM (" + rows_missing(columns, kept, expected) +
         ") AS extra UNION SELECT " + key + " FROM (" + rows_missing(columns, expected, kept) +
         ") AS missing) AS d";
}

}  // namespace

std::string disagreeing_hour_rows() {
  const std::string key = std::string(kKeyColumns) + ", hour";
  // Sums rounded to the microsecond: NUMERIC, which both databases round alike.
  return disagreeing(key,
                     key +
                         ", trials, successes, reflex_triggers, reflex_seated, "
                         "round(CAST(duration_sum AS NUMERIC), 6) AS d, "
                         "round(CAST(time_to_success_sum AS NUMERIC), 6) AS t",
                     "trial_hours", "expected_hours");
}

std::string disagreeing_value_rows() {
  const std::string key = std::string(kKeyColumns) + ", hour, quantity, value";
  return disagreeing(key, key + ", trials", "trial_hour_values", "expected_hour_values");
}

std::string rebuild_rollups() {
  return "DELETE FROM trial_hours;\nDELETE FROM trial_hour_values;\n"
         "INSERT INTO trial_hours SELECT * FROM expected_hours;\n"
         "INSERT INTO trial_hour_values SELECT * FROM expected_hour_values;\n";
}

Query group_outcome_totals(const v1::StatsRequest& request) {
  const int keys = request.group_by_size();
  const std::string outcome = "CASE WHEN outcome = '' THEN 'unknown' ELSE outcome END AS o, ";
  Query q{"SELECT " + key_names(keys) +
              "o, sum(n), sum(successes), sum(duration), sum(time_to_success), "
              "sum(reflex_triggers), sum(reflex_seated) FROM ",
          {}};
  add_source(q, request,
             "SELECT " + key_columns(request) + outcome +
                 "trials AS n, successes, duration_sum AS duration, time_to_success_sum AS "
                 "time_to_success, reflex_triggers, reflex_seated FROM trial_hours",
             "",
             "SELECT " + key_columns(request) + outcome +
                 "1 AS n, success AS successes, duration, CASE WHEN success = 1 THEN "
                 "time_to_success ELSE 0 END AS time_to_success, reflex_triggers, reflex_seated "
                 "FROM trials",
             records::statistics_condition());
  q.text += group_by(keys, 1);
  return q;
}

Query value_counts(const v1::StatsRequest& request, Quantity quantity) {
  const int keys = request.group_by_size();
  const bool times = quantity == Quantity::kTimeToSuccess;
  Query q{"SELECT " + key_names(keys) + "v, sum(n) FROM ", {}};
  const std::string which = "quantity = " + std::to_string(static_cast<std::int64_t>(quantity));
  add_source(q, request,
             "SELECT " + key_columns(request) + "value AS v, trials AS n FROM trial_hour_values",
             which,
             "SELECT " + key_columns(request) + (times ? "time_to_success" : "max_force") +
                 " AS v, 1 AS n FROM trials",
             records::statistics_condition() + (times ? " AND success = 1" : ""));
  q.text += group_by(keys, 1);
  return q;
}

void GroupCollector::add_outcome(const std::vector<std::string>& key, const std::string& outcome,
                                 const OutcomeTotals& t) {
  Sums& g = groups_[key];
  g.totals.key = key;
  g.totals.trials += static_cast<std::uint32_t>(t.trials);
  g.totals.successes += static_cast<std::uint32_t>(t.successes);
  g.totals.outcomes[outcome] += static_cast<std::uint32_t>(t.trials);
  g.totals.reflex_triggers += static_cast<std::uint32_t>(t.reflex_triggers);
  g.totals.reflex_seated += static_cast<std::uint32_t>(t.reflex_seated);
  g.duration += t.duration_sum;
  g.time_to_success += t.time_to_success_sum;
}

void GroupCollector::add_value(const std::vector<std::string>& key, Quantity quantity, double value,
                               std::uint64_t count) {
  Sums& g = groups_[key];
  (quantity == Quantity::kTimeToSuccess ? g.times : g.forces).emplace_back(value, count);
}

std::vector<records::GroupTotals> GroupCollector::take() {
  std::vector<records::GroupTotals> out;
  for (auto& [key, g] : groups_) {
    if (g.totals.trials == 0) continue;
    records::GroupTotals& t = g.totals;
    t.duration_mean = g.duration / t.trials;
    t.time_to_success_mean = t.successes ? g.time_to_success / t.successes : 0;
    std::sort(g.times.begin(), g.times.end());
    std::sort(g.forces.begin(), g.forces.end());
    t.time_to_success_p10 = records::quantile_of_counts(g.times, 0.1);
    t.time_to_success_median = records::quantile_of_counts(g.times, 0.5);
    t.time_to_success_p90 = records::quantile_of_counts(g.times, 0.9);
    t.max_force_median = records::quantile_of_counts(g.forces, 0.5);
    out.push_back(std::move(t));
  }
  groups_.clear();
  return out;
}

}  // namespace seek::aggregate::sql
