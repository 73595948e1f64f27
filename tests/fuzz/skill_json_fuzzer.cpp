// libFuzzer target: a skill file as seekctl and seek-planner receive it (protobuf JSON, then
// the validation of the conversion layer), and as a robot of a secure fleet checks it (the
// registry's signature). Any input parses and validates, or throws InputError; nothing else.
// Any signature gives a verdict. A skill that validates must be plan-ready: its round trip
// keeps its id; signed by the fleet's registry it verifies, and its id does not change.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "services/base/error.h"
#include "services/planner/convert/json.h"
#include "services/planner/convert/skill_convert.h"
#include "services/telemetry/fleet_credentials.h"
#include "services/telemetry/skill_signature.h"

namespace {

struct Fleet {
  std::unique_ptr<seek::telemetry::SkillVerifier> robot;
  std::unique_ptr<seek::telemetry::IdentitySigner> registry;
};
Fleet* fleet = nullptr;

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "skill_json_fuzzer: %s\n", what.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::string pki = "/tmp/seek_skill_fuzz_" + std::to_string(getpid());
  for (const std::string& arguments :
       {"init " + pki + " --fleet fuzz", "aggregator " + pki + " registry",
        "robot " + pki + " robot-0"}) {
    const std::string command =
        std::string(SEEK_SOURCE_DIR) + "/deploy/pki/seek-pki " + arguments + " >/dev/null";
    if (std::system(command.c_str()) != 0) fail("seek-pki " + arguments + " failed");
  }
  const std::string robot = pki + "/members/robot-0";
  fleet = new Fleet{std::make_unique<seek::telemetry::SkillVerifier>(robot + "/identity_ca.pem",
                                                                     robot + "/crl.pem"),
                    std::make_unique<seek::telemetry::IdentitySigner>(
                        seek::telemetry::FleetCredentials(pki + "/members/registry"))};
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  seek::v1::Skill message;
  try {
    seek::convert::from_json(text, "fuzz.json", &message);
  } catch (const seek::InputError&) {
    return 0;
  }
  const seek::telemetry::SkillCheck check = fleet->robot->verify(message);
  if (check.verdict == seek::telemetry::Verdict::kValid && !check.reason().empty())
    fail("a valid signature with a reason");
  try {
    const seek::learn::Skill skill = seek::convert::from_proto(message, "skill");
    if (seek::convert::to_proto(skill).id() != skill.id) fail("the round trip changed the id");
    seek::telemetry::sign_skill(&message, "peg", 1, 1.8e9, *fleet->registry);
    if (fleet->robot->verify(message).verdict != seek::telemetry::Verdict::kValid)
      fail("the registry's own signature does not verify");
    if (seek::convert::skill_content_id(message) != skill.id) fail("signing changed the id");
  } catch (const seek::InputError&) {
  }
  return 0;
}
