#include "services/records/trace_csv.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "services/base/csv_table.h"
#include "services/base/error.h"

namespace seek::records {
namespace {

std::string format(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

}  // namespace

void write_trace_header(std::ostream& out) {
  for (const std::string_view name : kTraceNumberColumns) out << name << ',';
  for (std::size_t i = 0; i < kTraceLabelColumns.size(); ++i)
    out << kTraceLabelColumns[i] << (i + 1 < kTraceLabelColumns.size() ? ',' : '\n');
}

void write_trace_row(std::ostream& out, const TraceRow& row) {
  char buffer[32];
  const auto number = [&](double value) {
    std::snprintf(buffer, sizeof buffer, "%.9g,", value);
    out << buffer;
  };
  number(row.t);
  for (const std::array<double, 4>* block : {&row.pose, &row.setpoint, &row.wrench, &row.command}) {
    for (const double value : *block) number(value);
  }
  out << row.phase << ',' << row.fri_state << ',' << row.quality << '\n';
}

Trace parse_trace_csv(std::string_view text, const std::string& source) {
  const auto& kColumns = kTraceNumberColumns;
  const auto& kIgnored = kTraceLabelColumns;
  const CsvTable table(text, source, "seek-agent's trace columns t,x,y,z,rz,setpoint_x,...");
  std::vector<int> file_column(kColumns.size(), -1);
  for (std::size_t c = 0; c < table.header().size(); ++c) {
    const std::string name(table.header()[c]);
    const auto known = std::find(kColumns.begin(), kColumns.end(), name);
    if (known != kColumns.end()) {
      int& slot = file_column[static_cast<std::size_t>(known - kColumns.begin())];
      if (slot >= 0) throw InputError(table.where(-1, c, "'" + name + "'"), "column appears twice");
      slot = static_cast<int>(c);
    } else if (std::find(kIgnored.begin(), kIgnored.end(), name) == kIgnored.end()) {
      throw InputError(
          table.where(-1, c, "'" + name + "'"),
          "unknown column; a trace has t, x y z rz, setpoint_*, fx fy fz tz, command_* "
          "(and phase, fri_state, quality)");
    }
  }
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    if (file_column[k] < 0) {
      throw InputError(source + ":1",
                       "no column '" + std::string(kColumns[k]) + "'; is this a seek-agent trace?");
    }
  }
  const auto rows = static_cast<Eigen::Index>(table.rows());
  if (rows < 2)
    throw InputError(source, "has " + std::to_string(rows) + " rows; a trace needs at least 2");
  Trace trace;
  trace.name = source;
  trace.t.resize(rows);
  for (Eigen::MatrixXd* m : {&trace.pose, &trace.setpoint, &trace.wrench, &trace.command})
    m->resize(rows, 4);
  for (Eigen::Index r = 0; r < rows; ++r) {
    const auto row = static_cast<std::size_t>(r);
    trace.t[r] = table.number(row, static_cast<std::size_t>(file_column[0]));
    if (r > 0 && !(trace.t[r] > trace.t[r - 1])) {
      throw InputError(table.where(r, static_cast<std::size_t>(file_column[0])),
                       "must be greater than the previous time (" + format("%g", trace.t[r]) +
                           " after " + format("%g", trace.t[r - 1]) + ")");
    }
    Eigen::MatrixXd* blocks[] = {&trace.pose, &trace.setpoint, &trace.wrench, &trace.command};
    for (int b = 0; b < 4; ++b) {
      for (int i = 0; i < 4; ++i) {
        (*blocks[b])(r, i) = table.number(
            row, static_cast<std::size_t>(file_column[static_cast<std::size_t>(1 + 4 * b + i)]));
      }
    }
  }
  return trace;
}

std::string trial_file_name(const std::string& kind, const std::string& trial_id) {
  std::string name = trial_id;
  for (char& ch : name) {
    if (ch == '/') ch = '_';
  }
  return kind + "_" + name + ".csv";
}

}  // namespace seek::records
