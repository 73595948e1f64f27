#include "services/records/witnesses.h"

namespace seek::records {

double peak_force_relative_tolerance(const v1::TrialRecord& record) {
  const double cycles = static_cast<double>(record.timing().cycles());
  const double missed = static_cast<double>(record.timing().missed());
  const double lost_share = cycles + missed > 0 ? missed / (cycles + missed) : 0;
  return 0.05 + 5 * lost_share;
}

}  // namespace seek::records
