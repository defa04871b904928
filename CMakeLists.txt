# Onboard engine-aware 3-D route planner for fixed-wing piston-engine UAVs.
# Flight code (hal core, perf_model, engine_monitor, planner, glide, firmware loop) is built with
# -fno-exceptions -fno-rtti and never allocates after init; host tools and tests
# may use exceptions and the heap.
cmake_minimum_required(VERSION 3.20)
project(uav_route_planner VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAV_SANITIZE "Build host code with AddressSanitizer and UBSan" OFF)
option(UAV_BUILD_TESTS "Build the test suite" ON)
option(UAV_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(UAV_BUILD_MCU "Configure the Cortex-M7 cross build and its QEMU tests (needs arm-none-eabi-gcc)" ON)
option(UAV_BUILD_HIL "Register the vcan hardware-in-the-loop tests (QEMU VM)" ON)
option(UAV_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; everything built with ASan + UBSan)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(UavCommon)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(UAV_BUILD_TESTS)
  enable_testing()
  # The Cortex-M7 cross build has no GTest; its images are tested from the host build.
  if(NOT CMAKE_CROSSCOMPILING)
    find_package(GTest REQUIRED)
  endif()
endif()

# Flight components (also cross-built for the MCU, see firmware/mcu).
add_subdirectory(base)
add_subdirectory(detmath)
add_subdirectory(hal)
add_subdirectory(perf_model)
add_subdirectory(engine_monitor)
add_subdirectory(planner)
add_subdirectory(glide)
add_subdirectory(firmware)
# Host-only components.
add_subdirectory(sim_bus)
add_subdirectory(tools)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tests)
endif()
if(UAV_FUZZ AND NOT CMAKE_CROSSCOMPILING)
  enable_testing()
  add_subdirectory(fuzz)
endif()
if(UAV_BUILD_BENCH AND NOT CMAKE_CROSSCOMPILING)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Layering (docs/ARCHITECTURE.md): no flight target links tools/ or sim_bus/,
# except tools/' configuration loader and command-line parser, which the
# flight process uav-planner needs at init. Fails the configuration otherwise.
get_property(UAV_FLIGHT_TARGETS GLOBAL PROPERTY UAV_FLIGHT_TARGETS)
uav_check_flight_layering(
  FLIGHT ${UAV_FLIGHT_TARGETS} firmware_setup firmware_loop uav-planner
  FORBIDDEN ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/sim_bus
  ALLOWED uav_config uav_cli)
# The performance model is pure functions of a profile and a flight condition:
# it links detmath and uav_base only, never hal (telemetry, in engine_monitor,
# feeds it) nor a component above it.
uav_check_flight_layering(
  FLIGHT perf_model
  FORBIDDEN ${CMAKE_SOURCE_DIR}/hal ${CMAKE_SOURCE_DIR}/engine_monitor ${CMAKE_SOURCE_DIR}/planner
            ${CMAKE_SOURCE_DIR}/glide ${CMAKE_SOURCE_DIR}/firmware ${CMAKE_SOURCE_DIR}/tools
            ${CMAKE_SOURCE_DIR}/sim_bus
  RULE "perf_model links detmath and uav_base only (docs/ARCHITECTURE.md)"
  WHAT "a component above the model")
