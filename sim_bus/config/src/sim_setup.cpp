#include "sim_bus_config/sim_setup.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace sim_bus_config {

void apply_profile(const perf_model::Profile& profile, sim_bus::SimConfig& cfg) {
  const perf_model::Profile& p = profile;
  cfg.airframe.mass_empty_kg = perf_model::dry_mass_kg(p);
  cfg.airframe.fuel_mass_kg = perf_model::fuel_capacity_kg(p);
  cfg.airframe.wing_area_m2 = p.airframe.wing_area_m2;
  cfg.airframe.cd0 = p.airframe.cd0;
  cfg.airframe.k_induced = p.airframe.k_induced;
  cfg.airframe.cl_max = p.airframe.cl_max;
  cfg.airframe.n_struct_max = p.airframe.n_z_structural;
  cfg.airframe.prop_efficiency = p.propeller.efficiency;
  cfg.engine.rated_power_w = p.engine.power_sl_w;
  cfg.engine.sfc_kg_per_j = p.engine.sfc_kg_per_j;
  cfg.engine.cooling_reference_speed_mps = p.cruise.speed_mps;
  cfg.cruise.speed_mps = p.cruise.speed_mps;
  cfg.cruise.policy = p.cruise.policy == perf_model::CruiseSpeedPolicy::kFixed
                          ? sim_bus::CruisePolicy::kFixed
                          : sim_bus::CruisePolicy::kFractionOfVmax;
  cfg.cruise.design_altitude_m = p.design.altitude_m;
  cfg.cruise.design_isa_offset_k = p.design.isa_offset_k;
}

void apply_scenario(const uavcfg::Scenario& scenario, sim_bus::SimConfig& cfg) {
  const auto peaks = scenario.world.peaks();
  const auto zones = scenario.world.no_fly();
  if (peaks.size() > sim_bus::kMaxPeaks || zones.size() > sim_bus::kMaxNoFly) {
    throw uavcfg::ConfigError(scenario.path + ": the simulator holds at most " + std::to_string(sim_bus::kMaxPeaks) +
                              " peaks and " + std::to_string(sim_bus::kMaxNoFly) + " no-fly zones");
  }
  cfg.peaks.assign(peaks.begin(), peaks.end());  // one world model: the same types
  cfg.zones.assign(zones.begin(), zones.end());
  cfg.clearance_m = scenario.world.clearance_m();
  cfg.sites.clear();
  for (const auto& site : scenario.world.sites()) {
    cfg.sites.push_back(
        sim_bus::SiteTruth{site.name.data(), site.x_m, site.y_m, site.elevation_m, site.has_heading, site.heading_rad});
  }
  const auto& q = scenario.query;
  cfg.start.e_m = q.start_m.x();
  cfg.start.n_m = q.start_m.y();
  cfg.start.u_m = q.start_m.z();
  cfg.start.heading_rad = NAN;  // towards the goal
  if (scenario.start_heading_deg) {
    double h = std::numbers::pi / 2.0 - *scenario.start_heading_deg * std::numbers::pi / 180.0;
    h = std::fmod(h, 2.0 * std::numbers::pi);
    cfg.start.heading_rad = h < 0.0 ? h + 2.0 * std::numbers::pi : h;
  }
  cfg.goal.e_m = q.goal_m.x();
  cfg.goal.n_m = q.goal_m.y();
  cfg.goal.u_m = q.goal_m.z();
  if (scenario.isa_offset_k) {
    cfg.atmosphere.isa_offset_k = *scenario.isa_offset_k;
  }
}

}  // namespace sim_bus_config
