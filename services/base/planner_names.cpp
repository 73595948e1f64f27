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

namespace {

std::string joined(const std::array<std::string_view, kPlannerNames.size()>& parts,
                   std::string_view separator) {
  std::string text;
  for (const std::string_view part : parts) {
    if (!text.empty()) text += separator;
    text += part;
  }
  return text;
}

}  // namespace

std::string planner_name_list() { return joined(kPlannerNames, ", "); }

std::string planner_summary_list() { return joined(kPlannerSummaries, "; "); }

}  // namespace seek
