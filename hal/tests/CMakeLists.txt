# hal unit tests (label unit). UAV_HAL_DIR lets tests find the checked-in DBC
# and docs without depending on the working directory.
set(HAL_TEST_DEFS UAV_HAL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/.." UAV_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")

# Test <t> is <t>_test.cpp built as hal_<t>_test; grouped by the library it tests.
foreach(t native_golden native_codec route_transfer candump text_writer clock)
  uav_add_gtest(NAME hal_${t}_test SOURCES ${t}_test.cpp LIBS hal_core LABELS unit)
endforeach()
uav_add_gtest(NAME hal_socketcan_test SOURCES socketcan_test.cpp LIBS hal_linux LABELS unit)
uav_add_gtest(NAME hal_no_heap_test SOURCES no_heap_test.cpp LIBS hal_linux uav_alloc_probe LABELS unit)
uav_add_gtest(NAME hal_dbc_sync_test SOURCES dbc_sync_test.cpp LIBS hal_dbc LABELS unit)
target_compile_definitions(hal_dbc_sync_test PRIVATE ${HAL_TEST_DEFS})
