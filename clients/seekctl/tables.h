#pragma once
// Tables as seekctl prints them: aligned text for people, CSV for programs.

#include <string>
#include <vector>

namespace seek::cli {

class Table {
 public:
  void header(std::vector<std::string> names) { header_ = std::move(names); }
  void row(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  // Columns padded to their widest cell, two spaces apart.
  std::string text() const;
  // RFC 4180: fields with a comma, quote or line break are quoted.
  std::string csv() const;
  // A GitHub-flavoured markdown table ('|' in a cell escaped).
  std::string markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace seek::cli
