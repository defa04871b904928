# planner: world model, limits, fixed-capacity roadmap, edge-state search,
# refinement, route checker. Flight code; depends only on base (uav::FixedVector; its
# 3-D vector is planner::Vec3, not Eigen: docs/ARCHITECTURE.md).
file(GLOB PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(planner STATIC ${PLANNER_SOURCES})
target_include_directories(planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(planner PUBLIC uav_base)
uav_flight_target(planner)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
