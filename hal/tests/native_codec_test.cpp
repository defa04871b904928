// Behaviour of the table-driven codec: CRCs, integrity checks, counters,
// NA and saturation rules, id base, table validation, round-trip property.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "hal/bits.hpp"
#include "hal/crc.hpp"
#include "hal/protocol/native.hpp"

namespace {

using namespace hal::native;
using hal::CanFrame;
using hal::proto::SignalDef;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Catalogue check values ("123456789"), reveng CRC catalogue.
TEST(Crc, CatalogueCheckValues) {
  const std::uint8_t msg[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(hal::crc8_sae_j1850(msg), 0x4B);
  EXPECT_EQ(hal::crc16_ccitt_false(msg), 0x29B1);
  // Chaining over two buffers equals one pass.
  EXPECT_EQ(hal::crc16_ccitt_false(std::span<const std::uint8_t>(msg + 4, 5),
                                   hal::crc16_ccitt_false(std::span<const std::uint8_t>(msg, 4))),
            0x29B1);
}

TEST(Crc, FrameCrcCoversIdLowHighThenSevenBytes) {
  const std::array<std::uint8_t, 8> d{0x80, 0xA2, 0x0A, 0x0F, 0x9B, 0x02, 0x03, 0x00};
  const std::uint8_t bytes[] = {0x10, 0x03, 0x80, 0xA2, 0x0A, 0x0F, 0x9B, 0x02, 0x03};
  EXPECT_EQ(frame_crc8(0x310, d), hal::crc8_sae_j1850(bytes));
  EXPECT_EQ(frame_crc8(0x310, d), 0x0A);  // docs/can-notes.md Appendix A ENG_FAST
}

CanFrame eng_fast_frame(const Codec& c, std::uint8_t counter = 3) {
  CanFrame f{};
  const EngFast in{5200, 38500, 62, EngineState::kRunning, PowerSource::kMeasured, false, false, false, false};
  EXPECT_EQ(c.encode(in, counter, f), EncodeStatus::kOk);
  return f;
}

void reseal(CanFrame& f) { f.data[7] = frame_crc8(f.id, f.data); }

TEST(Integrity, WrongDlcIsRejectedBeforeCrc) {
  Codec c;
  EngFast out{};
  DecodeInfo info{};
  for (int len : {0, 1, 7}) {
    CanFrame f = eng_fast_frame(c);
    f.len = static_cast<std::uint8_t>(len);
    EXPECT_EQ(c.decode(f, out, info), DecodeStatus::kWrongDlc) << len;
  }
  CanFrame e{};
  ASSERT_EQ(c.encode(PlnRouteEnd{1, 5, 0x1234}, e), EncodeStatus::kOk);
  EXPECT_EQ(e.len, 4);
  e.len = 8;
  PlnRouteEnd end{};
  EXPECT_EQ(c.decode(e, end, info), DecodeStatus::kWrongDlc);
}

TEST(Integrity, AnySingleBitFlipFailsTheCrc) {
  Codec c;
  const CanFrame good = eng_fast_frame(c);
  EngFast out{};
  DecodeInfo info{};
  ASSERT_EQ(c.decode(good, out, info), DecodeStatus::kOk);
  for (unsigned bit = 0; bit < 64; ++bit) {
    CanFrame f = good;
    f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1U << (bit % 8)));
    EXPECT_EQ(c.decode(f, out, info), DecodeStatus::kBadCrc) << bit;
  }
}

TEST(Integrity, FrameRelabelledUnderAnotherIdFailsTheCrc) {
  Codec c;
  CanFrame f = eng_fast_frame(c);
  f.id = c.can_id(MsgId::kEngTemp);  // same DLC, different id
  EngTemp t{};
  DecodeInfo info{};
  EXPECT_EQ(c.decode(f, t, info), DecodeStatus::kBadCrc);
}

TEST(Integrity, NonNativeFramesAreClassified) {
  Codec c;
  MsgId m{};
  CanFrame f = eng_fast_frame(c);
  CanFrame x = f;
  x.id = hal::kCanEffFlag | 0x310;  // 29-bit frame with the same low bits
  EXPECT_EQ(c.identify(x, m), DecodeStatus::kExtendedFrame);
  x.id = hal::kCanRtrFlag | 0x310;
  EXPECT_EQ(c.identify(x, m), DecodeStatus::kRemoteFrame);
  x.id = hal::kCanErrFlag | hal::kCanErrBusOff;
  EXPECT_EQ(c.identify(x, m), DecodeStatus::kErrorFrame);
  for (std::uint32_t id : {0x2FFU, 0x302U, 0x314U, 0x33EU, 0x340U, 0x7FFU, 0x1310U}) {
    x.id = id;
    EXPECT_EQ(c.identify(x, m), DecodeStatus::kUnknownId) << std::hex << id;
  }
  EngTemp t{};
  DecodeInfo info{};
  EXPECT_EQ(c.decode(f, t, info), DecodeStatus::kWrongMessage);
}

TEST(Integrity, ReservedBitsAreIgnored) {
  Codec c;
  CanFrame f{};
  ASSERT_EQ(c.encode(EngTemp{453.1, 973.2, 368.1}, 3, f), EncodeStatus::kOk);
  f.data[6] = static_cast<std::uint8_t>(f.data[6] | 0xF0U);  // bits 52..55 unused in ENG_TEMP
  reseal(f);
  EngTemp t{};
  DecodeInfo info{};
  EXPECT_EQ(c.decode(f, t, info), DecodeStatus::kOk);
  EXPECT_NEAR(t.oil_temp_k, 368.1, 1e-9);
}

TEST(Counter, RollsOverModulo16AndIsChecked) {
  TxCounters tx;
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(tx.next(MsgId::kEngFast), i % 16);
  }
  EXPECT_EQ(tx.peek(MsgId::kEngTemp), 0);  // independent per message

  Codec c;
  CanFrame f{};
  EXPECT_EQ(c.encode(EngTemp{400, 900, 350}, 16, f), EncodeStatus::kInvalidCounter);
  ASSERT_EQ(c.encode(EngTemp{400, 900, 350}, 15, f), EncodeStatus::kOk);
  EngTemp t{};
  DecodeInfo info{};
  ASSERT_EQ(c.decode(f, t, info), DecodeStatus::kOk);
  EXPECT_EQ(info.counter, 15);
  EXPECT_EQ(f.data[6] & 0x0F, 15);

  std::uint8_t lost = 99;
  EXPECT_EQ(check_counter(15, 0, lost), CounterCheck::kInSequence);
  EXPECT_EQ(lost, 0);
  EXPECT_EQ(check_counter(3, 3, lost), CounterCheck::kDuplicate);
  EXPECT_EQ(check_counter(3, 6, lost), CounterCheck::kGap);
  EXPECT_EQ(lost, 2);
  EXPECT_EQ(check_counter(14, 1, lost), CounterCheck::kGap);  // 15, 0 missing across the wrap
  EXPECT_EQ(lost, 2);
  EXPECT_EQ(check_counter(5, 4, lost), CounterCheck::kGap);  // went back: 14 lost (or a restart)
  EXPECT_EQ(lost, 14);
}

TEST(Scaling, RoundHalfAwayFromZero) {
  using hal::proto::round_half_away;
  EXPECT_EQ(round_half_away(2.5), 3);
  EXPECT_EQ(round_half_away(-2.5), -3);
  EXPECT_EQ(round_half_away(2.4999999), 2);
  EXPECT_EQ(round_half_away(-2.4999999), -2);
  EXPECT_EQ(round_half_away(0.49999999999999994), 0);
  EXPECT_EQ(round_half_away(0.0), 0);
  // 100.0625 rpm / 0.125 = 800.5 exactly -> 801.
  Codec c;
  CanFrame f{};
  ASSERT_EQ(c.encode(EngFast{100.0625, 0, 0, EngineState::kRunning, PowerSource::kMeasured, false, false, false,
                             false},
                     0, f),
            EncodeStatus::kOk);
  EXPECT_EQ(hal::get_bits(f.data, 0, 16), 801U);
}

TEST(Scaling, OutOfRangeSaturatesAndIsReported) {
  Codec c;
  CanFrame f{};
  PlnLimitsA a{95.0, -3.0, 1200, 0, true, false, LimitsSource::kLive};
  EXPECT_EQ(c.encode(a, 0, f), EncodeStatus::kSaturated);
  EXPECT_EQ(hal::get_bits(f.data, 0, 14), 9000U);   // clamped to max 90 deg
  EXPECT_EQ(hal::get_bits(f.data, 14, 15), 0U);     // clamped to min 0
  PlnLimitsA d{};
  DecodeInfo info{};
  ASSERT_EQ(c.decode(f, d, info), DecodeStatus::kOk);  // the clamped frame is a valid frame
  EXPECT_DOUBLE_EQ(d.theta_max_deg, 90.0);

  a = PlnLimitsA{kInf, 10, -kInf, 0, true, false, LimitsSource::kLive};
  EXPECT_EQ(c.encode(a, 0, f), EncodeStatus::kSaturated);
  EXPECT_EQ(hal::get_bits(f.data, 0, 14), 9000U);
  EXPECT_EQ(hal::get_bits(f.data, 29, 15), 0U);

  // Generic API says which signals were clamped.
  std::array<double, 5> v{kNaN, -500, 0, 0, 0};  // NavVel: East NA, North below -300
  EncodeInfo ei{};
  EXPECT_EQ(c.encode_values(MsgId::kNavVel, v, f, ei), EncodeStatus::kSaturated);
  EXPECT_EQ(ei.saturated_mask, 0x2U);
  EXPECT_EQ(hal::get_bits(f.data, 0, 16), 0x8000U);  // NA pattern of a signed field
  EXPECT_EQ(hal::get_bits_signed(f.data, 16, 16), -30000);
}

TEST(Scaling, NotAvailableNeverCollidesWithAValue) {
  for (const SignalDef& s : kSignals) {
    if (s.kind != hal::proto::SignalKind::kValue) {
      continue;
    }
    const auto lim = hal::proto::raw_limits(s);
    const std::uint64_t na = hal::proto::na_pattern(s);
    const std::int64_t na_signed =
        s.is_signed ? -(static_cast<std::int64_t>(1) << (s.length - 1)) : static_cast<std::int64_t>(na);
    EXPECT_TRUE(na_signed < lim.lo || na_signed > lim.hi) << s.name;
  }
}

TEST(Scaling, InvalidIntegersAndEnumsProduceNoFrame) {
  Codec c;
  CanFrame f{};
  f.id = 0x123;
  EXPECT_EQ(c.encode(PlnRouteHdr{1, 0, 0, ReplanReason::kNewGoal, 100, 1, CoordFrame::kScenarioLocal}, f),
            EncodeStatus::kInvalidValue);  // NumWaypoints 0
  EXPECT_EQ(f.id, 0x123U);                 // untouched
  EXPECT_EQ(c.encode(PlnRouteHdr{255, 3, 0, ReplanReason::kNewGoal, 100, 1, CoordFrame::kScenarioLocal}, f),
            EncodeStatus::kInvalidValue);  // RouteId 255 reserved
  EXPECT_EQ(c.encode(PlnRouteHdr{1, 3, 16, ReplanReason::kNewGoal, 100, 1, CoordFrame::kScenarioLocal}, f),
            EncodeStatus::kInvalidValue);  // epoch 16
  EXPECT_EQ(c.encode(PlnRouteHdr{1, 3, 0, static_cast<ReplanReason>(9), 100, 1, CoordFrame::kScenarioLocal}, f),
            EncodeStatus::kInvalidValue);  // unknown enum code
  PlnHeartbeat hb{};
  hb.planner_state = static_cast<PlannerState>(7);
  EXPECT_EQ(c.encode(hb, 0, f), EncodeStatus::kInvalidValue);
  std::array<double, 11> v{};
  v[3] = 2.5;  // EngineState must be integral
  EncodeInfo ei{};
  EXPECT_EQ(c.encode_values(MsgId::kEngFast, v, f, ei), EncodeStatus::kInvalidValue);
  EXPECT_EQ(ei.invalid_mask, 0x8U);
  std::array<double, 3> short_v{};
  EXPECT_EQ(c.encode_values(MsgId::kEngFast, short_v, f, ei), EncodeStatus::kWrongValueCount);
}

TEST(Scaling, DecodeFlagsOutOfRangeValuesButStillReturnsThem) {
  Codec c;
  CanFrame f{};
  ASSERT_EQ(c.encode(PlnLimitsA{20, 40, 1000, 2, true, false, LimitsSource::kLive}, 4, f), EncodeStatus::kOk);
  hal::set_bits(f.data, 0, 14, 9500);  // 95 deg: representable but outside [0, 90]
  hal::set_bits(f.data, 54, 2, 3);     // LimitsSource 3: not in the value table
  reseal(f);
  PlnLimitsA a{};
  DecodeInfo info{};
  EXPECT_EQ(c.decode(f, a, info), DecodeStatus::kOutOfRange);
  EXPECT_NEAR(a.theta_max_deg, 95.0, 1e-9);
  EXPECT_EQ(static_cast<int>(a.limits_source), 3);
  const auto sigs = message_signals(MsgId::kPlnLimitsA);
  ASSERT_STREQ(sigs[0].name, "MaxClimbAngle");
  ASSERT_STREQ(sigs[7].name, "LimitsSource");
  EXPECT_EQ(info.out_of_range_mask, (1U << 0) | (1U << 7));
  EXPECT_TRUE(is_authentic(DecodeStatus::kOutOfRange));
  EXPECT_FALSE(is_authentic(DecodeStatus::kBadCrc));
}

TEST(IdBase, ConfigurableBlock) {
  Codec c;
  EXPECT_EQ(c.set_id_base(0x301), BaseStatus::kNotAligned);
  EXPECT_EQ(c.set_id_base(0x800), BaseStatus::kOutOfRange);
  EXPECT_EQ(c.id_base(), 0x300);  // unchanged by failed calls
  EXPECT_EQ(c.set_id_base(0x7C0), BaseStatus::kOk);
  EXPECT_EQ(c.can_id(MsgId::kPlnHeartbeat), 0x7FFU);
  ASSERT_EQ(c.set_id_base(0x340), BaseStatus::kOk);
  EXPECT_EQ(c.can_id(MsgId::kEngFast), 0x350U);

  // A frame built for base 0x300 and moved to 0x350 fails the CRC (id is covered).
  Codec def;
  CanFrame f = eng_fast_frame(def);
  f.id = 0x350;
  EngFast e{};
  DecodeInfo info{};
  EXPECT_EQ(c.decode(f, e, info), DecodeStatus::kBadCrc);
  EXPECT_EQ(def.decode(f, e, info), DecodeStatus::kUnknownId);
  CanFrame g = eng_fast_frame(c);
  EXPECT_EQ(g.id, 0x350U);
  EXPECT_EQ(c.decode(g, e, info), DecodeStatus::kOk);
}

// Deterministic generator (no std::random: same sequence everywhere).
struct Lcg {
  std::uint64_t s = 0x9E3779B97F4A7C15ULL;
  double uniform() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  }
};

// Property: for every message and 200 random in-range values per signal,
// decode(encode(x)) is within half a resolution step of x, integers/enums/flags exact.
TEST(RoundTrip, EveryMessageWithinHalfAStep) {
  Codec c;
  Lcg rng;
  for (std::size_t mi = 0; mi < kMessageCount; ++mi) {
    const auto m = static_cast<MsgId>(mi);
    const auto sigs = message_signals(m);
    for (int trial = 0; trial < 200; ++trial) {
      std::array<double, hal::proto::kMaxSignalsPerMessage> in{};
      for (std::size_t i = 0; i < sigs.size(); ++i) {
        const SignalDef& s = sigs[i];
        const double u = rng.uniform();
        switch (s.kind) {
          case hal::proto::SignalKind::kValue: in[i] = s.min + u * (s.max - s.min); break;
          case hal::proto::SignalKind::kInteger:
          case hal::proto::SignalKind::kCounter:
            in[i] = std::floor(s.min + u * (s.max - s.min + 1.0));
            if (in[i] > s.max) in[i] = s.max;
            break;
          case hal::proto::SignalKind::kEnum:
            in[i] = kValueNames[s.values_begin + static_cast<std::size_t>(u * s.values_count)].raw;
            break;
          case hal::proto::SignalKind::kFlag: in[i] = u < 0.5 ? 0.0 : 1.0; break;
          case hal::proto::SignalKind::kCrc8: in[i] = 0; break;
        }
      }
      CanFrame f{};
      EncodeInfo ei{};
      ASSERT_EQ(c.encode_values(m, std::span<const double>(in.data(), sigs.size()), f, ei), EncodeStatus::kOk)
          << to_string(m);
      std::array<double, hal::proto::kMaxSignalsPerMessage> out{};
      DecodeInfo di{};
      ASSERT_EQ(c.decode_values(f, std::span<double>(out.data(), sigs.size()), di), DecodeStatus::kOk)
          << to_string(m);
      for (std::size_t i = 0; i < sigs.size(); ++i) {
        if (sigs[i].kind == hal::proto::SignalKind::kCrc8) {
          EXPECT_EQ(out[i], f.data[7]);
        } else if (sigs[i].kind == hal::proto::SignalKind::kValue) {
          EXPECT_LE(std::fabs(out[i] - in[i]), sigs[i].factor * 0.5000001) << to_string(m) << "." << sigs[i].name;
        } else {
          EXPECT_EQ(out[i], in[i]) << to_string(m) << "." << sigs[i].name;
        }
      }
    }
  }
}

// ---- table validation: each rule fires on a deliberately broken table ----------
using hal::proto::MessageDef;
using hal::proto::SignalKind;
using hal::proto::TableError;
using hal::proto::ValueName;

constexpr SignalDef sig(const char* n, unsigned start, unsigned len, SignalKind k = SignalKind::kValue,
                        double factor = 1, double min = 0, double max = 10, bool is_signed = false) {
  return SignalDef{n, static_cast<std::uint8_t>(start), static_cast<std::uint8_t>(len), is_signed, k, factor, 0,
                   min, max, "", "", 0, 0, ""};
}
constexpr MessageDef msg(unsigned offset, unsigned dlc, unsigned period, bool e2e, unsigned begin, unsigned count) {
  return MessageDef{"M",  static_cast<std::uint8_t>(offset), static_cast<std::uint8_t>(dlc),
                    hal::proto::Direction::kToPlanner, "X", static_cast<std::uint16_t>(period),
                    static_cast<std::uint16_t>(3 * period), e2e, static_cast<std::uint16_t>(begin),
                    static_cast<std::uint16_t>(count), ""};
}
constexpr std::array<ValueName, 1> kNoValues{{{0, "ZERO"}}};

TEST(TableValidation, RulesFire) {
  using hal::proto::validate_table;
  // The real table passes (also a static_assert).
  EXPECT_EQ(validate_table(kMessages, kSignals, kValueNames), TableError::kNone);
  // Overlap.
  constexpr std::array<SignalDef, 2> ov{{sig("A", 0, 8), sig("B", 7, 4)}};
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(0, 8, 0, false, 0, 2)}, ov, kNoValues),
            TableError::kSignalsOverlap);
  // Outside the DLC.
  constexpr std::array<SignalDef, 1> out{{sig("A", 28, 8)}};
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(0, 4, 0, false, 0, 1)}, out, kNoValues),
            TableError::kSignalOutsideFrame);
  // Range that maps onto the NA pattern (8 bits, max raw 255 = NA).
  constexpr std::array<SignalDef, 1> na{{sig("A", 0, 8, SignalKind::kValue, 1, 0, 255)}};
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(0, 8, 0, false, 0, 1)}, na, kNoValues),
            TableError::kRangeNotRepresentable);
  // Signed range onto the sign-bit NA pattern (-128).
  constexpr std::array<SignalDef, 1> sna{{sig("A", 0, 8, SignalKind::kValue, 1, -128, 127, true)}};
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(0, 8, 0, false, 0, 1)}, sna, kNoValues),
            TableError::kRangeNotRepresentable);
  // Protected message without Crc8.
  constexpr std::array<SignalDef, 1> prot{{sig("Counter", 48, 4, SignalKind::kCounter, 1, 0, 15)}};
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(0, 8, 100, true, 0, 1)}, prot, kNoValues),
            TableError::kBadProtection);
  // Counter in an unprotected message.
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(0, 8, 0, false, 0, 1)}, prot, kNoValues),
            TableError::kManagedSignalMisplaced);
  // Stale timeout not 3 periods.
  constexpr std::array<SignalDef, 1> one{{sig("A", 0, 8)}};
  MessageDef bad_period = msg(0, 8, 100, false, 0, 1);
  bad_period.stale_timeout_ms = 250;
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{bad_period}, one, kNoValues), TableError::kBadPeriod);
  // Duplicate ids.
  EXPECT_EQ(validate_table(std::array<MessageDef, 2>{msg(3, 8, 0, false, 0, 1), msg(3, 8, 0, false, 0, 1)}, one,
                           kNoValues),
            TableError::kDuplicateId);
  // Id offset outside the 64-id block.
  EXPECT_EQ(validate_table(std::array<MessageDef, 1>{msg(64, 8, 0, false, 0, 1)}, one, kNoValues),
            TableError::kIdOutsideBlock);
}

}  // namespace
