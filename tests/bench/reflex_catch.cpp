// The hole-found reflex's catch: straight passes over the h9-d9 hole at a range of offsets from
// its axis and speeds, with seek-agent's trial runner and its default reflex against the
// calibrated cell (in process, lockstep). Prints, per speed, which offsets seated and the
// widest one: the sweep width W the planners plan at and the bound of optimal search uses
// (services/sim/README.md, "The reflex's catch"). A measurement; it asserts nothing.
//
//   build/bin/reflex_catch [--no-reflex]

#include <cmath>
#include <cstdio>
#include <cstring>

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
  const bool reflex = !(argc > 1 && std::strcmp(argv[1], "--no-reflex") == 0);
  std::printf("straight 12 mm passes, 10 N press, 1500/300 N/m along/across, no feed-forward, %s\n",
              reflex ? "reflex (trigger 0.2 mm)" : "no reflex");
  std::printf("%-8s %s\n", "mm/s", "offset (mm; - the other side) + seated . not | catch radius");
  for (double speed : {0.005, 0.010, 0.020, 0.030}) {
    std::printf("%-8.0f", speed * 1000);
    // The catch radius: the widest offset that seated on both sides, with every narrower one.
    double radius = 0;
    bool unbroken = true;
    for (int k = 0; k <= 13; ++k) {
      const double offset = 0.0005 + 0.00005 * k;  // 0.50 .. 1.15 mm
      bool both = true;
      for (double side : {1.0, -1.0}) {
        const bool seated = seats(speed, side * offset, reflex);
        both = both && seated;
        std::printf(" %s%.2f%s", side > 0 ? "" : "-", offset * 1000, seated ? "+" : ".");
        std::fflush(stdout);
      }
      unbroken = unbroken && both;
      if (unbroken) radius = offset;
    }
    std::printf(" | %.2f mm\n", radius * 1000);
  }
  return 0;
}
