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
option(SEEK_BUILD_FUZZERS "Build the libFuzzer targets (the asan preset: clang)" OFF)
option(SEEK_DEPLOY_TESTS "Test the deployments: namespaces as hosts, the container fleet (root)" ON)

# ---- dependencies: all Debian 12 packages (deploy/install-deps.sh) ----
include(GNUInstallDirs)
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
find_package(SQLiteCpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(nanoflann REQUIRED)
find_package(prometheus-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(pqxx REQUIRED IMPORTED_TARGET libpqxx)  # Debian ships no CMake package for 6.4
pkg_check_modules(httplib REQUIRED IMPORTED_TARGET cpp-httplib)  # HTTPS that links OpenSSL 3
if(SEEK_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(SEEK_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Project-wide compile settings for seek's own targets (not for generated code).
#  -ffp-contract=off: no fused multiply-add contraction, so plans are the same bytes on every
#  machine and architecture (the determinism contract in ARCHITECTURE.md).
add_library(seek_build_flags INTERFACE)
target_compile_options(seek_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Wconversion -Wno-sign-conversion -Woverloaded-virtual -Wimplicit-fallthrough
  -ffp-contract=off
  # GCC 12 reports false -Wrestrict positives inside std::string at -O3 (GCC bug 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${SEEK_WARNINGS_AS_ERRORS}>:-Werror>)
# Under the sanitizers GCC 12 reports -Wmaybe-uninitialized inside libstdc++ (<regex>'s
# std::function) where nothing is uninitialised; GCC's manual warns of such false positives.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  target_compile_options(seek_build_flags INTERFACE -Wno-maybe-uninitialized)
endif()
# EIGEN_RUNTIME_NO_MALLOC: Eigen checks each heap allocation against
# Eigen::internal::set_is_malloc_allowed() (where NDEBUG is not defined: debug and asan), which
# the real-time allocation test turns off around the control cycle. Defined for all of seek's
# code, so that every translation unit sees the same Eigen allocation functions.
target_compile_definitions(seek_build_flags INTERFACE SEEK_VERSION="${PROJECT_VERSION}" EIGEN_RUNTIME_NO_MALLOC)

# The layers are enforced by the build, as Bazel's `hdrs` do: a library names its HEADERS, and
# only those are visible, at their repository paths ("services/base/error.h"), to the targets
# that link it. Each library's headers are linked one by one into build/include/<target>/, which
# is its only include directory, so including a header of a layer a target does not link fails
# to compile. Nothing exports the repository root.
function(seek_stage_headers target visibility)
  set(staged ${PROJECT_BINARY_DIR}/include/${target})
  file(REMOVE_RECURSE ${staged})
  file(MAKE_DIRECTORY ${staged})
  foreach(header ${ARGN})
    file(RELATIVE_PATH path ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${header})
    get_filename_component(folder ${staged}/${path} DIRECTORY)
    file(MAKE_DIRECTORY ${folder})
    file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${header} ${staged}/${path} SYMBOLIC)
  endforeach()
  target_include_directories(${target} ${visibility} $<BUILD_INTERFACE:${staged}>)
endfunction()

# seek_add_library(name HEADERS... [SOURCES...] [DEPS...] [PRIVATE_DEPS...]): a library of
# seek's own code with the house flags. DEPS are what its headers need (PUBLIC), PRIVATE_DEPS
# what only its sources need. Without SOURCES it is header-only (INTERFACE).
function(seek_add_library name)
  cmake_parse_arguments(ARG "" "" "HEADERS;SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  if(ARG_SOURCES)
    add_library(${name} STATIC ${ARG_SOURCES} ${ARG_HEADERS})
    seek_stage_headers(${name} PUBLIC ${ARG_HEADERS})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE seek_build_flags ${ARG_PRIVATE_DEPS})
  else()
    add_library(${name} INTERFACE ${ARG_HEADERS})
    seek_stage_headers(${name} INTERFACE ${ARG_HEADERS})
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# seek_add_executable(name SOURCES... [HEADERS...] [DEPS...]): its own headers are visible to it
# alone. Installed into bin/ unless NO_INSTALL (tests, benchmarks, load generators).
function(seek_add_executable name)
  cmake_parse_arguments(ARG "NO_INSTALL" "" "SOURCES;HEADERS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} ${ARG_HEADERS})
  seek_stage_headers(${name} PRIVATE ${ARG_HEADERS})
  target_link_libraries(${name} PRIVATE seek_build_flags ${ARG_DEPS})
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

add_subdirectory(proto)
add_subdirectory(services)
add_subdirectory(robot_agent)
add_subdirectory(clients)

# What a deployment needs beside the programs: Cyclone configurations, the agent's example
# configuration, the KRL program for a real controller, the Kubernetes manifests and the
# namespace tool.
install(DIRECTORY deploy/cyclonedds deploy/krc deploy/kubernetes deploy/netns DESTINATION ${CMAKE_INSTALL_DATADIR}/seek
        USE_SOURCE_PERMISSIONS)
install(FILES deploy/agent.example.json DESTINATION ${CMAKE_INSTALL_DATADIR}/seek)

if(SEEK_BUILD_TESTS OR SEEK_BUILD_FUZZERS)
  enable_testing()
endif()
if(SEEK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SEEK_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
