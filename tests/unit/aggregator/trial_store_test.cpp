// The aggregator's SQLite store on a real file: idempotent on the trial id, durable across
// reopening, filtered in SQL as StatsRequest filters, and refusing a schema it does not know.

#include "services/aggregator/trial_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "services/aggregator/statistics.h"
#include "tests/support/process.h"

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

TEST(TrialStore, StoresEachTrialOnceAndKeepsItAcrossReopening) {
  const std::string path = testing::scratch_directory("TrialStore.Once") + "/trials.db";
  {
    TrialStore store(path);
    EXPECT_EQ(
        store.insert(
            {record("a", 1, "tshix", 300, true, 10), record("a", 2, "tshix", 300, false, 11)}, 100),
        2);
    // The republished outcome changes nothing, even with different contents.
    v1::TrialRecord again = record("a", 1, "tshix", 300, false, 99);
    EXPECT_EQ(store.insert({again, record("a", 3, "ergodic", 0, true, 12)}, 101), 1);
    EXPECT_EQ(store.count(), 3);
  }
  TrialStore reopened(path);
  EXPECT_EQ(reopened.count(), 3);
  const auto all = reopened.select({});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].trial_id(), "a/1/1");
  EXPECT_TRUE(all[0].success());  // the first one stored, not the republication
}

TEST(TrialStore, FiltersLikeTheStatistics) {
  const std::string path = testing::scratch_directory("TrialStore.Filter") + "/trials.db";
  TrialStore store(path);
  std::vector<v1::TrialRecord> records;
  for (int i = 1; i <= 40; ++i) {
    records.push_back(record(i % 2 ? "a" : "b", i, i % 4 < 2 ? "tshix" : "ergodic",
                             i % 3 ? 300 : 100, i % 5 != 0, i));
  }
  store.insert(records, 1);
  std::vector<v1::TrialFilter> filters(8);
  filters[0].set_planner("tshix");
  filters[1].set_robot_id("b");
  filters[2].set_samples(100);
  filters[3].set_skill_id("sha256:feed1");
  filters[4].set_skill_id("sha256:fe");
  filters[5].set_since(10);
  filters[5].set_until(20);
  filters[6].set_label("exp");
  filters[7].set_label("other");
  for (std::size_t f = 0; f < filters.size(); ++f) {
    std::size_t expected = 0;
    for (const auto& r : records) expected += matches(r, filters[f]);
    const auto selected = store.select(filters[f]);
    EXPECT_EQ(selected.size(), expected) << "filter " << f;
    for (const auto& r : selected)
      EXPECT_TRUE(matches(r, filters[f])) << "filter " << f << ": " << r.trial_id();
  }
}

TEST(TrialStore, ListsNewestFirstUpToTheLimit) {
  TrialStore store(testing::scratch_directory("TrialStore.Newest") + "/trials.db");
  store.insert({record("a", 1, "tshix", 300, true, 5), record("a", 2, "tshix", 300, true, 7),
                record("a", 3, "tshix", 300, true, 6)},
               1);
  const auto newest = store.select({}, 2);
  ASSERT_EQ(newest.size(), 2u);
  EXPECT_EQ(newest[0].trial_id(), "a/1/2");
  EXPECT_EQ(newest[1].trial_id(), "a/1/3");
}

TEST(TrialStore, ANewerSchemaIsRefusedWithWhatToDo) {
  const std::string path = testing::scratch_directory("TrialStore.Schema") + "/trials.db";
  { TrialStore store(path); }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "PRAGMA user_version=7", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  try {
    TrialStore store(path);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("newer seek-aggregator"), std::string::npos) << e.what();
  }
}

TEST(TrialStore, AnUnwritableFolderIsAClearError) {
  try {
    TrialStore store("/nonexistent/folder/trials.db");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/folder/trials.db"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace seek::aggregate
