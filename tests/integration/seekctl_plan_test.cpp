// seekctl plan as a user runs it: from a fitted skill file to plan files, reproducibly.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "services/demonstration/demonstration_csv.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using testing::binary;
using ::testing::HasSubstr;
using testing::read_file;
using testing::run_process;

// Fits the example skill once into the scratch folder.
std::string fitted_skill(const std::string& dir) {
  const std::string demos = std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/";
  const testing::ProcessResult fit =
      run_process({binary("seekctl"), "fit", demos + "teacher_a_north.csv",
                   demos + "teacher_b_west.csv", demos + "teacher_c_south_irregular.csv",
                   "--wrench", "fx,fy", "-q", "-o", dir + "/skill.json"});
  EXPECT_EQ(fit.exit_code, 0) << fit.err;
  return dir + "/skill.json";
}

TEST(SeekctlPlan, WritesCsvAndJsonPlansThatAgree) {
  const std::string dir = testing::scratch_directory("SeekctlPlan.Writes");
  const std::string skill = fitted_skill(dir);
  const auto csv = run_process({binary("seekctl"), "plan", skill, "--samples", "200", "--seed", "4",
                                "-o", dir + "/plan.csv"});
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  EXPECT_THAT(csv.out, HasSubstr("(tshix) for skill"));
  EXPECT_THAT(csv.out, HasSubstr("ergodic metric"));
  const auto json = run_process({binary("seekctl"), "plan", skill, "--samples", "200", "--seed",
                                 "4", "--include-itinerary", "-q", "-o", dir + "/plan.json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(json.out.empty());

  // The CSV reads back as a demonstration: t, x, y, fx, fy.
  const Demonstration table = parse_demonstration_csv(read_file(dir + "/plan.csv"), "plan.csv");
  EXPECT_EQ(join_channel_names(table.channels), "x,y,fx,fy");
  v1::SearchPlan message;
  convert::from_json(read_file(dir + "/plan.json"), "plan.json", &message);
  const plan::SearchPlan plan = convert::from_proto(message, "plan");
  ASSERT_EQ(plan.t.size(), table.t.size());
  EXPECT_EQ(plan.pose.col(0), table.values.col(0));
  EXPECT_EQ(plan.feed_forward.col(1), table.values.col(3));
  EXPECT_EQ(plan.itinerary_points.rows(), 200);
  EXPECT_EQ(plan.itinerary_order.size(), 200u);
}

TEST(SeekctlPlan, TheSameSeedGivesTheSameBytes) {
  const std::string dir = testing::scratch_directory("SeekctlPlan.Same");
  const std::string skill = fitted_skill(dir);
  for (const char* name : {"a.json", "b.json"}) {
    ASSERT_EQ(run_process(
                  {binary("seekctl"), "plan", skill, "--seed", "11", "-q", "-o", dir + "/" + name})
                  .exit_code,
              0);
  }
  EXPECT_EQ(read_file(dir + "/a.json"), read_file(dir + "/b.json"));
  ASSERT_EQ(
      run_process({binary("seekctl"), "plan", skill, "--seed", "12", "-q", "-o", dir + "/c.json"})
          .exit_code,
      0);
  EXPECT_NE(read_file(dir + "/a.json"), read_file(dir + "/c.json"));
}

TEST(SeekctlPlan, BaselinesPlanToo) {
  const std::string dir = testing::scratch_directory("SeekctlPlan.Baselines");
  const std::string skill = fitted_skill(dir);
  for (const char* planner : {"spiral", "random_walk"}) {
    const auto r =
        run_process({binary("seekctl"), "plan", skill, "--planner", planner, "-o", dir + "/p.csv"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr(std::string("(") + planner + ")"));
  }
}

TEST(SeekctlPlan, ErgodicPlansComeOutOfEveryAlgorithmAndScoreBetterThanTshix) {
  const std::string dir = testing::scratch_directory("SeekctlPlan.Ergodic");
  const std::string skill = fitted_skill(dir);
  ASSERT_EQ(
      run_process({binary("seekctl"), "plan", skill, "-q", "-o", dir + "/tshix.json"}).exit_code,
      0);
  for (const char* algorithm : {"smc", "pto", "direct"}) {
    const auto r =
        run_process({binary("seekctl"), "plan", skill, "--planner", "ergodic", "--algorithm",
                     algorithm, "--iterations", "30", "-o", dir + "/" + algorithm + ".json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_THAT(r.out, HasSubstr("(ergodic)"));
  }
  const auto score =
      run_process({binary("seekctl"), "score", skill, dir + "/tshix.json", dir + "/smc.json",
                   dir + "/direct.json",
                   std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/teacher_a_north.csv"});
  ASSERT_EQ(score.exit_code, 0) << score.err;
  // One line per file, each with its metric; the optimised plan scores lowest.
  auto metric_of = [&](const std::string& name) {
    const size_t at = score.out.find(name);
    EXPECT_NE(at, std::string::npos) << name;
    return std::stod(score.out.substr(at + name.size()));
  };
  EXPECT_LT(metric_of("direct.json"), metric_of("smc.json"));
  EXPECT_LT(metric_of("smc.json"), metric_of("tshix.json"));
  EXPECT_GT(metric_of("teacher_a_north.csv"), 0);

  const auto missing =
      run_process({binary("seekctl"), "score", skill,
                   std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/gmm/VERSIONS.csv"});
  EXPECT_EQ(missing.exit_code, 2);
}

TEST(SeekctlPlan, BadOptionsNameTheOptionAndExitWithTwo) {
  const std::string dir = testing::scratch_directory("SeekctlPlan.Bad");
  const std::string skill = fitted_skill(dir);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--samples", "1"}, "--samples: 1 is too few"},
      {{"--samples", "20001"}, "--samples: 20001 is above the limit of 20000 samples"},
      {{"--window", "4"}, "--window: window 4 must be a positive odd number"},
      {{"--window", "0"}, "--window: window 0 must be a positive odd number"},
      {{"--samples", "3", "--window", "7"}, "--window: window 7 is longer than the 4 points"},
      {{"--speed", "0"}, "--speed: must be positive, got 0"},
      {{"--period", "-0.01"}, "--period: must be positive"},
      {{"--speed", "0.01", "--duration", "30"}, "--speed excludes --duration"},
      {{"--start", "0.01"}, "--start: has 1 values; expected 2"},
      {{"-o", dir + "/plan.txt"}, "--output: '" + dir + "/plan.txt' must end in .csv or .json"},
      {{"--planner", "ergodicish"}, "--planner: ergodicish not in"},
      {{"--planner", "ergodic", "--iterations", "0"}, "--iterations: must be at least 1"},
      {{"--planner", "ergodic", "--coefficients", "41"}, "--coefficients: must be in 1..40"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {binary("seekctl"), "plan", skill};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const testing::ProcessResult r = run_process(argv);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.err;
    EXPECT_THAT(r.err, HasSubstr(c.message));
  }
  // A skill file that is not a skill.
  std::ofstream(dir + "/broken.json")
      << "{\"motion\": [\"x\"], \"exploration\": {\"mixture\": {}}}";
  const auto broken = run_process({binary("seekctl"), "plan", dir + "/broken.json"});
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_THAT(broken.err, HasSubstr("broken.json: skill.motion_units"));
}

}  // namespace
}  // namespace seek
