#pragma once
// Native bus profile: message ids, typed structs and the table-driven codec.
// Flight code: no heap, no exceptions, every call O(signals of one message).
//
// Usage (receiver):
//   hal::native::Codec codec;                      // id base 0x300
//   hal::native::EngFast ef;  hal::native::DecodeInfo info;
//   switch (codec.decode(frame, ef, info)) { case DecodeStatus::kOk: ... }
// or dispatch first:  MsgId id; if (codec.identify(frame, id) == DecodeStatus::kOk) ...
//
// Usage (sender):
//   hal::native::TxCounters counters;               // one rolling counter per id
//   CanFrame f; codec.encode(limits_a, counters.next(MsgId::kPlnLimitsA), f);
//
// Physical <-> raw rules (the same for every signal, driven by native_table.hpp):
//  - encode: NaN -> the NA pattern; a value outside [min, max] (or +-inf) is
//    clamped to the nearest bound and reported as kSaturated (frame still
//    produced); otherwise raw = round_half_away((phys - offset) / factor).
//    Integers/enums/flags outside their range -> kInvalidValue, no frame.
//  - decode: NA pattern -> NaN (bit set in DecodeInfo::na_mask);
//    phys = raw * factor + offset; raws outside the [min, max] range (and
//    enum codes not in the value table) are still returned but flagged in
//    DecodeInfo::out_of_range_mask and the status is kOutOfRange.
//  - protected frames (all periodic ones and ROUTE_REQ/ACK): Counter in byte 6
//    bits 0-3, Crc8 = CRC-8/SAE-J1850 over [id & 0xFF, id >> 8, data[0..6]]
//    in byte 7, checked before anything else is decoded.
//  - DLC must equal the table's DLC exactly; reserved bits are sent as 0 and
//    ignored on receive.
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/protocol/native_table.hpp"

namespace hal::native {

// Table index of every message (not the CAN id: see Codec::can_id()).
enum class MsgId : std::uint8_t {
  kPlnLimitsA = 0,
  kPlnLimitsB,
  kPlnRouteReq,
  kPlnRouteAck,
  kEngFast,
  kEngTemp,
  kEngAux,
  kFuelState,
  kAirData,
  kAirSpeed,
  kNavPos,
  kNavAlt,
  kNavVel,
  kMsnGoalH,
  kMsnGoalV,
  kPlnRouteHdr,
  kPlnRouteOrigin,
  kPlnRouteWp,
  kPlnRouteEnd,
  kPlnHeartbeat,
};
inline constexpr std::size_t kMessageCount = kMessages.size();
static_assert(static_cast<std::size_t>(MsgId::kPlnHeartbeat) + 1U == kMessageCount);

[[nodiscard]] constexpr const MessageDef& message_def(MsgId m) noexcept {
  return kMessages[static_cast<std::size_t>(m)];
}
[[nodiscard]] constexpr std::span<const SignalDef> message_signals(MsgId m) noexcept {
  const MessageDef& d = message_def(m);
  return std::span<const SignalDef>(kSignals.data() + d.signals_begin, d.signals_count);
}
[[nodiscard]] constexpr const char* to_string(MsgId m) noexcept { return message_def(m).name; }
// Signal of a message by its DBC name; nullptr if there is none. O(signals).
[[nodiscard]] constexpr const SignalDef* find_signal(MsgId m, std::string_view name) noexcept {
  for (const SignalDef& s : message_signals(m)) {
    if (std::string_view(s.name) == name) {
      return &s;
    }
  }
  return nullptr;
}
// Stale after this long without an accepted frame (0 = event message, not monitored).
[[nodiscard]] constexpr std::uint64_t stale_timeout_ns(MsgId m) noexcept {
  return static_cast<std::uint64_t>(message_def(m).stale_timeout_ms) * 1'000'000ULL;
}
[[nodiscard]] constexpr std::uint64_t period_ns(MsgId m) noexcept {
  return static_cast<std::uint64_t>(message_def(m).period_ms) * 1'000'000ULL;
}

// ---- enumerations (codes = the DBC VAL_ tables) --------------------------------
enum class LimitsSource : std::uint8_t { kLive = 0, kFallbackTable = 1, kOverride = 2 };
enum class RouteRequestType : std::uint8_t { kResend = 0, kReplanNow = 1 };
enum class RouteAckStatus : std::uint8_t {
  kAccepted = 0,
  kCrcError = 1,
  kIncompleteTimeout = 2,
  kSequenceError = 3,  // waypoint index gap / frame out of order
  kRejectedLimits = 4,  // route violates the published limits (receiver's own check)
  kRejectedFormat = 5,  // malformed content: NA coordinates, END mismatch, missing ORIGIN
  kRejectedCapacity = 6,  // more waypoints than the receiver can hold
  kRejectedOther = 7,
};
enum class EngineState : std::uint8_t { kStopped = 0, kStarting = 1, kRunning = 2, kFault = 3 };
enum class PowerSource : std::uint8_t { kMeasured = 0, kEcuModel = 1, kEstimated = 2, kNotAvailable = 3 };
enum class FuelSource : std::uint8_t { kGauged = 0, kFlowIntegrated = 1, kEstimated = 2, kNotAvailable = 3 };
enum class OatSource : std::uint8_t { kExternalProbe = 0, kSensorDie = 1, kIsaAssumed = 2, kNotAvailable = 3 };
enum class NavStatus : std::uint8_t { kInvalid = 0, kDegraded = 1, kValid = 2 };
enum class ReplanReason : std::uint8_t {
  kStartOfFlight = 0,
  kLimitsChanged = 1,
  kRouteViolatesLimits = 2,
  kNewGoal = 3,
  kFallbackEntered = 4,
  kOperatorRequest = 5,
  kEngineOut = 6,  // an emergency glide route (PLN_ROUTE_HDR.EmergencyRoute = 1)
  // An escape hold: no route to the goal fits, and the route in force cannot
  // be flown safely. The route ends at a hold point the autopilot circles at
  // its loiter radius and the point's height, climbing as it can; it is not
  // held to the planning limits (docs/firmware.md, "the escape hold").
  kHold = 7,
};
enum class CoordFrame : std::uint8_t { kScenarioLocal = 0, kEnuFromOrigin = 1 };
enum class PlannerState : std::uint8_t {
  kInit = 0,
  kNominal = 1,
  kReplanning = 2,
  kDegraded = 3,
  kNoSolution = 4,
  kFault = 5,
  kEngineOut = 6,  // engine failure detected: gliding on an emergency route
};
enum class NodeHealth : std::uint8_t { kOk = 0, kWarning = 1, kError = 2, kCritical = 3 };
// Same order and values as hal::BusState.
enum class CanErrorState : std::uint8_t {
  kErrorActive = 0,
  kErrorWarning = 1,
  kErrorPassive = 2,
  kBusOff = 3,
  kLinkDown = 4,
};

// Heartbeat coding of a port's bus state (same order by construction).
[[nodiscard]] constexpr CanErrorState to_can_error_state(BusState s) noexcept {
  return static_cast<CanErrorState>(static_cast<std::uint8_t>(s));
}
static_assert(to_can_error_state(BusState::kErrorActive) == CanErrorState::kErrorActive &&
              to_can_error_state(BusState::kErrorWarning) == CanErrorState::kErrorWarning &&
              to_can_error_state(BusState::kErrorPassive) == CanErrorState::kErrorPassive &&
              to_can_error_state(BusState::kBusOff) == CanErrorState::kBusOff &&
              to_can_error_state(BusState::kLinkDown) == CanErrorState::kLinkDown);

// ---- typed messages (units in names; NaN = not available) ---------------------
// Inputs to the planner.
struct EngFast {
  double engine_speed_rpm = 0.0;
  double shaft_power_w = 0.0;
  double throttle_pct = 0.0;  // 0..100 %
  EngineState engine_state = EngineState::kStopped;
  PowerSource power_source = PowerSource::kNotAvailable;
  bool general_error = false;
  bool detonation = false;
  bool misfire = false;
  bool overheat = false;
};
struct EngTemp {
  double cht_max_k = 0.0;
  double egt_max_k = 0.0;
  double oil_temp_k = 0.0;
};
struct EngAux {
  double max_available_power_w = 0.0;
  double fuel_flow_cm3pm = 0.0;  // cm^3/min, the DroneCAN/ArduPilot unit
  double coolant_temp_k = 0.0;
  bool oil_pressure_low = false;
  bool fuel_pressure_low = false;
};
struct FuelState {
  double fuel_remaining_kg = 0.0;
  FuelSource fuel_source = FuelSource::kNotAvailable;
  bool fuel_low = false;
};
struct AirData {
  double static_pressure_pa = 0.0;
  double oat_k = 0.0;
  OatSource oat_source = OatSource::kNotAvailable;
};
struct AirSpeed {
  double tas_mps = 0.0;
  double ias_mps = 0.0;
  // Wind: the air mass's velocity over the ground (east, north). NaN = the
  // sender has no estimate (sent as NA).
  double wind_east_mps = std::numeric_limits<double>::quiet_NaN();
  double wind_north_mps = std::numeric_limits<double>::quiet_NaN();
};
struct NavPos {
  double east_m = 0.0;
  double north_m = 0.0;
};
struct NavAlt {
  double up_m = 0.0;
  double heading_deg = 0.0;  // clockwise from north, 0..360
  NavStatus nav_status = NavStatus::kInvalid;
};
struct NavVel {
  double vel_east_mps = 0.0;
  double vel_north_mps = 0.0;
  double vel_up_mps = 0.0;
};
struct MsnGoalH {
  double east_m = 0.0;
  double north_m = 0.0;
  std::uint8_t goal_id = 0;
};
struct MsnGoalV {
  double up_m = 0.0;
  std::uint8_t goal_id = 0;
};
struct PlnRouteReq {
  std::uint8_t requested_route_id = 0xFF;  // 0xFF = latest
  RouteRequestType request_type = RouteRequestType::kResend;
};
struct PlnRouteAck {
  std::uint8_t route_id = 0;
  RouteAckStatus ack_status = RouteAckStatus::kAccepted;
  std::uint8_t waypoints_received = 0;
  std::uint16_t received_crc16 = 0;
};

// Outputs of the planner.
struct PlnLimitsA {
  double theta_max_deg = 0.0;
  double beta_max_deg = 0.0;
  double l_min_m = 0.0;
  std::uint8_t limits_epoch = 0;  // 0..15
  bool limits_valid = false;
  bool degraded = false;
  LimitsSource limits_source = LimitsSource::kLive;
};
struct PlnLimitsB {
  double range_m = 0.0;
  double endurance_s = 0.0;
  double max_climb_rate_mps = 0.0;
  double planning_airspeed_mps = 0.0;
  std::uint8_t limits_epoch = 0;  // 0..15
};
struct PlnRouteHdr {
  std::uint8_t route_id = 0;  // 0..254
  std::uint8_t num_waypoints = 1;  // 1..255
  std::uint8_t limits_epoch = 0;  // 0..15
  ReplanReason replan_reason = ReplanReason::kStartOfFlight;
  double route_length_m = 0.0;
  double plan_time_s = 0.0;
  CoordFrame coord_frame = CoordFrame::kScenarioLocal;
  bool emergency = false;  // EmergencyRoute: an engine-out glide route
};
struct PlnRouteOrigin {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
};
struct PlnRouteWp {
  std::uint8_t index = 0;  // 0..254
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
};
struct PlnRouteEnd {
  std::uint8_t route_id = 0;
  std::uint8_t num_waypoints = 1;
  std::uint16_t route_crc16 = 0;
};
struct PlnHeartbeat {
  double uptime_s = 0.0;
  PlannerState planner_state = PlannerState::kInit;
  NodeHealth health = NodeHealth::kOk;
  CanErrorState can_error_state = CanErrorState::kErrorActive;
  bool tx_overflow_seen = false;
  bool rx_drop_seen = false;
  bool holding_last_route = false;
  bool stale_eng_fast = false;
  bool stale_eng_temp = false;
  bool stale_eng_aux = false;
  bool stale_fuel = false;
  bool stale_air_data = false;
  bool stale_air_speed = false;
  bool stale_nav = false;
  bool stale_goal = false;
};

// ---- statuses -------------------------------------------------------------------
enum class EncodeStatus : std::uint8_t {
  kOk,
  kSaturated,     // frame produced; at least one value clamped to its [min, max]
  kInvalidValue,  // integer/enum/flag outside its range, or NaN where no NA exists; no frame
  kInvalidCounter,  // counter > 15; no frame
  kWrongValueCount,  // generic API: span size != signal count; no frame
};
enum class DecodeStatus : std::uint8_t {
  kOk,
  kOutOfRange,    // frame authentic (DLC, CRC ok), values filled, some flagged (see DecodeInfo)
  kUnknownId,     // 11-bit id outside the block or an unused offset
  kExtendedFrame,  // 29-bit id: not native
  kRemoteFrame,
  kErrorFrame,
  kWrongDlc,
  kBadCrc,
  kWrongMessage,  // typed decode called with a frame of another message
  kWrongValueCount,
};
enum class BaseStatus : std::uint8_t { kOk, kNotAligned, kOutOfRange };

[[nodiscard]] constexpr const char* to_string(EncodeStatus s) noexcept {
  switch (s) {
    case EncodeStatus::kOk: return "ok";
    case EncodeStatus::kSaturated: return "saturated";
    case EncodeStatus::kInvalidValue: return "invalid value";
    case EncodeStatus::kInvalidCounter: return "invalid counter";
    case EncodeStatus::kWrongValueCount: return "wrong value count";
  }
  return "unknown";
}
[[nodiscard]] constexpr const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kOutOfRange: return "value out of range";
    case DecodeStatus::kUnknownId: return "unknown id";
    case DecodeStatus::kExtendedFrame: return "extended (29-bit) frame";
    case DecodeStatus::kRemoteFrame: return "remote frame";
    case DecodeStatus::kErrorFrame: return "error frame";
    case DecodeStatus::kWrongDlc: return "wrong DLC";
    case DecodeStatus::kBadCrc: return "bad CRC";
    case DecodeStatus::kWrongMessage: return "wrong message";
    case DecodeStatus::kWrongValueCount: return "wrong value count";
  }
  return "unknown";
}
// A frame whose content may be used (kOutOfRange: per-signal masks decide).
[[nodiscard]] constexpr bool is_authentic(DecodeStatus s) noexcept {
  return s == DecodeStatus::kOk || s == DecodeStatus::kOutOfRange;
}

// Per-frame side information. Bit i of a mask = signal i of the message, in
// table order (message_signals()).
struct DecodeInfo {
  MsgId msg = MsgId::kPlnLimitsA;
  bool has_counter = false;
  std::uint8_t counter = 0;  // valid if has_counter
  std::uint32_t na_mask = 0;
  std::uint32_t out_of_range_mask = 0;
};
struct EncodeInfo {
  std::uint32_t saturated_mask = 0;
  std::uint32_t invalid_mask = 0;
};

// ---- counter helpers --------------------------------------------------------------
// Receive-side counter rule (docs/can-notes.md 5.4): d = (now - last) mod 16.
enum class CounterCheck : std::uint8_t { kInSequence, kDuplicate, kGap };
// `lost` = frames missing in between (d - 1) for kGap, else 0.
[[nodiscard]] constexpr CounterCheck check_counter(std::uint8_t last, std::uint8_t now,
                                                   std::uint8_t& lost) noexcept {
  const auto d = static_cast<std::uint8_t>((now - last) & 0x0FU);
  lost = d > 1U ? static_cast<std::uint8_t>(d - 1U) : 0U;
  return d == 1U ? CounterCheck::kInSequence : (d == 0U ? CounterCheck::kDuplicate : CounterCheck::kGap);
}

// Sender-side rolling counters, one per message, starting at 0.
class TxCounters {
 public:
  // Counter for the next transmission of `m`, then advances it (mod 16).
  [[nodiscard]] std::uint8_t next(MsgId m) noexcept {
    auto& c = next_[static_cast<std::size_t>(m)];
    const std::uint8_t v = c;
    c = static_cast<std::uint8_t>((c + 1U) & 0x0FU);
    return v;
  }
  [[nodiscard]] std::uint8_t peek(MsgId m) const noexcept { return next_[static_cast<std::size_t>(m)]; }

 private:
  std::array<std::uint8_t, kMessageCount> next_{};
};

// ---- the codec ----------------------------------------------------------------------
// Holds only the id base; cheap to copy. Every encode/decode is O(number of
// signals of the message) (<= 17 here): one 64-bit load/store per signal plus
// the CRC-8 over 9 bytes (~100 shift/xor operations) for protected frames.
class Codec {
 public:
  constexpr Codec() noexcept = default;

  // The block base must be a multiple of 0x40 (one mask filter covers the
  // block) and the block must fit in 11 bits: 0x000..0x7C0.
  [[nodiscard]] BaseStatus set_id_base(std::uint16_t base) noexcept;
  [[nodiscard]] constexpr std::uint16_t id_base() const noexcept { return base_; }
  [[nodiscard]] constexpr std::uint32_t can_id(MsgId m) const noexcept {
    return static_cast<std::uint32_t>(base_) + message_def(m).id_offset;
  }
  // Classifies a frame: kOk and `out` set if it is a native message id (DLC
  // and CRC are not checked here), else kUnknownId/kExtendedFrame/...
  [[nodiscard]] DecodeStatus identify(const CanFrame& f, MsgId& out) const noexcept;

  // Generic, table-driven interface. `values` holds one physical value per
  // signal of the message in table order (enum codes, flags 0/1, integers as
  // doubles; the Counter slot carries the counter; the Crc8 slot is ignored
  // on encode and receives the byte on decode).
  [[nodiscard]] EncodeStatus encode_values(MsgId m, std::span<const double> values, CanFrame& out,
                                           EncodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode_values(const CanFrame& f, std::span<double> values,
                                           DecodeInfo& info) const noexcept;

  // Typed interface: one overload per message. `counter` (0..15) is used by
  // protected messages only; route frames have none.
  [[nodiscard]] EncodeStatus encode(const EngFast& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const EngTemp& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const EngAux& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const FuelState& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const AirData& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const AirSpeed& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const NavPos& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const NavAlt& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const NavVel& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const MsnGoalH& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const MsnGoalV& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnRouteReq& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnRouteAck& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnLimitsA& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnLimitsB& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnHeartbeat& in, std::uint8_t counter, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnRouteHdr& in, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnRouteOrigin& in, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnRouteWp& in, CanFrame& out) const noexcept;
  [[nodiscard]] EncodeStatus encode(const PlnRouteEnd& in, CanFrame& out) const noexcept;

  [[nodiscard]] DecodeStatus decode(const CanFrame& f, EngFast& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, EngTemp& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, EngAux& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, FuelState& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, AirData& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, AirSpeed& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, NavPos& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, NavAlt& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, NavVel& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, MsnGoalH& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, MsnGoalV& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnRouteReq& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnRouteAck& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnLimitsA& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnLimitsB& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnHeartbeat& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnRouteHdr& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnRouteOrigin& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnRouteWp& out, DecodeInfo& info) const noexcept;
  [[nodiscard]] DecodeStatus decode(const CanFrame& f, PlnRouteEnd& out, DecodeInfo& info) const noexcept;

 private:
  std::uint16_t base_ = kDefaultIdBase;
};

// The CRC-8 the codec puts into byte 7 of a protected frame with 11-bit id `id`.
[[nodiscard]] std::uint8_t frame_crc8(std::uint32_t id, const std::array<std::uint8_t, 8>& data) noexcept;

}  // namespace hal::native
