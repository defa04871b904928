# hal unit tests (label unit). UAV_HAL_DIR lets tests find the checked-in DBC
# and docs without depending on the working directory.
set(HAL_TEST_DEFS UAV_HAL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/.." UAV_REPO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../..")

uav_add_gtest(NAME hal_native_golden_test SOURCES native_golden_test.cpp LIBS hal_core LABELS unit)
uav_add_gtest(NAME hal_native_codec_test SOURCES native_codec_test.cpp LIBS hal_core LABELS unit)
uav_add_gtest(NAME hal_route_transfer_test SOURCES route_transfer_test.cpp LIBS hal_core LABELS unit)
uav_add_gtest(NAME hal_candump_test SOURCES candump_test.cpp LIBS hal_core LABELS unit)
uav_add_gtest(NAME hal_text_writer_test SOURCES text_writer_test.cpp LIBS hal_core LABELS unit)
uav_add_gtest(NAME hal_clock_test SOURCES clock_test.cpp LIBS hal_core LABELS unit)
uav_add_gtest(NAME hal_socketcan_test SOURCES socketcan_test.cpp LIBS hal_linux LABELS unit)
uav_add_gtest(NAME hal_no_heap_test SOURCES no_heap_test.cpp LIBS hal_linux uav_alloc_probe LABELS unit)
uav_add_gtest(NAME hal_dbc_sync_test SOURCES dbc_sync_test.cpp LIBS hal_dbc LABELS unit)
foreach(t hal_dbc_sync_test)
  target_compile_definitions(${t} PRIVATE ${HAL_TEST_DEFS})
endforeach()
