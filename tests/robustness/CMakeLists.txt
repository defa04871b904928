# Issue 12 robustness through the command lines (label unit): outputs only
# from successful runs, bad input is exit 2 with the reason, implausible and
# unsupported values are rejected naming the key.
if(TARGET uav-plan AND TARGET uav-sim AND TARGET gen_dbc)
  uav_add_gtest(NAME robustness_cli_test SOURCES cli_robustness_test.cpp LIBS uav_cli_runner LABELS unit
                TIMEOUT 300)
  add_dependencies(robustness_cli_test uav-plan uav-sim gen_dbc)
  if(TARGET uav-planner)
    add_dependencies(robustness_cli_test uav-planner)
  endif()
endif()

# Random scenarios and profiles across the validated ranges, extremes
# included, through the loaders into the planner (also under ASan + UBSan).
if(TARGET uav_tools_common)
  uav_add_gtest(NAME robustness_property_test SOURCES property_test.cpp LIBS uav_tools_common LABELS unit
                TIMEOUT 600)
endif()
