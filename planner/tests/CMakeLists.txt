# Planner tests. Every route a test obtains from the planner is run through
# the independent route checker (test_support.hpp: expect_checked_route).
set(PLANNER_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR})

# Test <t> is <t>_test.cpp built as planner_<t>_test, linked to the planner
# alone and with the support headers (test_support.hpp):
#  sampler, world: generators; world; limits (exp/sin/cos/tan against libm: detmath_test).
#  clearance: certified segment clearance against dense sampling; no-fly chord geometry.
#  checker: route checker against the seed's published climb angles and hand-built violations.
#  search_units: the search's units against independent oracles (turn bound vs
#    random polylines and a brute-force scan, terrain bounds vs dense sampling,
#    label store vs std containers, lattice bins and turn fan).
#  check_session: the resumable check: any slicing gives check_route()'s result, each step within its budget.
#  plan: planner behaviour: statuses, determinism, time slicing, replanning, world updates.
#  robustness: issue 12: inputs outside planner/supported_ranges.hpp are named
#    statuses, inputs inside them never overrun a capacity (D1, the connection grid).
foreach(t sampler world clearance checker search_units check_session plan robustness)
  uav_add_gtest(NAME planner_${t}_test SOURCES ${t}_test.cpp LIBS planner LABELS unit)
  target_include_directories(planner_${t}_test PRIVATE ${PLANNER_TEST_SUPPORT})
endforeach()
# Zero heap in plan and replan, with negative controls in the same binary.
uav_add_gtest(NAME planner_alloc_test SOURCES alloc_test.cpp LIBS planner uav_alloc_probe LABELS unit)
# The issue's figure: seeds 1..100, N = 300, both UAVs, in-process.
uav_add_gtest(NAME planner_sweep_test SOURCES sweep_test.cpp LIBS planner LABELS unit sim TIMEOUT 600)
# uav_tools_common and uav-plan are defined later (tools/); names resolve at
# generate time.
set(planner_other_tests planner_alloc_test planner_sweep_test)
if(NOT CMAKE_CROSSCOMPILING)
  # Scenario loader (tools/config) and the limits adapter (firmware header).
  uav_add_gtest(NAME planner_scenario_test SOURCES scenario_test.cpp LIBS uav_tools_common LABELS unit)
  # The whole scenario family (seed 1) against the reference solver's table.
  uav_add_gtest(NAME planner_family_test SOURCES family_test.cpp LIBS uav_tools_common LABELS unit TIMEOUT 600)
  # uav-plan plan / sweep end to end (spawns <build>/bin/uav-plan).
  uav_add_gtest(NAME planner_cli_test SOURCES cli_test.cpp LIBS planner uav_cli_runner LABELS unit)
  add_dependencies(planner_cli_test uav-plan)
  list(APPEND planner_other_tests planner_scenario_test planner_family_test planner_cli_test)
endif()
foreach(t IN LISTS planner_other_tests)
  target_include_directories(${t} PRIVATE ${PLANNER_TEST_SUPPORT})
endforeach()
