// The aggregator's SQLite store on a real file: idempotent on the trial id, durable across
// reopening, filtered in SQL as StatsRequest filters, and refusing a schema it does not know.

#include "services/aggregator/trial_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "services/aggregator/skill_registry.h"
#include "services/aggregator/statistics.h"
#include "services/base/error.h"
#include "services/planner/convert/json.h"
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

TEST(TrialStore, AVersionOneFileIsMigratedAndKeepsItsTrials) {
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
  const std::string bytes = record("a", 1, "tshix", 300, true, 5).SerializeAsString();
  sqlite3_stmt* insert = nullptr;
  sqlite3_prepare_v2(db,
                     "INSERT INTO trials VALUES ('a/1/1', 'a', 1, 'sha256:feed1', 'tshix', 300, "
                     "'exp', 1, 5, 1, ?)",
                     -1, &insert, nullptr);
  sqlite3_bind_blob(insert, 1, bytes.data(), static_cast<int>(bytes.size()), SQLITE_TRANSIENT);
  ASSERT_EQ(sqlite3_step(insert), SQLITE_DONE);
  sqlite3_finalize(insert);
  sqlite3_close(db);

  TrialStore store(path);
  EXPECT_EQ(store.count(), 1);
  v1::TrialRecord followed = record("a", 2, "tshix", 300, true, 6);
  followed.set_skill_family("peg");
  store.insert({followed}, 2);
  v1::TrialFilter family;
  family.set_skill_family("peg");
  ASSERT_EQ(store.select(family).size(), 1u);
  EXPECT_EQ(store.select(family)[0].trial_id(), "a/1/2");
}

v1::Skill example_skill() {
  v1::Skill skill;
  convert::from_json(testing::read_file(std::string(SEEK_SOURCE_DIR) +
                                        "/tests/fixtures/skills/example_skill.json"),
                     "example_skill.json", &skill);
  return skill;
}

TEST(SkillRegistry, NumbersAFamilysVersionsAndPublishesIdempotently) {
  const std::string path = testing::scratch_directory("SkillRegistry.Versions") + "/fleet.db";
  { TrialStore store(path); }  // the schema
  SkillRegistry registry(path);
  v1::PublishSkillRequest request;
  *request.mutable_skill() = example_skill();
  request.set_family("peg");
  const v1::SkillVersion first = registry.publish(request, 10);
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
  const v1::SkillVersion second = registry.publish(next, 12);
  EXPECT_EQ(second.version(), 2u);
  EXPECT_EQ(second.parent_id(), first.skill_id());
  EXPECT_EQ(second.evidence().found_positions(), 3u);

  const auto versions = registry.list("peg");
  ASSERT_EQ(versions.size(), 2u);
  EXPECT_EQ(versions[0].published_at(), 10);
  EXPECT_EQ(registry.get("peg", 0)->id(), second.skill_id());
  EXPECT_EQ(registry.get("peg", 1)->id(), first.skill_id());
  EXPECT_FALSE(registry.get("peg", 3));
  EXPECT_FALSE(registry.get("socket", 0));
  // Reopened: still there.
  SkillRegistry reopened(path);
  EXPECT_EQ(reopened.list("").size(), 2u);
}

TEST(SkillRegistry, RefusesASkillWithoutAFamilyOrWithAWrongId) {
  const std::string path = testing::scratch_directory("SkillRegistry.Refuses") + "/fleet.db";
  { TrialStore store(path); }
  SkillRegistry registry(path);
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

}  // namespace
}  // namespace seek::aggregate
