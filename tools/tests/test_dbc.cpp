// DBC reader: the project's generated DBC must describe exactly the built-in
// native table; hand-written DBCs cover Motorola, signed, 29-bit, value
// tables, floats and the error messages.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "export/bus_decode.hpp"
#include "export/dbc.hpp"

namespace {

using uavexport::DbcError;
using uavexport::extract_bits;

std::string project_dbc() {
  return std::string(UAV_TOOLS_SOURCE_DIR) + "/hal/dbc/uav_native.dbc";
}

TEST(Dbc, ProjectDbcMatchesTheBuiltInTable) {
  const uavexport::DbcDatabase db = uavexport::load_dbc(project_dbc());
  EXPECT_EQ(db.nodes, (std::vector<std::string>{"PLANNER", "ENGINE_ECU", "AIR_DATA", "AUTOPILOT"}));
  const auto from_dbc = uavexport::bus::dbc_message_set(db);
  const auto native = uavexport::bus::native_message_set(0x300);
  ASSERT_EQ(from_dbc.messages.size(), native.messages.size());
  for (const auto& n : native.messages) {
    const uavexport::bus::MessageSpec* d = nullptr;
    for (const auto& m : from_dbc.messages) {
      if (m.id == n.id) {
        d = &m;
      }
    }
    ASSERT_NE(d, nullptr) << n.name;
    EXPECT_EQ(d->name, n.name);
    EXPECT_FALSE(d->extended);
    EXPECT_EQ(d->dlc, n.dlc) << n.name;
    EXPECT_EQ(d->stale_timeout_us, n.stale_timeout_us) << n.name;
    EXPECT_EQ(d->e2e, n.e2e) << n.name;
    ASSERT_EQ(d->signals.size(), n.signals.size()) << n.name;
    for (std::size_t i = 0; i < n.signals.size(); ++i) {
      const auto& a = n.signals[i];
      const auto& b = d->signals[i];
      const std::string where = n.name + "." + a.name;
      EXPECT_EQ(b.name, a.name) << where;
      EXPECT_EQ(b.start_bit, a.start_bit) << where;
      EXPECT_EQ(b.length, a.length) << where;
      EXPECT_TRUE(b.little_endian) << where;
      EXPECT_EQ(b.is_signed, a.is_signed) << where;
      EXPECT_DOUBLE_EQ(b.factor, a.factor) << where;
      EXPECT_DOUBLE_EQ(b.offset, a.offset) << where;
      EXPECT_EQ(b.unit, a.unit) << where;
      EXPECT_EQ(b.na_bits, a.na_bits) << where;
      EXPECT_EQ(b.values, a.values) << where;
      EXPECT_EQ(b.decimals, a.decimals) << where;
      if (a.has_range) {
        EXPECT_DOUBLE_EQ(b.min, a.min) << where;
        EXPECT_DOUBLE_EQ(b.max, a.max) << where;
      }
      // Kinds agree where a DBC can tell them apart (an integer and a unitless value look alike).
      if (a.kind == uavexport::bus::SignalKind::kEnum || a.kind == uavexport::bus::SignalKind::kCounter ||
          a.kind == uavexport::bus::SignalKind::kCrc8 || a.kind == uavexport::bus::SignalKind::kFlag) {
        EXPECT_EQ(b.kind, a.kind) << where;
      }
    }
  }
}

TEST(Dbc, ExtractBitsIntelAndMotorola) {
  const std::uint8_t d[8] = {0x12, 0x34, 0x56, 0x78, 0x9A, 0xBC, 0xDE, 0xF0};
  struct Case {
    unsigned start_bit;
    unsigned length;
    bool intel;
    std::uint64_t raw;  // worked out by hand from the bytes above
    const char* why;
  };
  const Case cases[] = {
      {0, 16, true, 0x3412U, "Intel 0|16 = little-endian u16 at byte 0"},
      {4, 12, true, 0x341U, "Intel 4|12: bits 4..15 = 0x341 (byte0 high nibble 1, byte1 0x34)"},
      {7, 16, false, 0x1234U, "Motorola 7|16 = big-endian u16 at byte 0"},
      {3, 12, false, 0x234U, "Motorola 3|12: MSB at byte 0 bit 3 -> byte0 low nibble 0x2, then byte 1 = 0x34"},
      {39, 32, false, 0x9ABCDEF0U, "Motorola 39|32 = big-endian u32 at bytes 4..7"},
      {0, 64, true, 0xF0DEBC9A78563412ULL, "Intel 0|64"},
  };
  for (const Case& c : cases) {
    std::uint64_t raw = 0;
    ASSERT_TRUE(extract_bits(d, 8, c.start_bit, c.length, c.intel, raw)) << c.why;
    EXPECT_EQ(raw, c.raw) << c.why;
  }
  // Out of the payload.
  std::uint64_t raw = 0;
  EXPECT_FALSE(extract_bits(d, 2, 8, 16, true, raw));
  EXPECT_FALSE(extract_bits(d, 2, 15, 16, false, raw));  // needs bytes 1 and 2
}

constexpr const char* kHandDbc = R"(VERSION "hand 1"

NS_ :
	CM_
	VAL_

BS_:

BU_: ECU LOGGER

BO_ 291 MOTO: 8 ECU
 SG_ Big : 7|16@0+ (0.5,-10) [-10|32757.5] "km/h" LOGGER
 SG_ Temp : 23|8@0- (1,0) [-128|127] "degC" LOGGER,ECU
 SG_ Mode M : 31|4@0+ (1,0) [0|3] "" LOGGER
 SG_ Ratio : 27|12@0+ (0.001,0) [0|4] "" LOGGER

BO_ 2566843904 J1939_ET1: 8 ECU
 SG_ Coolant : 0|8@1+ (1,-40) [-40|210] "degC" LOGGER
 SG_ F : 32|32@1- (1,0) [0|0] "" LOGGER

CM_ BO_ 291 "a hand-written
message comment over two lines";
CM_ SG_ 291 Big "speed";
BA_DEF_ BO_ "GenMsgCycleTime" INT 0 65535;
BA_DEF_DEF_ "GenMsgCycleTime" 0;
BA_ "GenMsgCycleTime" BO_ 291 20;
VAL_ 291 Mode 0 "OFF" 1 "ON" 2 "AUTO" 3 "SERVICE" ;
SIG_VALTYPE_ 2566843904 F : 1;
)";

TEST(Dbc, HandWrittenDbcDecodesAsComputedByHand) {
  const uavexport::DbcDatabase db = uavexport::parse_dbc(kHandDbc, "hand.dbc");
  ASSERT_EQ(db.messages.size(), 2U);
  EXPECT_EQ(db.version, "hand 1");
  const uavexport::DbcMessage* moto = db.find(291, false);
  ASSERT_NE(moto, nullptr);
  EXPECT_EQ(moto->comment, "a hand-written\nmessage comment over two lines");
  EXPECT_EQ(moto->signals[2].multiplexer, "M");
  EXPECT_EQ(moto->signals[1].receivers, (std::vector<std::string>{"LOGGER", "ECU"}));
  const uavexport::DbcMessage* et1 = db.find(0x18FEEE00U, true);
  ASSERT_NE(et1, nullptr);
  EXPECT_EQ(et1->signals[1].value_type, uavexport::DbcValueType::kFloat32);

  const auto set = uavexport::bus::dbc_message_set(db);
  EXPECT_EQ(set.messages[0].stale_timeout_us, 60000U);  // 3 x GenMsgCycleTime
  EXPECT_FALSE(set.messages[0].e2e);
  uavexport::bus::LogDecoder dec(set);

  hal::CanFrame f;
  f.id = 291;
  f.len = 8;
  // Big = 0x0190 = 400 -> 400 * 0.5 - 10 = 190 km/h; Temp = 0xF6 = -10 degC;
  // byte 3 = 0x2A: Mode = high nibble 2 (AUTO), Ratio MSB at bit 3 of byte 3:
  // low nibble 0xA then byte 4 = 0xBC -> 0xABC = 2748 -> 2.748.
  f.data = {0x01, 0x90, 0xF6, 0x2A, 0xBC, 0, 0, 0};
  const auto d = dec.decode(1000000, "can0", f);
  ASSERT_EQ(d.signals.size(), 4U);
  EXPECT_DOUBLE_EQ(d.signals[0].value, 190.0);
  EXPECT_EQ(d.signals[0].text, "190 km/h");
  EXPECT_DOUBLE_EQ(d.signals[1].value, -10.0);
  EXPECT_EQ(d.signals[2].text, "AUTO");
  EXPECT_DOUBLE_EQ(d.signals[3].value, 2.748);
  EXPECT_EQ(d.signals[3].text, "2.748");
  EXPECT_EQ(d.problems, 0U);

  hal::CanFrame g;
  g.id = 0x18FEEE00U | hal::kCanEffFlag;
  g.len = 8;
  const float pi = 3.25F;
  std::uint32_t bits = 0;
  std::memcpy(&bits, &pi, 4);
  g.data = {125,
            0,
            0,
            0,
            static_cast<std::uint8_t>(bits),
            static_cast<std::uint8_t>(bits >> 8U),
            static_cast<std::uint8_t>(bits >> 16U),
            static_cast<std::uint8_t>(bits >> 24U)};
  const auto e = dec.decode(1001000, "can0", g);
  ASSERT_EQ(e.signals.size(), 2U);
  EXPECT_EQ(e.msg->name, "J1939_ET1");
  EXPECT_DOUBLE_EQ(e.signals[0].value, 85.0);  // 125 - 40
  EXPECT_DOUBLE_EQ(e.signals[1].value, 3.25);
}

std::string error_of(const std::string& text) {
  try {
    (void)uavexport::parse_dbc(text, "bad.dbc");
  } catch (const DbcError& e) {
    return e.what();
  }
  return "";
}

TEST(Dbc, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("BO_ 1 A: 8 X\n SG_ S : 0|8@2+ (1,0) [0|1] \"\" X\n"),
            "bad.dbc:2: signal S: byte order must be 0 (Motorola) or 1 (Intel), got '2'");
  EXPECT_EQ(error_of("BO_ 1 A: 2 X\n SG_ S : 8|16@1+ (1,0) [0|1] \"\" X\n"),
            "bad.dbc:2: signal S (8|16@1) does not fit message A of 2 bytes");
  EXPECT_EQ(error_of("\n\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n"), "bad.dbc:3: SG_ before any BO_");
  EXPECT_EQ(error_of("BO_ 1 A: 8 X\nBO_ 1 B: 8 X\n"), "bad.dbc:2: message id 1 defined twice");
  EXPECT_EQ(error_of("BO_ 1 A: 8 X\nVAL_ 1 Nope 0 \"x\" ;\n"), "bad.dbc:2: message A has no signal Nope");
  EXPECT_EQ(error_of("BO_ 1 A: 9 X\n"), "bad.dbc:1: message A: DLC 9 is not 0..8 (classic CAN only)");
  EXPECT_EQ(error_of("BO_ 2048 A: 8 X\n"),
            "bad.dbc:1: standard message id 2048 does not fit 11 bits (29-bit ids need bit 31 set)");
  EXPECT_EQ(error_of("BO_ 1 A: 8 X\n SG_ S : 0|8@1+ (1,0 [0|1] \"\" X\n"), "bad.dbc:2: expected ')', got '['");
  EXPECT_EQ(error_of("CM_ \"never closed\n"), "bad.dbc:2: unterminated string");
  EXPECT_NE(error_of("BO_ 1 A: 8 X\n SG_ S : 0|0@1+ (1,0) [0|1] \"\" X\n").find("length 0 is not 1..64"),
            std::string::npos);
  try {
    (void)uavexport::load_dbc("/nonexistent/x.dbc");
    FAIL();
  } catch (const DbcError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.dbc: cannot open"), std::string::npos);
  }
}

TEST(Dbc, SkipsStatementsItDoesNotNeed) {
  const std::string text =
      "VERSION \"\"\nNS_ :\n\tBA_DEF_\n\tBO_TX_BU_\n\nBS_: 500 : 1,2\nBU_: A B\n"
      "VAL_TABLE_ States 0 \"a\" 1 \"b\" ;\nBO_ 16 M: 1 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" B\n"
      "BO_TX_BU_ 16 : A,B;\nEV_ Env: 0 [0|1] \"\" 0 1 DUMMY_NODE_VECTOR0 Vector__XXX;\n"
      "BA_DEF_ \"BusType\" STRING ;\nBA_ \"BusType\" \"CAN\";\n";
  const auto db = uavexport::parse_dbc(text, "x.dbc");
  ASSERT_EQ(db.messages.size(), 1U);
  EXPECT_EQ(db.nodes, (std::vector<std::string>{"A", "B"}));
}

}  // namespace
