# The robot side: the control laws (control/) and seek-agent.
add_subdirectory(control)
add_subdirectory(agent)
