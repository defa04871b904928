# Negative test of the configure-time layering check (cmake/UavLayering.cmake,
# run at the end of the top-level CMakeLists.txt): a small project
# (project/) configured with deliberately wrong links must fail with the
# layering message; the same project without them must pass.
add_test(NAME cmake_layering_check
  COMMAND ${CMAKE_COMMAND} -DUAV_REPO_DIR=${CMAKE_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
          -P ${CMAKE_CURRENT_SOURCE_DIR}/run_layering_test.cmake)
set_tests_properties(cmake_layering_check PROPERTIES LABELS unit TIMEOUT 120)
