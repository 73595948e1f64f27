// The aggregator's two stores, SQLite on a real file and PostgreSQL on a real server started
// for the test, pass the same tests: idempotent on the trial id, durable across reopening,
// filtered as StatsRequest filters, statistics computed in SQL that equal records::summarise() over
// the same records (Wilson intervals included), and the skill registry. Then what is particular to
// each: SQLite's file migrations; PostgreSQL's concurrent migration and a server going away.

#include "services/aggregator/trial_store.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <pqxx/pqxx>
#include <random>
#include <thread>

#include "services/aggregator/postgres_trial_store.h"
#include "services/aggregator/skill_registry.h"
#include "services/aggregator/sqlite_trial_store.h"
#include "services/aggregator/trial_sql.h"
#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/records/statistics.h"
#include "tests/support/eventually.h"
#include "tests/support/postgres_server.h"
#include "tests/support/process.h"
#include "tests/support/tls_certificates.h"

namespace seek::aggregate {
namespace {

v1::TrialRecord record(const std::string& robot, int trial, const std::string& planner,
                       std::uint32_t samples, bool success, double finished_at) {
  v1::TrialRecord r;
  r.set_trial_id(robot + "/1/" + std::to_string(trial));
  r.set_robot_id(robot);
  r.set_campaign(1);
  r.set_trial(static_cast<std::uint32_t>(trial));
  r.set_skill_id("sha256:feed" + std::to_string(trial % 2));
  r.set_planner(planner);
  if (planner == "tshix") r.mutable_options()->mutable_tshix()->set_samples(samples);
  r.set_success(success);
  r.set_outcome(success ? "success" : "plan exhausted");
  r.set_time_to_success(success ? trial : 0);
  r.set_finished_at(finished_at);
  r.set_label("exp");
  return r;
}

int added(const std::vector<bool>& is_new) {
  return static_cast<int>(std::count(is_new.begin(), is_new.end(), true));
}

// One server for the whole binary, started on first use.
testing::PostgresServer& postgres() {
  static testing::PostgresServer server("trial_store_tests");
  return server;
}

enum class Backend { kSqlite, kPostgres };

class EveryStore : public ::testing::TestWithParam<Backend> {
 protected:
  void SetUp() override {
    if (GetParam() == Backend::kPostgres) {
      if (const auto why = testing::PostgresServer::unavailable()) GTEST_SKIP() << *why;
    }
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    static std::atomic<int> databases{0};
    location_ =
        GetParam() == Backend::kSqlite
            ? testing::scratch_directory(std::string("TrialStore.") + test->name()) + "/trials.db"
            : postgres().create_database("t" + std::to_string(++databases));
  }
  // The same store each time: reopening it is reconnecting.
  std::unique_ptr<TrialStore> open() const { return open_trial_store(location_); }

  std::string location_;
};

INSTANTIATE_TEST_SUITE_P(Stores, EveryStore,
                         ::testing::Values(Backend::kSqlite, Backend::kPostgres),
                         [](const auto& backend) {
                           return backend.param == Backend::kSqlite ? "SQLite" : "PostgreSQL";
                         });

TEST_P(EveryStore, StoresEachTrialOnceAndKeepsItAcrossReopening) {
  {
    const auto store = open();
    EXPECT_EQ(added(store->insert(
                  {record("a", 1, "tshix", 300, true, 10), record("a", 2, "tshix", 300, false, 11)},
                  100)),
              2);
    // The republished outcome changes nothing, even with different contents.
    v1::TrialRecord again = record("a", 1, "tshix", 300, false, 99);
    EXPECT_EQ(store->insert({again, record("a", 3, "ergodic", 0, true, 12)}, 101),
              (std::vector<bool>{false, true}));
    // Twice in one batch: the first is stored, and counted once in the statistics.
    EXPECT_EQ(
        store->insert(
            {record("a", 4, "spiral", 0, true, 13), record("a", 4, "spiral", 0, false, 14)}, 102),
        (std::vector<bool>{true, false}));
    v1::StatsRequest spiral;
    spiral.mutable_filter()->set_planner("spiral");
    const v1::StatsReply stats = store->stats(spiral);
    ASSERT_EQ(stats.rows_size(), 1);
    EXPECT_EQ(stats.rows(0).trials(), 1u);
    EXPECT_EQ(stats.rows(0).successes(), 1u);
    EXPECT_EQ(store->count(), 4);
    EXPECT_TRUE(store->reachable());
  }
  const auto reopened = open();
  EXPECT_EQ(reopened->count(), 4);
  const auto all = reopened->select({});
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[0].trial_id(), "a/1/1");
  EXPECT_TRUE(all[0].success());  // the first one stored, not the republication
  EXPECT_EQ(all[0].finished_at(), 10);
}

TEST_P(EveryStore, KeepsEveryFieldOfARecordExactly) {
  const auto store = open();
  v1::TrialRecord r = record("robot-7", 3, "tshix", 300, true, 1765000000.123456789);
  r.set_time_to_success(12.3456789012345);
  r.set_max_force(31.25);
  r.add_found_position(0.001);
  r.add_found_position(-0.0025);
  r.set_controller_error("controller error 7");
  store->insert({r}, 1765000001.5);
  const auto back = store->select({});
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].SerializeAsString(), r.SerializeAsString());
}

TEST_P(EveryStore, FiltersLikeTheStatistics) {
  const auto store = open();
  std::vector<v1::TrialRecord> records;
  for (int i = 1; i <= 40; ++i) {
    records.push_back(record(i % 2 ? "a" : "b", i, i % 4 < 2 ? "tshix" : "ergodic",
                             i % 3 ? 300 : 100, i % 5 != 0, i));
  }
  store->insert(records, 1);
  std::vector<v1::TrialFilter> filters(9);
  filters[0].set_planner("tshix");
  filters[1].set_robot_id("b");
  filters[2].set_samples(100);
  filters[3].set_skill_id("sha256:feed1");
  filters[4].set_skill_id("sha256:fe");
  filters[5].set_since(10);
  filters[5].set_until(20);
  filters[6].set_label("exp");
  filters[7].set_label("other");
  filters[8].set_robot_id("a");
  filters[8].set_planner("ergodic");
  filters[8].set_since(5.5);
  for (std::size_t f = 0; f < filters.size(); ++f) {
    std::size_t expected = 0;
    for (const auto& r : records) expected += records::matches(r, filters[f]);
    const auto selected = store->select(filters[f]);
    EXPECT_EQ(selected.size(), expected) << "filter " << f;
    for (const auto& r : selected)
      EXPECT_TRUE(records::matches(r, filters[f])) << "filter " << f << ": " << r.trial_id();
  }
}

TEST_P(EveryStore, ListsNewestFirstUpToTheLimit) {
  const auto store = open();
  store->insert({record("a", 1, "tshix", 300, true, 5), record("a", 2, "tshix", 300, true, 7),
                 record("a", 3, "tshix", 300, true, 6)},
                1);
  const auto newest = store->select({}, 2);
  ASSERT_EQ(newest.size(), 2u);
  EXPECT_EQ(newest[0].trial_id(), "a/1/2");
  EXPECT_EQ(newest[1].trial_id(), "a/1/3");
}

// A fleet's worth of varied records: every group key takes several values, some groups have
// no success and some a single trial.
std::vector<v1::TrialRecord> varied_records(int n) {
  std::mt19937 random(7);
  auto hundredths = [&](unsigned below) { return static_cast<double>(random() % below) / 100.0; };
  const char* planners[] = {"tshix", "ergodic", "spiral", "random_walk", ""};
  const char* failures[] = {"plan exhausted", "force limit", "", "link lost"};
  std::vector<v1::TrialRecord> records;
  for (int i = 0; i < n; ++i) {
    v1::TrialRecord r;
    r.set_robot_id("robot-" + std::to_string(random() % 5));
    r.set_campaign(1 + static_cast<int>(random() % 3));
    r.set_trial(static_cast<std::uint32_t>(i));
    r.set_trial_id(r.robot_id() + "/" + std::to_string(r.campaign()) + "/" + std::to_string(i));
    r.set_skill_id(random() % 3 ? "sha256:peg" : "sha256:socket");
    r.set_planner(planners[random() % 5]);
    if (r.planner() == "tshix" && random() % 4)
      r.mutable_options()->mutable_tshix()->set_samples(random() % 2 ? 300 : 100);
    r.mutable_options()->set_without_feed_forward(random() % 3 == 0);
    r.set_label(random() % 4 ? "table1" : "");
    r.set_success(random() % 10 < 6);
    r.set_outcome(r.success() ? "success" : failures[random() % 4]);
    r.set_time_to_success(r.success() ? 0.5 + hundredths(10000) : 0);
    r.set_duration(10 + hundredths(7000));
    r.set_max_force(5 + hundredths(4000));
    r.set_reflex_triggers(static_cast<std::uint32_t>(random() % 4));
    for (std::uint32_t k = 0; k < r.reflex_triggers(); ++k)
      r.add_triggers()->set_seated(r.success() && k + 1 == r.reflex_triggers());
    r.set_finished_at(1.7e9 + i * 3.25);
    records.push_back(std::move(r));
  }
  // One group of a single failed trial.
  records.back().set_robot_id("robot-lonely");
  records.back().set_success(false);
  records.back().set_outcome("force limit");
  return records;
}

// The store's statistics for `request` equal summarise() over `records`, row by row.
void expect_summarise(const TrialStore& store, const std::vector<v1::TrialRecord>& records,
                      const v1::StatsRequest& request, const std::string& which) {
  const v1::StatsReply expected = records::summarise(records, request);
  const v1::StatsReply got = store.stats(request);
  ASSERT_EQ(got.rows_size(), expected.rows_size()) << which;
  EXPECT_EQ(got.trials(), expected.trials()) << which;
  EXPECT_EQ(got.group_by_size(), expected.group_by_size());
  for (int i = 0; i < got.rows_size(); ++i) {
    const v1::StatsRow& a = got.rows(i);
    const v1::StatsRow& e = expected.rows(i);
    const std::string where = which + " row " + std::to_string(i);
    ASSERT_EQ(std::vector<std::string>(a.key().begin(), a.key().end()),
              std::vector<std::string>(e.key().begin(), e.key().end()))
        << where;
    EXPECT_EQ(a.trials(), e.trials()) << where;
    EXPECT_EQ(a.successes(), e.successes()) << where;
    EXPECT_DOUBLE_EQ(a.success_rate(), e.success_rate()) << where;
    EXPECT_DOUBLE_EQ(a.rate_low(), e.rate_low()) << where;
    EXPECT_DOUBLE_EQ(a.rate_high(), e.rate_high()) << where;
    EXPECT_NEAR(a.time_to_success_p10(), e.time_to_success_p10(), 1e-9) << where;
    EXPECT_NEAR(a.time_to_success_median(), e.time_to_success_median(), 1e-9) << where;
    EXPECT_NEAR(a.time_to_success_p90(), e.time_to_success_p90(), 1e-9) << where;
    EXPECT_NEAR(a.time_to_success_mean(), e.time_to_success_mean(), 1e-9) << where;
    EXPECT_NEAR(a.duration_mean(), e.duration_mean(), 1e-9) << where;
    EXPECT_NEAR(a.max_force_median(), e.max_force_median(), 1e-9) << where;
    EXPECT_EQ(a.reflex_triggers(), e.reflex_triggers()) << where;
    EXPECT_EQ(a.reflex_seated(), e.reflex_seated()) << where;
    EXPECT_EQ((std::map<std::string, std::uint32_t>(a.outcomes().begin(), a.outcomes().end())),
              (std::map<std::string, std::uint32_t>(e.outcomes().begin(), e.outcomes().end())))
        << where;
  }
}

// 400 varied trials 97 s apart, one of them a rounding error before an hour begins.
std::vector<v1::TrialRecord> records_over_eleven_hours() {
  std::vector<v1::TrialRecord> records = varied_records(400);
  for (std::size_t i = 0; i < records.size(); ++i)
    records[i].set_finished_at(1.7e9 + 97.0 * static_cast<double>(i));
  records[7].set_finished_at(std::nextafter(3600.0 * 472223, 0.0));
  return records;
}

// After a migration filled the rollups: statistics over all time, and from an hour to mid-hour,
// equal summarise().
void expect_rollups_equal_summarise(const TrialStore& store,
                                    const std::vector<v1::TrialRecord>& records) {
  v1::StatsRequest by_planner;
  by_planner.add_group_by("planner");
  by_planner.add_group_by("outcome");
  expect_summarise(store, records, by_planner, "all time");
  by_planner.mutable_filter()->set_since(3600.0 * 472223);
  by_planner.mutable_filter()->set_until(1.7e9 + 30000.5);
  expect_summarise(store, records, by_planner, "from an hour to mid-hour");
}

TEST_P(EveryStore, StatisticsInTheDatabaseEqualSummariseOverTheRecords) {
  const auto store = open();
  const std::vector<v1::TrialRecord> records = varied_records(1200);
  for (std::size_t at = 0; at < records.size(); at += 500) {
    store->insert({records.begin() + static_cast<long>(at),
                   records.begin() + static_cast<long>(std::min(at + 500, records.size()))},
                  1);
  }
  std::vector<v1::StatsRequest> requests(7);
  requests[1].add_group_by("planner");
  requests[1].add_group_by("samples");
  requests[2].add_group_by("robot");
  requests[2].add_group_by("feed_forward");
  requests[3].add_group_by("outcome");
  requests[3].mutable_filter()->set_planner("tshix");
  requests[4].add_group_by("label");
  requests[4].add_group_by("skill");
  requests[4].add_group_by("campaign");
  requests[4].mutable_filter()->set_since(1.7e9 + 1000);
  requests[4].mutable_filter()->set_until(1.7e9 + 3000);
  requests[5].add_group_by("robot");
  requests[5].mutable_filter()->set_robot_id("nobody");  // no rows at all
  requests[6].add_group_by("samples");
  requests[6].mutable_filter()->set_samples(300);
  requests[6].mutable_filter()->set_skill_id("sha256:p");
  for (std::size_t q = 0; q < requests.size(); ++q)
    expect_summarise(*store, records, requests[q], "request " + std::to_string(q));
  v1::StatsRequest unknown;
  unknown.add_group_by("colour");
  EXPECT_THROW(store->stats(unknown), InputError);
}

// Statistics read hourly rollups for whole hours and raw trials at a range's edges: ranges that
// start and end mid-hour, on an hour, within one hour, across two partial hours, and open at
// one end all equal summarise(), as does a trial a rounding error before an hour begins.
TEST_P(EveryStore, StatisticsOverRangesThatStartAndEndMidHourEqualSummarise) {
  const auto store = open();
  std::vector<v1::TrialRecord> records = varied_records(1500);
  const double hour = 3600.0 * 472223;  // an hour's start just after 1.7e9
  for (std::size_t i = 0; i < records.size(); ++i)
    records[i].set_finished_at(hour - 7200 + 41.3 * static_cast<double>(i));  // 17 hours
  records[3].set_finished_at(std::nextafter(hour, 0.0));
  records[4].set_finished_at(hour);
  records[5].set_outcome("dry run");  // counts in no statistic, nor in any rollup
  records[5].set_success(false);
  store->insert(records, 1);
  store->insert({records.begin(), records.begin() + 10}, 2);  // again: nothing changes
  EXPECT_EQ(sql::hour_of(std::nextafter(hour, 0.0)), 472222);
  EXPECT_EQ(sql::hour_of(hour), 472223);
  const std::vector<std::pair<double, double>> ranges = {
      {hour + 1234.5, hour + 5 * 3600 + 17.25},  // mid-hour to mid-hour
      {hour, hour + 3 * 3600},                   // on hours
      {hour + 100, hour + 200},                  // within one hour
      {hour - 100, hour + 100},                  // two partial hours, no whole one
      {std::nextafter(hour, 0.0), hour + 1},     // from the trial a rounding error early
      {hour + 1800, 0},                          // open at the end
      {0, hour + 1800},                          // open at the start
  };
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    v1::StatsRequest request;
    request.add_group_by("planner");
    request.add_group_by("outcome");
    request.mutable_filter()->set_since(ranges[i].first);
    request.mutable_filter()->set_until(ranges[i].second);
    expect_summarise(*store, records, request, "range " + std::to_string(i));
    request.mutable_filter()->set_robot_id("robot-2");
    expect_summarise(*store, records, request, "range " + std::to_string(i) + ", one robot");
  }
}

v1::Skill example_skill() {
  v1::Skill skill;
  convert::from_json(testing::read_file(std::string(SEEK_SOURCE_DIR) +
                                        "/tests/fixtures/skills/example_skill.json"),
                     "example_skill.json", &skill);
  return skill;
}

// SQL run on the store behind the store's back.
void tamper(Backend backend, const std::string& location, const std::string& sql) {
  if (backend == Backend::kPostgres) {
    const auto run = testing::run_process({"/usr/bin/psql", location, "-q", "-c", sql});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    return;
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(location.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << error;
  sqlite3_free(error);
  sqlite3_close(db);
}

TEST_P(EveryStore, CheckingTheRollupsFindsEachDisagreeingRowAndRebuildsThem) {
  const auto store = open();
  const std::vector<v1::TrialRecord> records = records_over_eleven_hours();
  // In batches: the rollups' sums are added up in another order than a rebuild's.
  for (std::size_t at = 0; at < records.size(); at += 7) {
    const auto end = records.begin() + static_cast<long>(std::min(at + 7, records.size()));
    store->insert({records.begin() + static_cast<long>(at), end}, 1);
  }
  const RollupCheck kept = store->check_rollups();
  EXPECT_TRUE(kept.agreed()) << kept.hour_rows_wrong << " hour rows, " << kept.value_rows_wrong
                             << " value rows";
  EXPECT_GT(kept.hour_rows, 11);
  EXPECT_GT(kept.value_rows, kept.hour_rows);

  // One hour row counts a success too many, one covers an hour with no trials, and one value
  // row is gone.
  const std::string one_key =
      "(hour, robot_id, campaign, skill_id, planner, samples, label, skill_family, success, "
      "outcome, feed_forward) IN (SELECT hour, robot_id, campaign, skill_id, planner, samples, "
      "label, skill_family, success, outcome, feed_forward FROM ";
  tamper(GetParam(), location_,
         "UPDATE trial_hours SET successes = successes + 1 WHERE " + one_key +
             "trial_hours ORDER BY hour LIMIT 1)");
  tamper(GetParam(), location_,
         "INSERT INTO trial_hours SELECT robot_id, campaign, skill_id, planner, samples, label, "
         "skill_family, success, outcome, feed_forward, 7, trials, successes, duration_sum, "
         "time_to_success_sum, reflex_triggers, reflex_seated FROM trial_hours LIMIT 1");
  tamper(GetParam(), location_,
         "DELETE FROM trial_hour_values WHERE quantity = 1 AND " + one_key +
             "trial_hour_values WHERE quantity = 1 ORDER BY hour DESC LIMIT 1)");
  const RollupCheck found = store->check_rollups();
  EXPECT_EQ(found.hour_rows_wrong, 2);
  EXPECT_GE(found.value_rows_wrong, 1);  // every value row of the key and hour
  EXPECT_EQ(found.hour_rows, kept.hour_rows);
  EXPECT_EQ(found.value_rows, kept.value_rows);
  expect_rollups_equal_summarise(*store, records);
  EXPECT_TRUE(store->check_rollups().agreed());
}

TEST_P(EveryStore, TheSkillRegistryNumbersAFamilysVersionsAndPublishesIdempotently) {
  v1::SkillVersion first, second;
  {
    const auto store = open();
    SkillRegistry registry(*store, nullptr);
    v1::PublishSkillRequest request;
    *request.mutable_skill() = example_skill();
    request.set_family("peg");
    first = registry.publish(request, 10);
    EXPECT_EQ(first.version(), 1u);
    EXPECT_EQ(registry.publish(request, 11).version(), 1u);  // again: the same version

    v1::Skill refined = example_skill();
    refined.clear_id();
    refined.mutable_lineage()->set_family("peg");
    refined.mutable_lineage()->set_generation(1);
    refined.mutable_lineage()->set_parent_id(first.skill_id());
    *refined.mutable_lineage()->mutable_prior() = refined.exploration().mixture();
    refined.mutable_lineage()->mutable_evidence()->set_found_positions(3);
    v1::PublishSkillRequest next;
    *next.mutable_skill() = refined;
    second = registry.publish(next, 12);
    EXPECT_EQ(second.version(), 2u);
    EXPECT_EQ(second.parent_id(), first.skill_id());
    EXPECT_EQ(second.evidence().found_positions(), 3u);

    const auto versions = registry.list("peg");
    ASSERT_EQ(versions.size(), 2u);
    EXPECT_EQ(versions[0].published_at(), 10);
    EXPECT_EQ(registry.get("peg", 0, 20)->id(), second.skill_id());
    EXPECT_EQ(registry.get("peg", 1, 20)->id(), first.skill_id());
    EXPECT_FALSE(registry.get("peg", 3, 20));
    EXPECT_FALSE(registry.get("socket", 0, 20));
  }
  // Reopened: still there.
  const auto store = open();
  SkillRegistry reopened(*store, nullptr);
  EXPECT_EQ(reopened.list("").size(), 2u);
  EXPECT_EQ(reopened.get("peg", 0, 20)->id(), second.skill_id());
}

TEST_P(EveryStore, TheSkillRegistryRefusesASkillWithoutAFamilyOrWithAWrongId) {
  const auto store = open();
  SkillRegistry registry(*store, nullptr);
  v1::PublishSkillRequest request;
  *request.mutable_skill() = example_skill();
  EXPECT_THROW(registry.publish(request, 1), InputError);  // no family
  request.set_family("peg");
  request.mutable_skill()->set_id("0000000000000000");
  EXPECT_THROW(registry.publish(request, 1), InputError);  // edited
  request.mutable_skill()->clear_id();
  request.mutable_skill()->mutable_lineage()->set_family("socket");
  EXPECT_THROW(registry.publish(request, 1), InputError);  // two families named
  EXPECT_TRUE(registry.list("").empty());
}

// ---- SQLite ----

TEST(SqliteTrialStore, ANewerSchemaIsRefusedWithWhatToDo) {
  const std::string path = testing::scratch_directory("TrialStore.Schema") + "/trials.db";
  { SqliteTrialStore store(path); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "PRAGMA user_version=7", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  try {
    SqliteTrialStore store(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newer seek-aggregator"), std::string::npos) << e.what();
  }
}

TEST(SqliteTrialStore, AnUnwritableFolderIsAClearError) {
  try {
    SqliteTrialStore store("/nonexistent/folder/trials.db");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/trials.db"), std::string::npos)
        << e.what();
  }
}

TEST(SqliteTrialStore, AVersionOneFileIsMigratedAndItsStatisticsComeFromItsRecords) {
  const std::string path = testing::scratch_directory("TrialStore.Migrate") + "/trials.db";
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  // The version 1 schema as seek-aggregator 0.1 wrote it, with one trial.
  ASSERT_EQ(
      sqlite3_exec(db,
                   "CREATE TABLE trials (trial_id TEXT PRIMARY KEY, robot_id TEXT NOT NULL, "
                   "campaign INTEGER NOT NULL, skill_id TEXT NOT NULL, planner TEXT NOT NULL, "
                   "samples INTEGER NOT NULL, label TEXT NOT NULL, success INTEGER NOT NULL, "
                   "finished_at REAL NOT NULL, received_at REAL NOT NULL, record BLOB NOT "
                   "NULL) WITHOUT ROWID; PRAGMA user_version=1;",
                   nullptr, nullptr, nullptr),
      SQLITE_OK);
  v1::TrialRecord old = record("a", 1, "tshix", 300, true, 5);
  old.set_time_to_success(4.5);
  old.set_max_force(21);
  old.mutable_options()->set_without_feed_forward(true);
  old.set_reflex_triggers(2);
  old.add_triggers();
  old.add_triggers()->set_seated(true);
  const std::string bytes = old.SerializeAsString();
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO trials VALUES ('a/1/1', 'a', 1, 'sha256:feed1', 'tshix', 300, "
                     "'exp', 1, 5, 1, ?)",
                     -1, &insert, nullptr);
  sqlite3_bind_blob(insert, 1, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(insert), SQLITE_DONE);
  sqlite3_finalize(insert);
  sqlite3_close(db);

  SqliteTrialStore store(path);
  EXPECT_EQ(store.count(), 1);
  v1::TrialRecord followed = record("a", 2, "tshix", 300, true, 6);
  followed.set_skill_family("peg");
  store.insert({followed}, 2);
  v1::TrialFilter family;
  family.set_skill_family("peg");
  ASSERT_EQ(store.select(family).size(), 1u);
  EXPECT_EQ(store.select(family)[0].trial_id(), "a/1/2");
  // The migration filled the new columns from the stored record.
  v1::StatsRequest by_feed_forward;
  by_feed_forward.add_group_by("feed_forward");
  const v1::StatsReply stats = store.stats(by_feed_forward);
  const v1::StatsReply expected = records::summarise(store.select({}), by_feed_forward);
  ASSERT_EQ(stats.rows_size(), 2);
  EXPECT_EQ(stats.rows(0).key(0), "off");
  EXPECT_EQ(stats.rows(0).time_to_success_median(), 4.5);
  EXPECT_EQ(stats.rows(0).max_force_median(), 21);
  EXPECT_EQ(stats.rows(0).outcomes().at("success"), 1u);
  EXPECT_EQ(stats.rows(0).reflex_triggers(), 2u);
  EXPECT_EQ(stats.rows(0).reflex_seated(), 1u);
  EXPECT_EQ(stats.SerializeAsString(), expected.SerializeAsString());
}

TEST(SqliteTrialStore, AVersionFourFileGetsItsRollupsFromItsTrials) {
  const std::string path = testing::scratch_directory("TrialStore.Rollups") + "/trials.db";
  std::vector<v1::TrialRecord> records = records_over_eleven_hours();
  { SqliteTrialStore(path).insert(records, 1); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db,
                         "DROP TABLE trial_hours; DROP TABLE trial_hour_values; "
                         "PRAGMA user_version=4;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  SqliteTrialStore store(path);
  expect_rollups_equal_summarise(store, records);
}

// ---- PostgreSQL ----

class PostgresStore : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const auto why = testing::PostgresServer::unavailable()) GTEST_SKIP() << *why;
  }
};

TEST_F(PostgresStore, ANewerSchemaIsRefusedWithWhatToDo) {
  const std::string uri = postgres().create_database("newer_schema");
  { PostgresTrialStore store(uri); }
  ASSERT_EQ(testing::run_process(
                {"/usr/bin/psql", uri, "-q", "-c", "INSERT INTO seek_schema VALUES (7, 0)"})
                .exit_code,
            0);
  try {
    PostgresTrialStore store(uri);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("newer seek-aggregator"), std::string::npos) << e.what();
  }
}

TEST_F(PostgresStore, AVersionOneDatabaseGetsTheReflexCountsAndRollupsFromItsRecords) {
  const std::string uri = postgres().create_database("reflex_migration");
  v1::TrialRecord r = record("a", 1, "tshix", 300, true, 5);
  r.set_reflex_triggers(3);
  r.add_triggers();
  r.add_triggers();
  r.add_triggers()->set_seated(true);
  std::vector<v1::TrialRecord> records = records_over_eleven_hours();
  { PostgresTrialStore(uri).insert({r}, 1); }
  { PostgresTrialStore(uri).insert(records, 1); }
  records.push_back(r);
  // Back to version 1 as it was: without the columns and the rollups, without the migrations'
  // records.
  ASSERT_EQ(testing::run_process({"/usr/bin/psql", uri, "-q", "-c",
                                  "ALTER TABLE trials DROP COLUMN reflex_triggers, DROP COLUMN "
                                  "reflex_seated; DROP TABLE trial_hours, trial_hour_values; "
                                  "DELETE FROM seek_schema WHERE version >= 2"})
                .exit_code,
            0);
  PostgresTrialStore store(uri);
  v1::StatsRequest one_robot;
  one_robot.mutable_filter()->set_robot_id("a");
  const v1::StatsReply stats = store.stats(one_robot);
  ASSERT_EQ(stats.rows_size(), 1);
  EXPECT_EQ(stats.rows(0).reflex_triggers(), 3u);
  EXPECT_EQ(stats.rows(0).reflex_seated(), 1u);
  expect_rollups_equal_summarise(store, records);
}

TEST_F(PostgresStore, AggregatorsStartingTogetherMigrateOnce) {
  const std::string uri = postgres().create_database("together");
  std::vector<std::thread> starting;
  std::atomic<int> failures{0};
  for (int i = 0; i < 4; ++i) {
    starting.emplace_back([&] {
      try {
        PostgresTrialStore store(uri);
      } catch (const std::exception& e) {
        ++failures;
        ADD_FAILURE() << e.what();
      }
    });
  }
  for (auto& t : starting) t.join();
  EXPECT_EQ(failures, 0);
  const auto applied =
      testing::run_process({"/usr/bin/psql", uri, "-At", "-c", "SELECT count(*) FROM seek_schema"});
  EXPECT_EQ(applied.out, std::to_string(PostgresTrialStore::kSchemaVersion) + "\n");
}

TEST_F(PostgresStore, NoServerIsAClearErrorNamingItWithoutThePassword) {
  testing::PostgresServer& server = postgres();  // a port that was free, with nothing on it
  const std::string uri =
      "postgresql://seek:secret@127.0.0.1:" + std::to_string(server.port() + 1) + "/none";
  try {
    PostgresTrialStore store(uri);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("postgresql://seek@127.0.0.1"), std::string::npos) << what;
    EXPECT_EQ(what.find("secret"), std::string::npos) << what;
    EXPECT_NE(what.find("is the server running"), std::string::npos) << what;
  }
}

TEST_F(PostgresStore, AMultiHostUriWithoutAPrimaryNamesEveryHostTriedAndNoPassword) {
  testing::PostgresServer& server = postgres();
  const std::string first = "127.0.0.1:" + std::to_string(server.port() + 1);
  const std::string second = "127.0.0.1:" + std::to_string(server.port() + 2);
  const std::string uri = "postgresql://seek:secret@" + first + "," + second +
                          "/none?sslpassword=hidden&target_session_attrs=read-write";
  try {
    PostgresTrialStore store(uri);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("hosts tried: " + first + ", " + second), std::string::npos) << what;
    EXPECT_NE(what.find("?target_session_attrs=read-write"), std::string::npos) << what;
    EXPECT_EQ(what.find("secret"), std::string::npos) << what;
    EXPECT_EQ(what.find("hidden"), std::string::npos) << what;
  }
  // libpq ends the user info at the first '@': a password may hold '?' and ':'.
  try {
    PostgresTrialStore store("postgresql://seek:pa?s:s@" + first + "/none");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find("pa?s"), std::string::npos) << what;
    EXPECT_EQ(what.find("s:s"), std::string::npos) << what;
    EXPECT_NE(what.find("postgresql://seek@" + first + "/none (hosts tried: " + first + ")"),
              std::string::npos)
        << what;
  }
  // A host that answers but does not take writes is no primary either (a standby; here a
  // server in read-only mode, which libpq's check reads the same way).
  const std::string read_only = server.create_database("read_only");
  ASSERT_EQ(testing::run_process({"/usr/bin/psql", read_only, "-qc",
                                  "ALTER DATABASE read_only SET default_transaction_read_only=on"})
                .exit_code,
            0);
  try {
    PostgresTrialStore store(read_only + "?target_session_attrs=read-write");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("read-only"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("hosts tried: 127.0.0.1:" + std::to_string(server.port())),
              std::string::npos)
        << e.what();
  }
}

TEST_F(PostgresStore, ConnectsOverTlsVerifyingTheServersCertificateAndName) {
  const std::string pki = testing::scratch_directory("TrialStore.Tls");
  const std::string other = testing::scratch_directory("TrialStore.TlsOther");
  ASSERT_EQ(testing::make_tls_certificates(pki), "");
  ASSERT_EQ(testing::make_tls_certificates(other), "");
  testing::PostgresServer server("tls");
  server.use_tls(pki + "/server.pem", pki + "/server.key");
  const std::string uri = server.create_database("fleet");
  const std::string verified = uri + "?sslmode=verify-full&sslrootcert=" + pki + "/ca.pem";
  {
    PostgresTrialStore store(verified);
    store.insert({record("robot-1", 1, "tshix", 300, true, 1.7e9)}, 1);
    EXPECT_EQ(store.count(), 1);
  }
  const auto session =
      testing::run_process({"/usr/bin/psql", verified, "-At", "-c",
                            "SELECT ssl, version FROM pg_stat_ssl WHERE pid = pg_backend_pid()"});
  EXPECT_EQ(session.out.substr(0, 2), "t|") << session.out << session.err;

  // A certificate the given CA did not sign, and one that names another host, are refused.
  const auto refusal = [](const std::string& bad) {
    try {
      PostgresTrialStore store(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(refusal(uri + "?sslmode=verify-full&sslrootcert=" + other + "/ca.pem"),
              ::testing::HasSubstr("certificate verify failed"));
  const std::string elsewhere =
      "postgresql://seek@fleet-store.invalid:" + std::to_string(server.port()) +
      "/fleet?hostaddr=127.0.0.1&" + "sslmode=verify-full&sslrootcert=" + pki + "/ca.pem";
  EXPECT_THAT(refusal(elsewhere), ::testing::HasSubstr("does not match host name"));
}

// It stops the server and starts it again.
// Whether, within 10 s, `n` sessions of the database wait on a lock, running a query LIKE
// `query`.
bool lock_waiters(const std::string& uri, const std::string& query, int n) {
  pqxx::connection watcher(uri);
  return testing::eventually(
      [&] {
        pqxx::nontransaction w(watcher);
        return w.exec_params1(
                    "SELECT count(*) FROM pg_stat_activity WHERE wait_event_type = "
                    "'Lock' AND query LIKE $1",
                    query)[0]
                   .as<int>() == n;
      },
      std::chrono::seconds(10), "sessions waiting on a lock");
}

// Reads run on their own connections: while a write waits on a lock another session holds
// against writes, statistics, listings and the registry still answer.
TEST_F(PostgresStore, ReadsDoNotQueueBehindAWriteThatWaits) {
  const std::string uri = postgres().create_database("read_pool");
  PostgresTrialStore store(uri);
  store.insert({record("a", 1, "tshix", 300, true, 1)}, 1);
  pqxx::connection holder(uri);
  pqxx::work hold(holder);
  hold.exec("LOCK TABLE trials IN EXCLUSIVE MODE");  // writes wait; reads do not
  std::atomic<bool> written{false};
  std::thread writer([&] {
    store.insert({record("a", 2, "tshix", 300, true, 2)}, 2);
    written = true;
  });
  ASSERT_TRUE(lock_waiters(uri, "INSERT INTO trials%", 1)) << "the insert waits on the lock";
  for (int i = 0; i < PostgresTrialStore::kReadConnections + 1; ++i) {
    EXPECT_EQ(store.count(), 1);
    EXPECT_EQ(store.stats({}).trials(), 1u);
    EXPECT_EQ(store.select({}).size(), 1u);
    EXPECT_TRUE(store.skills("").empty());
  }
  EXPECT_FALSE(written);
  hold.commit();
  writer.join();
  EXPECT_TRUE(written);
  EXPECT_EQ(store.count(), 2);
}

// A server restart breaks every open connection: each read connection reconnects on its next
// use and answers, rather than failing once per connection.
TEST_F(PostgresStore, ReadsAnswerAfterARestartOnEveryConnection) {
  testing::PostgresServer& server = postgres();
  const std::string uri = server.create_database("restart_reads");
  PostgresTrialStore store(uri);
  store.insert({record("a", 1, "tshix", 300, true, 1)}, 1);
  // Open every read connection.
  pqxx::connection holder(uri);
  {
    pqxx::work hold(holder);
    hold.exec("LOCK TABLE trials IN ACCESS EXCLUSIVE MODE");  // reads wait: each takes a connection
    std::vector<std::thread> readers;
    for (int i = 0; i < PostgresTrialStore::kReadConnections; ++i)
      readers.emplace_back([&] { store.count(); });
    ASSERT_TRUE(lock_waiters(uri, "%", PostgresTrialStore::kReadConnections))
        << "every read connection waits on the lock";
    hold.commit();
    for (std::thread& t : readers) t.join();
  }
  server.stop();
  server.start();
  for (int i = 0; i < PostgresTrialStore::kReadConnections; ++i) EXPECT_EQ(store.count(), 1);
}

TEST_F(PostgresStore, AServerGoingAwayIsUnreachableUntilItIsBackAndNothingIsClaimed) {
  testing::PostgresServer& server = postgres();
  const std::string uri = server.create_database("going_away");
  PostgresTrialStore store(uri);
  ASSERT_EQ(added(store.insert({record("a", 1, "tshix", 300, true, 1)}, 1)), 1);
  server.stop();
  EXPECT_FALSE(store.reachable());
  EXPECT_THROW(store.insert({record("a", 2, "tshix", 300, true, 2)}, 2), std::runtime_error);
  EXPECT_THROW(store.count(), std::runtime_error);
  server.start();
  // The backoff decides when it tries again: within its 5 s ceiling.
  EXPECT_TRUE(testing::eventually([&] { return store.reachable(); }, std::chrono::seconds(10),
                                  "reconnected"));
  EXPECT_EQ(store.count(), 1);  // the failed batch was not half stored
  EXPECT_EQ(added(store.insert({record("a", 2, "tshix", 300, true, 2)}, 3)), 1);
}

}  // namespace
}  // namespace seek::aggregate
