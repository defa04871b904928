# Reference solver tests (label unit, a few seconds in Release). They run from
# the source tree (scenarios/*.toml) and check every route with the project's
# route checker themselves.
uav_add_gtest(NAME reference_solver_test SOURCES solver_test.cpp bounds_test.cpp
              LIBS uav_reference LABELS unit TIMEOUT 300)
if(TARGET uav-ref)
  uav_add_gtest(NAME reference_cli_test SOURCES cli_test.cpp LIBS uav_reference uav_cli_runner
                LABELS unit TIMEOUT 300)
  target_include_directories(reference_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests)
  add_dependencies(reference_cli_test uav-ref)
endif()
