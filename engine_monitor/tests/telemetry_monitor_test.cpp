// TelemetryMonitor: validation faults, staleness on a manual clock, source
// priorities, error frames, foreign floods, the degraded flag and the flight
// condition hand-off. Native frames come from the bus codec (hal::native::Codec), or
// are crafted by hand where the codec would refuse to produce them.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "engine_monitor/native_input.hpp"
#include "engine_monitor/telemetry_limits.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "hal/clock.hpp"
#include "monitor_fixture.hpp"
#include "telemetry_test_support.hpp"

using namespace engine_monitor;
using hal::native::MsgId;
using telemetry_test::appendix_a_ice_status;
using telemetry_test::kMs;
using telemetry_test::kS;
using telemetry_test::parse_cansend;
using telemetry_test::two_bus_config;
using telemetry_test::with_transfer_id;
using telemetry_test::eng_fast;
using telemetry_test::air_data;
using telemetry_test::eng_aux;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A protected native frame built byte by byte (for raw values the encoder
// would clamp): `raw` little-endian in bytes 0..5, counter, CRC-8.
hal::CanFrame crafted(std::uint32_t id, std::uint64_t raw, std::uint8_t counter) {
  hal::CanFrame f;
  f.id = id;
  f.len = 8;
  for (std::size_t i = 0; i < 6; ++i) {
    f.data[i] = static_cast<std::uint8_t>((raw >> (8U * i)) & 0xFFU);
  }
  f.data[6] = static_cast<std::uint8_t>(counter & 0x0FU);
  f.data[7] = hal::native::frame_crc8(id, f.data);
  return f;
}

// DroneCAN StaticTemperature single frame: float16 K, variance, tail.
hal::CanFrame dc_temperature(std::uint16_t half_k, std::uint8_t tid, std::uint8_t node = 21) {
  hal::CanFrame f;
  f.id = dronecan::make_message_id(16, dronecan::kStaticTemperatureTypeId, node);
  f.len = 5;
  f.data = {static_cast<std::uint8_t>(half_k & 0xFFU), static_cast<std::uint8_t>(half_k >> 8U), 0x00, 0x34,
            dronecan::make_tail(true, true, false, tid), 0, 0, 0};
  return f;
}

// DroneCAN StaticPressure single frame (float32 Pa).
hal::CanFrame dc_pressure(float pa, std::uint8_t tid, std::uint8_t node = 21) {
  const auto bits = std::bit_cast<std::uint32_t>(pa);
  hal::CanFrame f;
  f.id = dronecan::make_message_id(16, dronecan::kStaticPressureTypeId, node);
  f.len = 7;
  f.data = {static_cast<std::uint8_t>(bits), static_cast<std::uint8_t>(bits >> 8U),
            static_cast<std::uint8_t>(bits >> 16U), static_cast<std::uint8_t>(bits >> 24U), 0x00, 0x44,
            dronecan::make_tail(true, true, false, tid), 0};
  return f;
}

// J1939 AMB with the given raw ambient temperature and baro (0xFF = NA).
hal::CanFrame j1939_amb(std::uint16_t ambient_raw, std::uint8_t baro_raw = 0xFF) {
  hal::CanFrame f;
  f.id = j1939::make_pdu2_id(6, j1939::kPgnAmb, 0x00);
  f.len = 8;
  f.data = {baro_raw, 0xFF, 0xFF, static_cast<std::uint8_t>(ambient_raw & 0xFFU),
            static_cast<std::uint8_t>(ambient_raw >> 8U), 0xFF, 0xFF, 0xFF};
  return f;
}

class MonitorTest : public telemetry_test::MonitorFixture {
 protected:
  template <typename M>
  hal::CanFrame make(const M& m, MsgId id) {
    hal::CanFrame f;
    const auto st = codec.encode(m, counters.next(id), f);
    EXPECT_TRUE(st == hal::native::EncodeStatus::kOk || st == hal::native::EncodeStatus::kSaturated);
    return f;
  }
  template <typename M>
  hal::CanFrame make_with_counter(const M& m, std::uint8_t counter) {
    hal::CanFrame f;
    EXPECT_EQ(codec.encode(m, counter, f), hal::native::EncodeStatus::kOk);
    return f;
  }
  // The inputs the limits need, fresh.
  void feed_nominal() {
    EXPECT_EQ(feed(make(eng_fast(), MsgId::kEngFast)), FrameStatus::kAccepted);
    EXPECT_EQ(feed(make(eng_aux(), MsgId::kEngAux)), FrameStatus::kAccepted);
    EXPECT_EQ(feed(make(air_data(), MsgId::kAirData)), FrameStatus::kAccepted);
  }
  const MessageCounters& c(TelemetryMessage m) const { return mon.counters(m); }
  // Re-initialises the monitor with two_bus_config() as change(cfg) leaves it.
  template <typename Change>
  ConfigStatus init_changed(Change change) {
    TelemetryConfig cfg = two_bus_config();
    change(cfg);
    return mon.init(cfg);
  }
  // The outside air temperature the monitor holds, and its source.
  void expect_oat(double k, TelemetrySource source) {
    EXPECT_DOUBLE_EQ(mon.state().oat_k, k);
    EXPECT_EQ(mon.state().info(Quantity::kOat).source, source);
  }
};

}  // namespace

// ------------------------------------------------------------- golden

TEST_F(MonitorTest, NativeAppendixAVectors) {
  for (const char* s : {"310#80A20A0F9B02030A", "311#B3110426610E03A5", "312#5014C409FFFF035F",
                        "318#BAB60D056E000383"}) {
    EXPECT_EQ(feed(parse_cansend(s)), FrameStatus::kAccepted) << s;
  }
  update();
  const TelemetryState& st = mon.state();
  EXPECT_EQ(st.engine_speed_rpm, 5200.0);
  EXPECT_DOUBLE_EQ(st.shaft_power_w, 38500.0);
  EXPECT_DOUBLE_EQ(st.throttle_fraction, 0.62);
  EXPECT_EQ(st.engine_state, EngineState::kRunning);
  EXPECT_DOUBLE_EQ(st.cht_max_k, 453.1);
  EXPECT_DOUBLE_EQ(st.egt_max_k, 973.2);
  EXPECT_DOUBLE_EQ(st.oil_temp_k, 368.1);
  EXPECT_DOUBLE_EQ(st.available_power_w, 52000.0);
  EXPECT_DOUBLE_EQ(st.fuel_flow_cm3_per_min, 250.0);
  EXPECT_TRUE(std::isnan(st.coolant_temp_k));
  EXPECT_EQ(st.info(Quantity::kCoolantTemp).validity, QuantityValidity::kNotAvailable);
  EXPECT_DOUBLE_EQ(st.static_pressure_pa, 89874.6);
  EXPECT_DOUBLE_EQ(st.oat_k, 281.65);
  EXPECT_EQ(st.info(Quantity::kOat).source, TelemetrySource::kNative);
  EXPECT_FALSE(mon.degraded());
}

// ------------------------------------------------------------- faults

TEST_F(MonitorTest, BadCrcIsDroppedAndCounted) {
  hal::CanFrame f = make(eng_fast(), MsgId::kEngFast);
  f.data[1] ^= 0x10U;
  EXPECT_EQ(feed(f), FrameStatus::kBadCrc);
  hal::CanFrame relabelled = make(air_data(), MsgId::kAirData);
  relabelled.id = 0x319;  // valid CRC for 0x318, moved to another id: the id is inside the CRC
  EXPECT_EQ(feed(relabelled), FrameStatus::kBadCrc);
  update();
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).crc_errors, 1U);
  EXPECT_EQ(c(TelemetryMessage::kNativeAirSpeed).crc_errors, 1U);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).accepted, 0U);
  EXPECT_EQ(mon.state().info(Quantity::kEngineSpeed).validity, QuantityValidity::kMissing);
  EXPECT_EQ(mon.fault_summary().crc_errors, 2U);
}

TEST_F(MonitorTest, WrongDlcIsDroppedAndCounted) {
  hal::CanFrame f = make(eng_fast(), MsgId::kEngFast);
  f.len = 7;
  EXPECT_EQ(feed(f), FrameStatus::kBadDlc);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).dlc_errors, 1U);
  hal::CanFrame too_long = make(eng_fast(), MsgId::kEngFast);
  too_long.len = 9;  // impossible classic frame: counted as invalid, never read past data[7]
  EXPECT_EQ(feed(too_long), FrameStatus::kBadDlc);
  EXPECT_EQ(mon.port(0).invalid_frames, 1U);
  update();
  EXPECT_FALSE(mon.state().fresh(Quantity::kEngineSpeed));
  EXPECT_EQ(mon.fault_summary().dlc_errors, 1U);
  EXPECT_EQ(mon.fault_summary().invalid_frames, 1U);
}

TEST_F(MonitorTest, CounterGapCountsLostFramesAndAccepts) {
  EXPECT_EQ(feed(make_with_counter(eng_fast(5000.0), 0)), FrameStatus::kAccepted);
  EXPECT_EQ(feed(make_with_counter(eng_fast(5010.0), 1)), FrameStatus::kAccepted);
  EXPECT_EQ(feed(make_with_counter(eng_fast(5020.0), 4)), FrameStatus::kAccepted);  // 2 and 3 lost
  EXPECT_EQ(feed(make_with_counter(eng_fast(5030.0), 1)), FrameStatus::kAccepted);  // wraps: 5..0 lost (12)
  update();
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).lost, 2U + 12U);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).accepted, 4U);
  EXPECT_EQ(mon.state().engine_speed_rpm, 5030.0);
}

TEST_F(MonitorTest, DuplicateCounterIsDropped) {
  EXPECT_EQ(feed(make_with_counter(eng_fast(5000.0), 7)), FrameStatus::kAccepted);
  EXPECT_EQ(feed(make_with_counter(eng_fast(6000.0), 7)), FrameStatus::kDuplicate);  // same counter, new content
  update();
  EXPECT_EQ(mon.state().engine_speed_rpm, 5000.0);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).duplicates, 1U);
  EXPECT_EQ(mon.fault_summary().duplicates, 1U);
}

TEST_F(MonitorTest, FrozenCounterMakesTheMessageStaleAndIsReported) {
  feed(make_with_counter(eng_fast(), 0));
  feed(make(eng_aux(), MsgId::kEngAux));
  feed(make(air_data(), MsgId::kAirData));
  update();
  ASSERT_FALSE(mon.degraded());
  // The ECU task hangs: the same frame every 50 ms; ENG_AUX and AIR_DATA stay alive.
  for (int k = 1; k <= 6; ++k) {
    clock.advance_ns(50 * kMs);
    EXPECT_EQ(feed(make_with_counter(eng_fast(), 0)), FrameStatus::kDuplicate);
    if (k % 3 == 0) {
      feed(make(eng_aux(), MsgId::kEngAux));
    }
    feed(make(air_data(), MsgId::kAirData));
    update();
    const bool fresh = k * 50 <= 150;  // stale after 3 periods (150 ms) without an accepted frame
    EXPECT_EQ(mon.message_fresh(TelemetryMessage::kNativeEngFast), fresh) << k;
    EXPECT_EQ(mon.state().fresh(Quantity::kEngineState), fresh) << k;
  }
  const TelemetryFaultSummary s = mon.fault_summary();
  EXPECT_NE(s.frozen_mask & bit(TelemetryMessage::kNativeEngFast), 0U);
  EXPECT_NE(s.stale_mask & bit(TelemetryMessage::kNativeEngFast), 0U);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).frozen_events, 1U);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).stale_events, 1U);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).duplicates, 6U);
  EXPECT_TRUE(mon.degraded());
  EXPECT_NE(mon.degraded_reasons() & degraded_reason::kEngineState, 0U);
  EXPECT_EQ(mon.degraded_reasons() & degraded_reason::kEnginePower, 0U);  // ENG_AUX still gives available power
  // The task recovers: the next counter value is accepted at once.
  clock.advance_ns(50 * kMs);
  EXPECT_EQ(feed(make_with_counter(eng_fast(), 1)), FrameStatus::kAccepted);
  feed(make(air_data(), MsgId::kAirData));
  update();
  EXPECT_TRUE(mon.message_fresh(TelemetryMessage::kNativeEngFast));
  EXPECT_EQ(mon.fault_summary().frozen_mask, 0U);
  EXPECT_FALSE(mon.degraded());
  EXPECT_EQ(mon.fault_summary().degraded_entries, 1U);
}

TEST_F(MonitorTest, StaleInputOnTheManualClock) {
  const std::uint64_t t0 = clock.now_ns();
  feed_nominal();
  update();
  ASSERT_TRUE(mon.state().fresh(Quantity::kStaticPressure));
  // AIR_DATA: 50 ms period, stale after exactly 150 ms without an accepted frame.
  clock.set_ns(t0 + 150 * kMs);
  feed(make(eng_fast(), MsgId::kEngFast));
  update();
  EXPECT_TRUE(mon.state().fresh(Quantity::kStaticPressure));
  clock.set_ns(t0 + 150 * kMs + 1);
  update();
  const TelemetryState& st = mon.state();
  EXPECT_EQ(st.info(Quantity::kStaticPressure).validity, QuantityValidity::kStale);
  EXPECT_TRUE(std::isnan(st.static_pressure_pa));
  EXPECT_TRUE(std::isnan(st.oat_k));
  EXPECT_TRUE(st.info(Quantity::kStaticPressure).has_value);
  EXPECT_EQ(st.info(Quantity::kStaticPressure).updated_ns, t0);  // the age is kept
  EXPECT_EQ(st.age_ns(Quantity::kStaticPressure), 150 * kMs + 1);
  EXPECT_EQ(st.info(Quantity::kStaticPressure).source, TelemetrySource::kNative);
  EXPECT_TRUE(st.fresh(Quantity::kEngineSpeed));  // refreshed at t0 + 150 ms
  EXPECT_TRUE(mon.degraded());
  EXPECT_EQ(mon.degraded_reasons(), degraded_reason::kStaticPressure | degraded_reason::kOat);
  EXPECT_FALSE(mon.message_fresh(TelemetryMessage::kNativeAirData));
  hal::native::PlnHeartbeat hb;
  native_input::fill_heartbeat_stale_bits(mon.stale_mask(), hb);
  EXPECT_TRUE(hb.stale_air_data);
  EXPECT_FALSE(hb.stale_eng_fast);
  EXPECT_TRUE(hb.stale_nav);   // never received
  EXPECT_EQ(mon.fault_summary().stale_events, 1U);  // AIR_DATA went fresh -> stale; ENG_AUX (600 ms) is still fresh
}

TEST_F(MonitorTest, NotAvailableGivesNanAndKeepsTheAge) {
  const std::uint64_t t0 = clock.now_ns();
  feed(make(eng_aux(52000.0, 250.0, 355.5), MsgId::kEngAux));
  update();
  EXPECT_DOUBLE_EQ(mon.state().coolant_temp_k, 355.5);
  clock.advance_ns(200 * kMs);
  feed(make(eng_aux(51000.0, 240.0, kNaN), MsgId::kEngAux));  // coolant raw all-ones
  update();
  const TelemetryState& st = mon.state();
  EXPECT_TRUE(std::isnan(st.coolant_temp_k));
  EXPECT_EQ(st.info(Quantity::kCoolantTemp).validity, QuantityValidity::kNotAvailable);
  EXPECT_EQ(st.info(Quantity::kCoolantTemp).updated_ns, t0);
  EXPECT_EQ(st.age_ns(Quantity::kCoolantTemp), 200 * kMs);
  EXPECT_DOUBLE_EQ(st.available_power_w, 51000.0);  // the rest of the frame is used
  EXPECT_EQ(c(TelemetryMessage::kNativeEngAux).not_available, 1U);
}

TEST_F(MonitorTest, OutOfRangeValuesAreRejectedAndCounted) {
  // 2000 Pa: inside the signal's range, outside the plausibility range (5 kPa..110 kPa).
  EXPECT_EQ(feed(make(air_data(2000.0, 281.65), MsgId::kAirData)), FrameStatus::kAccepted);
  // CHT raw 1000 (100 K): below the signal's minimum (150 K); the encoder would clamp, so craft it.
  const std::uint64_t raw = 1000U | (static_cast<std::uint64_t>(9000U) << 16U) | (static_cast<std::uint64_t>(3600U) << 32U);
  EXPECT_EQ(feed(crafted(0x311, raw, 0)), FrameStatus::kAccepted);
  update();
  const TelemetryState& st = mon.state();
  EXPECT_EQ(st.info(Quantity::kStaticPressure).validity, QuantityValidity::kMissing);
  EXPECT_TRUE(st.fresh(Quantity::kOat));
  EXPECT_EQ(st.info(Quantity::kChtMax).validity, QuantityValidity::kMissing);
  EXPECT_DOUBLE_EQ(st.egt_max_k, 900.0);
  EXPECT_DOUBLE_EQ(st.oil_temp_k, 360.0);
  EXPECT_EQ(c(TelemetryMessage::kNativeAirData).range_rejected, 1U);
  EXPECT_EQ(c(TelemetryMessage::kNativeEngTemp).range_rejected, 1U);
  EXPECT_EQ(mon.fault_summary().range_rejected, 2U);
}

TEST_F(MonitorTest, PowerSourceNotAvailableOverridesTheShaftPowerValue) {
  feed(make(eng_fast(5200.0, 38500.0, 62.0, hal::native::PowerSource::kNotAvailable), MsgId::kEngFast));
  update();
  EXPECT_EQ(mon.state().info(Quantity::kShaftPower).validity, QuantityValidity::kNotAvailable);
  EXPECT_TRUE(std::isnan(mon.state().shaft_power_w));
  EXPECT_EQ(mon.state().engine_speed_rpm, 5200.0);
  feed(make(eng_fast(5200.0, 38500.0, 62.0, hal::native::PowerSource::kEcuModel), MsgId::kEngFast));
  update();
  EXPECT_DOUBLE_EQ(mon.state().shaft_power_w, 38500.0);
  EXPECT_TRUE(mon.state().info(Quantity::kShaftPower).estimated);  // the ECU's model is not a measurement
}

TEST_F(MonitorTest, IsaAssumedOatIsNotAMeasurementUnlessConfigured) {
  feed(make(air_data(70121.0, 268.0, hal::native::OatSource::kIsaAssumed), MsgId::kAirData));
  update();
  EXPECT_EQ(mon.state().info(Quantity::kOat).validity, QuantityValidity::kNotAvailable);
  ASSERT_EQ(init_changed([](TelemetryConfig& c) { c.native.accept_isa_assumed_oat = true; }), ConfigStatus::kOk);
  feed(make(air_data(70121.0, 268.0, hal::native::OatSource::kIsaAssumed), MsgId::kAirData));
  update();
  EXPECT_DOUBLE_EQ(mon.state().oat_k, 268.0);
  EXPECT_TRUE(mon.state().info(Quantity::kOat).estimated);
}

// --------------------------------------------------------- priorities

TEST_F(MonitorTest, SourcePriorityNativeThenDroneCanThenJ1939) {
  const std::uint64_t t0 = clock.now_ns();
  // Native OAT 280 K, DroneCAN 288.25 K (0x5C81), J1939 -10 degC (raw 8416).
  feed(make(air_data(89874.6, 280.0), MsgId::kAirData));
  EXPECT_EQ(feed(dc_temperature(0x5C81, 0)), FrameStatus::kAccepted);
  EXPECT_EQ(feed(j1939_amb(8416), 1), FrameStatus::kAccepted);
  update();
  expect_oat(280.0, TelemetrySource::kNative);
  // Native stops; DroneCAN continues every 100 ms.
  std::uint8_t tid = 1;
  for (std::uint64_t t = 100; t <= 200; t += 100) {
    clock.set_ns(t0 + t * kMs);
    feed(dc_temperature(0x5C81, tid++));
  }
  update();  // native last accepted 200 ms ago > 150 ms
  EXPECT_EQ(mon.state().oat_k, 288.25);
  EXPECT_EQ(mon.state().info(Quantity::kOat).source, TelemetrySource::kDroneCan);
  // DroneCAN stops too (stale after 300 ms); J1939 AMB (1 s period, 3 s stale) fills in.
  clock.set_ns(t0 + 600 * kMs);
  update();
  expect_oat(263.15, TelemetrySource::kJ1939);
  // Native comes back: it wins immediately.
  feed(make(air_data(89874.6, 280.5), MsgId::kAirData));
  update();
  expect_oat(280.5, TelemetrySource::kNative);
}

TEST_F(MonitorTest, SourcePriorityIsConfigurable) {
  ASSERT_EQ(init_changed([](TelemetryConfig& c) {
    c.source_priority = {TelemetrySource::kJ1939, TelemetrySource::kNative, TelemetrySource::kDroneCan};
  }), ConfigStatus::kOk);
  feed(make(air_data(89874.6, 280.0), MsgId::kAirData));
  feed(dc_temperature(0x5C81, 0));
  feed(j1939_amb(8416), 1);
  update();
  expect_oat(263.15, TelemetrySource::kJ1939);
}

TEST_F(MonitorTest, CoarseBarometersAreFallbacksOnlyForStaticPressure) {
  ASSERT_EQ(init_changed([](TelemetryConfig& c) {
    c.source_priority = {TelemetrySource::kJ1939, TelemetrySource::kDroneCan, TelemetrySource::kNative};
  }), ConfigStatus::kOk);
  // ECU barometers only: DroneCAN 1120 atmospheric 90 kPa, J1939 AMB 97.5 kPa.
  for (const hal::CanFrame& f : appendix_a_ice_status()) {
    feed(f);
  }
  feed(j1939_amb(8416, 0xC3), 1);
  update();
  EXPECT_DOUBLE_EQ(mon.state().static_pressure_pa, 97500.0);  // both coarse: priority decides (J1939 first)
  EXPECT_TRUE(mon.state().info(Quantity::kStaticPressure).coarse);
  // A real static-pressure sensor (DroneCAN 1028) beats any coarse source, whatever the priority.
  feed(dc_pressure(89874.6F, 0));
  update();
  EXPECT_EQ(mon.state().static_pressure_pa, static_cast<double>(89874.6F));
  EXPECT_FALSE(mon.state().info(Quantity::kStaticPressure).coarse);
  EXPECT_EQ(mon.state().info(Quantity::kStaticPressure).source, TelemetrySource::kDroneCan);
}

// --------------------------------------------------------- DroneCAN in the monitor

TEST_F(MonitorTest, DroneCanTransfersThroughTheMonitor) {
  const auto& frames = appendix_a_ice_status();
  for (std::size_t i = 0; i + 1 < frames.size(); ++i) {
    EXPECT_EQ(feed(frames[i]), FrameStatus::kPartial);
  }
  EXPECT_EQ(feed(frames.back()), FrameStatus::kAccepted);
  // The same transfer again: one duplicate, the rest discarded quietly.
  EXPECT_EQ(feed(frames[0]), FrameStatus::kDuplicate);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    EXPECT_EQ(feed(frames[i]), FrameStatus::kDiscarded);
  }
  // Corrupted transfer: rejected by the transfer CRC.
  auto bad = with_transfer_id(frames, 6);
  bad[4].data[2] ^= 0x80U;
  for (std::size_t i = 0; i + 1 < bad.size(); ++i) {
    feed(bad[i]);
  }
  EXPECT_EQ(feed(bad.back()), FrameStatus::kTransferError);
  update();
  EXPECT_EQ(c(TelemetryMessage::kDroneCanIceStatus).accepted, 1U);
  EXPECT_EQ(c(TelemetryMessage::kDroneCanIceStatus).duplicates, 1U);
  EXPECT_EQ(c(TelemetryMessage::kDroneCanIceStatus).transfer_errors, 1U);
  EXPECT_EQ(mon.dronecan_counters(0).crc_errors, 1U);
  EXPECT_EQ(mon.fault_summary().dronecan_malformed, 1U);
  EXPECT_EQ(mon.state().engine_speed_rpm, 5200.0);
  EXPECT_TRUE(mon.state().info(Quantity::kShaftPower).estimated);
  EXPECT_DOUBLE_EQ(mon.state().shaft_power_w, 0.55 * 60000.0);
}

TEST_F(MonitorTest, DroneCanNodeAndEcuFilters) {
  ASSERT_EQ(init_changed([](TelemetryConfig& c) {
    c.dronecan.engine_node_id = 20;
    c.dronecan.ecu_index = 1;
  }), ConfigStatus::kOk);
  const auto frames = appendix_a_ice_status();  // node 20, ecu_index 0
  FrameStatus last = FrameStatus::kAccepted;
  for (const hal::CanFrame& f : frames) {
    last = feed(f);
  }
  EXPECT_EQ(last, FrameStatus::kForeign);  // complete and valid, but another ECU
  hal::CanFrame other_node = frames[0];
  other_node.id = dronecan::make_message_id(16, 1120, 22);
  EXPECT_EQ(feed(other_node), FrameStatus::kForeign);
  EXPECT_EQ(mon.dronecan_counters(0).frames, frames.size());  // the other node never reached reassembly
}

TEST_F(MonitorTest, FrozenDroneCanSenderGoesStale) {
  // StaticTemperature every 100 ms with a transfer id that never advances.
  feed(dc_temperature(0x5C81, 3));
  update();
  ASSERT_TRUE(mon.message_fresh(TelemetryMessage::kDroneCanStaticTemperature));
  for (int k = 1; k <= 4; ++k) {
    clock.advance_ns(100 * kMs);
    EXPECT_EQ(feed(dc_temperature(0x5C81, 3)), FrameStatus::kDuplicate);
    update();
  }
  EXPECT_FALSE(mon.message_fresh(TelemetryMessage::kDroneCanStaticTemperature));
  EXPECT_EQ(c(TelemetryMessage::kDroneCanStaticTemperature).frozen_events, 1U);
  EXPECT_EQ(mon.state().info(Quantity::kOat).validity, QuantityValidity::kStale);
}

// ------------------------------------------------------- error frames

TEST_F(MonitorTest, ErrorFramesAndBusOff) {
  feed_nominal();
  update();
  ASSERT_FALSE(mon.degraded());
  EXPECT_EQ(feed(parse_cansend("20000004#0020000000000000")), FrameStatus::kErrorFrame);  // CRTL TX passive
  EXPECT_EQ(mon.port(0).bus_state, hal::BusState::kErrorPassive);
  EXPECT_EQ(feed(parse_cansend("20000004#0008000000000000")), FrameStatus::kErrorFrame);  // back to warning
  EXPECT_EQ(mon.port(0).bus_state, hal::BusState::kErrorWarning);
  feed(parse_cansend("20000004#0001000000000000"));  // RX overflow in the controller
  feed(parse_cansend("20000008#0000000000000000"));  // protocol violation
  feed(parse_cansend("20000200#0000000000006080"));  // error counters
  EXPECT_EQ(mon.port(0).tx_error_count, 0x60U);
  EXPECT_EQ(mon.port(0).rx_error_count, 0x80U);
  EXPECT_EQ(feed(parse_cansend("20000040#0000000000000000")), FrameStatus::kErrorFrame);  // bus-off
  EXPECT_EQ(mon.port(0).bus_state, hal::BusState::kBusOff);
  update();
  EXPECT_TRUE(mon.degraded());
  EXPECT_EQ(mon.degraded_reasons(), degraded_reason::kBusOff);
  EXPECT_EQ(mon.fault_summary().worst_bus_state, hal::BusState::kBusOff);
  EXPECT_EQ(feed(parse_cansend("20000100#0000000000000000")), FrameStatus::kErrorFrame);  // restarted
  EXPECT_EQ(mon.port(0).bus_state, hal::BusState::kErrorActive);
  update();
  EXPECT_FALSE(mon.degraded());
  // Bus-off again, then data arrives without a RESTARTED frame: the bus works again.
  feed(parse_cansend("20000040#0000000000000000"));
  EXPECT_EQ(feed(make(eng_fast(), MsgId::kEngFast)), FrameStatus::kAccepted);
  EXPECT_EQ(mon.port(0).bus_state, hal::BusState::kErrorActive);
  const PortCounters& p = mon.port(0);
  EXPECT_EQ(p.error_frames, 8U);
  EXPECT_EQ(p.bus_off_events, 2U);
  EXPECT_EQ(p.restarted_events, 1U);
  EXPECT_EQ(p.error_passive_events, 1U);
  EXPECT_EQ(p.error_warning_events, 1U);
  EXPECT_EQ(p.controller_overflows, 1U);
  EXPECT_EQ(p.protocol_errors, 1U);
  EXPECT_EQ(p.recovered_implicitly, 1U);
  const TelemetryFaultSummary s = mon.fault_summary();
  EXPECT_EQ(s.error_frames, 8U);
  EXPECT_EQ(s.bus_off_events, 2U);
  EXPECT_EQ(s.degraded_entries, 1U);
}

TEST_F(MonitorTest, BusOffOnTheEnginePortDegrades) {
  feed_nominal();
  feed(parse_cansend("20000040#0000000000000000"), 1);
  update();
  EXPECT_EQ(mon.degraded_reasons(), degraded_reason::kBusOff);
  EXPECT_EQ(mon.port(0).bus_state, hal::BusState::kErrorActive);
}

// ------------------------------------------------------------- floods

TEST_F(MonitorTest, ForeignExtendedFloodIsCountedAtBoundedCost) {
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  const auto next_id = [&x]() {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    std::uint32_t id = static_cast<std::uint32_t>(x >> 35U) & hal::kCanEffMask;
    const std::uint32_t type = (id >> 8U) & 0xFFFFU;
    if (type == 1120U || type == 1028U || type == 1029U) {
      id ^= 0x10000U;  // type bit 8: a foreign flood, never one of our types
    }
    return hal::kCanEffFlag | id;
  };
  constexpr int kFrames = 100000;
  std::uint64_t foreign_work = 0;
  for (int i = 0; i < kFrames; ++i) {
    clock.advance_ns(10'000);  // 100 kframes/s: ten times what a 1 Mbit/s bus can carry
    hal::CanFrame f;
    f.id = next_id();
    f.len = static_cast<std::uint8_t>(x % 9U);
    f.data = {0x80, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0xC5};
    const std::uint64_t before = mon.work_units();
    EXPECT_EQ(feed(f), FrameStatus::kForeign);
    foreign_work += mon.work_units() - before;
    if (i % 5000 == 0) {  // the real traffic keeps flowing (every 50 ms)
      feed_nominal();
      update();
      EXPECT_FALSE(mon.degraded()) << i;
    }
  }
  EXPECT_EQ(mon.port(0).foreign_extended, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(mon.fault_summary().foreign, static_cast<std::uint64_t>(kFrames));
  EXPECT_LE(foreign_work, 2U * kFrames);               // O(1) per foreign frame
  EXPECT_EQ(mon.dronecan_counters(0).frames, 0U);       // none reached the reassembler
  EXPECT_EQ(c(TelemetryMessage::kNativeEngFast).accepted, static_cast<std::uint64_t>(kFrames / 5000));
}

TEST_F(MonitorTest, FloodOfDroneCanStartFramesIsBoundedBySlots) {
  // Every node id starts an ICE-status transfer and never finishes it.
  hal::CanFrame start = appendix_a_ice_status()[0];
  for (std::uint8_t node = 1; node <= 127; ++node) {
    start.id = dronecan::make_message_id(16, 1120, node);
    const FrameStatus st = feed(start);
    EXPECT_TRUE(st == FrameStatus::kPartial || st == FrameStatus::kTransferError) << int{node};
  }
  EXPECT_EQ(mon.dronecan_counters(0).slots_exhausted, 127U - kDroneCanRxSlots);
  EXPECT_EQ(mon.fault_summary().dronecan_slots_exhausted, 127U - kDroneCanRxSlots);
  // With the engine node configured, the same flood cannot touch reassembly.
  ASSERT_EQ(init_changed([](TelemetryConfig& c) { c.dronecan.engine_node_id = 20; }), ConfigStatus::kOk);
  for (std::uint8_t node = 1; node <= 127; ++node) {
    if (node == 20) {
      continue;
    }
    start.id = dronecan::make_message_id(16, 1120, node);
    EXPECT_EQ(feed(start), FrameStatus::kForeign);
  }
  FrameStatus last = FrameStatus::kForeign;
  for (const hal::CanFrame& f : appendix_a_ice_status()) {
    last = feed(f);
  }
  EXPECT_EQ(last, FrameStatus::kAccepted);
}

TEST_F(MonitorTest, ForeignStandardFramesAndRemoteFrames) {
  EXPECT_EQ(feed(parse_cansend("123#0102")), FrameStatus::kForeign);      // outside the native block
  EXPECT_EQ(feed(parse_cansend("300#0000000000000000")), FrameStatus::kForeign);  // PLN_LIMITS_A: our output
  hal::CanFrame rtr = parse_cansend("310#");
  rtr.id |= hal::kCanRtrFlag;
  EXPECT_EQ(feed(rtr), FrameStatus::kForeign);
  EXPECT_EQ(feed(parse_cansend("310#80A20A0F9B02030A"), 1), FrameStatus::kForeign);  // native is off on port 1
  EXPECT_EQ(mon.port(0).foreign_standard, 2U);
  EXPECT_EQ(mon.port(0).remote_frames, 1U);
  EXPECT_EQ(mon.port(1).foreign_standard, 1U);
  EXPECT_EQ(mon.fault_summary().foreign, 4U);
}

// ------------------------------------------------------------ navigation

TEST_F(MonitorTest, NavigationAndGoalHalvesArePaired) {
  hal::native::NavPos pos;
  pos.east_m = 100.0;
  pos.north_m = -250.0;
  hal::native::NavAlt alt;
  alt.up_m = 1200.0;
  alt.heading_deg = 90.0;
  alt.nav_status = hal::native::NavStatus::kValid;
  feed(make(pos, MsgId::kNavPos));
  update();
  EXPECT_EQ(mon.state().info(Quantity::kPosition).validity, QuantityValidity::kMissing);  // half a position
  feed(make(alt, MsgId::kNavAlt));
  update();
  EXPECT_DOUBLE_EQ(mon.state().position_enu_m[0], 100.0);
  EXPECT_DOUBLE_EQ(mon.state().position_enu_m[1], -250.0);
  EXPECT_DOUBLE_EQ(mon.state().position_enu_m[2], 1200.0);
  EXPECT_DOUBLE_EQ(mon.state().heading_rad, std::acos(0.0));

  hal::native::MsnGoalH gh;
  gh.east_m = 5000.0;
  gh.north_m = 6000.0;
  gh.goal_id = 5;
  hal::native::MsnGoalV gv;
  gv.up_m = 800.0;
  gv.goal_id = 6;
  feed(make(gh, MsgId::kMsnGoalH));
  feed(make(gv, MsgId::kMsnGoalV));
  update();
  EXPECT_FALSE(mon.state().fresh(Quantity::kGoal));  // halves of different goals
  gv.goal_id = 5;
  feed(make(gv, MsgId::kMsnGoalV));
  update();
  ASSERT_TRUE(mon.state().fresh(Quantity::kGoal));
  EXPECT_EQ(mon.state().goal_id, 5U);
  EXPECT_DOUBLE_EQ(mon.state().goal_enu_m[2], 800.0);

  // The navigation solution becomes invalid: no position, no heading.
  alt.nav_status = hal::native::NavStatus::kInvalid;
  feed(make(alt, MsgId::kNavAlt));
  update();
  EXPECT_EQ(mon.state().info(Quantity::kPosition).validity, QuantityValidity::kNotAvailable);
  EXPECT_EQ(mon.state().info(Quantity::kHeading).validity, QuantityValidity::kNotAvailable);
}

// ------------------------------------------------------ degraded and limits

TEST(MonitorLifecycle, NotConfiguredRefusesEverything) {
  TelemetryMonitor m;
  EXPECT_TRUE(m.degraded());
  EXPECT_EQ(m.degraded_reasons(), degraded_reason::kNotConfigured);
  EXPECT_EQ(m.on_frame(parse_cansend("310#80A20A0F9B02030A"), kS), FrameStatus::kNotConfigured);
  m.update(kS);
  EXPECT_TRUE(m.degraded());
  TelemetryConfig bad;
  bad.port_count = 0;
  EXPECT_EQ(m.init(bad), ConfigStatus::kBadPortCount);
  EXPECT_EQ(m.on_frame(parse_cansend("310#80A20A0F9B02030A"), kS), FrameStatus::kNotConfigured);
}

TEST(MonitorLifecycle, ConfigValidationNamesEveryMistake) {
  const auto check = [](auto mutate, ConfigStatus expected) {
    TelemetryConfig c = two_bus_config();
    mutate(c);
    EXPECT_EQ(validate(c), expected) << to_string(expected);
  };
  EXPECT_EQ(validate(two_bus_config()), ConfigStatus::kOk);
  check([](TelemetryConfig& c) { c.port_count = kTelemetryMaxPorts + 1; }, ConfigStatus::kBadPortCount);
  check([](TelemetryConfig& c) { c.ports[0] = {}; c.ports[1] = {}; }, ConfigStatus::kNoDecoder);
  check([](TelemetryConfig& c) { c.source_priority[2] = TelemetrySource::kNative; }, ConfigStatus::kBadPriority);
  check([](TelemetryConfig& c) { c.source_priority[0] = TelemetrySource::kNone; }, ConfigStatus::kBadPriority);
  check([](TelemetryConfig& c) { c.dronecan.ice_status_period_ns = 0; }, ConfigStatus::kBadPeriod);
  check([](TelemetryConfig& c) { c.j1939.amb_period_ns = 61 * kS; }, ConfigStatus::kBadPeriod);
  check([](TelemetryConfig& c) { c.ranges[to_index(Quantity::kOat)] = {300.0, 200.0}; }, ConfigStatus::kBadRange);
  check([](TelemetryConfig& c) { c.ranges[to_index(Quantity::kOat)].max = kNaN; }, ConfigStatus::kBadRange);
  check([](TelemetryConfig& c) { c.dronecan.rated_power_w = -1.0; }, ConfigStatus::kBadRatedPower);
  check([](TelemetryConfig& c) { c.j1939.reference_torque_nm = 0.0; }, ConfigStatus::kBadRatedPower);
  check([](TelemetryConfig& c) { c.j1939.friction_torque_percent = 120.0; }, ConfigStatus::kBadRatedPower);
  check([](TelemetryConfig& c) { c.dronecan.engine_node_id = 128; }, ConfigStatus::kBadNodeId);
  check([](TelemetryConfig& c) { c.full_throttle_fraction = 0.0; }, ConfigStatus::kBadThreshold);
  check([](TelemetryConfig& c) { c.j1939.running_speed_rpm = kNaN; }, ConfigStatus::kBadThreshold);
  check([](TelemetryConfig& c) { c.required = 0x100; }, ConfigStatus::kBadRequiredMask);
  check([](TelemetryConfig& c) { c.native.base_id = 0x301; }, ConfigStatus::kBadNativeBase);
  check([](TelemetryConfig& c) { c.native.base_id = 0x800; }, ConfigStatus::kBadNativeBase);
}

TEST_F(MonitorTest, BadPortAndClockRegressionAreCounted) {
  EXPECT_EQ(mon.on_frame(2, parse_cansend("310#80A20A0F9B02030A"), clock.now_ns()), FrameStatus::kBadPort);
  EXPECT_EQ(mon.fault_summary().invalid_frames, 1U);
  feed(make(eng_fast(), MsgId::kEngFast));
  mon.update(clock.now_ns() - 5 * kMs);  // clock stepped back
  EXPECT_EQ(mon.fault_summary().clock_regressions, 1U);
  EXPECT_EQ(mon.state().evaluated_ns, clock.now_ns());  // held at the last seen time
  EXPECT_TRUE(mon.state().fresh(Quantity::kEngineSpeed));
}

TEST_F(MonitorTest, DegradedUntilEveryRequiredInputIsFresh) {
  update();
  EXPECT_TRUE(mon.degraded());
  EXPECT_EQ(mon.degraded_reasons(), degraded_reason::kInputs);
  feed(make(eng_fast(), MsgId::kEngFast));
  update();
  EXPECT_EQ(mon.degraded_reasons(), degraded_reason::kStaticPressure | degraded_reason::kOat);
  feed(make(air_data(), MsgId::kAirData));
  update();
  EXPECT_FALSE(mon.degraded());
  // Only what is required counts.
  ASSERT_EQ(init_changed([](TelemetryConfig& c) { c.required = degraded_reason::kStaticPressure; }), ConfigStatus::kOk);
  feed(make(air_data(), MsgId::kAirData));
  update();
  EXPECT_FALSE(mon.degraded());
}

// Wind (AIR_SPEED.WindEast/North): both components fresh together; NA when
// the sender has none; never a reason to degrade.
TEST_F(MonitorTest, WindComesFromAirSpeedAndIsOptional) {
  hal::native::AirSpeed as;
  as.tas_mps = 41.0;
  as.ias_mps = 37.0;
  as.wind_east_mps = -7.25;
  as.wind_north_mps = 10.0;
  feed(make(as, MsgId::kAirSpeed));
  update();
  ASSERT_TRUE(mon.state().fresh(Quantity::kWind));
  EXPECT_DOUBLE_EQ(mon.state().wind_en_mps[0], -7.25);
  EXPECT_DOUBLE_EQ(mon.state().wind_en_mps[1], 10.0);
  as.wind_east_mps = std::nan("");
  feed(make(as, MsgId::kAirSpeed));
  update();
  EXPECT_FALSE(mon.state().fresh(Quantity::kWind));
  EXPECT_EQ(mon.state().info(Quantity::kWind).validity, QuantityValidity::kNotAvailable);
  EXPECT_TRUE(std::isnan(mon.state().wind_en_mps[0]));
  EXPECT_TRUE(std::isnan(mon.state().wind_en_mps[1]));
  EXPECT_TRUE(std::isfinite(mon.state().tas_mps));  // the airspeeds are unaffected
}

TEST_F(MonitorTest, FlightConditionTakesOnlyFullThrottlePowerAsMeasured) {
  feed(make(eng_fast(5200.0, 38500.0, 62.0), MsgId::kEngFast));
  feed(make(eng_aux(52000.0), MsgId::kEngAux));
  feed(make(air_data(89874.6, 281.65), MsgId::kAirData));
  hal::native::AirSpeed as;
  as.tas_mps = 41.0;
  as.ias_mps = 37.0;
  feed(make(as, MsgId::kAirSpeed));
  update();
  perf_model::FlightCondition fc = make_flight_condition(mon.state(), 0.95);
  EXPECT_DOUBLE_EQ(fc.static_pressure_pa, 89874.6);
  EXPECT_DOUBLE_EQ(fc.oat_k, 281.65);
  EXPECT_DOUBLE_EQ(fc.tas_mps, 41.0);
  EXPECT_DOUBLE_EQ(fc.measured_power_w, 52000.0);  // ENG_AUX available power
  EXPECT_TRUE(std::isnan(fc.altitude_m));
  EXPECT_TRUE(std::isnan(fc.mass_kg));
  EXPECT_TRUE(std::isnan(fc.fuel_kg));

  ASSERT_EQ(mon.init(two_bus_config()), ConfigStatus::kOk);
  feed(make(eng_fast(5200.0, 38500.0, 62.0), MsgId::kEngFast));
  update();
  EXPECT_TRUE(std::isnan(make_flight_condition(mon.state(), 0.95).measured_power_w));  // part throttle
  feed(make(eng_fast(5600.0, 47000.0, 96.0), MsgId::kEngFast));
  update();
  EXPECT_DOUBLE_EQ(make_flight_condition(mon.state(), 0.95).measured_power_w, 47000.0);
  feed(make(eng_fast(5600.0, 47000.0, 96.0, hal::native::PowerSource::kEstimated), MsgId::kEngFast));
  update();
  EXPECT_TRUE(std::isnan(make_flight_condition(mon.state(), 0.95).measured_power_w));  // estimates never calibrate
  hal::native::FuelState fs;
  fs.fuel_remaining_kg = 12.5;
  fs.fuel_source = hal::native::FuelSource::kGauged;
  feed(make(fs, MsgId::kFuelState));
  update();
  EXPECT_DOUBLE_EQ(make_flight_condition(mon.state(), 0.95).fuel_kg, 12.5);
}

// ------------------------------------------------------------ monotonic

TEST_F(MonitorTest, CountersNeverDecreaseUnderRandomFaults) {
  std::uint64_t x = 12345;
  const auto rnd = [&x](std::uint64_t n) {
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (x >> 33U) % n;
  };
  TelemetryFaultSummary prev = mon.fault_summary();
  const auto ice = appendix_a_ice_status();
  for (int step = 0; step < 20000; ++step) {
    clock.advance_ns(rnd(20) * kMs);
    hal::CanFrame f;
    std::uint8_t port = 0;
    switch (rnd(9)) {
      case 0: f = make(eng_fast(static_cast<double>(rnd(8000))), MsgId::kEngFast); break;
      case 1: f = make(air_data(), MsgId::kAirData); f.data[rnd(8)] ^= static_cast<std::uint8_t>(1U + rnd(255)); break;
      case 2: f = make(eng_aux(), MsgId::kEngAux); f.len = static_cast<std::uint8_t>(rnd(9)); break;
      case 3: f = make_with_counter(eng_fast(), static_cast<std::uint8_t>(rnd(16))); break;
      case 4: f = parse_cansend(rnd(2) == 0 ? "20000040#0000000000000000" : "20000100#0000000000000000"); break;
      case 5: f = ice[rnd(ice.size())]; break;
      case 6: f = with_transfer_id(ice, static_cast<std::uint8_t>(rnd(32)))[rnd(ice.size())]; f.data[0] ^= 1U; break;
      case 7:
        f = parse_cansend("18FEEE00#7DFF002EFFFFFFFF");
        f.data[rnd(8)] = static_cast<std::uint8_t>(rnd(256));
        port = 1;
        break;
      default: f.id = hal::kCanEffFlag | static_cast<std::uint32_t>(rnd(1U << 29U)); f.len = 8; break;
    }
    mon.on_frame(port, f, clock.now_ns());
    if (rnd(4) == 0) {
      update();
    }
    const TelemetryFaultSummary s = mon.fault_summary();
#define EXPECT_MONOTONIC(field) ASSERT_GE(s.field, prev.field) << #field << " at step " << step
    EXPECT_MONOTONIC(frames);
    EXPECT_MONOTONIC(accepted);
    EXPECT_MONOTONIC(dlc_errors);
    EXPECT_MONOTONIC(crc_errors);
    EXPECT_MONOTONIC(lost);
    EXPECT_MONOTONIC(duplicates);
    EXPECT_MONOTONIC(transfer_errors);
    EXPECT_MONOTONIC(decode_errors);
    EXPECT_MONOTONIC(range_rejected);
    EXPECT_MONOTONIC(not_available);
    EXPECT_MONOTONIC(sensor_errors);
    EXPECT_MONOTONIC(stale_events);
    EXPECT_MONOTONIC(frozen_events);
    EXPECT_MONOTONIC(foreign);
    EXPECT_MONOTONIC(invalid_frames);
    EXPECT_MONOTONIC(error_frames);
    EXPECT_MONOTONIC(bus_off_events);
    EXPECT_MONOTONIC(restarted_events);
    EXPECT_MONOTONIC(dronecan_transfers);
    EXPECT_MONOTONIC(dronecan_malformed);
    EXPECT_MONOTONIC(clock_regressions);
    EXPECT_MONOTONIC(degraded_entries);
#undef EXPECT_MONOTONIC
    prev = s;
  }
  // Every kind of fault above actually happened.
  EXPECT_GT(prev.crc_errors, 0U);
  EXPECT_GT(prev.dlc_errors, 0U);
  EXPECT_GT(prev.duplicates, 0U);
  EXPECT_GT(prev.lost, 0U);
  EXPECT_GT(prev.bus_off_events, 0U);
  EXPECT_GT(prev.dronecan_malformed, 0U);
  EXPECT_GT(prev.foreign, 0U);
  EXPECT_GT(prev.stale_events, 0U);
  EXPECT_EQ(prev.frames, 20000U);
}
