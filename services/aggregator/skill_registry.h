#pragma once
// The skill registry: each skill family's versions, numbered 1, 2, ... in the order they were
// published, kept in the aggregator's store (trial_store.h, its `skills` table). Agents following
// a family ask for its newest version between trials.
//
// A skill is validated as the planner would before it is kept (convert::from_proto, the content
// hash included). Publishing a version the family already has returns that version: publishing
// is idempotent, so a retried call adds nothing. Thread-safe as its store is.
//
// In a secure fleet every version served is signed with the aggregator's identity
// (services/telemetry/skill_signature.h) as that version of its family, so a robot can tell a
// skill the fleet issued from one edited or made elsewhere.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "seek/v1/aggregator.pb.h"
#include "services/aggregator/trial_store.h"
#include "services/telemetry/fleet_identity.h"

namespace seek::aggregate {

class SkillRegistry {
 public:
  // `signer`: the aggregator's identity in a secure fleet; null serves versions unsigned.
  SkillRegistry(TrialStore& store, std::unique_ptr<telemetry::IdentitySigner> signer)
      : store_(store), signer_(std::move(signer)) {}

  // Throws InputError naming the field of a skill that is not valid or names no family.
  v1::SkillVersion publish(const v1::PublishSkillRequest& request, double now);
  std::vector<v1::SkillVersion> list(const std::string& family) const;
  // The version (0: the newest), signed at `now`; nullopt if the family or version is unknown.
  std::optional<v1::Skill> get(const std::string& family, std::uint32_t version, double now) const;

 private:
  TrialStore& store_;
  std::unique_ptr<telemetry::IdentitySigner> signer_;
};

}  // namespace seek::aggregate
