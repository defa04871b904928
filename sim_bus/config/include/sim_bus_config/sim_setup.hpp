#pragma once
// Builds the simulator's configuration from the project's files (host code,
// library sim_bus_config): the airframe and engine parameters come from the
// same aircraft profile the planner reads (profiles/*.toml, loaded with
// uavcfg::load_profile); the truth models themselves (atmosphere, engine
// lapse, thermal model, guidance) are the simulator's own.
#include "perf_model/profile.hpp"
#include "sim_bus/simulation.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace sim_bus_config {

// Airframe, engine, cruise policy and design point of `profile` into `cfg`
// (everything else keeps its value). The engine's truth lapse stays the
// simulator's (Gagg-Ferrar unless set otherwise): model mismatch is intended.
void apply_profile(const perf_model::Profile& profile, sim_bus::SimConfig& cfg);

// World (peaks, no-fly cylinders, clearance), start, goal, start heading and
// the day's ISA offset of a scenario into `cfg`. The scenario's heading is
// counter-clockwise from +x (east); the simulator's is clockwise from north.
// Throws uavcfg::ConfigError naming the scenario file if the world does not
// fit the simulator's capacities.
void apply_scenario(const uavcfg::Scenario& scenario, sim_bus::SimConfig& cfg);

}  // namespace sim_bus_config
