#pragma once
// Test helpers for the telemetry tests (host code: exceptions and heap allowed).
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine_monitor/telemetry_config.hpp"
#include "hal/can_frame.hpp"
#include "hal/protocol/native.hpp"

namespace telemetry_test {

inline constexpr std::uint64_t kMs = 1'000'000ULL;
inline constexpr std::uint64_t kS = 1'000'000'000ULL;

// can-utils compact frame string: "123#DEADBEEF" (3 hex digits: 11-bit),
// "1F334455#11.22" (8 digits: 29-bit, or an error frame when bit 29 is set).
inline hal::CanFrame parse_cansend(const std::string& s) {
  const auto hash = s.find('#');
  if (hash == std::string::npos || (hash != 3 && hash != 8)) {
    throw std::invalid_argument("bad cansend frame: " + s);
  }
  hal::CanFrame f;
  const auto id = static_cast<std::uint32_t>(std::stoul(s.substr(0, hash), nullptr, 16));
  if (hash == 3) {
    f.id = id & hal::kCanSffMask;
  } else if ((id & hal::kCanErrFlag) != 0U) {
    f.id = id;  // error frame: class bits stay as written
  } else {
    f.id = hal::kCanEffFlag | (id & hal::kCanEffMask);
  }
  std::string hex;
  for (char c : s.substr(hash + 1)) {
    if (c != '.') {
      hex.push_back(c);
    }
  }
  if (hex.size() % 2 != 0 || hex.size() > 16) {
    throw std::invalid_argument("bad cansend payload: " + s);
  }
  f.len = static_cast<std::uint8_t>(hex.size() / 2);
  for (std::size_t i = 0; i < f.len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
  }
  return f;
}

inline std::vector<hal::CanFrame> parse_all(std::initializer_list<const char*> frames) {
  std::vector<hal::CanFrame> out;
  for (const char* s : frames) {
    out.push_back(parse_cansend(s));
  }
  return out;
}

// docs/can-notes.md Appendix A (published vectors).
inline const std::vector<hal::CanFrame>& appendix_a_ice_status() {
  static const std::vector<hal::CanFrame> v =
      parse_all({"10046014#6FE4820000000085", "10046014#006EA028007EA025", "10046014#555055B05C007E05",
                 "10046014#785DC05DB05C0025", "10046014#007A430000964405", "10046014#7C03404E007E1425",
                 "10046014#5F9A63007E45"});
  return v;
}

// Same frames with another transfer id in every tail byte (the transfer CRC
// does not cover the tail, so the transfer stays valid).
inline std::vector<hal::CanFrame> with_transfer_id(std::vector<hal::CanFrame> frames, std::uint8_t tid) {
  for (hal::CanFrame& f : frames) {
    std::uint8_t& tail = f.data[f.len - 1U];
    tail = static_cast<std::uint8_t>((tail & 0xE0U) | (tid & 0x1FU));
  }
  return frames;
}

// Port 0: flight bus with the native profile and DroneCAN; port 1: J1939
// engine bus. Rated power and reference torque are the ones the generated
// vectors assume (telemetry_vectors.py).
inline engine_monitor::TelemetryConfig two_bus_config() {
  engine_monitor::TelemetryConfig c;
  c.port_count = 2;
  c.ports[0] = {true, true, false};
  c.ports[1] = {false, false, true};
  c.dronecan.rated_power_w = 60000.0;
  c.j1939.reference_torque_nm = 250.0;
  return c;
}

// Typical native input messages (Appendix A values by default).
inline hal::native::EngFast eng_fast(double rpm = 5200.0, double power_w = 38500.0, double throttle_pct = 62.0,
                              hal::native::PowerSource src = hal::native::PowerSource::kMeasured) {
  hal::native::EngFast m;
  m.engine_speed_rpm = rpm;
  m.shaft_power_w = power_w;
  m.throttle_pct = throttle_pct;
  m.engine_state = hal::native::EngineState::kRunning;
  m.power_source = src;
  return m;
}

inline hal::native::AirData air_data(double p_pa = 89874.6, double oat_k = 281.65,
                              hal::native::OatSource src = hal::native::OatSource::kExternalProbe) {
  hal::native::AirData m;
  m.static_pressure_pa = p_pa;
  m.oat_k = oat_k;
  m.oat_source = src;
  return m;
}

inline hal::native::EngAux eng_aux(double avail_w = 52000.0, double flow = 250.0, double coolant_k = std::numeric_limits<double>::quiet_NaN()) {
  hal::native::EngAux m;
  m.max_available_power_w = avail_w;
  m.fuel_flow_cm3pm = flow;
  m.coolant_temp_k = coolant_k;
  return m;
}

}  // namespace telemetry_test
