#include "services/aggregator/sqlite_trial_store.h"

#include <SQLiteCpp/SQLiteCpp.h>

#include <stdexcept>

#include "services/aggregator/trial_sql.h"
#include "services/records/outcome_classes.h"
#include "services/records/statistics.h"

namespace seek::aggregate {
namespace {

// Columns are what queries filter and count on; `record` is the whole TrialRecord (protobuf
// bytes). `skills` is the skill registry's.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS trials (
  trial_id        TEXT PRIMARY KEY,
  robot_id        TEXT NOT NULL,
  campaign        INTEGER NOT NULL,
  skill_id        TEXT NOT NULL,
  planner         TEXT NOT NULL,
  samples         INTEGER NOT NULL,
  label           TEXT NOT NULL,
  skill_family    TEXT NOT NULL DEFAULT '',
  success         INTEGER NOT NULL,
  outcome         TEXT NOT NULL DEFAULT '',
  feed_forward    INTEGER NOT NULL DEFAULT 1,
  time_to_success REAL NOT NULL DEFAULT 0,
  duration        REAL NOT NULL DEFAULT 0,
  max_force       REAL NOT NULL DEFAULT 0,
  finished_at     REAL NOT NULL,
  received_at     REAL NOT NULL,
  reflex_triggers INTEGER NOT NULL DEFAULT 0,
  reflex_seated   INTEGER NOT NULL DEFAULT 0,
  record          BLOB NOT NULL
) WITHOUT ROWID;
CREATE TABLE IF NOT EXISTS skills (
  family       TEXT NOT NULL,
  version      INTEGER NOT NULL,
  skill_id     TEXT NOT NULL,
  parent_id    TEXT NOT NULL,
  published_at REAL NOT NULL,
  skill        BLOB NOT NULL,
  PRIMARY KEY (family, version),
  UNIQUE (family, skill_id)
) WITHOUT ROWID;
)sql";

// SQLite::Exception carries SQLite's own message; the store adds which file.
[[noreturn]] void rethrow(const std::string& path, const std::exception& e) {
  throw std::runtime_error("trial store " + path + ": SQLite: " + e.what());
}

// `blob_at`: the position bound as bytes rather than text (insert's record).
void bind_all(SQLite::Statement& statement, const std::vector<sql::Value>& values,
              std::size_t blob_at = 0) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int at = static_cast<int>(i + 1);
    if (const auto* text = std::get_if<std::string>(&values[i])) {
      if (i + 1 == blob_at) {
        statement.bind(at, text->data(), static_cast<int>(text->size()));
      } else {
        statement.bind(at, *text);
      }
    } else if (const auto* integer = std::get_if<std::int64_t>(&values[i])) {
      statement.bind(at, *integer);
    } else {
      statement.bind(at, std::get<double>(values[i]));
    }
  }
}

std::vector<std::string> key_of(SQLite::Statement& row, int keys) {
  std::vector<std::string> key;
  for (int i = 0; i < keys; ++i) key.push_back(row.getColumn(i).getString());
  return key;
}

StoredSkill skill_row(SQLite::Statement& row) {
  const SQLite::Column blob = row.getColumn(3);
  return {row.getColumn(0).getString(), static_cast<std::uint32_t>(row.getColumn(1).getInt()),
          row.getColumn(2).getDouble(),
          std::string(static_cast<const char*>(blob.getBlob()),
                      static_cast<std::size_t>(blob.getBytes()))};
}

}  // namespace

SqliteTrialStore::SqliteTrialStore(const std::string& path) : path_(path) {
  try {
    db_ = std::make_unique<SQLite::Database>(
        path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE | SQLite::OPEN_FULLMUTEX, 5000);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot open the trial store " + path + ": " + e.what() +
                             " (check that its folder exists and is writable)");
  }
  try {
    db_->exec("PRAGMA journal_mode=WAL");
    db_->exec("PRAGMA synchronous=FULL");
    const int found = db_->execAndGet("PRAGMA user_version").getInt();
    if (found > kSchemaVersion) {
      throw std::runtime_error("schema version " + std::to_string(found) +
                               " is newer than this seek-aggregator's (" +
                               std::to_string(kSchemaVersion) + "); run a newer seek-aggregator");
    }
    SQLite::Transaction migration(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    migrate(found);
    db_->exec(kSchema);
    db_->exec(sql::rollup_tables(sql::Dialect::kSqlite));
    db_->exec(sql::kIndexes);
    db_->exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
    migration.commit();
  } catch (const SQLite::Exception& e) {
    rethrow(path, e);
  } catch (const std::exception& e) {
    throw std::runtime_error("trial store " + path + ": " + e.what());
  }
}

SqliteTrialStore::~SqliteTrialStore() = default;

void SqliteTrialStore::migrate(int found) {
  if (found == 0) return;  // a new file: kSchema makes it whole
  if (found < 2) {
    // Outcomes name the skill family an agent followed.
    db_->exec("ALTER TABLE trials ADD COLUMN skill_family TEXT NOT NULL DEFAULT ''");
  }
  if (found < 3) {
    // The columns statistics count on, filled from each stored record once.
    db_->exec(
        "ALTER TABLE trials ADD COLUMN outcome TEXT NOT NULL DEFAULT '';"
        "ALTER TABLE trials ADD COLUMN feed_forward INTEGER NOT NULL DEFAULT 1;"
        "ALTER TABLE trials ADD COLUMN time_to_success REAL NOT NULL DEFAULT 0;"
        "ALTER TABLE trials ADD COLUMN duration REAL NOT NULL DEFAULT 0;"
        "ALTER TABLE trials ADD COLUMN max_force REAL NOT NULL DEFAULT 0;");
    SQLite::Statement records(*db_, "SELECT record FROM trials");
    SQLite::Statement update(*db_,
                             "UPDATE trials SET outcome = $1, feed_forward = $2, "
                             "time_to_success = $3, duration = $4, max_force = $5 "
                             "WHERE trial_id = $6");
    while (records.executeStep()) {
      const SQLite::Column blob = records.getColumn(0);
      v1::TrialRecord r;
      if (!r.ParseFromArray(blob.getBlob(), blob.getBytes()))
        throw std::runtime_error("a stored record is corrupt; migration to version 3 stopped");
      bind_all(update, {r.outcome(), std::int64_t{!r.options().without_feed_forward()},
                        r.time_to_success(), r.duration(), r.max_force(), r.trial_id()});
      update.exec();
      update.reset();
    }
  }
  if (found < 4) {
    // The hole-found reflex's counts, filled from each stored record once.
    db_->exec(
        "ALTER TABLE trials ADD COLUMN reflex_triggers INTEGER NOT NULL DEFAULT 0;"
        "ALTER TABLE trials ADD COLUMN reflex_seated INTEGER NOT NULL DEFAULT 0;");
    SQLite::Statement records(*db_, "SELECT record FROM trials");
    SQLite::Statement update(
        *db_, "UPDATE trials SET reflex_triggers = $1, reflex_seated = $2 WHERE trial_id = $3");
    while (records.executeStep()) {
      const SQLite::Column blob = records.getColumn(0);
      v1::TrialRecord r;
      if (!r.ParseFromArray(blob.getBlob(), blob.getBytes()))
        throw std::runtime_error("a stored record is corrupt; migration to version 4 stopped");
      bind_all(update, {std::int64_t{r.reflex_triggers()}, std::int64_t{records::reflex_seated(r)},
                        r.trial_id()});
      update.exec();
      update.reset();
    }
  }
  if (found < 5) {
    // Statistics read hourly rollups (trial_sql.h), filled from the stored trials once.
    db_->exec(sql::rollup_tables(sql::Dialect::kSqlite));
    db_->exec(sql::rollup_backfill(sql::Dialect::kSqlite));
  }
}

std::vector<bool> SqliteTrialStore::insert(const std::vector<v1::TrialRecord>& records,
                                           double received_at) {
  std::lock_guard lock(mutex_);
  try {
    // Rolled back by the destructor unless committed.
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement insert(*db_, sql::insert_trials(1) + " ON CONFLICT (trial_id) DO NOTHING");
    std::vector<bool> added;
    std::vector<const v1::TrialRecord*> new_trials;
    for (const v1::TrialRecord& r : records) {
      const std::vector<sql::Value> values = sql::insert_values(r, received_at);
      bind_all(insert, values, values.size());
      added.push_back(insert.exec() == 1);
      insert.reset();
      if (added.back()) new_trials.push_back(&r);
    }
    const sql::RollupRows rollups = sql::rollup_rows(new_trials);
    for (const auto& [text, rows] : {std::pair{sql::hour_upsert(1), &rollups.hours},
                                     std::pair{sql::value_upsert(1), &rollups.values}}) {
      SQLite::Statement upsert(*db_, text);
      for (const std::vector<sql::Value>& row : *rows) {
        bind_all(upsert, row);
        upsert.exec();
        upsert.reset();
      }
    }
    transaction.commit();
    return added;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

std::vector<v1::TrialRecord> SqliteTrialStore::select(const v1::TrialFilter& f,
                                                      std::uint32_t limit) const {
  const sql::Query q = sql::select_records(f, limit);
  std::lock_guard lock(mutex_);
  try {
    SQLite::Statement query(*db_, q.text);
    bind_all(query, q.values);
    std::vector<v1::TrialRecord> records;
    while (query.executeStep()) {
      const SQLite::Column record = query.getColumn(0);
      v1::TrialRecord& r = records.emplace_back();
      if (!r.ParseFromArray(record.getBlob(), record.getBytes())) {
        throw std::runtime_error("trial store " + path_ + ": a stored record is corrupt");
      }
    }
    return records;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

v1::StatsReply SqliteTrialStore::stats(const v1::StatsRequest& request) const {
  records::validate(request);
  const int keys = request.group_by_size();
  sql::GroupCollector groups;
  std::lock_guard lock(mutex_);
  try {
    const sql::Query totals = sql::group_outcome_totals(request);
    SQLite::Statement t(*db_, totals.text);
    bind_all(t, totals.values);
    while (t.executeStep()) {
      sql::GroupCollector::OutcomeTotals o;
      o.trials = static_cast<std::uint64_t>(t.getColumn(keys + 1).getInt64());
      o.successes = static_cast<std::uint64_t>(t.getColumn(keys + 2).getInt64());
      o.duration_sum = t.getColumn(keys + 3).getDouble();
      o.time_to_success_sum = t.getColumn(keys + 4).getDouble();
      o.reflex_triggers = static_cast<std::uint64_t>(t.getColumn(keys + 5).getInt64());
      o.reflex_seated = static_cast<std::uint64_t>(t.getColumn(keys + 6).getInt64());
      groups.add_outcome(key_of(t, keys), t.getColumn(keys).getString(), o);
    }
    for (const sql::Quantity quantity : {sql::Quantity::kTimeToSuccess, sql::Quantity::kMaxForce}) {
      const sql::Query q = sql::value_counts(request, quantity);
      SQLite::Statement v(*db_, q.text);
      bind_all(v, q.values);
      while (v.executeStep()) {
        groups.add_value(key_of(v, keys), quantity, v.getColumn(keys).getDouble(),
                         static_cast<std::uint64_t>(v.getColumn(keys + 1).getInt64()));
      }
    }
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
  return records::reply_of(request, groups.take());
}

std::int64_t SqliteTrialStore::count() const {
  std::lock_guard lock(mutex_);
  try {
    return db_->execAndGet("SELECT count(*) FROM trials").getInt64();
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

RollupCheck SqliteTrialStore::check_rollups() {
  std::lock_guard lock(mutex_);
  try {
    // IMMEDIATE: the write lock from the start, so no insert lands between check and rebuild.
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    db_->exec(sql::expected_rollups(sql::Dialect::kSqlite));
    RollupCheck check;
    check.hour_rows_wrong = db_->execAndGet(sql::disagreeing_hour_rows()).getInt64();
    check.value_rows_wrong = db_->execAndGet(sql::disagreeing_value_rows()).getInt64();
    if (!check.agreed()) db_->exec(sql::rebuild_rollups());
    check.hour_rows = db_->execAndGet("SELECT count(*) FROM expected_hours").getInt64();
    check.value_rows = db_->execAndGet("SELECT count(*) FROM expected_hour_values").getInt64();
    db_->exec("DROP TABLE temp.expected_hours; DROP TABLE temp.expected_hour_values");
    transaction.commit();
    return check;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

StoredSkill SqliteTrialStore::add_skill(const std::string& family, const std::string& skill_id,
                                        const std::string& parent_id, const std::string& skill,
                                        double now) {
  std::lock_guard lock(mutex_);
  try {
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement existing(*db_,
                               "SELECT family, version, published_at, skill FROM skills "
                               "WHERE family = $1 AND skill_id = $2");
    bind_all(existing, {family, skill_id});
    if (existing.executeStep()) return skill_row(existing);
    SQLite::Statement next(*db_,
                           "SELECT coalesce(max(version), 0) + 1 FROM skills WHERE family = $1");
    bind_all(next, {family});
    next.executeStep();
    const auto version = static_cast<std::uint32_t>(next.getColumn(0).getInt());
    SQLite::Statement insert(*db_,
                             "INSERT INTO skills (family, version, skill_id, parent_id, "
                             "published_at, skill) VALUES ($1,$2,$3,$4,$5,$6)");
    bind_all(insert, {family, std::int64_t{version}, skill_id, parent_id, now, skill}, 6);
    insert.exec();
    transaction.commit();
    return {family, version, now, skill};
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

std::vector<StoredSkill> SqliteTrialStore::skills(const std::string& family) const {
  std::lock_guard lock(mutex_);
  try {
    SQLite::Statement query(*db_, family.empty()
                                      ? "SELECT family, version, published_at, skill FROM skills "
                                        "ORDER BY family, version"
                                      : "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = $1 ORDER BY version");
    if (!family.empty()) bind_all(query, {family});
    std::vector<StoredSkill> out;
    while (query.executeStep()) out.push_back(skill_row(query));
    return out;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

std::optional<StoredSkill> SqliteTrialStore::skill(const std::string& family,
                                                   std::uint32_t version) const {
  std::lock_guard lock(mutex_);
  try {
    SQLite::Statement query(*db_, version == 0
                                      ? "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = $1 ORDER BY version DESC LIMIT 1"
                                      : "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = $1 AND version = $2");
    if (version == 0) {
      bind_all(query, {family});
    } else {
      bind_all(query, {family, std::int64_t{version}});
    }
    if (!query.executeStep()) return std::nullopt;
    return skill_row(query);
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

}  // namespace seek::aggregate
