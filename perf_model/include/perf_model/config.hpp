#pragma once
// perf_model capacities (the band table), iteration budgets and input
// validity ranges. One place, checked with static_assert, so the cost bound
// documented on compute_limits() follows from the numbers here. (The
// telemetry capacities are engine_monitor/config.hpp.)
#include <cstddef>
#include <cstdint>

#include "detmath/detmath.hpp"

namespace perf_model {

// Fixed capacity of the per-altitude band table in FlightLimits: the flight
// code's one band-table capacity (detmath/detmath.hpp), shared with the planner.
inline constexpr std::size_t kMaxAltitudeBands = detmath::kMaxAltitudeBands;

// Root finding, with fixed iteration counts (no data-dependent exit):
//  - v_max, the full-throttle top speed in level flight (once per point
//    evaluation with CruiseSpeedPolicy::kFractionOfVmax, always at the current
//    condition): Newton's method on the quartic "power required = power
//    available", started from an analytic upper bound of the root
//    (performance_model.cpp). It reaches the root to 2 ulp within 5 steps for
//    every aircraft whose full-throttle power exceeds the minimum power
//    required by a factor of 1 + 1e-12 to 1e8 (checked over that range against
//    an 80-bit reference when this was introduced, docs/timing.md); 8 steps
//    are always run. ~20 flops per step, plus one pow for the start.
//  - the best-angle speed of theta_best (current condition only, and only
//    when it lies above the stall speed): bisection of a bracket found
//    analytically; 2^-60 of the bracket is below one ulp of any speed the
//    model handles, so the result is converged to the last bit.
inline constexpr std::uint32_t kVmaxNewtonIterations = 8;
inline constexpr std::uint32_t kRootBisectionIterations = 60;

// Point evaluations in one compute_limits() call: the design point (for the
// cruise-speed fraction), the current condition, and one per band edge
// (count + 1 edges; adjacent bands share an edge).
inline constexpr std::uint32_t kMaxPointEvaluations = 3 + static_cast<std::uint32_t>(kMaxAltitudeBands);
// Root solves: at most one v_max per point evaluation, plus the theta_best speed
// at the current condition.
inline constexpr std::uint32_t kMaxRootSolves = kMaxPointEvaluations + 1;
// Root-finding steps (Newton and bisection) of one compute_limits() call, worst case.
inline constexpr std::uint32_t kMaxRootIterations =
    kMaxPointEvaluations * kVmaxNewtonIterations + kRootBisectionIterations;

// Validity ranges of FlightCondition inputs (outside -> LimitsStatus::kInvalidInput
// with the offending field in FlightLimits::input_fault). Wide enough for any
// flight, narrow enough that a garbage sensor value is caught.
inline constexpr double kMinPressureAltitudeM = -1000.0;   // below the Dead Sea shore
inline constexpr double kMaxPressureAltitudeM = 20000.0;   // top of the ISA isothermal layer
inline constexpr double kMinOatK = 180.0;                  // -93 degC, colder than any recorded OAT
inline constexpr double kMaxOatK = 340.0;                  // +67 degC
inline constexpr double kMaxAbsIsaOffsetK = 60.0;          // |OAT - ISA| beyond this is a sensor fault
inline constexpr double kMaxTrueAirspeedMps = 200.0;       // far above any piston UAV
inline constexpr double kMinMassOfDryMass = 0.5;           // mass_kg >= 0.5 * (airframe + engine)
inline constexpr double kMaxMassOfTakeoffMass = 1.5;       // mass_kg <= 1.5 * take-off mass
inline constexpr double kMaxFuelOfCapacity = 1.25;         // fuel_kg <= 1.25 * take-off fuel

// Shortest route segment l_min a profile may give: the planner's supported
// range (planner/supported_ranges.hpp kMinSegmentM, kMaxSegmentM; the limits
// adapter checks they agree). perf_model does not depend on the planner.
inline constexpr double kMinSegmentM = 1.0;
inline constexpr double kMaxSegmentM = 1.0e5;

// Plausibility of the model's own output: the polar is incompressible and the
// propeller efficiency constant, so a full-throttle top speed at or above Mach
// 0.5 means the profile describes no piston propeller aircraft (a drag or power
// figure with a unit slip); compute_limits() then reports kImplausible and
// validate_profile() kDesignImplausible.
inline constexpr double kMaxPlausibleMach = 0.5;
inline constexpr double kRatioOfSpecificHeats = 1.4;  // dry air

// Engine health factor = measured / modelled available power. Below the lower
// bound it is clamped (engine practically out: every limit collapses anyway);
// above the upper bound the reading is rejected as implausible, because
// trusting it would raise the limits above what the engine can make.
inline constexpr double kMinHealthFactor = 0.05;
inline constexpr double kMaxHealthFactor = 1.25;
// No calibration when the model itself predicts (almost) no power there.
inline constexpr double kMinModelPowerForHealthOfSeaLevel = 0.01;

// r_min reported when no sustained level turn exists (finite, so it survives
// JSON, CAN scaling and comparisons; far larger than any planning area).
inline constexpr double kNoTurnRadiusM = 1.0e9;

// A turn is "sustained" only if n_z,max exceeds 1 by at least this much
// (r = v^2 / (g sqrt(n^2 - 1)) would otherwise exceed ~5e5 km at 50 m/s).
inline constexpr double kMinTurnLoadFactorExcess = 1.0e-9;

static_assert(kMaxAltitudeBands >= 1 && kMaxAltitudeBands <= 255, "band_count is a uint8_t");
static_assert(kRootBisectionIterations >= 53 && kRootBisectionIterations <= 200,
              "enough halvings to converge a double, few enough to stay cheap");
static_assert(kVmaxNewtonIterations >= 5 && kVmaxNewtonIterations <= 32,
              "at least the 5 steps v_max needs, few enough to stay cheap");
static_assert(kMinPressureAltitudeM < kMaxPressureAltitudeM, "altitude range");
static_assert(kMinOatK < kMaxOatK, "temperature range");
static_assert(kMinHealthFactor > 0.0 && kMinHealthFactor < 1.0 && kMaxHealthFactor > 1.0, "health range");
static_assert(kNoTurnRadiusM > 1.0e8, "sentinel must exceed any real radius");

}  // namespace perf_model
