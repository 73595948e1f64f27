// libFuzzer target: a skill file as seekctl and seek-planner receive it (protobuf JSON, then
// the validation of the conversion layer). Any input parses and validates, or throws
// InputError; nothing else. A skill that validates must plan-ready: its round trip keeps its id.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/skill_convert.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  seek::v1::Skill message;
  try {
    seek::convert::from_json(text, "fuzz.json", &message);
    const seek::learn::Skill skill = seek::convert::from_proto(message, "skill");
    if (seek::convert::to_proto(skill).id() != skill.id) std::abort();
  } catch (const seek::InputError&) {
  }
  return 0;
}
