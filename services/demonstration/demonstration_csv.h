#pragma once
// Demonstration CSV: a header row naming the columns, `t` (s) plus any of x y z (m),
// rx ry rz (rad), fx fy fz (N), tx ty tz (Nm), in any order; then one row per sample.
// Fields are separated by commas; spaces around a field and CRLF line ends are accepted;
// blank lines are accepted only at the end of the file. Nothing else is skipped.

#include <string>
#include <string_view>

#include "services/demonstration/demonstration.h"

namespace seek {

// Parses `text`; `source` names it in errors. Throws InputError whose `where` is
// "source:line: column N (name)" at the first problem: missing or duplicate `t`, an unknown or
// duplicate column, a ragged row, a field that is not a finite number, timestamps that do not
// increase, fewer than kMinDemonstrationSamples rows.
Demonstration parse_demonstration_csv(std::string_view text, const std::string& source);

// Writes a demonstration in the same format (17 significant digits: reads back bit for bit).
std::string format_demonstration_csv(const Demonstration& demo);

}  // namespace seek
