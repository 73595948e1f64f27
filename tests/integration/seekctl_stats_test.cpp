// seekctl stats over journals: the table in every format, the SVG figure, and bad input named.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/process.h"

namespace seek {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

const std::string kJournal = std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/journals/demo.journal";

TEST(SeekctlStats, PrintsTheTableInEachFormatAndDrawsIt) {
  const std::string dir = testing::scratch_directory("SeekctlStats.Formats");
  const auto table =
      testing::run_process({testing::binary("seekctl"), "stats", "--journal", kJournal, "--by",
                            "planner,samples", "--svg", dir + "/s.svg"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("planner  samples  successes"));
  EXPECT_THAT(table.out, HasSubstr("tshix    300"));
  EXPECT_THAT(table.out, HasSubstr("2 trials"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/s.svg"));
  EXPECT_THAT(table.out, HasSubstr("success figure: " + dir + "/s.svg"));
  const auto csv = testing::run_process({testing::binary("seekctl"), "stats", "--journal", kJournal,
                                         "--format", "csv", "--svg", dir + "/c.svg"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_THAT(csv.out, HasSubstr("trials,successes,success_rate,rate_low,rate_high"));
  EXPECT_THAT(csv.out, Not(HasSubstr("success figure")));  // stdout stays CSV
  EXPECT_THAT(csv.err, HasSubstr("success figure: " + dir + "/c.svg"));
  const auto json = testing::run_process(
      {testing::binary("seekctl"), "stats", "--journal", kJournal, "--format", "json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_THAT(json.out, HasSubstr("\"trials\": 2"));
}

// seek-experiment's continuation table: a trial seated by its third plan is not seated within
// its first two.
TEST(SeekctlStats, SeatedWithinPlansCountsOnlyTrialsSeatedThatEarly) {
  const std::string dir = testing::scratch_directory("SeekctlStats.WithinPlans");
  std::string text = testing::read_file(kJournal);
  const std::size_t first = text.find("\"plans\":1");
  ASSERT_NE(first, std::string::npos);
  text.replace(first, 9, "\"plans\":3");
  std::ofstream(dir + "/j.journal") << text;
  const auto run = [&](const std::string& plans) {
    return testing::run_process({testing::binary("seekctl"), "stats", "--journal",
                                 dir + "/j.journal", "--format", "csv", "--seated-within-plans",
                                 plans});
  };
  const auto two = run("2"), three = run("3");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_THAT(two.out, HasSubstr("\n2,1,0.5,"));
  EXPECT_THAT(two.out, HasSubstr("seated after plan 2 1"));
  EXPECT_THAT(three.out, HasSubstr("\n2,2,1,"));
  const auto remote = testing::run_process({testing::binary("seekctl"), "stats", "--server",
                                            "127.0.0.1:1", "--seated-within-plans", "1"});
  EXPECT_EQ(remote.exit_code, 2);
  EXPECT_THAT(remote.err, HasSubstr("give --journal"));
}

TEST(SeekctlStats, BadInputIsNamedWithExitCodeTwo) {
  const auto key = testing::run_process(
      {testing::binary("seekctl"), "stats", "--journal", kJournal, "--by", "colour"});
  EXPECT_EQ(key.exit_code, 2);
  EXPECT_THAT(key.err, HasSubstr("--by"));
  EXPECT_THAT(key.err, HasSubstr("colour"));
  const auto neither = testing::run_process({testing::binary("seekctl"), "stats"});
  EXPECT_EQ(neither.exit_code, 2);
  EXPECT_THAT(neither.err, HasSubstr("--server"));
  const auto unreachable = testing::run_process(
      {testing::binary("seekctl"), "stats", "--server", "127.0.0.1:1", "--timeout", "2"});
  EXPECT_EQ(unreachable.exit_code, 1);
  EXPECT_THAT(unreachable.err, HasSubstr("seek-aggregator"));
}

}  // namespace
}  // namespace seek
