# glide: the engine-out glide planner (footprint, site choice, route to the
# approach gate, off-field choice). Flight code; depends on the planner's
# world model only.
file(GLOB GLIDE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(glide STATIC ${GLIDE_SOURCES})
target_include_directories(glide PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(glide PUBLIC planner)
uav_flight_target(glide)

if(UAV_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
