# perf_model: the seed's performance model: atmosphere, lapse (8),
# performance formulas (3)-(33), Profile, FlightLimits, glide performance.
# Flight code. Pure functions of a profile and a flight condition: no bus, no
# clock, so it links no hal (telemetry, which feeds it, is engine_monitor).
file(GLOB PERF_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(perf_model STATIC ${PERF_MODEL_SOURCES})
target_include_directories(perf_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(perf_model PUBLIC detmath)
uav_flight_target(perf_model)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tests)
endif()
