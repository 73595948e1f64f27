# Several libraries in-process (label integration), or seek's binaries as processes (label process).

# The agent's trial runner against the simulated cell, in-process.
seek_add_test(control_loop_tests LABEL integration
  SOURCES control_loop_test.cpp safety_envelope_test.cpp wrist_sensor_test.cpp
  DEPS seek_test_control_loop seek_control)

# Its own binary: the allocation guard replaces the global allocation functions.
seek_add_test(realtime_allocation_tests LABEL integration
  SOURCES realtime_allocation_test.cpp
  DEPS seek_test_allocation_guard seek_test_control_loop seek_test_example_skill seek_test_process seek_agent seek_convert
    seek_fri)

seek_add_test(planner_service_tests LABEL integration
  SOURCES planner_service_test.cpp
  DEPS seek_planner_server seek_convert seek_plan seek_demonstration seek_rpc seek_base seek_proto seek_test_process)

seek_add_test(seekctl_tests LABEL process
  SOURCES seekctl_fit_test.cpp seekctl_plan_test.cpp seekctl_plot_test.cpp seekctl_stats_test.cpp
          seekctl_verify_test.cpp seekctl_outcomes_test.cpp
  DEPS seek_test_process seek_convert seek_demonstration seek_base)
add_dependencies(seekctl_tests seekctl)

# Talks to the seek-planner process only: it links the reflection client messages, which
# the server library also holds.
seek_add_test(planner_process_tests LABEL process
  SOURCES planner_process_test.cpp
  DEPS seek_test_process seek_proto seek_reflection_client_proto)
add_dependencies(planner_process_tests seek-planner seekctl)

# The RPC shell's access list, with seek-pki's certificates, on both gRPC services.
seek_add_test(access_list_tests LABEL process
  SOURCES access_list_test.cpp
  DEPS seek_test_process seek_test_example_skill seek_test_files seek_convert seek_rpc seek_proto)
add_dependencies(access_list_tests seek-planner seek-aggregator)

seek_add_test(sim_process_tests LABEL process
  SOURCES sim_process_test.cpp
  DEPS seek_test_process seek_test_fri_remote seek_sim seek_fri)
add_dependencies(sim_process_tests seek-sim)

seek_add_test(agent_process_tests LABEL process
  SOURCES agent_process_test.cpp
  DEPS seek_test_process seek_agent seek_records seek_proto)
add_dependencies(agent_process_tests seek-agent seek-sim seek-planner seekctl)

seek_add_test(demo_tests LABEL process
  SOURCES demo_test.cpp
  DEPS seek_test_process)
add_dependencies(demo_tests seek-agent seek-sim seek-planner seek-aggregator seekctl)

# fleet_load (tests/bench) plays the many agents.
if(SEEK_BUILD_BENCHMARKS)
  seek_add_test(fleet_process_tests LABEL process
    SOURCES fleet_process_test.cpp
    DEPS seek_test_process seek_test_files seek_test_aggregator_client seek_records seek_convert seek_proto gRPC::grpc++)
  add_dependencies(fleet_process_tests seek-aggregator seek-agent seek-sim fleet_load)
  seek_add_test(shared_store_tests LABEL process
    SOURCES shared_store_test.cpp
    DEPS seek_test_process seek_test_files seek_test_aggregator_client seek_test_journals seek_proto gRPC::grpc++)
  add_dependencies(shared_store_tests seek-aggregator seekctl fleet_load)
  seek_add_test(dashboard_tests LABEL process
    SOURCES dashboard_test.cpp
    DEPS seek_aggregator seek_test_process seek_test_files seek_base seek_proto)
  add_dependencies(dashboard_tests seek-aggregator seek-agent seek-sim seekctl fleet_load)
  seek_add_test(secure_fleet_tests LABEL process
    SOURCES secure_fleet_test.cpp
    DEPS seek_test_process seek_test_files seek_test_aggregator_client seek_test_journals seek_proto gRPC::grpc++)
  add_dependencies(secure_fleet_tests seek-aggregator fleet_load)
endif()

seek_add_test(signed_skills_tests LABEL process
  SOURCES signed_skills_test.cpp
  DEPS seek_test_process seek_test_files seek_records seek_convert seek_proto gRPC::grpc++)
add_dependencies(signed_skills_tests seek-aggregator seek-agent seek-sim seekctl)

seek_add_test(fault_injection_tests LABEL process
  SOURCES fault_injection_test.cpp
  DEPS seek_test_process seek_agent seek_records seek_proto)
add_dependencies(fault_injection_tests seek-agent seek-sim)
