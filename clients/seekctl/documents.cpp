#include "clients/seekctl/documents.h"

#include "services/base/error.h"
#include "services/base/files.h"
#include "services/demonstration/demonstration_csv.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/plan_convert.h"
#include "services/planner/convert/skill_convert.h"

namespace seek::cli {

bool is_csv(const std::string& path) {
  return path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0;
}

namespace {

bool is_json(const std::string& path) {
  return path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
}

}  // namespace

LoadedSkill load_skill(const std::string& path) {
  LoadedSkill loaded;
  convert::from_json(read_text_file(path), path, &loaded.message);
  try {
    loaded.skill = convert::from_proto(loaded.message, "skill");
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.where(), e.detail());
  }
  return loaded;
}

plan::SearchPlan load_plan(const std::string& path) {
  v1::SearchPlan message;
  convert::from_json(read_text_file(path), path, &message);
  try {
    return convert::from_proto(message, "plan");
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.where(), e.detail());
  }
}

void write_plan(const std::string& path, const v1::SearchPlan& message,
                const plan::SearchPlan& plan) {
  if (is_json(path)) {
    write_text_file(path, convert::to_json(message));
    return;
  }
  if (!is_csv(path)) {
    throw InputError("--output", "'" + path + "' must end in .csv or .json");
  }
  // The plan CSV is a demonstration CSV: t, the pose channels, the wrench channels.
  Demonstration table;
  table.channels = plan.motion;
  table.channels.insert(table.channels.end(), plan.wrench.begin(), plan.wrench.end());
  table.t = plan.t;
  table.values.resize(plan.pose.rows(), plan.pose.cols() + plan.feed_forward.cols());
  table.values << plan.pose, plan.feed_forward;
  write_text_file(path, format_demonstration_csv(table));
}

}  // namespace seek::cli
