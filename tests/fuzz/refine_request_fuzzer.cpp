// libFuzzer target: a RefineSkill request as seek-planner receives it (protobuf JSON here, then
// convert::refine). Any input refines or throws InputError; a refined skill validates and keeps
// its id through a round trip.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/refine_convert.h"
#include "services/planner/convert/skill_convert.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  seek::v1::RefineRequest request;
  try {
    seek::convert::from_json(text, "fuzz.json", &request);
    const seek::v1::Skill refined = seek::convert::refine(request);
    const seek::learn::Skill skill = seek::convert::from_proto(refined, "refined");
    if (skill.id != refined.id()) std::abort();
  } catch (const seek::InputError&) {
  }
  return 0;
}
