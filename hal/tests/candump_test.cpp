// candump -L lines and cansend strings: examples from can-utils' own usage
// texts and README (see docs/can-notes.md 2.1-2.5), and malformed input.
#include <gtest/gtest.h>

#include <array>
#include <string>
#include <string_view>

#include "hal/candump.hpp"

namespace {

using namespace hal::candump;
using hal::CanFrame;

CanFrame parse_ok(std::string_view s) {
  CanFrame f{};
  EXPECT_EQ(parse_frame(s, f), ParseStatus::kOk) << s;
  return f;
}

std::string fmt(const CanFrame& f) {
  std::array<char, kMaxFrameTextLen> buf{};
  std::size_t n = 0;
  EXPECT_EQ(format_frame(f, buf, n), FormatStatus::kOk);
  return std::string(buf.data(), n);
}

TEST(Cansend, UsageExamples) {
  // cansend usage text: 5A1#11.2233.44556677.88 -> 8 bytes.
  CanFrame f = parse_ok("5A1#11.2233.44556677.88");
  EXPECT_EQ(f.id, 0x5A1U);
  ASSERT_EQ(f.len, 8);
  const std::array<std::uint8_t, 8> want{0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88};
  EXPECT_EQ(f.data, want);
  f = parse_ok("123#DEADBEEF");
  EXPECT_EQ(f.len, 4);
  EXPECT_EQ(f.data[0], 0xDE);
  EXPECT_EQ(f.data[3], 0xEF);
  f = parse_ok("5AA#");
  EXPECT_EQ(f.id, 0x5AAU);
  EXPECT_EQ(f.len, 0);
  f = parse_ok("1F334455#1122334455667788");
  EXPECT_EQ(f.id, hal::kCanEffFlag | 0x1F334455U);
  EXPECT_TRUE(f.is_extended());
  EXPECT_EQ(f.len, 8);
  f = parse_ok("123#R");
  EXPECT_TRUE(f.is_remote());
  EXPECT_EQ(f.raw_id(), 0x123U);
  EXPECT_EQ(f.len, 0);
  f = parse_ok("123#R7");
  EXPECT_EQ(f.len, 7);
  f = parse_ok("00000123#");  // 8 digits = 29-bit even for a small value
  EXPECT_TRUE(f.is_extended());
  f = parse_ok("7ff#deadbeef");  // lower case accepted
  EXPECT_EQ(f.id, 0x7FFU);
  EXPECT_EQ(f.data[0], 0xDE);
  f = parse_ok("123#11.");  // cansend tolerates a trailing separator
  EXPECT_EQ(f.len, 1);
}

TEST(Cansend, ErrorFramesUseBit29) {
  // Bus-off error frame as candump logs it. python-can 4.1 misreads this as a
  // 29-bit data frame with id 0x40 (docs/can-notes.md 2.6); we must not.
  const CanFrame f = parse_ok("20000040#0000000000000000");
  EXPECT_TRUE(f.is_error());
  EXPECT_FALSE(f.is_extended());
  EXPECT_EQ(f.id & hal::kCanEffMask, hal::kCanErrBusOff);
  EXPECT_EQ(f.len, 8);
  const CanFrame p = parse_ok("20000004#0020000000000000");  // controller: TX passive
  EXPECT_EQ(p.id & hal::kCanEffMask, hal::kCanErrCrtl);
  EXPECT_EQ(p.data[1], hal::kCanErrCrtlTxPassive);
}

TEST(Cansend, MalformedFramesHaveNamedStatuses) {
  CanFrame f{};
  f.id = 0xABC;
  struct Case {
    const char* text;
    ParseStatus want;
  };
  const Case cases[] = {
      {"123DEADBEEF", ParseStatus::kNoSeparator},
      {"", ParseStatus::kNoSeparator},
      {"12#00", ParseStatus::kBadIdLength},
      {"1234#00", ParseStatus::kBadIdLength},
      {"123456789#00", ParseStatus::kBadIdLength},
      {"#00", ParseStatus::kBadIdLength},
      {"12G#00", ParseStatus::kBadIdDigit},
      {"800#00", ParseStatus::kIdOutOfRange},
      {"80000123#00", ParseStatus::kIdOutOfRange},
      {"40000123#00", ParseStatus::kIdOutOfRange},
      {"123#0", ParseStatus::kOddDataDigits},
      {"123#001", ParseStatus::kOddDataDigits},
      {"123#0.1", ParseStatus::kOddDataDigits},
      {"123#0G", ParseStatus::kBadDataDigit},
      {"123#XY", ParseStatus::kBadDataDigit},
      {"123#11..22", ParseStatus::kBadDataDigit},
      {"123#001122334455667788", ParseStatus::kTooManyDataBytes},
      {"123#R9", ParseStatus::kBadRemoteLength},
      {"123#R12", ParseStatus::kBadRemoteLength},
      {"123#Rx", ParseStatus::kBadRemoteLength},
      {"20000040#R", ParseStatus::kRemoteErrorFrame},
      {"123##1112233", ParseStatus::kFdNotSupported},
      {"123#1122334455667788_E", ParseStatus::kRawDlcNotSupported},
      {"123#11 22", ParseStatus::kBadDataDigit},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(parse_frame(c.text, f), c.want) << c.text << " -> " << to_string(parse_frame(c.text, f));
    EXPECT_EQ(f.id, 0xABCU) << "output touched on error: " << c.text;
    EXPECT_STRNE(to_string(c.want), "unknown");
  }
}

TEST(Cansend, FormatIsCanUtilsCompact) {
  EXPECT_EQ(fmt(parse_ok("5A1#11.2233.44556677.88")), "5A1#1122334455667788");
  EXPECT_EQ(fmt(parse_ok("00A#")), "00A#");
  EXPECT_EQ(fmt(parse_ok("1F334455#DEAD")), "1F334455#DEAD");
  EXPECT_EQ(fmt(parse_ok("123#R")), "123#R");
  EXPECT_EQ(fmt(parse_ok("123#R3")), "123#R3");
  EXPECT_EQ(fmt(parse_ok("20000100#0000000000000000")), "20000100#0000000000000000");
  CanFrame bad{};
  bad.id = 0x123;
  bad.len = 9;
  std::array<char, 64> buf{};
  std::size_t n = 99;
  EXPECT_EQ(format_frame(bad, buf, n), FormatStatus::kInvalidFrame);
  EXPECT_EQ(n, 0U);
  bad.len = 0;
  bad.id = 0x800;  // 11-bit frame with an id above 7FF
  EXPECT_EQ(format_frame(bad, buf, n), FormatStatus::kInvalidFrame);
  std::array<char, 10> tiny{};
  EXPECT_EQ(format_frame(parse_ok("123#1122334455"), tiny, n), FormatStatus::kBufferTooSmall);
}

TEST(CandumpLog, CanUtilsExampleLine) {
  LogRecord r{};
  ASSERT_EQ(parse_log_line("(1436509052.249713) vcan0 123#DEADBEEF", r), ParseStatus::kOk);
  EXPECT_EQ(r.time_us, 1436509052249713ULL);
  EXPECT_EQ(r.interface_name(), "vcan0");
  EXPECT_EQ(r.frame.id, 0x123U);
  EXPECT_EQ(r.frame.len, 4);
  EXPECT_EQ(r.direction, 0);
}

TEST(CandumpLog, ToleratedVariants) {
  LogRecord r{};
  // candump right-aligns interface names; -x appends R/T; files may have CRLF.
  ASSERT_EQ(parse_log_line("(0000000001.000500)  can0 310#80A20A0F9B02030A R\r\n", r), ParseStatus::kOk);
  EXPECT_EQ(r.time_us, 1000500ULL);
  EXPECT_EQ(r.interface_name(), "can0");
  EXPECT_EQ(r.direction, 'R');
  EXPECT_EQ(r.frame.len, 8);
  ASSERT_EQ(parse_log_line("(1700000002.000000) can1 0CF00400#FFB9B980A2FFFFFF T", r), ParseStatus::kOk);
  EXPECT_EQ(r.direction, 'T');
  EXPECT_EQ(r.frame.id, hal::kCanEffFlag | 0x0CF00400U);
  ASSERT_EQ(parse_log_line("\t(1.000000)\tvcan0\t20000040#0000000000000000", r), ParseStatus::kOk);
  EXPECT_TRUE(r.frame.is_error());
  ASSERT_EQ(parse_log_line("(1.123456) a23456789012345 123#", r), ParseStatus::kOk);  // 15-char name
  EXPECT_EQ(r.iface_len, 15);
  EXPECT_EQ(parse_log_line("", r), ParseStatus::kBlank);
  EXPECT_EQ(parse_log_line("   \r\n", r), ParseStatus::kBlank);
  EXPECT_EQ(parse_log_line("# hand-written fixture comment", r), ParseStatus::kComment);
  EXPECT_TRUE(is_skip(ParseStatus::kComment));
  EXPECT_FALSE(is_skip(ParseStatus::kNoTimestamp));
}

TEST(CandumpLog, MalformedLinesHaveNamedStatuses) {
  struct Case {
    const char* line;
    ParseStatus want;
  };
  const Case cases[] = {
      {"DROPCOUNT: dropped 3 CAN frames on 'vcan0' socket (total drops 3)", ParseStatus::kNoTimestamp},
      {"1436509052.249713 vcan0 123#00", ParseStatus::kNoTimestamp},
      {"() vcan0 123#00", ParseStatus::kBadTimestamp},
      {"(1436509052) vcan0 123#00", ParseStatus::kBadTimestamp},
      {"(1436509052.249713 vcan0 123#00", ParseStatus::kBadTimestamp},
      {"(14365x9052.249713) vcan0 123#00", ParseStatus::kBadTimestamp},
      {"(1436509052.249713)vcan0 123#00", ParseStatus::kBadTimestamp},
      {"(1436509052.2497) vcan0 123#00", ParseStatus::kTimestampNotSixDecimals},
      {"(1436509052.249713000) vcan0 123#00", ParseStatus::kTimestampNotSixDecimals},
      {"(99999999999999999999.000000) vcan0 123#00", ParseStatus::kTimestampOverflow},
      {"(1436509052.249713)", ParseStatus::kNoInterface},
      {"(1436509052.249713)   ", ParseStatus::kNoInterface},
      {"(1436509052.249713) vcan0", ParseStatus::kNoFrame},
      {"(1436509052.249713) a234567890123456 123#00", ParseStatus::kInterfaceTooLong},
      {"(1436509052.249713) vcan0 123#0", ParseStatus::kOddDataDigits},
      {"(1436509052.249713) vcan0 123##1", ParseStatus::kFdNotSupported},
      {"(1436509052.249713) vcan0 123#00 X", ParseStatus::kTrailingGarbage},
      {"(1436509052.249713) vcan0 123#00 R T", ParseStatus::kTrailingGarbage},
      {"(1436509052.249713) vcan0 123#00 RX", ParseStatus::kTrailingGarbage},
  };
  for (const Case& c : cases) {
    LogRecord r{};
    r.time_us = 77;
    EXPECT_EQ(parse_log_line(c.line, r), c.want) << c.line << " -> " << to_string(parse_log_line(c.line, r));
    EXPECT_EQ(r.time_us, 77U) << "output touched on error: " << c.line;
  }
}

TEST(CandumpLog, FormatSixDecimalsTenDigitSeconds) {
  std::array<char, kMaxLogLineLen> buf{};
  std::size_t n = 0;
  CanFrame f{};
  ASSERT_EQ(parse_frame("310#80A20A0F9B02030A", f), ParseStatus::kOk);
  ASSERT_EQ(format_log_line(1000500ULL, "vcan0", f, buf, n), FormatStatus::kOk);
  EXPECT_EQ(std::string(buf.data(), n), "(0000000001.000500) vcan0 310#80A20A0F9B02030A");
  ASSERT_EQ(format_log_line(1436509052249713ULL, "can0", f, buf, n), FormatStatus::kOk);
  EXPECT_EQ(std::string(buf.data(), n), "(1436509052.249713) can0 310#80A20A0F9B02030A");
  ASSERT_EQ(format_log_line(0, "vcan0", f, buf, n), FormatStatus::kOk);
  EXPECT_EQ(std::string(buf.data(), n).substr(0, 20), "(0000000000.000000) ");
  // Longest line fits the declared maximum.
  CanFrame big{};
  ASSERT_EQ(parse_frame("1FFFFFFF#FFFFFFFFFFFFFFFF", big), ParseStatus::kOk);
  ASSERT_EQ(format_log_line(~0ULL, "a23456789012345", big, buf, n), FormatStatus::kOk);
  EXPECT_LE(n, kMaxLogLineLen);
  EXPECT_EQ(format_log_line(1, "", f, buf, n), FormatStatus::kInvalidInterface);
  EXPECT_EQ(format_log_line(1, "a234567890123456", f, buf, n), FormatStatus::kInvalidInterface);
  EXPECT_EQ(format_log_line(1, "vc an0", f, buf, n), FormatStatus::kInvalidInterface);
  std::array<char, 20> tiny{};
  EXPECT_EQ(format_log_line(1, "vcan0", f, tiny, n), FormatStatus::kBufferTooSmall);
}

TEST(CandumpLog, FormatParseRoundTrip) {
  const char* frames[] = {"000#", "7FF#00", "123#R", "123#R8", "1ABCDEF0#0102", "20000040#0000000000000000",
                          "33F#2A0000810A0A0C68"};
  std::uint64_t t = 1700000000000000ULL;
  for (const char* s : frames) {
    CanFrame f{};
    ASSERT_EQ(parse_frame(s, f), ParseStatus::kOk) << s;
    std::array<char, kMaxLogLineLen> buf{};
    std::size_t n = 0;
    ASSERT_EQ(format_log_line(t, "vcan0", f, buf, n), FormatStatus::kOk);
    LogRecord r{};
    ASSERT_EQ(parse_log_line(std::string_view(buf.data(), n), r), ParseStatus::kOk) << s;
    EXPECT_TRUE(hal::same_content(r.frame, f)) << s;
    EXPECT_EQ(r.time_us, t);
    t += 123457;
  }
}

// Arbitrary garbage never crashes and never reports kOk for non-frames
// (deterministic byte mutations of a good line).
TEST(CandumpLog, MutatedLinesNeverCrash) {
  const std::string good = "(1436509052.249713) vcan0 123#DEADBEEF";
  std::uint32_t s = 12345;
  int ok = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string line = good;
    for (int k = 0; k < 3; ++k) {
      s = s * 1103515245U + 12345U;
      const std::size_t pos = (s >> 8) % line.size();
      s = s * 1103515245U + 12345U;
      line[pos] = static_cast<char>((s >> 16) & 0xFF);
    }
    s = s * 1103515245U + 12345U;
    line.resize((s >> 8) % (line.size() + 1));
    LogRecord r{};
    if (parse_log_line(line, r) == ParseStatus::kOk) {
      ++ok;
      EXPECT_LE(r.frame.len, 8);
      EXPECT_LE(r.iface_len, 15);
    }
  }
  EXPECT_GT(ok, 0);  // some mutations stay valid (e.g. a changed hex digit)
}

}  // namespace
