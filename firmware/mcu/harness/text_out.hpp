#pragma once
// Allocation-free text output for the harnesses: the same bytes on the host
// and on the Cortex-M7, with no printf (newlib-nano stdio allocates) and no
// locale. The fields are formatted by hal::TextWriter (the project's one
// bounded writer); doubles are printed exactly, in "%a" form, so two outputs
// are equal exactly when the values are bit-identical.
#include <cstddef>
#include <cstdint>
#include <span>

namespace uavmcu {

// Where the text goes: semihosting on the target, stdout on the host.
class Sink {
 public:
  Sink() = default;
  Sink(const Sink&) = delete;
  Sink& operator=(const Sink&) = delete;
  virtual void write(const char* s, std::size_t n) noexcept = 0;

 protected:
  ~Sink() = default;
};

// Line builder over a Sink. Buffers up to kLineChars and flushes on nl() or
// when full, so a semihosting call is made per line, not per field.
class Text {
 public:
  static constexpr std::size_t kLineChars = 160;

  explicit Text(Sink& sink) noexcept : sink_(sink) {}
  Text(const Text&) = delete;
  Text& operator=(const Text&) = delete;
  ~Text() { flush(); }

  Text& str(const char* s) noexcept;
  Text& chr(char c) noexcept;
  Text& u64(std::uint64_t v) noexcept;
  Text& i64(std::int64_t v) noexcept;
  Text& hex_double(double v) noexcept;
  Text& nl() noexcept;
  void flush() noexcept;

 private:
  void put(const char* s, std::size_t n) noexcept;

  Sink& sink_;
  char line_[kLineChars]{};
  std::size_t used_ = 0;
};

}  // namespace uavmcu
