#pragma once
// perf_model::FlightLimits -> planner::Limits (header-only, flight code).
//
// The planner takes limits as a plain value and knows nothing of engines;
// this is the one place where the two meet. Copied: theta_max, beta_max,
// min_segment (l_min), range and the altitude-band table (climb and turn
// limit per band). A band without a sustained turn gets beta = 0 (the planner
// then allows only straight flight through waypoints at that altitude). The
// engine model's bands are in pressure altitude; the planner's z is the
// altitude of the flight box, so `z_minus_pressure_altitude_m` shifts the
// table (0 when the box is referenced to pressure altitude, as in the seed
// scenario). Cost: O(bands), no heap.
#include <cstddef>
#include <cstdint>

#include "perf_model/config.hpp"
#include "perf_model/flight_limits.hpp"
#include "planner/limits.hpp"
#include "planner/supported_ranges.hpp"

namespace firmware {

static_assert(planner::kMaxLimitBands >= perf_model::kMaxAltitudeBands,
              "the planner must hold every band engine_monitor can produce");
static_assert(planner::supported::kMinSegmentM == perf_model::kMinSegmentM &&
                  planner::supported::kMaxSegmentM == perf_model::kMaxSegmentM,
              "a profile's l_min range must be the planner's supported range");

enum class LimitsAdaptStatus : std::uint8_t {
  kOk = 0,
  kFallback,     // usable, but from the profile's conservative table (stale/invalid telemetry)
  kDegraded,     // usable: no climb and/or no sustained turn somewhere (theta or beta 0)
  kUnusable,     // invalid profile, implausible model result, or values the planner rejects; `out` unchanged
};

[[nodiscard]] inline const char* to_string(LimitsAdaptStatus s) noexcept {
  switch (s) {
    case LimitsAdaptStatus::kOk: return "ok";
    case LimitsAdaptStatus::kFallback: return "fallback";
    case LimitsAdaptStatus::kDegraded: return "degraded";
    case LimitsAdaptStatus::kUnusable: return "unusable";
  }
  return "unknown";
}

// Converts `in` into `out`. On kUnusable `out` is not touched, so the caller
// keeps planning with the last good limits.
[[nodiscard]] inline LimitsAdaptStatus to_planner_limits(const perf_model::FlightLimits& in,
                                                         planner::Limits& out,
                                                         double z_minus_pressure_altitude_m = 0.0) noexcept {
  using perf_model::LimitsStatus;
  if (in.status == LimitsStatus::kInvalidProfile || in.status == LimitsStatus::kImplausible ||
      in.band_count > perf_model::kMaxAltitudeBands) {
    return LimitsAdaptStatus::kUnusable;
  }
  planner::Limits l{};
  l.theta_max_rad = in.theta_max_rad;
  l.beta_max_rad = in.sustained_turn ? in.beta_max_rad : 0.0;
  l.min_segment_m = in.min_segment_m;
  l.range_m = in.range_m;
  l.band_count = in.band_count;
  l.band_base_m = in.band_base_m + z_minus_pressure_altitude_m;
  l.band_step_m = in.band_step_m;
  bool degraded = !(in.theta_max_rad > 0.0) || !(l.beta_max_rad > 0.0);
  for (std::size_t i = 0; i < in.band_count; ++i) {
    const perf_model::BandLimits& b = in.bands[i];
    l.bands[i].theta_max_rad = b.theta_max_rad;
    l.bands[i].beta_max_rad = b.sustained_turn ? b.beta_max_rad : 0.0;
    degraded = degraded || !(b.theta_max_rad > 0.0) || !(l.bands[i].beta_max_rad > 0.0);
  }
  planner::PreparedLimits check;
  if (check.prepare(l) != planner::LimitsStatus::kOk) {
    return LimitsAdaptStatus::kUnusable;
  }
  out = l;
  if (in.is_fallback || in.status == LimitsStatus::kFallback || in.status == LimitsStatus::kInvalidInput) {
    return LimitsAdaptStatus::kFallback;
  }
  return degraded ? LimitsAdaptStatus::kDegraded : LimitsAdaptStatus::kOk;
}

}  // namespace firmware
