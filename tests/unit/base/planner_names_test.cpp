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

// The help texts are made from the summaries, each after its planner's name.
TEST(PlannerNames, TheSummaryListNamesEachPlannerBeforeItsSummary) {
  const std::string list = planner_summary_list();
  EXPECT_EQ(list.rfind("tshix: the paper's sampled itinerary", 0), 0u) << list;
  EXPECT_NE(list.find("; ergodic: the paper's ergodic control"), std::string::npos) << list;
  EXPECT_NE(list.find("; coverage: stadium offset curves"), std::string::npos) << list;
}

}  // namespace
}  // namespace seek
