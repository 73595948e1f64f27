#include "services/demonstration/demonstration_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek::learn {
namespace {

using ::testing::HasSubstr;

// A valid CSV with `rows` samples of t,x,y,fx at 10 ms.
std::string valid_csv(int rows = 12, const std::string& header = "t,x,y,fx") {
  std::string text = header + "\n";
  for (int i = 0; i < rows; ++i) {
    text += std::to_string(i * 0.01) + "," + std::to_string(0.001 * i) + ",0.5,-1.25\n";
  }
  return text;
}

// The InputError of parsing `text`, or a test failure.
InputError parse_error(const std::string& text) {
  try {
    parse_demonstration_csv(text, "demo.csv");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "expected an InputError for:\n" << text;
  return InputError("", "");
}

TEST(DemonstrationCsv, ParsesAValidFile) {
  const Demonstration demo = parse_demonstration_csv(valid_csv(), "demo.csv");
  EXPECT_EQ(demo.name, "demo.csv");
  EXPECT_EQ(demo.channels, (std::vector<Channel>{Channel::kX, Channel::kY, Channel::kFx}));
  ASSERT_EQ(demo.samples(), 12);
  EXPECT_DOUBLE_EQ(demo.t[3], 0.03);
  EXPECT_DOUBLE_EQ(demo.values(3, 0), 0.003);
  EXPECT_DOUBLE_EQ(demo.values(11, 2), -1.25);
}

TEST(DemonstrationCsv, AcceptsCrlfSpacesPlusSignsAnyColumnOrderAndTrailingBlankLines) {
  std::string text = "x , t,fz\r\n";
  for (int i = 0; i < 10; ++i) text += " +1.5, " + std::to_string(i) + " ,2e1\r\n";
  text += "\r\n\n";
  const Demonstration demo = parse_demonstration_csv(text, "demo.csv");
  EXPECT_EQ(demo.samples(), 10);
  EXPECT_DOUBLE_EQ(demo.t[9], 9.0);
  EXPECT_DOUBLE_EQ(demo.values(0, 0), 1.5);
  EXPECT_DOUBLE_EQ(demo.values(0, 1), 20.0);
}

TEST(DemonstrationCsv, RoundTripsBitForBit) {
  Demonstration demo = parse_demonstration_csv(valid_csv(), "demo.csv");
  demo.values(2, 1) = 0.1 + 0.2;
  const Demonstration again = parse_demonstration_csv(format_demonstration_csv(demo), "demo.csv");
  EXPECT_EQ(again.t, demo.t);
  EXPECT_EQ(again.values, demo.values);
}

TEST(DemonstrationCsv, RejectsAnEmptyFile) {
  EXPECT_EQ(parse_error("").where(), "demo.csv:1");
  EXPECT_THAT(parse_error("\n").detail(), HasSubstr("no header row"));
}

TEST(DemonstrationCsv, RejectsMissingT) {
  const InputError e = parse_error(valid_csv(12, "time,x,y,fx"));
  EXPECT_EQ(e.where(), "demo.csv:1: column 1 ('time')");
  EXPECT_THAT(e.detail(), HasSubstr("unknown column"));
  const InputError missing = parse_error("x,y\n1,2\n");
  EXPECT_EQ(missing.where(), "demo.csv:1");
  EXPECT_THAT(missing.detail(), HasSubstr("no column 't'"));
}

TEST(DemonstrationCsv, RejectsUnknownAndDuplicateColumns) {
  const InputError unknown = parse_error(valid_csv(12, "t,x,y,speed"));
  EXPECT_EQ(unknown.where(), "demo.csv:1: column 4 ('speed')");
  EXPECT_THAT(unknown.detail(),
              HasSubstr("expected t, x y z rx ry rz (pose) or fx fy fz tx ty tz (wrench)"));
  EXPECT_EQ(parse_error(valid_csv(12, "t,x,x,fx")).where(), "demo.csv:1: column 3 ('x')");
  EXPECT_THAT(parse_error(valid_csv(12, "t,x,x,fx")).detail(), HasSubstr("appears twice"));
  EXPECT_THAT(parse_error(valid_csv(12, "t,x,t,fx")).detail(), HasSubstr("column t appears twice"));
  EXPECT_EQ(parse_error(valid_csv(12, "t,x,,fx")).where(), "demo.csv:1: column 3 (empty)");
}

TEST(DemonstrationCsv, RejectsNonIncreasingTimestamps) {
  std::string text = valid_csv();
  text.replace(text.find("0.050000,"), 9, "0.030000,");  // row 6 (line 7) goes back in time
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "demo.csv:7: column 1 (t)");
  EXPECT_EQ(e.detail(), "must be greater than the previous timestamp (0.03 after 0.04)");
}

TEST(DemonstrationCsv, RejectsDuplicateTimestamps) {
  std::string text = valid_csv();
  text.replace(text.find("0.050000,"), 9, "0.040000,");
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "demo.csv:7: column 1 (t)");
  EXPECT_EQ(e.detail(), "duplicate timestamp 0.04");
}

TEST(DemonstrationCsv, RejectsNanAndInfinity) {
  for (const char* bad : {"nan", "NaN", "inf", "-inf", "infinity"}) {
    std::string text = valid_csv();
    text.replace(text.find("-1.25"), 5, bad);  // first data row, fx
    const InputError e = parse_error(text);
    EXPECT_EQ(e.where(), "demo.csv:2: column 4 (fx)") << bad;
    EXPECT_EQ(e.detail(), "'" + std::string(bad) + "' is not a finite number") << bad;
  }
}

TEST(DemonstrationCsv, RejectsOverflowingNumbers) {
  std::string text = valid_csv();
  text.replace(text.find("-1.25"), 5, "1e999");
  EXPECT_EQ(parse_error(text).detail(), "'1e999' is out of the range of a double");
}

TEST(DemonstrationCsv, RejectsRaggedRows) {
  std::string text = valid_csv();
  text.replace(text.find("0.5,-1.25\n"), 10, "0.5\n");
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "demo.csv:2");
  EXPECT_EQ(e.detail(), "has 3 values; the header has 4 columns");
  std::string longer = valid_csv();
  longer.replace(longer.rfind("-1.25"), 5, "-1.25,7");
  EXPECT_EQ(parse_error(longer).where(), "demo.csv:13");
}

TEST(DemonstrationCsv, RejectsTextAndEmptyValues) {
  std::string text = valid_csv();
  text.replace(text.find("0.5"), 3, "0.5mm");
  EXPECT_EQ(parse_error(text).detail(), "'0.5mm' is not a number");
  EXPECT_EQ(parse_error(text).where(), "demo.csv:2: column 3 (y)");
  std::string empty = valid_csv();
  empty.replace(empty.find("0.5"), 3, "");
  EXPECT_EQ(parse_error(empty).detail(), "empty value; expected a number");
}

TEST(DemonstrationCsv, RejectsBlankLinesInside) {
  std::string text = valid_csv();
  text.insert(text.find("0.030000"), "\n");
  const InputError e = parse_error(text);
  EXPECT_EQ(e.where(), "demo.csv:5");
  EXPECT_THAT(e.detail(), HasSubstr("empty line"));
}

TEST(DemonstrationCsv, RejectsTooFewSamples) {
  const InputError e = parse_error(valid_csv(9));
  EXPECT_EQ(e.where(), "demo.csv");
  EXPECT_EQ(e.detail(), "has 9 samples; a demonstration needs at least 10");
}

TEST(DemonstrationCsv, RejectsAFileWithoutPose) {
  std::string text = "t,fx\n";
  for (int i = 0; i < 10; ++i) text += std::to_string(i) + ",1\n";
  EXPECT_THAT(parse_error(text).detail(), HasSubstr("no pose channel"));
}

TEST(DemonstrationCsv, RequireChannelsNamesTheHeader) {
  const Demonstration demo = parse_demonstration_csv(valid_csv(), "demo.csv");
  try {
    require_channels(demo, {Channel::kX, Channel::kRz}, "as a motion coordinate");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "demo.csv:1");
    EXPECT_EQ(e.detail(), "no channel 'rz' (requested as a motion coordinate); it has t,x,y,fx");
  }
}

}  // namespace
}  // namespace seek::learn
