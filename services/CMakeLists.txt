# The library tier first, bottom up: the base library, the shared records and the FRI wire
# format, the demonstration model, the RPC shell and telemetry, the planner's libraries and
# the figures. Then the programs: seek-planner (planner/server), seek-aggregator and seek-sim.
# A program's folder includes only libraries (tests/layers).
add_subdirectory(base)
add_subdirectory(fri)
add_subdirectory(kinematics)
add_subdirectory(records)
add_subdirectory(demonstration)
add_subdirectory(rpc)
add_subdirectory(telemetry)
add_subdirectory(planner)
add_subdirectory(plot)
add_subdirectory(aggregator)
add_subdirectory(sim)
