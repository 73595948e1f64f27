// The README's main job, small: clients/demo/seek-demo runs the whole loop on loopback (teach,
// fit, campaign, figures, success table) and leaves everything it promises.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/process.h"

namespace seek {
namespace {

using ::testing::HasSubstr;

TEST(Demo, RunsTheWholeLoopAndLeavesItsFiles) {
  const std::string dir = testing::scratch_directory("Demo.WholeLoop") + "/out";
  const std::string bin = std::filesystem::path(testing::binary("seekctl")).parent_path().string();
  const testing::ProcessResult demo = testing::run_process(
      {std::string(SEEK_SOURCE_DIR) + "/clients/demo/seek-demo", "--trials", "2", "--demos", "2",
       "--samples", "200", "--output", dir, "--bin", bin});
  ASSERT_EQ(demo.exit_code, 0) << demo.out << demo.err;
  EXPECT_THAT(demo.out, HasSubstr("trial 2/2:"));
  // Both witnesses of every trial were compared.
  EXPECT_THAT(demo.out + demo.err, HasSubstr("journal and truth agree on all 2 trials"));
  EXPECT_THAT(demo.out, HasSubstr("success table (seekctl stats, from seek-aggregator)"));
  EXPECT_THAT(demo.out, HasSubstr("planner  samples  feed_forward  successes"));
  EXPECT_THAT(demo.out, HasSubstr("2 trials"));
  EXPECT_THAT(demo.out, HasSubstr("tshix    200"));
  for (const char* file : {"skill.json", "outcomes.journal", "aggregator.db", "success.txt",
                           "figures/skill.svg", "figures/plan.svg", "figures/success.svg",
                           "figures/forces.svg", "demos", "plans", "traces", "sim/truth.jsonl"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + file)) << file;
  }
  EXPECT_THAT(demo.out, HasSubstr("dashboard: http://127.0.0.1:"));
  if (std::filesystem::exists("/usr/bin/chromium")) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/figures/dashboard.png")) << demo.out;
  }
}

// The README's secure-mode example: the same loop with every link authenticated (mTLS with
// the access list to both services, DDS Security, outcomes signed by robot-1).
TEST(Demo, RunsTheWholeLoopSecured) {
  const std::string dir = testing::scratch_directory("Demo.Secured") + "/out";
  const std::string bin = std::filesystem::path(testing::binary("seekctl")).parent_path().string();
  const testing::ProcessResult demo = testing::run_process(
      {std::string(SEEK_SOURCE_DIR) + "/clients/demo/seek-demo", "--secure", "--trials", "1",
       "--demos", "2", "--samples", "200", "--output", dir, "--bin", bin});
  ASSERT_EQ(demo.exit_code, 0) << demo.out << demo.err;
  EXPECT_THAT(demo.out, HasSubstr("fleet 'demo-"));
  EXPECT_THAT(demo.out, HasSubstr("with DDS Security; robot-1 signs its outcomes"));
  EXPECT_THAT(demo.out + demo.err, HasSubstr("journal and truth agree on all 1 trials"));
  EXPECT_THAT(demo.out, HasSubstr("1 trials"));  // stored from a signed outcome, read over mTLS
  const std::string planner_log = testing::read_file(dir + "/logs/planner.log");
  EXPECT_THAT(planner_log, HasSubstr("method=FitSkill status=OK"));
  EXPECT_THAT(planner_log, HasSubstr("client=operator"));
  EXPECT_THAT(planner_log, HasSubstr("client=robot-1"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/pki/members/robot-1/cert.pem"));
}

TEST(Demo, BadFlagsSayWhatIsExpected) {
  const testing::ProcessResult bad = testing::run_process(
      {std::string(SEEK_SOURCE_DIR) + "/clients/demo/seek-demo", "--scene", "table"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--scene must be peg or socket, not 'table'"));
}

}  // namespace
}  // namespace seek
