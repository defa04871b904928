#pragma once
// The project's one bounded text writer (flight code): the log text
// (firmware::TextBuffer), the candump formats (hal::candump) and the MCU
// harness output (uavmcu::Text) all format through it. No heap, no libc
// formatting, no locale, so host and Cortex-M7 print the same bytes.
//
// It appends to a caller's buffer until a character does not fit; from then
// on it drops everything and overflow() is true, so a caller sees either the
// whole text or a flag, never a write past the buffer.
//
// Cost: every call is O(characters written); fixed() and hex_double() take a
// constant ~30 digit steps. Nothing loops on the value's magnitude.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace hal {

// Longest outputs: "18446744073709551615" (20), "-9223372036854775808" (20),
// "-0x1.fffffffffffffp+1023" (24).
inline constexpr std::size_t kTextU64MaxChars = 20;
inline constexpr std::size_t kTextHexDoubleMaxChars = 24;

enum class HexCase : std::uint8_t { kUpper, kLower };

class TextWriter {
 public:
  // `used` characters of `out` are already text; appends go after them.
  explicit TextWriter(std::span<char> out, std::size_t used = 0) noexcept
      : out_(out), used_(used <= out.size() ? used : out.size()) {}

  TextWriter& chr(char c) noexcept;
  TextWriter& str(std::string_view s) noexcept;
  // Decimal, zero-padded to at least min_digits (at most 20).
  TextWriter& u64(std::uint64_t v, unsigned min_digits = 1) noexcept;
  TextWriter& i64(std::int64_t v) noexcept;
  // Hexadecimal without prefix, zero-padded to at least min_digits (at most 16).
  TextWriter& hex(std::uint64_t v, unsigned min_digits = 1, HexCase letters = HexCase::kUpper) noexcept;
  // Fixed-point decimal with `decimals` (0..9, larger is clamped) digits,
  // rounded half away from zero; "nan", "inf", "-inf" for non-finite values;
  // magnitudes of 1e15 and above print as "big" / "-big" (log text, not a
  // data channel).
  TextWriter& fixed(double v, unsigned decimals) noexcept;
  // The exact value as C99 hexadecimal floating point in glibc's "%a"
  // spelling (0x1.8p+1, -0x0p+0, 0x0.0000000000001p-1022, inf, nan): two
  // texts are equal exactly when the doubles are bit-identical.
  TextWriter& hex_double(double v) noexcept;

  [[nodiscard]] std::size_t size() const noexcept { return used_; }
  [[nodiscard]] bool overflow() const noexcept { return overflow_; }
  [[nodiscard]] std::string_view view() const noexcept { return {out_.data(), used_}; }

 private:
  std::span<char> out_;
  std::size_t used_;
  bool overflow_ = false;
};

}  // namespace hal
