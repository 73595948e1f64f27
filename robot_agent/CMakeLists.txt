# The robot side: the FRI wire format (fri/), the control laws (control/) and seek-agent.
add_subdirectory(fri)
add_subdirectory(control)
add_subdirectory(agent)
