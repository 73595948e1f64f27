#include "services/records/outcome_classes.h"

namespace seek::records {

OutcomeClass outcome_class(fri::TrialOutcome outcome) {
  switch (outcome) {
    case fri::TrialOutcome::kSuccess:
      return OutcomeClass::kSuccess;
    case fri::TrialOutcome::kPlanExhausted:
    case fri::TrialOutcome::kForceLimit:
    case fri::TrialOutcome::kDeviation:
    case fri::TrialOutcome::kTimeout:
    case fri::TrialOutcome::kNoContact:
      return OutcomeClass::kSearchFailure;
    case fri::TrialOutcome::kNone:
    case fri::TrialOutcome::kLinkQuality:
    case fri::TrialOutcome::kPlannerUnavailable:
    case fri::TrialOutcome::kStopped:
    case fri::TrialOutcome::kControllerFault:
    case fri::TrialOutcome::kInterrupted:
    case fri::TrialOutcome::kSpeedLimit:
    case fri::TrialOutcome::kOutsideWorkspace:
    case fri::TrialOutcome::kSensorFault:
      return OutcomeClass::kEnded;
  }
  return OutcomeClass::kEnded;
}

const char* to_string(OutcomeClass c) {
  switch (c) {
    case OutcomeClass::kSuccess:
      return "success";
    case OutcomeClass::kSearchFailure:
      return "failure";
    case OutcomeClass::kEnded:
      return "ended";
  }
  return "ended";
}

std::vector<std::pair<std::string, OutcomeClass>> outcome_classes() {
  std::vector<std::pair<std::string, OutcomeClass>> table;
  for (int i = static_cast<int>(fri::TrialOutcome::kSuccess);
       i <= static_cast<int>(fri::kLastTrialOutcome); ++i) {
    const auto outcome = static_cast<fri::TrialOutcome>(i);
    table.emplace_back(fri::to_string(outcome), outcome_class(outcome));
  }
  return table;
}

}  // namespace seek::records
