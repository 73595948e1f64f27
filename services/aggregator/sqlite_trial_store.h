#pragma once
// The trial store in one SQLite file: the embedded default, one aggregator beside it.
//
// Durability: WAL journal with synchronous=FULL, so a committed transaction survives a kill -9
// or power loss. Idempotence: INSERT OR IGNORE on the trial id. Schema: PRAGMA user_version
// (kSchemaVersion); an older file is migrated in one transaction, a newer one refused.
// Thread-safe: one connection behind a mutex (writes come from one thread, in batches).

#include <memory>
#include <mutex>
#include <string>

#include "services/aggregator/trial_store.h"

namespace SQLite {
class Database;
}

namespace seek::aggregate {

class SqliteTrialStore final : public TrialStore {
 public:
  // 1: trials and skills; 2: skill_family; 3: the columns statistics group and count on
  // (outcome, feed_forward, time_to_success, duration, max_force) and the filters' indexes.
  static constexpr int kSchemaVersion = 5;

  // Opens or creates the file. Throws std::runtime_error naming it and what to do.
  explicit SqliteTrialStore(const std::string& path);
  ~SqliteTrialStore() override;

  std::vector<bool> insert(const std::vector<v1::TrialRecord>& records,
                           double received_at) override;
  std::vector<v1::TrialRecord> select(const v1::TrialFilter& filter,
                                      std::uint32_t limit = 0) const override;
  v1::StatsReply stats(const v1::StatsRequest& request) const override;
  std::int64_t count() const override;
  RollupCheck check_rollups() override;
  bool reachable() const override { return true; }
  const std::string& name() const override { return path_; }

  StoredSkill add_skill(const std::string& family, const std::string& skill_id,
                        const std::string& parent_id, const std::string& skill,
                        double now) override;
  std::vector<StoredSkill> skills(const std::string& family) const override;
  std::optional<StoredSkill> skill(const std::string& family, std::uint32_t version) const override;

 private:
  void migrate(int found);

  std::string path_;
  std::unique_ptr<SQLite::Database> db_;  // SQLiteCpp: RAII statements and transactions
  mutable std::mutex mutex_;
};

}  // namespace seek::aggregate
