#include "report.hpp"

namespace uavmcu::report {

void check(Text& t, Checks& c, bool ok, const char* what) noexcept {
  ++c.run;
  if (!ok) {
    ++c.failed;
    t.str("check FAILED: ").str(what).nl();
  }
}

int finish(Text& t, const Checks& c) noexcept {
  t.str("harness: ").str(c.failed == 0U ? "ok" : "FAILED");
  kv(t, "checks", static_cast<std::uint64_t>(c.run));
  kv(t, "failed", static_cast<std::uint64_t>(c.failed)).nl();
  return c.failed == 0U ? 0 : 1;
}

Text& kv(Text& t, const char* key, double v) noexcept { return t.str(" ").str(key).str("=").hex_double(v); }
Text& kv(Text& t, const char* key, std::uint64_t v) noexcept { return t.str(" ").str(key).str("=").u64(v); }
Text& kv(Text& t, const char* key, std::uint32_t v) noexcept { return kv(t, key, static_cast<std::uint64_t>(v)); }
Text& kb(Text& t, const char* key, bool v) noexcept { return kv(t, key, static_cast<std::uint64_t>(v ? 1U : 0U)); }

void put_frame(Text& t, const char* label, const hal::CanFrame& f) noexcept {
  static constexpr char kHex[] = "0123456789abcdef";
  t.str(label);
  kv(t, "id", static_cast<std::uint64_t>(f.id));
  kv(t, "len", static_cast<std::uint64_t>(f.len));
  t.str(" data=");
  for (std::uint8_t i = 0; i < f.len && i < hal::kCanMaxDlc; ++i) {
    t.str(i == 0 ? "" : ":").chr(kHex[f.data[i] >> 4U]).chr(kHex[f.data[i] & 0xFU]);
  }
  t.nl();
}

}  // namespace uavmcu::report
