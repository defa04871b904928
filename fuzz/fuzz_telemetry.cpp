// Fuzz target 2: telemetry decoding. Frame sequences (frame_stream.hpp) into
// a TelemetryMonitor with every decoder on (native + DroneCAN on the flight
// bus, J1939 on the engine bus), evaluated whenever a record asks for it.
// Invariants beyond "no crash, no ASan/UBSan report":
//  - every fault counter only increases;
//  - every fresh quantity lies inside its plausibility range (a value outside
//    must have been rejected and counted);
//  - a quantity that is not fresh reads as NaN (scalar fields).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "engine_monitor/telemetry_config.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "frame_stream.hpp"
#include "telemetry_test_support.hpp"

namespace {

using engine_monitor::Quantity;
using engine_monitor::TelemetryConfig;
using engine_monitor::TelemetryFaultSummary;
using engine_monitor::TelemetryMonitor;
using engine_monitor::TelemetryState;

bool in_range(double v, const engine_monitor::QuantityRange& r) { return v >= r.min && v <= r.max; }

void check_scalar(const TelemetryState& s, const TelemetryConfig& c, Quantity q, double v) {
  const engine_monitor::QuantityRange& r = c.ranges[engine_monitor::to_index(q)];
  if (s.fresh(q)) {
    UAV_FUZZ_CHECK(in_range(v, r));
  } else {
    UAV_FUZZ_CHECK(std::isnan(v));
  }
}

void check_state(const TelemetryState& s, const TelemetryConfig& c) {
  check_scalar(s, c, Quantity::kEngineSpeed, s.engine_speed_rpm);
  check_scalar(s, c, Quantity::kShaftPower, s.shaft_power_w);
  check_scalar(s, c, Quantity::kAvailablePower, s.available_power_w);
  check_scalar(s, c, Quantity::kThrottle, s.throttle_fraction);
  check_scalar(s, c, Quantity::kChtMax, s.cht_max_k);
  check_scalar(s, c, Quantity::kEgtMax, s.egt_max_k);
  check_scalar(s, c, Quantity::kOilTemp, s.oil_temp_k);
  check_scalar(s, c, Quantity::kCoolantTemp, s.coolant_temp_k);
  check_scalar(s, c, Quantity::kFuelFlow, s.fuel_flow_cm3_per_min);
  check_scalar(s, c, Quantity::kFuelRemaining, s.fuel_remaining_kg);
  check_scalar(s, c, Quantity::kStaticPressure, s.static_pressure_pa);
  check_scalar(s, c, Quantity::kOat, s.oat_k);
  check_scalar(s, c, Quantity::kTas, s.tas_mps);
  check_scalar(s, c, Quantity::kIas, s.ias_mps);
  check_scalar(s, c, Quantity::kHeading, s.heading_rad);
  for (std::size_t i = 0; i < 3U; ++i) {
    check_scalar(s, c, Quantity::kPosition, s.position_enu_m[i]);
    check_scalar(s, c, Quantity::kVelocity, s.velocity_enu_mps[i]);
    check_scalar(s, c, Quantity::kGoal, s.goal_enu_m[i]);
  }
  if (!s.fresh(Quantity::kEngineFaults)) {
    UAV_FUZZ_CHECK(s.engine_fault_flags == 0U);
  }
}

// Counters only ever increase (every counter of the summary).
void check_monotonic(const TelemetryFaultSummary& a, const TelemetryFaultSummary& b) {
  UAV_FUZZ_CHECK(b.frames >= a.frames);
  UAV_FUZZ_CHECK(b.accepted >= a.accepted);
  UAV_FUZZ_CHECK(b.dlc_errors >= a.dlc_errors);
  UAV_FUZZ_CHECK(b.crc_errors >= a.crc_errors);
  UAV_FUZZ_CHECK(b.lost >= a.lost);
  UAV_FUZZ_CHECK(b.duplicates >= a.duplicates);
  UAV_FUZZ_CHECK(b.transfer_errors >= a.transfer_errors);
  UAV_FUZZ_CHECK(b.decode_errors >= a.decode_errors);
  UAV_FUZZ_CHECK(b.range_rejected >= a.range_rejected);
  UAV_FUZZ_CHECK(b.not_available >= a.not_available);
  UAV_FUZZ_CHECK(b.sensor_errors >= a.sensor_errors);
  UAV_FUZZ_CHECK(b.stale_events >= a.stale_events);
  UAV_FUZZ_CHECK(b.frozen_events >= a.frozen_events);
  UAV_FUZZ_CHECK(b.foreign >= a.foreign);
  UAV_FUZZ_CHECK(b.invalid_frames >= a.invalid_frames);
  UAV_FUZZ_CHECK(b.error_frames >= a.error_frames);
  UAV_FUZZ_CHECK(b.bus_off_events >= a.bus_off_events);
  UAV_FUZZ_CHECK(b.error_passive_events >= a.error_passive_events);
  UAV_FUZZ_CHECK(b.error_warning_events >= a.error_warning_events);
  UAV_FUZZ_CHECK(b.restarted_events >= a.restarted_events);
  UAV_FUZZ_CHECK(b.controller_overflows >= a.controller_overflows);
  UAV_FUZZ_CHECK(b.dronecan_transfers >= a.dronecan_transfers);
  UAV_FUZZ_CHECK(b.dronecan_malformed >= a.dronecan_malformed);
  UAV_FUZZ_CHECK(b.dronecan_slots_exhausted >= a.dronecan_slots_exhausted);
  UAV_FUZZ_CHECK(b.clock_regressions >= a.clock_regressions);
  UAV_FUZZ_CHECK(b.degraded_entries >= a.degraded_entries);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The unit tests' two-bus configuration (telemetry_test_support.hpp).
  static const TelemetryConfig cfg = telemetry_test::two_bus_config();
  static TelemetryMonitor mon;  // large: static storage, re-initialised per input
  UAV_FUZZ_CHECK(mon.init(cfg) == engine_monitor::ConfigStatus::kOk);
  std::uint64_t now = 10'000'000'000ULL;
  uavfuzz::FrameStream in(data, size);
  uavfuzz::FrameRecord r;
  TelemetryFaultSummary last = mon.fault_summary();
  for (std::size_t n = 0; n < 4096U && in.next(r); ++n) {
    now += r.advance_ns;
    (void)mon.on_frame(r.port, r.frame, now);
    if (r.evaluate) {
      mon.update(now);
      check_state(mon.state(), cfg);
      const TelemetryFaultSummary s = mon.fault_summary();
      check_monotonic(last, s);
      last = s;
    }
  }
  check_monotonic(last, mon.fault_summary());
  mon.update(now);
  check_state(mon.state(), cfg);
  return 0;
}
