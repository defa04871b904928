# Deterministic timing tests (ctest label `timing`): nothing here reads a
# clock. Three kinds (docs/timing.md):
#  - exact work counters of the seed scenario (timing_work_counters_test);
#  - host instruction budgets counted by callgrind, per workload entry
#    (timing_callgrind_<workload>), in a budget build with pinned flags;
#  - budgets.txt itself: every budget is ceil(1.10 * measured).
# The Cortex-M7 instruction counts of the same workloads are `mcu` tests
# (firmware/mcu), with their budgets in the same budgets.txt.
set(UAV_TIMING_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(UAV_TIMING_BUDGETS ${UAV_TIMING_DIR}/budgets.txt)

add_test(NAME timing_budgets_file_consistent COMMAND bash ${UAV_TIMING_DIR}/check_budgets_file.sh ${UAV_TIMING_BUDGETS})
set_tests_properties(timing_budgets_file_consistent PROPERTIES LABELS timing)

# Exact work counters and seed inputs: plain host tests, any build type
# (the counters count algorithmic work, not instructions).
uav_add_gtest(NAME timing_work_counters_test SOURCES ${UAV_TIMING_DIR}/work_counters_test.cpp
              LIBS uav_app_workload uav_alloc_probe LABELS timing)
if(TARGET firmware_setup)
  uav_add_gtest(NAME timing_seed_inputs_test SOURCES ${UAV_TIMING_DIR}/seed_inputs_test.cpp
                LIBS uav_app_workload firmware_setup LABELS unit)
endif()

# ---- callgrind budgets ---------------------------------------------------
set(UAV_TIMING_WORKLOADS plan_full replan_limits plan_family_worst compute_limits encode_frame decode_frame
    firmware_step firmware_step_plan telemetry_frame
    firmware_step_plan_crowded firmware_step_finish_crowded check_step_worst glide_plan
    firmware_step_engine_out hold_search)

if(UAV_SANITIZE)
  message(STATUS "timing: sanitizer build: callgrind budget tests not registered (valgrind and ASan do not mix)")
  return()
endif()

# Why a budget test would be skipped rather than run against budgets that
# were measured with another compiler or ISA level.
set(UAV_TIMING_SKIP "")
find_program(UAV_VALGRIND valgrind)
if(NOT UAV_VALGRIND)
  set(UAV_TIMING_SKIP "valgrind not found (apt-get install valgrind)")
elseif(NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU" OR NOT CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
       OR NOT CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set(UAV_TIMING_SKIP "budgets.txt was measured with GCC 12, this is ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
elseif(CMAKE_CXX_FLAGS MATCHES "-march|-mtune|-mavx|-msse|-mfma")
  set(UAV_TIMING_SKIP "CMAKE_CXX_FLAGS selects an ISA ('${CMAKE_CXX_FLAGS}'); budgets are for the x86-64 baseline")
endif()

# The budget build: the flight libraries and the workloads compiled again
# with pinned flags, whatever CMAKE_BUILD_TYPE is (the pinned options come
# after the build type's on the command line, so -O2 wins over -O3/-Os, and
# NDEBUG is set in Debug too). No -march: the x86-64 baseline.
set(UAV_BUDGET_FLAGS -O2 -DNDEBUG)
function(uav_budget_clone original)
  get_target_property(srcs ${original} SOURCES)
  get_target_property(dir ${original} SOURCE_DIR)
  set(abs "")
  foreach(s ${srcs})
    if(IS_ABSOLUTE ${s})
      list(APPEND abs ${s})
    else()
      list(APPEND abs ${dir}/${s})
    endif()
  endforeach()
  set(clone ${original}_budget)
  add_library(${clone} STATIC EXCLUDE_FROM_ALL ${abs})
  get_target_property(incs ${original} INTERFACE_INCLUDE_DIRECTORIES)
  if(incs)
    target_include_directories(${clone} PUBLIC ${incs})
  endif()
  get_target_property(libs ${original} LINK_LIBRARIES)
  if(NOT libs)
    set(libs "")
  endif()
  foreach(l ${libs})
    if(TARGET ${l}_budget)
      target_link_libraries(${clone} PUBLIC ${l}_budget)
    else()
      target_link_libraries(${clone} PUBLIC ${l})
    endif()
  endforeach()
  uav_flight_target(${clone})
  target_compile_options(${clone} PRIVATE ${UAV_BUDGET_FLAGS})
endfunction()
foreach(lib detmath hal_core perf_model engine_monitor planner glide uav_workload firmware_core uav_app_workload)
  uav_budget_clone(${lib})
endforeach()

add_executable(uav_timing_probe ${UAV_TIMING_DIR}/timing_probe.cpp)
uav_host_target(uav_timing_probe)
target_compile_options(uav_timing_probe PRIVATE ${UAV_BUDGET_FLAGS})
target_link_libraries(uav_timing_probe PRIVATE uav_app_workload_budget)
set_target_properties(uav_timing_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

set(PROBE $<TARGET_FILE:uav_timing_probe>)
set(RUNNER bash ${UAV_TIMING_DIR}/callgrind_budget.sh)
set(EXPECT_FAIL bash ${UAV_TIMING_DIR}/expect_runner_failure.sh)
# uav_timing_test(NAME COMMAND...): registered as is, or, when the budgets
# cannot apply here, as an explicit skip (exit 77) that says why, and fails
# instead where UAV_REQUIRE_TIMING=1 (CI).
function(uav_timing_test name)
  if(UAV_TIMING_SKIP)
    add_test(NAME ${name} COMMAND bash ${CMAKE_SOURCE_DIR}/tests/support/skip_or_fail.sh UAV_REQUIRE_TIMING
             "${UAV_TIMING_SKIP}")
  else()
    add_test(NAME ${name} COMMAND ${ARGN})
  endif()
  set_tests_properties(${name} PROPERTIES LABELS timing SKIP_RETURN_CODE 77 TIMEOUT 300)
endfunction()

foreach(w ${UAV_TIMING_WORKLOADS})
  uav_timing_test(timing_callgrind_${w}
                  ${RUNNER} --budgets ${UAV_TIMING_BUDGETS} --name ${w} --entry uavw_${w} -- ${PROBE} ${w})
endforeach()
# The runner's own negative controls: a count above the limit, and an entry
# that never runs (count 0), must both fail with the intended message.
uav_timing_test(timing_runner_rejects_over_budget
  ${EXPECT_FAIL} "FAIL: plan_full: [0-9]+ Ir exceeds the budget 1000" --
  ${RUNNER} --name plan_full --entry uavw_plan_full --limit 1000 -- ${PROBE} plan_full)
uav_timing_test(timing_runner_rejects_zero_count
  ${EXPECT_FAIL} "FAIL: renamed counted 0 Ir" --
  ${RUNNER} --name renamed --entry uavw_no_such_entry --limit 1000000000 -- ${PROBE} plan_full)
if(UAV_TIMING_SKIP)
  message(STATUS "timing: callgrind budget tests will be skipped: ${UAV_TIMING_SKIP}")
endif()
