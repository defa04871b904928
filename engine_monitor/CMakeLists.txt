# engine_monitor: atmosphere, lapse (8), performance formulas (3)-(33),
# FlightLimits; telemetry decoding, validation and staleness. Flight code.
file(GLOB EM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(engine_monitor STATIC ${EM_SOURCES})
target_include_directories(engine_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(engine_monitor PUBLIC hal_core detmath)
uav_flight_target(engine_monitor)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tests)
endif()
