#include "services/records/catch_map_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <tuple>

#include "services/base/csv_table.h"
#include "services/base/error.h"

namespace seek::records {
namespace {

constexpr std::string_view kVersionLine = "# seek catch map, version ";
constexpr std::array<const char*, 12> kColumns = {
    "scene",   "part",          "direction_deg", "offset_mm", "angle_deg", "speed_mm_s",
    "force_n", "stiffness_n_m", "feed_forward",  "passes",    "caught",    "p_caught"};

std::string header() {
  std::string out;
  for (const char* c : kColumns) out += (out.empty() ? "" : ",") + std::string(c);
  return out;
}

// The grid's coordinates of a cell.
using Key = std::tuple<double, double, double, double, double, double, bool>;
Key key_of(const CatchCell& c) {
  return {c.direction_deg, c.offset_mm,     c.angle_deg,   c.speed_mm_s,
          c.force_n,       c.stiffness_n_m, c.feed_forward};
}

}  // namespace

std::string format_catch_map(const std::vector<CatchCell>& cells) {
  std::string out =
      std::string(kVersionLine) + std::to_string(kCatchMapVersion) + "\n" + header() + "\n";
  char line[256];
  for (const CatchCell& c : cells) {
    std::snprintf(line, sizeof line, "%s,%s,%.1f,%.3f,%.1f,%.1f,%.1f,%.0f,%d,%d,%d,%.4f\n",
                  c.scene.c_str(), c.part.c_str(), c.direction_deg, c.offset_mm, c.angle_deg,
                  c.speed_mm_s, c.force_n, c.stiffness_n_m, c.feed_forward ? 1 : 0, c.passes,
                  c.caught, c.probability());
    out += line;
  }
  return out;
}

std::vector<CatchCell> parse_catch_map(std::string_view text, const std::string& source) {
  const std::size_t end = text.find('\n');
  const std::string_view first = text.substr(0, end);
  const std::string expected = "'" + std::string(kVersionLine) + std::to_string(kCatchMapVersion) +
                               "'; remeasure it with seek-sim --catch-map";
  if (first.substr(0, kVersionLine.size()) != kVersionLine) {
    throw InputError(source + ":1", "is not a versioned catch map; expected the line " + expected);
  }
  std::string_view version = first.substr(kVersionLine.size());
  while (!version.empty() && (version.back() == '\r' || version.back() == ' '))
    version.remove_suffix(1);
  if (version != std::to_string(kCatchMapVersion)) {
    throw InputError(source + ":1", "is catch map version '" + std::string(version) +
                                        "'; this seek reads " + expected);
  }
  const CsvTable table(end == std::string_view::npos ? std::string_view{} : text.substr(end + 1),
                       source, header(), 1);
  std::array<std::size_t, kColumns.size()> column{};
  for (std::size_t i = 0; i < kColumns.size(); ++i) {
    const int c = table.find(kColumns[i]);
    if (c < 0) {
      throw InputError(source + ":2",
                       std::string("has no column '") + kColumns[i] + "'; expected " + header());
    }
    column[i] = static_cast<std::size_t>(c);
  }
  std::vector<CatchCell> cells;
  cells.reserve(table.rows());
  std::set<Key> seen;
  std::array<std::set<double>, 6> values;  // per grid coordinate but feed-forward
  std::set<bool> feed_forward_values;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const auto row = static_cast<std::ptrdiff_t>(r);
    auto number = [&](std::size_t i) { return table.number(r, column[i]); };
    auto fail = [&](std::size_t i, const std::string& why) {
      return InputError(table.where(row, column[i]), why);
    };
    CatchCell c;
    c.scene = std::string(table.field(r, column[0]));
    c.part = std::string(table.field(r, column[1]));
    if (c.scene != "peg" && c.scene != "socket") throw fail(0, "must be peg or socket");
    if (c.part.empty()) throw fail(1, "is empty; expected the part's name");
    if (!cells.empty() && c.scene != cells.front().scene)
      throw fail(0, "differs from the first row's '" + cells.front().scene +
                        "'; a catch map holds one scene");
    if (!cells.empty() && c.part != cells.front().part)
      throw fail(1, "differs from the first row's '" + cells.front().part +
                        "'; a catch map holds one part");
    c.direction_deg = number(2);
    c.offset_mm = number(3);
    c.angle_deg = number(4);
    c.speed_mm_s = number(5);
    c.force_n = number(6);
    c.stiffness_n_m = number(7);
    if (c.direction_deg < -360 || c.direction_deg > 360) throw fail(2, "must lie in -360..360");
    if (c.offset_mm < 0) throw fail(3, "must be >= 0 (mm from the axis)");
    if (std::abs(c.angle_deg) > 180) throw fail(4, "must lie in -180..180");
    if (c.speed_mm_s <= 0) throw fail(5, "must be > 0");
    if (c.force_n < 0) throw fail(6, "must be >= 0");
    if (c.stiffness_n_m < 0) throw fail(7, "must be >= 0");
    const double ff = number(8);
    if (ff != 0 && ff != 1) throw fail(8, "must be 0 or 1");
    c.feed_forward = ff != 0;
    const double passes = number(9), caught = number(10), p = number(11);
    if (passes < 1 || passes > 1e6 || passes != std::floor(passes))
      throw fail(9, "must be a whole number of passes, at least 1");
    if (caught < 0 || caught > passes || caught != std::floor(caught))
      throw fail(10, "must be a whole number in 0..passes");
    c.passes = static_cast<int>(passes);
    c.caught = static_cast<int>(caught);
    if (std::abs(p - c.probability()) > 5e-4) throw fail(11, "is not caught / passes");
    if (!seen.insert(key_of(c)).second) throw fail(3, "repeats a cell of an earlier row");
    const std::array<double, 6> coordinates = {c.direction_deg, c.offset_mm, c.angle_deg,
                                               c.speed_mm_s,    c.force_n,   c.stiffness_n_m};
    for (std::size_t i = 0; i < values.size(); ++i) values[i].insert(coordinates[i]);
    feed_forward_values.insert(c.feed_forward);
    cells.push_back(std::move(c));
  }
  if (cells.empty()) throw InputError(source, "has no cells; expected a catch map's rows");
  std::size_t grid = feed_forward_values.size();
  for (const auto& v : values) grid *= v.size();
  if (grid != cells.size()) {
    // Name the first missing cell.
    for (double d : values[0])
      for (double b : values[1])
        for (double a : values[2])
          for (double v : values[3])
            for (double f : values[4])
              for (double k : values[5])
                for (bool ff : feed_forward_values) {
                  if (seen.count({d, b, a, v, f, k, ff})) continue;
                  char what[200];
                  std::snprintf(what, sizeof what,
                                "misses the cell direction %g deg, offset %g mm, angle %g deg, "
                                "speed %g mm/s, force %g N, stiffness %g N/m, feed-forward %d",
                                d, b, a, v, f, k, ff ? 1 : 0);
                  throw InputError(
                      source, std::string(what) + "; a catch map is a whole grid (remeasure it)");
                }
  }
  return cells;
}

}  // namespace seek::records
