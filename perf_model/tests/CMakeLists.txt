# Performance-model tests (perf_model: atmosphere, lapse (8), formulas
# (3)-(33), profiles, glide performance, uav-plan limits).

# (exp/log/pow/asin against libm: detmath_test, detmath/tests.)

# ISA against ISO 2533 figures; lapse (8) against docs/performance-model.md A.2.
uav_add_gtest(NAME model_atmosphere_test SOURCES model_atmosphere_test.cpp LIBS perf_model LABELS unit)

# Seed Table 2 and docs/performance-model.md appendix A figures through the shipped profiles (load_profile).
uav_add_gtest(NAME model_table2_test SOURCES model_table2_test.cpp LIBS perf_model uav_tools_common
              LABELS unit)

# Physical properties, input validation, second implementation, bands, fallback.
uav_add_gtest(NAME model_property_test SOURCES model_property_test.cpp LIBS perf_model uav_tools_common
              LABELS unit)

# Profile loader: every bad/missing/unknown key named with file and key.
uav_add_gtest(NAME model_loader_test SOURCES model_loader_test.cpp LIBS perf_model uav_tools_common
              LABELS unit)

# compute_limits / make_fallback_limits never allocate (with a negative control).
uav_add_gtest(NAME model_alloc_test SOURCES model_alloc_test.cpp LIBS perf_model uav_tools_common
              uav_alloc_probe LABELS unit)

# uav-plan limits --json end to end (spawns <build>/bin/uav-plan).
uav_add_gtest(NAME model_cli_test SOURCES model_cli_test.cpp LIBS uav_cli_runner LABELS unit)
# uav-plan is defined later (tools/); add_dependencies resolves it at generate time.
add_dependencies(model_cli_test uav-plan)

# Issue 12, D6: physically implausible fields and model results are named statuses.
uav_add_gtest(NAME model_plausibility_test SOURCES model_plausibility_test.cpp LIBS perf_model uav_tools_common
              LABELS unit)
# Engine-out glide performance: closed forms from the polar and the ICAO table.
uav_add_gtest(NAME model_glide_test SOURCES model_glide_test.cpp LIBS perf_model uav_tools_common LABELS unit)
