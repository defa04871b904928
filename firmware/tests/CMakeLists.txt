# firmware tests. `unit`: pieces without a bus and the uav-planner command
# line; `sim`: the application in lockstep on the in-process bus (sim_bus
# VirtualBus) against a scripted peer (support/peer.*).
add_library(firmware_test_support STATIC support/peer.cpp)
target_include_directories(firmware_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(firmware_test_support PUBLIC firmware_setup sim_bus)
uav_host_target(firmware_test_support)

uav_add_gtest(NAME firmware_unit_test SOURCES unit_test.cpp escape_hold_test.cpp LIBS firmware_core LABELS unit)
# Engine-out detection: debounce, one indication, spurious episodes, partial loss, stale inputs, restart.
uav_add_gtest(NAME firmware_engine_out_test SOURCES engine_out_test.cpp LIBS firmware_core LABELS unit)
# Both build an AppConfig from the seed's UAV1 profile (support/seed_profile.hpp).
target_include_directories(firmware_unit_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_include_directories(firmware_engine_out_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
# The Linux process's log sink (firmware/linux/stderr_log.cpp) on a pipe.
uav_add_gtest(NAME firmware_stderr_log_test SOURCES stderr_log_test.cpp LIBS firmware_setup LABELS unit)
uav_add_gtest(NAME firmware_lockstep_test SOURCES lockstep_test.cpp LIBS firmware_test_support LABELS sim)
uav_add_gtest(NAME firmware_fault_test SOURCES fault_test.cpp LIBS firmware_test_support LABELS sim)
uav_add_gtest(NAME firmware_decision_test SOURCES decision_test.cpp LIBS firmware_test_support LABELS sim)
uav_add_gtest(NAME firmware_transfer_test SOURCES transfer_test.cpp LIBS firmware_test_support LABELS sim)
# The climb transition (lead-in to the climb speed) against the engine model's theta_max and hand-made routes.
uav_add_gtest(NAME firmware_climb_transition_test SOURCES climb_transition_test.cpp LIBS firmware_test_support LABELS unit)
# The App's limits adapter against the tests' own copy of its mapping (support/expect.hpp).
uav_add_gtest(NAME firmware_limits_adapter_test SOURCES limits_adapter_test.cpp LIBS firmware_test_support LABELS unit)
uav_add_gtest(NAME firmware_alloc_test SOURCES alloc_test.cpp LIBS firmware_test_support uav_alloc_probe LABELS sim)
if(TARGET uav-planner)
  uav_add_gtest(NAME firmware_cli_test SOURCES cli_test.cpp LIBS uav_cli_runner LABELS unit)
  add_dependencies(firmware_cli_test uav-planner)
endif()

# uav-planner on a real vcan (QEMU VM or a host with vcan; docs/vcan-vm.md):
# DEGRADED without telemetry, heartbeats and limits decoded on the host by
# canmatrix with the project's DBC, clean stop on SIGTERM, and the missing /
# down interface errors.
if(UAV_BUILD_HIL AND TARGET uav-planner AND CMAKE_HOST_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  include(${CMAKE_SOURCE_DIR}/tools/vcan-vm/UavHil.cmake)
  uav_add_hil_test(NAME firmware_hil_smoke
    GUEST hil/planner_smoke.sh
    BINS uav-planner
    FILES ${CMAKE_SOURCE_DIR}/profiles/uav1.toml=profiles/uav1.toml
          ${CMAKE_SOURCE_DIR}/scenarios/paper-uav1.toml=scenarios/paper-uav1.toml
    VCANS vcan0
    HOST_CHECK hil/check_planner_smoke.py HOST_CHECK_ARGS ${CMAKE_SOURCE_DIR}
    VM_TIMEOUT 90)
endif()

# Wall-time figures for docs/firmware.md (an executable, not a test).
add_executable(firmware_step_bench step_bench.cpp)
uav_host_target(firmware_step_bench)
target_link_libraries(firmware_step_bench PRIVATE firmware_test_support)
set_target_properties(firmware_step_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
