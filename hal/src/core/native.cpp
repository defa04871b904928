// Table-driven encoder/decoder for the native bus profile. Everything the
// typed functions do goes through encode_values()/decode_values(), so the
// table in native_table.hpp is the only place a bit position, scale or range
// is written down.
#include "hal/protocol/native.hpp"

#include <concepts>
#include <string_view>
#include <type_traits>
#include <utility>

#include "hal/bits.hpp"
#include "hal/crc.hpp"

namespace hal::native {
namespace detail {
// Never defined: reaching it in a constant expression is a compile error,
// which is how a misspelt signal name in the typed mappings below shows up.
void signal_name_not_in_table();
}  // namespace detail
namespace {

using proto::RawLimits;

// Raw bounds of every signal's physical range, computed at compile time.
// (Tables here are built by named functions, not immediately invoked lambdas:
// cppcheck 2.10 cannot parse the lambda form and would skip the whole file.)
constexpr std::array<RawLimits, kSignals.size()> make_raw_limits() {
  std::array<RawLimits, kSignals.size()> r{};
  for (std::size_t i = 0; i < kSignals.size(); ++i) {
    r[i] = proto::raw_limits(kSignals[i]);
  }
  return r;
}
constexpr auto kRawLimits = make_raw_limits();

// id offset (0..63) -> table index, 0xFF = unused.
constexpr std::array<std::uint8_t, proto::kIdBlockSize> make_offset_to_msg() {
  std::array<std::uint8_t, proto::kIdBlockSize> t{};
  for (auto& e : t) {
    e = 0xFFU;
  }
  for (std::size_t i = 0; i < kMessages.size(); ++i) {
    t[kMessages[i].id_offset] = static_cast<std::uint8_t>(i);
  }
  return t;
}
constexpr auto kOffsetToMsg = make_offset_to_msg();

consteval std::size_t slot(MsgId m, std::string_view name) {
  const auto sigs = message_signals(m);
  for (std::size_t i = 0; i < sigs.size(); ++i) {
    if (std::string_view(sigs[i].name) == name) {
      return i;
    }
  }
  detail::signal_name_not_in_table();
  return 0;
}

template <MsgId M>
using Values = std::array<double, message_def(M).signals_count>;

constexpr double kNaN = __builtin_nan("");

[[nodiscard]] constexpr bool is_nan(double v) noexcept { return v != v; }  // no libm, no -ffast-math here

[[nodiscard]] constexpr std::uint64_t bit_mask(unsigned length) noexcept { return (1ULL << length) - 1ULL; }

[[nodiscard]] bool enum_code_known(const SignalDef& s, std::int64_t code) noexcept {
  for (std::size_t v = s.values_begin; v < static_cast<std::size_t>(s.values_begin) + s.values_count; ++v) {
    if (kValueNames[v].raw == code) {
      return true;
    }
  }
  return false;
}

// Integer-like signals: true and `raw` set if `v` is an integral value inside the range.
[[nodiscard]] bool integral_in_range(const SignalDef& s, double v, std::uint64_t& raw) noexcept {
  if (!(v >= s.min && v <= s.max)) {  // also rejects NaN
    return false;
  }
  const auto i = static_cast<std::int64_t>(v);
  if (static_cast<double>(i) != v) {
    return false;
  }
  if (s.kind == SignalKind::kEnum && !enum_code_known(s, i)) {
    return false;
  }
  raw = static_cast<std::uint64_t>(i) & bit_mask(s.length);
  return true;
}

[[nodiscard]] std::uint64_t value_to_raw(const SignalDef& s, const RawLimits& lim, double v,
                                         bool& saturated) noexcept {
  if (is_nan(v)) {
    return proto::na_pattern(s);
  }
  std::int64_t r = 0;
  if (!(v >= s.min)) {  // includes -inf
    r = lim.lo;
    saturated = true;
  } else if (!(v <= s.max)) {  // includes +inf
    r = lim.hi;
    saturated = true;
  } else {
    r = proto::raw_of_physical(s, v);
    // Rounding at the very edge of the range may step one raw count outside it.
    r = r < lim.lo ? lim.lo : (r > lim.hi ? lim.hi : r);
  }
  return static_cast<std::uint64_t>(r) & bit_mask(s.length);
}

[[nodiscard]] std::int64_t sign_extend(std::uint64_t raw, unsigned length) noexcept {
  const std::uint64_t sign = 1ULL << (length - 1U);
  return static_cast<std::int64_t>((raw ^ sign) - sign);
}

// slot(M, "Counter") as its own consteval template: clang 14 (clang-tidy)
// rejects that call written directly inside a template over M; GCC takes both.
template <MsgId M>
consteval std::size_t counter_slot() {
  return slot(M, "Counter");
}

template <MsgId M, typename Fill>
[[nodiscard]] EncodeStatus encode_typed(const Codec& c, std::uint8_t counter, CanFrame& out, Fill fill) noexcept {
  Values<M> v{};
  fill(v);
  if constexpr (message_def(M).protected_e2e) {
    if (counter >= proto::kCounterModulo) {
      return EncodeStatus::kInvalidCounter;
    }
    v[counter_slot<M>()] = static_cast<double>(counter);
  }
  EncodeInfo info;
  return c.encode_values(M, v, out, info);
}

template <MsgId M>
[[nodiscard]] DecodeStatus decode_typed(const Codec& c, const CanFrame& f, Values<M>& v, DecodeInfo& info) noexcept {
  MsgId id{};
  const DecodeStatus s = c.identify(f, id);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  if (id != M) {
    return DecodeStatus::kWrongMessage;
  }
  return c.decode_values(f, v, info);
}

}  // namespace

std::uint8_t frame_crc8(std::uint32_t id, const std::array<std::uint8_t, 8>& data) noexcept {
  const std::array<std::uint8_t, 9> bytes{static_cast<std::uint8_t>(id & 0xFFU),
                                          static_cast<std::uint8_t>((id >> 8U) & 0xFFU),
                                          data[0],
                                          data[1],
                                          data[2],
                                          data[3],
                                          data[4],
                                          data[5],
                                          data[6]};
  return crc8_sae_j1850(bytes);
}

BaseStatus Codec::set_id_base(std::uint16_t base) noexcept {
  if (base % proto::kIdBlockSize != 0U) {
    return BaseStatus::kNotAligned;
  }
  if (static_cast<std::uint32_t>(base) + proto::kIdBlockSize - 1U > kCanSffMask) {
    return BaseStatus::kOutOfRange;
  }
  base_ = base;
  return BaseStatus::kOk;
}

DecodeStatus Codec::identify(const CanFrame& f, MsgId& out) const noexcept {
  if (f.is_error()) {
    return DecodeStatus::kErrorFrame;
  }
  if (f.is_extended()) {
    return DecodeStatus::kExtendedFrame;
  }
  if (f.is_remote()) {
    return DecodeStatus::kRemoteFrame;
  }
  if (f.id > kCanSffMask || f.id < base_ || f.id >= static_cast<std::uint32_t>(base_) + proto::kIdBlockSize) {
    return DecodeStatus::kUnknownId;
  }
  const std::uint8_t idx = kOffsetToMsg[f.id - base_];
  if (idx == 0xFFU) {
    return DecodeStatus::kUnknownId;
  }
  out = static_cast<MsgId>(idx);
  return DecodeStatus::kOk;
}

EncodeStatus Codec::encode_values(MsgId m, std::span<const double> values, CanFrame& out,
                                  EncodeInfo& info) const noexcept {
  info = EncodeInfo{};
  const MessageDef& md = message_def(m);
  if (values.size() != md.signals_count) {
    return EncodeStatus::kWrongValueCount;
  }
  std::array<std::uint8_t, 8> data{};
  for (std::size_t i = 0; i < md.signals_count; ++i) {
    const std::size_t gi = md.signals_begin + i;
    const SignalDef& s = kSignals[gi];
    const double v = values[i];
    const std::uint32_t bit = 1U << i;
    std::uint64_t raw = 0;
    switch (s.kind) {
      case SignalKind::kCrc8:
        continue;  // filled in below
      case SignalKind::kCounter:
        if (!integral_in_range(s, v, raw)) {
          return EncodeStatus::kInvalidCounter;
        }
        break;
      case SignalKind::kValue: {
        bool sat = false;
        raw = value_to_raw(s, kRawLimits[gi], v, sat);
        if (sat) {
          info.saturated_mask |= bit;
        }
        break;
      }
      case SignalKind::kInteger:
      case SignalKind::kEnum:
      case SignalKind::kFlag:
        if (!integral_in_range(s, v, raw)) {
          info.invalid_mask |= bit;
          continue;
        }
        break;
    }
    set_bits(data, s.start_bit, s.length, raw);
  }
  if (info.invalid_mask != 0U) {
    return EncodeStatus::kInvalidValue;
  }
  const std::uint32_t id = can_id(m);
  if (md.protected_e2e) {
    data[7] = frame_crc8(id, data);
  }
  out.id = id;
  out.len = md.dlc;
  out.data = data;
  out.timestamp_ns = 0;
  return info.saturated_mask != 0U ? EncodeStatus::kSaturated : EncodeStatus::kOk;
}

DecodeStatus Codec::decode_values(const CanFrame& f, std::span<double> values, DecodeInfo& info) const noexcept {
  info = DecodeInfo{};
  MsgId m{};
  const DecodeStatus s = identify(f, m);
  if (s != DecodeStatus::kOk) {
    return s;
  }
  info.msg = m;
  const MessageDef& md = message_def(m);
  if (f.len != md.dlc) {
    return DecodeStatus::kWrongDlc;
  }
  if (values.size() != md.signals_count) {
    return DecodeStatus::kWrongValueCount;
  }
  if (md.protected_e2e && frame_crc8(f.id, f.data) != f.data[7]) {
    return DecodeStatus::kBadCrc;
  }
  for (std::size_t i = 0; i < md.signals_count; ++i) {
    const std::size_t gi = md.signals_begin + i;
    const SignalDef& sd = kSignals[gi];
    const std::uint32_t bit = 1U << i;
    const std::uint64_t raw = get_bits(f.data, sd.start_bit, sd.length);
    const RawLimits& lim = kRawLimits[gi];
    switch (sd.kind) {
      case SignalKind::kValue: {
        if (raw == proto::na_pattern(sd)) {
          values[i] = kNaN;
          info.na_mask |= bit;
          break;
        }
        const std::int64_t r = sd.is_signed ? sign_extend(raw, sd.length) : static_cast<std::int64_t>(raw);
        values[i] = static_cast<double>(r) * sd.factor + sd.offset;
        if (r < lim.lo || r > lim.hi) {
          info.out_of_range_mask |= bit;
        }
        break;
      }
      case SignalKind::kInteger:
      case SignalKind::kFlag:
        values[i] = static_cast<double>(raw);
        if (static_cast<std::int64_t>(raw) < lim.lo || static_cast<std::int64_t>(raw) > lim.hi) {
          info.out_of_range_mask |= bit;
        }
        break;
      case SignalKind::kEnum:
        values[i] = static_cast<double>(raw);
        if (!enum_code_known(sd, static_cast<std::int64_t>(raw))) {
          info.out_of_range_mask |= bit;
        }
        break;
      case SignalKind::kCounter:
        values[i] = static_cast<double>(raw);
        info.has_counter = true;
        info.counter = static_cast<std::uint8_t>(raw);
        break;
      case SignalKind::kCrc8:
        values[i] = static_cast<double>(raw);
        break;
    }
  }
  return info.out_of_range_mask != 0U ? DecodeStatus::kOutOfRange : DecodeStatus::kOk;
}

// ---- typed mappings ---------------------------------------------------------------
// fields() below names every data signal of a message once, with the member of
// the typed struct it carries; encode and decode both walk that one list, so
// they cannot disagree. slot() turns a misspelt name into a compile error.
namespace {

// A message struct, const when it is encoded.
template <typename S, typename T>
concept MessageOf = std::same_as<std::remove_const_t<S>, T>;

// What fields() returns: the message id as a type, so that encode_msg and
// decode_msg size their value array from the same fields() they walk.
template <MsgId M>
using Msg = std::integral_constant<MsgId, M>;

constexpr auto fields(MessageOf<EngFast> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kEngFast;
  io(slot(M, "EngineSpeed"), s.engine_speed_rpm);
  io(slot(M, "ShaftPower"), s.shaft_power_w);
  io(slot(M, "Throttle"), s.throttle_pct);
  io(slot(M, "EngineState"), s.engine_state);
  io(slot(M, "PowerSource"), s.power_source);
  io(slot(M, "GeneralError"), s.general_error);
  io(slot(M, "Detonation"), s.detonation);
  io(slot(M, "Misfire"), s.misfire);
  io(slot(M, "Overheat"), s.overheat);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<EngTemp> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kEngTemp;
  io(slot(M, "CylHeadTempMax"), s.cht_max_k);
  io(slot(M, "ExhaustGasTempMax"), s.egt_max_k);
  io(slot(M, "OilTemp"), s.oil_temp_k);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<EngAux> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kEngAux;
  io(slot(M, "MaxAvailablePower"), s.max_available_power_w);
  io(slot(M, "FuelFlow"), s.fuel_flow_cm3pm);
  io(slot(M, "CoolantTemp"), s.coolant_temp_k);
  io(slot(M, "OilPressureLow"), s.oil_pressure_low);
  io(slot(M, "FuelPressureLow"), s.fuel_pressure_low);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<FuelState> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kFuelState;
  io(slot(M, "FuelRemaining"), s.fuel_remaining_kg);
  io(slot(M, "FuelSource"), s.fuel_source);
  io(slot(M, "FuelLow"), s.fuel_low);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<AirData> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kAirData;
  io(slot(M, "StaticPressure"), s.static_pressure_pa);
  io(slot(M, "OutsideAirTemp"), s.oat_k);
  io(slot(M, "OatSource"), s.oat_source);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<AirSpeed> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kAirSpeed;
  io(slot(M, "TrueAirspeed"), s.tas_mps);
  io(slot(M, "IndicatedAirspeed"), s.ias_mps);
  io(slot(M, "WindEast"), s.wind_east_mps);
  io(slot(M, "WindNorth"), s.wind_north_mps);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<NavPos> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kNavPos;
  io(slot(M, "PositionEast"), s.east_m);
  io(slot(M, "PositionNorth"), s.north_m);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<NavAlt> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kNavAlt;
  io(slot(M, "PositionUp"), s.up_m);
  io(slot(M, "Heading"), s.heading_deg);
  io(slot(M, "NavStatus"), s.nav_status);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<NavVel> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kNavVel;
  io(slot(M, "VelocityEast"), s.vel_east_mps);
  io(slot(M, "VelocityNorth"), s.vel_north_mps);
  io(slot(M, "VelocityUp"), s.vel_up_mps);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<MsnGoalH> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kMsnGoalH;
  io(slot(M, "GoalEast"), s.east_m);
  io(slot(M, "GoalNorth"), s.north_m);
  io(slot(M, "GoalId"), s.goal_id);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<MsnGoalV> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kMsnGoalV;
  io(slot(M, "GoalUp"), s.up_m);
  io(slot(M, "GoalId"), s.goal_id);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnRouteReq> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnRouteReq;
  io(slot(M, "RequestedRouteId"), s.requested_route_id);
  io(slot(M, "RequestType"), s.request_type);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnRouteAck> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnRouteAck;
  io(slot(M, "RouteId"), s.route_id);
  io(slot(M, "AckStatus"), s.ack_status);
  io(slot(M, "WaypointsReceived"), s.waypoints_received);
  io(slot(M, "ReceivedCrc16"), s.received_crc16);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnLimitsA> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnLimitsA;
  io(slot(M, "MaxClimbAngle"), s.theta_max_deg);
  io(slot(M, "MaxTurnAngle"), s.beta_max_deg);
  io(slot(M, "MinSegmentLength"), s.l_min_m);
  io(slot(M, "LimitsEpoch"), s.limits_epoch);
  io(slot(M, "LimitsValid"), s.limits_valid);
  io(slot(M, "Degraded"), s.degraded);
  io(slot(M, "LimitsSource"), s.limits_source);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnLimitsB> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnLimitsB;
  io(slot(M, "RangeRemaining"), s.range_m);
  io(slot(M, "EnduranceRemaining"), s.endurance_s);
  io(slot(M, "MaxClimbRate"), s.max_climb_rate_mps);
  io(slot(M, "PlanningAirspeed"), s.planning_airspeed_mps);
  io(slot(M, "LimitsEpoch"), s.limits_epoch);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnHeartbeat> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnHeartbeat;
  io(slot(M, "Uptime"), s.uptime_s);
  io(slot(M, "PlannerState"), s.planner_state);
  io(slot(M, "Health"), s.health);
  io(slot(M, "CanErrorState"), s.can_error_state);
  io(slot(M, "TxOverflowSeen"), s.tx_overflow_seen);
  io(slot(M, "RxDropSeen"), s.rx_drop_seen);
  io(slot(M, "HoldingLastRoute"), s.holding_last_route);
  io(slot(M, "StaleEngFast"), s.stale_eng_fast);
  io(slot(M, "StaleEngTemp"), s.stale_eng_temp);
  io(slot(M, "StaleEngAux"), s.stale_eng_aux);
  io(slot(M, "StaleFuel"), s.stale_fuel);
  io(slot(M, "StaleAirData"), s.stale_air_data);
  io(slot(M, "StaleAirSpeed"), s.stale_air_speed);
  io(slot(M, "StaleNav"), s.stale_nav);
  io(slot(M, "StaleGoal"), s.stale_goal);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnRouteHdr> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnRouteHdr;
  io(slot(M, "RouteId"), s.route_id);
  io(slot(M, "NumWaypoints"), s.num_waypoints);
  io(slot(M, "LimitsEpoch"), s.limits_epoch);
  io(slot(M, "ReplanReason"), s.replan_reason);
  io(slot(M, "RouteLength"), s.route_length_m);
  io(slot(M, "PlanTime"), s.plan_time_s);
  io(slot(M, "CoordFrame"), s.coord_frame);
  io(slot(M, "EmergencyRoute"), s.emergency);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnRouteOrigin> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnRouteOrigin;
  io(slot(M, "OriginLatitude"), s.latitude_deg);
  io(slot(M, "OriginLongitude"), s.longitude_deg);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnRouteWp> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnRouteWp;
  io(slot(M, "WpIndex"), s.index);
  io(slot(M, "WpEast"), s.east_m);
  io(slot(M, "WpNorth"), s.north_m);
  io(slot(M, "WpUp"), s.up_m);
  return Msg<M>{};
}
constexpr auto fields(MessageOf<PlnRouteEnd> auto& s, auto&& io) {
  constexpr MsgId M = MsgId::kPlnRouteEnd;
  io(slot(M, "RouteId"), s.route_id);
  io(slot(M, "NumWaypoints"), s.num_waypoints);
  io(slot(M, "RouteCrc16"), s.route_crc16);
  return Msg<M>{};
}

// Member -> physical value and back, by the member's type: doubles as they
// are, flags 0/1, enums by their code, integers exactly (the table's range
// checks run on the value, in encode_values()/decode_values()).
template <typename T>
[[nodiscard]] constexpr double to_value(T m) noexcept {
  if constexpr (std::is_same_v<T, bool>) {
    return m ? 1.0 : 0.0;
  } else if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<std::uint8_t>(m));
  } else {
    return static_cast<double>(m);
  }
}
template <typename T>
[[nodiscard]] constexpr T from_value(double v) noexcept {
  if constexpr (std::is_same_v<T, bool>) {
    return v != 0.0;
  } else if constexpr (std::is_enum_v<T>) {
    return static_cast<T>(static_cast<std::uint8_t>(v));
  } else {
    return static_cast<T>(v);
  }
}

struct IgnoreField {
  template <typename T>
  constexpr void operator()(std::size_t /*slot*/, T& /*member*/) const noexcept {}
};
template <typename S>
constexpr MsgId kMsgOf = decltype(fields(std::declval<S&>(), IgnoreField{}))::value;

template <typename S>
[[nodiscard]] EncodeStatus encode_msg(const Codec& c, const S& in, std::uint8_t counter, CanFrame& out) noexcept {
  constexpr MsgId M = kMsgOf<S>;
  return encode_typed<M>(c, counter, out, [&](Values<M>& v) {
    fields(in, [&v](std::size_t i, const auto& member) { v[i] = to_value(member); });
  });
}

template <typename S>
[[nodiscard]] DecodeStatus decode_msg(const Codec& c, const CanFrame& f, S& out, DecodeInfo& info) noexcept {
  constexpr MsgId M = kMsgOf<S>;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(c, f, v, info);
  if (is_authentic(s)) {
    fields(out, [&v]<typename T>(std::size_t i, T& member) { member = from_value<T>(v[i]); });
  }
  return s;
}

}  // namespace

// The typed interface. Route frames carry no counter: encode_typed() ignores
// the 0 passed for them (their messages are not protected).
EncodeStatus Codec::encode(const EngFast& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const EngTemp& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const EngAux& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const FuelState& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const AirData& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const AirSpeed& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const NavPos& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const NavAlt& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const NavVel& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const MsnGoalH& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const MsnGoalV& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const PlnRouteReq& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const PlnRouteAck& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const PlnLimitsA& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const PlnLimitsB& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const PlnHeartbeat& in, std::uint8_t counter, CanFrame& out) const noexcept {
  return encode_msg(*this, in, counter, out);
}
EncodeStatus Codec::encode(const PlnRouteHdr& in, CanFrame& out) const noexcept {
  return encode_msg(*this, in, 0, out);
}
EncodeStatus Codec::encode(const PlnRouteOrigin& in, CanFrame& out) const noexcept {
  return encode_msg(*this, in, 0, out);
}
EncodeStatus Codec::encode(const PlnRouteWp& in, CanFrame& out) const noexcept {
  return encode_msg(*this, in, 0, out);
}
EncodeStatus Codec::encode(const PlnRouteEnd& in, CanFrame& out) const noexcept {
  return encode_msg(*this, in, 0, out);
}
DecodeStatus Codec::decode(const CanFrame& f, EngFast& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, EngTemp& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, EngAux& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, FuelState& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, AirData& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, AirSpeed& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, NavPos& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, NavAlt& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, NavVel& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, MsnGoalH& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, MsnGoalV& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteReq& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteAck& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnLimitsA& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnLimitsB& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnHeartbeat& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteHdr& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteOrigin& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteWp& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteEnd& out, DecodeInfo& info) const noexcept {
  return decode_msg(*this, f, out, info);
}

}  // namespace hal::native
