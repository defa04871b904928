# detmath: the deterministic math library of the flight code (exp, log, pow,
# asin, sin, cos, tan, atan2, finite, pi, the band lookup). Flight code; the
# bottom of the component DAG: it depends on nothing (docs/ARCHITECTURE.md).
add_library(detmath STATIC ${CMAKE_CURRENT_SOURCE_DIR}/src/detmath.cpp)
target_include_directories(detmath PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
uav_flight_target(detmath)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tests)
endif()
