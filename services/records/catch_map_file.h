#pragma once
// The catch map's file: seek-sim --catch-map writes it; the planner's detection model, seekctl
// plot and seek-experiment read it. One format, versioned, with this one writer and reader.
//
//   # seek catch map, version 2
//   scene,part,direction_deg,offset_mm,angle_deg,speed_mm_s,force_n,stiffness_n_m,feed_forward,passes,caught,p_caught
//
// A row is one cell: `passes` straight passes over the hole, `caught` of which seated. The
// pass moves along `direction_deg` (the world's x axis is 0) with its line `offset_mm` from
// the hole's axis (socket: the plug's centre from the socket's) and the tool turned
// `angle_deg` from the hole about z (the peg: always 0), at `speed_mm_s`, pressed with
// `force_n`, `stiffness_n_m` across the motion, with or without the feed-forward force. A map
// holds one scene and part, and every combination of the values its columns take (a grid).

#include <string>
#include <string_view>
#include <vector>

namespace seek::records {

inline constexpr int kCatchMapVersion = 2;

struct CatchCell {
  std::string scene = "peg";  // peg or socket
  std::string part;           // the part description's name (services/sim/README.md)
  double direction_deg = 0, offset_mm = 0, angle_deg = 0, speed_mm_s = 0, force_n = 0,
         stiffness_n_m = 0;
  bool feed_forward = false;
  int passes = 0, caught = 0;
  double probability() const { return passes > 0 ? static_cast<double>(caught) / passes : 0; }
};

// The file's text: the version line, the header, a row per cell.
std::string format_catch_map(const std::vector<CatchCell>& cells);

// Parses a catch map; throws InputError naming `source`, the line and the field: another
// version, a missing column, a value out of range (caught beyond passes, a negative offset),
// more than one scene or part, or a cell of the grid missing or twice.
std::vector<CatchCell> parse_catch_map(std::string_view text, const std::string& source);

}  // namespace seek::records
