// seekctl verify: a campaign's journal against seek-sim's ground truth (fixtures from a real
// table1 run): agreement tabulated, and every kind of disagreement named with exit code 2.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "services/base/files.h"
#include "tests/support/process.h"

namespace seek {
namespace {

using ::testing::HasSubstr;

const std::string kFixtures = std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/campaigns/";
const std::string kJournal = kFixtures + "peg.journal";
const std::string kTruth = kFixtures + "peg.truth.jsonl";

testing::ProcessResult verify(const std::string& journal, const std::string& truth,
                              std::vector<std::string> extra = {}) {
  std::vector<std::string> args{
      testing::binary("seekctl"), "verify", "--journal", journal, "--truth", truth};
  args.insert(args.end(), extra.begin(), extra.end());
  return testing::run_process(args);
}

// The truth fixture with `from` replaced by `to` in its line for trial 2 (the seated one).
std::string altered_truth(const std::string& dir, const std::string& from, const std::string& to) {
  std::string text = read_text_file(kTruth);
  const std::size_t line = text.find("{\"trial\":2,");
  const std::size_t at = text.find(from, line);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = dir + "/truth.jsonl";
  write_text_file(path, text);
  return path;
}

TEST(SeekctlVerify, AgreeingWitnessesGiveTheTable) {
  const std::string dir = testing::scratch_directory("SeekctlVerify.Agree");
  const auto result = verify(kJournal, kTruth, {"--curves", dir + "/time.svg"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.err, HasSubstr("agree on all 3 trials"));
  EXPECT_THAT(result.out, HasSubstr("table1/tshix-300"));
  EXPECT_THAT(result.out, HasSubstr("1/3 [6%, 79%]"));  // seated, with its Wilson interval
  EXPECT_THAT(result.out, HasSubstr("passed near"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/time.svg"));
  const auto markdown = verify(kJournal, kTruth, {"--format", "markdown"});
  ASSERT_EQ(markdown.exit_code, 0) << markdown.err;
  EXPECT_THAT(markdown.out, HasSubstr("| label | seated |"));
  EXPECT_THAT(markdown.out, HasSubstr("| --- |"));
}

TEST(SeekctlVerify, ADisagreementNamesTheTrialAndFails) {
  const std::string dir = testing::scratch_directory("SeekctlVerify.Disagree");
  const auto seated =
      verify(kJournal, altered_truth(dir, "\"inserted\":true", "\"inserted\":false"));
  EXPECT_EQ(seated.exit_code, 2);
  EXPECT_THAT(seated.err, HasSubstr("robot-1/1797442251/2"));
  EXPECT_THAT(seated.err, HasSubstr("the journal says success"));
  const auto force = verify(kJournal, altered_truth(dir, "\"max_force\":", "\"max_force\":9"));
  EXPECT_EQ(force.exit_code, 2);
  EXPECT_THAT(force.err, HasSubstr("peak force"));
}

TEST(SeekctlVerify, APeakForceOverLostMeasurementsMayDifferMore) {
  // 8 % apart: a disagreement, unless the agent missed measurements the simulator counted
  // (600 of 29379: 5 % + 5 x 2.0 % = 15.2 % allowed).
  const std::string dir = testing::scratch_directory("SeekctlVerify.Missed");
  const std::string seated_force = "\"max_force\":35.78552440138601";
  const std::string truth = altered_truth(dir, seated_force, "\"max_force\":38.65");
  const auto whole = verify(kJournal, truth);
  EXPECT_EQ(whole.exit_code, 2);
  EXPECT_THAT(whole.err, HasSubstr("peak force 35.79 N in the journal, 38.65 N in the truth\n"));
  std::string journal = read_text_file(kJournal);
  const std::string cycles = "\"timing\":{\"cycles\":\"28779\"";
  const std::size_t at = journal.find(cycles);
  ASSERT_NE(at, std::string::npos);
  journal.insert(at + cycles.size(), ",\"missed\":\"600\"");
  write_text_file(dir + "/missed.journal", journal);
  const auto lossy = verify(dir + "/missed.journal", truth);
  EXPECT_EQ(lossy.exit_code, 0) << lossy.err;
  const auto far =
      verify(dir + "/missed.journal", altered_truth(dir, seated_force, "\"max_force\":45"));
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_THAT(far.err, HasSubstr("(the agent missed 600 of 29379 measurements)"));
  // Where the truth knows the force's highest sample (60 N), one lost sample could have moved
  // the agent's filter by alpha = 0.158 (1 ms at 30 Hz) of it, 9.5 N, more: 45 N agrees.
  const auto chattering =
      verify(dir + "/missed.journal",
             altered_truth(dir, seated_force, "\"max_force\":45,\"max_raw_force\":60"));
  EXPECT_EQ(chattering.exit_code, 0) << chattering.err;
}

TEST(SeekctlVerify, MissingAndMalformedTruthAreNamed) {
  const std::string dir = testing::scratch_directory("SeekctlVerify.Bad");
  // Only trial 1's line: trials 2 and 3 are journalled without truth.
  std::ifstream in(kTruth);
  std::string first;
  std::getline(in, first);
  write_text_file(dir + "/one.jsonl", first + "\n");
  const auto missing = verify(kJournal, dir + "/one.jsonl");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("robot-1/1797442251/3"));
  EXPECT_THAT(missing.err, HasSubstr("no truth.jsonl line"));
  write_text_file(dir + "/bad.jsonl", first + "\n{\"trial\": \"two\"}\n");
  const auto malformed = verify(kJournal, dir + "/bad.jsonl");
  EXPECT_EQ(malformed.exit_code, 2);
  EXPECT_THAT(malformed.err, HasSubstr("bad.jsonl:2"));
  EXPECT_THAT(malformed.err, HasSubstr("TrialTruth"));
}

}  // namespace
}  // namespace seek

namespace seek {
namespace {

// A trial seek-sim's --duration cut short: whatever the agent journalled pairs with it, except
// a success the simulator did not see; it is counted as its own failure class.
TEST(SeekctlVerify, ATrialTheCampaignsEndCutShortPairsUnlessTheJournalClaimsASeating) {
  const std::string dir = testing::scratch_directory("SeekctlVerify.CutShort");
  std::string text = read_text_file(kTruth);
  const std::size_t line = text.find("{\"trial\":2,");
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from, line);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("\"reason\":\"inserted\"", "\"reason\":\"campaign ended\"");
  replace("\"agent_outcome\":\"success\"", "\"agent_outcome\":\"none\"");
  write_text_file(dir + "/seated.jsonl", text);
  const auto seated = verify(kJournal, dir + "/seated.jsonl");
  EXPECT_EQ(seated.exit_code, 0) << seated.err;  // seated before the end: the journal may say so
  replace("\"inserted\":true", "\"inserted\":false");
  write_text_file(dir + "/not-seated.jsonl", text);
  const auto claimed = verify(kJournal, dir + "/not-seated.jsonl");
  EXPECT_EQ(claimed.exit_code, 2);
  EXPECT_THAT(claimed.err, HasSubstr("simulator ended the campaign before any seating"));
}

}  // namespace
}  // namespace seek

namespace seek {
namespace {

// The hole-found reflex's triggers, as the journal has them, against the dips the simulator
// saw: a trigger where the tool never left the surface, or a seating the two disagree on, is
// named; agreeing ones are counted in the table.
TEST(SeekctlVerify, EachReflexTriggerMustBeADipTheSimulatorSaw) {
  const std::string dir = testing::scratch_directory("SeekctlVerify.Reflex");
  std::string journal = read_text_file(kJournal);
  const std::size_t outcome = journal.find("{\"outcome\":{\"trial_id\":\"robot-1/1797442251/2\"");
  ASSERT_NE(outcome, std::string::npos);
  journal.insert(outcome + std::string("{\"outcome\":{").size(),
                 "\"reflex_triggers\":2,\"triggers\":[{\"time\":3.0,\"depth\":0.0002},"
                 "{\"time\":5.0,\"depth\":0.0003,\"seated\":true}],");
  write_text_file(dir + "/journal", journal);
  const std::string truth = read_text_file(kTruth);
  const auto with_dips = [&](const std::string& dips) {
    std::string text = truth;
    const std::size_t line = text.find("{\"trial\":2,");
    text.insert(line + 1, "\"dips\":[" + dips + "],");
    const std::string path = dir + "/truth.jsonl";
    write_text_file(path, text);
    return path;
  };
  const std::string both =
      "{\"start\":2.9,\"end\":3.4,\"depth\":0.0004},"
      "{\"start\":4.99,\"end\":5.5,\"depth\":0.01,\"inserted\":true}";
  const auto agree = verify(dir + "/journal", with_dips(both));
  ASSERT_EQ(agree.exit_code, 0) << agree.err;
  EXPECT_THAT(agree.out, HasSubstr("2: 1, 1"));  // triggers: seated, false

  const auto flat = verify(
      dir + "/journal", with_dips("{\"start\":4.99,\"end\":5.5,\"depth\":0.01,\"inserted\":true}"));
  EXPECT_EQ(flat.exit_code, 2);
  EXPECT_THAT(flat.err, HasSubstr("robot-1/1797442251/2"));
  EXPECT_THAT(flat.err, HasSubstr("triggered at 3.000 s, 0.20 mm below"));

  const auto unseated =
      verify(dir + "/journal", with_dips("{\"start\":2.9,\"end\":3.4,\"depth\":0.0004},{\"start\":"
                                         "4.99,\"end\":5.5,\"depth\":0.01}"));
  EXPECT_EQ(unseated.exit_code, 2);
  EXPECT_THAT(unseated.err, HasSubstr("trigger at 5.000 s seated, the simulator says it did not"));
}

}  // namespace
}  // namespace seek

namespace seek {
namespace {

// The bound of optimal search on the table and the figure: for the campaign's disc of starts
// and the skill's prior; a sweep width with nothing to bound is refused.
TEST(SeekctlVerify, TheBoundOfOptimalSearchIsTabulatedAndDrawn) {
  const std::string dir = testing::scratch_directory("SeekctlVerify.Bound");
  const std::string skill =
      std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json";
  const auto result = verify(kJournal, kTruth,
                             {"--sweep-width", "1.7", "--speed", "10", "--disc-radius", "15",
                              "--skill", skill, "--curves", dir + "/time.svg"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out,
              HasSubstr("seated / P*, at the median and the limit (holes uniform in 15 mm)"));
  EXPECT_THAT(result.out, HasSubstr("(the skill's prior)"));
  const std::string svg = read_text_file(dir + "/time.svg");
  EXPECT_THAT(svg, HasSubstr("P*(t), holes uniform in 15 mm, W 1.70 mm at 10 mm/s"));
  EXPECT_THAT(svg, HasSubstr("stroke-dasharray"));
  const auto nothing = verify(kJournal, kTruth, {"--sweep-width", "1.7"});
  EXPECT_EQ(nothing.exit_code, 2);
  EXPECT_THAT(nothing.err, HasSubstr("--disc-radius"));
}

}  // namespace
}  // namespace seek
