# sim_bus tests: `unit` for the small pieces, `sim` for closed-loop simulation.
uav_add_gtest(NAME sim_virtual_bus_test SOURCES test_virtual_bus.cpp LIBS sim_bus uav_alloc_probe LABELS unit)
uav_add_gtest(NAME sim_truth_models_test SOURCES test_atmosphere.cpp test_engine.cpp test_air_data.cpp
              LIBS sim_bus LABELS unit)
uav_add_gtest(NAME sim_flight_test SOURCES test_aircraft.cpp test_guidance.cpp LIBS sim_bus LABELS sim)
uav_add_gtest(NAME sim_log_test SOURCES test_candump_log.cpp LIBS sim_bus LABELS unit)
uav_add_gtest(NAME sim_simulation_test SOURCES test_simulation.cpp LIBS sim_bus uav_alloc_probe LABELS sim)
uav_add_gtest(NAME sim_faults_test SOURCES test_faults.cpp LIBS sim_bus LABELS sim)
if(TARGET sim_bus_config)
  uav_add_gtest(NAME sim_config_test SOURCES test_fault_loader.cpp LIBS sim_bus_config LABELS unit)
endif()
if(TARGET sim_runner)
  # The lockstep runner with the onboard application: determinism, the main
  # job's mission, the last valid route kept, replay (sim_lockstep_test);
  # every fault type answered as the protocol says (sim_lockstep_faults_test);
  # the flyability study's headline (sim_flyability_test).
  uav_add_gtest(NAME sim_lockstep_test SOURCES test_lockstep.cpp LIBS sim_runner LABELS sim)
  uav_add_gtest(NAME sim_lockstep_faults_test SOURCES test_lockstep_faults.cpp LIBS sim_runner LABELS sim)
  uav_add_gtest(NAME sim_flyability_test SOURCES test_flyability.cpp LIBS sim_runner LABELS sim)
  # The Monte Carlo campaign in process: intervals, missions, the safe-start
  # check, outcomes against the truth, worker processes (docs/campaign.md).
  uav_add_gtest(NAME sim_campaign_test SOURCES test_campaign.cpp LIBS sim_runner LABELS sim)
endif()
if(TARGET uav-sim)
  # The uav-sim command line (runs the program; label unit as firmware_cli_test).
  uav_add_gtest(NAME sim_cli_test SOURCES test_uav_sim_cli.cpp LIBS uav_cli_runner LABELS unit)
  add_dependencies(sim_cli_test uav-sim)
  # The campaign's 50-mission smoke test through the program.
  uav_add_gtest(NAME sim_campaign_smoke_test SOURCES test_campaign_cli.cpp LIBS uav_cli_runner LABELS sim TIMEOUT 120)
  add_dependencies(sim_campaign_smoke_test uav-sim)
endif()
