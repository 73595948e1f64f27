#include "tests/support/example_skill.h"

#include "seek/v1/skill.pb.h"
#include "services/base/files.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/skill_convert.h"

namespace seek::testing {

std::string example_skill_path() {
  return std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json";
}

const learn::Skill& example_skill() {
  static const learn::Skill skill = [] {
    const std::string path = example_skill_path();
    v1::Skill message;
    convert::from_json(read_text_file(path), path, &message);
    return convert::from_proto(message, "skill");
  }();
  return skill;
}

}  // namespace seek::testing
