add_subdirectory(planner)
add_subdirectory(aggregator)
