add_subdirectory(host)
add_subdirectory(planner)
add_subdirectory(aggregator)
