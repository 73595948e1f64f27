# The build enforces the layers. Two probes include the same planner header: one from a target
# that links the planner, one from a target that links only the base library. Neither is
# built by default; the tests build each and expect the first to compile and the second to
# fail for want of the header.
seek_add_library(seek_layer_probe_declared SOURCES includes_planner.cpp DEPS seek_plan)
seek_add_library(seek_layer_probe_undeclared SOURCES includes_planner.cpp DEPS seek_base)
set_target_properties(seek_layer_probe_declared seek_layer_probe_undeclared PROPERTIES EXCLUDE_FROM_ALL ON)

add_test(NAME layers.a_linked_layer_s_header_compiles
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target seek_layer_probe_declared)
add_test(NAME layers.an_unlinked_layer_s_header_does_not
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target seek_layer_probe_undeclared)
set_tests_properties(layers.an_unlinked_layer_s_header_does_not PROPERTIES
  # GCC's words, then clang's.
  PASS_REGULAR_EXPRESSION "services/planner/plan/planner.h: No such file or directory;'services/planner/plan/planner.h' file not found")
set_tests_properties(layers.a_linked_layer_s_header_compiles layers.an_unlinked_layer_s_header_does_not PROPERTIES
  LABELS integration RESOURCE_LOCK build_tree TIMEOUT 300)

# No program folder includes another program's; the second run shows the check can fail.
add_test(NAME layers.no_program_folder_includes_another
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/program_folders.cmake)
add_test(NAME layers.a_program_including_another_is_named
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/crossing_tree -P ${CMAKE_CURRENT_SOURCE_DIR}/program_folders.cmake)
set_tests_properties(layers.a_program_including_another_is_named PROPERTIES
  PASS_REGULAR_EXPRESSION "services/sim/cell.cpp includes robot_agent/agent/fri_cycle.h: a program's folder includes only libraries")
set_tests_properties(layers.no_program_folder_includes_another layers.a_program_including_another_is_named
  PROPERTIES LABELS unit)
