#pragma once
// seek-agent's configuration: the file (JSON of seek.v1.AgentConfig) and the flags that
// override it, checked field by field with the defaults filled in.

#include <string>

#include "robot_agent/agent/agent.h"

namespace seek::agent {

// Reads a configuration file; InputError naming the file and protobuf's reason.
v1::AgentConfig read_config(const std::string& path);

// Fills defaults and checks every field; InputError names the field ("trial.force_limit")
// and what it must be. Loads the skill (unless recording) and checks it too (skill_admission.h):
// `skill_message` when given (a version the registry sent), else the file `skill`.
AgentSettings settle(v1::AgentConfig config, learn::Skill* skill,
                     const v1::Skill* skill_message = nullptr);

}  // namespace seek::agent
