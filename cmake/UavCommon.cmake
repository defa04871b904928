# Shared build settings. Two kinds of targets:
#   uav_flight_target(T): flight code: no exceptions, no RTTI, strict warnings.
#   uav_host_target(T):   host tools/tests: strict warnings, exceptions allowed.
# Every target gets -ffp-contract=off so that host and MCU builds compute
# bit-identical floating-point results (no silent FMA contraction).

include(${CMAKE_CURRENT_LIST_DIR}/UavLayering.cmake)

set(UAV_WARNINGS -Wall -Wextra -Werror -Wshadow -Wconversion -Wno-sign-conversion
    -Wdouble-promotion -Wnon-virtual-dtor -Wcast-align)

# Eigen: identical layout everywhere (no 16-byte static alignment), MPL2 only.
add_library(uav_eigen INTERFACE)
target_link_libraries(uav_eigen INTERFACE Eigen3::Eigen)
target_compile_definitions(uav_eigen INTERFACE EIGEN_DONT_VECTORIZE EIGEN_MPL2_ONLY)

# -fno-tree-slp-vectorize: GCC 12.2 (Debian 12) at -O2 vectorises two adjacent
# double -> float -> double round trips, e.g. Vec3(double(float(x)),
# double(float(y)), ...), and drops the rounding of both lanes (it keeps it
# for a third, scalar lane). The planner stores positions as float and
# re-checks every limit on the rounded point, so that would accept a segment
# that is short by the rounding. Build.FloatRoundingOfAdjacentLanesIsKept
# (planner_search_units_test) guards it; clang gets -fno-slp-vectorize alike.
function(uav_common_flags target)
  target_compile_options(${target} PRIVATE ${UAV_WARNINGS} -ffp-contract=off
    $<$<CXX_COMPILER_ID:GNU>:-fno-tree-slp-vectorize> $<$<CXX_COMPILER_ID:Clang>:-fno-slp-vectorize>)
  if(UAV_FUZZ)
    # The fuzz build (fuzz/): every target instrumented for libFuzzer's
    # coverage and checked by ASan + UBSan; the fuzz executables add the
    # libFuzzer driver (-fsanitize=fuzzer) themselves.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize=vptr
                           -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  elseif(UAV_SANITIZE)
    # vptr checks need RTTI, which flight libraries do not have.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

function(uav_flight_target target)
  uav_common_flags(${target})
  uav_mark_flight_target(${target})
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>)
endfunction()

function(uav_host_target target)
  uav_common_flags(${target})
endfunction()

# uav_add_gtest(NAME name SOURCES a.cpp... LIBS libs... LABELS unit|sim|hil|timing|mcu [TIMEOUT s])
function(uav_add_gtest)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  uav_host_target(${A_NAME})
  target_link_libraries(${A_NAME} PRIVATE ${A_LIBS} GTest::gtest GTest::gtest_main)
  # tests/support/require.hpp (UAV_SKIP_OR_FAIL) for every test.
  target_include_directories(${A_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  set_target_properties(${A_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME ${A_NAME} COMMAND ${A_NAME} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  set_tests_properties(${A_NAME} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "UAV_SOURCE_DIR=${CMAKE_SOURCE_DIR};UAV_BINARY_DIR=${CMAKE_BINARY_DIR}")
endfunction()
