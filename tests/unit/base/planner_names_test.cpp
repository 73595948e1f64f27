// The one table of planner names.

#include "services/base/planner_names.h"

#include <gtest/gtest.h>

namespace seek {
namespace {

TEST(PlannerNames, EveryNameMapsToItsKindAndBack) {
  for (std::size_t i = 0; i < kPlannerNames.size(); ++i) {
    const auto kind = planner_kind(kPlannerNames[i]);
    ASSERT_TRUE(kind.has_value()) << kPlannerNames[i];
    EXPECT_EQ(planner_name(*kind), kPlannerNames[i]);
  }
  EXPECT_FALSE(planner_kind("genetic").has_value());
  EXPECT_FALSE(planner_kind("").has_value());
  EXPECT_EQ(planner_name_list(), "tshix, ergodic, spiral, random_walk, coverage");
  EXPECT_EQ(planner_names().size(), kPlannerNames.size());
}

// The help texts are made from the summaries: each names its planner first, in the table's order.
TEST(PlannerNames, EverySummaryNamesItsPlannerFirst) {
  for (std::size_t i = 0; i < kPlannerNames.size(); ++i) {
    EXPECT_EQ(kPlannerSummaries[i].substr(0, kPlannerNames[i].size() + 2),
              std::string(kPlannerNames[i]) + ": ");
  }
  EXPECT_NE(planner_summary_list().find("; ergodic: "), std::string::npos);
}

}  // namespace
}  // namespace seek
