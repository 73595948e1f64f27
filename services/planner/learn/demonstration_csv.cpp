#include "services/planner/learn/demonstration_csv.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "services/planner/common/error.h"
#include "services/planner/common/number_format.h"

namespace seek::learn {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(trim(line.substr(start)));
      return fields;
    }
    fields.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

// The file's lines, without their line ends.
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::string location(const std::string& source, size_t line, size_t column,
                     std::string_view name) {
  return source + ":" + std::to_string(line) + ": column " + std::to_string(column) + " (" +
         std::string(name) + ")";
}

}  // namespace

Demonstration parse_demonstration_csv(std::string_view text, const std::string& source) {
  const std::vector<std::string_view> lines = split_lines(text);
  if (lines.empty() || trim(lines[0]).empty()) {
    throw InputError(source + ":1", "no header row; expected column names such as t,x,y,fx,fy");
  }

  // Header: map every file column to t or a channel.
  const std::vector<std::string_view> header = split_fields(lines[0]);
  Demonstration demo;
  demo.name = source;
  demo.channels_origin = source + ":1";
  int t_column = -1;                       // file column of t
  std::vector<int> channel_of_column;      // file column -> index into demo.channels, -1 for t
  std::vector<size_t> file_column_of_channel;
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string name(header[c]);
    const std::string where = location(source, 1, c + 1, name.empty() ? "empty" : "'" + name + "'");
    if (name == "t") {
      if (t_column >= 0) throw InputError(where, "column t appears twice");
      t_column = static_cast<int>(c);
      channel_of_column.push_back(-1);
      continue;
    }
    const std::optional<Channel> channel = parse_channel(name);
    if (!channel) {
      throw InputError(where,
                       "unknown column; expected t, x y z rx ry rz (pose) or fx fy fz tx ty tz "
                       "(wrench)");
    }
    if (demo.has(*channel)) throw InputError(where, "column appears twice");
    channel_of_column.push_back(static_cast<int>(demo.channels.size()));
    file_column_of_channel.push_back(c);
    demo.channels.push_back(*channel);
  }
  if (t_column < 0) {
    throw InputError(source + ":1", "no column 't'; the header must name a time column t (s)");
  }

  // Rows after the header, up to trailing blank lines.
  size_t last = lines.size();
  while (last > 1 && trim(lines[last - 1]).empty()) --last;
  const size_t rows = last - 1;
  std::vector<size_t> line_of_sample(rows);
  demo.t.resize(static_cast<Eigen::Index>(rows));
  demo.values.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(demo.channels.size()));
  for (size_t r = 0; r < rows; ++r) {
    const size_t line_number = r + 2;
    line_of_sample[r] = line_number;
    const std::string_view line = lines[r + 1];
    if (trim(line).empty()) {
      throw InputError(source + ":" + std::to_string(line_number),
                       "empty line; every row after the header needs " +
                           std::to_string(header.size()) + " values");
    }
    const std::vector<std::string_view> fields = split_fields(line);
    if (fields.size() != header.size()) {
      throw InputError(source + ":" + std::to_string(line_number),
                       "has " + std::to_string(fields.size()) + " values; the header has " +
                           std::to_string(header.size()) + " columns");
    }
    for (size_t c = 0; c < fields.size(); ++c) {
      const std::string where = location(source, line_number, c + 1, header[c]);
      const std::string_view field = fields[c];
      if (field.empty()) throw InputError(where, "empty value; expected a number");
      double value = 0;
      const char* begin = field.data();
      const char* end = begin + field.size();
      if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
      const auto [ptr, error] = std::from_chars(begin, end, value);
      if (error == std::errc::result_out_of_range) {
        throw InputError(where, "'" + std::string(field) + "' is out of the range of a double");
      }
      if (error != std::errc() || ptr != end) {
        throw InputError(where, "'" + std::string(field) + "' is not a number");
      }
      if (!std::isfinite(value)) {
        throw InputError(where, "'" + std::string(field) + "' is not a finite number");
      }
      const int channel = channel_of_column[c];
      if (channel < 0) {
        demo.t[static_cast<Eigen::Index>(r)] = value;
      } else {
        demo.values(static_cast<Eigen::Index>(r), channel) = value;
      }
    }
  }

  validate_demonstration(
      demo, source, [&](Eigen::Index sample, int column) {
        const size_t line = line_of_sample[static_cast<size_t>(sample)];
        if (column < 0) return location(source, line, static_cast<size_t>(t_column) + 1, "t");
        const size_t file_column = file_column_of_channel[static_cast<size_t>(column)];
        return location(source, line, file_column + 1, header[file_column]);
      });
  return demo;
}

std::string format_demonstration_csv(const Demonstration& demo) {
  std::string out = "t";
  for (Channel c : demo.channels) {
    out += ',';
    out += channel_name(c);
  }
  out += '\n';
  for (Eigen::Index i = 0; i < demo.samples(); ++i) {
    append_double(out, demo.t[i]);
    for (Eigen::Index c = 0; c < demo.values.cols(); ++c) {
      out += ',';
      append_double(out, demo.values(i, c));
    }
    out += '\n';
  }
  return out;
}

}  // namespace seek::learn
