#pragma once
// seek-agent's configuration: the file (JSON of seek.v1.AgentConfig) and the flags that
// override it, checked field by field with the defaults filled in.

#include <string>

#include "robot_agent/agent/agent.h"

namespace seek::agent {

// Reads a configuration file; InputError naming the file and protobuf's reason.
v1::AgentConfig read_config(const std::string& path);

// Throws InputError naming `source` and the component if the skill's press, or a dynamics
// component's mean force, exceeds the cell's force limit: a skill may not press harder than the
// cell allows, whether it was loaded at start or followed from the registry.
void check_skill_forces(const learn::Skill& skill, double force_limit, const std::string& source);

// Fills defaults and checks every field; InputError names the field ("trial.force_limit")
// and what it must be. Loads the skill (unless recording) and checks it too: `skill_message`
// when given (a version the registry sent), else the file `skill`.
AgentSettings settle(v1::AgentConfig config, learn::Skill* skill,
                     const v1::Skill* skill_message = nullptr);

}  // namespace seek::agent
