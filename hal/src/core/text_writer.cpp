// The bounded text writer: integers, hexadecimal, fixed point and "%a".
#include "hal/text_writer.hpp"

#include <array>
#include <bit>

namespace hal {
namespace {

constexpr std::string_view kDigitsUpper = "0123456789ABCDEF";
constexpr std::string_view kDigitsLower = "0123456789abcdef";

// v in base Base, at least min_digits digits (zero-padded), at most Max: the
// digits come out least significant first, so they are kept and written back
// to front. Base is a template argument so that / and % stay shifts and
// multiplications.
template <std::uint64_t Base, std::size_t Max>
TextWriter& put_digits(TextWriter& t, std::uint64_t v, unsigned min_digits, std::string_view digits) noexcept {
  std::array<char, Max> rev{};
  std::size_t n = 0;
  do {
    rev[n++] = digits[static_cast<std::size_t>(v % Base)];
    v /= Base;
  } while (v != 0U && n < rev.size());
  while (n < min_digits && n < rev.size()) {
    rev[n++] = '0';
  }
  while (n > 0U) {
    t.chr(rev[--n]);
  }
  return t;
}

}  // namespace

TextWriter& TextWriter::chr(char c) noexcept {
  if (overflow_) {
    return *this;
  }
  if (used_ < out_.size()) {
    out_[used_++] = c;
  } else {
    overflow_ = true;
  }
  return *this;
}

TextWriter& TextWriter::str(std::string_view s) noexcept {
  for (std::size_t i = 0; i < s.size() && !overflow_; ++i) {
    chr(s[i]);
  }
  return *this;
}

TextWriter& TextWriter::u64(std::uint64_t v, unsigned min_digits) noexcept {
  return put_digits<10U, kTextU64MaxChars>(*this, v, min_digits, kDigitsUpper);  // 2^64 - 1 has 20 digits
}

TextWriter& TextWriter::i64(std::int64_t v) noexcept {
  if (v >= 0) {
    return u64(static_cast<std::uint64_t>(v));
  }
  chr('-');
  // The magnitude in unsigned arithmetic is defined for INT64_MIN too.
  return u64(0U - static_cast<std::uint64_t>(v));
}

TextWriter& TextWriter::hex(std::uint64_t v, unsigned min_digits, HexCase letters) noexcept {
  return put_digits<16U, 16>(*this, v, min_digits, letters == HexCase::kUpper ? kDigitsUpper : kDigitsLower);
}

TextWriter& TextWriter::fixed(double v, unsigned decimals) noexcept {
  if (v != v) {
    return str("nan");
  }
  if (v - v != 0.0) {
    return str(v > 0.0 ? "inf" : "-inf");
  }
  if (decimals > 9U) {
    decimals = 9U;
  }
  const bool neg = v < 0.0;
  const double a = neg ? -v : v;
  if (a >= 1e15) {
    return str(neg ? "-big" : "big");
  }
  std::uint64_t scale = 1;
  for (unsigned i = 0; i < decimals; ++i) {
    scale *= 10U;
  }
  // a * scale may not fit in 64 bits: split into integer and fraction first.
  const auto ip = static_cast<std::uint64_t>(a);
  const double frac = a - static_cast<double>(ip);
  // Round half up of a non-negative value; no libm (lround) on this path.
  // NOLINTNEXTLINE(bugprone-incorrect-roundings)
  auto fp = static_cast<std::uint64_t>(frac * static_cast<double>(scale) + 0.5);
  std::uint64_t int_part = ip;
  if (fp >= scale) {  // the fraction rounded up to 1
    fp -= scale;
    ++int_part;
  }
  if (neg && (int_part != 0U || fp != 0U)) {
    chr('-');
  }
  u64(int_part);
  if (decimals > 0U) {
    chr('.');
    u64(fp, decimals);
  }
  return *this;
}

TextWriter& TextWriter::hex_double(double v) noexcept {
  const auto bits = std::bit_cast<std::uint64_t>(v);
  const bool negative = (bits >> 63U) != 0U;
  const auto biased_exp = static_cast<std::uint32_t>((bits >> 52U) & 0x7FFU);
  const std::uint64_t mantissa = bits & 0x000FFFFFFFFFFFFFULL;
  if (negative) {
    chr('-');
  }
  if (biased_exp == 0x7FFU) {
    return str(mantissa == 0U ? "inf" : "nan");
  }
  // Leading digit 1 for normal numbers, 0 for zero and subnormals (which
  // glibc prints with the fixed exponent -1022).
  const bool normal = biased_exp != 0U;
  std::int32_t exponent = 0;
  if (normal) {
    exponent = static_cast<std::int32_t>(biased_exp) - 1023;
  } else if (mantissa != 0U) {
    exponent = -1022;
  }
  str(normal ? "0x1" : "0x0");
  // 13 hex digits of mantissa with the trailing zeros dropped; no '.' when
  // none is left.
  std::uint64_t m = mantissa;
  unsigned n_digits = 13;
  while (n_digits > 0U && (m & 0xFU) == 0U) {
    m >>= 4U;
    --n_digits;
  }
  if (n_digits > 0U) {
    chr('.');
    hex(m, n_digits, HexCase::kLower);
  }
  chr('p');
  chr(exponent < 0 ? '-' : '+');
  return u64(static_cast<std::uint64_t>(exponent < 0 ? -exponent : exponent));
}

}  // namespace hal
