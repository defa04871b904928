#pragma once
// engine_monitor (telemetry) capacities: the monitor's ports, DroneCAN
// slots and transfer buffer, and the staleness rule. One place, checked with
// static_assert. (The performance model's band table, iteration budgets and
// input ranges are perf_model/config.hpp.)
#include <cstddef>
#include <cstdint>

namespace engine_monitor {

// Telemetry (TelemetryMonitor, telemetry_config.hpp):
// CAN interfaces one monitor listens to (e.g. can0 flight bus, can1 engine).
inline constexpr std::size_t kTelemetryMaxPorts = 4;
// DroneCAN (data type, source node) pairs tracked per port. The three types
// from one ECU and one air-data node need 3; the rest is headroom for
// redundant nodes. When full, a new pair is dropped and counted
// (RxStatus::kSlotsExhausted) unless a slot has been silent for 2 s.
inline constexpr std::size_t kDroneCanRxSlots = 8;
// Largest DroneCAN transfer payload (ICE status with 16 cylinders = 195 B).
inline constexpr std::size_t kDroneCanTransferCapacity = 195;
// Staleness: no accepted frame for this many nominal periods.
inline constexpr std::uint32_t kStalePeriods = 3;

static_assert(kTelemetryMaxPorts >= 1 && kTelemetryMaxPorts <= 8, "port bitmasks are 8 bits");
static_assert(kDroneCanRxSlots >= 3 && kDroneCanRxSlots <= 64, "slot search is linear");
static_assert(kStalePeriods >= 2, "one lost frame must not make an input stale");

}  // namespace engine_monitor
