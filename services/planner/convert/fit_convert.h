#pragma once
// seek.v1.FitOptions <-> the learning core's FitOptions.

#include <string>

#include "seek/v1/planner.pb.h"
#include "services/planner/learn/fit_skill.h"

namespace seek::convert {

// Defaults for zero fields; InputError paths start with `path` ("options").
learn::FitOptions from_proto(const v1::FitOptions& message, const std::string& path);
v1::FitOptions to_proto(const learn::FitOptions& options);

}  // namespace seek::convert
