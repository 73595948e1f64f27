#pragma once
// The example skill, tests/fixtures/skills/example_skill.json: fitted (x, y; fx, fy) from the
// bundled peg-in-hole demonstrations in clients/data/demos/peg2d. Benchmarks and tests share
// it instead of each fitting its own; a unit test checks that it is still what a fit gives.

#include <string>

#include "services/planner/learn/skill.h"

namespace seek::testing {

std::string example_skill_path();
// Read once and kept; throws InputError if the fixture is unreadable or invalid.
const learn::Skill& example_skill();

}  // namespace seek::testing
