#pragma once
// The trial store on a PostgreSQL server, which several aggregators share (libpqxx).
//
// Exactly once: INSERT ... ON CONFLICT (trial_id) DO NOTHING in one transaction per batch,
// and insert() returns only after COMMIT; a commit whose outcome is unknown (the connection
// went mid-commit) throws, so the batch is not acknowledged and its republication is skipped
// if it did land. Schema: the seek_schema table lists the migrations applied; they run under
// an advisory lock, so aggregators starting together migrate once.
//
// Connections: one for writes (insert, add_skill) and a small pool for reads (statistics,
// listings, the registry's reads), so that the dashboard's and gRPC's reads never queue behind
// the fleet listener's writes. Readers take a free connection, else wait for one in turn; each
// is opened when first needed. Thread-safe.
//
// Connection loss: a broken connection is dropped and every call after it reconnects, no more
// often than a backoff (shared by the connections) that doubles from 0.1 s to 5 s; until then
// calls throw and reachable() is false. A read that finds its connection broken (the server
// restarted since it was last used) reconnects and runs once more; a write does not: its
// batch stays unacknowledged and is sent again.

#include <array>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "services/aggregator/trial_store.h"

namespace seek::aggregate {

class PostgresTrialStore final : public TrialStore {
 public:
  // 1: trials (with the columns statistics count on), skills, the filters' indexes; 2: the
  // reflex counts; 3: the hourly rollups statistics read.
  static constexpr int kSchemaVersion = 3;
  static constexpr int kReadConnections = 3;

  // Connects and migrates. Throws std::runtime_error naming the server and what to do.
  explicit PostgresTrialStore(const std::string& uri);
  ~PostgresTrialStore() override;

  std::vector<bool> insert(const std::vector<v1::TrialRecord>& records,
                           double received_at) override;
  std::vector<v1::TrialRecord> select(const v1::TrialFilter& filter,
                                      std::uint32_t limit = 0) const override;
  v1::StatsReply stats(const v1::StatsRequest& request) const override;
  std::int64_t count() const override;
  RollupCheck check_rollups() override;
  bool reachable() const override;
  const std::string& name() const override { return name_; }

  StoredSkill add_skill(const std::string& family, const std::string& skill_id,
                        const std::string& parent_id, const std::string& skill,
                        double now) override;
  std::vector<StoredSkill> skills(const std::string& family) const override;
  std::optional<StoredSkill> skill(const std::string& family, std::uint32_t version) const override;

 private:
  struct Connection;  // the pqxx::connection
  struct Slot {
    std::mutex mutex;
    std::unique_ptr<Connection> connection;
  };
  enum class Use { kWrite, kRead };
  // Runs `work` on a connection for the use, (re)connecting first if it is due; a failure to
  // reach the server drops the connection and becomes std::runtime_error naming the server.
  template <class Work>
  auto with_connection(Use use, Work&& work) const;
  template <class Work>
  auto on_slot(Slot& slot, Use use, Work&& work) const;
  // Opens the slot's connection, unless the server's backoff says not yet.
  void connect(Slot& slot) const;

  std::string uri_, name_;
  // When the server may next be tried: one backoff for all connections.
  mutable std::mutex backoff_mutex_;
  mutable std::chrono::steady_clock::time_point next_attempt_{};
  mutable std::chrono::milliseconds backoff_{0};
  mutable std::string last_error_;
  mutable Slot writer_;
  mutable std::array<Slot, kReadConnections> readers_;
  mutable std::atomic<unsigned> next_reader_{0};
};

}  // namespace seek::aggregate
