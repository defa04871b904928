# libFuzzer targets (issue 12), built only with -DUAV_FUZZ=ON and clang; every
# library of the build is then instrumented for coverage and checked by ASan +
# UBSan (cmake/UavCommon.cmake). tools/bootstrap.sh test builds them in
# build-fuzz (target uav_fuzz_targets) and runs each as the ctest
# fuzz_<name> (label fuzz) for UAV_FUZZ_SECONDS (default 60) from its
# committed corpus in fuzz/corpus/<name>. docs/robustness.md has the longer
# run and how to repeat it.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "UAV_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 "
                      "-DCMAKE_C_COMPILER=clang-14 (Debian packages clang-14 libclang-rt-14-dev)")
endif()

set(UAV_FUZZ_DIR ${CMAKE_CURRENT_SOURCE_DIR})
add_custom_target(uav_fuzz_targets)

# uav_fuzz_target(NAME SOURCE MAX_LEN BYTES LIBS libs...): the executable
# fuzz_<NAME> and its ctest. MAX_LEN bounds an input (libFuzzer -max_len): long
# enough for the behaviour (seconds of bus traffic, a whole scenario and
# profile), short enough to keep the executions per second up.
function(uav_fuzz_target name source)
  cmake_parse_arguments(A "" "MAX_LEN" "LIBS" ${ARGN})
  set(exe fuzz_${name})
  add_executable(${exe} ${source})
  uav_host_target(${exe})
  target_include_directories(${exe} PRIVATE ${UAV_FUZZ_DIR})
  target_link_libraries(${exe} PRIVATE ${A_LIBS})
  target_link_options(${exe} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${exe} PRIVATE UAV_FUZZ_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${exe} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(uav_fuzz_targets ${exe})
  add_test(NAME ${exe} COMMAND bash ${UAV_FUZZ_DIR}/run_fuzzer.sh $<TARGET_FILE:${exe}> ${UAV_FUZZ_DIR}/corpus/${name}
                                    ${CMAKE_BINARY_DIR}/fuzz-artifacts ${A_MAX_LEN})
  # Room for UAV_FUZZ_SECONDS up to 10 minutes plus the corpus replay.
  set_tests_properties(${exe} PROPERTIES LABELS fuzz TIMEOUT 900)
endfunction()

uav_fuzz_target(scenario_plan fuzz_scenario_plan.cpp MAX_LEN 8192 LIBS uav_tools_common)
uav_fuzz_target(telemetry fuzz_telemetry.cpp MAX_LEN 1024 LIBS engine_monitor)  # ~80 frames
# The unit tests' telemetry configuration (engine_monitor/tests/telemetry_test_support.hpp).
target_include_directories(fuzz_telemetry PRIVATE ${CMAKE_SOURCE_DIR}/engine_monitor/tests)
uav_fuzz_target(app_step fuzz_app_step.cpp MAX_LEN 2048 LIBS firmware_setup)     # ~160 frames, ~8 s
