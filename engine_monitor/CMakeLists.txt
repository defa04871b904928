# engine_monitor: telemetry: the J1939, DroneCAN and native decoders, the
# telemetry monitor (validation, staleness, degraded flag) and the hand-off
# to the performance model (perf_model) with its fallback. Flight code.
file(GLOB EM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(engine_monitor STATIC ${EM_SOURCES})
target_include_directories(engine_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engine_monitor PUBLIC hal_core perf_model detmath)
uav_flight_target(engine_monitor)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tests)
endif()
