# Static analysis as tests (label unit); any finding fails them.
# - cppcheck over the flight sources with the project's suppressions
#   (tools/run-cppcheck.sh, ~15 s); skipped (exit 77) where cppcheck is missing.
# - clang-tidy 14 with /.clang-tidy over the same sources and this build's
#   compile_commands.json (tools/run-clang-tidy.sh, ~70 s with -j 2). Only in
#   the host build without sanitizers (the same code; once is enough), and only
#   where Debian's clang-tidy-14 is installed (.ci/run installs it).
add_test(NAME static_analysis_cppcheck COMMAND bash ${CMAKE_SOURCE_DIR}/tools/run-cppcheck.sh -j 2)
set_tests_properties(static_analysis_cppcheck PROPERTIES LABELS unit TIMEOUT 180 SKIP_RETURN_CODE 77)

find_program(UAV_CLANG_TIDY NAMES clang-tidy-14)
find_program(UAV_RUN_CLANG_TIDY NAMES run-clang-tidy-14)
if(NOT UAV_SANITIZE AND CMAKE_EXPORT_COMPILE_COMMANDS AND UAV_CLANG_TIDY AND UAV_RUN_CLANG_TIDY)
  add_test(NAME static_analysis_clang_tidy
           COMMAND bash ${CMAKE_SOURCE_DIR}/tools/run-clang-tidy.sh ${CMAKE_BINARY_DIR} -j 2)
  set_tests_properties(static_analysis_clang_tidy PROPERTIES LABELS unit TIMEOUT 900)
elseif(NOT UAV_SANITIZE)
  # Registered anyway, so that a machine without clang-tidy-14 shows a skip,
  # and CI (UAV_REQUIRE_STATIC_ANALYSIS=1) a failure, instead of no test.
  add_test(NAME static_analysis_clang_tidy
           COMMAND bash ${CMAKE_SOURCE_DIR}/tests/support/skip_or_fail.sh UAV_REQUIRE_STATIC_ANALYSIS
                   "clang-tidy-14 / run-clang-tidy-14 not found at configure time (apt-get install clang-tidy-14)")
  set_tests_properties(static_analysis_clang_tidy PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
