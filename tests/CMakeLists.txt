# Cross-component test support and tests that span components.
add_library(uav_alloc_probe STATIC support/alloc_probe.cpp)
target_include_directories(uav_alloc_probe PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
uav_host_target(uav_alloc_probe)

# Runs the project's executables and reads their JSON (every CLI test).
add_library(uav_cli_runner STATIC support/cli_runner.cpp)
target_include_directories(uav_cli_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
uav_host_target(uav_cli_runner)

uav_add_gtest(NAME alloc_probe_selftest SOURCES support/alloc_probe_selftest.cpp
              LIBS uav_alloc_probe uav_eigen LABELS unit)

# A test that can skip (exit 77) fails instead when CI requires it
# (UAV_REQUIRE_TIMING / _MCU / _STATIC_ANALYSIS / _TOOLS, set by .ci/run).
add_test(NAME ci_required_tests_cannot_skip COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/support/require_test.sh)
set_tests_properties(ci_required_tests_cannot_skip PROPERTIES LABELS unit TIMEOUT 60)

# Integration suites register themselves from their own folders.
file(GLOB UAV_TEST_SUBDIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${UAV_TEST_SUBDIRS})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
