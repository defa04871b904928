# Cross build (arm-none-eabi, Cortex-M7): the QEMU mps2-an500 images.
# Included from firmware/mcu/CMakeLists.txt when CMAKE_CROSSCOMPILING.

set(UAV_MCU_STACK_SIZE 16384 CACHE STRING "Stack reserved in every MCU image (bytes)")
set(UAV_MCU_RAM_LIMIT 524288 CACHE STRING "Link-time RAM limit: stack + .data + .bss (bytes; issue 6: 512 KiB)")
set(UAV_MCU_LD ${UAV_MCU_DIR}/ld/mps2_an500.ld)
set(UAV_MCU_IMAGE_DIR ${CMAKE_BINARY_DIR}/images)

# Startup, semihosting, syscalls, markers: plain C, linked as objects so the
# vector table and Reset_Handler are always in (no archive-member lookup).
add_library(uav_mcu_board OBJECT
  ${UAV_MCU_DIR}/board/startup.c ${UAV_MCU_DIR}/board/semihost.c
  ${UAV_MCU_DIR}/board/syscalls.c ${UAV_MCU_DIR}/board/markers.c)
target_include_directories(uav_mcu_board PUBLIC ${UAV_MCU_DIR}/board)
target_compile_options(uav_mcu_board PRIVATE -std=c11 -Wall -Wextra -Werror -Wshadow -Wconversion
                       -Wdouble-promotion -ffp-contract=off)

# The allocator poisoning: --wrap every allocator symbol, define no __wrap_.
set(UAV_MCU_NO_ALLOC_LINK_OPTIONS)
foreach(sym ${UAV_MCU_ALLOC_SYMBOLS})
  list(APPEND UAV_MCU_NO_ALLOC_LINK_OPTIONS "-Wl,--wrap=${sym}")
endforeach()

# uav_mcu_image(NAME SOURCES ... [LIBS ...] [LINK_OPTIONS ...] [ALLOW_HEAP] [EXCLUDE_FROM_ALL])
#   An .elf in <build>/images linked with our startup and linker script;
#   allocator-poisoned unless ALLOW_HEAP. Prints its size after the link.
function(uav_mcu_image name)
  cmake_parse_arguments(A "ALLOW_HEAP;EXCLUDE_FROM_ALL" "" "SOURCES;LIBS;LINK_OPTIONS" ${ARGN})
  if(A_EXCLUDE_FROM_ALL)
    add_executable(${name} EXCLUDE_FROM_ALL ${A_SOURCES})
  else()
    add_executable(${name} ${A_SOURCES})
  endif()
  uav_flight_target(${name})
  target_link_libraries(${name} PRIVATE uav_mcu_board ${A_LIBS})
  target_link_options(${name} PRIVATE -T${UAV_MCU_LD}
    -Wl,--defsym=STACK_SIZE=${UAV_MCU_STACK_SIZE} -Wl,--defsym=RAM_BUDGET=${UAV_MCU_RAM_LIMIT}
    -Wl,-Map=${UAV_MCU_IMAGE_DIR}/${name}.map -Wl,--print-memory-usage ${A_LINK_OPTIONS})
  if(NOT A_ALLOW_HEAP)
    target_link_options(${name} PRIVATE ${UAV_MCU_NO_ALLOC_LINK_OPTIONS})
  endif()
  set_target_properties(${name} PROPERTIES SUFFIX .elf RUNTIME_OUTPUT_DIRECTORY ${UAV_MCU_IMAGE_DIR}
                        LINK_DEPENDS "${UAV_MCU_LD};${UAV_MCU_DIR}/alloc_symbols.txt")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${name}>
    COMMAND ${CMAKE_SIZE} -A -d $<TARGET_FILE:${name}> > ${UAV_MCU_IMAGE_DIR}/${name}.size.txt
    VERBATIM)
endfunction()

# The flight image: seed plan, compute_limits and the protocol round trip,
# with no allocator linked (firmware/mcu/harness).
set(UAV_MCU_TARGET_MAIN ${UAV_MCU_DIR}/main/target_common.cpp)
uav_mcu_image(uav_mcu_flight SOURCES ${UAV_MCU_DIR}/main/mcu_main.cpp ${UAV_MCU_TARGET_MAIN} LIBS uav_mcu_harness)

# The application image: firmware::App (firmware_core) on the scripted bus,
# the measured step() workloads and the telemetry frame, no allocator linked.
uav_mcu_image(uav_mcu_app SOURCES ${UAV_MCU_DIR}/main/app_mcu_main.cpp ${UAV_MCU_TARGET_MAIN}
              LIBS uav_mcu_app_harness)

# Run-time net: an image *without* the link-time poisoning that allocates
# must end with UAV_EXIT_HEAP_REFUSED from our _sbrk.
uav_mcu_image(uav_mcu_sbrk_net SOURCES ${UAV_MCU_DIR}/probes/sbrk_net.cpp ALLOW_HEAP)

# Fault handlers: an undefined instruction must end with UAV_EXIT_USAGEFAULT.
uav_mcu_image(uav_mcu_fault SOURCES ${UAV_MCU_DIR}/probes/fault.cpp)

# Negative controls, never part of `all`: their links must fail.
#  - one TU using std::vector and Eigen::VectorXd: undefined __wrap_ symbols;
uav_mcu_image(uav_mcu_alloc_negative SOURCES ${UAV_MCU_DIR}/negative/alloc_negative.cpp
              LIBS uav_eigen EXCLUDE_FROM_ALL)
#  - the flight image under a 4 KiB RAM limit: the linker script's ASSERT.
uav_mcu_image(uav_mcu_ram_limit_negative SOURCES ${UAV_MCU_DIR}/main/mcu_main.cpp ${UAV_MCU_TARGET_MAIN}
              LIBS uav_mcu_harness
              LINK_OPTIONS -Wl,--defsym=RAM_BUDGET=4096 EXCLUDE_FROM_ALL)

add_custom_target(uav_mcu_images DEPENDS uav_mcu_flight uav_mcu_app uav_mcu_sbrk_net uav_mcu_fault
                  hal_core perf_model engine_monitor planner firmware_core)

# A direct cross build (cmake -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi-cm7.cmake)
# can run the flight image with plain ctest: the toolchain file makes QEMU the
# cross-compiling emulator, and the guest's exit status is the result. (The
# host build's `mcu` tests check far more; it passes UAV_BUILD_TESTS=OFF here.)
if(UAV_BUILD_TESTS AND CMAKE_CROSSCOMPILING_EMULATOR)
  add_test(NAME mcu_flight_image COMMAND uav_mcu_flight)
  set_tests_properties(mcu_flight_image PROPERTIES LABELS mcu TIMEOUT 120)
endif()
