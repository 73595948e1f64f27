#pragma once
// The human summary of a skill that `seekctl fit` prints.

#include <string>

#include "services/planner/learn/skill.h"

namespace seek::cli {

// Translations in mm, rotations in degrees, speeds in mm/s, forces in N.
std::string format_skill_summary(const learn::Skill& skill);

}  // namespace seek::cli
