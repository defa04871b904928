#pragma once
// Aircraft profile files (profiles/*.toml) -> perf_model::Profile (host
// tools and flight-process init only). Keys carry their units; the loader
// converts to SI (kW -> W, kg/(kW h) -> kg/J, deg -> rad, km -> m, h -> s).
// Every missing, mistyped, out-of-range or unknown key is a ConfigError that
// names the file and the dotted key; the finished profile must also pass
// perf_model::validate_profile (design point flyable, cruise below v_max).
//
// Layout (optional keys show their default):
//   [airframe]  mass_kg wing_area_m2 cd0 k_induced cl_max n_z_structural
//   [engine]    power_sl_kw mass_kg sfc_kg_per_kwh
//   [propeller] efficiency
//   [fuel]      fraction                      (fuel mass / take-off mass)
//   [cruise]    speed_mps  policy = "fraction_of_vmax" | "fixed"
//   [climb]     policy = "min_drag" | "min_power" | "fixed"   speed_mps (only with "fixed")
//   [design]    altitude_m  isa_offset_k = 0
//   [limits]    min_segment_m  max_turn_deg = 90
//   [bands]     base_m = 0  step_m = 250  count = 17
//   [fallback]  max_climb_deg max_turn_deg climb_rate_mps range_km endurance_h
//   [model]     lapse = "corrected" | "printed"
#include <string>

#include "perf_model/profile.hpp"
#include "uavcfg/toml_reader.hpp"

namespace uavcfg {

// Reads and validates a profile file. Throws ConfigError.
[[nodiscard]] perf_model::Profile load_profile(const std::string& path);

// The same from an already parsed document's root table (for files that
// embed a profile); `root` is finished (unknown keys rejected).
[[nodiscard]] perf_model::Profile read_profile(TableReader& root);

// Parses "corrected" / "printed"; throws ConfigError naming `what` otherwise.
[[nodiscard]] perf_model::LapseLaw parse_lapse_law(const std::string& text, const std::string& what);

}  // namespace uavcfg
