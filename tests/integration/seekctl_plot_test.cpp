// seekctl plot as a user runs it: figures from the files seek writes, and clear errors.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/process.h"

namespace seek {
namespace {

using testing::binary;
using ::testing::HasSubstr;
using testing::read_file;
using testing::run_process;

const std::string kSkill =
    std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json";
const std::string kDemos = std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/";

TEST(SeekctlPlot, DrawsASkillWithItsDemonstrationsAndAPlanOverIt) {
  const std::string dir = testing::scratch_directory("SeekctlPlot.Draws");
  const auto skill = run_process({binary("seekctl"), "plot", "skill", kSkill, "--demos",
                                  kDemos + "teacher_a_north.csv", "-o", dir + "/skill.svg"});
  ASSERT_EQ(skill.exit_code, 0) << skill.err;
  EXPECT_THAT(skill.out, HasSubstr("skill figure: " + dir + "/skill.svg"));
  EXPECT_THAT(read_file(dir + "/skill.svg"), HasSubstr("where the demonstrators searched"));

  ASSERT_EQ(run_process({binary("seekctl"), "plan", kSkill, "--samples", "100",
                         "--include-itinerary", "-q", "-o", dir + "/plan.json"})
                .exit_code,
            0);
  const auto plan = run_process({binary("seekctl"), "plot", "plan", dir + "/plan.json", "--skill",
                                 kSkill, "-o", dir + "/plan.svg"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_THAT(read_file(dir + "/plan.svg"), HasSubstr("sampled points"));
}

TEST(SeekctlPlot, WrongInputsAreExitCodeTwoWithWhatToDo) {
  const std::string dir = testing::scratch_directory("SeekctlPlot.Wrong");
  ASSERT_EQ(
      run_process({binary("seekctl"), "plan", kSkill, "-q", "-o", dir + "/plan.csv"}).exit_code, 0);
  const auto csv =
      run_process({binary("seekctl"), "plot", "plan", dir + "/plan.csv", "-o", dir + "/x.svg"});
  EXPECT_EQ(csv.exit_code, 2);
  EXPECT_THAT(csv.err, HasSubstr("plot plan reads plan.json"));

  // A skill that is not the plan's.
  ASSERT_EQ(run_process({binary("seekctl"), "fit", kDemos + "teacher_a_north.csv", "--wrench",
                         "fx,fy", "-q", "-o", dir + "/other.json"})
                .exit_code,
            0);
  ASSERT_EQ(
      run_process({binary("seekctl"), "plan", kSkill, "-q", "-o", dir + "/plan.json"}).exit_code,
      0);
  const auto other = run_process({binary("seekctl"), "plot", "plan", dir + "/plan.json", "--skill",
                                  dir + "/other.json", "-o", dir + "/x.svg"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("--skill: "));
  EXPECT_THAT(other.err, HasSubstr("the plan was made from"));

  std::ofstream(dir + "/trace.csv") << "t,x\n0,1\n";
  const auto trace =
      run_process({binary("seekctl"), "plot", "trace", dir + "/trace.csv", "-o", dir + "/x.svg"});
  EXPECT_EQ(trace.exit_code, 2);
  EXPECT_THAT(trace.err, HasSubstr("trace.csv:1: no column 'y'"));

  const auto none = run_process({binary("seekctl"), "plot"});
  EXPECT_EQ(none.exit_code, 2);
}

TEST(SeekctlPlot, DrawsTheCatchMapAndNamesABadOne) {
  const std::string dir = testing::scratch_directory("SeekctlPlot.CatchMap");
  const std::string map = std::string(SEEK_SOURCE_DIR) + "/docs/figures/catch-map.csv";
  const auto good =
      run_process({binary("seekctl"), "plot", "catch-map", map, "-o", dir + "/catch.svg"});
  ASSERT_EQ(good.exit_code, 0) << good.err;
  EXPECT_THAT(read_file(dir + "/catch.svg"), HasSubstr("P(seated) of a pass over the hole"));
  const auto by_direction = run_process({binary("seekctl"), "plot", "catch-map", map, "--by",
                                         "direction", "-o", dir + "/direction.svg"});
  ASSERT_EQ(by_direction.exit_code, 0) << by_direction.err;
  EXPECT_THAT(read_file(dir + "/direction.svg"), HasSubstr("22.5 deg"));
  std::ofstream(dir + "/short.csv") << "offset_mm,speed_mm_s\n0,2\n";
  const auto unversioned = run_process(
      {binary("seekctl"), "plot", "catch-map", dir + "/short.csv", "-o", dir + "/x.svg"});
  EXPECT_EQ(unversioned.exit_code, 2);
  EXPECT_THAT(unversioned.err, HasSubstr("short.csv:1: is not a versioned catch map"));
  std::ofstream(dir + "/over.csv")
      << "# seek catch map, version 2\n"
         "scene,part,direction_deg,offset_mm,angle_deg,speed_mm_s,force_n,stiffness_n_m,"
         "feed_forward,passes,caught,p_caught\n"
         "peg,h9-d9,0,0,0,2,10,300,0,4,5,1.25\n";
  const auto over = run_process(
      {binary("seekctl"), "plot", "catch-map", dir + "/over.csv", "-o", dir + "/x.svg"});
  EXPECT_EQ(over.exit_code, 2);
  EXPECT_THAT(over.err, HasSubstr("over.csv:3"));
  EXPECT_THAT(over.err, HasSubstr("must be a whole number in 0..passes"));
}

}  // namespace
}  // namespace seek
