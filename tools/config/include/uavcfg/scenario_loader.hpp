#pragma once
// Scenario files (scenarios/*.toml) -> planner world, query, limits and
// planner configuration (host tools and init only). Format (SI units; see
// docs/planner.md):
//
//   [world]     x_m = [lo, hi]  y_m = [lo, hi]  z_m = [lo, hi]  clearance_m
//   [[world.peak]]    x_m y_m height_m spread_m          (repeated, >= 0 times)
//   [[world.no_fly]]  x_m y_m radius_m top_m             (optional, repeated)
//   [mission]   start_m = [x, y, z]  goal_m = [x, y, z]
//               start_heading_deg (optional; counter-clockwise from +x, the
//               atan2(dy, dx) convention of the turn definition)
//               isa_offset_k (optional; used with a [limits] profile)
//               origin_lat_deg origin_lon_deg origin_alt_m
//               [origin_geoid_undulation_m] (optional, all or none: the
//               geodetic position of the box origin, for route export; read by
//               uavexport::read_geodetic_origin)
//   [limits]    max_climb_deg max_turn_deg min_segment_m range_m
//            or profile = "profiles/uav1.toml" (relative to the scenario file
//               or the working directory): limits from engine_monitor at the
//               mission's start (start altitude, ISA + isa_offset_k), with the
//               profile's altitude-band table
//   [planner]   seed  labels (optional: search labels, 64..capacity)
//               samples, sampler (optional, from the earlier roadmap planner:
//               checked, then ignored and listed in ignored_keys)
//
// Unknown keys, missing keys and impossible values (empty box, start outside
// the box, negative clearance, out-of-range angles, ...) are ConfigErrors that
// name the file and the dotted key.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "perf_model/flight_limits.hpp"
#include "perf_model/profile.hpp"
#include "export/geodetic.hpp"
#include "planner/config.hpp"
#include "planner/route_checker.hpp"
#include "uavcfg/toml_reader.hpp"

namespace uavcfg {

struct Scenario {
  std::string path;
  planner::DefaultWorld world{};
  planner::Query query{};
  planner::Limits limits{};
  planner::PlannerConfig config{};
  std::optional<double> start_heading_deg;
  std::optional<double> isa_offset_k;
  std::optional<uavexport::GeodeticOrigin> origin;
  // Set when [limits] names a profile.
  std::string profile_path;  // resolved path; empty for fixed limits
  std::optional<perf_model::FlightLimits> engine_limits;
  // Keys accepted for compatibility but without effect (dotted names).
  std::vector<std::string> ignored_keys;
  // Set (with the reason) when the profile's limits at the start condition
  // cannot be planned with: no climb and no level flight, or an implausible
  // model result. `limits` is then left unusable (the planner reports
  // invalid_limits); commands report this as a named outcome, exit 1.
  std::optional<std::string> limits_unusable;
};

// Reads and validates a scenario file. Throws ConfigError.
[[nodiscard]] Scenario load_scenario(const std::string& path);

// The same from a parsed document; a [limits] profile is read through
// `load_profile_file` (given the resolved path), so callers can supply the
// profile from memory (the fuzz targets).
using ProfileLoader = std::function<perf_model::Profile(const std::string& resolved_path)>;
[[nodiscard]] Scenario parse_scenario(const Document& doc, const ProfileLoader& load_profile_file);

// How a route planned for the scenario's query is checked: its endpoints and,
// when the query has one, the start heading (every host check of a planned
// route uses these, so they all ask the same question).
[[nodiscard]] planner::CheckOptions route_check_options(const Scenario& s);

}  // namespace uavcfg
