add_library(seek_test_support STATIC ${PROJECT_SOURCE_DIR}/tests/support/process.cpp)
target_include_directories(seek_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(seek_test_support PRIVATE SEEK_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(seek_test_support PRIVATE seek_build_flags)

seek_add_test(seekctl_tests
  SOURCES seekctl_fit_test.cpp seekctl_plan_test.cpp seekctl_plot_test.cpp seekctl_stats_test.cpp
  DEPS seek_test_support seek_convert)
add_dependencies(seekctl_tests seekctl)

seek_add_test(planner_service_tests
  SOURCES planner_service_test.cpp
  DEPS seek_test_support seek_planner_server)

# Talks to the seek-planner process only: it links the reflection client messages, which
# the server library also holds.
seek_add_test(planner_process_tests
  SOURCES planner_process_test.cpp
  DEPS seek_test_support seek_proto seek_reflection_client_proto)
add_dependencies(planner_process_tests seek-planner seekctl)

seek_add_test(sim_process_tests
  SOURCES sim_process_test.cpp
  DEPS seek_test_support seek_sim)
add_dependencies(sim_process_tests seek-sim)

seek_add_test(agent_process_tests
  SOURCES agent_process_test.cpp
  DEPS seek_test_support seek_agent)
add_dependencies(agent_process_tests seek-agent seek-sim seek-planner seekctl)

# The agent's trial runner against the simulated cell, in-process.
seek_add_test(control_loop_tests
  SOURCES control_loop_test.cpp
  DEPS seek_control seek_sim)

# Its own binary: it replaces the global operator new to count allocations.
seek_add_test(realtime_allocation_tests
  SOURCES realtime_allocation_test.cpp
  DEPS seek_control seek_sim seek_agent)

seek_add_test(demo_tests
  SOURCES demo_test.cpp
  DEPS seek_test_support)
add_dependencies(demo_tests seek-agent seek-sim seek-planner seek-aggregator seekctl)

# fleet_load (tests/bench) plays the many agents.
if(SEEK_BUILD_BENCHMARKS)
seek_add_test(fleet_process_tests
  SOURCES fleet_process_test.cpp
  DEPS seek_test_support seek_journal seek_proto gRPC::grpc++)
add_dependencies(fleet_process_tests seek-aggregator seek-agent seek-sim fleet_load)
endif()
