#include "services/aggregator/skill_registry.h"

#include <stdexcept>

#include "services/base/error.h"
#include "services/planner/convert/skill_convert.h"
#include "services/telemetry/skill_signature.h"

namespace seek::aggregate {
namespace {

v1::Skill parsed(const StoredSkill& row, const std::string& store) {
  v1::Skill skill;
  if (!skill.ParseFromString(row.skill)) {
    throw std::runtime_error("skill registry " + store + ": version " +
                             std::to_string(row.version) + " of family '" + row.family +
                             "' is corrupt");
  }
  return skill;
}

v1::SkillVersion version_of(const v1::Skill& skill, const StoredSkill& row) {
  v1::SkillVersion v;
  v.set_family(row.family);
  v.set_version(row.version);
  v.set_skill_id(skill.id());
  v.set_parent_id(skill.lineage().parent_id());
  v.set_published_at(row.published_at);
  *v.mutable_evidence() = skill.lineage().evidence();
  return v;
}

}  // namespace

v1::SkillVersion SkillRegistry::publish(const v1::PublishSkillRequest& request, double now) {
  if (!request.has_skill()) throw InputError("skill", "is missing");
  v1::Skill skill = request.skill();
  const learn::Skill checked = convert::from_proto(skill, "skill");
  skill.set_id(checked.id);
  skill.clear_signature();  // each serving signs it afresh (get)
  const std::string& named = skill.lineage().family();
  if (!request.family().empty() && !named.empty() && request.family() != named) {
    throw InputError("family",
                     "is '" + request.family() + "' but the skill's lineage names '" + named + "'");
  }
  const std::string family = !named.empty() ? named : request.family();
  if (family.empty())
    throw InputError("family", "is missing: name the family the skill belongs to");
  const StoredSkill row = store_.add_skill(family, skill.id(), skill.lineage().parent_id(),
                                           skill.SerializeAsString(), now);
  return version_of(skill, row);
}

std::vector<v1::SkillVersion> SkillRegistry::list(const std::string& family) const {
  std::vector<v1::SkillVersion> out;
  for (const StoredSkill& row : store_.skills(family))
    out.push_back(version_of(parsed(row, store_.name()), row));
  return out;
}

std::optional<v1::Skill> SkillRegistry::get(const std::string& family, std::uint32_t version,
                                            double now) const {
  const std::optional<StoredSkill> row = store_.skill(family, version);
  if (!row) return std::nullopt;
  v1::Skill skill = parsed(*row, store_.name());
  if (signer_) {
    telemetry::sign_skill(&skill, row->family, row->version, now, *signer_);
  } else {
    skill.clear_signature();  // a signature kept from elsewhere is not this registry's
  }
  return skill;
}

}  // namespace seek::aggregate
