# `cmake --install` into a fresh prefix gives binaries that work outside the build tree.
add_test(NAME install.binaries_work_from_a_fresh_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.binaries_work_from_a_fresh_prefix PROPERTIES LABELS process TIMEOUT 300)
