# base: header-only primitives shared by every flight component
# (uav::FixedVector). Flight code; depends on nothing; no sources to build.
add_library(uav_base INTERFACE)
target_include_directories(uav_base INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
uav_mark_flight_target(uav_base)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(tests)
endif()
