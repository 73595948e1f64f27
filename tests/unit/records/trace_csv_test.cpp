// The trace CSV: what the agent writes reads back exactly, and bad input names the field.

#include "services/records/trace_csv.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "services/base/error.h"

namespace seek::records {
namespace {

using ::testing::HasSubstr;

const char* kHeader =
    "t,x,y,z,rz,setpoint_x,setpoint_y,setpoint_z,setpoint_rz,fx,fy,fz,tz,command_fx,command_fy,"
    "command_fz,command_tz,"
    "phase,fri_state,quality\n";

std::string trace_text(int rows) {
  std::string text = kHeader;
  for (int i = 0; i < rows; ++i) {
    const std::string t = std::to_string(0.01 * i), x = std::to_string(0.001 * i);
    text += t + "," + x + ",0,-" + x + ",0," + x + ",0,0,0,1,2,9,0,0.5,0.5,-10,0,running,2,3\n";
  }
  return text;
}

std::string error_of(const std::string& text) {
  try {
    parse_trace_csv(text, "trace.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(TraceCsv, ReadsEveryBlock) {
  const Trace trace = parse_trace_csv(trace_text(5), "trace.csv");
  ASSERT_EQ(trace.t.size(), 5);
  EXPECT_DOUBLE_EQ(trace.pose(4, 0), 0.004);
  EXPECT_DOUBLE_EQ(trace.pose(4, 2), -0.004);
  EXPECT_DOUBLE_EQ(trace.setpoint(3, 0), 0.003);
  EXPECT_DOUBLE_EQ(trace.wrench(0, 2), 9);
  EXPECT_DOUBLE_EQ(trace.command(0, 2), -10);
}

TEST(TraceCsv, BadInputNamesTheFieldAndWhatWasExpected) {
  std::string text = trace_text(4);
  EXPECT_THAT(error_of("t,x\n0,1\n"), HasSubstr("trace.csv:1: no column 'y'"));
  EXPECT_THAT(error_of("t,x,bogus\n0,1,2\n"),
              HasSubstr("trace.csv:1: column 3 ('bogus'): unknown column"));
  EXPECT_THAT(error_of(std::string(kHeader) + "0,1\n"),
              HasSubstr("trace.csv:2: has 2 values; the header has 20"));
  std::string bad = text;
  bad.replace(bad.find("0.010000,"), 9, "0.000000,");  // the second row goes back in time
  EXPECT_THAT(error_of(bad),
              HasSubstr("trace.csv:3: column 1 (t): must be greater than the previous time"));
  bad = text;
  bad.replace(bad.find(",9,"), 3, ",nan,");
  EXPECT_THAT(error_of(bad),
              HasSubstr("trace.csv:2: column 12 (fz): 'nan' is not a finite number"));
  EXPECT_THAT(error_of(kHeader), HasSubstr("has 0 rows; a trace needs at least 2"));
}

TEST(TraceCsv, TheWritersHeaderIsTheReadersLayout) {
  std::ostringstream out;
  write_trace_header(out);
  EXPECT_EQ(out.str(), kHeader);
}

TEST(TraceCsv, FloatsWrittenReadBackAsTheSameFloats) {
  std::ostringstream out;
  write_trace_header(out);
  std::vector<TraceRow> rows;
  for (int i = 0; i < 50; ++i) {
    TraceRow row;
    row.t = 0.001 * (i + 1) + 1e-7;
    for (int k = 0; k < 4; ++k) {
      // What the agent records: floats (its flight ring), widened to double.
      row.pose[k] = static_cast<float>(0.0123456789 * (i + 1) * (k + 1));
      row.setpoint[k] = static_cast<float>(-1.0 / (i + k + 3));
      row.wrench[k] = static_cast<float>(9.87654321 * k - i);
      row.command[k] = static_cast<float>(1e-5 * i * k);
    }
    row.phase = i % 2 ? "running" : "continuing";
    row.fri_state = 2;
    row.quality = 3;
    rows.push_back(row);
    write_trace_row(out, row);
  }
  const Trace trace = parse_trace_csv(out.str(), "round_trip.csv");
  ASSERT_EQ(trace.t.size(), 50);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(static_cast<float>(trace.t[i]), static_cast<float>(rows[static_cast<size_t>(i)].t));
    for (int k = 0; k < 4; ++k) {
      const TraceRow& row = rows[static_cast<size_t>(i)];
      EXPECT_EQ(static_cast<float>(trace.pose(i, k)),
                static_cast<float>(row.pose[static_cast<size_t>(k)]));
      EXPECT_EQ(static_cast<float>(trace.setpoint(i, k)),
                static_cast<float>(row.setpoint[static_cast<size_t>(k)]));
      EXPECT_EQ(static_cast<float>(trace.wrench(i, k)),
                static_cast<float>(row.wrench[static_cast<size_t>(k)]));
      EXPECT_EQ(static_cast<float>(trace.command(i, k)),
                static_cast<float>(row.command[static_cast<size_t>(k)]));
    }
  }
}

}  // namespace
}  // namespace seek::records
