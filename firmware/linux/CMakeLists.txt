# The Linux flight process uav-planner (host build only; firmware/CMakeLists.txt
# adds this directory when not cross compiling) and its init-time helpers.
#   firmware_setup: AppConfig from profile + scenario files (TOML, host code,
#                   through tools/' configuration loader uav_config only:
#                   no render, export or simulator code in the flight
#                   process), and the stderr log sink; tests use it too.
#   firmware_loop:  the epoll + timerfd + signalfd loop around firmware::App
#                   (flight_loop.hpp), shared by uav-planner and the loop
#                   latency benchmark (bench/firmware_loop.cpp).
#   uav-planner:    that loop on a SocketCAN port.
add_library(firmware_setup STATIC setup.cpp stderr_log.cpp)
target_include_directories(firmware_setup PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(firmware_setup PUBLIC firmware_core uav_config)
uav_host_target(firmware_setup)

add_library(firmware_loop STATIC flight_loop.cpp)
target_link_libraries(firmware_loop PUBLIC firmware_setup)
uav_host_target(firmware_loop)

if(TARGET hal_linux)
  add_executable(uav-planner main.cpp)
  target_link_libraries(uav-planner PRIVATE firmware_loop hal_linux uav_cli)
  uav_host_target(uav-planner)
else()
  message(STATUS "uav-planner not built: no SocketCAN backend (hal_linux) on this platform")
endif()
