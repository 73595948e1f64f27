#pragma once
// RefineSkill's request to the learning core: the fleet's outcomes as found positions, checked
// field by field ("outcomes[3].found_position: has 3 values; expected 2").

#include "seek/v1/planner.pb.h"
#include "services/planner/learn/refine.h"

namespace seek::convert {

// Refinement limits (LimitError beyond them).
inline constexpr int kMaxRefineOutcomes = 1'000'000;

// The new skill version: the request's skill refined with its outcomes' found positions. The
// successes that carry a found position are the data, oldest first (finished_at, then
// trial_id); every outcome is counted in the evidence and its hash.
v1::Skill refine(const v1::RefineRequest& request);

}  // namespace seek::convert
