#pragma once
// From telemetry to the performance model (perf_model): the FlightCondition
// built from fresh quantities only, and the per-cycle choice between live
// limits (compute_limits) and the profile's conservative fallback
// (make_fallback_limits) when the monitor is degraded.
#include "perf_model/flight_limits.hpp"
#include "perf_model/performance_model.hpp"
#include "perf_model/profile.hpp"
#include "engine_monitor/telemetry.hpp"
#include "engine_monitor/telemetry_monitor.hpp"

namespace engine_monitor {

// Every field NaN unless its quantity is fresh:
//  static_pressure_pa <- static_pressure_pa (fallback-grade values included)
//  oat_k              <- oat_k
//  tas_mps            <- tas_mps
//  fuel_kg            <- fuel_remaining_kg (mass_kg stays NaN: the model derives it)
//  measured_power_w   <- the engine's full-throttle power, and only that:
//                        available_power_w (native ENG_AUX MaxAvailablePower) if
//                        fresh and measured; else shaft_power_w if fresh, measured
//                        and throttle_fraction >= full_throttle_fraction. Estimated
//                        powers (DroneCAN load x rated, J1939 torque x speed, native
//                        PowerSource ECU_MODEL/ESTIMATED) never calibrate the model.
//  altitude_m, isa_offset_k: NaN (no pressure-altitude source on the bus; the
//                        model uses static pressure and OAT).
[[nodiscard]] perf_model::FlightCondition make_flight_condition(const TelemetryState& s,
                                                                double full_throttle_fraction) noexcept;

enum class LimitsOrigin : std::uint8_t { kLive, kFallback };

// This cycle's limits: make_fallback_limits() when monitor.degraded(), else
// compute_limits() on make_flight_condition(). `origin` says which was used
// (compute_limits may itself fall back on invalid input: see out.status).
// Cost: that of compute_limits / make_fallback_limits; no heap.
perf_model::LimitsStatus limits_from_telemetry(const perf_model::Profile& profile, const TelemetryMonitor& monitor,
                                               perf_model::FlightLimits& out, LimitsOrigin& origin) noexcept;

}  // namespace engine_monitor
