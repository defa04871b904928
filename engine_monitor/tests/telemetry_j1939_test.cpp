// J1939 decoders: identifier split, raw-value classes, Appendix A golden
// vectors, length and PGN checks.
#include <gtest/gtest.h>

#include <cmath>

#include "engine_monitor/j1939.hpp"
#include "telemetry_test_support.hpp"

namespace j = engine_monitor::j1939;
using telemetry_test::parse_cansend;

TEST(J1939Id, SplitsPdu2AndPdu1) {
  j::Id id;
  ASSERT_EQ(j::parse_id(hal::kCanEffFlag | 0x0CF00400U, id), j::IdStatus::kOk);
  EXPECT_EQ(id.priority, 3U);
  EXPECT_EQ(id.pgn, 61444U);
  EXPECT_EQ(id.source_address, 0x00U);
  EXPECT_EQ(id.destination, j::kGlobalAddress);
  ASSERT_EQ(j::parse_id(hal::kCanEffFlag | 0x18FEF517U, id), j::IdStatus::kOk);
  EXPECT_EQ(id.priority, 6U);
  EXPECT_EQ(id.pgn, 65269U);
  EXPECT_EQ(id.source_address, 0x17U);
  // PDU1 (PF < 240): Request PGN 59904 to destination 0x00 from 0xF9; PS is not part of the PGN.
  ASSERT_EQ(j::parse_id(hal::kCanEffFlag | 0x18EA00F9U, id), j::IdStatus::kOk);
  EXPECT_EQ(id.pgn, 59904U);
  EXPECT_EQ(id.destination, 0x00U);
  EXPECT_EQ(id.source_address, 0xF9U);
  EXPECT_EQ(j::parse_id(0x310U, id), j::IdStatus::kNotExtended);
  EXPECT_EQ(j::parse_id(hal::kCanErrFlag | 0x40U, id), j::IdStatus::kRemoteOrError);
  EXPECT_EQ(j::make_pdu2_id(3, j::kPgnEec1, 0x00), hal::kCanEffFlag | 0x0CF00400U);
}

TEST(J1939Raw, ClassBoundaries) {
  EXPECT_EQ(j::classify_u8(250), j::RawClass::kValid);
  EXPECT_EQ(j::classify_u8(251), j::RawClass::kReserved);
  EXPECT_EQ(j::classify_u8(253), j::RawClass::kReserved);
  EXPECT_EQ(j::classify_u8(254), j::RawClass::kError);
  EXPECT_EQ(j::classify_u8(255), j::RawClass::kNotAvailable);
  EXPECT_EQ(j::classify_u16(64255), j::RawClass::kValid);
  EXPECT_EQ(j::classify_u16(64256), j::RawClass::kReserved);
  EXPECT_EQ(j::classify_u16(0xFE00), j::RawClass::kError);
  EXPECT_EQ(j::classify_u16(0xFEFF), j::RawClass::kError);
  EXPECT_EQ(j::classify_u16(0xFF00), j::RawClass::kNotAvailable);
  EXPECT_EQ(j::classify_u4(13), j::RawClass::kValid);
  EXPECT_EQ(j::classify_u4(14), j::RawClass::kError);
  EXPECT_EQ(j::classify_u4(15), j::RawClass::kNotAvailable);
}

// docs/can-notes.md Appendix A: EEC1 5200 rpm / 60 %, ET1 85 / 95 degC, LFE 15 L/h /
// 62 %, AMB 90 kPa / 8.5 degC / inlet 20 degC.
TEST(J1939Golden, AppendixAFrames) {
  j::Eec1 e;
  ASSERT_EQ(j::decode_eec1(parse_cansend("0CF00400#FFB9B980A2FFFFFF"), e), j::DecodeStatus::kOk);
  EXPECT_EQ(e.engine_speed_rpm.value, 5200.0);
  EXPECT_EQ(e.actual_torque_percent.value, 60.0);
  EXPECT_EQ(e.drivers_demand_torque_percent.value, 60.0);
  EXPECT_EQ(e.torque_mode.cls, j::RawClass::kNotAvailable);

  j::Et1 t;
  ASSERT_EQ(j::decode_et1(parse_cansend("18FEEE00#7DFF002EFFFFFFFF"), t), j::DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(t.coolant_temp_k.value, 85.0 + 273.15);
  EXPECT_DOUBLE_EQ(t.oil_temp_k.value, 95.0 + 273.15);
  EXPECT_EQ(t.fuel_temp_k.cls, j::RawClass::kNotAvailable);
  EXPECT_TRUE(std::isnan(t.fuel_temp_k.value));

  j::Lfe l;
  ASSERT_EQ(j::decode_lfe(parse_cansend("18FEF200#2C01FFFFFFFF9BFF"), l), j::DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(l.fuel_rate_cm3_per_min.value, 15.0 * 1000.0 / 60.0);
  EXPECT_DOUBLE_EQ(l.throttle_fraction.value, 0.62);

  j::Amb a;
  ASSERT_EQ(j::decode_amb(parse_cansend("18FEF500#B4FFFF30233CFFFF"), a), j::DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(a.barometric_pressure_pa.value, 90000.0);
  EXPECT_DOUBLE_EQ(a.ambient_air_temp_k.value, 8.5 + 273.15);
  EXPECT_DOUBLE_EQ(a.engine_air_inlet_temp_k.value, 20.0 + 273.15);
}

TEST(J1939Decode, ChecksPgnAndLength) {
  j::Eec1 e;
  EXPECT_EQ(j::decode_eec1(parse_cansend("18FEEE00#7DFF002EFFFFFFFF"), e), j::DecodeStatus::kWrongPgn);
  EXPECT_EQ(j::decode_eec1(parse_cansend("0CF00400#FFB9B980A2FFFF"), e), j::DecodeStatus::kBadLength);
  EXPECT_EQ(j::decode_eec1(parse_cansend("310#FFB9B980A2FFFFFF"), e), j::DecodeStatus::kNotData);
  // Priority and source address do not matter for the match.
  EXPECT_EQ(j::decode_eec1(parse_cansend("18F00433#FFB9B980A2FFFFFF"), e), j::DecodeStatus::kOk);
}

TEST(J1939Decode, ErrorAndReservedCodesAreNotValues) {
  j::Et1 t;
  ASSERT_EQ(j::decode_et1(parse_cansend("18FEEE00#FEFB00FEFFFFFFFF"), t), j::DecodeStatus::kOk);
  EXPECT_EQ(t.coolant_temp_k.cls, j::RawClass::kError);
  EXPECT_EQ(t.fuel_temp_k.cls, j::RawClass::kReserved);
  EXPECT_EQ(t.oil_temp_k.cls, j::RawClass::kError);  // 0xFE00
  EXPECT_TRUE(std::isnan(t.coolant_temp_k.value));
  EXPECT_TRUE(std::isnan(t.oil_temp_k.value));
  j::Eec1 e;
  ASSERT_EQ(j::decode_eec1(parse_cansend("0CF00400#FE0000FFFA000000"), e), j::DecodeStatus::kOk);
  EXPECT_EQ(e.torque_mode.cls, j::RawClass::kError);
  EXPECT_EQ(e.actual_torque_percent.value, -125.0);
  EXPECT_EQ(e.engine_speed_rpm.value, 0xFAFF * 0.125);  // 64255: the largest valid speed
}
