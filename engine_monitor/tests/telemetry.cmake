# Telemetry tests (engine_monitor telemetry side: DroneCAN, J1939, native
# input, TelemetryMonitor, limits hand-off). Included by CMakeLists.txt.

# DroneCAN: float16, ids, Appendix A golden vectors, reassembly faults.
uav_add_gtest(NAME telemetry_dronecan_test SOURCES telemetry_dronecan_test.cpp LIBS engine_monitor LABELS unit)

# J1939: id split, NA/error/reserved codes, Appendix A golden vectors.
uav_add_gtest(NAME telemetry_j1939_test SOURCES telemetry_j1939_test.cpp LIBS engine_monitor LABELS unit)

# Monitor: every validation fault, staleness on a ManualClock, priorities,
# error frames, floods, degraded flag, flight-condition hand-off.
uav_add_gtest(NAME telemetry_monitor_test SOURCES telemetry_monitor_test.cpp LIBS engine_monitor LABELS unit)

# Live vs fallback limits through the model (loads profiles/uav1.toml).
uav_add_gtest(NAME telemetry_limits_test SOURCES telemetry_limits_test.cpp
              LIBS engine_monitor uav_tools_common LABELS unit)

# Zero heap in on_frame()/update(), with a negative control.
uav_add_gtest(NAME telemetry_alloc_test SOURCES telemetry_alloc_test.cpp
              LIBS engine_monitor uav_alloc_probe LABELS unit)

# Independent peers: python3-canmatrix (J1939, from telemetry_j1939.dbc), an
# independent DroneCAN encoder and hand-packed native frames, generated at
# test time by telemetry_vectors.py and decoded by the project. Debian's
# canmatrix lives under /usr/bin/python3, so prefer that interpreter.
find_program(UAV_TELEMETRY_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT UAV_TELEMETRY_PYTHON3)
  find_program(UAV_TELEMETRY_PYTHON3 NAMES python3 REQUIRED)
endif()
set(UAV_TELEMETRY_VECTORS_FILE ${CMAKE_CURRENT_BINARY_DIR}/telemetry_vectors.txt)
add_test(NAME telemetry_vectors_generate
         COMMAND ${UAV_TELEMETRY_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/telemetry_vectors.py ${UAV_TELEMETRY_VECTORS_FILE})
set_tests_properties(telemetry_vectors_generate PROPERTIES LABELS unit FIXTURES_SETUP telemetry_vectors TIMEOUT 60)
uav_add_gtest(NAME telemetry_peer_vectors_test SOURCES telemetry_peer_vectors_test.cpp LIBS engine_monitor
              LABELS unit)
set_property(TEST telemetry_peer_vectors_test APPEND PROPERTY ENVIRONMENT
             "UAV_TELEMETRY_VECTORS=${UAV_TELEMETRY_VECTORS_FILE}")
set_tests_properties(telemetry_peer_vectors_test PROPERTIES FIXTURES_REQUIRED telemetry_vectors)

# Issue 12: an implausible cylinder is counted and left out of the CHT/EGT maximum.
uav_add_gtest(NAME telemetry_cylinders_test SOURCES telemetry_cylinders_test.cpp LIBS engine_monitor LABELS unit)
