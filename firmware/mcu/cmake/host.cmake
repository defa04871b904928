# Host side of the Cortex-M7 build: the host twin of the harness, the
# insn_window QEMU plugin, the cross build (ExternalProject) and the `mcu`
# ctests. Included from firmware/mcu/CMakeLists.txt when not cross compiling.

# Host twin of the flight image: the same harness, printing to stdout.
add_executable(uav_mcu_harness_host ${UAV_MCU_DIR}/main/host_main.cpp ${UAV_MCU_DIR}/main/host_marks.cpp)
uav_host_target(uav_mcu_harness_host)
target_link_libraries(uav_mcu_harness_host PRIVATE uav_mcu_harness)
# ... and of the application image.
add_executable(uav_mcu_app_harness_host ${UAV_MCU_DIR}/main/app_host_main.cpp ${UAV_MCU_DIR}/main/host_marks.cpp)
uav_host_target(uav_mcu_app_harness_host)
target_link_libraries(uav_mcu_app_harness_host PRIVATE uav_mcu_app_harness)

# Unit test of the harness's own text formatting (hex doubles against glibc %a).
if(UAV_BUILD_TESTS)
  uav_add_gtest(NAME mcu_text_out_test SOURCES ${UAV_MCU_DIR}/tests/text_out_test.cpp
                LIBS uav_mcu_harness LABELS unit)
endif()

if(NOT UAV_BUILD_MCU)
  message(STATUS "MCU: UAV_BUILD_MCU=OFF: no Cortex-M7 cross build, no `mcu` tests")
  return()
endif()

find_program(UAV_ARM_GXX arm-none-eabi-g++)
find_program(UAV_ARM_NM arm-none-eabi-nm)
find_program(UAV_ARM_SIZE arm-none-eabi-size)
find_program(UAV_QEMU_ARM qemu-system-arm)
set(UAV_MCU_MISSING "")
foreach(pair UAV_ARM_GXX:arm-none-eabi-g++ UAV_ARM_NM:arm-none-eabi-nm UAV_ARM_SIZE:arm-none-eabi-size
             UAV_QEMU_ARM:qemu-system-arm)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 var)
  list(GET pair 1 program)
  if(NOT ${var})
    list(APPEND UAV_MCU_MISSING ${program})
  endif()
endforeach()

set(UAV_MCU_TESTS mcu_flight_qemu_run mcu_host_qemu_identical mcu_no_allocator_symbols
    mcu_alloc_negative_control_link_fails mcu_ram_limit_link_fails mcu_sbrk_net mcu_fault_exit
    mcu_memory_budget mcu_insn_budget
    mcu_app_qemu_run mcu_app_host_qemu_identical mcu_app_memory_budget mcu_app_insn_budget)

if(UAV_MCU_MISSING)
  # Never silently: every mcu test is registered and reports the skip.
  string(REPLACE ";" ", " _missing "${UAV_MCU_MISSING}")
  message(STATUS "MCU: not found: ${_missing}; the `mcu` tests will be skipped "
                 "(apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm)")
  foreach(t ${UAV_MCU_TESTS})
    # A skip, or a failure where UAV_REQUIRE_MCU=1 (CI).
    add_test(NAME ${t} COMMAND bash ${CMAKE_SOURCE_DIR}/tests/support/skip_or_fail.sh UAV_REQUIRE_MCU
             "Cortex-M7 tools not found (${_missing}) at configure time")
    set_tests_properties(${t} PROPERTIES LABELS mcu SKIP_RETURN_CODE 77)
  endforeach()
  return()
endif()

# ---- the cross build ----------------------------------------------------
include(ExternalProject)
set(UAV_MCU_BINARY_DIR ${CMAKE_BINARY_DIR}/mcu)
set(UAV_MCU_IMAGES ${UAV_MCU_BINARY_DIR}/images)
# Pinned optimisation for the target (independent of the host build type):
# the instruction budgets in tests/timing/budgets.txt are for this level.
set(UAV_MCU_OPT_FLAGS "-O2 -g -DNDEBUG" CACHE STRING "Optimisation flags of the Cortex-M7 build")
ExternalProject_Add(uav_mcu_cross
  SOURCE_DIR ${CMAKE_SOURCE_DIR}
  BINARY_DIR ${UAV_MCU_BINARY_DIR}
  CMAKE_CACHE_ARGS
    -DCMAKE_TOOLCHAIN_FILE:FILEPATH=${CMAKE_SOURCE_DIR}/cmake/arm-none-eabi-cm7.cmake
    -DCMAKE_BUILD_TYPE:STRING=Release
    -DCMAKE_C_FLAGS_RELEASE:STRING=${UAV_MCU_OPT_FLAGS}
    -DCMAKE_CXX_FLAGS_RELEASE:STRING=${UAV_MCU_OPT_FLAGS}
    -DUAV_BUILD_TESTS:BOOL=OFF -DUAV_BUILD_BENCH:BOOL=OFF -DUAV_BUILD_HIL:BOOL=OFF
    -DUAV_SANITIZE:BOOL=OFF
  # Its own make, serial (MAKEFLAGS unset: the parent's jobserver is not
  # passed through a `cmake --build`, which would only warn about it).
  BUILD_COMMAND ${CMAKE_COMMAND} -E env --unset=MAKEFLAGS
                ${CMAKE_COMMAND} --build ${UAV_MCU_BINARY_DIR} --target uav_mcu_images
  INSTALL_COMMAND ""
  BUILD_ALWAYS TRUE
  # The images are checked by ctest, not installed.
  BUILD_BYPRODUCTS ${UAV_MCU_IMAGES}/uav_mcu_flight.elf ${UAV_MCU_IMAGES}/uav_mcu_app.elf
                   ${UAV_MCU_IMAGES}/uav_mcu_sbrk_net.elf ${UAV_MCU_IMAGES}/uav_mcu_fault.elf)

# insn_window QEMU plugin (host shared object, C).
add_library(uav_insn_window MODULE ${UAV_MCU_DIR}/plugin/insn_window.c)
target_compile_options(uav_insn_window PRIVATE -Wall -Wextra -Werror -Wconversion -fvisibility=hidden)
set_target_properties(uav_insn_window PROPERTIES PREFIX lib OUTPUT_NAME insn_window
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# ---- tests (label mcu) ------------------------------------------------
set(S ${UAV_MCU_DIR}/scripts)
set(FLIGHT ${UAV_MCU_IMAGES}/uav_mcu_flight.elf)
set(APP_IMAGE ${UAV_MCU_IMAGES}/uav_mcu_app.elf)
set(QEMU_ARGS --qemu ${UAV_QEMU_ARM} --timeout 120)

add_test(NAME mcu_flight_qemu_run
  COMMAND bash ${S}/qemu_run.sh ${QEMU_ARGS} --image ${FLIGHT} --expect-status 0 --expect-output "^harness: ok")
add_test(NAME mcu_host_qemu_identical
  COMMAND bash ${S}/compare_host_qemu.sh ${QEMU_ARGS} --image ${FLIGHT} --host $<TARGET_FILE:uav_mcu_harness_host>)
add_test(NAME mcu_no_allocator_symbols
  COMMAND bash ${S}/check_no_alloc.sh --nm ${UAV_ARM_NM} --symbols ${UAV_MCU_DIR}/alloc_symbols.txt
          --image ${FLIGHT} --image ${APP_IMAGE} --image ${UAV_MCU_IMAGES}/uav_mcu_fault.elf
          --lib ${UAV_MCU_BINARY_DIR}/lib/libhal_core.a --lib ${UAV_MCU_BINARY_DIR}/lib/libperf_model.a
          --lib ${UAV_MCU_BINARY_DIR}/lib/libengine_monitor.a
          --lib ${UAV_MCU_BINARY_DIR}/lib/libplanner.a --lib ${UAV_MCU_BINARY_DIR}/lib/libfirmware_core.a
          --lib ${UAV_MCU_BINARY_DIR}/lib/libuav_workload.a --lib ${UAV_MCU_BINARY_DIR}/lib/libuav_app_workload.a
          --lib ${UAV_MCU_BINARY_DIR}/lib/libuav_mcu_harness.a --lib ${UAV_MCU_BINARY_DIR}/lib/libuav_mcu_app_harness.a
          --control ${UAV_MCU_IMAGES}/uav_mcu_sbrk_net.elf)
add_test(NAME mcu_alloc_negative_control_link_fails
  COMMAND bash ${S}/expect_link_failure.sh --expect "undefined reference to `__wrap_"
          -- ${CMAKE_COMMAND} --build ${UAV_MCU_BINARY_DIR} --target uav_mcu_alloc_negative)
add_test(NAME mcu_ram_limit_link_fails
  COMMAND bash ${S}/expect_link_failure.sh --expect "RAM budget exceeded"
          -- ${CMAKE_COMMAND} --build ${UAV_MCU_BINARY_DIR} --target uav_mcu_ram_limit_negative)
add_test(NAME mcu_sbrk_net
  COMMAND bash ${S}/qemu_run.sh ${QEMU_ARGS} --image ${UAV_MCU_IMAGES}/uav_mcu_sbrk_net.elf
          --expect-status 101 --expect-output "^board: heap request refused")
add_test(NAME mcu_fault_exit
  COMMAND bash ${S}/qemu_run.sh ${QEMU_ARGS} --image ${UAV_MCU_IMAGES}/uav_mcu_fault.elf
          --expect-status 124 --expect-output "^fault: UsageFault .*cfsr=0x02000000")
add_test(NAME mcu_memory_budget
  COMMAND bash ${S}/check_mcu_memory.sh --nm ${UAV_ARM_NM} --size ${UAV_ARM_SIZE} --image ${FLIGHT}
          --budgets ${UAV_MCU_BUDGETS})
add_test(NAME mcu_insn_budget
  COMMAND bash ${S}/check_mcu_insns.sh ${QEMU_ARGS} --nm ${UAV_ARM_NM} --image ${FLIGHT}
          --plugin $<TARGET_FILE:uav_insn_window> --budgets ${UAV_MCU_BUDGETS})
# The application image: firmware::App on the scripted bus.
add_test(NAME mcu_app_qemu_run
  COMMAND bash ${S}/qemu_run.sh ${QEMU_ARGS} --image ${APP_IMAGE} --expect-status 0 --expect-output "^harness: ok")
add_test(NAME mcu_app_host_qemu_identical
  COMMAND bash ${S}/compare_host_qemu.sh ${QEMU_ARGS} --image ${APP_IMAGE} --host $<TARGET_FILE:uav_mcu_app_harness_host>)
add_test(NAME mcu_app_memory_budget
  COMMAND bash ${S}/check_mcu_memory.sh --nm ${UAV_ARM_NM} --size ${UAV_ARM_SIZE} --image ${APP_IMAGE}
          --budgets ${UAV_MCU_BUDGETS} --prefix mcu.app)
add_test(NAME mcu_app_insn_budget
  COMMAND bash ${S}/check_mcu_insns.sh ${QEMU_ARGS} --nm ${UAV_ARM_NM} --image ${APP_IMAGE}
          --plugin $<TARGET_FILE:uav_insn_window> --budgets ${UAV_MCU_BUDGETS})
set_tests_properties(${UAV_MCU_TESTS} PROPERTIES LABELS mcu SKIP_RETURN_CODE 77 TIMEOUT 300)
# The link-failure tests drive the cross build; keep them apart from each other.
set_tests_properties(mcu_alloc_negative_control_link_fails mcu_ram_limit_link_fails PROPERTIES RUN_SERIAL TRUE)
