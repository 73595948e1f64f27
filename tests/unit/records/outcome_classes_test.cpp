// The outcome classes: every outcome a trial can end with has one, under its wire name.

#include "services/records/outcome_classes.h"

#include <gtest/gtest.h>

#include <set>

namespace seek::records {
namespace {

TEST(OutcomeClasses, EveryOutcomeIsClassedOnceUnderItsName) {
  const auto table = outcome_classes();
  std::set<std::string> names;
  for (const auto& [name, c] : table) {
    EXPECT_NE(name, "unknown");
    EXPECT_TRUE(names.insert(name).second) << name << " twice";
  }
  EXPECT_EQ(table.size(), 15u);  // kSuccess .. kDryRun
  EXPECT_EQ(outcome_class(fri::TrialOutcome::kSuccess), OutcomeClass::kSuccess);
  EXPECT_EQ(outcome_class(fri::TrialOutcome::kPlanExhausted), OutcomeClass::kSearchFailure);
  EXPECT_EQ(outcome_class(fri::TrialOutcome::kForceLimit), OutcomeClass::kSearchFailure);
  EXPECT_EQ(outcome_class(fri::TrialOutcome::kLinkQuality), OutcomeClass::kEnded);
  EXPECT_EQ(outcome_class(fri::TrialOutcome::kInterrupted), OutcomeClass::kEnded);
  EXPECT_EQ(outcome_class(fri::TrialOutcome::kDryRun), OutcomeClass::kEnded);
  EXPECT_FALSE(counts_in_statistics("dry run"));
  EXPECT_TRUE(counts_in_statistics("plan exhausted"));
  EXPECT_STREQ(to_string(OutcomeClass::kSearchFailure), "failure");
}

}  // namespace
}  // namespace seek::records
