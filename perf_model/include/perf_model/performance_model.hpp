#pragma once
// Engine-to-limits performance model: seed formulas (3)-(33) in SI, with the
// corrected lapse (8) evaluated on the measured static pressure and outside
// air temperature, live engine-health calibration, and a per-altitude band
// table. See docs/performance-model.md for every formula, its SI form and the
// deviations from the seed.
#include <limits>

#include "perf_model/atmosphere.hpp"
#include "perf_model/config.hpp"
#include "perf_model/flight_limits.hpp"
#include "perf_model/profile.hpp"

namespace perf_model {

// One cycle's measurements. NaN = not available.
struct FlightCondition {
  double static_pressure_pa;  // measured static pressure (preferred)
  double altitude_m;          // pressure altitude, used only when static_pressure_pa is NaN
  double oat_k;               // measured outside air temperature (preferred)
  double isa_offset_k;        // used only when oat_k is NaN (NaN -> 0)
  double tas_mps;             // live true airspeed (NaN = unknown)
  double mass_kg;             // current mass (NaN -> take-off mass, or dry mass + fuel_kg)
  double fuel_kg;             // fuel remaining (NaN -> full tank if mass_kg is NaN, else from mass)
  double measured_power_w;    // measured full-throttle (available) shaft power now (NaN = unknown)

  // Every field NaN: fill in what is known.
  [[nodiscard]] static constexpr FlightCondition unknown() noexcept {
    constexpr double n = std::numeric_limits<double>::quiet_NaN();
    return FlightCondition{n, n, n, n, n, n, n, n};
  }
};

// P_H / P_0 of seed formula (8) for the chosen law (not clamped; negative far
// above any piston engine's ceiling). Cost: one sqrt.
[[nodiscard]] double power_lapse_ratio(LapseLaw law, double static_pressure_pa, double temperature_k) noexcept;

// Limits at `condition` plus the band table, written to `out` (every field,
// whatever the status). Returns out.status.
//
// Inputs: the pressure altitude comes from static_pressure_pa, else from
// altitude_m; the temperature from oat_k, else ISA + isa_offset_k; the engine
// health factor = measured_power_w / model power here (clamped below at
// kMinHealthFactor, rejected above kMaxHealthFactor) scales the available
// power of every prediction, and dT = OAT - ISA is carried to every band. The
// turn airspeed is the live TAS capped at the policy's cruise speed, else that
// cruise speed. On kInvalidInput `out` holds the fallback limits (as from
// make_fallback_limits) with that status and input_fault set; on
// kInvalidProfile the most restrictive limits (no climb, no turn, zero range).
//
// Cost (bounded, no data-dependent loops): validate_profile, then
// 3 + bands.count point evaluations (design point, current condition, and the
// count + 1 band edges; <= kMaxPointEvaluations = 35). Each point evaluation
// is one ISA pow (~60 flops), about 10 sqrt/div and one arcsine (~70 flops);
// with CruiseSpeedPolicy::kFractionOfVmax each also runs a fixed
// kVmaxNewtonIterations (8) Newton solve for v_max (~20 flops per step plus
// one pow for its start; the current condition always solves v_max), and the
// current condition adds one kRootBisectionIterations (60) bisection for
// theta_best. Worst case (32 bands) <= kMaxRootIterations = 340 root steps;
// the shipped 17-band profiles do 20 point
// evaluations and 160-220 steps: a few microseconds on the host
// (docs/performance-model.md has the benchmark). Memory: stack only (a few
// hundred bytes besides `out`); no heap, no exceptions, no statics;
// reentrant.
LimitsStatus compute_limits(const Profile& profile, const FlightCondition& condition, FlightLimits& out) noexcept;

// Conservative limits from the profile's [fallback] table, for when telemetry
// is stale: status kFallback, is_fallback set, the same values in every band,
// r_min = l_min / (2 beta) (formulas (23)-(24)), informational condition,
// power and speed fields NaN. An invalid profile gives kInvalidProfile and the
// most restrictive limits. Cost: validate_profile plus O(band count) copies.
void make_fallback_limits(const Profile& profile, FlightLimits& out) noexcept;

}  // namespace perf_model
