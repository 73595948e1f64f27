#include "services/base/planner_names.h"

namespace seek {

std::string_view planner_name(PlannerKind kind) { return kPlannerNames[static_cast<size_t>(kind)]; }

std::optional<PlannerKind> planner_kind(std::string_view name) {
  for (size_t i = 0; i < kPlannerNames.size(); ++i) {
    if (kPlannerNames[i] == name) return static_cast<PlannerKind>(i);
  }
  return std::nullopt;
}

std::vector<std::string> planner_names() { return {kPlannerNames.begin(), kPlannerNames.end()}; }

std::string planner_name_list() {
  std::string text;
  for (const std::string_view name : kPlannerNames) {
    if (!text.empty()) text += ", ";
    text += name;
  }
  return text;
}

std::string planner_summary_list() {
  std::string text;
  for (std::size_t i = 0; i < kPlannerNames.size(); ++i) {
    if (i > 0) text += "; ";
    text += kPlannerNames[i];
    text += ": ";
    text += kPlannerSummaries[i];
  }
  return text;
}

}  // namespace seek
