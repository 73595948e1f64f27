# Benchmarks: they print what they measure and assert nothing. Run from build/bin.
function(seek_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;DEPS" ${ARGN})
  seek_add_executable(${name} NO_INSTALL SOURCES ${ARG_SOURCES} HEADERS ${ARG_HEADERS} DEPS ${ARG_DEPS} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE SEEK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

seek_add_benchmark(gmm_bench SOURCES gmm_bench.cpp HEADERS bench_data.h DEPS seek_learn seek_base)
seek_add_benchmark(plan_bench SOURCES plan_bench.cpp HEADERS bench_data.h
                   DEPS seek_plan seek_learn seek_base seek_test_skills seek_test_example_skill)
seek_add_benchmark(fleet_learning_bench SOURCES fleet_learning_bench.cpp
                   DEPS seek_plan seek_learn seek_base seek_test_example_skill)
seek_add_benchmark(ergodic_bench SOURCES ergodic_bench.cpp
                   DEPS seek_plan seek_learn seek_base seek_test_skills seek_test_example_skill)

# Load generators, not Google Benchmarks: they run against seek's processes.
seek_add_executable(planner_load NO_INSTALL SOURCES planner_load.cpp
                    DEPS seek_rpc seek_convert seek_plan seek_learn seek_demonstration seek_base seek_proto CLI11::CLI11 gRPC::grpc++)
seek_add_executable(fri_echo_remote NO_INSTALL SOURCES fri_echo_remote.cpp DEPS seek_test_fri_remote seek_fri CLI11::CLI11)
seek_add_executable(fleet_load NO_INSTALL SOURCES fleet_load.cpp
                    DEPS seek_agent seek_telemetry seek_records seek_base seek_proto CLI11::CLI11 gRPC::grpc++)
seek_add_benchmark(aggregator_bench SOURCES aggregator_bench.cpp
                   DEPS seek_aggregator seek_records seek_base seek_test_process SQLite::SQLite3)
seek_add_benchmark(sim_bench SOURCES sim_bench.cpp DEPS seek_sim)
seek_add_benchmark(kinematics_bench SOURCES kinematics_bench.cpp
                   DEPS seek_kinematics seek_sim seek_plan seek_learn seek_base seek_test_example_skill)
seek_add_executable(scratch_postgres NO_INSTALL SOURCES scratch_postgres.cpp DEPS seek_test_process)
# A measurement, not a Google Benchmark: the reflex's catch radius against the calibrated cell.
seek_add_executable(reflex_catch NO_INSTALL SOURCES reflex_catch.cpp DEPS seek_test_control_loop seek_control seek_records seek_base)
