# Telemetry tests (telemetry.cmake); the model tests are perf_model/tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/telemetry.cmake)
