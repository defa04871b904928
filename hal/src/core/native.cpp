// Table-driven encoder/decoder for the native bus profile. Everything the
// typed functions do goes through encode_values()/decode_values(), so the
// table in native_table.hpp is the only place a bit position, scale or range
// is written down.
#include "hal/protocol/native.hpp"

#include <string_view>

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

[[nodiscard]] constexpr double d(bool b) noexcept { return b ? 1.0 : 0.0; }
template <typename E>
[[nodiscard]] constexpr double code(E e) noexcept {
  return static_cast<double>(static_cast<std::uint8_t>(e));
}
template <typename E>
[[nodiscard]] constexpr E as_enum(double v) noexcept {
  return static_cast<E>(static_cast<std::uint8_t>(v));
}
[[nodiscard]] constexpr bool as_bool(double v) noexcept { return v != 0.0; }
[[nodiscard]] constexpr std::uint8_t as_u8(double v) noexcept { return static_cast<std::uint8_t>(v); }
[[nodiscard]] constexpr std::uint16_t as_u16(double v) noexcept { return static_cast<std::uint16_t>(v); }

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
// Each pair below names every data signal of its message once; slot() turns
// a misspelt name into a compile error.

EncodeStatus Codec::encode(const EngFast& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kEngFast;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "EngineSpeed")] = in.engine_speed_rpm;
    v[slot(M, "ShaftPower")] = in.shaft_power_w;
    v[slot(M, "Throttle")] = in.throttle_pct;
    v[slot(M, "EngineState")] = code(in.engine_state);
    v[slot(M, "PowerSource")] = code(in.power_source);
    v[slot(M, "GeneralError")] = d(in.general_error);
    v[slot(M, "Detonation")] = d(in.detonation);
    v[slot(M, "Misfire")] = d(in.misfire);
    v[slot(M, "Overheat")] = d(in.overheat);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, EngFast& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kEngFast;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.engine_speed_rpm = v[slot(M, "EngineSpeed")];
    out.shaft_power_w = v[slot(M, "ShaftPower")];
    out.throttle_pct = v[slot(M, "Throttle")];
    out.engine_state = as_enum<EngineState>(v[slot(M, "EngineState")]);
    out.power_source = as_enum<PowerSource>(v[slot(M, "PowerSource")]);
    out.general_error = as_bool(v[slot(M, "GeneralError")]);
    out.detonation = as_bool(v[slot(M, "Detonation")]);
    out.misfire = as_bool(v[slot(M, "Misfire")]);
    out.overheat = as_bool(v[slot(M, "Overheat")]);
  }
  return s;
}

EncodeStatus Codec::encode(const EngTemp& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kEngTemp;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "CylHeadTempMax")] = in.cht_max_k;
    v[slot(M, "ExhaustGasTempMax")] = in.egt_max_k;
    v[slot(M, "OilTemp")] = in.oil_temp_k;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, EngTemp& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kEngTemp;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.cht_max_k = v[slot(M, "CylHeadTempMax")];
    out.egt_max_k = v[slot(M, "ExhaustGasTempMax")];
    out.oil_temp_k = v[slot(M, "OilTemp")];
  }
  return s;
}

EncodeStatus Codec::encode(const EngAux& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kEngAux;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "MaxAvailablePower")] = in.max_available_power_w;
    v[slot(M, "FuelFlow")] = in.fuel_flow_cm3pm;
    v[slot(M, "CoolantTemp")] = in.coolant_temp_k;
    v[slot(M, "OilPressureLow")] = d(in.oil_pressure_low);
    v[slot(M, "FuelPressureLow")] = d(in.fuel_pressure_low);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, EngAux& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kEngAux;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.max_available_power_w = v[slot(M, "MaxAvailablePower")];
    out.fuel_flow_cm3pm = v[slot(M, "FuelFlow")];
    out.coolant_temp_k = v[slot(M, "CoolantTemp")];
    out.oil_pressure_low = as_bool(v[slot(M, "OilPressureLow")]);
    out.fuel_pressure_low = as_bool(v[slot(M, "FuelPressureLow")]);
  }
  return s;
}

EncodeStatus Codec::encode(const FuelState& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kFuelState;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "FuelRemaining")] = in.fuel_remaining_kg;
    v[slot(M, "FuelSource")] = code(in.fuel_source);
    v[slot(M, "FuelLow")] = d(in.fuel_low);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, FuelState& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kFuelState;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.fuel_remaining_kg = v[slot(M, "FuelRemaining")];
    out.fuel_source = as_enum<FuelSource>(v[slot(M, "FuelSource")]);
    out.fuel_low = as_bool(v[slot(M, "FuelLow")]);
  }
  return s;
}

EncodeStatus Codec::encode(const AirData& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kAirData;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "StaticPressure")] = in.static_pressure_pa;
    v[slot(M, "OutsideAirTemp")] = in.oat_k;
    v[slot(M, "OatSource")] = code(in.oat_source);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, AirData& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kAirData;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.static_pressure_pa = v[slot(M, "StaticPressure")];
    out.oat_k = v[slot(M, "OutsideAirTemp")];
    out.oat_source = as_enum<OatSource>(v[slot(M, "OatSource")]);
  }
  return s;
}

EncodeStatus Codec::encode(const AirSpeed& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kAirSpeed;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "TrueAirspeed")] = in.tas_mps;
    v[slot(M, "IndicatedAirspeed")] = in.ias_mps;
    v[slot(M, "WindEast")] = in.wind_east_mps;
    v[slot(M, "WindNorth")] = in.wind_north_mps;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, AirSpeed& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kAirSpeed;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.tas_mps = v[slot(M, "TrueAirspeed")];
    out.ias_mps = v[slot(M, "IndicatedAirspeed")];
    out.wind_east_mps = v[slot(M, "WindEast")];
    out.wind_north_mps = v[slot(M, "WindNorth")];
  }
  return s;
}

EncodeStatus Codec::encode(const NavPos& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kNavPos;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "PositionEast")] = in.east_m;
    v[slot(M, "PositionNorth")] = in.north_m;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, NavPos& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kNavPos;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.east_m = v[slot(M, "PositionEast")];
    out.north_m = v[slot(M, "PositionNorth")];
  }
  return s;
}

EncodeStatus Codec::encode(const NavAlt& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kNavAlt;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "PositionUp")] = in.up_m;
    v[slot(M, "Heading")] = in.heading_deg;
    v[slot(M, "NavStatus")] = code(in.nav_status);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, NavAlt& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kNavAlt;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.up_m = v[slot(M, "PositionUp")];
    out.heading_deg = v[slot(M, "Heading")];
    out.nav_status = as_enum<NavStatus>(v[slot(M, "NavStatus")]);
  }
  return s;
}

EncodeStatus Codec::encode(const NavVel& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kNavVel;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "VelocityEast")] = in.vel_east_mps;
    v[slot(M, "VelocityNorth")] = in.vel_north_mps;
    v[slot(M, "VelocityUp")] = in.vel_up_mps;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, NavVel& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kNavVel;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.vel_east_mps = v[slot(M, "VelocityEast")];
    out.vel_north_mps = v[slot(M, "VelocityNorth")];
    out.vel_up_mps = v[slot(M, "VelocityUp")];
  }
  return s;
}

EncodeStatus Codec::encode(const MsnGoalH& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kMsnGoalH;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "GoalEast")] = in.east_m;
    v[slot(M, "GoalNorth")] = in.north_m;
    v[slot(M, "GoalId")] = static_cast<double>(in.goal_id);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, MsnGoalH& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kMsnGoalH;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.east_m = v[slot(M, "GoalEast")];
    out.north_m = v[slot(M, "GoalNorth")];
    out.goal_id = as_u8(v[slot(M, "GoalId")]);
  }
  return s;
}

EncodeStatus Codec::encode(const MsnGoalV& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kMsnGoalV;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "GoalUp")] = in.up_m;
    v[slot(M, "GoalId")] = static_cast<double>(in.goal_id);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, MsnGoalV& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kMsnGoalV;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.up_m = v[slot(M, "GoalUp")];
    out.goal_id = as_u8(v[slot(M, "GoalId")]);
  }
  return s;
}

EncodeStatus Codec::encode(const PlnRouteReq& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteReq;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "RequestedRouteId")] = static_cast<double>(in.requested_route_id);
    v[slot(M, "RequestType")] = code(in.request_type);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteReq& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteReq;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.requested_route_id = as_u8(v[slot(M, "RequestedRouteId")]);
    out.request_type = as_enum<RouteRequestType>(v[slot(M, "RequestType")]);
  }
  return s;
}

EncodeStatus Codec::encode(const PlnRouteAck& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteAck;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "RouteId")] = static_cast<double>(in.route_id);
    v[slot(M, "AckStatus")] = code(in.ack_status);
    v[slot(M, "WaypointsReceived")] = static_cast<double>(in.waypoints_received);
    v[slot(M, "ReceivedCrc16")] = static_cast<double>(in.received_crc16);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteAck& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteAck;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.route_id = as_u8(v[slot(M, "RouteId")]);
    out.ack_status = as_enum<RouteAckStatus>(v[slot(M, "AckStatus")]);
    out.waypoints_received = as_u8(v[slot(M, "WaypointsReceived")]);
    out.received_crc16 = as_u16(v[slot(M, "ReceivedCrc16")]);
  }
  return s;
}

EncodeStatus Codec::encode(const PlnLimitsA& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnLimitsA;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "MaxClimbAngle")] = in.theta_max_deg;
    v[slot(M, "MaxTurnAngle")] = in.beta_max_deg;
    v[slot(M, "MinSegmentLength")] = in.l_min_m;
    v[slot(M, "LimitsEpoch")] = static_cast<double>(in.limits_epoch);
    v[slot(M, "LimitsValid")] = d(in.limits_valid);
    v[slot(M, "Degraded")] = d(in.degraded);
    v[slot(M, "LimitsSource")] = code(in.limits_source);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnLimitsA& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnLimitsA;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.theta_max_deg = v[slot(M, "MaxClimbAngle")];
    out.beta_max_deg = v[slot(M, "MaxTurnAngle")];
    out.l_min_m = v[slot(M, "MinSegmentLength")];
    out.limits_epoch = as_u8(v[slot(M, "LimitsEpoch")]);
    out.limits_valid = as_bool(v[slot(M, "LimitsValid")]);
    out.degraded = as_bool(v[slot(M, "Degraded")]);
    out.limits_source = as_enum<LimitsSource>(v[slot(M, "LimitsSource")]);
  }
  return s;
}

EncodeStatus Codec::encode(const PlnLimitsB& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnLimitsB;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "RangeRemaining")] = in.range_m;
    v[slot(M, "EnduranceRemaining")] = in.endurance_s;
    v[slot(M, "MaxClimbRate")] = in.max_climb_rate_mps;
    v[slot(M, "PlanningAirspeed")] = in.planning_airspeed_mps;
    v[slot(M, "LimitsEpoch")] = static_cast<double>(in.limits_epoch);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnLimitsB& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnLimitsB;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.range_m = v[slot(M, "RangeRemaining")];
    out.endurance_s = v[slot(M, "EnduranceRemaining")];
    out.max_climb_rate_mps = v[slot(M, "MaxClimbRate")];
    out.planning_airspeed_mps = v[slot(M, "PlanningAirspeed")];
    out.limits_epoch = as_u8(v[slot(M, "LimitsEpoch")]);
  }
  return s;
}

EncodeStatus Codec::encode(const PlnHeartbeat& in, std::uint8_t counter, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnHeartbeat;
  return encode_typed<M>(*this, counter, out, [&](Values<M>& v) {
    v[slot(M, "Uptime")] = in.uptime_s;
    v[slot(M, "PlannerState")] = code(in.planner_state);
    v[slot(M, "Health")] = code(in.health);
    v[slot(M, "CanErrorState")] = code(in.can_error_state);
    v[slot(M, "TxOverflowSeen")] = d(in.tx_overflow_seen);
    v[slot(M, "RxDropSeen")] = d(in.rx_drop_seen);
    v[slot(M, "HoldingLastRoute")] = d(in.holding_last_route);
    v[slot(M, "StaleEngFast")] = d(in.stale_eng_fast);
    v[slot(M, "StaleEngTemp")] = d(in.stale_eng_temp);
    v[slot(M, "StaleEngAux")] = d(in.stale_eng_aux);
    v[slot(M, "StaleFuel")] = d(in.stale_fuel);
    v[slot(M, "StaleAirData")] = d(in.stale_air_data);
    v[slot(M, "StaleAirSpeed")] = d(in.stale_air_speed);
    v[slot(M, "StaleNav")] = d(in.stale_nav);
    v[slot(M, "StaleGoal")] = d(in.stale_goal);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnHeartbeat& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnHeartbeat;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.uptime_s = v[slot(M, "Uptime")];
    out.planner_state = as_enum<PlannerState>(v[slot(M, "PlannerState")]);
    out.health = as_enum<NodeHealth>(v[slot(M, "Health")]);
    out.can_error_state = as_enum<CanErrorState>(v[slot(M, "CanErrorState")]);
    out.tx_overflow_seen = as_bool(v[slot(M, "TxOverflowSeen")]);
    out.rx_drop_seen = as_bool(v[slot(M, "RxDropSeen")]);
    out.holding_last_route = as_bool(v[slot(M, "HoldingLastRoute")]);
    out.stale_eng_fast = as_bool(v[slot(M, "StaleEngFast")]);
    out.stale_eng_temp = as_bool(v[slot(M, "StaleEngTemp")]);
    out.stale_eng_aux = as_bool(v[slot(M, "StaleEngAux")]);
    out.stale_fuel = as_bool(v[slot(M, "StaleFuel")]);
    out.stale_air_data = as_bool(v[slot(M, "StaleAirData")]);
    out.stale_air_speed = as_bool(v[slot(M, "StaleAirSpeed")]);
    out.stale_nav = as_bool(v[slot(M, "StaleNav")]);
    out.stale_goal = as_bool(v[slot(M, "StaleGoal")]);
  }
  return s;
}

EncodeStatus Codec::encode(const PlnRouteHdr& in, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteHdr;
  return encode_typed<M>(*this, 0, out, [&](Values<M>& v) {
    v[slot(M, "RouteId")] = static_cast<double>(in.route_id);
    v[slot(M, "NumWaypoints")] = static_cast<double>(in.num_waypoints);
    v[slot(M, "LimitsEpoch")] = static_cast<double>(in.limits_epoch);
    v[slot(M, "ReplanReason")] = code(in.replan_reason);
    v[slot(M, "RouteLength")] = in.route_length_m;
    v[slot(M, "PlanTime")] = in.plan_time_s;
    v[slot(M, "CoordFrame")] = code(in.coord_frame);
    v[slot(M, "EmergencyRoute")] = in.emergency ? 1.0 : 0.0;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteHdr& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteHdr;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.route_id = as_u8(v[slot(M, "RouteId")]);
    out.num_waypoints = as_u8(v[slot(M, "NumWaypoints")]);
    out.limits_epoch = as_u8(v[slot(M, "LimitsEpoch")]);
    out.replan_reason = as_enum<ReplanReason>(v[slot(M, "ReplanReason")]);
    out.route_length_m = v[slot(M, "RouteLength")];
    out.plan_time_s = v[slot(M, "PlanTime")];
    out.coord_frame = as_enum<CoordFrame>(v[slot(M, "CoordFrame")]);
    out.emergency = v[slot(M, "EmergencyRoute")] != 0.0;
  }
  return s;
}

EncodeStatus Codec::encode(const PlnRouteOrigin& in, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteOrigin;
  return encode_typed<M>(*this, 0, out, [&](Values<M>& v) {
    v[slot(M, "OriginLatitude")] = in.latitude_deg;
    v[slot(M, "OriginLongitude")] = in.longitude_deg;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteOrigin& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteOrigin;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.latitude_deg = v[slot(M, "OriginLatitude")];
    out.longitude_deg = v[slot(M, "OriginLongitude")];
  }
  return s;
}

EncodeStatus Codec::encode(const PlnRouteWp& in, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteWp;
  return encode_typed<M>(*this, 0, out, [&](Values<M>& v) {
    v[slot(M, "WpIndex")] = static_cast<double>(in.index);
    v[slot(M, "WpEast")] = in.east_m;
    v[slot(M, "WpNorth")] = in.north_m;
    v[slot(M, "WpUp")] = in.up_m;
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteWp& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteWp;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.index = as_u8(v[slot(M, "WpIndex")]);
    out.east_m = v[slot(M, "WpEast")];
    out.north_m = v[slot(M, "WpNorth")];
    out.up_m = v[slot(M, "WpUp")];
  }
  return s;
}

EncodeStatus Codec::encode(const PlnRouteEnd& in, CanFrame& out) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteEnd;
  return encode_typed<M>(*this, 0, out, [&](Values<M>& v) {
    v[slot(M, "RouteId")] = static_cast<double>(in.route_id);
    v[slot(M, "NumWaypoints")] = static_cast<double>(in.num_waypoints);
    v[slot(M, "RouteCrc16")] = static_cast<double>(in.route_crc16);
  });
}
DecodeStatus Codec::decode(const CanFrame& f, PlnRouteEnd& out, DecodeInfo& info) const noexcept {
  constexpr MsgId M = MsgId::kPlnRouteEnd;
  Values<M> v{};
  const DecodeStatus s = decode_typed<M>(*this, f, v, info);
  if (is_authentic(s)) {
    out.route_id = as_u8(v[slot(M, "RouteId")]);
    out.num_waypoints = as_u8(v[slot(M, "NumWaypoints")]);
    out.route_crc16 = as_u16(v[slot(M, "RouteCrc16")]);
  }
  return s;
}

}  // namespace hal::native
