#pragma once
// The CSV that seek reads: a header row naming the columns, then rows of as many fields.
// Fields are separated by commas; spaces around a field and CRLF line ends are accepted; blank
// lines are accepted only at the end of the file. Nothing else is skipped.

#include <string>
#include <string_view>
#include <vector>

namespace seek {

class CsvTable {
 public:
  // Splits `text` (which must outlive the table); `source` names it in errors. Throws
  // InputError at a missing header (saying `expected_header`), an empty line before the end,
  // or a ragged row.
  // `lines_before`: lines of the file before `text` (a version line its format reads first),
  // so that errors name the file's own line numbers.
  CsvTable(std::string_view text, std::string source,
           std::string_view expected_header = "column names", std::size_t lines_before = 0);

  const std::string& source() const { return source_; }
  const std::vector<std::string_view>& header() const { return header_; }
  std::size_t rows() const { return rows_.size(); }
  std::string_view field(std::size_t row, std::size_t column) const { return rows_[row][column]; }
  // The field as a finite double; InputError naming where() otherwise.
  double number(std::size_t row, std::size_t column) const;
  // File column of `name`, or -1.
  int find(std::string_view name) const;
  // "source:line: column N (name)" of a row's field; row -1 is the header.
  std::string where(std::ptrdiff_t row, std::size_t column, std::string_view name) const;
  std::string where(std::ptrdiff_t row, std::size_t column) const {
    return where(row, column, header_[column]);
  }
  std::size_t line_of(std::size_t row) const { return row + 2 + lines_before_; }

 private:
  std::string source_;
  std::size_t lines_before_ = 0;
  std::vector<std::string_view> header_;
  std::vector<std::vector<std::string_view>> rows_;
};

}  // namespace seek
