#pragma once
// RefineSkill's request to the learning core: the fleet's outcomes as found positions and
// misses, checked field by field ("outcomes[3].found_position: has 3 values; expected 2").

#include "seek/v1/planner.pb.h"
#include "services/planner/learn/refine.h"
#include "services/planner/plan/continuation.h"

namespace seek::convert {

// Refinement limits (LimitError beyond them).
inline constexpr int kMaxRefineOutcomes = 1'000'000;

// The new skill version: the request's skill refined with its outcomes' found positions, and
// with a detection model (options.detection) with its misses too, each regenerated from the
// version it ran (the request's skill or tried_skills). The successes that carry a found
// position and the trials that ran their plans out are the data, oldest first (finished_at,
// then trial_id); every outcome is counted in the evidence and its hash.
v1::Skill refine(const v1::RefineRequest& request);

// A detection model as RefineOptions.detection carries it.
v1::DetectionTable to_proto(const plan::DetectionModel& model);

}  // namespace seek::convert
