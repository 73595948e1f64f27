#include "services/aggregator/postgres_trial_store.h"
#include "services/aggregator/sqlite_trial_store.h"
#include "services/aggregator/trial_store.h"

namespace seek::aggregate {

bool is_postgresql_uri(const std::string& database) {
  return database.rfind("postgresql://", 0) == 0 || database.rfind("postgres://", 0) == 0;
}

std::unique_ptr<TrialStore> open_trial_store(const std::string& database) {
  if (is_postgresql_uri(database)) return std::make_unique<PostgresTrialStore>(database);
  return std::make_unique<SqliteTrialStore>(database);
}

}  // namespace seek::aggregate
