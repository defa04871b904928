// FlightCondition from telemetry, and live-or-fallback limits selection.
#include "engine_monitor/telemetry_limits.hpp"

namespace engine_monitor {

perf_model::FlightCondition make_flight_condition(const TelemetryState& s, double full_throttle_fraction) noexcept {
  perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
  if (s.fresh(Quantity::kStaticPressure)) {
    c.static_pressure_pa = s.static_pressure_pa;
  }
  if (s.fresh(Quantity::kOat)) {
    c.oat_k = s.oat_k;
  }
  if (s.fresh(Quantity::kTas)) {
    c.tas_mps = s.tas_mps;
  }
  if (s.fresh(Quantity::kFuelRemaining)) {
    c.fuel_kg = s.fuel_remaining_kg;
  }
  const QuantityMeta& avail = s.info(Quantity::kAvailablePower);
  const QuantityMeta& shaft = s.info(Quantity::kShaftPower);
  if (avail.validity == QuantityValidity::kFresh && !avail.estimated) {
    c.measured_power_w = s.available_power_w;
  } else if (shaft.validity == QuantityValidity::kFresh && !shaft.estimated && s.fresh(Quantity::kThrottle) &&
             s.throttle_fraction >= full_throttle_fraction) {
    c.measured_power_w = s.shaft_power_w;  // at (nearly) full throttle shaft power is the available power
  }
  return c;
}

perf_model::LimitsStatus limits_from_telemetry(const perf_model::Profile& profile, const TelemetryMonitor& monitor,
                                               perf_model::FlightLimits& out, LimitsOrigin& origin) noexcept {
  if (monitor.degraded()) {
    origin = LimitsOrigin::kFallback;
    perf_model::make_fallback_limits(profile, out);
    return out.status;
  }
  origin = LimitsOrigin::kLive;
  return perf_model::compute_limits(
      profile, make_flight_condition(monitor.state(), monitor.config().full_throttle_fraction), out);
}

}  // namespace engine_monitor
