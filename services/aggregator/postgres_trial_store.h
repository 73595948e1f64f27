#pragma once
// The trial store on a PostgreSQL server, which several aggregators share (libpqxx).
//
// Exactly once: INSERT ... ON CONFLICT (trial_id) DO NOTHING in one transaction per batch,
// and insert() returns only after COMMIT; a commit whose outcome is unknown (the connection
// went mid-commit) throws, so the batch is not acknowledged and its republication is skipped
// if it did land. Schema: the seek_schema table lists the migrations applied; they run under
// an advisory lock, so aggregators starting together migrate once.
//
// Connection loss: a broken connection is dropped and every call after it reconnects, no more
// often than a backoff that doubles from 0.1 s to 5 s; until then calls throw and reachable()
// is false. Thread-safe: one connection behind a mutex.

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "services/aggregator/trial_store.h"

namespace seek::aggregate {

class PostgresTrialStore final : public TrialStore {
 public:
  // 1: trials (with the columns statistics count on), skills, the filters' indexes.
  static constexpr int kSchemaVersion = 3;

  // Connects and migrates. Throws std::runtime_error naming the server and what to do.
  explicit PostgresTrialStore(const std::string& uri);
  ~PostgresTrialStore() override;

  std::vector<bool> insert(const std::vector<v1::TrialRecord>& records,
                           double received_at) override;
  std::vector<v1::TrialRecord> select(const v1::TrialFilter& filter,
                                      std::uint32_t limit = 0) const override;
  v1::StatsReply stats(const v1::StatsRequest& request) const override;
  std::int64_t count() const override;
  bool reachable() const override;
  const std::string& name() const override { return name_; }

  StoredSkill add_skill(const std::string& family, const std::string& skill_id,
                        const std::string& parent_id, const std::string& skill,
                        double now) override;
  std::vector<StoredSkill> skills(const std::string& family) const override;
  std::optional<StoredSkill> skill(const std::string& family, std::uint32_t version) const override;

 private:
  // Runs `work` on the connection, (re)connecting first if it is due; a failure to reach the
  // server drops the connection and becomes std::runtime_error naming the server.
  struct Connection;  // the pqxx::connection
  template <class Work>
  auto with_connection(Work&& work) const;

  std::string uri_, name_;
  mutable std::mutex mutex_;
  mutable std::unique_ptr<Connection> connection_;
  mutable std::chrono::steady_clock::time_point next_attempt_{};
  mutable std::chrono::milliseconds backoff_{0};
  mutable std::string last_error_;
};

}  // namespace seek::aggregate
