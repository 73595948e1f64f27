# libFuzzer targets, built with clang (the rest of the tree builds with g++), and a bounded
# fuzzing run of each as a test. Seeds come from the example demonstrations.
find_program(SEEK_CLANGXX NAMES clang++ clang++-14)
if(NOT SEEK_CLANGXX)
  message(WARNING "clang++ not found: fuzz targets are not built (install clang)")
  return()
endif()
get_target_property(SEEK_EIGEN_INCLUDES Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)

# seek_add_fuzzer(name SOURCES...): the sources are compiled together into one fuzzer binary.
function(seek_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;GENERATED;LIBRARIES;DEPENDS;SEEDS" ${ARGN})
  set(output ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name})
  set(sources)
  foreach(source ${ARG_SOURCES})
    list(APPEND sources ${PROJECT_SOURCE_DIR}/${source})
  endforeach()
  list(APPEND sources ${ARG_GENERATED})
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${SEEK_CLANGXX} -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=all -I${PROJECT_SOURCE_DIR} -isystem ${SEEK_EIGEN_INCLUDES}
            -isystem ${PROJECT_BINARY_DIR}/proto
            -MD -MF ${CMAKE_CURRENT_BINARY_DIR}/${name}.d ${sources} ${ARG_LIBRARIES} -o ${output}
    DEPFILE ${CMAKE_CURRENT_BINARY_DIR}/${name}.d
    DEPENDS ${sources} ${ARG_DEPENDS}
    COMMENT "Building fuzzer ${name} with clang"
    VERBATIM)
  add_custom_target(${name}_target ALL DEPENDS ${output})

  # A writable corpus in the build tree, seeded afresh at configure time.
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  file(REMOVE_RECURSE ${corpus})
  file(MAKE_DIRECTORY ${corpus})
  foreach(seed ${ARG_SEEDS})
    file(COPY ${seed} DESTINATION ${corpus})
  endforeach()
  add_test(NAME fuzz.${name}
           COMMAND ${output} -max_total_time=20 -seed=1 -max_len=4096 -timeout=5 ${corpus})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

file(GLOB SEEK_DEMO_SEEDS ${PROJECT_SOURCE_DIR}/clients/data/demos/peg2d/*.csv)
seek_add_fuzzer(demonstration_csv_fuzzer
  SOURCES
    tests/fuzz/demonstration_csv_fuzzer.cpp
    services/demonstration/demonstration_csv.cpp
    services/demonstration/demonstration.cpp
    services/base/channel.cpp
    services/base/csv_table.cpp
    services/base/error.cpp
  SEEDS ${SEEK_DEMO_SEEDS})

# The skill JSON reader with the conversion layer's validation; seeded with a fitted skill.
set(SEEK_PROTO_OUT ${PROJECT_BINARY_DIR}/proto/seek/v1)
seek_add_fuzzer(skill_json_fuzzer
  SOURCES
    tests/fuzz/skill_json_fuzzer.cpp
    services/planner/convert/json.cpp
    services/planner/convert/message_hash.cpp
    services/planner/convert/skill_convert.cpp
    services/planner/learn/skill.cpp
    services/planner/learn/gaussian.cpp
    services/demonstration/demonstration.cpp
    services/base/channel.cpp
    services/base/error.cpp
    services/base/content_hash.cpp
  GENERATED ${SEEK_PROTO_OUT}/skill.pb.cc ${SEEK_PROTO_OUT}/demonstration.pb.cc
  LIBRARIES -lprotobuf -lcrypto
  DEPENDS seek_proto
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/skills/example_skill.json)

# The FRI decoders, seeded with a valid measurement and command (tests/fixtures/fri, made by
# encoding known packets).
seek_add_fuzzer(fri_decoder_fuzzer
  SOURCES tests/fuzz/fri_decoder_fuzzer.cpp robot_agent/fri/packets.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/fri/measurement.bin ${PROJECT_SOURCE_DIR}/tests/fixtures/fri/command.bin)

# The trace reader of seekctl plot trace, seeded with a traced peg-in-hole trial.
seek_add_fuzzer(trace_csv_fuzzer
  SOURCES
    tests/fuzz/trace_csv_fuzzer.cpp
    clients/plot/trace.cpp
    services/base/csv_table.cpp
    services/base/error.cpp
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/traces/peg_success_trace.csv)

# The agent journal reader and the outcome <-> DDS sample conversion, seeded with a demo journal.
seek_add_fuzzer(journal_fuzzer
  SOURCES
    tests/fuzz/journal_fuzzer.cpp
    robot_agent/agent/journal.cpp
    services/telemetry/outcome.cpp
    services/base/error.cpp
  GENERATED ${SEEK_PROTO_OUT}/agent.pb.cc ${SEEK_PROTO_OUT}/plan.pb.cc
  LIBRARIES -lprotobuf
  DEPENDS seek_proto seek_telemetry_idl_generate
  SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/journals/demo.journal)
