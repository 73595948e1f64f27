#pragma once
// Skill + request -> SearchPlan: the one entry point of every planner.
//
// The path of the chosen planner is time-parameterised (constant speed from the skill's timing
// or the request, bounded acceleration at both ends, a waypoint every period), every waypoint
// gets its feed-forward wrench from the dynamics model, and the plan is scored by its ergodic
// metric against the exploration distribution. Deterministic: the same skill, request and seed
// give the same plan, bit for bit.

#include "services/planner/learn/skill.h"
#include "services/planner/plan/cancellation.h"
#include "services/planner/plan/search_plan.h"

namespace seek::plan {

// Limits on what one request may ask for (LimitError beyond them).
inline constexpr Eigen::Index kMaxWaypoints = 1000000;

// How a planning call ended; maps one to one to gRPC codes (OK, INVALID_ARGUMENT or
// RESOURCE_EXHAUSTED, CANCELLED / DEADLINE_EXCEEDED, INTERNAL).
enum class PlanStatus { kOk, kInvalidRequest, kOverLimit, kCancelled, kFailed };

// Checks the request against the skill; throws InputError (LimitError) naming the request
// field, e.g. "tshix.samples" or "timing.period".
void validate_plan_request(const learn::Skill& skill, const PlanRequest& request);

// Throws InputError, LimitError or CancelledError.
SearchPlan make_plan(const learn::Skill& skill, const PlanRequest& request,
                     const CancellationCheck& cancelled = {});

}  // namespace seek::plan
