#pragma once
// seek-agent's trial traces and flight records: one CSV layout, written by the agent and read
// back by seekctl plot. The column list below is the only definition of the layout: the
// writer's header and the reader's columns both come from it.
//   t, x y z rz (m, rad), setpoint_x..rz, fx fy fz tz (N, Nm: the measured wrench),
//   command_fx..tz (the superposed wrench), phase (text), fri_state, quality (codes)

#include <Eigen/Core>
#include <array>
#include <ostream>
#include <string>
#include <string_view>

namespace seek::records {

// The numeric columns, in file order: t, then four blocks of four.
inline constexpr std::array<std::string_view, 17> kTraceNumberColumns = {
    "t",  "x",  "y",  "z",  "rz",         "setpoint_x", "setpoint_y", "setpoint_z", "setpoint_rz",
    "fx", "fy", "fz", "tz", "command_fx", "command_fy", "command_fz", "command_tz"};
// Text and codes, written for people and not drawn.
inline constexpr std::array<std::string_view, 3> kTraceLabelColumns = {"phase", "fri_state",
                                                                       "quality"};

// One line of a trace as the agent writes it.
struct TraceRow {
  double t = 0;
  std::array<double, 4> pose{}, setpoint{}, wrench{}, command{};  // x y z rz / fx fy fz tz
  std::string_view phase;
  int fri_state = 0;
  int quality = 0;
};

void write_trace_header(std::ostream& out);
// Nine significant digits: every float the agent records reads back as the same float.
void write_trace_row(std::ostream& out, const TraceRow& row);

// A trial as the agent traced it (or a flight record), read back.
struct Trace {
  std::string name;
  Eigen::VectorXd t;
  Eigen::MatrixXd pose, setpoint, wrench, command;  // n x 4: x y z rz / fx fy fz tz
};

// Parses a trace; InputError names the file, line and column of anything wrong.
Trace parse_trace_csv(std::string_view text, const std::string& source);

// The file of a trial's trace ("trace") or flight record ("flight") in the agent's folder:
// <kind>_<id>.csv, the id's slashes as underscores (the aggregator's dashboard finds traces by
// it).
std::string trial_file_name(const std::string& kind, const std::string& trial_id);

}  // namespace seek::records
