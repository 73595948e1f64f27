#include "services/demonstration/demonstration_csv.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "services/base/csv_table.h"
#include "services/base/error.h"
#include "services/base/number_format.h"

namespace seek {

Demonstration parse_demonstration_csv(std::string_view text, const std::string& source) {
  const CsvTable table(text, source, "column names such as t,x,y,fx,fy");
  const std::vector<std::string_view>& header = table.header();

  // Header: map every file column to t or a channel.
  Demonstration demo;
  demo.name = source;
  demo.channels_origin = source + ":1";
  int t_column = -1;                   // file column of t
  std::vector<int> channel_of_column;  // file column -> index into demo.channels, -1 for t
  std::vector<size_t> file_column_of_channel;
  for (size_t c = 0; c < header.size(); ++c) {
    const std::string name(header[c]);
    const std::string where = table.where(-1, c, name.empty() ? "empty" : "'" + name + "'");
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

  const size_t rows = table.rows();
  demo.t.resize(static_cast<Eigen::Index>(rows));
  demo.values.resize(static_cast<Eigen::Index>(rows),
                     static_cast<Eigen::Index>(demo.channels.size()));
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < header.size(); ++c) {
      const double value = table.number(r, c);
      const int channel = channel_of_column[c];
      if (channel < 0) {
        demo.t[static_cast<Eigen::Index>(r)] = value;
      } else {
        demo.values(static_cast<Eigen::Index>(r), channel) = value;
      }
    }
  }

  validate_demonstration(demo, source, [&](Eigen::Index sample, int column) {
    const auto row = static_cast<std::ptrdiff_t>(sample);
    if (column < 0) return table.where(row, static_cast<size_t>(t_column), "t");
    return table.where(row, file_column_of_channel[static_cast<size_t>(column)]);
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

}  // namespace seek
