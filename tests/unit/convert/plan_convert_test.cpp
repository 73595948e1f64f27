// The planner names of the core and of seek.v1.PlanOptions are one table.

#include "services/planner/convert/plan_convert.h"

#include <gtest/gtest.h>

#include "services/planner/plan/search_plan.h"

namespace seek::convert {
namespace {

TEST(PlannerNames, AreTheFieldNamesOfThePlanOptionsOneof) {
  const google::protobuf::OneofDescriptor* oneof =
      v1::PlanOptions::descriptor()->FindOneofByName("planner");
  ASSERT_NE(oneof, nullptr);
  ASSERT_EQ(static_cast<std::size_t>(oneof->field_count()), kPlannerNames.size());
  for (int i = 0; i < oneof->field_count(); ++i) {
    EXPECT_TRUE(planner_kind(oneof->field(i)->name()).has_value()) << oneof->field(i)->name();
  }
}

TEST(PlannerNames, SelectingAKindSetsTheOneofAndTheCoreNamesIt) {
  for (std::size_t i = 0; i < kPlannerNames.size(); ++i) {
    const auto kind = static_cast<PlannerKind>(i);
    v1::PlanOptions options;
    select_planner(kind, &options);
    const google::protobuf::FieldDescriptor* chosen =
        v1::PlanOptions::descriptor()->FindFieldByNumber(static_cast<int>(options.planner_case()));
    ASSERT_NE(chosen, nullptr);
    EXPECT_EQ(chosen->name(), kPlannerNames[i]);
    EXPECT_EQ(plan::planner_name(from_proto(options, "options").planner), kPlannerNames[i]);
  }
}

}  // namespace
}  // namespace seek::convert
