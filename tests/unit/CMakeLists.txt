# One test executable per library, its folder named as the library's: the fast tier (ctest -L unit).
seek_add_test(base_tests LABEL unit
  SOURCES base/channel_test.cpp base/content_hash_test.cpp base/random_test.cpp base/planner_names_test.cpp
          base/files_test.cpp
  DEPS seek_base)

seek_add_test(records_tests LABEL unit
  SOURCES records/catch_map_file_test.cpp records/journal_test.cpp records/trace_csv_test.cpp
          records/statistics_test.cpp records/outcome_classes_test.cpp
  DEPS seek_records seek_base seek_proto seek_test_process)

seek_add_test(demonstration_tests LABEL unit
  SOURCES demonstration/demonstration_csv_test.cpp
  DEPS seek_demonstration seek_base)

seek_add_test(learn_tests LABEL unit
  SOURCES
    learn/search_frame_test.cpp
    learn/gaussian_test.cpp
    learn/mixture_fit_test.cpp
    learn/fit_skill_test.cpp
    learn/refine_test.cpp
  DEPS seek_learn seek_demonstration seek_base seek_test_files seek_test_example_skill)

seek_add_test(convert_tests LABEL unit
  SOURCES convert/skill_convert_test.cpp convert/plan_convert_test.cpp
  DEPS seek_convert seek_plan seek_learn seek_base seek_proto)

seek_add_test(plan_tests LABEL unit
  SOURCES
    plan/sampling_test.cpp
    plan/itinerary_test.cpp
    plan/savitzky_golay_test.cpp
    plan/time_parameterisation_test.cpp
    plan/ergodic_metric_test.cpp
    plan/planner_test.cpp
    plan/ergodic_test.cpp
    plan/continuation_test.cpp
    plan/optimal_search_test.cpp
  DEPS seek_plan seek_learn seek_base seek_test_files seek_test_skills)

seek_add_test(rpc_tests LABEL unit
  SOURCES rpc/access_list_test.cpp rpc/client_channel_test.cpp rpc/replicas_test.cpp
  DEPS seek_rpc seek_base seek_proto seek_test_process)

seek_add_test(fri_tests LABEL unit
  SOURCES fri/packets_test.cpp fri/link_statistics_test.cpp fri/udp_test.cpp
  DEPS seek_fri)

seek_add_test(kinematics_tests LABEL unit
  SOURCES kinematics/lwr4_test.cpp
  DEPS seek_kinematics)

seek_add_test(sim_tests LABEL unit
  SOURCES sim/cell_test.cpp sim/krc_test.cpp sim/program_move_test.cpp sim/fault_injection_test.cpp
          sim/wrist_sensor_test.cpp sim/arm_test.cpp
  DEPS seek_kinematics seek_sim seek_fri seek_learn)

# The control laws alone: no simulator (the loop against the cell is an integration test).
seek_add_test(control_tests LABEL unit
  SOURCES control/trajectory_test.cpp control/search_controller_test.cpp control/trial_runner_test.cpp
  DEPS seek_control seek_fri)

seek_add_test(agent_tests LABEL unit
  SOURCES agent/config_test.cpp agent/fri_cycle_test.cpp agent/options_test.cpp
          agent/task_frame_test.cpp
  DEPS seek_agent seek_convert seek_telemetry seek_base seek_proto seek_test_process)

seek_add_test(plot_tests LABEL unit
  SOURCES plot/figures_test.cpp
  DEPS seek_plot seek_records seek_plan seek_learn seek_base)

# Real Cyclone DDS on loopback, each test with its own discovery tag.
seek_add_test(telemetry_tests LABEL unit
  SOURCES telemetry/telemetry_test.cpp telemetry/skill_signature_test.cpp
  DEPS seek_agent seek_telemetry seek_convert seek_base seek_proto seek_test_process seek_test_files)

seek_add_test(trial_store_tests LABEL unit
  SOURCES aggregator/trial_store_test.cpp
  DEPS SQLite::SQLite3 PkgConfig::pqxx seek_aggregator seek_records seek_convert seek_base seek_test_process)
