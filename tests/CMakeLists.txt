include(GoogleTest)

# seek_add_test(name LABEL tier SOURCES... DEPS...): one GoogleTest executable, its tests
# discovered and labelled by tier, so that `ctest -L unit` runs the fast tier alone:
#   unit         one library in-process (real MuJoCo, real files, loopback UDP and DDS)
#   integration  several libraries in-process, a real gRPC server on loopback
#   process      seek's own binaries as child processes
#   fuzz         bounded libFuzzer runs (the asan build: ctest --preset fuzz)
function(seek_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_LABEL MATCHES "^(unit|integration|process)$")
    message(FATAL_ERROR "seek_add_test(${name}): LABEL must be unit, integration or process")
  endif()
  seek_add_executable(${name} NO_INSTALL SOURCES ${ARG_SOURCES}
                      DEPS ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SEEK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SEEK_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${ARG_LABEL})
endfunction()

add_subdirectory(support)
add_subdirectory(unit)
add_subdirectory(integration)
if(SEEK_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(install)
if(SEEK_DEPLOY_TESTS)
  add_subdirectory(deploy)
endif()
add_subdirectory(layers)
