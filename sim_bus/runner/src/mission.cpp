#include "sim_runner/mission.hpp"

#include <filesystem>
#include <stdexcept>

#include "firmware_linux/setup.hpp"
#include "sim_bus_config/fault_loader.hpp"
#include "sim_bus_config/sim_setup.hpp"
#include "uavcfg/profile_loader.hpp"

namespace sim_runner {

namespace {
std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }
}  // namespace

Mission make_mission(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                     const sim_bus::FaultSchedule& faults, std::optional<std::uint64_t> seed) {
  Mission m;
  m.files.scenario_path = scenario.path;
  m.scenario_name = stem(scenario.path);
  m.profile = profile;
  m.faults = faults;
  m.box = scenario.world.box();
  m.clearance_m = scenario.world.clearance_m();

  sim_bus_config::apply_profile(profile, m.sim);
  sim_bus_config::apply_scenario(scenario, m.sim);
  sim_bus::apply_truth_options(m.sim, faults.truth);
  if (seed) {
    m.sim.seed = *seed;
  }
  const planner::Box& b = m.box;
  const sim_bus::StartState& s = m.sim.start;
  if (!(s.e_m >= b.x_min_m && s.e_m <= b.x_max_m && s.n_m >= b.y_min_m && s.n_m <= b.y_max_m &&
        s.u_m >= b.z_min_m && s.u_m <= b.z_max_m)) {
    throw std::invalid_argument(scenario.path + ": the start is outside the scenario's box");
  }
  // Exactly what uav-planner runs with (firmware::setup).
  m.app = firmware::setup::make_app_config(profile, scenario);
  return m;
}

Mission load_mission(const MissionFiles& files, std::optional<std::uint64_t> seed) {
  const perf_model::Profile profile = uavcfg::load_profile(files.profile_path);
  const uavcfg::Scenario scenario = uavcfg::load_scenario(files.scenario_path);
  sim_bus::FaultSchedule faults;
  if (!files.faults_path.empty()) {
    faults = sim_bus_config::load_fault_schedule(files.faults_path);
  }
  Mission m = make_mission(profile, scenario, faults, seed);
  m.files = files;
  m.profile_name = stem(files.profile_path);
  return m;
}

}  // namespace sim_runner
