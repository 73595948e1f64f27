# The robot side: FRI wire format (fri/), control laws (control/) and seek-agent.
add_subdirectory(fri)
add_subdirectory(control)
add_subdirectory(agent)
