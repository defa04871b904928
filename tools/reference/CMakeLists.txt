# The offline reference solver (issue 10, item 2): host only, never linked into
# flight code. It uses the project's plain data types, the scenario loader and
# the independent route checker, and nothing of the onboard planner's search.
find_package(Threads REQUIRED)

file(GLOB UAV_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(uav_reference STATIC ${UAV_REFERENCE_SOURCES})
target_include_directories(uav_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(uav_reference PUBLIC uav_tools_common uav_eigen)
uav_host_target(uav_reference)

add_executable(uav-ref ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(uav-ref PRIVATE uav_reference Threads::Threads)
uav_host_target(uav-ref)

if(UAV_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
