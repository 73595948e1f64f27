#pragma once
// The aggregator's store: one SQLite file of trial outcomes, keyed by trial id.
//
// Durability: WAL journal with synchronous=FULL, so a transaction that has returned survives a
// kill -9 or power loss; seek-aggregator acknowledges an outcome to its agent only after that.
// Idempotence: INSERT OR IGNORE on the trial id, so a republished outcome is stored once.
// Schema: PRAGMA user_version (kSchemaVersion); an older file is migrated, a newer one refused.
// Thread-safe: one connection behind a mutex (writes come from one thread, in batches).

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "seek/v1/aggregator.pb.h"

namespace SQLite {
class Database;
}

namespace seek::aggregate {

class TrialStore {
 public:
  static constexpr int kSchemaVersion = 2;

  // Opens or creates the file. Throws std::runtime_error naming it and what to do.
  explicit TrialStore(const std::string& path);
  ~TrialStore();
  TrialStore(const TrialStore&) = delete;
  TrialStore& operator=(const TrialStore&) = delete;

  // Stores the records not stored yet, in one durable transaction. Returns how many were new.
  int insert(const std::vector<v1::TrialRecord>& records, double received_at);

  // Records matching the filter's stored columns (skill prefix, planner, robot, samples,
  // campaign, label, skill family, time window), newest first when `limit` > 0 (then at most
  // `limit`).
  std::vector<v1::TrialRecord> select(const v1::TrialFilter& filter, std::uint32_t limit = 0) const;

  std::int64_t count() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::unique_ptr<SQLite::Database> db_;  // SQLiteCpp: RAII statements and transactions
  mutable std::mutex mutex_;
};

}  // namespace seek::aggregate
