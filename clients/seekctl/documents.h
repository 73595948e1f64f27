#pragma once
// Reading and writing seek's documents (skills, plans) as files, for seekctl's commands.

#include <string>

#include "seek/v1/plan.pb.h"
#include "seek/v1/skill.pb.h"
#include "services/planner/learn/skill.h"
#include "services/planner/plan/search_plan.h"

namespace seek::cli {

struct LoadedSkill {
  v1::Skill message;
  learn::Skill skill;
};

// skill.json (the protobuf JSON mapping), validated; errors name the file and the field.
LoadedSkill load_skill(const std::string& path);

// plan.json (protobuf JSON of seek.v1.SearchPlan), validated; errors name the file and field.
plan::SearchPlan load_plan(const std::string& path);

// plan.json (protobuf JSON) or plan.csv (t, motion coordinates, wrench components), by the
// file's extension; anything else is an InputError naming the option.
void write_plan(const std::string& path, const v1::SearchPlan& message,
                const plan::SearchPlan& plan);

// Whether a path names a CSV file.
bool is_csv(const std::string& path);

}  // namespace seek::cli
