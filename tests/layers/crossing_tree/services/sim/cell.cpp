// A simulator that reaches into the agent's folder: program_folders.cmake must refuse it.
#include "robot_agent/agent/fri_cycle.h"
