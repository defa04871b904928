// Golden vectors for every native message, both directions.
//
// Expected frames were NOT produced by the C++ encoder: they come from
// tests/interop/native_vectors.py (canmatrix packing from the DBC, Decimal
// scaling, its own CRC-8), and the four marked "docs/can-notes.md A" are the
// independent Appendix A vectors of docs/can-notes.md, which
// that script reproduces byte for byte. A few are also worked by hand in
// the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "hal/protocol/native.hpp"

namespace {

using namespace hal::native;
using hal::CanFrame;

int nibble(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  ADD_FAILURE() << "bad hex " << c;
  return 0;
}

// "310#80A20A..." -> frame (test-local parser, independent of hal::candump).
CanFrame frame_of(const std::string& text) {
  CanFrame f{};
  const auto hash = text.find('#');
  f.id = static_cast<std::uint32_t>(std::stoul(text.substr(0, hash), nullptr, 16));
  const std::string d = text.substr(hash + 1);
  f.len = static_cast<std::uint8_t>(d.size() / 2);
  for (std::size_t i = 0; i < f.len; ++i) {
    f.data[i] = static_cast<std::uint8_t>(nibble(d[2 * i]) * 16 + nibble(d[2 * i + 1]));
  }
  return f;
}

std::string text_of(const CanFrame& f) {
  static const char* hx = "0123456789ABCDEF";
  std::string s;
  for (int i = 2; i >= 0; --i) s += hx[(f.id >> (4 * i)) & 0xF];
  s += '#';
  for (std::size_t i = 0; i < f.len; ++i) {
    s += hx[f.data[i] >> 4];
    s += hx[f.data[i] & 0xF];
  }
  return s;
}

// Physical values compare to within a millionth of a count: decode is raw * factor + offset in double.
void expect_phys(double got, double want, double factor) {
  if (std::isnan(want)) {
    EXPECT_TRUE(std::isnan(got)) << got;
  } else {
    EXPECT_NEAR(got, want, factor * 1e-6);
  }
}
constexpr double kNA = std::numeric_limits<double>::quiet_NaN();

class Golden : public ::testing::Test {
 protected:
  template <typename T>
  CanFrame enc(const T& in, std::uint8_t counter) {
    CanFrame f{};
    EXPECT_EQ(codec.encode(in, counter, f), EncodeStatus::kOk);
    return f;
  }
  template <typename T>
  CanFrame enc(const T& in) {
    CanFrame f{};
    EXPECT_EQ(codec.encode(in, f), EncodeStatus::kOk);
    return f;
  }
  template <typename T>
  T dec(const std::string& text, std::uint8_t want_counter = 0xFF) {
    T out{};
    DecodeInfo info{};
    EXPECT_EQ(codec.decode(frame_of(text), out, info), DecodeStatus::kOk) << text;
    if (want_counter != 0xFF) {
      EXPECT_TRUE(info.has_counter);
      EXPECT_EQ(info.counter, want_counter);
    }
    return out;
  }
  Codec codec;
};

TEST_F(Golden, PlnLimitsA) {
  // 26.87 deg -> 2687 = 0x0A7F; 47.34 -> 4734 << 14; 1200 << 29; epoch 1 << 44; counter 7; valid bit 52.
  const PlnLimitsA a{26.87, 47.34, 1200, 1, true, false, LimitsSource::kLive};
  EXPECT_EQ(text_of(enc(a, 7)), "300#7F8A9F04961017E7");
  const auto d = dec<PlnLimitsA>("300#7F8A9F04961017E7", 7);
  expect_phys(d.theta_max_deg, 26.87, 0.01);
  expect_phys(d.beta_max_deg, 47.34, 0.01);
  expect_phys(d.l_min_m, 1200, 1);
  EXPECT_EQ(d.limits_epoch, 1);
  EXPECT_TRUE(d.limits_valid);
  EXPECT_FALSE(d.degraded);
  EXPECT_EQ(d.limits_source, LimitsSource::kLive);

  const PlnLimitsA b{12.5, 30, 1500, 15, true, true, LimitsSource::kFallbackTable};
  EXPECT_EQ(text_of(enc(b, 0)), "300#E204EE82BBF07098");
  const auto e = dec<PlnLimitsA>("300#E204EE82BBF07098", 0);
  expect_phys(e.theta_max_deg, 12.5, 0.01);
  expect_phys(e.beta_max_deg, 30, 0.01);
  EXPECT_EQ(e.limits_epoch, 15);
  EXPECT_TRUE(e.degraded);
  EXPECT_EQ(e.limits_source, LimitsSource::kFallbackTable);
}

TEST_F(Golden, PlnLimitsB) {
  const PlnLimitsB in{285000, 9000, 6.5, 38.89, 1};
  EXPECT_EQ(text_of(enc(in, 2)), "301#220B4B04C53C129D");
  const auto d = dec<PlnLimitsB>("301#220B4B04C53C129D", 2);
  expect_phys(d.range_m, 285000, 100);
  expect_phys(d.endurance_s, 9000, 30);
  expect_phys(d.max_climb_rate_mps, 6.5, 0.1);
  expect_phys(d.planning_airspeed_mps, 38.89, 0.01);
  EXPECT_EQ(d.limits_epoch, 1);
}

TEST_F(Golden, RouteReqAck) {
  EXPECT_EQ(text_of(enc(PlnRouteReq{255, RouteRequestType::kReplanNow}, 0)), "308#FF01000000000021");
  const auto r = dec<PlnRouteReq>("308#FF01000000000021", 0);
  EXPECT_EQ(r.requested_route_id, 255);
  EXPECT_EQ(r.request_type, RouteRequestType::kReplanNow);

  // 0xBEEF little-endian at byte 3: EF BE.
  EXPECT_EQ(text_of(enc(PlnRouteAck{17, RouteAckStatus::kCrcError, 4, 0xBEEF}, 15)), "309#110104EFBE000F39");
  const auto a = dec<PlnRouteAck>("309#110104EFBE000F39", 15);
  EXPECT_EQ(a.route_id, 17);
  EXPECT_EQ(a.ack_status, RouteAckStatus::kCrcError);
  EXPECT_EQ(a.waypoints_received, 4);
  EXPECT_EQ(a.received_crc16, 0xBEEF);
}

TEST_F(Golden, EngFast) {
  // docs/can-notes.md A: 5200 rpm / 0.125 = 41600 = 0xA280; 38.5 kW / 10 W = 3850 = 0x0F0A; 62 % / 0.4 = 155.
  const EngFast a{5200, 38500, 62, EngineState::kRunning, PowerSource::kMeasured, false, false, false, false};
  EXPECT_EQ(text_of(enc(a, 3)), "310#80A20A0F9B02030A");
  const auto d = dec<EngFast>("310#80A20A0F9B02030A", 3);
  expect_phys(d.engine_speed_rpm, 5200, 0.125);
  expect_phys(d.shaft_power_w, 38500, 10);
  expect_phys(d.throttle_pct, 62, 0.4);
  EXPECT_EQ(d.engine_state, EngineState::kRunning);
  EXPECT_EQ(d.power_source, PowerSource::kMeasured);

  const EngFast b{2345.625, 12340, 18.4, EngineState::kFault, PowerSource::kEstimated, true, false, false, true};
  EXPECT_EQ(text_of(enc(b, 15)), "310#4D49D2042E9B0F1E");
  const auto e = dec<EngFast>("310#4D49D2042E9B0F1E", 15);
  expect_phys(e.engine_speed_rpm, 2345.625, 0.125);
  expect_phys(e.shaft_power_w, 12340, 10);
  expect_phys(e.throttle_pct, 18.4, 0.4);
  EXPECT_EQ(e.engine_state, EngineState::kFault);
  EXPECT_EQ(e.power_source, PowerSource::kEstimated);
  EXPECT_TRUE(e.general_error);
  EXPECT_FALSE(e.detonation);
  EXPECT_FALSE(e.misfire);
  EXPECT_TRUE(e.overheat);

  // Not available: all-ones raws; NaN in, NaN out.
  const EngFast c{kNA, kNA, kNA, EngineState::kStopped, PowerSource::kNotAvailable, false, true, true, false};
  EXPECT_EQ(text_of(enc(c, 9)), "310#FFFFFFFFFF6C0925");
  EngFast g{};
  DecodeInfo info{};
  ASSERT_EQ(codec.decode(frame_of("310#FFFFFFFFFF6C0925"), g, info), DecodeStatus::kOk);
  EXPECT_TRUE(std::isnan(g.engine_speed_rpm));
  EXPECT_TRUE(std::isnan(g.shaft_power_w));
  EXPECT_TRUE(std::isnan(g.throttle_pct));
  EXPECT_EQ(info.na_mask, 0x7U);  // signals 0, 1, 2
  EXPECT_TRUE(g.detonation);
  EXPECT_TRUE(g.misfire);
}

TEST_F(Golden, EngTempAux) {
  // docs/can-notes.md A.
  EXPECT_EQ(text_of(enc(EngTemp{453.1, 973.2, 368.1}, 3)), "311#B3110426610E03A5");
  const auto t = dec<EngTemp>("311#B3110426610E03A5", 3);
  expect_phys(t.cht_max_k, 453.1, 0.1);
  expect_phys(t.egt_max_k, 973.2, 0.1);
  expect_phys(t.oil_temp_k, 368.1, 0.1);
  // docs/can-notes.md A: coolant not available -> FFFF.
  EXPECT_EQ(text_of(enc(EngAux{52000, 250, kNA, false, false}, 3)), "312#5014C409FFFF035F");
  const auto a = dec<EngAux>("312#5014C409FFFF035F", 3);
  expect_phys(a.max_available_power_w, 52000, 10);
  expect_phys(a.fuel_flow_cm3pm, 250, 0.1);
  EXPECT_TRUE(std::isnan(a.coolant_temp_k));
}

TEST_F(Golden, FuelState) {
  // 123.45 kg / 0.01 = 12345 = 0x3039; FLOW_INTEGRATED = 1 << 20; FuelLow bit 22 -> byte 2 = 0x50.
  EXPECT_EQ(text_of(enc(FuelState{123.45, FuelSource::kFlowIntegrated, true}, 9)), "313#39305000000009CD");
  const auto f = dec<FuelState>("313#39305000000009CD", 9);
  expect_phys(f.fuel_remaining_kg, 123.45, 0.01);
  EXPECT_EQ(f.fuel_source, FuelSource::kFlowIntegrated);
  EXPECT_TRUE(f.fuel_low);
}

TEST_F(Golden, AirDataSpeed) {
  // docs/can-notes.md A: 89874.6 Pa / 0.1 = 898746 = 0x0DB6BA; 281.65 K / 0.01 = 28165 = 0x6E05.
  EXPECT_EQ(text_of(enc(AirData{89874.6, 281.65, OatSource::kExternalProbe}, 3)), "318#BAB60D056E000383");
  const auto a = dec<AirData>("318#BAB60D056E000383", 3);
  expect_phys(a.static_pressure_pa, 89874.6, 0.1);
  expect_phys(a.oat_k, 281.65, 0.01);
  EXPECT_EQ(a.oat_source, OatSource::kExternalProbe);

  // The wind signals (bytes 4, 5): NA 0x80 when the sender has no estimate.
  EXPECT_EQ(text_of(enc(AirSpeed{41.23, kNA}, 4)), "319#1B10FFFF80800445");
  const auto s = dec<AirSpeed>("319#1B10FFFF80800445", 4);
  expect_phys(s.tas_mps, 41.23, 0.01);
  EXPECT_TRUE(std::isnan(s.ias_mps));
  EXPECT_TRUE(std::isnan(s.wind_east_mps));
  EXPECT_TRUE(std::isnan(s.wind_north_mps));
  // -7.25 m/s / 0.25 = -29 = 0xE3; 10 / 0.25 = 40 = 0x28.
  EXPECT_EQ(text_of(enc(AirSpeed{30.5, 28.75, -7.25, 10.0}, 11)), "319#EA0B3B0BE3280B6D");
  const auto w = dec<AirSpeed>("319#EA0B3B0BE3280B6D", 11);
  expect_phys(w.wind_east_mps, -7.25, 0.25);
  expect_phys(w.wind_north_mps, 10.0, 0.25);
}

TEST_F(Golden, Navigation) {
  // East -1234.56 m -> -123456 -> 24-bit 0xFE1DC0; North 45000.07 -> 4500007 = 0x44AA27.
  EXPECT_EQ(text_of(enc(NavPos{-1234.56, 45000.07}, 5)), "31C#C01DFE27AA44054D");
  const auto p = dec<NavPos>("31C#C01DFE27AA44054D", 5);
  expect_phys(p.east_m, -1234.56, 0.01);
  expect_phys(p.north_m, 45000.07, 0.01);
  // Up 812.5 m with offset -1000: (812.5 + 1000) / 0.01 = 181250 = 0x2C402.
  EXPECT_EQ(text_of(enc(NavAlt{812.5, 271.3, NavStatus::kValid}, 6)), "31D#02C4A29F2600061A");
  const auto a = dec<NavAlt>("31D#02C4A29F2600061A", 6);
  expect_phys(a.up_m, 812.5, 0.01);
  expect_phys(a.heading_deg, 271.3, 0.01);
  EXPECT_EQ(a.nav_status, NavStatus::kValid);
  EXPECT_EQ(text_of(enc(NavVel{-12.34, 30.01, -2.5}, 8)), "31E#2EFBB90B06FF0836");
  const auto v = dec<NavVel>("31E#2EFBB90B06FF0836", 8);
  expect_phys(v.vel_east_mps, -12.34, 0.01);
  expect_phys(v.vel_north_mps, 30.01, 0.01);
  expect_phys(v.vel_up_mps, -2.5, 0.01);
  // Signed not-available = sign bit only (0x8000); -300 m/s = -30000 = 0x8AD0 is a value.
  EXPECT_EQ(text_of(enc(NavVel{0, -300, kNA}, 14)), "31E#0000D08A00800E7C");
  const auto w = dec<NavVel>("31E#0000D08A00800E7C", 14);
  expect_phys(w.vel_north_mps, -300, 0.01);
  EXPECT_TRUE(std::isnan(w.vel_up_mps));
}

TEST_F(Golden, MissionGoal) {
  EXPECT_EQ(text_of(enc(MsnGoalH{7000, -7000.5, 3}, 10)), "328#7011B1E8EE030A7A");
  const auto h = dec<MsnGoalH>("328#7011B1E8EE030A7A", 10);
  expect_phys(h.east_m, 7000, 0.1);
  expect_phys(h.north_m, -7000.5, 0.1);
  EXPECT_EQ(h.goal_id, 3);
  EXPECT_EQ(text_of(enc(MsnGoalV{800, 3}, 11)), "329#20BF320000000BC9");
  const auto v = dec<MsnGoalV>("329#20BF320000000BC9", 11);
  expect_phys(v.up_m, 800, 0.01);
  EXPECT_EQ(v.goal_id, 3);
}

TEST_F(Golden, RouteFrames) {
  const PlnRouteHdr hdr{1, 5, 1, ReplanReason::kLimitsChanged, 8941, 4.31, CoordFrame::kEnuFromOrigin};
  EXPECT_EQ(text_of(enc(hdr)), "320#010511ED22F01A01");
  const auto h = dec<PlnRouteHdr>("320#010511ED22F01A01");
  EXPECT_EQ(h.route_id, 1);
  EXPECT_EQ(h.num_waypoints, 5);
  EXPECT_EQ(h.limits_epoch, 1);
  EXPECT_EQ(h.replan_reason, ReplanReason::kLimitsChanged);
  expect_phys(h.route_length_m, 8941, 1);
  expect_phys(h.plan_time_s, 4.31, 0.01);
  EXPECT_EQ(h.coord_frame, CoordFrame::kEnuFromOrigin);
  EXPECT_FALSE(h.emergency);
  // An engine-out glide route: ENGINE_OUT (6) and EmergencyRoute (bit 58 = byte 7 bit 2).
  const PlnRouteHdr glide{7, 12, 3, ReplanReason::kEngineOut, 5210, 0.02, CoordFrame::kScenarioLocal, true};
  EXPECT_EQ(text_of(enc(glide)), "320#070C635A14200004");
  const auto g = dec<PlnRouteHdr>("320#070C635A14200004");
  EXPECT_EQ(g.replan_reason, ReplanReason::kEngineOut);
  EXPECT_TRUE(g.emergency);

  EXPECT_EQ(text_of(enc(PlnRouteOrigin{47.3977419, -8.5455938})), "321#4B52401CBE0BE8FA");
  const auto o = dec<PlnRouteOrigin>("321#4B52401CBE0BE8FA");
  expect_phys(o.latitude_deg, 47.3977419, 1e-7);
  expect_phys(o.longitude_deg, -8.5455938, 1e-7);

  // Up 1399.625 m: (1399.625 + 1000) / 0.125 = 19197 = 0x4AFD.
  EXPECT_EQ(text_of(enc(PlnRouteWp{2, 5737.8, -2607.8, 1399.625})), "322#0222E020A2F9FD4A");
  const auto w = dec<PlnRouteWp>("322#0222E020A2F9FD4A");
  EXPECT_EQ(w.index, 2);
  expect_phys(w.east_m, 5737.8, 0.1);
  expect_phys(w.north_m, -2607.8, 0.1);
  expect_phys(w.up_m, 1399.625, 0.125);

  EXPECT_EQ(text_of(enc(PlnRouteEnd{1, 5, 0x9F00})), "323#0105009F");
  const auto e = dec<PlnRouteEnd>("323#0105009F");
  EXPECT_EQ(e.route_id, 1);
  EXPECT_EQ(e.num_waypoints, 5);
  EXPECT_EQ(e.route_crc16, 0x9F00);
}

TEST_F(Golden, Heartbeat) {
  PlnHeartbeat in{};
  in.uptime_s = 42;
  in.planner_state = PlannerState::kNominal;
  in.health = NodeHealth::kOk;
  in.can_error_state = CanErrorState::kErrorPassive;
  in.tx_overflow_seen = true;
  in.holding_last_route = true;
  in.stale_air_speed = true;
  in.stale_goal = true;
  // CanErrorState 2 at bits 30..32 -> bit 31 -> byte 3 = 0x01 | 0x80.
  EXPECT_EQ(text_of(enc(in, 12)), "33F#2A0000810A0A0C68");
  const auto d = dec<PlnHeartbeat>("33F#2A0000810A0A0C68", 12);
  expect_phys(d.uptime_s, 42, 1);
  EXPECT_EQ(d.planner_state, PlannerState::kNominal);
  EXPECT_EQ(d.can_error_state, CanErrorState::kErrorPassive);
  EXPECT_TRUE(d.tx_overflow_seen);
  EXPECT_FALSE(d.rx_drop_seen);
  EXPECT_TRUE(d.holding_last_route);
  EXPECT_TRUE(d.stale_air_speed);
  EXPECT_TRUE(d.stale_goal);
  EXPECT_FALSE(d.stale_eng_fast);
  EXPECT_FALSE(d.stale_nav);
}

// Every message has at least one golden vector above.
TEST(GoldenCoverage, EveryMessageIsCovered) {
  const char* covered[] = {"300", "301", "308", "309", "310", "311", "312", "313", "318", "319",
                           "31C", "31D", "31E", "328", "329", "320", "321", "322", "323", "33F"};
  ASSERT_EQ(std::size(covered), kMessageCount);
  Codec c;
  for (const char* id : covered) {
    MsgId m{};
    CanFrame f{};
    f.id = static_cast<std::uint32_t>(std::stoul(id, nullptr, 16));
    EXPECT_EQ(c.identify(f, m), DecodeStatus::kOk) << id;
  }
}

}  // namespace
