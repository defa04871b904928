#include "text_out.hpp"

#include <array>

#include "hal/text_writer.hpp"

namespace uavmcu {

Text& Text::str(const char* s) noexcept {
  std::size_t n = 0;
  while (s[n] != '\0') {
    ++n;
  }
  put(s, n);
  return *this;
}

Text& Text::chr(char c) noexcept {
  put(&c, 1);
  return *this;
}

// Each field is formatted whole into a scratch array that fits its longest
// text, then copied into the line (which flushes when full).
Text& Text::u64(std::uint64_t v) noexcept {
  std::array<char, hal::kTextU64MaxChars> buf{};
  const hal::TextWriter w = hal::TextWriter(buf).u64(v);
  put(buf.data(), w.size());
  return *this;
}

Text& Text::i64(std::int64_t v) noexcept {
  std::array<char, hal::kTextU64MaxChars + 1U> buf{};
  const hal::TextWriter w = hal::TextWriter(buf).i64(v);
  put(buf.data(), w.size());
  return *this;
}

Text& Text::hex_double(double v) noexcept {
  std::array<char, hal::kTextHexDoubleMaxChars> buf{};
  const hal::TextWriter w = hal::TextWriter(buf).hex_double(v);
  put(buf.data(), w.size());
  return *this;
}

Text& Text::nl() noexcept {
  put("\n", 1);
  flush();
  return *this;
}

void Text::flush() noexcept {
  if (used_ > 0U) {
    sink_.write(line_, used_);
    used_ = 0;
  }
}

void Text::put(const char* s, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    if (used_ == kLineChars) {
      flush();
    }
    line_[used_++] = s[i];
  }
}

}  // namespace uavmcu
