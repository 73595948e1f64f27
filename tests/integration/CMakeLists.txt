add_library(seek_test_support STATIC ${PROJECT_SOURCE_DIR}/tests/support/process.cpp)
target_include_directories(seek_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(seek_test_support PRIVATE SEEK_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(seek_test_support PRIVATE seek_build_flags)

seek_add_test(seekctl_tests
  SOURCES seekctl_fit_test.cpp seekctl_plan_test.cpp
  DEPS seek_test_support seek_convert)
add_dependencies(seekctl_tests seekctl)
