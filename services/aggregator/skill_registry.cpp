#include "services/aggregator/skill_registry.h"

#include <SQLiteCpp/SQLiteCpp.h>

#include <stdexcept>

#include "services/base/error.h"
#include "services/planner/convert/skill_convert.h"

namespace seek::aggregate {
namespace {

[[noreturn]] void rethrow(const std::string& path, const std::exception& e) {
  throw std::runtime_error("skill registry " + path + ": SQLite: " + e.what());
}

v1::SkillVersion version_of(const v1::Skill& skill, const std::string& family,
                            std::uint32_t version, double published_at) {
  v1::SkillVersion v;
  v.set_family(family);
  v.set_version(version);
  v.set_skill_id(skill.id());
  v.set_parent_id(skill.lineage().parent_id());
  v.set_published_at(published_at);
  *v.mutable_evidence() = skill.lineage().evidence();
  return v;
}

}  // namespace

SkillRegistry::SkillRegistry(const std::string& path) : path_(path) {
  try {
    db_ = std::make_unique<SQLite::Database>(path, SQLite::OPEN_READWRITE | SQLite::OPEN_FULLMUTEX,
                                             5000);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot open the skill registry " + path + ": " + e.what());
  }
}

SkillRegistry::~SkillRegistry() = default;

v1::SkillVersion SkillRegistry::publish(const v1::PublishSkillRequest& request, double now) {
  if (!request.has_skill()) throw InputError("skill", "is missing");
  v1::Skill skill = request.skill();
  const learn::Skill checked = convert::from_proto(skill, "skill");
  skill.set_id(checked.id);
  const std::string& named = skill.lineage().family();
  if (!request.family().empty() && !named.empty() && request.family() != named) {
    throw InputError("family",
                     "is '" + request.family() + "' but the skill's lineage names '" + named + "'");
  }
  const std::string family = !named.empty() ? named : request.family();
  if (family.empty())
    throw InputError("family", "is missing: name the family the skill belongs to");
  const std::string bytes = skill.SerializeAsString();
  std::lock_guard lock(mutex_);
  try {
    SQLite::Transaction transaction(*db_, SQLite::TransactionBehavior::IMMEDIATE);
    SQLite::Statement existing(
        *db_, "SELECT version, published_at FROM skills WHERE family = ? AND skill_id = ?");
    existing.bind(1, family);
    existing.bind(2, skill.id());
    if (existing.executeStep()) {
      return version_of(skill, family, static_cast<std::uint32_t>(existing.getColumn(0).getInt()),
                        existing.getColumn(1).getDouble());
    }
    SQLite::Statement next(*db_,
                           "SELECT coalesce(max(version), 0) + 1 FROM skills WHERE family = ?");
    next.bind(1, family);
    next.executeStep();
    const auto version = static_cast<std::uint32_t>(next.getColumn(0).getInt());
    SQLite::Statement insert(*db_,
                             "INSERT INTO skills (family, version, skill_id, parent_id, "
                             "published_at, skill) VALUES (?,?,?,?,?,?)");
    insert.bind(1, family);
    insert.bind(2, static_cast<std::int64_t>(version));
    insert.bind(3, skill.id());
    insert.bind(4, skill.lineage().parent_id());
    insert.bind(5, now);
    insert.bind(6, bytes.data(), static_cast<int>(bytes.size()));
    insert.exec();
    transaction.commit();
    return version_of(skill, family, version, now);
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

std::vector<v1::SkillVersion> SkillRegistry::list(const std::string& family) const {
  std::lock_guard lock(mutex_);
  try {
    SQLite::Statement query(*db_, family.empty()
                                      ? "SELECT family, version, published_at, skill FROM skills "
                                        "ORDER BY family, version"
                                      : "SELECT family, version, published_at, skill FROM skills "
                                        "WHERE family = ? ORDER BY version");
    if (!family.empty()) query.bind(1, family);
    std::vector<v1::SkillVersion> out;
    while (query.executeStep()) {
      v1::Skill skill;
      const SQLite::Column blob = query.getColumn(3);
      if (!skill.ParseFromArray(blob.getBlob(), blob.getBytes()))
        throw std::runtime_error("skill registry " + path_ + ": a stored skill is corrupt");
      out.push_back(version_of(skill, query.getColumn(0).getString(),
                               static_cast<std::uint32_t>(query.getColumn(1).getInt()),
                               query.getColumn(2).getDouble()));
    }
    return out;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

std::optional<v1::Skill> SkillRegistry::get(const std::string& family,
                                            std::uint32_t version) const {
  std::lock_guard lock(mutex_);
  try {
    SQLite::Statement query(*db_, version == 0 ? "SELECT skill FROM skills WHERE family = ? "
                                                 "ORDER BY version DESC LIMIT 1"
                                               : "SELECT skill FROM skills WHERE family = ? AND "
                                                 "version = ?");
    query.bind(1, family);
    if (version != 0) query.bind(2, static_cast<std::int64_t>(version));
    if (!query.executeStep()) return std::nullopt;
    v1::Skill skill;
    const SQLite::Column blob = query.getColumn(0);
    if (!skill.ParseFromArray(blob.getBlob(), blob.getBytes()))
      throw std::runtime_error("skill registry " + path_ + ": a stored skill is corrupt");
    return skill;
  } catch (const SQLite::Exception& e) {
    rethrow(path_, e);
  }
}

}  // namespace seek::aggregate
