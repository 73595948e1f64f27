#include "services/base/csv_table.h"

#include <charconv>
#include <cmath>

#include "services/base/error.h"

namespace seek {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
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

}  // namespace

CsvTable::CsvTable(std::string_view text, std::string source, std::string_view expected_header,
                   std::size_t lines_before)
    : source_(std::move(source)), lines_before_(lines_before) {
  const std::vector<std::string_view> lines = split_lines(text);
  if (lines.empty() || trim(lines[0]).empty()) {
    throw InputError(source_ + ":" + std::to_string(lines_before + 1),
                     "no header row; expected " + std::string(expected_header));
  }
  header_ = split_fields(lines[0]);
  size_t last = lines.size();
  while (last > 1 && trim(lines[last - 1]).empty()) --last;
  rows_.reserve(last - 1);
  for (size_t r = 1; r < last; ++r) {
    const std::string where = source_ + ":" + std::to_string(r + 1 + lines_before_);
    if (trim(lines[r]).empty()) {
      throw InputError(where, "empty line; every row after the header needs " +
                                  std::to_string(header_.size()) + " values");
    }
    rows_.push_back(split_fields(lines[r]));
    if (rows_.back().size() != header_.size()) {
      throw InputError(where, "has " + std::to_string(rows_.back().size()) +
                                  " values; the header has " + std::to_string(header_.size()) +
                                  " columns");
    }
  }
}

double CsvTable::number(std::size_t row, std::size_t column) const {
  const std::string_view field = rows_[row][column];
  const auto fail = [&](const std::string& why) {
    return InputError(where(static_cast<std::ptrdiff_t>(row), column), why);
  };
  if (field.empty()) throw fail("empty value; expected a number");
  double value = 0;
  const char* begin = field.data();
  const char* end = begin + field.size();
  if (*begin == '+') ++begin;  // from_chars rejects a leading '+'
  const auto [ptr, error] = std::from_chars(begin, end, value);
  if (error == std::errc::result_out_of_range)
    throw fail("'" + std::string(field) + "' is out of the range of a double");
  if (error != std::errc() || ptr != end)
    throw fail("'" + std::string(field) + "' is not a number");
  if (!std::isfinite(value)) throw fail("'" + std::string(field) + "' is not a finite number");
  return value;
}

int CsvTable::find(std::string_view name) const {
  for (size_t c = 0; c < header_.size(); ++c) {
    if (header_[c] == name) return static_cast<int>(c);
  }
  return -1;
}

std::string CsvTable::where(std::ptrdiff_t row, std::size_t column, std::string_view name) const {
  return source_ + ":" + std::to_string(row + 2 + static_cast<std::ptrdiff_t>(lines_before_)) +
         ": column " + std::to_string(column + 1) + " (" + std::string(name) + ")";
}

}  // namespace seek
