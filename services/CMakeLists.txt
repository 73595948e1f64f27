# Bottom up: the base library and the demonstration model (every process), the RPC shell and
# telemetry (services, agent, seekctl), the planner, the aggregator, and the simulator.
add_subdirectory(base)
add_subdirectory(records)
add_subdirectory(demonstration)
add_subdirectory(rpc)
add_subdirectory(telemetry)
add_subdirectory(planner)
add_subdirectory(aggregator)
add_subdirectory(sim)
