# libFuzzer targets, built from the library targets under the `asan` preset (clang, with
# -fsanitize=fuzzer-no-link,address,undefined on every target and the house warnings), and a
# bounded fuzzing run of each as a test (label fuzz). Seeds are real inputs from the tree.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "The fuzzers need clang: configure with `cmake --preset asan`")
endif()

add_custom_target(seek_fuzzers)

# seek_add_fuzzer(name SOURCE file DEPS... SEEDS... [ARGS...]): one fuzzer, its corpus seeded
# afresh at configure time in the build tree, and a 10 s run of it (with libFuzzer ARGS) as a
# test.
function(seek_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE" "DEPS;SEEDS;ARGS" ${ARGN})
  seek_add_executable(${name} NO_INSTALL SOURCES ${ARG_SOURCE} DEPS ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SEEK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(seek_fuzzers ${name})

  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(REMOVE_RECURSE ${corpus})
  file(MAKE_DIRECTORY ${corpus})
  foreach(seed ${ARG_SEEDS})
    file(COPY ${seed} DESTINATION ${corpus})
  endforeach()
  add_test(NAME fuzz.${name}
           COMMAND ${name} -max_total_time=10 -seed=1 -max_len=4096 -timeout=5 ${ARG_ARGS}
                   ${corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

file(GLOB SEEK_DEMO_SEEDS ${PROJECT_SOURCE_DIR}/clients/data/demos/peg2d/*.csv)
seek_add_fuzzer(demonstration_csv_fuzzer
  SOURCE demonstration_csv_fuzzer.cpp
  DEPS seek_demonstration seek_base
  SEEDS ${SEEK_DEMO_SEEDS})

# The skill JSON reader with the conversion layer's validation and the fleet's signature check;
# seeded with a fitted skill, and the same skill as a registry served it (signed_example_skill.json,
# by another PKI than the fuzzer's, so its signer is unknown: the certificate path is exercised).
seek_add_fuzzer(skill_json_fuzzer
  SOURCE skill_json_fuzzer.cpp
  DEPS seek_telemetry seek_convert seek_learn seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/skills/example_skill.json
        ${PROJECT_SOURCE_DIR}/tests/fixtures/skills/signed_example_skill.json)

# The FRI decoders, seeded with a valid measurement and command (tests/fixtures/fri, made by
# encoding known packets).
seek_add_fuzzer(fri_decoder_fuzzer
  SOURCE fri_decoder_fuzzer.cpp
  DEPS seek_fri
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/fri/measurement.bin ${PROJECT_SOURCE_DIR}/tests/fixtures/fri/command.bin)

# The trace reader of seekctl plot trace, seeded with a traced peg-in-hole trial.
seek_add_fuzzer(trace_csv_fuzzer
  SOURCE trace_csv_fuzzer.cpp
  DEPS seek_records seek_base
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/traces/peg_success_trace.csv)

# The agent journal reader and the outcome <-> DDS sample conversion, seeded with a demo journal.
seek_add_fuzzer(journal_fuzzer
  SOURCE journal_fuzzer.cpp
  DEPS seek_records seek_telemetry seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/journals/demo.journal)

# The catch map a Bayesian continuation reads; seeded with the committed one.
seek_add_fuzzer(catch_map_fuzzer
  SOURCE catch_map_fuzzer.cpp
  DEPS seek_plan seek_base
  SEEDS ${PROJECT_SOURCE_DIR}/docs/figures/catch-map.csv)

# RefineSkill's request through the conversion layer and the refinement law.
seek_add_fuzzer(refine_request_fuzzer
  SOURCE refine_request_fuzzer.cpp
  DEPS seek_convert seek_learn seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/refine/refine_request.json)

# The dashboard's query parameters, one per line; seeded with every parameter set.
seek_add_fuzzer(dashboard_query_fuzzer
  SOURCE dashboard_query_fuzzer.cpp
  DEPS seek_dashboard_query seek_records seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/dashboard/query.txt)

# Every gRPC request type, over loopback to the real PlannerServer and AggregatorServer (a
# SQLite file, a fleet of its own); seeded with one valid request per method. The servers'
# threads outlive each input, so leaks are not judged per input.
file(GLOB SEEK_SERVICE_REQUEST_SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/fuzz/service_requests/*)
seek_add_fuzzer(service_request_fuzzer
  SOURCE service_request_fuzzer.cpp
  DEPS seek_planner_server seek_aggregator seek_convert seek_rpc seek_base seek_proto
  SEEDS ${SEEK_SERVICE_REQUEST_SEEDS}
  ARGS -timeout=15 -detect_leaks=0)

# A secure fleet's outcome samples through the aggregator's signature check and conversion;
# the fleet's PKI is made at start with deploy/pki/seek-pki.
file(GLOB SEEK_OUTCOME_SAMPLE_SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/fuzz/outcome_sample/*)
seek_add_fuzzer(outcome_sample_fuzzer
  SOURCE outcome_sample_fuzzer.cpp
  DEPS seek_telemetry seek_convert seek_base seek_proto
  SEEDS ${SEEK_OUTCOME_SAMPLE_SEEDS})

# seek-agent's configuration file through read_config and settle.
seek_add_fuzzer(agent_config_fuzzer
  SOURCE agent_config_fuzzer.cpp
  DEPS seek_agent seek_convert seek_learn seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/deploy/agent.example.json
        ${PROJECT_SOURCE_DIR}/tests/fixtures/fuzz/agent_config/minimal.json)
