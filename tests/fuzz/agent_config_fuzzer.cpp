// libFuzzer target: seek-agent's configuration file (JSON of seek.v1.AgentConfig) through
// read_config and settle, as the agent starts with it. Any bytes are a configuration or an
// InputError naming the field; a settled configuration settles again to itself. The skill is
// the example skill given as a message, so no input makes the agent read another file.

#include <google/protobuf/util/message_differencer.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "robot_agent/agent/config.h"
#include "services/base/error.h"
#include "services/planner/convert/json.h"

namespace {

seek::v1::Skill* example_skill = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::ifstream in(std::string(SEEK_SOURCE_DIR) + "/tests/fixtures/skills/example_skill.json");
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  example_skill = new seek::v1::Skill;
  seek::convert::from_json(text, "example_skill.json", example_skill);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/seek_agent_config_fuzz_" + std::to_string(getpid());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  seek::agent::AgentSettings settled;
  try {
    seek::learn::Skill skill;
    settled = seek::agent::settle(seek::agent::read_config(path), &skill, example_skill);
  } catch (const seek::InputError&) {
    return 0;
  }
  try {
    seek::learn::Skill skill;
    const seek::agent::AgentSettings again =
        seek::agent::settle(settled.config, &skill, example_skill);
    if (!google::protobuf::util::MessageDifferencer::Equals(again.config, settled.config)) {
      std::fprintf(stderr, "settling a settled configuration changed it\n");
      std::abort();
    }
  } catch (const seek::InputError& e) {
    std::fprintf(stderr, "a settled configuration does not settle again: %s\n", e.what());
    std::abort();
  }
  return 0;
}
