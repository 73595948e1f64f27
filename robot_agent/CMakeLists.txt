# The robot side: FRI wire format (fri/), control laws (control/), seek-agent and seek-sim.
add_subdirectory(fri)
add_subdirectory(control)
add_subdirectory(agent)
add_subdirectory(sim)
