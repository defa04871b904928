// hal::TextWriter, the one bounded text writer. Independent expectations:
// glibc's printf for the same values ("%a", "%" PRIu64, "%.*f", "%0*" PRIX64)
// over special values, boundaries and a large pseudo-random sample; strtod()
// of the "%a" text must give back the exact bits; and a buffer too small
// never takes a byte past its end.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "hal/text_writer.hpp"

namespace {

using hal::TextWriter;

std::string ours_hex_double(double v) {
  std::array<char, hal::kTextHexDoubleMaxChars> buf{};
  const TextWriter w = TextWriter(buf).hex_double(v);
  EXPECT_FALSE(w.overflow());
  return std::string(w.view());
}

std::string glibc(const char* fmt, double v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

void expect_hex_double_matches_glibc(double v) {
  const std::string s = ours_hex_double(v);
  ASSERT_EQ(s, glibc("%a", v)) << "bits 0x" << std::hex << std::bit_cast<std::uint64_t>(v);
  if (v == v) {  // not NaN: the text reads back to the same bits
    EXPECT_EQ(std::bit_cast<std::uint64_t>(std::strtod(s.c_str(), nullptr)), std::bit_cast<std::uint64_t>(v)) << s;
  }
}

std::uint64_t next(std::uint64_t& x) {  // xorshift64*: any fixed seed will do
  x ^= x >> 12U;
  x ^= x << 25U;
  x ^= x >> 27U;
  return x * 0x2545F4914F6CDD1DULL;
}

TEST(TextWriter, HexDoubleSpecialValuesMatchGlibc) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (double v : {0.0, -0.0, 1.0, -1.0, 0.5, 3.0, 0.1, -2.5e-300, 1e300, kInf, -kInf,
                   std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                   std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min(),
                   std::numeric_limits<double>::min() / 3.0, std::numeric_limits<double>::epsilon(),
                   8941.0, 2000.0, 1.0 + std::numeric_limits<double>::epsilon()}) {
    expect_hex_double_matches_glibc(v);
  }
}

TEST(TextWriter, HexDoubleRandomBitPatternsMatchGlibc) {
  std::uint64_t x = 0x9E3779B97F4A7C15ULL;
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t bits = next(x);
    expect_hex_double_matches_glibc(std::bit_cast<double>(bits));
    // Every exponent with short mantissas (trailing-zero trimming), and subnormals.
    expect_hex_double_matches_glibc(std::bit_cast<double>(bits & 0xFFF0000000000000ULL));
    expect_hex_double_matches_glibc(std::bit_cast<double>(bits & 0x800FFFFFFFFFFFFFULL));
  }
}

TEST(TextWriter, DecimalAndHexMatchPrintf) {
  std::uint64_t x = 12345;
  for (int i = 0; i < 20000; ++i) {
    const std::uint64_t v = next(x) >> (static_cast<unsigned>(i) % 64U);
    const unsigned width = static_cast<unsigned>(i) % 21U;
    std::array<char, 32> buf{};
    char ref[64];
    std::snprintf(ref, sizeof ref, "%0*" PRIu64, static_cast<int>(width), v);
    EXPECT_EQ(TextWriter(buf).u64(v, width).view(), std::string(ref));
    std::snprintf(ref, sizeof ref, "%0*" PRIX64, static_cast<int>(width % 17U), v);
    EXPECT_EQ(TextWriter(buf).hex(v, width % 17U).view(), std::string(ref));
    std::snprintf(ref, sizeof ref, "%0*" PRIx64, static_cast<int>(width % 17U), v);
    EXPECT_EQ(TextWriter(buf).hex(v, width % 17U, hal::HexCase::kLower).view(), std::string(ref));
    const auto s = static_cast<std::int64_t>(v);
    std::snprintf(ref, sizeof ref, "%" PRId64, s);
    EXPECT_EQ(TextWriter(buf).i64(s).view(), std::string(ref));
  }
  for (std::int64_t v : {std::numeric_limits<std::int64_t>::min(), std::int64_t{-1}, std::int64_t{0},
                         std::numeric_limits<std::int64_t>::max()}) {
    std::array<char, 21> buf{};  // the longest: 20 characters
    char ref[32];
    std::snprintf(ref, sizeof ref, "%" PRId64, v);
    EXPECT_EQ(TextWriter(buf).i64(v).view(), std::string(ref));
  }
}

TEST(TextWriter, FixedPointMatchesPrintfAwayFromTies) {
  // printf rounds the exact binary value to nearest; the writer rounds its
  // split fraction half up. They agree except within a few ulps of a tie,
  // so values that close to one are skipped (checked by hand below).
  std::uint64_t x = 777;
  int compared = 0;
  for (int i = 0; i < 50000; ++i) {
    const double mag = static_cast<double>(next(x) % 1000000000000ULL) / 1e3;  // up to 1e9
    const double v = (i % 2 == 0) ? mag : -mag;
    const unsigned decimals = static_cast<unsigned>(i) % 10U;
    double scale = 1.0;
    for (unsigned k = 0; k < decimals; ++k) {
      scale *= 10.0;
    }
    const double whole = static_cast<double>(static_cast<std::uint64_t>(mag));
    const double digits = (mag - whole) * scale;  // the printed fraction digits, and what is below them
    const double below = digits - static_cast<double>(static_cast<std::uint64_t>(digits));
    if (below > 0.5 - 1e-6 && below < 0.5 + 1e-6) {
      continue;
    }
    std::array<char, 40> buf{};
    char fmt[16];
    std::snprintf(fmt, sizeof fmt, "%%.%uf", decimals);
    std::string ref = glibc(fmt, v);
    if (ref.find_first_not_of("-0.") == std::string::npos) {
      ref = ref.substr(ref[0] == '-' ? 1U : 0U);  // the writer prints no "-0"
    }
    EXPECT_EQ(TextWriter(buf).fixed(v, decimals).view(), ref) << v << " " << decimals;
    ++compared;
  }
  EXPECT_GT(compared, 40000);
  std::array<char, 16> buf{};
  EXPECT_EQ(TextWriter(buf).fixed(2.5, 0).view(), "3");  // half away from zero
  EXPECT_EQ(TextWriter(buf).fixed(-2.5, 0).view(), "-3");
  EXPECT_EQ(TextWriter(buf).fixed(0.9999999, 3).view(), "1.000");
  EXPECT_EQ(TextWriter(buf).fixed(-0.0001, 2).view(), "0.00");
  EXPECT_EQ(TextWriter(buf).fixed(1.25, 12).view(), "1.250000000");  // clamped to 9
  EXPECT_EQ(TextWriter(buf).fixed(2e15, 1).view(), "big");
  EXPECT_EQ(TextWriter(buf).fixed(-std::numeric_limits<double>::infinity(), 1).view(), "-inf");
  EXPECT_EQ(TextWriter(buf).fixed(std::numeric_limits<double>::quiet_NaN(), 1).view(), "nan");
}

TEST(TextWriter, NeverWritesPastTheBufferAndFlagsTheOverflow) {
  // A guard byte after the span: the writer must leave it alone whatever it is asked.
  std::array<char, 9> raw{};
  raw.fill('#');
  const std::span<char> out(raw.data(), 8);
  TextWriter w(out);
  w.str("route ").u64(123456).hex_double(-1e-300).fixed(3.5, 4);
  EXPECT_TRUE(w.overflow());
  EXPECT_EQ(w.size(), 8U);
  EXPECT_EQ(w.view(), "route 12");
  EXPECT_EQ(raw[8], '#');
  w.chr('x');  // closed: nothing more is taken
  EXPECT_EQ(w.view(), "route 12");

  std::array<char, 3> three{};
  EXPECT_TRUE(TextWriter(three).hex_double(1.0).overflow());  // "0x1p+0" needs 6
  const std::span<char> none;
  EXPECT_TRUE(TextWriter(none).chr('a').overflow());
  EXPECT_FALSE(TextWriter(none).str("").overflow());
}

TEST(TextWriter, ResumesAfterTextAlreadyInTheBuffer) {
  std::array<char, 12> buf{};
  const TextWriter first = TextWriter(buf).str("id=");
  const TextWriter second = TextWriter(buf, first.size()).hex(0x1FU, 3);
  EXPECT_EQ(second.view(), "id=01F");
  EXPECT_EQ(TextWriter(buf, 99).size(), buf.size());  // a used count past the end is clamped
}

}  // namespace
