// The hole-found reflex's catch: straight passes over the h9-d9 hole at a range of offsets from
// its axis and speeds, with seek-agent's trial runner and its default reflex against the
// calibrated cell (in process, lockstep). Prints, per speed, which offsets seated and the
// widest one: the sweep width W the planners plan at and the bound of optimal search uses
// (services/sim/README.md, "The reflex's catch"). With --csv it also writes the passes as a
// catch map (services/records/catch_map_file.h; one pass per cell, the side of the axis as
// direction 0 or 180), the detection model of a robot with the reflex: what seekctl refine
// --catch-map reads for its misses. A measurement; it asserts nothing.
//
//   build/bin/reflex_catch [--no-reflex] [--csv FILE]

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "services/base/files.h"
#include "services/records/catch_map_file.h"
#include "tests/support/control_loop.h"

namespace {

using seek::control::ToolVector;

bool seats(double speed, double offset, bool reflex) {
  seek::sim::CampaignOptions campaign;
  campaign.trials = 1;
  campaign.start_centre = {-0.006, offset};
  campaign.start_radius = 0;
  seek::control::TrialSettings settings;
  settings.max_continuations = 0;
  settings.reflex.enabled = reflex;
  seek::testing::ControlLoop loop(campaign, settings);
  auto plan = seek::testing::straight_plan(ToolVector(0.012, 0, 0, 0), 0.012 / speed);
  loop.io.offer(plan.get());
  loop.run_trial(120000);
  return loop.io.outcome() && loop.io.outcome()->outcome == seek::fri::TrialOutcome::kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  bool reflex = true;
  std::string csv;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--no-reflex") == 0) {
      reflex = false;
    } else if (std::strcmp(argv[i], "--csv") == 0 && i + 1 < argc) {
      csv = argv[++i];
    } else {
      std::fprintf(stderr, "usage: reflex_catch [--no-reflex] [--csv FILE]\n");
      return 2;
    }
  }
  std::printf("straight 12 mm passes, 10 N press, 1500/300 N/m along/across, no feed-forward, %s\n",
              reflex ? "reflex (trigger 0.2 mm)" : "no reflex");
  std::printf("%-8s %s\n", "mm/s", "offset (mm; - the other side) + seated . not | catch radius");
  // With a file, the offsets from the axis out (a detection table needs its whole range);
  // without, only the edge of the catch.
  const int first = csv.empty() ? 10 : 0;
  std::vector<seek::records::CatchCell> cells;
  for (double speed : {0.005, 0.010, 0.020, 0.030}) {
    std::printf("%-8.0f", speed * 1000);
    // The catch radius: the widest offset that seated on both sides, with every narrower one.
    double radius = 0;
    bool unbroken = true;
    for (int k = first; k <= 23; ++k) {
      const double offset = 0.00005 * k;  // .. 1.15 mm
      bool both = true;
      for (double side : {1.0, -1.0}) {
        const bool seated = seats(speed, side * offset, reflex);
        both = both && seated;
        std::printf(" %s%.2f%s", side > 0 ? "" : "-", offset * 1000, seated ? "+" : ".");
        std::fflush(stdout);
        seek::records::CatchCell c;
        c.part = "h9-d9";
        c.direction_deg = side > 0 ? 0 : 180;
        c.offset_mm = offset * 1000;
        c.speed_mm_s = speed * 1000;
        c.force_n = 10;
        c.stiffness_n_m = 300;
        c.passes = 1;
        c.caught = seated ? 1 : 0;
        cells.push_back(c);
      }
      unbroken = unbroken && both;
      if (unbroken) radius = offset;
    }
    std::printf(" | %.2f mm\n", radius * 1000);
  }
  if (!csv.empty()) {
    seek::write_text_file(csv, seek::records::format_catch_map(cells));
    std::printf("wrote %s\n", csv.c_str());
  }
  return 0;
}
