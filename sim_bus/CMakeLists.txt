# sim_bus: in-process virtual bus, truth models, aircraft and guidance, the
# simulated autopilot, faults, candump logs (library sim_bus: hal
# only), and the loaders that read the project's TOML files into it (library
# sim_bus_config: + uavcfg from tools/, + perf_model's profile struct).
# Host-only: exceptions and heap at init; the per-step loop does not allocate.
if(CMAKE_CROSSCOMPILING OR UAV_FUZZ)  # the fuzz build (fuzz/) needs no simulator
  return()
endif()
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sim_bus STATIC ${SIM_SOURCES})
target_include_directories(sim_bus PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sim_bus PUBLIC hal_core planner)
uav_host_target(sim_bus)

# Separate library so that tools/ (uav_tools_common links sim_bus) and sim_bus
# do not depend on each other in a cycle.
file(GLOB SIM_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/src/*.cpp)
if(SIM_CONFIG_SOURCES AND TARGET perf_model)
  add_library(sim_bus_config STATIC ${SIM_CONFIG_SOURCES})
  target_include_directories(sim_bus_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/config/include)
  target_link_libraries(sim_bus_config PUBLIC sim_bus uav_tools_common perf_model)
  uav_host_target(sim_bus_config)
endif()

# The lockstep runner, mission reports, replay and the flyability study
# (library sim_runner: the onboard application + the simulator in one
# process; + firmware_setup for the App's configuration, exactly as
# uav-planner builds it). Used by uav-sim, the tests and the benchmark.
file(GLOB SIM_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runner/src/*.cpp)
if(SIM_RUNNER_SOURCES AND TARGET sim_bus_config AND TARGET firmware_setup)
  add_library(sim_runner STATIC ${SIM_RUNNER_SOURCES})
  target_include_directories(sim_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/runner/include)
  target_link_libraries(sim_runner PUBLIC sim_bus_config firmware_setup uav_tools_common)
  uav_host_target(sim_runner)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
if(UAV_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
