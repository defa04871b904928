// Bus-log decoding: a log of every native message written with the hal
// encoders decodes to the values that went in; the generic decoder agrees
// with the flight codec on arbitrary payloads; integrity problems and route
// transfers are flagged and counted exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "export/bus_decode.hpp"
#include "export/dbc.hpp"
#include "hal/candump.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "mini_json.hpp"
#include "seed_scenario.hpp"
#include "test_lcg.hpp"

namespace {

using namespace hal::native;  // NOLINT: test brevity
using uavexport::bus::DecodedFrame;
using uavexport::bus::LogDecoder;

// The seed's UAV1 route as bus waypoints (the route every transfer here sends).
std::vector<RouteWaypoint> seed_waypoints() {
  std::vector<RouteWaypoint> wps;
  for (const auto& p : seed::uav1_route()) {
    wps.push_back({p.x_m, p.y_m, p.z_m});
  }
  return wps;
}

struct Expect {
  const char* message;
  const char* signal;
  double value;      // physical; NaN = not available
  const char* text;  // expected display text, nullptr = don't check
};

struct Recorded {
  std::vector<hal::CanFrame> frames;  // timestamp_ns set
};

// One frame of every message, with values a test author can check by eye.
Recorded every_message() {
  Codec c;
  TxCounters tx;
  Recorded r;
  std::uint64_t t_ns = 1'700'000'000'000'000'000ULL;
  auto add = [&](hal::CanFrame f) {
    f.timestamp_ns = t_ns;
    t_ns += 500'000;  // 0.5 ms apart
    r.frames.push_back(f);
  };
  hal::CanFrame f;
  EXPECT_EQ(
      c.encode(PlnLimitsA{26.87, 47.34, 1200.0, 3, true, false, LimitsSource::kLive}, tx.next(MsgId::kPlnLimitsA), f),
      EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(PlnLimitsB{285000.0, 9000.0, 6.5, 31.7, 3}, tx.next(MsgId::kPlnLimitsB), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(PlnRouteReq{0xFF, RouteRequestType::kReplanNow}, tx.next(MsgId::kPlnRouteReq), f),
            EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(PlnRouteAck{1, RouteAckStatus::kCrcError, 5, 0x9F00}, tx.next(MsgId::kPlnRouteAck), f),
            EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(
      c.encode(EngFast{5200.0, 38500.0, 62.0, EngineState::kRunning, PowerSource::kMeasured, false, true, false, false},
               tx.next(MsgId::kEngFast), f),
      EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(EngTemp{453.1, 973.2, 368.1}, tx.next(MsgId::kEngTemp), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(EngAux{52000.0, 250.0, std::nan(""), true, false}, tx.next(MsgId::kEngAux), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(FuelState{12.34, FuelSource::kFlowIntegrated, true}, tx.next(MsgId::kFuelState), f),
            EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(AirData{89874.6, 281.65, OatSource::kExternalProbe}, tx.next(MsgId::kAirData), f),
            EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(AirSpeed{31.5, 29.25}, tx.next(MsgId::kAirSpeed), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(NavPos{-1234.56, 4567.89}, tx.next(MsgId::kNavPos), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(NavAlt{812.5, 45.25, NavStatus::kValid}, tx.next(MsgId::kNavAlt), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(NavVel{-12.34, 23.45, -1.5}, tx.next(MsgId::kNavVel), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(MsnGoalH{7000.0, 7000.0, 3}, tx.next(MsgId::kMsnGoalH), f), EncodeStatus::kOk);
  add(f);
  EXPECT_EQ(c.encode(MsnGoalV{800.0, 3}, tx.next(MsgId::kMsnGoalV), f), EncodeStatus::kOk);
  add(f);
  PlnHeartbeat hb;
  hb.uptime_s = 42.0;
  hb.planner_state = PlannerState::kDegraded;
  hb.health = NodeHealth::kWarning;
  hb.stale_eng_aux = true;
  EXPECT_EQ(c.encode(hb, tx.next(MsgId::kPlnHeartbeat), f), EncodeStatus::kOk);
  add(f);
  // A route transfer with an ENU origin: HDR, ORIGIN, 5 x WP, END.
  RouteDescription d;
  d.route_id = 7;
  d.limits_epoch = 3;
  d.replan_reason = ReplanReason::kLimitsChanged;
  d.route_length_m = 8941.0;
  d.plan_time_s = 4.31;
  d.coord_frame = CoordFrame::kEnuFromOrigin;
  d.origin = PlnRouteOrigin{47.397742, 8.545594};
  const std::vector<RouteWaypoint> wps = seed_waypoints();
  RouteFrames rf;
  EXPECT_EQ(encode_route(c, d, wps, rf), RouteEncodeStatus::kOk);
  for (std::size_t i = 0; i < rf.count; ++i) {
    add(rf.frames[i]);
  }
  return r;
}

const Expect kExpect[] = {
    {"PLN_LIMITS_A", "MaxClimbAngle", 26.87, "26.87 deg"},
    {"PLN_LIMITS_A", "MaxTurnAngle", 47.34, "47.34 deg"},
    {"PLN_LIMITS_A", "MinSegmentLength", 1200.0, "1200 m"},
    {"PLN_LIMITS_A", "LimitsEpoch", 3.0, "3"},
    {"PLN_LIMITS_A", "LimitsValid", 1.0, "1"},
    {"PLN_LIMITS_A", "LimitsSource", 0.0, "LIVE"},
    {"PLN_LIMITS_B", "RangeRemaining", 285000.0, "285000 m"},
    {"PLN_LIMITS_B", "EnduranceRemaining", 9000.0, "9000 s"},
    {"PLN_LIMITS_B", "MaxClimbRate", 6.5, "6.5 m/s"},
    {"PLN_LIMITS_B", "PlanningAirspeed", 31.7, "31.7 m/s"},
    {"PLN_ROUTE_REQ", "RequestedRouteId", 255.0, "255"},
    {"PLN_ROUTE_REQ", "RequestType", 1.0, "REPLAN_NOW"},
    {"PLN_ROUTE_ACK", "AckStatus", 1.0, "CRC_ERROR"},
    {"PLN_ROUTE_ACK", "WaypointsReceived", 5.0, "5"},
    {"PLN_ROUTE_ACK", "ReceivedCrc16", 40704.0, "40704"},
    {"ENG_FAST", "EngineSpeed", 5200.0, "5200 rpm"},
    {"ENG_FAST", "ShaftPower", 38500.0, "38500 W"},
    {"ENG_FAST", "Throttle", 62.0, "62 %"},
    {"ENG_FAST", "EngineState", 2.0, "RUNNING"},
    {"ENG_FAST", "PowerSource", 0.0, "MEASURED"},
    {"ENG_FAST", "Detonation", 1.0, "1"},
    {"ENG_FAST", "Misfire", 0.0, "0"},
    {"ENG_TEMP", "CylHeadTempMax", 453.1, "453.1 K"},
    {"ENG_TEMP", "ExhaustGasTempMax", 973.2, "973.2 K"},
    {"ENG_TEMP", "OilTemp", 368.1, "368.1 K"},
    {"ENG_AUX", "MaxAvailablePower", 52000.0, "52000 W"},
    {"ENG_AUX", "FuelFlow", 250.0, "250 cm3/min"},
    {"ENG_AUX", "CoolantTemp", std::nan(""), "n/a"},
    {"ENG_AUX", "OilPressureLow", 1.0, "1"},
    {"FUEL_STATE", "FuelRemaining", 12.34, "12.34 kg"},
    {"FUEL_STATE", "FuelSource", 1.0, "FLOW_INTEGRATED"},
    {"FUEL_STATE", "FuelLow", 1.0, "1"},
    {"AIR_DATA", "StaticPressure", 89874.6, "89874.6 Pa"},
    {"AIR_DATA", "OutsideAirTemp", 281.65, "281.65 K"},
    {"AIR_DATA", "OatSource", 0.0, "EXTERNAL_PROBE"},
    {"AIR_SPEED", "TrueAirspeed", 31.5, "31.5 m/s"},
    {"AIR_SPEED", "IndicatedAirspeed", 29.25, "29.25 m/s"},
    {"NAV_POS", "PositionEast", -1234.56, "-1234.56 m"},
    {"NAV_POS", "PositionNorth", 4567.89, "4567.89 m"},
    {"NAV_ALT", "PositionUp", 812.5, "812.5 m"},
    {"NAV_ALT", "Heading", 45.25, "45.25 deg"},
    {"NAV_ALT", "NavStatus", 2.0, "VALID"},
    {"NAV_VEL", "VelocityEast", -12.34, "-12.34 m/s"},
    {"NAV_VEL", "VelocityNorth", 23.45, "23.45 m/s"},
    {"NAV_VEL", "VelocityUp", -1.5, "-1.5 m/s"},
    {"MSN_GOAL_H", "GoalEast", 7000.0, "7000 m"},
    {"MSN_GOAL_H", "GoalId", 3.0, "3"},
    {"MSN_GOAL_V", "GoalUp", 800.0, "800 m"},
    {"PLN_HEARTBEAT", "Uptime", 42.0, "42 s"},
    {"PLN_HEARTBEAT", "PlannerState", 3.0, "DEGRADED"},
    {"PLN_HEARTBEAT", "Health", 1.0, "WARNING"},
    {"PLN_HEARTBEAT", "StaleEngAux", 1.0, "1"},
    {"PLN_HEARTBEAT", "StaleEngFast", 0.0, "0"},
    {"PLN_ROUTE_HDR", "RouteId", 7.0, "7"},
    {"PLN_ROUTE_HDR", "NumWaypoints", 5.0, "5"},
    {"PLN_ROUTE_HDR", "ReplanReason", 1.0, "LIMITS_CHANGED"},
    {"PLN_ROUTE_HDR", "RouteLength", 8941.0, "8941 m"},
    {"PLN_ROUTE_HDR", "PlanTime", 4.31, "4.31 s"},
    {"PLN_ROUTE_HDR", "CoordFrame", 1.0, "ENU_FROM_ORIGIN"},
    {"PLN_ROUTE_ORIGIN", "OriginLatitude", 47.397742, "47.397742 deg"},
    {"PLN_ROUTE_ORIGIN", "OriginLongitude", 8.545594, "8.545594 deg"},
    {"PLN_ROUTE_END", "RouteId", 7.0, "7"},
    {"PLN_ROUTE_END", "NumWaypoints", 5.0, "5"},
};

// Text log through the hal's candump formatter, then parsed back line by line:
// the decoder sees exactly what `uav-plan decode` reads from a file.
std::vector<DecodedFrame> decode_via_text(const std::vector<hal::CanFrame>& frames,
                                          const uavexport::bus::MessageSet& set, std::string* text_out = nullptr) {
  LogDecoder dec(set);
  std::vector<DecodedFrame> out;
  for (const hal::CanFrame& f : frames) {
    std::array<char, hal::candump::kMaxLogLineLen> buf{};
    std::size_t len = 0;
    EXPECT_EQ(hal::candump::format_log_line(f.timestamp_ns / 1000U, "vcan0", f, buf, len),
              hal::candump::FormatStatus::kOk);
    hal::candump::LogRecord rec;
    EXPECT_EQ(hal::candump::parse_log_line(std::string_view(buf.data(), len), rec), hal::candump::ParseStatus::kOk);
    out.push_back(dec.decode(rec.time_us, rec.interface_name(), rec.frame));
    if (text_out != nullptr) {
      *text_out += uavexport::bus::format_frame_text(out.back()) + "\n";
    }
  }
  (void)dec.finish();
  return out;
}

const uavexport::bus::DecodedSignal* find(const DecodedFrame& f, const std::string& name) {
  for (const auto& s : f.signals) {
    if (s.spec->name == name) {
      return &s;
    }
  }
  return nullptr;
}

TEST(Decode, EveryMessageDecodesToTheValuesThatWereEncoded) {
  const Recorded rec = every_message();
  const auto set = uavexport::bus::native_message_set();
  const std::vector<DecodedFrame> out = decode_via_text(rec.frames, set);
  std::set<std::string> seen;
  for (const DecodedFrame& f : out) {
    ASSERT_NE(f.msg, nullptr);
    EXPECT_EQ(f.problems & ~uavexport::bus::kNotAvailable, 0U)
        << f.msg->name << ": " << uavexport::bus::format_frame_text(f);
    seen.insert(f.msg->name);
  }
  EXPECT_EQ(seen.size(), kMessageCount);  // every message of the table is in the log
  for (const Expect& e : kExpect) {
    bool found = false;
    for (const DecodedFrame& f : out) {
      if (f.msg->name != e.message) {
        continue;
      }
      const auto* s = find(f, e.signal);
      ASSERT_NE(s, nullptr) << e.message << "." << e.signal;
      if (std::isnan(e.value)) {
        EXPECT_TRUE(s->not_available) << e.signal;
      } else {
        EXPECT_NEAR(s->value, e.value, 0.5 * s->spec->factor + 1e-9) << e.message << "." << e.signal;
      }
      if (e.text != nullptr) {
        EXPECT_EQ(s->text, e.text) << e.message << "." << e.signal;
      }
      found = true;
      break;
    }
    EXPECT_TRUE(found) << e.message;
  }
  // Waypoints: every WP frame carries the seed route point (0.1 m east/north, 0.125 m up).
  const auto route = seed::uav1_route();
  std::size_t k = 0;
  for (const DecodedFrame& f : out) {
    if (f.msg->name != "PLN_ROUTE_WP") {
      continue;
    }
    EXPECT_EQ(find(f, "WpIndex")->value, static_cast<double>(k));
    EXPECT_NEAR(find(f, "WpEast")->value, route[k].x_m, 0.05 + 1e-6);
    EXPECT_NEAR(find(f, "WpNorth")->value, route[k].y_m, 0.05 + 1e-6);
    EXPECT_NEAR(find(f, "WpUp")->value, route[k].z_m, 0.0625 + 1e-6);
    ++k;
  }
  EXPECT_EQ(k, route.size());
  // The transfer: complete, and its CRC is the one the encoder computed.
  const DecodedFrame& end = out.back();
  ASSERT_EQ(end.msg->name, "PLN_ROUTE_END");
  ASSERT_EQ(end.routes.size(), 1U);
  EXPECT_TRUE(end.routes[0].complete);
  EXPECT_EQ(end.routes[0].route_id, 7U);
  EXPECT_EQ(end.routes[0].waypoints, 5U);
  EXPECT_EQ(end.routes[0].crc_computed, static_cast<std::uint16_t>(find(end, "RouteCrc16")->raw));
}

TEST(Decode, TextLinesAndDbcModeAgree) {
  const Recorded rec = every_message();
  std::string native_text;
  std::string dbc_text;
  (void)decode_via_text(rec.frames, uavexport::bus::native_message_set(), &native_text);
  const auto db = uavexport::load_dbc(std::string(UAV_TOOLS_SOURCE_DIR) + "/hal/dbc/uav_native.dbc");
  (void)decode_via_text(rec.frames, uavexport::bus::dbc_message_set(db), &dbc_text);
  EXPECT_EQ(native_text, dbc_text);  // the DBC path (own parser, own bit extraction) reads the same
  EXPECT_NE(
      native_text.find("1700000000.002000 vcan0 310 ENG_FAST EngineSpeed=5200 rpm, ShaftPower=38500 W, Throttle=62 %, "
                       "EngineState=RUNNING"),
      std::string::npos)
      << native_text;
  EXPECT_NE(native_text.find("CoolantTemp=n/a"), std::string::npos);
  EXPECT_NE(native_text.find("[NOT AVAILABLE: CoolantTemp]"), std::string::npos);
  EXPECT_NE(native_text.find("[route 7 complete: 5 waypoints, CRC-16 0x"), std::string::npos);
  EXPECT_EQ(native_text.find("Crc8="), std::string::npos);  // checked, not printed
}

TEST(Decode, GenericDecoderAgreesWithTheFlightCodecOnArbitraryPayloads) {
  Codec c;
  const auto set = uavexport::bus::native_message_set();
  uavtest::Lcg rng{12345};
  int compared = 0;
  for (std::size_t m = 0; m < kMessageCount; ++m) {
    const auto id = static_cast<MsgId>(m);
    for (int n = 0; n < 400; ++n) {
      hal::CanFrame f;
      f.id = c.can_id(id);
      f.len = message_def(id).dlc;
      for (auto& b : f.data) {
        b = static_cast<std::uint8_t>(rng.next_bits() >> 56U);
      }
      if (n % 10 == 0) {  // sprinkle not-available patterns: all ones everywhere
        f.data.fill(0xFF);
      }
      for (std::uint8_t i = f.len; i < 8; ++i) {
        f.data[i] = 0;
      }
      if (message_def(id).protected_e2e) {
        f.data[7] = frame_crc8(f.id, f.data);
      }
      std::array<double, 32> values{};
      DecodeInfo info;
      const DecodeStatus st = c.decode_values(f, std::span<double>(values.data(), message_def(id).signals_count), info);
      ASSERT_TRUE(is_authentic(st));
      LogDecoder dec(set);
      const DecodedFrame d = dec.decode(0, "x", f);
      ASSERT_EQ(d.signals.size(), message_def(id).signals_count);
      for (std::size_t i = 0; i < d.signals.size(); ++i) {
        const bool na = (info.na_mask >> i) & 1U;
        const bool oor = (info.out_of_range_mask >> i) & 1U;
        EXPECT_EQ(d.signals[i].not_available, na) << d.msg->name << "." << d.signals[i].spec->name;
        EXPECT_EQ(d.signals[i].out_of_range, oor) << d.msg->name << "." << d.signals[i].spec->name;
        if (!na) {
          EXPECT_EQ(d.signals[i].value, values[i]) << d.msg->name << "." << d.signals[i].spec->name;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 40000);
}

hal::CanFrame eng_fast(std::uint8_t counter, double rpm, std::uint64_t t_ms) {
  Codec c;
  hal::CanFrame f;
  EXPECT_EQ(
      c.encode(EngFast{rpm, 30000.0, 50.0, EngineState::kRunning, PowerSource::kMeasured, false, false, false, false},
               counter, f),
      EncodeStatus::kOk);
  f.timestamp_ns = t_ms * 1'000'000ULL;
  return f;
}

TEST(Decode, IntegrityProblemsAreFlaggedAndCounted) {
  const auto set = uavexport::bus::native_message_set();
  LogDecoder dec(set);
  std::vector<DecodedFrame> out;
  auto feed = [&](const hal::CanFrame& f) { out.push_back(dec.decode(f.timestamp_ns / 1000U, "vcan0", f)); };
  feed(eng_fast(0, 5000, 0));
  feed(eng_fast(1, 5000, 50));
  feed(eng_fast(4, 5000, 100));  // 2 lost
  feed(eng_fast(4, 5000, 150));  // repeat
  hal::CanFrame bad = eng_fast(5, 5000, 200);
  bad.data[0] ^= 0x01U;  // corrupted after the CRC was computed
  feed(bad);
  hal::CanFrame shortf = eng_fast(5, 5000, 250);
  shortf.len = 7;
  feed(shortf);
  feed(eng_fast(5, 5000, 500));  // 400 ms after the last accepted frame (100 ms): stale
  hal::CanFrame unknown;
  unknown.id = 0x123;
  unknown.len = 2;
  unknown.timestamp_ns = 510'000'000ULL;
  feed(unknown);
  hal::CanFrame err;
  err.id = hal::kCanErrFlag | hal::kCanErrBusOff;
  err.len = 8;
  err.timestamp_ns = 520'000'000ULL;
  feed(err);
  // AIR_DATA keeps coming until 1 s: ENG_FAST is stale at the end of the log.
  Codec c;
  TxCounters tx;
  for (std::uint64_t t = 500; t <= 1000; t += 50) {
    hal::CanFrame a;
    ASSERT_EQ(c.encode(AirData{90000.0, 280.0, OatSource::kExternalProbe}, tx.next(MsgId::kAirData), a),
              EncodeStatus::kOk);
    a.timestamp_ns = t * 1'000'000ULL;
    feed(a);
  }
  const std::vector<std::string> end = dec.finish();
  using namespace uavexport::bus;  // NOLINT
  EXPECT_EQ(out[0].problems, 0U);
  EXPECT_EQ(out[1].problems, 0U);
  EXPECT_EQ(out[2].problems, kCounterGap);
  EXPECT_NE(out[2].notes[0].find("1 -> 4, 2 frames lost"), std::string::npos) << out[2].notes[0];
  EXPECT_EQ(out[3].problems, kCounterRepeat);
  EXPECT_EQ(out[4].problems, kBadCrc);
  EXPECT_TRUE(out[4].signals.empty());  // a bad frame's values are not shown as if they were true
  EXPECT_EQ(out[5].problems, kWrongDlc);
  EXPECT_EQ(out[6].problems, kStale);
  EXPECT_NE(out[6].notes[0].find("400 ms since the previous ENG_FAST (timeout 150 ms)"), std::string::npos)
      << out[6].notes[0];
  EXPECT_EQ(out[7].problems, kUnknownId);
  EXPECT_EQ(out[8].problems, kErrorFrame);
  EXPECT_NE(out[8].notes[0].find("bus-off"), std::string::npos);
  ASSERT_EQ(end.size(), 1U);
  EXPECT_NE(end[0].find("STALE AT END: last ENG_FAST"), std::string::npos) << end[0];

  const Summary& s = dec.summary();
  EXPECT_EQ(s.counter_gaps, 1U);
  EXPECT_EQ(s.frames_lost, 2U);
  EXPECT_EQ(s.counter_repeats, 1U);
  EXPECT_EQ(s.bad_crc, 1U);
  EXPECT_EQ(s.wrong_dlc, 1U);
  EXPECT_EQ(s.stale_periods, 2U);
  EXPECT_EQ(s.unknown_ids, 1U);
  EXPECT_EQ(s.error_frames, 1U);
  EXPECT_FALSE(s.healthy());
  ASSERT_EQ(s.unknown.size(), 1U);
  EXPECT_EQ(s.unknown[0].first, 0x123U);
  const std::string txt = format_summary_text(s);
  EXPECT_NE(txt.find("1 bad CRC, 1 wrong DLC, 1 counter gaps (2 frames lost), 1 counter repeats, 2 stale periods"),
            std::string::npos)
      << txt;
  EXPECT_NE(txt.find("unknown id 123: 1 frame"), std::string::npos);
  // JSON of a frame and of the summary parse and carry the same counts.
  uavexport::JsonWriter w(0);
  w.begin_object();
  w.key("frame");
  write_frame_json(w, out[2]);
  w.key("summary");
  write_summary_json(w, s);
  w.end_object();
  const minijson::Value v = minijson::parse(w.str());
  EXPECT_EQ(v["frame"]["message"].str(), "ENG_FAST");
  EXPECT_EQ(v["frame"]["problems"].size(), 1U);
  EXPECT_EQ(v["summary"]["frames_lost"].num(), 2.0);
  EXPECT_FALSE(v["summary"]["healthy"].b);
}

std::vector<hal::CanFrame> route_frames(bool origin) {
  Codec c;
  RouteDescription d;
  d.route_id = 2;
  d.route_length_m = 8941.0;
  d.coord_frame = origin ? CoordFrame::kEnuFromOrigin : CoordFrame::kScenarioLocal;
  d.origin = PlnRouteOrigin{47.4, 8.5};
  const std::vector<RouteWaypoint> wps = seed_waypoints();
  RouteFrames rf;
  EXPECT_EQ(encode_route(c, d, wps, rf), RouteEncodeStatus::kOk);
  std::vector<hal::CanFrame> v(rf.frames.begin(), rf.frames.begin() + static_cast<std::ptrdiff_t>(rf.count));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].timestamp_ns = 1'000'000'000ULL + i * 200'000ULL;
  }
  return v;
}

uavexport::bus::Summary run(const std::vector<hal::CanFrame>& frames, std::vector<DecodedFrame>* out = nullptr,
                            std::vector<std::string>* end = nullptr) {
  static const auto set = uavexport::bus::native_message_set();
  LogDecoder dec(set);
  for (const auto& f : frames) {
    DecodedFrame d = dec.decode(f.timestamp_ns / 1000U, "vcan0", f);
    if (out != nullptr) {
      out->push_back(d);
    }
  }
  const auto e = dec.finish();
  if (end != nullptr) {
    *end = e;
  }
  return dec.summary();
}

TEST(Decode, RouteTransfersAreCheckedLikeAReceiver) {
  {
    Codec c;
    RouteFrames rf;
    RouteDescription d;
    d.route_id = 2;
    d.route_length_m = 8941.0;
    const std::vector<RouteWaypoint> wps = seed_waypoints();
    ASSERT_EQ(encode_route(c, d, wps, rf), RouteEncodeStatus::kOk);
    std::vector<DecodedFrame> out;
    const auto s = run(route_frames(false), &out);
    EXPECT_EQ(s.routes_complete, 1U);
    EXPECT_EQ(s.routes_failed, 0U);
    ASSERT_EQ(out.back().routes.size(), 1U);
    EXPECT_EQ(out.back().routes[0].crc_computed, rf.crc16);  // the encoder's CRC, recomputed from the frames
  }
  EXPECT_EQ(run(route_frames(true)).routes_complete, 1U);
  {
    auto f = route_frames(true);
    f[4].data[2] ^= 0x10U;  // a waypoint bit flips in transit (route frames carry no CRC-8)
    std::vector<DecodedFrame> out;
    const auto s = run(f, &out);
    EXPECT_EQ(s.routes_failed, 1U);
    EXPECT_NE(out.back().notes.back().find("CRC-16 mismatch"), std::string::npos) << out.back().notes.back();
  }
  {
    auto f = route_frames(false);
    f.erase(f.begin() + 3);  // WP 2 lost
    std::vector<DecodedFrame> out;
    const auto s = run(f, &out);
    EXPECT_EQ(s.routes_failed, 1U);
    EXPECT_NE(out[3].notes.back().find("sequence error, expected waypoint 2, got 3"), std::string::npos);
  }
  {
    auto f = route_frames(false);
    f.pop_back();  // no END at all
    std::vector<std::string> end;
    const auto s = run(f, nullptr, &end);
    EXPECT_EQ(s.routes_failed, 1U);
    ASSERT_FALSE(end.empty());
    EXPECT_NE(end[0].find("route 2 incomplete"), std::string::npos) << end[0];
  }
  {
    auto f = route_frames(false);
    f.back().timestamp_ns += 1'500'000'000ULL;  // END 1.5 s late: the receiver has timed out
    std::vector<DecodedFrame> out;
    const auto s = run(f, &out);
    EXPECT_EQ(s.routes_failed, 1U);
    EXPECT_EQ(s.routes_complete, 0U);
  }
}

TEST(Decode, IdBaseMustBeABlock) {
  EXPECT_THROW((void)uavexport::bus::native_message_set(0x310), std::invalid_argument);
  const auto set = uavexport::bus::native_message_set(0x400);
  EXPECT_EQ(set.messages[0].id, 0x400U);
}

}  // namespace
