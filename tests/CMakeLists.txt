include(GoogleTest)

# seek_add_test(name SOURCES... DEPS...): one GoogleTest executable, its tests discovered.
function(seek_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  seek_add_executable(${name} SOURCES ${ARG_SOURCES} DEPS ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SEEK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SEEK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
if(SEEK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(SEEK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
