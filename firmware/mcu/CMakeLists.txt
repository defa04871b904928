# Cortex-M7 build of the flight core (hal_core, perf_model, engine_monitor, planner,
# firmware_core) and its QEMU mps2-an500 test images, plus the host side that
# drives it.
#
# This file is read twice:
#  - in the host build (not cross compiling): builds the host twin of the
#    harness and the insn_window QEMU plugin, runs the cross build as an
#    ExternalProject into <build>/mcu, and registers the `mcu` ctests;
#  - in that cross build (CMAKE_CROSSCOMPILING, cmake/arm-none-eabi-cm7.cmake):
#    builds the images (target uav_mcu_images).
# docs/timing.md describes the images, the tests and how to rerun each.

set(UAV_MCU_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(UAV_MCU_BUDGETS ${CMAKE_SOURCE_DIR}/tests/timing/budgets.txt)

# Allocator symbols (one list for the --wrap flags and the nm checks).
file(STRINGS ${UAV_MCU_DIR}/alloc_symbols.txt _uav_alloc_lines REGEX "^[A-Za-z_]")
set(UAV_MCU_ALLOC_SYMBOLS ${_uav_alloc_lines})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${UAV_MCU_DIR}/alloc_symbols.txt)

# The measured workloads (extern "C" entries, also timed by callgrind in
# tests/timing) and the harness that prints their results: flight code, the
# same source in both builds, so host and target print the same text.
file(GLOB UAV_WORKLOAD_SOURCES CONFIGURE_DEPENDS ${UAV_MCU_DIR}/workload/*.cpp)
add_library(uav_workload STATIC ${UAV_WORKLOAD_SOURCES})
target_include_directories(uav_workload PUBLIC ${UAV_MCU_DIR}/workload)
target_link_libraries(uav_workload PUBLIC hal_core perf_model engine_monitor planner)
uav_flight_target(uav_workload)

# The application workloads (firmware::App on a scripted bus, the telemetry
# receive path): measured like the flight-core workloads, in their own image.
file(GLOB UAV_APP_WORKLOAD_SOURCES CONFIGURE_DEPENDS ${UAV_MCU_DIR}/app_workload/*.cpp)
add_library(uav_app_workload STATIC ${UAV_APP_WORKLOAD_SOURCES})
target_include_directories(uav_app_workload PUBLIC ${UAV_MCU_DIR}/app_workload)
target_link_libraries(uav_app_workload PUBLIC uav_workload firmware_core)
uav_flight_target(uav_app_workload)

file(GLOB UAV_MCU_HARNESS_SOURCES CONFIGURE_DEPENDS ${UAV_MCU_DIR}/harness/*.cpp)
add_library(uav_mcu_harness STATIC ${UAV_MCU_HARNESS_SOURCES})
target_include_directories(uav_mcu_harness PUBLIC ${UAV_MCU_DIR}/harness)
target_link_libraries(uav_mcu_harness PUBLIC uav_workload)
uav_flight_target(uav_mcu_harness)

# The application harness (app_harness/): the application workloads, checked
# and printed like the flight-core harness.
add_library(uav_mcu_app_harness STATIC ${UAV_MCU_DIR}/app_harness/app_harness.cpp)
target_include_directories(uav_mcu_app_harness PUBLIC ${UAV_MCU_DIR}/app_harness)
target_link_libraries(uav_mcu_app_harness PUBLIC uav_mcu_harness uav_app_workload)
uav_flight_target(uav_mcu_app_harness)

if(CMAKE_CROSSCOMPILING)
  include(${UAV_MCU_DIR}/cmake/cross.cmake)
else()
  include(${UAV_MCU_DIR}/cmake/host.cmake)
endif()
