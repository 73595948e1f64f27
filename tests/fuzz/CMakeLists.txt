# libFuzzer targets, built from the library targets under the `fuzz` preset (clang, with
# -fsanitize=fuzzer-no-link,address,undefined on every target and the house warnings), and a
# bounded fuzzing run of each as a test (label fuzz). Seeds are real inputs from the tree.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "The fuzzers need clang: configure with `cmake --preset fuzz`")
endif()

add_custom_target(seek_fuzzers)

# seek_add_fuzzer(name SOURCE file DEPS... SEEDS...): one fuzzer, its corpus seeded afresh at
# configure time in the build tree, and a 20 s run of it as a test.
function(seek_add_fuzzer name)
  cmake_parse_arguments(ARG "" "SOURCE" "DEPS;SEEDS" ${ARGN})
  seek_add_executable(${name} NO_INSTALL SOURCES ${ARG_SOURCE} DEPS ${ARG_DEPS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(seek_fuzzers ${name})

  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(REMOVE_RECURSE ${corpus})
  file(MAKE_DIRECTORY ${corpus})
  foreach(seed ${ARG_SEEDS})
    file(COPY ${seed} DESTINATION ${corpus})
  endforeach()
  add_test(NAME fuzz.${name}
           COMMAND ${name} -max_total_time=20 -seed=1 -max_len=4096 -timeout=5 ${corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

file(GLOB SEEK_DEMO_SEEDS ${PROJECT_SOURCE_DIR}/clients/data/demos/peg2d/*.csv)
seek_add_fuzzer(demonstration_csv_fuzzer
  SOURCE demonstration_csv_fuzzer.cpp
  DEPS seek_demonstration seek_base
  SEEDS ${SEEK_DEMO_SEEDS})

# The skill JSON reader with the conversion layer's validation; seeded with a fitted skill.
seek_add_fuzzer(skill_json_fuzzer
  SOURCE skill_json_fuzzer.cpp
  DEPS seek_convert seek_learn seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/skills/example_skill.json)

# The FRI decoders, seeded with a valid measurement and command (tests/fixtures/fri, made by
# encoding known packets).
seek_add_fuzzer(fri_decoder_fuzzer
  SOURCE fri_decoder_fuzzer.cpp
  DEPS seek_fri
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/fri/measurement.bin ${PROJECT_SOURCE_DIR}/tests/fixtures/fri/command.bin)

# The trace reader of seekctl plot trace, seeded with a traced peg-in-hole trial.
seek_add_fuzzer(trace_csv_fuzzer
  SOURCE trace_csv_fuzzer.cpp
  DEPS seek_trace seek_base
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/traces/peg_success_trace.csv)

# The agent journal reader and the outcome <-> DDS sample conversion, seeded with a demo journal.
seek_add_fuzzer(journal_fuzzer
  SOURCE journal_fuzzer.cpp
  DEPS seek_journal seek_telemetry seek_base seek_proto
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
  DEPS seek_dashboard_query seek_statistics seek_base seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/dashboard/query.txt)
