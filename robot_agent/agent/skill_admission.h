#pragma once
// What a skill must be before this robot runs it, whether loaded at start or followed from the
// registry: within the cell's forces, and, in a secure fleet, issued by the fleet (signed by a
// registry, for the family followed). Each check throws InputError naming the source and what
// failed, so nothing runs.

#include <memory>
#include <string>

#include "seek/v1/skill.pb.h"
#include "services/planner/learn/skill.h"
#include "services/telemetry/skill_signature.h"

namespace seek::agent {

// Throws InputError naming `source` and the component if the skill's press, or a dynamics
// component's mean force, exceeds the cell's force limit.
void check_skill_forces(const learn::Skill& skill, double force_limit, const std::string& source);

// Who vouches for skills on this robot: the fleet's identity CA and CRL from its member folder
// (telemetry.credentials). Null without credentials: skills are not checked.
struct SkillTrust {
  std::shared_ptr<telemetry::SkillVerifier> verifier;
  bool allow_unsigned = false;  // AgentConfig.allow_unsigned_skills
};
SkillTrust skill_trust(const std::string& credentials_folder, bool allow_unsigned);

// Throws InputError ("<source>: signature", the reason) for a skill the fleet did not issue
// (unsigned, unless allowed; tampered; an unknown, revoked or expired signer), or one signed
// as a version of another family than `family` (when not empty).
void check_skill_signature(const SkillTrust& trust, const v1::Skill& message,
                           const std::string& family, const std::string& source);

}  // namespace seek::agent
