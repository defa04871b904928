#pragma once
// Fault schedule of a simulated flight: what goes wrong, when (host code).
// A schedule is plain data; the TOML loader (sim_bus_config,
// load_fault_schedule) fills it from scenarios/faults/*.toml and the
// Simulation injects it. docs/simulator.md describes the file format.
//
// Fault kinds, by where they act:
//  - on one periodic message the simulator publishes: stop it, freeze its
//    counter, corrupt its CRC-8 (every n-th frame), send raw not-available
//    patterns in some or all of its value signals;
//  - on the bus: error frames of a class at a rate, bus-off of the planner's
//    controller (and restart at the end), a flood of foreign frames, TX
//    refusals on the planner's port (kRetryLater, lockstep only);
//  - on the truth models: engine power loss by a fraction (recovering at the
//    end if it has one), engine failure, CHT overheat (cooling loss), OAT
//    step, hot-day offset (absolute ISA offset).
// Interval faults act for start <= t < end; events (failure, OAT step, hot
// day) act once at start.
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hal/protocol/native.hpp"
#include "sim_bus/air_data.hpp"
#include "sim_bus/atmosphere.hpp"
#include "sim_bus/engine.hpp"

namespace sim_bus {

inline constexpr std::uint64_t kForeverNs = std::numeric_limits<std::uint64_t>::max();
inline constexpr double kMaxFaultRateHz = 20000.0;

enum class FaultType : std::uint8_t {
  kStopMessage,
  kFreezeCounter,
  kCorruptCrc,
  kNotAvailable,
  kErrorFrames,
  kBusOff,
  kFlood,
  kTxBusy,
  kEnginePowerLoss,
  kEngineFailure,
  kChtOverheat,
  kOatStep,
  kHotDay,
};
inline constexpr std::size_t kFaultTypeCount = 13;

// The names used in schedule files ("stop_message", ...).
[[nodiscard]] const char* to_string(FaultType t) noexcept;
[[nodiscard]] bool parse_fault_type(std::string_view name, FaultType& out) noexcept;
[[nodiscard]] bool is_message_fault(FaultType t) noexcept;
[[nodiscard]] bool is_event_fault(FaultType t) noexcept;  // acts once, has no end

// Error-frame classes by name ("bus_off", "crtl_passive", ...) -> id class
// bits and payload, as linux/can/error.h codes them.
struct ErrorFrameKind {
  const char* name;
  std::uint32_t err_class;
  std::uint8_t data1;  // CRTL status byte
};
[[nodiscard]] const ErrorFrameKind* find_error_frame_kind(std::string_view name) noexcept;
[[nodiscard]] std::string error_frame_kind_names();

struct FaultSpec {
  FaultType type = FaultType::kStopMessage;
  std::uint64_t start_ns = 0;
  std::uint64_t end_ns = kForeverNs;  // exclusive
  hal::native::MsgId message = hal::native::MsgId::kEngFast;
  std::uint32_t signal_mask = 0;  // kNotAvailable: bit i = signal i of the message; 0 = all value signals
  std::uint32_t every_n = 1;      // kCorruptCrc
  double rate_hz = 0.0;           // kFlood, kErrorFrames (0 = a single frame at the start)
  std::uint32_t error_class = hal::kCanErrBusOff;  // kErrorFrames
  std::array<std::uint8_t, 8> error_data{};
  double fraction = 0.0;  // power loss fraction, cooling loss, TX refusal probability
  double value_k = 0.0;   // OAT step delta, hot-day offset
  bool extended = true;   // kFlood: 29-bit ids aliasing the native block; false: foreign 11-bit ids
  std::string label;      // for reports, e.g. "fault[2] stop_message ENG_FAST"
};

enum class FaultSpecStatus : std::uint8_t {
  kOk,
  kBadInterval,   // end <= start
  kBadMessage,    // not a periodic message the simulator publishes
  kBadSignal,     // signal mask names no value signal of the message
  kBadEveryN,
  kBadRate,
  kBadFraction,
  kBadValue,
  kMissingRate,   // flood needs a rate
};
[[nodiscard]] const char* to_string(FaultSpecStatus s) noexcept;
[[nodiscard]] FaultSpecStatus validate(const FaultSpec& f) noexcept;

// Messages the simulator publishes (the planner's inputs), in publish order.
inline constexpr std::array<hal::native::MsgId, 13> kPublishedMessages{{
    hal::native::MsgId::kEngFast, hal::native::MsgId::kEngTemp, hal::native::MsgId::kEngAux,
    hal::native::MsgId::kFuelState, hal::native::MsgId::kAirData, hal::native::MsgId::kAirSpeed,
    hal::native::MsgId::kNavPos, hal::native::MsgId::kNavAlt, hal::native::MsgId::kNavVel,
    hal::native::MsgId::kMsnGoalH, hal::native::MsgId::kMsnGoalV,
    // event messages of the autopilot, published by the simulator as well
    hal::native::MsgId::kPlnRouteReq, hal::native::MsgId::kPlnRouteAck,
}};
[[nodiscard]] bool is_published_periodic(hal::native::MsgId m) noexcept;
// MsgId by DBC name ("ENG_FAST"); false if unknown.
[[nodiscard]] bool parse_message_name(std::string_view name, hal::native::MsgId& out) noexcept;
// Index of a signal of message m by DBC name; -1 if none.
[[nodiscard]] int signal_index(hal::native::MsgId m, std::string_view name) noexcept;

// Truth-model options a schedule may set (the conditions of the flight).
struct TruthOptions {
  std::optional<std::uint64_t> seed;
  std::optional<LapseLaw> lapse;
  std::optional<InversionLayer> inversion;
  std::optional<double> sea_level_pressure_pa;
  // The day's temperature offset from ISA from the start (an engine-out
  // study case as a lockstep run; the hot_day fault changes it later).
  std::optional<double> isa_offset_k;
  std::optional<AirDataConfig> air_data;
  // Steady wind, the air mass's velocity over the ground [east, north] m/s.
  std::optional<std::array<double, 2>> wind_en_mps;
};

struct FaultSchedule {
  std::string name;
  std::string description;
  std::string source;  // file it came from
  TruthOptions truth;
  std::vector<FaultSpec> faults;
};

}  // namespace sim_bus
