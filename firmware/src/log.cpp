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
    case LogEvent::kHold: return "hold";
    case LogEvent::kCount: break;
  }
  return "unknown";
}

// Each append runs a writer over the array from the current length; when it
// overflows, the last character becomes '~' and the text stays closed.
template <typename Append>
TextBuffer& TextBuffer::append(Append&& fn) noexcept {
  if (truncated_) {
    return *this;
  }
  hal::TextWriter w(buf_, len_);
  fn(w);
  len_ = w.size();
  if (w.overflow()) {
    truncated_ = true;
    buf_[buf_.size() - 1U] = '~';
  }
  return *this;
}

TextBuffer& TextBuffer::chr(char c) noexcept {
  return append([c](hal::TextWriter& w) { w.chr(c); });
}

TextBuffer& TextBuffer::str(std::string_view s) noexcept {
  return append([s](hal::TextWriter& w) { w.str(s); });
}

TextBuffer& TextBuffer::u64(std::uint64_t v) noexcept {
  return append([v](hal::TextWriter& w) { w.u64(v); });
}

TextBuffer& TextBuffer::i64(std::int64_t v) noexcept {
  return append([v](hal::TextWriter& w) { w.i64(v); });
}

TextBuffer& TextBuffer::hex(std::uint64_t v, unsigned min_digits) noexcept {
  return append([v, min_digits](hal::TextWriter& w) { w.hex(v, min_digits); });
}

TextBuffer& TextBuffer::fixed(double v, unsigned decimals) noexcept {
  return append([v, decimals](hal::TextWriter& w) { w.fixed(v, decimals); });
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
