#pragma once
// Output helpers shared by the two harnesses (harness/ for the flight core,
// app_harness/ for the application): the check tally, the measured-region
// markers and the "key=value" fields of harness.hpp's output grammar.
// Allocation-free; nothing here runs inside a measured region.
#include <cstdint>

#include "hal/can_frame.hpp"
#include "harness.hpp"
#include "text_out.hpp"

namespace uavmcu::report {

// Tally of checks; the last line of the output reports it.
struct Checks {
  std::uint32_t run = 0;
  std::uint32_t failed = 0;
};

void check(Text& t, Checks& c, bool ok, const char* what) noexcept;
// The last line ("harness: ok|FAILED checks=<n> failed=<n>"); returns the
// harness's exit status: 0 when no check failed, else 1.
[[nodiscard]] int finish(Text& t, const Checks& c) noexcept;

// "measure <name>", then fn() between the instruction-window markers.
template <typename Fn>
void measure(Text& t, const char* name, Fn fn) noexcept {
  t.str("measure ").str(name).nl();
  mark_begin();
  fn();
  mark_end();
}

Text& kv(Text& t, const char* key, double v) noexcept;
Text& kv(Text& t, const char* key, std::uint64_t v) noexcept;
Text& kv(Text& t, const char* key, std::uint32_t v) noexcept;
Text& kb(Text& t, const char* key, bool v) noexcept;

// "<label> id=<n> len=<n> data=aa:bb:..." and a newline.
void put_frame(Text& t, const char* label, const hal::CanFrame& f) noexcept;

}  // namespace uavmcu::report
