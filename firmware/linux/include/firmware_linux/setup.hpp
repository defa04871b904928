#pragma once
// Init-time configuration of the onboard application from the project's
// files (host code: TOML, exceptions, heap; never called after init).
//
//   profile  (profiles/*.toml):  the aircraft for the performance model;
//   scenario (scenarios/*.toml): the world (box, terrain, no-fly zones), the
//            planner settings ([planner]) and the mission's goal, which is the
//            default goal until the bus sends MSN_GOAL_H/V. The scenario's
//            start point, start heading and [limits] are not used in flight:
//            the start is the live nav state and the limits come from the
//            live telemetry through the profile's model. A scenario origin
//            ([mission] origin_lat_deg ...) makes routes ENU_FROM_ORIGIN.
//
// Telemetry: one port, the flight bus, with the native profile decoder.
#include <string>

#include "perf_model/profile.hpp"
#include "firmware/app.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace firmware::setup {

// AppConfig for one native flight-bus port. Throws uavcfg::ConfigError when
// the combination cannot work (e.g. a box outside the transfer's range).
[[nodiscard]] AppConfig make_app_config(const perf_model::Profile& profile, const uavcfg::Scenario& scenario);

// Loads both files (uavcfg::load_profile / load_scenario) and combines them.
[[nodiscard]] AppConfig load_app_config(const std::string& profile_path, const std::string& scenario_path);

}  // namespace firmware::setup
