#pragma once
// Independent expectations for the application tests: limits computed from
// the truth the peer sends (not from the application's state), the route the
// autopilot received as a planner route, and a quantisation allowance.
//
// The flight limits come from perf_model::compute_limits, the model
// itself, whose results are checked on their own against the seed's Table 2
// and a second implementation (perf_model/tests: model_table2_test,
// model_property_test). The step from FlightLimits to the planner's Limits,
// which the App does with firmware::to_planner_limits, is written here a
// second time from its documented mapping (firmware/limits_adapter.hpp,
// docs/firmware.md), so a bug in the App's adapter shows up in the lockstep
// expectations instead of being copied into them.
#include <cmath>
#include <cstddef>

#include "perf_model/config.hpp"
#include "perf_model/performance_model.hpp"
#include "firmware/app.hpp"
#include "peer.hpp"
#include "planner/route_checker.hpp"

namespace fwtest {

inline constexpr double kRadToDeg = 180.0 / kPi;

// Flight condition the peer's frames describe (TAS as sent; no filtering).
inline perf_model::FlightCondition truth_condition(const Truth& t) {
  perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
  c.static_pressure_pa = isa_pressure_pa(t.up_m);
  c.oat_k = isa_temperature_k(t.up_m) + t.isa_offset_k;
  c.fuel_kg = t.fuel_kg;
  c.measured_power_w = t.health * lapse_power_w(t.power_sl_w, c.static_pressure_pa, c.oat_k);
  c.tas_mps = t.tas_mps;
  return c;
}

inline perf_model::FlightLimits truth_flight_limits(const firmware::AppConfig& cfg, const Truth& t) {
  perf_model::FlightLimits fl{};
  (void)perf_model::compute_limits(cfg.profile, truth_condition(t), fl);
  return fl;
}

// The documented mapping FlightLimits -> planner::Limits, written out here
// (not firmware::to_planner_limits): theta, l_min and range copied; beta
// copied where a sustained turn exists and 0 (straight flight only) where it
// does not, for the current limits and for every band; the band table
// shifted from pressure altitude to the flight box's z by
// `z_minus_pressure_altitude_m`. Limits the App would refuse (an invalid
// profile, an implausible model result, more bands than the model can
// produce, values the planner rejects) give all-zero limits, as the App's
// adapter leaves its output untouched then.
inline planner::Limits expected_planner_limits(const perf_model::FlightLimits& in,
                                               double z_minus_pressure_altitude_m) {
  using perf_model::LimitsStatus;
  if (in.status == LimitsStatus::kInvalidProfile || in.status == LimitsStatus::kImplausible ||
      in.band_count > perf_model::kMaxAltitudeBands) {
    return planner::Limits{};
  }
  planner::Limits l{};
  l.theta_max_rad = in.theta_max_rad;
  l.beta_max_rad = in.sustained_turn ? in.beta_max_rad : 0.0;
  l.min_segment_m = in.min_segment_m;
  l.range_m = in.range_m;
  l.band_count = in.band_count;
  l.band_base_m = in.band_base_m + z_minus_pressure_altitude_m;
  l.band_step_m = in.band_step_m;
  for (std::size_t i = 0; i < in.band_count; ++i) {
    l.bands[i].theta_max_rad = in.bands[i].theta_max_rad;
    l.bands[i].beta_max_rad = in.bands[i].sustained_turn ? in.bands[i].beta_max_rad : 0.0;
  }
  // The planner's own validation (planner/limits.hpp), not the adapter's.
  planner::PreparedLimits check;
  if (check.prepare(l) != planner::LimitsStatus::kOk) {
    return planner::Limits{};
  }
  return l;
}

inline planner::Limits truth_limits(const firmware::AppConfig& cfg, const Truth& t) {
  return expected_planner_limits(truth_flight_limits(cfg, t), cfg.z_minus_pressure_altitude_m);
}

inline planner::Limits fallback_limits(const firmware::AppConfig& cfg) {
  perf_model::FlightLimits fl{};
  perf_model::make_fallback_limits(cfg.profile, fl);
  return expected_planner_limits(fl, cfg.z_minus_pressure_altitude_m);
}

// Largest |change| of the climb / turn limit over the bands the flight box uses.
struct BandDelta {
  double theta_rad = 0.0;
  double beta_rad = 0.0;
};
inline BandDelta band_delta(const planner::Limits& a, const planner::Limits& b, const planner::Box& box) {
  BandDelta d;
  for (std::size_t i = 0; i < a.band_count; ++i) {
    const double lo = a.band_base_m + static_cast<double>(i) * a.band_step_m;
    const double hi = lo + a.band_step_m;
    const bool used = (hi > box.z_min_m || i == 0) && (lo <= box.z_max_m);
    if (used) {
      d.theta_rad = std::fmax(d.theta_rad, std::fabs(a.bands[i].theta_max_rad - b.bands[i].theta_max_rad));
      d.beta_rad = std::fmax(d.beta_rad, std::fabs(a.bands[i].beta_max_rad - b.bands[i].beta_max_rad));
    }
  }
  return d;
}

// The limits widened by the transfer's quantisation (waypoints in 0.1 m /
// 0.125 m steps move an angle by ~1e-4 deg over a 1.2 km segment).
inline planner::Limits widened(planner::Limits l) {
  const double a = 0.01 / kRadToDeg;
  l.theta_max_rad += a;
  l.beta_max_rad += a;
  for (std::size_t i = 0; i < l.band_count; ++i) {
    l.bands[i].theta_max_rad += a;
    l.bands[i].beta_max_rad += a;
  }
  l.min_segment_m -= 0.5;
  return l;
}

inline planner::DefaultRoute to_route(const RouteSeen& seen) {
  planner::DefaultRoute r;
  for (const auto& w : seen.waypoints) {
    r.points[r.count++] = planner::Vec3(w.east_m, w.north_m, w.up_m);
  }
  return r;
}

inline bool route_ok(const planner::DefaultWorld& world, const planner::DefaultRoute& route,
                     const planner::Limits& limits, const planner::CheckOptions& opt, std::uint32_t* violations) {
  planner::RouteCheck<planner::kDefaultMaxWaypoints> chk;
  const bool ok = planner::check_route(world, route, limits, opt, chk);
  if (violations != nullptr) {
    *violations = chk.violations;
  }
  return ok;
}

inline planner::CheckOptions start_options(const firmware::ActiveRoute& r) {
  planner::CheckOptions o;
  o.has_start_heading = r.has_start_heading;
  o.start_heading_rad = r.start_heading_rad;
  return o;
}

}  // namespace fwtest
