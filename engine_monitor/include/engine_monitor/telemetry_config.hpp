#pragma once
// Telemetry side of engine_monitor: the init-time configuration of
// TelemetryMonitor: which decoders run on
// which port, the source priority, nominal periods, plausibility ranges and
// the constants the optional decoders need (rated power, reference torque).
//
// The configuration is validated once (validate()); flight code never
// changes it afterwards.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "engine_monitor/config.hpp"
#include "engine_monitor/telemetry.hpp"

namespace engine_monitor {

// Capacities (ports, DroneCAN slots and transfer size, staleness periods):
// engine_monitor/config.hpp, the one capacity header of engine_monitor.

// --------------------------------------------------------------- messages

// Every message the monitor tracks; indexes the per-message counters and the
// freshness bit mask (bit = 1 << index).
enum class TelemetryMessage : std::uint8_t {
  // native profile (11-bit, CRC-8 + counter; hal/protocol/native_table.hpp)
  kNativeEngFast,
  kNativeEngTemp,
  kNativeEngAux,
  kNativeFuelState,
  kNativeAirData,
  kNativeAirSpeed,
  kNativeNavPos,
  kNativeNavAlt,
  kNativeNavVel,
  kNativeGoalH,
  kNativeGoalV,
  // DroneCAN (29-bit)
  kDroneCanIceStatus,
  kDroneCanStaticPressure,
  kDroneCanStaticTemperature,
  // J1939 (29-bit)
  kJ1939Eec1,
  kJ1939Et1,
  kJ1939Amb,
  kJ1939Lfe,
  kCount
};
inline constexpr std::size_t kTelemetryMessageCount = static_cast<std::size_t>(TelemetryMessage::kCount);
static_assert(kTelemetryMessageCount <= 32, "freshness mask is 32 bits");

[[nodiscard]] constexpr std::size_t to_index(TelemetryMessage m) noexcept { return static_cast<std::size_t>(m); }
[[nodiscard]] constexpr std::uint32_t bit(TelemetryMessage m) noexcept { return 1U << to_index(m); }

[[nodiscard]] constexpr const char* to_string(TelemetryMessage m) noexcept {
  switch (m) {
    case TelemetryMessage::kNativeEngFast: return "native.ENG_FAST";
    case TelemetryMessage::kNativeEngTemp: return "native.ENG_TEMP";
    case TelemetryMessage::kNativeEngAux: return "native.ENG_AUX";
    case TelemetryMessage::kNativeFuelState: return "native.FUEL_STATE";
    case TelemetryMessage::kNativeAirData: return "native.AIR_DATA";
    case TelemetryMessage::kNativeAirSpeed: return "native.AIR_SPEED";
    case TelemetryMessage::kNativeNavPos: return "native.NAV_POS";
    case TelemetryMessage::kNativeNavAlt: return "native.NAV_ALT";
    case TelemetryMessage::kNativeNavVel: return "native.NAV_VEL";
    case TelemetryMessage::kNativeGoalH: return "native.MSN_GOAL_H";
    case TelemetryMessage::kNativeGoalV: return "native.MSN_GOAL_V";
    case TelemetryMessage::kDroneCanIceStatus: return "dronecan.ice.reciprocating.Status";
    case TelemetryMessage::kDroneCanStaticPressure: return "dronecan.air_data.StaticPressure";
    case TelemetryMessage::kDroneCanStaticTemperature: return "dronecan.air_data.StaticTemperature";
    case TelemetryMessage::kJ1939Eec1: return "j1939.EEC1";
    case TelemetryMessage::kJ1939Et1: return "j1939.ET1";
    case TelemetryMessage::kJ1939Amb: return "j1939.AMB";
    case TelemetryMessage::kJ1939Lfe: return "j1939.LFE";
    case TelemetryMessage::kCount: break;
  }
  return "unknown";
}

[[nodiscard]] constexpr TelemetrySource source_of(TelemetryMessage m) noexcept {
  if (to_index(m) <= to_index(TelemetryMessage::kNativeGoalV)) {
    return TelemetrySource::kNative;
  }
  if (to_index(m) <= to_index(TelemetryMessage::kDroneCanStaticTemperature)) {
    return TelemetrySource::kDroneCan;
  }
  return TelemetrySource::kJ1939;
}

// ------------------------------------------------------------ degraded reasons

// Why TelemetryMonitor::degraded() is true (bit mask). The first four are the
// inputs the limits need; TelemetryConfig::required selects which count.
namespace degraded_reason {
inline constexpr std::uint16_t kEnginePower = 1U << 0U;     // neither shaft nor available power fresh
inline constexpr std::uint16_t kEngineState = 1U << 1U;
inline constexpr std::uint16_t kStaticPressure = 1U << 2U;
inline constexpr std::uint16_t kOat = 1U << 3U;
inline constexpr std::uint16_t kBusOff = 1U << 4U;          // a port carrying an active decoder is bus-off
inline constexpr std::uint16_t kNotConfigured = 1U << 5U;   // init() not called or config rejected
inline constexpr std::uint16_t kInputs = kEnginePower | kEngineState | kStaticPressure | kOat;
}  // namespace degraded_reason

// ------------------------------------------------------------------ config

struct PortDecoders {
  bool native = false;    // 11-bit native profile
  bool dronecan = false;  // 29-bit DroneCAN
  bool j1939 = false;     // 29-bit J1939 (normally a separate engine interface)
};

struct QuantityRange {
  double min = 0.0;
  double max = 0.0;
};

// Plausibility ranges, applied after scaling (SI). A value outside is
// rejected (not stored) and counted; the quantity then ages normally.
[[nodiscard]] constexpr std::array<QuantityRange, kQuantityCount> default_quantity_ranges() noexcept {
  std::array<QuantityRange, kQuantityCount> r{};
  r[to_index(Quantity::kEngineSpeed)] = {0.0, 12000.0};
  r[to_index(Quantity::kShaftPower)] = {0.0, 600.0e3};  // the native signal's span is 655 kW
  r[to_index(Quantity::kAvailablePower)] = {0.0, 600.0e3};
  r[to_index(Quantity::kThrottle)] = {0.0, 1.0};
  r[to_index(Quantity::kEngineState)] = {0.0, 3.0};
  r[to_index(Quantity::kEngineFaults)] = {0.0, static_cast<double>(engine_fault::kAll)};
  r[to_index(Quantity::kEngineWarnings)] = {0.0, static_cast<double>(engine_warning::kAll)};
  r[to_index(Quantity::kChtMax)] = {200.0, 800.0};
  r[to_index(Quantity::kEgtMax)] = {200.0, 1600.0};
  r[to_index(Quantity::kOilTemp)] = {200.0, 500.0};
  r[to_index(Quantity::kCoolantTemp)] = {200.0, 450.0};
  r[to_index(Quantity::kFuelFlow)] = {0.0, 20000.0};  // cm3/min (1200 L/h)
  r[to_index(Quantity::kFuelRemaining)] = {0.0, 2000.0};
  r[to_index(Quantity::kStaticPressure)] = {5000.0, 110000.0};  // ~20 km .. below sea level
  r[to_index(Quantity::kOat)] = {180.0, 340.0};                 // same span as the model accepts
  r[to_index(Quantity::kTas)] = {0.0, 200.0};
  r[to_index(Quantity::kIas)] = {0.0, 200.0};
  r[to_index(Quantity::kPosition)] = {-1.0e6, 1.0e6};  // each component
  r[to_index(Quantity::kVelocity)] = {-200.0, 200.0};  // each component
  r[to_index(Quantity::kHeading)] = {0.0, 6.2832};  // 2 pi rounded up: 360 deg passes
  r[to_index(Quantity::kGoal)] = {-1.0e6, 1.0e6};
  r[to_index(Quantity::kWind)] = {-31.75, 31.75};  // each component: the native signal's span
  return r;
}

inline constexpr std::uint64_t kMsToNs = 1'000'000ULL;

struct DroneCanConfig {
  static constexpr std::uint8_t kAnyNode = 0;
  static constexpr std::uint8_t kAnyEcu = 0xFF;
  std::uint8_t engine_node_id = kAnyNode;    // node publishing 1120 (0 = any)
  std::uint8_t ecu_index = kAnyEcu;          // 1120 ecu_index to accept (0xFF = any)
  std::uint8_t air_data_node_id = kAnyNode;  // node publishing 1028/1029 (0 = any)
  // Shaft power estimate = engine_load_percent / 100 x rated power. NaN: no
  // estimate (DroneCAN then supplies no power).
  double rated_power_w = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t ice_status_period_ns = 200 * kMsToNs;
  std::uint64_t static_pressure_period_ns = 100 * kMsToNs;
  std::uint64_t static_temperature_period_ns = 100 * kMsToNs;
};

struct J1939Config {
  static constexpr std::uint16_t kAnySource = 0xFFFF;
  std::uint16_t engine_source_address = 0x00;  // engine #1; kAnySource = accept any SA
  bool lfe_enabled = true;                      // decode LFE (fuel rate, throttle)
  // Shaft power estimate = (actual % - friction %) / 100 x reference torque x
  // omega (SPN 513, SPN 514, SPN 544 as constants from the engine's data
  // sheet). NaN reference torque: J1939 supplies no power.
  double reference_torque_nm = std::numeric_limits<double>::quiet_NaN();
  double friction_torque_percent = 0.0;
  // J1939 has no engine state: RUNNING when engine speed >= this, else STOPPED
  // (marked estimated).
  double running_speed_rpm = 400.0;
  std::uint64_t eec1_period_ns = 50 * kMsToNs;
  std::uint64_t et1_period_ns = 1000 * kMsToNs;
  std::uint64_t amb_period_ns = 1000 * kMsToNs;
  std::uint64_t lfe_period_ns = 100 * kMsToNs;
};

struct NativeConfig {
  // First id of the native block; a multiple of 0x40 in 0x000..0x7C0
  // (hal::native::Codec::set_id_base).
  std::uint16_t base_id = 0x300;
  // AIR_DATA with OatSource = ISA_ASSUMED carries no measurement: by default
  // it counts as "OAT not available" (the model's ISA assumption can be
  // optimistic on a hot day). true: use it, marked estimated.
  bool accept_isa_assumed_oat = false;
};

struct TelemetryConfig {
  std::uint8_t port_count = 1;
  std::array<PortDecoders, kTelemetryMaxPorts> ports{{{true, false, false}}};
  // Highest first; must be a permutation of native, DroneCAN, J1939.
  std::array<TelemetrySource, kTelemetrySourceCount> source_priority{
      TelemetrySource::kNative, TelemetrySource::kDroneCan, TelemetrySource::kJ1939};
  NativeConfig native{};
  DroneCanConfig dronecan{};
  J1939Config j1939{};
  std::array<QuantityRange, kQuantityCount> ranges = default_quantity_ranges();
  // Shaft power counts as full-throttle available power at or above this throttle.
  double full_throttle_fraction = 0.95;
  // Inputs whose absence makes the monitor degraded (degraded_reason bits).
  std::uint16_t required = degraded_reason::kInputs;
};

enum class ConfigStatus : std::uint8_t {
  kOk,
  kBadPortCount,      // 0 or > kTelemetryMaxPorts
  kNoDecoder,         // no decoder enabled on any port
  kBadPriority,       // source_priority is not a permutation
  kBadPeriod,         // a nominal period of an enabled decoder is 0 or > 60 s
  kBadRange,          // min > max or NaN in a plausibility range
  kBadRatedPower,     // rated power / reference torque not NaN and not > 0
  kBadNodeId,         // DroneCAN node id > 127
  kBadThreshold,      // full_throttle_fraction / running_speed_rpm out of range
  kBadRequiredMask,   // required has bits outside degraded_reason::kInputs
  kBadNativeBase,     // base_id rejected by hal::native::Codec::set_id_base
};

[[nodiscard]] constexpr const char* to_string(ConfigStatus s) noexcept {
  switch (s) {
    case ConfigStatus::kOk: return "ok";
    case ConfigStatus::kBadPortCount: return "port_count must be 1..kTelemetryMaxPorts";
    case ConfigStatus::kNoDecoder: return "no decoder enabled on any port";
    case ConfigStatus::kBadPriority: return "source_priority must list native, dronecan, j1939 once each";
    case ConfigStatus::kBadPeriod: return "nominal period must be 1 ns .. 60 s";
    case ConfigStatus::kBadRange: return "plausibility range needs finite min <= max";
    case ConfigStatus::kBadRatedPower: return "rated power / reference torque must be NaN (unused) or > 0";
    case ConfigStatus::kBadNodeId: return "DroneCAN node id must be 0 (any) or 1..127";
    case ConfigStatus::kBadThreshold: return "full_throttle_fraction must be in (0, 1], running_speed_rpm >= 0";
    case ConfigStatus::kBadRequiredMask: return "required may only contain degraded_reason input bits";
    case ConfigStatus::kBadNativeBase: return "native base_id must be a multiple of 0x40 in 0x000..0x7C0";
  }
  return "unknown";
}

[[nodiscard]] ConfigStatus validate(const TelemetryConfig& cfg) noexcept;

// Which decoders run on at least one of the configured ports.
struct DecodersInUse {
  bool native = false;
  bool dronecan = false;
  bool j1939 = false;
};
[[nodiscard]] DecodersInUse decoders_in_use(const TelemetryConfig& cfg) noexcept;

}  // namespace engine_monitor
