# Planner tests. Every route a test obtains from the planner is run through
# the independent route checker (test_support.hpp: expect_checked_route).
set(PLANNER_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR})

# Generators; world; limits (exp/sin/cos/tan against libm: detmath_test).
uav_add_gtest(NAME planner_sampler_test SOURCES sampler_test.cpp LIBS planner LABELS unit)
uav_add_gtest(NAME planner_world_test SOURCES world_test.cpp LIBS planner LABELS unit)
# Certified segment clearance against dense sampling; no-fly chord geometry.
uav_add_gtest(NAME planner_clearance_test SOURCES clearance_test.cpp LIBS planner LABELS unit)
# Route checker against the seed's published climb angles and hand-built violations.
uav_add_gtest(NAME planner_checker_test SOURCES checker_test.cpp LIBS planner LABELS unit)
# The search's units against independent oracles (turn bound vs random
# polylines and a brute-force scan, terrain bounds vs dense sampling, label
# store vs std containers, lattice bins and turn fan).
uav_add_gtest(NAME planner_search_units_test SOURCES search_units_test.cpp LIBS planner LABELS unit)
# The resumable check: any slicing gives check_route()'s result, each step within its budget.
uav_add_gtest(NAME planner_check_session_test SOURCES check_session_test.cpp LIBS planner LABELS unit)
# Planner behaviour: statuses, determinism, time slicing, replanning, world updates.
uav_add_gtest(NAME planner_plan_test SOURCES plan_test.cpp LIBS planner LABELS unit)
# Zero heap in plan and replan, with negative controls in the same binary.
uav_add_gtest(NAME planner_alloc_test SOURCES alloc_test.cpp LIBS planner uav_alloc_probe LABELS unit)
# The issue's figure: seeds 1..100, N = 300, both UAVs, in-process.
uav_add_gtest(NAME planner_sweep_test SOURCES sweep_test.cpp LIBS planner LABELS unit sim TIMEOUT 600)
# uav_tools_common and uav-plan are defined later (tools/); names resolve at
# generate time.
if(NOT CMAKE_CROSSCOMPILING)
  # Scenario loader (tools/config) and the limits adapter (firmware header).
  uav_add_gtest(NAME planner_scenario_test SOURCES scenario_test.cpp LIBS uav_tools_common LABELS unit)
  # The whole scenario family (seed 1) against the reference solver's table.
  uav_add_gtest(NAME planner_family_test SOURCES family_test.cpp LIBS uav_tools_common LABELS unit TIMEOUT 600)
  target_include_directories(planner_family_test PRIVATE ${PLANNER_TEST_SUPPORT})
  # uav-plan plan / sweep end to end (spawns <build>/bin/uav-plan).
  uav_add_gtest(NAME planner_cli_test SOURCES cli_test.cpp LIBS planner uav_cli_runner LABELS unit)
  add_dependencies(planner_cli_test uav-plan)
endif()
foreach(t planner_search_units_test planner_sampler_test planner_world_test planner_clearance_test planner_checker_test
          planner_check_session_test
          planner_plan_test planner_alloc_test planner_sweep_test)
  target_include_directories(${t} PRIVATE ${PLANNER_TEST_SUPPORT})
endforeach()
if(NOT CMAKE_CROSSCOMPILING)
  target_include_directories(planner_scenario_test PRIVATE ${PLANNER_TEST_SUPPORT})
  target_include_directories(planner_cli_test PRIVATE ${PLANNER_TEST_SUPPORT})
endif()
# Issue 12: inputs outside planner/supported_ranges.hpp are named statuses,
# inputs inside them never overrun a capacity (D1, the connection grid).
uav_add_gtest(NAME planner_robustness_test SOURCES robustness_test.cpp LIBS planner LABELS unit)
target_include_directories(planner_robustness_test PRIVATE ${PLANNER_TEST_SUPPORT})
