#include "services/aggregator/trial_store.h"

#include <stdexcept>

#include "services/aggregator/statistics.h"

namespace seek::aggregate {
namespace {

// Columns are what queries filter on; `record` is the whole TrialRecord (protobuf bytes).
constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS trials (
  trial_id     TEXT PRIMARY KEY,
  robot_id     TEXT NOT NULL,
  campaign     INTEGER NOT NULL,
  skill_id     TEXT NOT NULL,
  planner      TEXT NOT NULL,
  samples      INTEGER NOT NULL,
  label        TEXT NOT NULL,
  success      INTEGER NOT NULL,
  finished_at  REAL NOT NULL,
  received_at  REAL NOT NULL,
  record       BLOB NOT NULL
) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS trials_by_finish ON trials (finished_at);
)sql";

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &statement_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("SQLite: cannot prepare: ") + sqlite3_errmsg(db));
    }
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  void bind(int i, const std::string& v) {
    sqlite3_bind_text(statement_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bind(int i, std::int64_t v) { sqlite3_bind_int64(statement_, i, v); }
  void bind(int i, double v) { sqlite3_bind_double(statement_, i, v); }
  void bind_blob(int i, const std::string& v) {
    sqlite3_bind_blob(statement_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  // SQLITE_ROW or SQLITE_DONE; anything else throws.
  int step() {
    const int rc = sqlite3_step(statement_);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
      throw std::runtime_error(std::string("SQLite: ") + sqlite3_errmsg(db_));
    return rc;
  }
  void reset() {
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  sqlite3_stmt* get() { return statement_; }

 private:
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace

TrialStore::TrialStore(const std::string& path) : path_(path) {
  if (sqlite3_open_v2(path.c_str(), &db_,
                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_FULLMUTEX,
                      nullptr) != SQLITE_OK) {
    const std::string reason = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    throw std::runtime_error("cannot open the trial store " + path + ": " + reason +
                             " (check that its folder exists and is writable)");
  }
  sqlite3_busy_timeout(db_, 5000);
  try {
    execute("PRAGMA journal_mode=WAL");
    execute("PRAGMA synchronous=FULL");
    Statement version(db_, "PRAGMA user_version");
    version.step();
    const int found = sqlite3_column_int(version.get(), 0);
    if (found > kSchemaVersion) {
      throw std::runtime_error("schema version " + std::to_string(found) +
                               " is newer than this seek-aggregator's (" +
                               std::to_string(kSchemaVersion) + "); run a newer seek-aggregator");
    }
    execute("BEGIN IMMEDIATE");
    execute(kSchema);
    execute(("PRAGMA user_version=" + std::to_string(kSchemaVersion)).c_str());
    execute("COMMIT");
  } catch (const std::exception& e) {
    sqlite3_close(db_);
    throw std::runtime_error("trial store " + path + ": " + e.what());
  }
}

TrialStore::~TrialStore() { sqlite3_close(db_); }

void TrialStore::execute(const char* sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string reason = error ? error : sqlite3_errmsg(db_);
    sqlite3_free(error);
    throw std::runtime_error("SQLite: " + reason);
  }
}

int TrialStore::insert(const std::vector<v1::TrialRecord>& records, double received_at) {
  std::lock_guard lock(mutex_);
  execute("BEGIN IMMEDIATE");
  int added = 0;
  try {
    Statement insert(db_,
                     "INSERT OR IGNORE INTO trials (trial_id, robot_id, campaign, skill_id, "
                     "planner, samples, label, "
                     "success, finished_at, received_at, record) VALUES (?,?,?,?,?,?,?,?,?,?,?)");
    for (const v1::TrialRecord& r : records) {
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
      insert.bind_blob(11, r.SerializeAsString());
      insert.step();
      added += sqlite3_changes(db_);
      insert.reset();
    }
    execute("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return added;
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
  if (f.since() > 0) sql += " AND finished_at >= :since";
  if (f.until() > 0) sql += " AND finished_at < :until";
  sql += limit > 0 ? " ORDER BY finished_at DESC, trial_id LIMIT :limit" : " ORDER BY trial_id";
  std::lock_guard lock(mutex_);
  Statement query(db_, sql.c_str());
  auto bind = [&](const char* name, auto value) {
    const int i = sqlite3_bind_parameter_index(query.get(), name);
    if (i > 0) query.bind(i, value);
  };
  bind(":skill", f.skill_id());
  bind(":planner", f.planner());
  bind(":robot", f.robot_id());
  bind(":samples", static_cast<std::int64_t>(f.samples()));
  bind(":campaign", static_cast<std::int64_t>(f.campaign()));
  bind(":label", f.label());
  bind(":since", f.since());
  bind(":until", f.until());
  bind(":limit", static_cast<std::int64_t>(limit));
  std::vector<v1::TrialRecord> records;
  while (query.step() == SQLITE_ROW) {
    const void* blob = sqlite3_column_blob(query.get(), 0);
    const int bytes = sqlite3_column_bytes(query.get(), 0);
    v1::TrialRecord& r = records.emplace_back();
    if (!r.ParseFromArray(blob, bytes))
      throw std::runtime_error("trial store " + path_ + ": a stored record is corrupt");
  }
  return records;
}

std::int64_t TrialStore::count() const {
  std::lock_guard lock(mutex_);
  Statement query(db_, "SELECT count(*) FROM trials");
  query.step();
  return sqlite3_column_int64(query.get(), 0);
}

}  // namespace seek::aggregate
