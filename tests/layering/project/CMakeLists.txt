# A small project for the negative test of uav_check_flight_layering()
# (cmake/UavLayering.cmake): the same layout as the repository (flight code,
# tools/ with an allowed configuration loader, sim_bus/), no compiler needed.
#   -DUAV_LAYERING_CASE=good        flight -> config loader -> flight: passes
#   -DUAV_LAYERING_CASE=tools       flight lib -> a tools/ library: must fail
#   -DUAV_LAYERING_CASE=sim         flight exe -> sim_bus through a PRIVATE
#                                   link of a static flight library: must fail
#   -DUAV_LAYERING_CASE=via_allowed the allowed loader links sim_bus: must fail
#   -DUAV_LAYERING_CASE=model_hal   the model library links hal (the second
#                                   rule, RULE/WHAT wording): must fail
cmake_minimum_required(VERSION 3.20)
project(uav_layering_check NONE)
include(${UAV_REPO_DIR}/cmake/UavLayering.cmake)

add_subdirectory(flight)
add_subdirectory(hal)
add_subdirectory(sim_bus)
add_subdirectory(tools)

if(UAV_LAYERING_CASE STREQUAL "tools")
  target_link_libraries(flight_core INTERFACE tools_render)
elseif(UAV_LAYERING_CASE STREQUAL "via_allowed")
  target_link_libraries(tools_config INTERFACE sim_truth)
elseif(UAV_LAYERING_CASE STREQUAL "model_hal")
  target_link_libraries(flight_model INTERFACE hal_bus)
elseif(NOT UAV_LAYERING_CASE MATCHES "^(good|sim)$")
  message(FATAL_ERROR "unknown UAV_LAYERING_CASE '${UAV_LAYERING_CASE}'")
endif()

uav_check_flight_layering(FLIGHT flight_core flight_process
  FORBIDDEN ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/sim_bus
  ALLOWED tools_config)
uav_check_flight_layering(FLIGHT flight_model
  FORBIDDEN ${CMAKE_SOURCE_DIR}/hal ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/sim_bus
  RULE "the model links no hal" WHAT "a component above the model")
