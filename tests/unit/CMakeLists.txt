seek_add_test(common_tests
  SOURCES base/channel_test.cpp base/content_hash_test.cpp base/random_test.cpp
  DEPS seek_common)

seek_add_test(learn_tests
  SOURCES
    demonstration/demonstration_csv_test.cpp
    learn/search_frame_test.cpp
    learn/gaussian_test.cpp
    learn/mixture_fit_test.cpp
    learn/fit_skill_test.cpp
  DEPS seek_learn)

seek_add_test(convert_tests
  SOURCES convert/skill_convert_test.cpp
  DEPS seek_convert)

seek_add_test(plan_tests
  SOURCES
    plan/sampling_test.cpp
    plan/itinerary_test.cpp
    plan/savitzky_golay_test.cpp
    plan/time_parameterisation_test.cpp
    plan/ergodic_metric_test.cpp
    plan/planner_test.cpp
    plan/ergodic_test.cpp
  DEPS seek_plan)

seek_add_test(fri_tests
  SOURCES fri/packets_test.cpp fri/link_statistics_test.cpp fri/udp_test.cpp
  DEPS seek_fri)

seek_add_test(sim_tests
  SOURCES sim/cell_test.cpp sim/krc_test.cpp
  DEPS seek_sim)

# The control laws alone: no simulator (the loop against the cell is an integration test).
seek_add_test(control_tests
  SOURCES control/trajectory_test.cpp control/search_controller_test.cpp
  DEPS seek_control)

seek_add_test(agent_tests
  SOURCES agent/config_test.cpp agent/journal_test.cpp
  DEPS seek_test_support seek_agent)

seek_add_test(plot_tests
  SOURCES plot/figures_test.cpp
  DEPS seek_plot)

seek_add_test(statistics_tests
  SOURCES aggregator/statistics_test.cpp
  DEPS seek_statistics)

# Real Cyclone DDS on loopback, each test with its own discovery tag.
seek_add_test(telemetry_tests
  SOURCES telemetry/telemetry_test.cpp
  DEPS seek_agent seek_telemetry seek_test_support)

seek_add_test(trial_store_tests
  SOURCES aggregator/trial_store_test.cpp
  DEPS seek_aggregator seek_test_support)
