// AppConfig from a profile and a scenario (init only).
#include "firmware_linux/setup.hpp"

#include <string>

#include "uavcfg/profile_loader.hpp"

namespace firmware::setup {

AppConfig make_app_config(const perf_model::Profile& profile, const uavcfg::Scenario& scenario) {
  AppConfig cfg;
  cfg.profile = profile;
  cfg.telemetry = engine_monitor::TelemetryConfig{};  // one port, native decoder, block 0x300
  cfg.world = scenario.world;
  cfg.planner = scenario.config;
  cfg.tx_port = 0;
  cfg.has_default_goal = true;
  cfg.default_goal_m = scenario.query.goal_m;
  if (scenario.origin) {
    cfg.coord_frame = hal::native::CoordFrame::kEnuFromOrigin;
    cfg.origin.latitude_deg = scenario.origin->lat_deg;
    cfg.origin.longitude_deg = scenario.origin->lon_deg;
  }
  const InitStatus st = check_config(cfg);
  if (st != InitStatus::kOk) {
    throw uavcfg::ConfigError(scenario.path + ": cannot fly this scenario with this profile: " + to_string(st));
  }
  return cfg;
}

AppConfig load_app_config(const std::string& profile_path, const std::string& scenario_path) {
  const perf_model::Profile profile = uavcfg::load_profile(profile_path);
  const uavcfg::Scenario scenario = uavcfg::load_scenario(scenario_path);
  return make_app_config(profile, scenario);
}

}  // namespace firmware::setup
