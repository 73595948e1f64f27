// seek-aggregator's GetStats over 10^5, 10^6 and 10^7 stored trials, grouped by planner and
// samples, in SQLite and in PostgreSQL (a throwaway server this benchmark starts, as the tests
// do), computed by the database as seek-aggregator computes it; also filtered to one robot (an
// index), and the old way for reference: every record read and summarised in C++ (10^5 only).
// Then GetStats over gRPC on loopback. It measures only.
//
// Two shapes of data (Shape, below): rollups compress a fleet's hours, not trials that are each
// a key of their own. The stores are filled in SQL (generated rows, the record column left
// empty: statistics never read it; then the rollups, as a migration fills them), which takes
// minutes at 10^7; SQLite files are kept in the temporary directory and
// reused by later runs. PostgreSQL runs with work_mem=256MB so that the quantiles' sorts stay in
// memory (its default, 4MB, spills them to disk).
//
//   build/bin/aggregator_bench --benchmark_filter='Stats/'      # the store figures

#include <benchmark/benchmark.h>
#include <grpcpp/create_channel.h>
#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <tuple>

#include "services/aggregator/aggregator_server.h"
#include "services/aggregator/postgres_trial_store.h"
#include "services/aggregator/sqlite_trial_store.h"
#include "services/aggregator/trial_sql.h"
#include "services/records/statistics.h"
#include "tests/support/postgres_server.h"
#include "tests/support/process.h"

namespace {

enum Backend { kSqlite = 0, kPostgres = 1 };
using seek::aggregate::sql::Dialect;

// How the generated trials vary. kInterleaved: planners, robots, campaigns, labels and outcomes
// change from each trial to the next, so nearly every trial of an hour is a key of its own (the
// rollups' worst case). kFleet: as a fleet runs, each of 32 robots works through campaigns of
// 200 trials with one skill, planner and label, and only the outcome changes between trials.
enum Shape { kInterleaved = 0, kFleet = 1 };

// The trials, as SQL both stores read: 32 robots, TSHIX at 100 or 300 samples, 80 % successes
// with times spread over 1-61 s (0.1 s apart), peak forces of 30-49 N, one trial a second.
std::string fill_sql(std::int64_t n, Shape shape) {
  // `c` numbers the campaign (1 + c); `k` selects skill, planner, samples, label and
  // feed-forward: per campaign in a fleet, per trial when interleaved.
  const std::string c = shape == kFleet ? "(i / 32 / 200)" : "(i % 10)";
  const std::string k = shape == kFleet ? c : "i";
  return "WITH RECURSIVE n(i) AS (SELECT CAST(0 AS BIGINT) UNION ALL SELECT i + 1 FROM n WHERE "
         "i + 1 < " +
         std::to_string(n) +
         ") INSERT INTO trials (trial_id, robot_id, campaign, skill_id, planner, samples, label, "
         "skill_family, success, outcome, feed_forward, time_to_success, duration, max_force, "
         "finished_at, received_at, record) SELECT "
         "'robot-' || (i % 32) || '/1/' || i, 'robot-' || (i % 32), 1 + " +
         c + ", CASE WHEN " + k + " % 3 = 0 THEN 'sha256:socket' ELSE 'sha256:peg' END, CASE " + k +
         " % 4 WHEN 0 THEN 'tshix' WHEN 1 THEN 'ergodic' WHEN 2 THEN 'spiral' "
         "ELSE 'random_walk' END, CASE WHEN " +
         k + " % 4 = 0 THEN (CASE WHEN " + k +
         " % 8 = 0 THEN 300 ELSE 100 END) ELSE 0 END, CASE WHEN " + k +
         " % 2 = 1 THEN 'table1' ELSE 'table2' END, '', " +
         "CASE WHEN i % 5 = 0 THEN 0 ELSE 1 END, "
         "CASE WHEN i % 5 = 0 THEN 'plan exhausted' ELSE 'success' END, CASE WHEN " +
         k +
         " % 7 = 0 THEN 0 ELSE 1 END, "
         "CASE WHEN i % 5 = 0 THEN 0 ELSE 1.0 + ((i * 7919) % 600) / 10.0 END, 70, 30 + i % 20, "
         "1.7e9 + i, 1.7e9, '' FROM n";
}

seek::testing::PostgresServer& postgres() {
  static seek::testing::PostgresServer server("aggregator_bench", {"work_mem=256MB"});
  return server;
}

void report_fill(const std::string& what, std::chrono::steady_clock::time_point start) {
  std::fprintf(stderr, "aggregator_bench: filled %s in %.0f s\n", what.c_str(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

// The store of `n` trials of the shape, filled on first use (trials, then their rollups).
std::string location(Backend backend, std::int64_t n, Shape shape) {
  static std::map<std::tuple<int, std::int64_t, int>, std::string> made;
  auto& where = made[{backend, n, shape}];
  if (!where.empty()) return where;
  const std::string name = std::to_string(n) + (shape == kFleet ? "_fleet" : "");
  const auto start = std::chrono::steady_clock::now();
  if (backend == kSqlite) {
    where = (std::filesystem::temp_directory_path() / ("seek_aggregator_bench_" + name + ".db"))
                .string();
    seek::aggregate::SqliteTrialStore store(where);  // the schema
    if (store.count() == n) return where;
    sqlite3* db = nullptr;
    sqlite3_open(where.c_str(), &db);
    const std::string fill =
        "DELETE FROM trials; DELETE FROM trial_hours; DELETE FROM "
        "trial_hour_values; " +
        fill_sql(n, shape) + ";" + seek::aggregate::sql::rollup_backfill(Dialect::kSqlite) +
        "ANALYZE";
    sqlite3_exec(db, fill.c_str(), nullptr, nullptr, nullptr);
    sqlite3_close(db);
  } else {
    where = postgres().create_database("bench_" + name);
    { seek::aggregate::PostgresTrialStore store(where); }  // the schema
    const auto filled = seek::testing::run_process(
        {"/usr/bin/psql", where, "-q", "-c", fill_sql(n, shape), "-c",
         seek::aggregate::sql::rollup_backfill(Dialect::kPostgres), "-c", "VACUUM ANALYZE"});
    if (filled.exit_code != 0) std::fprintf(stderr, "psql: %s\n", filled.err.c_str());
  }
  report_fill((backend == kSqlite ? "SQLite with " : "PostgreSQL with ") + std::to_string(n) +
                  (shape == kFleet ? " fleet-shaped" : " interleaved") + " trials",
              start);
  return where;
}

seek::v1::StatsRequest by_planner_and_samples() {
  seek::v1::StatsRequest request;
  request.add_group_by("planner");
  request.add_group_by("samples");
  return request;
}

void label(benchmark::State& state) {
  state.SetLabel(std::string(state.range(0) == kSqlite ? "SQLite" : "PostgreSQL") +
                 (state.range(2) == kFleet ? ", fleet-shaped" : ", interleaved"));
}

std::unique_ptr<seek::aggregate::TrialStore> open_store(const benchmark::State& state) {
  return seek::aggregate::open_trial_store(location(
      static_cast<Backend>(state.range(0)), state.range(1), static_cast<Shape>(state.range(2))));
}

void BM_Stats(benchmark::State& state) {
  const auto store = open_store(state);
  const auto request = by_planner_and_samples();
  for (auto _ : state) benchmark::DoNotOptimize(store->stats(request));
  state.SetItemsProcessed(state.iterations() * state.range(1));
  label(state);
}

void BM_StatsOneRobot(benchmark::State& state) {
  const auto store = open_store(state);
  auto request = by_planner_and_samples();
  request.mutable_filter()->set_robot_id("robot-7");
  for (auto _ : state) benchmark::DoNotOptimize(store->stats(request));
  label(state);
}

void store_sizes(benchmark::internal::Benchmark* b) {
  for (int shape : {kInterleaved, kFleet}) {
    for (int backend : {kSqlite, kPostgres}) {
      for (std::int64_t n : {100'000, 1'000'000, 10'000'000}) b->Args({backend, n, shape});
    }
  }
}
BENCHMARK(BM_Stats)
    ->Apply(store_sizes)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_StatsOneRobot)
    ->Apply(store_sizes)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// Whole records as a fleet sends them: trial i of 32 robots, planners in turn.
seek::v1::TrialRecord bench_record(std::int64_t i, const std::string& prefix = "robot-") {
  const char* planners[] = {"tshix", "ergodic", "spiral", "random_walk"};
  seek::v1::TrialRecord r;
  r.set_robot_id(prefix + std::to_string(i % 32));
  r.set_trial_id(r.robot_id() + "/1/" + std::to_string(i));
  r.set_campaign(1 + i % 10);
  r.set_planner(planners[i % 4]);
  if (i % 4 == 0) r.mutable_options()->mutable_tshix()->set_samples(i % 8 == 0 ? 300 : 100);
  r.set_success(i % 5 != 0);
  r.set_outcome(r.success() ? "success" : "plan exhausted");
  r.set_time_to_success(r.success() ? 1.0 + static_cast<double>(i * 7919 % 600) / 10.0 : 0);
  r.set_duration(70);
  r.set_max_force(static_cast<double>(30 + i % 20));
  r.set_finished_at(1.7e9 + static_cast<double>(i));
  return r;
}

// What GetStats did before the stores counted in SQL: read and parse every record, then group.
// The records must be whole for this, so these stores are filled through insert().
std::string whole_records(std::int64_t n) {
  static std::map<std::int64_t, std::string> made;
  auto& path = made[n];
  if (!path.empty()) return path;
  path = (std::filesystem::temp_directory_path() /
          ("seek_aggregator_bench_records_" + std::to_string(getpid()) + ".db"))
             .string();
  seek::aggregate::SqliteTrialStore store(path);
  std::vector<seek::v1::TrialRecord> batch;
  for (std::int64_t i = 0; i < n; ++i) {
    batch.push_back(bench_record(i));
    if (batch.size() == 5000) {
      store.insert(batch, 1.7e9);
      batch.clear();
    }
  }
  return path;
}

// Ingest: batches of new trials (the fleet listener stores each batch it takes in one
// transaction), trials and rollups, into a store that grows as it runs.
void BM_Insert(benchmark::State& state) {
  const auto backend = static_cast<Backend>(state.range(0));
  const std::int64_t batch_size = state.range(1);
  static int run = 0;
  const std::string tag = std::to_string(getpid()) + "_" + std::to_string(++run);
  const std::string where = backend == kSqlite ? (std::filesystem::temp_directory_path() /
                                                  ("seek_aggregator_bench_ingest_" + tag + ".db"))
                                                     .string()
                                               : postgres().create_database("ingest_" + tag);
  const auto store = seek::aggregate::open_trial_store(where);
  std::int64_t next = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::vector<seek::v1::TrialRecord> batch;
    for (std::int64_t i = 0; i < batch_size; ++i) batch.push_back(bench_record(next++));
    state.ResumeTiming();
    store->insert(batch, 1.7e9);
  }
  state.SetItemsProcessed(state.iterations() * batch_size);
  state.SetLabel(backend == kSqlite ? "SQLite" : "PostgreSQL");
  if (backend == kSqlite) std::filesystem::remove(where);
}
BENCHMARK(BM_Insert)
    ->ArgsProduct({{kSqlite, kPostgres}, {1, 32, 500}})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3);

void BM_SummariseEveryRecord(benchmark::State& state) {
  seek::aggregate::SqliteTrialStore store(whole_records(state.range(0)));
  const auto request = by_planner_and_samples();
  for (auto _ : state)
    benchmark::DoNotOptimize(seek::records::summarise(store.select(request.filter()), request));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_SummariseEveryRecord)->Arg(100'000)->Unit(benchmark::kMillisecond);

void BM_GetStatsOverGrpc(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);  // no log line per call
  seek::aggregate::AggregatorOptions options;
  options.listen = "127.0.0.1:0";
  options.metrics_listen.clear();
  options.database = location(kSqlite, 100'000, kFleet);
  options.listener.fleet.fleet = "bench-" + std::to_string(getpid());
  seek::aggregate::AggregatorServer server(options);
  auto stub = seek::v1::Aggregator::NewStub(
      grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials()));
  const auto request = by_planner_and_samples();
  for (auto _ : state) {
    grpc::ClientContext context;
    seek::v1::StatsReply reply;
    if (!stub->GetStats(&context, request, &reply).ok()) state.SkipWithError("GetStats failed");
  }
}
BENCHMARK(BM_GetStatsOverGrpc)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
