#pragma once
// TelemetryState: what the onboard loop knows about the engine, the air and
// the vehicle after the last TelemetryMonitor::update(). Plain data, SI units
// in every name, NaN = not available (never received, sender said "n/a",
// stale, or out of range). Each quantity carries its own metadata: the
// monotonic time of its last valid value (the age survives a NaN), which
// decoder supplied it and whether that value is an estimate.
//
// The firmware reads this struct; only TelemetryMonitor writes it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

namespace engine_monitor {

// Where a quantity came from. The order of the enumerators is not the
// priority: that is TelemetryConfig::source_priority (default native >
// DroneCAN > J1939).
enum class TelemetrySource : std::uint8_t { kNone = 0, kNative = 1, kDroneCan = 2, kJ1939 = 3 };
inline constexpr std::size_t kTelemetrySourceCount = 3;  // kNative..kJ1939

[[nodiscard]] constexpr const char* to_string(TelemetrySource s) noexcept {
  switch (s) {
    case TelemetrySource::kNone: return "none";
    case TelemetrySource::kNative: return "native";
    case TelemetrySource::kDroneCan: return "dronecan";
    case TelemetrySource::kJ1939: return "j1939";
  }
  return "unknown";
}

// DroneCAN ice.reciprocating.Status coding (also used by the native ENG_FAST
// frame), plus kUnknown for "no valid value".
enum class EngineState : std::uint8_t { kStopped = 0, kStarting = 1, kRunning = 2, kFault = 3, kUnknown = 0xFF };

[[nodiscard]] constexpr const char* to_string(EngineState s) noexcept {
  switch (s) {
    case EngineState::kStopped: return "stopped";
    case EngineState::kStarting: return "starting";
    case EngineState::kRunning: return "running";
    case EngineState::kFault: return "fault";
    case EngineState::kUnknown: return "unknown";
  }
  return "unknown";
}

// Engine fault flags (TelemetryState::engine_fault_flags; native ENG_FAST,
// DroneCAN flags). A DroneCAN flag whose *_SUPPORTED bit is clear is never
// reported.
namespace engine_fault {
inline constexpr std::uint16_t kGeneralError = 1U << 0U;
inline constexpr std::uint16_t kDetonation = 1U << 1U;
inline constexpr std::uint16_t kMisfire = 1U << 2U;
inline constexpr std::uint16_t kOverheat = 1U << 3U;
inline constexpr std::uint16_t kCrankshaftSensor = 1U << 4U;
inline constexpr std::uint16_t kAll = 0x1FU;
}  // namespace engine_fault

// Engine warning flags (TelemetryState::engine_warning_flags; native ENG_AUX,
// DroneCAN flags). Kept apart from the faults because they travel in another
// native message and go stale on their own.
namespace engine_warning {
inline constexpr std::uint16_t kOilPressureLow = 1U << 0U;
inline constexpr std::uint16_t kFuelPressureLow = 1U << 1U;
inline constexpr std::uint16_t kAll = 0x3U;
}  // namespace engine_warning

// One entry per quantity of TelemetryState; indexes TelemetryState::meta.
enum class Quantity : std::uint8_t {
  kEngineSpeed,
  kShaftPower,
  kAvailablePower,
  kThrottle,
  kEngineState,
  kEngineFaults,
  kEngineWarnings,
  kChtMax,
  kEgtMax,
  kOilTemp,
  kCoolantTemp,
  kFuelFlow,
  kFuelRemaining,
  kStaticPressure,
  kOat,
  kTas,
  kIas,
  kPosition,
  kVelocity,
  kHeading,
  kGoal,
  kWind,  // air mass velocity over the ground (east, north); optional: never a degraded reason
  kCount
};
inline constexpr std::size_t kQuantityCount = static_cast<std::size_t>(Quantity::kCount);

[[nodiscard]] constexpr std::size_t to_index(Quantity q) noexcept { return static_cast<std::size_t>(q); }

[[nodiscard]] constexpr const char* to_string(Quantity q) noexcept {
  switch (q) {
    case Quantity::kEngineSpeed: return "engine_speed_rpm";
    case Quantity::kShaftPower: return "shaft_power_w";
    case Quantity::kAvailablePower: return "available_power_w";
    case Quantity::kThrottle: return "throttle_fraction";
    case Quantity::kEngineState: return "engine_state";
    case Quantity::kEngineFaults: return "engine_fault_flags";
    case Quantity::kEngineWarnings: return "engine_warning_flags";
    case Quantity::kChtMax: return "cht_max_k";
    case Quantity::kEgtMax: return "egt_max_k";
    case Quantity::kOilTemp: return "oil_temp_k";
    case Quantity::kCoolantTemp: return "coolant_temp_k";
    case Quantity::kFuelFlow: return "fuel_flow_cm3_per_min";
    case Quantity::kFuelRemaining: return "fuel_remaining_kg";
    case Quantity::kStaticPressure: return "static_pressure_pa";
    case Quantity::kOat: return "oat_k";
    case Quantity::kTas: return "tas_mps";
    case Quantity::kIas: return "ias_mps";
    case Quantity::kPosition: return "position_enu_m";
    case Quantity::kVelocity: return "velocity_enu_mps";
    case Quantity::kHeading: return "heading_rad";
    case Quantity::kGoal: return "goal_enu_m";
    case Quantity::kWind: return "wind_en_mps";
    case Quantity::kCount: break;
  }
  return "unknown";
}

enum class QuantityValidity : std::uint8_t {
  kMissing,       // no valid value ever received from any active source
  kFresh,         // value usable: last valid value younger than its stale timeout
  kNotAvailable,  // the freshest source reports "not available" (raw all-ones / NaN)
  kStale,         // last valid value older than its stale timeout (3 nominal periods)
};

[[nodiscard]] constexpr const char* to_string(QuantityValidity v) noexcept {
  switch (v) {
    case QuantityValidity::kMissing: return "missing";
    case QuantityValidity::kFresh: return "fresh";
    case QuantityValidity::kNotAvailable: return "not-available";
    case QuantityValidity::kStale: return "stale";
  }
  return "unknown";
}

struct QuantityMeta {
  std::uint64_t updated_ns = 0;  // monotonic time of the last valid value (see has_value)
  bool has_value = false;        // a valid value was received at some time
  TelemetrySource source = TelemetrySource::kNone;  // who supplied that value
  QuantityValidity validity = QuantityValidity::kMissing;
  bool estimated = false;  // derived, not measured (e.g. DroneCAN load x rated power)
  bool coarse = false;     // fallback-grade value (J1939 AMB / DroneCAN ECU baro as static pressure)
};

struct TelemetryState {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // Engine
  double engine_speed_rpm = kNaN;
  double shaft_power_w = kNaN;
  double available_power_w = kNaN;  // full-throttle power the engine can give now
  double throttle_fraction = kNaN;  // 0..1
  EngineState engine_state = EngineState::kUnknown;
  std::uint16_t engine_fault_flags = 0;    // engine_fault::k*; 0 unless fresh
  std::uint16_t engine_warning_flags = 0;  // engine_warning::k*; 0 unless fresh
  double cht_max_k = kNaN;
  double egt_max_k = kNaN;
  double oil_temp_k = kNaN;
  double coolant_temp_k = kNaN;
  double fuel_flow_cm3_per_min = kNaN;
  double fuel_remaining_kg = kNaN;
  bool fuel_low = false;  // fuel system's low-fuel warning; false unless kFuelRemaining is fresh
  // Air data
  double static_pressure_pa = kNaN;
  double oat_k = kNaN;
  double tas_mps = kNaN;
  double ias_mps = kNaN;
  // Navigation (local ENU frame of the mission) and goal
  std::array<double, 3> position_enu_m{kNaN, kNaN, kNaN};
  std::array<double, 3> velocity_enu_mps{kNaN, kNaN, kNaN};
  double heading_rad = kNaN;  // ground-track heading, clockwise from north, 0..2 pi
  std::array<double, 3> goal_enu_m{kNaN, kNaN, kNaN};
  std::uint32_t goal_id = 0;  // 0 unless meta[kGoal] is fresh (a new id = a new goal)
  // Wind: velocity of the air mass over the ground (east, north), from the
  // air-data computer's estimate (AIR_SPEED.WindEast/North).
  std::array<double, 2> wind_en_mps{kNaN, kNaN};

  std::array<QuantityMeta, kQuantityCount> meta{};
  std::uint64_t evaluated_ns = 0;  // now_ns of the update() that produced this state

  [[nodiscard]] const QuantityMeta& info(Quantity q) const noexcept { return meta[to_index(q)]; }
  [[nodiscard]] bool fresh(Quantity q) const noexcept {
    return meta[to_index(q)].validity == QuantityValidity::kFresh;
  }
  // Age of the last valid value at evaluated_ns; UINT64_MAX when never received.
  [[nodiscard]] std::uint64_t age_ns(Quantity q) const noexcept {
    const QuantityMeta& m = meta[to_index(q)];
    if (!m.has_value) {
      return std::numeric_limits<std::uint64_t>::max();
    }
    return evaluated_ns >= m.updated_ns ? evaluated_ns - m.updated_ns : 0U;
  }
};

}  // namespace engine_monitor
