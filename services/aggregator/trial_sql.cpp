#include "services/aggregator/trial_sql.h"

#include <algorithm>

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

std::string group_by(int keys, int extra = 0) {
  std::string positions;
  for (int i = 1; i <= keys + extra; ++i)
    positions += (positions.empty() ? " GROUP BY " : ", ") + std::to_string(i);
  return positions;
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

const char* const kInsertColumns =
    "trial_id, robot_id, campaign, skill_id, planner, samples, label, skill_family, success, "
    "outcome, feed_forward, time_to_success, duration, max_force, finished_at, received_at, "
    "reflex_triggers, reflex_seated, record";
const char* const kInsertParameters =
    "($1,$2,$3,$4,$5,$6,$7,$8,$9,$10,$11,$12,$13,$14,$15,$16,$17,$18,$19)";

std::vector<Value> insert_values(const v1::TrialRecord& r, double received_at) {
  return {r.trial_id(),
          r.robot_id(),
          static_cast<std::int64_t>(r.campaign()),
          r.skill_id(),
          r.planner(),
          static_cast<std::int64_t>(records::tshix_samples(r)),
          r.label(),
          r.skill_family(),
          static_cast<std::int64_t>(r.success()),
          r.outcome(),
          static_cast<std::int64_t>(!r.options().without_feed_forward()),
          r.time_to_success(),
          r.duration(),
          r.max_force(),
          r.finished_at(),
          received_at,
          static_cast<std::int64_t>(r.reflex_triggers()),
          static_cast<std::int64_t>(records::reflex_seated(r)),
          r.SerializeAsString()};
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

Query group_totals(const v1::StatsRequest& request) {
  Query q{"SELECT " + key_columns(request) +
              "count(*), sum(success), avg(duration), "
              "avg(CASE WHEN success = 1 THEN time_to_success END), sum(reflex_triggers), "
              "sum(reflex_seated) FROM trials",
          {}};
  add_filter(q, request.filter(), records::statistics_condition());
  q.text += group_by(request.group_by_size());
  // Without keys, an aggregate over no rows is still one row; no trials is no group.
  q.text += " HAVING count(*) > 0";
  return q;
}

Query group_outcomes(const v1::StatsRequest& request) {
  Query q{"SELECT " + key_columns(request) +
              "CASE WHEN outcome = '' THEN 'unknown' ELSE outcome END, count(*) FROM trials",
          {}};
  add_filter(q, request.filter(), records::statistics_condition());
  q.text += group_by(request.group_by_size(), 1);
  return q;
}

Query value_counts(const v1::StatsRequest& request, const std::string& column,
                   bool successes_only) {
  Query q{"SELECT " + key_columns(request) + column + ", count(*) FROM trials", {}};
  add_filter(q, request.filter(),
             records::statistics_condition() + (successes_only ? " AND success = 1" : ""));
  q.text += group_by(request.group_by_size(), 1);
  return q;
}

records::GroupTotals& GroupCollector::group(const std::vector<std::string>& key) {
  records::GroupTotals& g = groups_[key];
  g.key = key;
  return g;
}

void GroupCollector::add_time_to_success(const std::vector<std::string>& key, double value,
                                         std::uint64_t count) {
  counts_[key].times.emplace_back(value, count);
}

void GroupCollector::add_max_force(const std::vector<std::string>& key, double value,
                                   std::uint64_t count) {
  counts_[key].forces.emplace_back(value, count);
}

std::vector<records::GroupTotals> GroupCollector::take() {
  std::vector<records::GroupTotals> out;
  for (auto& [key, g] : groups_) {
    Counts& c = counts_[key];
    std::sort(c.times.begin(), c.times.end());
    std::sort(c.forces.begin(), c.forces.end());
    g.time_to_success_p10 = records::quantile_of_counts(c.times, 0.1);
    g.time_to_success_median = records::quantile_of_counts(c.times, 0.5);
    g.time_to_success_p90 = records::quantile_of_counts(c.times, 0.9);
    g.max_force_median = records::quantile_of_counts(c.forces, 0.5);
    out.push_back(std::move(g));
  }
  groups_.clear();
  counts_.clear();
  return out;
}

}  // namespace seek::aggregate::sql
