#pragma once
// seek.v1 plan messages <-> the planner core's PlanRequest and SearchPlan.

#include <string>

#include "seek/v1/plan.pb.h"
#include "services/base/error.h"
#include "services/planner/plan/search_plan.h"

namespace seek::convert {

// Fills in the documented defaults for zero fields. Structural checks only (the planner checks
// values against the skill); InputError paths start with `path` ("options").
plan::PlanRequest from_proto(const v1::PlanOptions& message, const std::string& path);
// The effective options, every default filled in.
v1::PlanOptions to_proto(const plan::PlanRequest& request);
void grid_to_proto(const plan::DensityGrid& grid, v1::DensityGrid* out);

// Fills in the id: the content hash of the message with its id empty.
v1::SearchPlan to_proto(const plan::SearchPlan& plan);
// A plan read back (from a file or a client): shapes, finiteness, increasing time, and an id that
// is empty or equals the content hash. `path` names it in errors ("plan").
plan::SearchPlan from_proto(const v1::SearchPlan& message, const std::string& path);

std::string plan_content_id(const v1::SearchPlan& message);

// Chooses `kind` as the oneof `planner` of `options`, with that planner's defaults; a planner
// already chosen of the same kind keeps its settings.
void select_planner(PlannerKind kind, v1::PlanOptions* options);

// Throws `error` again (same type: InputError or LimitError) with its field path prefixed
// ("tshix.samples" -> "options.tshix.samples"), so that it names the field of the message.
[[noreturn]] void rethrow_with_path_prefix(const InputError& error, const std::string& prefix);

}  // namespace seek::convert
