// seekctl fit as a user runs it: a real process, real files, real exit codes.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "services/planner/convert/json.h"
#include "services/planner/convert/skill_convert.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using testing::binary;
using ::testing::HasSubstr;
using testing::read_file;
using testing::run_process;

const std::string kDemos = std::string(SEEK_SOURCE_DIR) + "/clients/data/demos/peg2d/";

std::vector<std::string> example_demo_paths() {
  return {kDemos + "teacher_a_north.csv", kDemos + "teacher_b_west.csv",
          kDemos + "teacher_c_south_irregular.csv"};
}

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(SeekctlFit, FitsTheExampleDemonstrationsAndWritesTheSkill) {
  const std::string dir = testing::scratch_directory("SeekctlFit.Fits");
  std::vector<std::string> argv = {binary("seekctl"), "fit"};
  for (const std::string& p : example_demo_paths()) argv.push_back(p);
  for (const char* a : {"--motion", "x,y", "--wrench", "fx,fy"}) argv.push_back(a);
  argv.push_back("-o");
  argv.push_back(dir + "/skill.json");
  const testing::ProcessResult result = run_process(argv);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("3 demonstration(s)"));
  EXPECT_THAT(result.out,
              HasSubstr("exploration distribution (search frame): 1 Gaussian component(s)"));
  EXPECT_THAT(result.out, HasSubstr("moving +x at"));
  EXPECT_THAT(result.out, HasSubstr("(irregular period: resampled)"));

  v1::Skill skill;
  convert::from_json(read_file(dir + "/skill.json"), "skill.json", &skill);
  EXPECT_EQ(skill.motion_size(), 2);
  EXPECT_THAT(result.out, HasSubstr("skill " + skill.id()));
  EXPECT_NO_THROW(convert::from_proto(skill, "skill"));
}

TEST(SeekctlFit, ABadCsvGivesOneLineNamingFileLineAndColumn) {
  const std::string dir = testing::scratch_directory("SeekctlFit.BadCsv");
  std::string text = "t,x,y\n";
  for (int i = 0; i < 12; ++i) text += std::to_string(i == 6 ? 4 : i) + ",0.1,0.2\n";
  write_file(dir + "/bad.csv", text);
  const testing::ProcessResult result = run_process({binary("seekctl"), "fit", dir + "/bad.csv"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_EQ(
      result.err,
      "seekctl: error: " + dir +
          "/bad.csv:8: column 1 (t): must be greater than the previous timestamp (4 after 5)\n");
  EXPECT_TRUE(result.out.empty());
}

TEST(SeekctlFit, BadInputExitsWithTwo) {
  const std::string demo = example_demo_paths()[0];
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"fit", "/no/such/file.csv"}, "/no/such/file.csv: cannot open: No such file or directory"},
      {{"fit", demo, "--motion", "x,q"}, "--motion[1]: 'q' is not a pose coordinate"},
      {{"fit", demo, "--motion", "x,rz"}, "no channel 'rz' (requested as a motion coordinate)"},
      {{"fit", demo, "--components", "many"}, "--components: 'many' is not a component count"},
      {{"fit", demo, "--no-such-option"},
       "The following argument was not expected: --no-such-option"},
      {{"fit"}, "demonstrations is required"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> argv = {binary("seekctl")};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const testing::ProcessResult result = run_process(argv);
    EXPECT_EQ(result.exit_code, 2) << c.message;
    EXPECT_THAT(result.err, HasSubstr(c.message));
  }
}

TEST(SeekctlFit, HelpListsEveryOption) {
  const testing::ProcessResult result = run_process({binary("seekctl"), "fit", "--help"});
  EXPECT_EQ(result.exit_code, 0);
  for (const char* option :
       {"--motion", "--wrench", "--components", "--max-components", "--dynamics-components",
        "--rotation-length-scale", "--resample-period", "--restarts", "--seed", "--output"}) {
    EXPECT_THAT(result.out, HasSubstr(option));
  }
}

}  // namespace
}  // namespace seek
