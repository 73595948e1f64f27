// The outcome journal on a real file: fsynced appends, torn tails cut, outcomes idempotent.

#include "services/records/journal.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/process.h"

namespace seek::records {
namespace {

v1::JournalEntry begin(const std::string& id) {
  v1::JournalEntry e;
  e.mutable_begin()->set_trial_id(id);
  return e;
}

v1::JournalEntry outcome(const std::string& id, bool success) {
  v1::JournalEntry e;
  e.mutable_outcome()->set_trial_id(id);
  e.mutable_outcome()->set_success(success);
  return e;
}

TEST(Journal, AppendsReadsBackAndFindsUnfinishedTrials) {
  const std::string path = testing::scratch_directory("Journal.Append") + "/sub/journal.jsonl";
  {
    Journal journal(path);
    EXPECT_TRUE(journal.append(begin("r/1/1")));
    EXPECT_TRUE(journal.append(outcome("r/1/1", true)));
    EXPECT_TRUE(journal.append(begin("r/1/2")));
  }
  Journal reopened(path);
  ASSERT_EQ(reopened.unfinished().size(), 1u);
  EXPECT_EQ(reopened.unfinished()[0].trial_id(), "r/1/2");
  EXPECT_TRUE(reopened.has_outcome("r/1/1"));
  EXPECT_FALSE(reopened.append(outcome("r/1/1", false)));  // idempotent on the trial id
  EXPECT_EQ(read_journal(path).size(), 3u);
}

TEST(Journal, ATornLastLineIsCutOff) {
  const std::string path = testing::scratch_directory("Journal.Torn") + "/journal.jsonl";
  {
    Journal journal(path);
    journal.append(begin("r/1/1"));
    journal.append(outcome("r/1/1", true));
  }
  std::ofstream(path, std::ios::app)
      << "{\"outcome\": {\"trial_id\": \"r/1/2\", \"succ";  // killed mid-write
  Journal reopened(path);
  EXPECT_GT(reopened.torn_bytes_dropped(), 0u);
  reopened.append(outcome("r/1/2", false));
  const auto entries = read_journal(path);
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_EQ(entries[2].outcome().trial_id(), "r/1/2");
}

TEST(Journal, AnUnwritablePathIsAClearError) {
  try {
    Journal journal("/proc/no/such/journal");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("journal"), std::string::npos);
  }
}

}  // namespace
}  // namespace seek::records
