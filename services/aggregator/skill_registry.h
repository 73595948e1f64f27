#pragma once
// The skill registry: each skill family's versions, numbered 1, 2, ... in the order they were
// published, kept in the aggregator's store (trial_store.h, its `skills` table). Agents following
// a family ask for its newest version between trials.
//
// A skill is validated as the planner would before it is kept (convert::from_proto, the content
// hash included). Publishing a version the family already has returns that version: publishing
// is idempotent, so a retried call adds nothing. Thread-safe as its store is.

#include <optional>
#include <string>
#include <vector>

#include "seek/v1/aggregator.pb.h"
#include "services/aggregator/trial_store.h"

namespace seek::aggregate {

class SkillRegistry {
 public:
  explicit SkillRegistry(TrialStore& store) : store_(store) {}

  // Throws InputError naming the field of a skill that is not valid or names no family.
  v1::SkillVersion publish(const v1::PublishSkillRequest& request, double now);
  std::vector<v1::SkillVersion> list(const std::string& family) const;
  // The version (0: the newest); nullopt if the family or version is unknown.
  std::optional<v1::Skill> get(const std::string& family, std::uint32_t version) const;

 private:
  TrialStore& store_;
};

}  // namespace seek::aggregate
