#pragma once
// The one conversion layer between seek.v1 messages and the learning core's types. Everything
// that arrives from outside is validated here, with the path of the offending field in the
// InputError ("skill.exploration.mixture.components[0].covariance: not symmetric").

#include <string>

#include "seek/v1/demonstration.pb.h"
#include "seek/v1/skill.pb.h"
#include "services/demonstration/demonstration.h"
#include "services/planner/learn/skill.h"

namespace seek::convert {

v1::Demonstration to_proto(const Demonstration& demo);
// `path` names the message, e.g. "demonstrations[1]".
Demonstration from_proto(const v1::Demonstration& message, const std::string& path);

// Fills in the id (the content hash of the message with its id empty).
v1::Skill to_proto(const learn::Skill& skill);
// Validates everything: shapes, finiteness, weights, symmetric positive semi-definite
// covariances, degenerate coordinates, and an id that is empty or equals the content hash.
learn::Skill from_proto(const v1::Skill& message, const std::string& path);

// A mixture over `dimension` coordinates; validated (weights, shapes, finite, symmetric PSD).
void mixture_to_proto(const learn::GaussianMixture& mixture, v1::GaussianMixture* out);
learn::GaussianMixture mixture_from_proto(const v1::GaussianMixture& message, int dimension,
                                          const std::string& path);

// The content hash of a skill message: SHA-256 of its deterministic encoding with id cleared.
std::string skill_content_id(const v1::Skill& message);

}  // namespace seek::convert
