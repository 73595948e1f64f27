#include "services/aggregator/trial_store.h"

#include <SQLiteCpp/SQLiteCpp.h>

#include <stdexcept>

#include "services/aggregator/statistics.h"

namespace seek::aggregate {
namespace {

// Columns are what queries filter on; `record` is the whole TrialRecord (protobuf bytes).
// `skills` is the skill registry's (skill_registry.h): one schema for the file.
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS trials (
  trial_id     TEXT PRIMARY KEY,
  robot_id     TEXT NOT NULL,
  campaign     INTEGER NOT NULL,
  skill_id     TEXT NOT NULL,
  planner      TEXT NOT NULL,
  samples      INTEGER NOT NULL,
  label        TEXT NOT NULL,
  skill_family TEXT NOT NULL DEFAULT '',
  success      INTEGER NOT NULL,
  finished_at  REAL NOT NULL,
  received_at  REAL NOT NULL,
  record       BLOB NOT NULL
) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS trials_by_finish ON trials (finished_at);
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

// Version 1 to 2: outcomes name the skill family an agent followed.
constexpr const char* kMigrateFrom1 =
    "ALTER TABLE trials ADD COLUMN skill_family TEXT NOT NULL DEFAULT ''";

// SQLite::Exception carries SQLite's own message; the store adds which file.
[[noreturn]] void rethrow(const std::string& path, const std::exception& e) {
  throw std::runtime_error("trial store " + path + ": SQLite: " + e.what());
}

}  // namespace

TrialStore::TrialStore(const std::string& path) : path_(path) {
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
    if (found == 1) db_->exec(kMigrateFrom1);
    db_->exec(kSchema);
    db_->exec("PRAGMA user_version=" + std::to_string(kSchemaVersion));
    migration.commit();
  } catch (const SQLite::Exception& e) {
    rethrow(path, e);
  } catch (const std::exception& e) {
    throw std::runtime_error("trial store " + path + ": " + e.what());
  }
}

TrialStore::~TrialStore() = default;

int TrialStore::insert(const std::vector<v1::TrialRecord>& records, double received_at) {
  std::lock_guard lock(mutex_);
  try {
    // Rolled back by the destructor unless committed.
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement insert(
        *db_,
        "INSERT OR IGNORE INTO trials (trial_id, robot_id, campaign, skill_id, "
        "planner, samples, label, success, finished_at, received_at, record, skill_family) "
        "VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
    int added = 0;
    for (const v1::TrialRecord& r : records) {
      const std::string bytes = r.SerializeAsString();
      insert.bind(1, r.trial_id());
      insert.bind(2, r.robot_id());
      insert.bind(3, static_cast<std::int64_t>(r.campaign()));
      insert.bind(4, r.skill_id());
      insert.bind(5, r.planner());
      insert.bind(6, static_cast<std::int64_t>(tshix_samples(r)));
      insert.bind(7, r.label());
      insert.bind(8, static_cast<std::int64_t>(r.success()));
      insert.bind(9, r.finished_at());
      insert.bind(10, received_at);
      insert.bind(11, bytes.data(), static_cast<int>(bytes.size()));
      insert.bind(12, r.skill_family());
      added += insert.exec();
      insert.reset();
      insert.clearBindings();
    }
    transaction.commit();
    return added;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

std::vector<v1::TrialRecord> TrialStore::select(const v1::TrialFilter& f,
                                                std::uint32_t limit) const {
  std::string sql = "SELECT record FROM trials WHERE 1";
  if (!f.skill_id().empty()) sql += " AND substr(skill_id, 1, length(:skill)) = :skill";
  if (!f.planner().empty()) sql += " AND planner = :planner";
  if (!f.robot_id().empty()) sql += " AND robot_id = :robot";
  if (f.samples() > 0) sql += " AND samples = :samples";
  if (f.campaign() != 0) sql += " AND campaign = :campaign";
  if (!f.label().empty()) sql += " AND label = :label";
  if (!f.skill_family().empty()) sql += " AND skill_family = :family";
  if (f.since() > 0) sql += " AND finished_at >= :since";
  if (f.until() > 0) sql += " AND finished_at < :until";
  sql += limit > 0 ? " ORDER BY finished_at DESC, trial_id LIMIT :limit" : " ORDER BY trial_id";
  std::lock_guard lock(mutex_);
  try {
    SQLite::Statement query(*db_, sql);
    // Only the parameters the query names are bound.
    auto bind = [&](const char* name, auto value) {
      if (const int index = query.getIndex(name); index > 0) query.bind(index, value);
    };
    bind(":skill", f.skill_id());
    bind(":planner", f.planner());
    bind(":robot", f.robot_id());
    bind(":samples", static_cast<std::int64_t>(f.samples()));
    bind(":campaign", static_cast<std::int64_t>(f.campaign()));
    bind(":label", f.label());
    bind(":family", f.skill_family());
    bind(":since", f.since());
    bind(":until", f.until());
    bind(":limit", static_cast<std::int64_t>(limit));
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

std::int64_t TrialStore::count() const {
  std::lock_guard lock(mutex_);
  try {
    return db_->execAndGet("SELECT count(*) FROM trials").getInt64();
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

}  // namespace seek::aggregate
