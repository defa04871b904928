// J1939 parameter-group decoders (see j1939.hpp). Scaling and byte positions
// follow J1939-71 as summarised in docs/can-notes.md 3b; byte n below is 1-based in
// the standard and data[n-1] here.
#include "engine_monitor/j1939.hpp"

namespace engine_monitor::j1939 {

namespace {

constexpr double kCelsiusToKelvin = 273.15;
constexpr double kLitrePerHourToCm3PerMin = 1000.0 / 60.0;

[[nodiscard]] std::uint16_t u16(const hal::CanFrame& f, std::size_t first) noexcept {
  return static_cast<std::uint16_t>(f.data[first] | static_cast<std::uint16_t>(f.data[first + 1U] << 8U));
}

// physical = raw * scale + offset, for a raw value of class cls.
[[nodiscard]] Param scaled(RawClass cls, double raw, double scale, double offset) noexcept {
  Param p;
  p.cls = cls;
  if (p.valid()) {
    p.value = raw * scale + offset;
  }
  return p;
}
// 1- and 2-byte parameters (their not-available / error codes differ).
[[nodiscard]] Param p8(std::uint8_t raw, double scale, double offset) noexcept {
  return scaled(classify_u8(raw), static_cast<double>(raw), scale, offset);
}
[[nodiscard]] Param p16(std::uint16_t raw, double scale, double offset) noexcept {
  return scaled(classify_u16(raw), static_cast<double>(raw), scale, offset);
}

[[nodiscard]] DecodeStatus check(const hal::CanFrame& f, std::uint32_t pgn) noexcept {
  Id id;
  if (parse_id(f.id, id) != IdStatus::kOk) {
    return DecodeStatus::kNotData;
  }
  if (id.pgn != pgn) {
    return DecodeStatus::kWrongPgn;
  }
  if (f.len != kPayloadBytes) {
    return DecodeStatus::kBadLength;
  }
  return DecodeStatus::kOk;
}

// The frame checked against its PGN and length, then fill(msg) from its
// bytes; `out` is written only for a frame of that group.
template <class Msg, class Fill>
[[nodiscard]] DecodeStatus decode_group(const hal::CanFrame& f, std::uint32_t pgn, Msg& out, Fill fill) noexcept {
  const DecodeStatus st = check(f, pgn);
  if (st != DecodeStatus::kOk) {
    return st;
  }
  Msg m;
  fill(m);
  out = m;
  return DecodeStatus::kOk;
}

}  // namespace

IdStatus parse_id(std::uint32_t can_id, Id& out) noexcept {
  std::uint32_t id = 0;
  if (const IdStatus s = hal::extended_data_id<IdStatus>(can_id, id); s != IdStatus::kOk) {
    return s;
  }
  const std::uint32_t pf = (id >> 16U) & 0xFFU;
  const std::uint32_t ps = (id >> 8U) & 0xFFU;
  const std::uint32_t edp_dp = (id >> 24U) & 0x3U;
  out.priority = static_cast<std::uint8_t>((id >> 26U) & 0x7U);
  out.source_address = static_cast<std::uint8_t>(id & 0xFFU);
  if (pf >= 240U) {  // PDU2: PS is the group extension, part of the PGN
    out.pgn = (edp_dp << 16U) | (pf << 8U) | ps;
    out.destination = kGlobalAddress;
  } else {  // PDU1: PS is the destination address
    out.pgn = (edp_dp << 16U) | (pf << 8U);
    out.destination = static_cast<std::uint8_t>(ps);
  }
  return IdStatus::kOk;
}

DecodeStatus decode_eec1(const hal::CanFrame& f, Eec1& out) noexcept {
  return decode_group(f, kPgnEec1, out, [&f](Eec1& e) {
    const auto mode = static_cast<std::uint8_t>(f.data[0] & 0x0FU);
    e.torque_mode.cls = classify_u4(mode);
    if (e.torque_mode.valid()) {
      e.torque_mode.value = static_cast<double>(mode);
    }
    e.drivers_demand_torque_percent = p8(f.data[1], 1.0, -125.0);
    e.actual_torque_percent = p8(f.data[2], 1.0, -125.0);
    e.engine_speed_rpm = p16(u16(f, 3), 0.125, 0.0);
    e.controlling_source_address.cls = RawClass::kValid;  // any address is a value
    e.controlling_source_address.value = static_cast<double>(f.data[5]);
  });
}

DecodeStatus decode_et1(const hal::CanFrame& f, Et1& out) noexcept {
  return decode_group(f, kPgnEt1, out, [&f](Et1& e) {
    e.coolant_temp_k = p8(f.data[0], 1.0, -40.0 + kCelsiusToKelvin);
    e.fuel_temp_k = p8(f.data[1], 1.0, -40.0 + kCelsiusToKelvin);
    e.oil_temp_k = p16(u16(f, 2), 0.03125, -273.0 + kCelsiusToKelvin);
  });
}

DecodeStatus decode_amb(const hal::CanFrame& f, Amb& out) noexcept {
  return decode_group(f, kPgnAmb, out, [&f](Amb& a) {
    a.barometric_pressure_pa = p8(f.data[0], 500.0, 0.0);
    a.ambient_air_temp_k = p16(u16(f, 3), 0.03125, -273.0 + kCelsiusToKelvin);
    a.engine_air_inlet_temp_k = p8(f.data[5], 1.0, -40.0 + kCelsiusToKelvin);
  });
}

DecodeStatus decode_lfe(const hal::CanFrame& f, Lfe& out) noexcept {
  return decode_group(f, kPgnLfe, out, [&f](Lfe& l) {
    l.fuel_rate_cm3_per_min = p16(u16(f, 0), 0.05 * kLitrePerHourToCm3PerMin, 0.0);
    l.throttle_fraction = p8(f.data[6], 0.004, 0.0);
  });
}

}  // namespace engine_monitor::j1939
