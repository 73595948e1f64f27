cmake_minimum_required(VERSION 3.25)
project(seek VERSION 0.1.0 DESCRIPTION "Imitating human search strategies for assembly" LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Every executable, whatever directory defines it, lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SEEK_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(SEEK_BUILD_TESTS "Build the test suite" ON)
option(SEEK_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(SEEK_BUILD_FUZZERS "Build libFuzzer targets with clang (needs clang++)" ON)

# ---- dependencies: all Debian 12 packages (deploy/install-deps.sh) ----
find_package(Threads REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(CycloneDDS REQUIRED)
find_package(mujoco REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nanoflann REQUIRED)
find_package(prometheus-cpp REQUIRED)
if(SEEK_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SEEK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Project-wide compile settings for seek's own targets (not for generated code).
#  -ffp-contract=off: no fused multiply-add contraction, so plans are the same bytes on every
#  machine and architecture (the determinism contract in DESIGN.md).
add_library(seek_build_flags INTERFACE)
target_compile_options(seek_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wconversion -Wno-sign-conversion -Woverloaded-virtual -Wimplicit-fallthrough
  -ffp-contract=off
  # GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${SEEK_WARNINGS_AS_ERRORS}>:-Werror>)
target_compile_definitions(seek_build_flags INTERFACE SEEK_VERSION="${PROJECT_VERSION}")

# seek_add_library(name SOURCES... [DEPS...]): a library of seek's own code with the house flags.
function(seek_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE seek_build_flags ${ARG_PRIVATE_DEPS})
endfunction()

function(seek_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE seek_build_flags ${ARG_DEPS})
endfunction()

add_subdirectory(proto)
add_subdirectory(services)
add_subdirectory(robot_agent)
add_subdirectory(clients)

if(SEEK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
