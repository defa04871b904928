// Fixed-buffer log text and the per-event rate limiter.
#include "firmware/log.hpp"

namespace firmware {

const char* to_string(LogLevel l) noexcept {
  switch (l) {
    case LogLevel::kError: return "error";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kInfo: return "info";
    case LogLevel::kDebug: return "debug";
  }
  return "unknown";
}

const char* to_string(LogEvent e) noexcept {
  switch (e) {
    case LogEvent::kStartup: return "startup";
    case LogEvent::kBusState: return "bus";
    case LogEvent::kTelemetry: return "telemetry";
    case LogEvent::kLimits: return "limits";
    case LogEvent::kLimitsUnusable: return "limits-unusable";
    case LogEvent::kGoal: return "goal";
    case LogEvent::kPlan: return "plan";
    case LogEvent::kRoute: return "route";
    case LogEvent::kNoSolution: return "no-solution";
    case LogEvent::kRouteCheck: return "route-check";
    case LogEvent::kRouteTransfer: return "route-tx";
    case LogEvent::kRouteAck: return "route-ack";
    case LogEvent::kRouteReject: return "route-reject";
    case LogEvent::kRouteRequest: return "route-req";
    case LogEvent::kRxBudget: return "rx-budget";
    case LogEvent::kTx: return "tx";
    case LogEvent::kClock: return "clock";
    case LogEvent::kEngineOut: return "engine_out";
    case LogEvent::kCount: break;
  }
  return "unknown";
}

TextBuffer& TextBuffer::chr(char c) noexcept {
  if (truncated_) {
    return *this;
  }
  if (len_ < buf_.size()) {
    buf_[len_++] = c;
  } else {
    truncated_ = true;
    buf_[buf_.size() - 1U] = '~';
  }
  return *this;
}

TextBuffer& TextBuffer::str(std::string_view s) noexcept {
  for (std::size_t i = 0; i < s.size() && !truncated_; ++i) {
    chr(s[i]);
  }
  return *this;
}

TextBuffer& TextBuffer::u64(std::uint64_t v) noexcept {
  std::array<char, 20> digits{};  // 2^64 has 20 decimal digits
  std::size_t n = 0;
  do {
    digits[n++] = static_cast<char>('0' + static_cast<int>(v % 10U));
    v /= 10U;
  } while (v != 0U && n < digits.size());
  while (n > 0U) {
    chr(digits[--n]);
  }
  return *this;
}

TextBuffer& TextBuffer::i64(std::int64_t v) noexcept {
  if (v < 0) {
    chr('-');
    // -(v + 1) + 1 avoids overflow at INT64_MIN.
    return u64(static_cast<std::uint64_t>(-(v + 1)) + 1U);
  }
  return u64(static_cast<std::uint64_t>(v));
}

TextBuffer& TextBuffer::hex(std::uint64_t v, unsigned min_digits) noexcept {
  std::array<char, 16> digits{};
  std::size_t n = 0;
  do {
    const auto d = static_cast<unsigned>(v & 0xFU);
    digits[n++] = static_cast<char>(d < 10U ? '0' + static_cast<int>(d) : 'A' + static_cast<int>(d - 10U));
    v >>= 4U;
  } while (v != 0U && n < digits.size());
  while (n < min_digits && n < digits.size()) {
    digits[n++] = '0';
  }
  while (n > 0U) {
    chr(digits[--n]);
  }
  return *this;
}

TextBuffer& TextBuffer::fixed(double v, unsigned decimals) noexcept {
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
  // a * scale < 1e24 does not fit; split into integer and fraction first.
  const auto ip = static_cast<std::uint64_t>(a);
  const double frac = a - static_cast<double>(ip);
  // Round half up of a non-negative value; no libm (lround) in the log path.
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
    std::uint64_t div = scale / 10U;
    for (unsigned i = 0; i < decimals; ++i) {
      chr(static_cast<char>('0' + static_cast<int>((fp / div) % 10U)));
      div = div > 1U ? div / 10U : 1U;
    }
  }
  return *this;
}

void LogLimiter::reset() noexcept {
  slots_ = {};
  total_suppressed_ = 0;
}

bool LogLimiter::admit(LogEvent e, std::uint64_t now_ns, std::uint32_t& suppressed) noexcept {
  const auto i = static_cast<std::size_t>(e);
  if (i >= slots_.size()) {
    suppressed = 0;
    return false;
  }
  Slot& s = slots_[i];
  if (!s.used || now_ns < s.last_ns || now_ns - s.last_ns >= min_interval_ns_) {
    suppressed = s.suppressed;
    s.used = true;
    s.last_ns = now_ns;
    s.suppressed = 0;
    return true;
  }
  if (s.suppressed < 0xFFFFFFFFU) {
    ++s.suppressed;
  }
  ++total_suppressed_;
  suppressed = 0;
  return false;
}

}  // namespace firmware
