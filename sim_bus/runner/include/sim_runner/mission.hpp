#pragma once
// One mission as the simulator and the onboard application see it (host
// code, init only): the simulator's configuration (truth models, world,
// start, goal), the application's configuration (profile + scenario, exactly
// what uav-planner builds with firmware::setup::make_app_config), and the
// fault schedule. Both sides read the same profile and scenario files; the
// truth models stay the simulator's own (model mismatch is intended).
#include <cstdint>
#include <optional>
#include <string>

#include "perf_model/profile.hpp"
#include "firmware/app.hpp"
#include "sim_bus/faults.hpp"
#include "sim_bus/simulation.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace sim_runner {

struct MissionFiles {
  std::string scenario_path;
  std::string profile_path;
  std::string faults_path;  // empty: no fault schedule
};

struct Mission {
  MissionFiles files;
  std::string scenario_name;  // file stem, for titles
  std::string profile_name;
  sim_bus::SimConfig sim{};
  sim_bus::FaultSchedule faults{};
  perf_model::Profile profile{};
  // The onboard application's configuration (world, planner settings,
  // default goal = the scenario's goal).
  firmware::AppConfig app{};
  // The scenario's box (for pictures and the start check).
  planner::Box box{};
  double clearance_m = 0.0;
};

// Loads the three files; `seed` (if given) overrides the schedule's and the
// default simulator seed. Throws uavcfg::ConfigError naming the file and key
// for bad files, and std::invalid_argument when the combination cannot fly
// (e.g. the start outside the scenario's box).
[[nodiscard]] Mission load_mission(const MissionFiles& files, std::optional<std::uint64_t> seed = std::nullopt);

// The same from already loaded parts (tests, the flyability study's scenario
// variants). `scenario.path` names the scenario in errors.
[[nodiscard]] Mission make_mission(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                                   const sim_bus::FaultSchedule& faults, std::optional<std::uint64_t> seed = std::nullopt);

}  // namespace sim_runner
