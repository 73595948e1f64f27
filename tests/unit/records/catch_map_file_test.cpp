// The catch map's file format: what the writer writes the reader reads back, and a file of
// another version, with a cell missing or twice, or a value out of range is refused naming the
// file, the line and the field.

#include "services/records/catch_map_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "services/base/error.h"

namespace seek::records {
namespace {

using ::testing::HasSubstr;

std::vector<CatchCell> grid() {
  std::vector<CatchCell> cells;
  for (double direction : {0.0, 45.0})
    for (double offset : {0.0, 0.5}) {
      CatchCell c;
      c.part = "h9-d9";
      c.direction_deg = direction;
      c.offset_mm = offset;
      c.speed_mm_s = 10;
      c.force_n = 10;
      c.stiffness_n_m = 300;
      c.passes = 4;
      c.caught = offset == 0 ? 4 : 1;
      cells.push_back(c);
    }
  return cells;
}

std::string refusal(const std::string& text) {
  try {
    parse_catch_map(text, "map.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CatchMapFile, WhatIsWrittenReadsBack) {
  const std::string text = format_catch_map(grid());
  EXPECT_THAT(text, ::testing::StartsWith("# seek catch map, version 2\nscene,part,direction_deg"));
  const std::vector<CatchCell> back = parse_catch_map(text, "map.csv");
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[1].part, "h9-d9");
  EXPECT_EQ(back[1].offset_mm, 0.5);
  EXPECT_EQ(back[2].direction_deg, 45);
  EXPECT_EQ(back[1].caught, 1);
  EXPECT_DOUBLE_EQ(back[1].probability(), 0.25);
  EXPECT_EQ(format_catch_map(back), text);
}

TEST(CatchMapFile, AnotherVersionIsRefusedAtItsFirstLine) {
  EXPECT_THAT(refusal("offset_mm,speed_mm_s,force_n\n0,2,10\n"),
              HasSubstr("map.csv:1: is not a versioned catch map"));
  std::string v3 = format_catch_map(grid());
  v3.replace(v3.find("version 2"), 9, "version 3");
  EXPECT_THAT(refusal(v3), HasSubstr("map.csv:1: is catch map version '3'"));
  EXPECT_THAT(refusal(v3), HasSubstr("seek-sim --catch-map"));
}

TEST(CatchMapFile, AMissingOrRepeatedCellIsRefused) {
  std::vector<CatchCell> cells = grid();
  cells.pop_back();
  EXPECT_THAT(refusal(format_catch_map(cells)),
              HasSubstr("misses the cell direction 45 deg, offset 0.5 mm"));
  cells.push_back(cells.front());
  EXPECT_THAT(refusal(format_catch_map(cells)),
              HasSubstr("map.csv:6: column 4 (offset_mm): repeats a cell"));
}

TEST(CatchMapFile, ValuesOutOfRangeAreRefusedNamingLineAndColumn) {
  std::string text = format_catch_map(grid());
  const std::string line = "peg,h9-d9,0.0,0.500,0.0,10.0,10.0,300,0,4,1,0.2500";
  ASSERT_NE(text.find(line), std::string::npos);
  auto with = [&](const std::string& replacement) {
    std::string t = text;
    t.replace(t.find(line), line.size(), replacement);
    return refusal(t);
  };
  EXPECT_THAT(with("peg,h9-d9,0.0,0.500,0.0,10.0,10.0,300,0,4,5,1.2500"),
              HasSubstr("map.csv:4: column 11 (caught): must be a whole number in 0..passes"));
  EXPECT_THAT(with("peg,h9-d9,0.0,-0.500,0.0,10.0,10.0,300,0,4,1,0.2500"),
              HasSubstr("map.csv:4: column 4 (offset_mm): must be >= 0"));
  EXPECT_THAT(with("peg,h7-g6,0.0,0.500,0.0,10.0,10.0,300,0,4,1,0.2500"),
              HasSubstr("map.csv:4: column 2 (part): differs from the first row's 'h9-d9'"));
  EXPECT_THAT(with("peg,h9-d9,0.0,0.500,0.0,10.0,10.0,300,0,4,1,0.9"),
              HasSubstr("column 12 (p_caught): is not caught / passes"));
  EXPECT_THAT(with("peg,h9-d9,0.0,0.500"), HasSubstr("map.csv:4: has 4 values"));
  EXPECT_THAT(refusal("# seek catch map, version 2\n"), HasSubstr("map.csv:2: no header row"));
}

}  // namespace
}  // namespace seek::records
