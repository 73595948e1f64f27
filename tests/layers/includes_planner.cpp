// A layer probe (tests/layers/CMakeLists.txt): it compiles only where seek_plan is linked.
#include "services/planner/plan/planner.h"

namespace seek::layers {
std::string_view probe_planner_name() { return plan::planner_name(plan::PlannerOptions{}); }
}  // namespace seek::layers
