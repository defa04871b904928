# gen_dbc: renders the native bus table (hal/include/hal/protocol/native_table.hpp)
# as hal/dbc/uav_native.dbc or as the Markdown tables of docs/bus-protocol.md.
# Links only the shared command-line library (uav_cli), not the rest of
# tools/ (uav_tools_common pulls in every component).
add_executable(gen_dbc main.cpp)
target_link_libraries(gen_dbc PRIVATE hal_dbc uav_cli)
uav_host_target(gen_dbc)

if(UAV_BUILD_TESTS)
  # The tool itself agrees with the checked-in files (the byte-for-byte check
  # is also hal_dbc_sync_test); and its usage errors exit 2.
  set(GEN_DBC_REPO ${CMAKE_CURRENT_SOURCE_DIR}/../..)
  add_test(NAME gen_dbc_check_dbc COMMAND gen_dbc --check ${GEN_DBC_REPO}/hal/dbc/uav_native.dbc)
  add_test(NAME gen_dbc_check_doc COMMAND gen_dbc --markdown --check ${GEN_DBC_REPO}/docs/bus-protocol.md)
  add_test(NAME gen_dbc_bad_base COMMAND gen_dbc --base 0x301)
  set_tests_properties(gen_dbc_check_dbc gen_dbc_check_doc PROPERTIES LABELS unit)
  set_tests_properties(gen_dbc_bad_base PROPERTIES LABELS unit WILL_FAIL TRUE)
endif()
