#pragma once
// The aggregator's store: trial outcomes keyed by trial id, and the skill registry's versions.
// Two backends share this interface and the SQL of trial_sql.h: SQLite, one file beside one
// aggregator (the embedded default), and PostgreSQL, which several aggregators share.
//
// Both promise the same:
// - Durability: insert() returns only once its transaction is committed; seek-aggregator
//   acknowledges an outcome to its agent only after that.
// - Idempotence: a trial id already stored is skipped, so a republished outcome is stored once
//   however many aggregators receive it.
// - Versioned schema: an older schema is migrated at open, a newer one refused.
// - Statistics in the database: stats() groups and counts in SQL, never parsing records.
// Errors are std::runtime_error naming the store; InputError is the request's fault.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seek/v1/aggregator.pb.h"

namespace seek::aggregate {

// A skill registry row: the skill as stored (protobuf bytes) and where it sits in its family.
struct StoredSkill {
  std::string family;
  std::uint32_t version = 0;
  double published_at = 0;
  std::string skill;
};

// What check_rollups() found: rows of the kept rollups that disagreed with the stored trials
// (missing, extra or different), and the rows the rebuilt rollups hold.
struct RollupCheck {
  std::int64_t hour_rows = 0, value_rows = 0;
  std::int64_t hour_rows_wrong = 0, value_rows_wrong = 0;
  bool agreed() const { return hour_rows_wrong == 0 && value_rows_wrong == 0; }
};

class TrialStore {
 public:
  virtual ~TrialStore() = default;

  // Stores the records not stored yet, in one committed transaction. Returns which of them were
  // new, in order (the others were stored before, by this aggregator or another).
  virtual std::vector<bool> insert(const std::vector<v1::TrialRecord>& records,
                                   double received_at) = 0;

  // Records matching the filter (skill prefix, planner, robot, samples, campaign, label, skill
  // family, time window): by trial id, or newest first when `limit` > 0 (then at most `limit`).
  virtual std::vector<v1::TrialRecord> select(const v1::TrialFilter& filter,
                                              std::uint32_t limit = 0) const = 0;

  // statistics.h's summarise(), computed by the database. Throws InputError for a bad group key.
  virtual v1::StatsReply stats(const v1::StatsRequest& request) const = 0;

  virtual std::int64_t count() const = 0;

  // Recomputes the rollups statistics read from the stored trials, counts the rows where the
  // kept ones disagree, and, if any do, replaces them: one transaction, with inserts held off
  // until it ends.
  virtual RollupCheck check_rollups() = 0;

  // False while the database cannot be reached (a PostgreSQL server down or cut off); true
  // again once it is, after reconnecting.
  virtual bool reachable() const = 0;

  // The file, or the URI without its password: for logs and errors.
  virtual const std::string& name() const = 0;

  // The skill registry's rows (skill_registry.h validates what it publishes). add_skill gives
  // the next version of the family unless the family already has this skill id, in which case
  // it returns that row: publishing is idempotent.
  virtual StoredSkill add_skill(const std::string& family, const std::string& skill_id,
                                const std::string& parent_id, const std::string& skill,
                                double now) = 0;
  virtual std::vector<StoredSkill> skills(const std::string& family) const = 0;
  // The version (0: the newest); nullopt if the family or version is unknown.
  virtual std::optional<StoredSkill> skill(const std::string& family,
                                           std::uint32_t version) const = 0;
};

// `database`: a postgresql:// (or postgres://) URI, or a SQLite file path. Throws
// std::runtime_error naming the store and what to do.
std::unique_ptr<TrialStore> open_trial_store(const std::string& database);

// Whether `database` names a PostgreSQL server rather than a file.
bool is_postgresql_uri(const std::string& database);

}  // namespace seek::aggregate
