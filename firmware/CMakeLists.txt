# firmware: the onboard application (deterministic step(now)), protocol
# encoders, the Linux flight process uav-planner, and the Cortex-M7 harness.
file(GLOB FW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(firmware_core STATIC ${FW_SOURCES})
target_include_directories(firmware_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firmware_core PUBLIC hal_core perf_model engine_monitor planner glide)
uav_flight_target(firmware_core)

if(NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/linux/CMakeLists.txt)
  add_subdirectory(linux)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mcu/CMakeLists.txt)
  add_subdirectory(mcu)
endif()
if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
