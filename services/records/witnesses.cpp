#include "services/records/witnesses.h"

#include <algorithm>

#include "services/fri/peak_force.h"

namespace seek::records {

double peak_force_tolerance(const v1::TrialRecord& record, const v1::TrialTruth& truth,
                            double floor) {
  const double cycles = static_cast<double>(record.timing().cycles());
  const double missed = static_cast<double>(record.timing().missed());
  const double lost_share = cycles + missed > 0 ? missed / (cycles + missed) : 0;
  // The controller's period, from the trial's duration over the periods the agent counted in
  // it: FRI's 1 ms at the shortest.
  const double period =
      cycles + missed > 0 ? std::clamp(truth.duration() / (cycles + missed), 0.001, 0.01) : 0.001;
  const double one_sample = missed > 0 ? fri::PeakForce::alpha(period) * truth.max_raw_force() : 0;
  return std::max(floor, (0.05 + 5 * lost_share) * truth.max_force() + one_sample);
}

}  // namespace seek::records
