# Host tools: config loading (TOML), command-line parsing, pictures, exports,
# and the uav-plan executable. Never linked into flight code images.
if(CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# Command-line parsing and output files (uavcli), shared by every executable;
# no dependency on the rest of tools/ (gen_dbc links only this).
file(GLOB UAV_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/src/*.cpp)
add_library(uav_cli STATIC ${UAV_CLI_SOURCES})
target_include_directories(uav_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli/include)
uav_host_target(uav_cli)

# The configuration loader (uav_config): TOML profiles and scenarios into the
# flight code's structures (Profile, AppConfig inputs), the scenario's geodetic
# origin and the JSON writer for a process summary. The one part of tools/ the
# flight process uav-planner may link (firmware_setup); it depends on flight
# code and toml++ only, never on render, the rest of export or sim_bus
# (uav_check_flight_layering() in cmake/UavLayering.cmake fails the
# configuration otherwise).
file(GLOB UAV_CONFIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/config/src/*.cpp)
list(APPEND UAV_CONFIG_SOURCES
     ${CMAKE_CURRENT_SOURCE_DIR}/export/src/geodetic.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/export/src/origin_config.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/export/src/json_writer.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/export/src/format.cpp)
add_library(uav_config STATIC ${UAV_CONFIG_SOURCES})
target_include_directories(uav_config PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/config/include ${CMAKE_CURRENT_SOURCE_DIR}/export/include)
target_link_libraries(uav_config PUBLIC PkgConfig::TOMLPP perf_model engine_monitor planner hal_core firmware_core)
uav_host_target(uav_config)

# Pictures and exports for the host tools (and everything uav-plan needs).
file(GLOB TOOLS_COMMON_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/render/src/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/export/src/*.cpp)
list(REMOVE_ITEM TOOLS_COMMON_SOURCES ${UAV_CONFIG_SOURCES})
add_library(uav_tools_common STATIC ${TOOLS_COMMON_SOURCES})
target_include_directories(uav_tools_common PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/render/include ${CMAKE_CURRENT_SOURCE_DIR}/export/include)
target_link_libraries(uav_tools_common PUBLIC uav_cli uav_config PkgConfig::TOMLPP perf_model engine_monitor planner hal_core firmware_core)
if(TARGET sim_bus)
  target_link_libraries(uav_tools_common PUBLIC sim_bus)
endif()
uav_host_target(uav_tools_common)

file(GLOB UAV_PLAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/uav_plan/*.cpp)
add_executable(uav-plan ${UAV_PLAN_SOURCES})
target_link_libraries(uav-plan PRIVATE uav_tools_common)
uav_host_target(uav-plan)

if(UAV_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()

# Offline reference solver (uav-ref).
add_subdirectory(reference)

# Native bus DBC/Markdown generator (owned by hal; does not use uav_tools_common).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gen_dbc/CMakeLists.txt)
  add_subdirectory(gen_dbc)
endif()
