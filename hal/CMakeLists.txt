# hal: CAN frame type, port interface, clocks, CRCs and bit packing, the
# native bus protocol (table, codec, route transfer) and candump text formats
# (hal_core, flight code); the Linux SocketCAN backend and monotonic clock
# (hal_linux, flight code); the DBC/Markdown renderer of the protocol table
# (hal_dbc, host only).
file(GLOB HAL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/*.cpp)
add_library(hal_core STATIC ${HAL_CORE_SOURCES})
target_include_directories(hal_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(hal_core PRIVATE detmath)
uav_flight_target(hal_core)

if(NOT CMAKE_CROSSCOMPILING)
  file(GLOB HAL_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/host/*.cpp)
  add_library(hal_dbc STATIC ${HAL_HOST_SOURCES})
  target_link_libraries(hal_dbc PUBLIC hal_core)
  uav_host_target(hal_dbc)
endif()

if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND NOT CMAKE_CROSSCOMPILING)
  file(GLOB HAL_LINUX_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/linux/*.cpp)
  if(HAL_LINUX_SOURCES)
    add_library(hal_linux STATIC ${HAL_LINUX_SOURCES})
    target_link_libraries(hal_linux PUBLIC hal_core)
    uav_flight_target(hal_linux)
  endif()
  if(UAV_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endif()
