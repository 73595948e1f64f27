#include "services/aggregator/postgres_trial_store.h"

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <pqxx/pqxx>
#include <set>
#include <stdexcept>

#include "services/aggregator/trial_sql.h"
#include "services/base/wall_clock.h"
#include "services/records/outcome_classes.h"
#include "services/records/statistics.h"

namespace seek::aggregate {

struct PostgresTrialStore::Connection {
  explicit Connection(const std::string& uri) : connection(uri) {}
  pqxx::connection connection;
};

namespace {

// Text columns order bytewise (COLLATE "C"), as SQLite's do, so both stores list alike.
constexpr const char* kSchemaV1 = R"sql(
CREATE TABLE trials (
  trial_id        TEXT COLLATE "C" PRIMARY KEY,
  robot_id        TEXT COLLATE "C" NOT NULL,
  campaign        BIGINT NOT NULL,
  skill_id        TEXT COLLATE "C" NOT NULL,
  planner         TEXT COLLATE "C" NOT NULL,
  samples         BIGINT NOT NULL,
  label           TEXT COLLATE "C" NOT NULL,
  skill_family    TEXT COLLATE "C" NOT NULL,
  success         INTEGER NOT NULL,
  outcome         TEXT COLLATE "C" NOT NULL,
  feed_forward    INTEGER NOT NULL,
  time_to_success DOUBLE PRECISION NOT NULL,
  duration        DOUBLE PRECISION NOT NULL,
  max_force       DOUBLE PRECISION NOT NULL,
  finished_at     DOUBLE PRECISION NOT NULL,
  received_at     DOUBLE PRECISION NOT NULL,
  record          BYTEA NOT NULL
);
CREATE TABLE skills (
  family       TEXT COLLATE "C" NOT NULL,
  version      INTEGER NOT NULL,
  skill_id     TEXT COLLATE "C" NOT NULL,
  parent_id    TEXT NOT NULL,
  published_at DOUBLE PRECISION NOT NULL,
  skill        BYTEA NOT NULL,
  PRIMARY KEY (family, version),
  UNIQUE (family, skill_id)
);
)sql";

// Version 2: the hole-found reflex's counts (filled from the stored records by fill_reflex_counts).
constexpr const char* kSchemaV2 = R"sql(
ALTER TABLE trials ADD COLUMN reflex_triggers BIGINT NOT NULL DEFAULT 0,
                   ADD COLUMN reflex_seated BIGINT NOT NULL DEFAULT 0;
)sql";

// Any number; the key of the advisory lock aggregators migrate under.
constexpr long kMigrationLock = 0x5eec;

// Where a URI's user info ends: libpq ends it at the first '@' before any '/', so a password
// may hold '?' or ':'. npos when the URI has none.
std::size_t user_info_end(const std::string& uri, std::size_t authority) {
  const auto end = uri.find_first_of("@/", authority);
  return end != std::string::npos && uri[end] == '@' ? end : std::string::npos;
}

// postgresql://user:secret@host/db?sslpassword=x -> postgresql://user@host/db, for logs and
// errors: no password of the URI is ever shown.
std::string without_password(const std::string& uri) {
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return uri;
  std::string shown = uri;
  const auto authority = scheme + 3;
  if (const auto at = user_info_end(shown, authority); at != std::string::npos) {
    const auto colon = shown.find(':', authority);
    if (colon < at) shown.erase(colon, at - colon);
  }
  // Query parameters (password, sslpassword) go whole. The query starts after the hosts.
  const auto after_user = user_info_end(shown, authority);
  const auto query = shown.find('?', after_user == std::string::npos ? authority : after_user + 1);
  if (query == std::string::npos) return shown;
  std::string kept;
  std::size_t start = query + 1;
  while (start <= shown.size()) {
    const auto end = std::min(shown.find('&', start), shown.size());
    const std::string parameter = shown.substr(start, end - start);
    const std::string key = parameter.substr(0, parameter.find('='));
    const bool secret = key.size() >= 8 && key.compare(key.size() - 8, 8, "password") == 0;
    if (!secret && !parameter.empty()) kept += (kept.empty() ? "" : "&") + parameter;
    start = end + 1;
  }
  return shown.substr(0, query) + (kept.empty() ? "" : "?" + kept);
}

// The hosts a URI names, as libpq tries them: "a:5432, b:5433", or libpq's default.
std::string hosts_of(const std::string& uri) {
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return uri;
  auto start = scheme + 3;
  if (const auto at = user_info_end(uri, start); at != std::string::npos) start = at + 1;
  const auto path = uri.find_first_of("/?", start);
  std::string hosts = uri.substr(start, path == std::string::npos ? path : path - start);
  if (hosts.empty()) return "the local socket";
  std::string listed;
  for (std::size_t from = 0; from <= hosts.size();) {
    const auto comma = std::min(hosts.find(',', from), hosts.size());
    listed += (listed.empty() ? "" : ", ") + hosts.substr(from, comma - from);
    from = comma + 1;
  }
  return listed;
}

// libpq's messages span lines ("...refused\n\tIs the server running..."); logs want one.
std::string one_line(std::string text) {
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\t', ' ');
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// libpq takes text parameters; numbers as their shortest round-trip text.
std::vector<std::string> as_text(const std::vector<sql::Value>& values) {
  std::vector<std::string> texts;
  for (const sql::Value& v : values) {
    if (const auto* text = std::get_if<std::string>(&v)) {
      texts.push_back(*text);
    } else if (const auto* integer = std::get_if<std::int64_t>(&v)) {
      texts.push_back(std::to_string(*integer));
    } else {
      texts.push_back(fmt::format("{}", std::get<double>(v)));
    }
  }
  return texts;
}

pqxx::result run(pqxx::transaction_base& tx, const sql::Query& q) {
  const std::vector<std::string> texts = as_text(q.values);
  return tx.exec_params(q.text, pqxx::prepare::make_dynamic_params(texts));
}

std::vector<std::string> key_of(const pqxx::row& row, int keys) {
  std::vector<std::string> key;
  for (int i = 0; i < keys; ++i) key.emplace_back(row[i].c_str());
  return key;
}

double number(const pqxx::field& field) { return field.is_null() ? 0 : field.as<double>(); }

std::string bytes_of(const pqxx::field& field) {
  const pqxx::binarystring bytes(field);
  return bytes.str();
}

StoredSkill skill_row(const pqxx::row& row) {
  return {row[0].c_str(), row[1].as<std::uint32_t>(), row[2].as<double>(), bytes_of(row[3])};
}

// bytea in its text form ("\\x" and hex), so that a statement's parameters are all text.
std::string bytea_text(const std::string& bytes) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string text = "\\x";
  text.reserve(2 + 2 * bytes.size());
  for (const char byte : bytes) {
    const auto b = static_cast<unsigned char>(byte);
    text += kHex[b >> 4];
    text += kHex[b & 15];
  }
  return text;
}

// Rows in multi-row statements of at most kBatchRows; `statement` gives the text for n rows.
void upsert_rows(pqxx::work& tx, const std::vector<std::vector<sql::Value>>& rows,
                 std::string (*statement)(int)) {
  for (std::size_t at = 0; at < rows.size(); at += sql::kBatchRows) {
    const std::size_t n = std::min<std::size_t>(sql::kBatchRows, rows.size() - at);
    std::vector<std::string> texts;
    for (std::size_t i = at; i < at + n; ++i)
      for (std::string& text : as_text(rows[i])) texts.push_back(std::move(text));
    tx.exec_params(statement(static_cast<int>(n)), pqxx::prepare::make_dynamic_params(texts));
  }
}

void fill_reflex_counts(pqxx::work& tx) {
  for (const pqxx::row& row : tx.exec("SELECT trial_id, record FROM trials")) {
    v1::TrialRecord r;
    const pqxx::binarystring bytes(row[1]);
    if (!r.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
      throw std::runtime_error("a stored record is corrupt; migration to version 2 stopped");
    tx.exec_params("UPDATE trials SET reflex_triggers = $1, reflex_seated = $2 WHERE trial_id = $3",
                   static_cast<std::int64_t>(r.reflex_triggers()),
                   static_cast<std::int64_t>(records::reflex_seated(r)), row[0].c_str());
  }
}

// Applies the migrations the database lacks, under an advisory lock.
void migrate(pqxx::connection& connection, const std::string& store) {
  pqxx::work tx(connection);
  tx.exec("SELECT pg_advisory_xact_lock(" + std::to_string(kMigrationLock) + ")");
  tx.exec(
      "CREATE TABLE IF NOT EXISTS seek_schema (version INTEGER PRIMARY KEY, "
      "applied_at DOUBLE PRECISION NOT NULL)");
  const int found = tx.exec1("SELECT coalesce(max(version), 0) FROM seek_schema")[0].as<int>();
  if (found > PostgresTrialStore::kSchemaVersion) {
    throw std::runtime_error(fmt::format(
        "PostgreSQL {}: schema version {} is newer than this seek-aggregator's ({}); run a "
        "newer seek-aggregator",
        store, found, PostgresTrialStore::kSchemaVersion));
  }
  // Migration N is applied to a schema at N - 1, in the same transaction as its record.
  // Version 3: statistics read hourly rollups (trial_sql.h), filled from the stored trials.
  const std::vector<std::string> migrations = {
      std::string(kSchemaV1) + sql::kIndexes, kSchemaV2,
      sql::rollup_tables(sql::Dialect::kPostgres) + sql::rollup_backfill(sql::Dialect::kPostgres)};
  for (int version = found + 1; version <= PostgresTrialStore::kSchemaVersion; ++version) {
    tx.exec(migrations[static_cast<std::size_t>(version - 1)]);
    if (version == 2) fill_reflex_counts(tx);
    tx.exec_params("INSERT INTO seek_schema (version, applied_at) VALUES ($1, $2)", version,
                   fmt::format("{}", unix_seconds()));
    spdlog::info("PostgreSQL {}: schema migrated to version {}", store, version);
  }
  tx.commit();
}

}  // namespace

template <class Work>
auto PostgresTrialStore::with_connection(Use use, Work&& work) const {
  if (use == Use::kWrite) {
    std::lock_guard lock(writer_.mutex);
    return on_slot(writer_, use, work);
  }
  const unsigned first = next_reader_.fetch_add(1);
  for (unsigned i = 0; i < readers_.size(); ++i) {
    Slot& slot = readers_[(first + i) % readers_.size()];
    std::unique_lock lock(slot.mutex, std::try_to_lock);
    if (lock.owns_lock()) return on_slot(slot, use, work);
  }
  Slot& slot = readers_[first % readers_.size()];  // all busy: wait in turn
  std::lock_guard lock(slot.mutex);
  return on_slot(slot, use, work);
}

void PostgresTrialStore::connect(Slot& slot) const {
  std::lock_guard lock(backoff_mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now < next_attempt_) {
    throw std::runtime_error(
        fmt::format("PostgreSQL {} is unreachable ({}); the next attempt is in {:.1f} s", name_,
                    last_error_, std::chrono::duration<double>(next_attempt_ - now).count()));
  }
  try {
    slot.connection = std::make_unique<Connection>(uri_);
    if (backoff_.count() > 0) spdlog::info("reconnected to PostgreSQL {}", name_);
    backoff_ = std::chrono::milliseconds(0);
  } catch (const pqxx::broken_connection& e) {
    backoff_ =
        std::clamp(backoff_ * 2, std::chrono::milliseconds(100), std::chrono::milliseconds(5000));
    next_attempt_ = now + backoff_;
    last_error_ = one_line(e.what());
    // With target_session_attrs=read-write, a host that answers but is a standby is refused
    // too: during a failover no host may be the primary yet.
    throw std::runtime_error(fmt::format("cannot connect to PostgreSQL {} (hosts tried: {}): {}",
                                         name_, hosts_of(name_), last_error_));
  }
}

template <class Work>
auto PostgresTrialStore::on_slot(Slot& slot, Use use, Work&& work) const {
  // A read on a connection that was open may find it broken once; it tries again.
  for (int attempt = 0;; ++attempt) {
    const bool was_open = slot.connection != nullptr;
    if (!was_open) connect(slot);
    try {
      return work(slot.connection->connection);
    } catch (const pqxx::broken_connection& e) {
      slot.connection.reset();
      if (use == Use::kRead && was_open && attempt == 0) continue;
      std::lock_guard lock(backoff_mutex_);
      last_error_ = one_line(e.what());
      throw std::runtime_error("lost the connection to PostgreSQL " + name_ + ": " + last_error_);
    } catch (const pqxx::in_doubt_error& e) {
      slot.connection.reset();
      throw std::runtime_error("PostgreSQL " + name_ +
                               ": the connection went during a commit, which may not have "
                               "landed: " +
                               e.what());
    } catch (const pqxx::sql_error& e) {
      throw std::runtime_error("PostgreSQL " + name_ + ": " + e.what());
    }
  }
}

PostgresTrialStore::PostgresTrialStore(const std::string& uri)
    : uri_(uri), name_(without_password(uri)) {
  try {
    with_connection(Use::kWrite, [&](pqxx::connection& c) {
      migrate(c, name_);
      return 0;
    });
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string(e.what()) +
                             " (is the server running, and does the URI name a database this "
                             "user may create tables in?)");
  }
}

PostgresTrialStore::~PostgresTrialStore() = default;

std::vector<bool> PostgresTrialStore::insert(const std::vector<v1::TrialRecord>& records,
                                             double received_at) {
  return with_connection(Use::kWrite, [&](pqxx::connection& c) {
    pqxx::work tx(c);
    // Multi-row statements: a round trip per kBatchRows rows, not per row.
    std::set<std::string> stored;  // the trial ids this transaction stored
    for (std::size_t at = 0; at < records.size(); at += sql::kBatchRows) {
      const std::size_t n = std::min<std::size_t>(sql::kBatchRows, records.size() - at);
      std::vector<std::string> texts;
      for (std::size_t i = at; i < at + n; ++i) {
        std::vector<sql::Value> values = sql::insert_values(records[i], received_at);
        values.back() = bytea_text(std::get<std::string>(values.back()));
        for (std::string& text : as_text(values)) texts.push_back(std::move(text));
      }
      const pqxx::result rows =
          tx.exec_params(sql::insert_trials(static_cast<int>(n)) +
                             " ON CONFLICT (trial_id) DO NOTHING RETURNING trial_id",
                         pqxx::prepare::make_dynamic_params(texts));
      for (const pqxx::row& row : rows) stored.insert(row[0].c_str());
    }
    // A trial id twice in one batch was stored once: the first is the new one.
    std::vector<bool> added;
    std::vector<const v1::TrialRecord*> new_trials;
    for (const v1::TrialRecord& r : records) {
      added.push_back(stored.erase(r.trial_id()) > 0);
      if (added.back()) new_trials.push_back(&r);
    }
    const sql::RollupRows rollups = sql::rollup_rows(new_trials);
    upsert_rows(tx, rollups.hours, sql::hour_upsert);
    upsert_rows(tx, rollups.values, sql::value_upsert);
    tx.commit();
    return added;
  });
}

std::vector<v1::TrialRecord> PostgresTrialStore::select(const v1::TrialFilter& filter,
                                                        std::uint32_t limit) const {
  const sql::Query q = sql::select_records(filter, limit);
  return with_connection(Use::kRead, [&](pqxx::connection& c) {
    pqxx::read_transaction tx(c);
    std::vector<v1::TrialRecord> records;
    for (const pqxx::row& row : run(tx, q)) {
      const pqxx::binarystring bytes(row[0]);
      if (!records.emplace_back().ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
        throw std::runtime_error("trial store " + name_ + ": a stored record is corrupt");
    }
    return records;
  });
}

v1::StatsReply PostgresTrialStore::stats(const v1::StatsRequest& request) const {
  records::validate(request);
  const int keys = request.group_by_size();
  const sql::Query totals = sql::group_outcome_totals(request);
  const sql::Query times = sql::value_counts(request, sql::Quantity::kTimeToSuccess);
  const sql::Query forces = sql::value_counts(request, sql::Quantity::kMaxForce);
  sql::GroupCollector groups;
  with_connection(Use::kRead, [&](pqxx::connection& c) {
    pqxx::read_transaction tx(c);
    for (const pqxx::row& row : run(tx, totals)) {
      sql::GroupCollector::OutcomeTotals o;
      o.trials = row[keys + 1].as<std::uint64_t>();
      o.successes = row[keys + 2].as<std::uint64_t>();
      o.duration_sum = number(row[keys + 3]);
      o.time_to_success_sum = number(row[keys + 4]);
      o.reflex_triggers = row[keys + 5].as<std::uint64_t>();
      o.reflex_seated = row[keys + 6].as<std::uint64_t>();
      groups.add_outcome(key_of(row, keys), row[keys].c_str(), o);
    }
    for (const auto& [quantity, query] : {std::pair{sql::Quantity::kTimeToSuccess, &times},
                                          std::pair{sql::Quantity::kMaxForce, &forces}}) {
      for (const pqxx::row& row : run(tx, *query))
        groups.add_value(key_of(row, keys), quantity, number(row[keys]),
                         row[keys + 1].as<std::uint64_t>());
    }
    return 0;
  });
  return records::reply_of(request, groups.take());
}

std::int64_t PostgresTrialStore::count() const {
  return with_connection(Use::kRead, [&](pqxx::connection& c) {
    pqxx::read_transaction tx(c);
    return tx.exec1("SELECT count(*) FROM trials")[0].as<std::int64_t>();
  });
}

RollupCheck PostgresTrialStore::check_rollups() {
  return with_connection(Use::kWrite, [&](pqxx::connection& c) {
    pqxx::work tx(c);
    // SHARE: reads go on, every aggregator's inserts wait until the rebuild is committed.
    tx.exec("LOCK TABLE trials IN SHARE MODE");
    tx.exec(sql::expected_rollups(sql::Dialect::kPostgres));
    RollupCheck check;
    check.hour_rows_wrong = tx.exec1(sql::disagreeing_hour_rows())[0].as<std::int64_t>();
    check.value_rows_wrong = tx.exec1(sql::disagreeing_value_rows())[0].as<std::int64_t>();
    if (!check.agreed()) tx.exec(sql::rebuild_rollups());
    check.hour_rows = tx.exec1("SELECT count(*) FROM expected_hours")[0].as<std::int64_t>();
    check.value_rows = tx.exec1("SELECT count(*) FROM expected_hour_values")[0].as<std::int64_t>();
    tx.exec("DROP TABLE pg_temp.expected_hours; DROP TABLE pg_temp.expected_hour_values");
    tx.commit();
    return check;
  });
}

bool PostgresTrialStore::reachable() const {
  try {
    return with_connection(Use::kRead, [&](pqxx::connection& c) {
      pqxx::nontransaction tx(c);
      tx.exec1("SELECT 1");
      return true;
    });
  } catch (const std::runtime_error&) {
    return false;
  }
}

StoredSkill PostgresTrialStore::add_skill(const std::string& family, const std::string& skill_id,
                                          const std::string& parent_id, const std::string& skill,
                                          double now) {
  return with_connection(Use::kWrite, [&](pqxx::connection& c) {
    pqxx::work tx(c);
    // Versions are numbered per family: publishers of one family take turns.
    tx.exec_params("SELECT pg_advisory_xact_lock(hashtext($1))", family);
    const pqxx::result existing = tx.exec_params(
        "SELECT family, version, published_at, skill FROM skills WHERE family = $1 AND "
        "skill_id = $2",
        family, skill_id);
    if (!existing.empty()) return skill_row(existing[0]);
    const auto version =
        tx.exec_params1("SELECT coalesce(max(version), 0) + 1 FROM skills WHERE family = $1",
                        family)[0]
            .as<std::uint32_t>();
    tx.exec_params(
        "INSERT INTO skills (family, version, skill_id, parent_id, published_at, skill) "
        "VALUES ($1, $2, $3, $4, $5, $6)",
        family, version, skill_id, parent_id, fmt::format("{}", now), pqxx::binarystring(skill));
    tx.commit();
    return StoredSkill{family, version, now, skill};
  });
}

std::vector<StoredSkill> PostgresTrialStore::skills(const std::string& family) const {
  return with_connection(Use::kRead, [&](pqxx::connection& c) {
    pqxx::read_transaction tx(c);
    const pqxx::result rows = family.empty()
                                  ? tx.exec(
                                        "SELECT family, version, published_at, skill FROM skills "
                                        "ORDER BY family, version")
                                  : tx.exec_params(
                                        "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = $1 ORDER BY version",
                                        family);
    std::vector<StoredSkill> out;
    for (const pqxx::row& row : rows) out.push_back(skill_row(row));
    return out;
  });
}

std::optional<StoredSkill> PostgresTrialStore::skill(const std::string& family,
                                                     std::uint32_t version) const {
  return with_connection(Use::kRead, [&](pqxx::connection& c) -> std::optional<StoredSkill> {
    pqxx::read_transaction tx(c);
    const pqxx::result rows = version == 0
                                  ? tx.exec_params(
                                        "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = $1 ORDER BY version DESC LIMIT 1",
                                        family)
                                  : tx.exec_params(
                                        "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = $1 AND version = $2",
                                        family, version);
    if (rows.empty()) return std::nullopt;
    return skill_row(rows[0]);
  });
}

}  // namespace seek::aggregate
