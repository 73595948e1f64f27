#pragma once
// seek-agent's trial traces and flight records (one CSV layout), read back for figures.

#include <Eigen/Core>
#include <string>
#include <string_view>

namespace seek::plot {

// A trial as the agent traced it (or a flight record): seek-agent's CSV of pose, setpoint,
// measured wrench and superposed wrench.
struct Trace {
  std::string name;
  Eigen::VectorXd t;
  Eigen::MatrixXd pose, setpoint, wrench, command;  // n x 4: x y z rz / fx fy fz tz
};

// Parses a trace; InputError names the file, line and column of anything wrong.
Trace parse_trace_csv(std::string_view text, const std::string& source);

}  // namespace seek::plot
