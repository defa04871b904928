#pragma once
// The application's one log channel, shared by its units: a LogSink (may be
// null), the per-kind LogLimiter and the record being formatted.
//
//   if (log.begin(LogLevel::kInfo, LogEvent::kPlan, now_ns)) {
//     log.text().str("replan ...");
//     log.commit();
//   }
// begin() asks the sink first (a dropped level costs nothing), then the
// limiter; only then is the record cleared for formatting. O(1), no heap.
#include <cstdint>

#include "firmware/log.hpp"

namespace firmware {

class Logger {
 public:
  // Sets the sink and restarts the limiter with `min_interval_ns` per kind.
  void configure(LogSink* sink, std::uint64_t min_interval_ns) noexcept {
    sink_ = sink;
    limiter_.reset();
    limiter_.set_min_interval_ns(min_interval_ns);
  }
  [[nodiscard]] bool begin(LogLevel level, LogEvent event, std::uint64_t now_ns) noexcept {
    if (sink_ == nullptr || !sink_->enabled(level)) {
      return false;
    }
    std::uint32_t suppressed = 0;
    if (!limiter_.admit(event, now_ns, suppressed)) {
      return false;
    }
    record_.time_ns = now_ns;
    record_.level = level;
    record_.event = event;
    record_.suppressed = suppressed;
    record_.text.clear();
    return true;
  }
  [[nodiscard]] TextBuffer& text() noexcept { return record_.text; }
  void commit() noexcept {
    if (sink_ != nullptr) {
      sink_->write(record_);
    }
  }
  [[nodiscard]] std::uint64_t total_suppressed() const noexcept { return limiter_.total_suppressed(); }

 private:
  LogSink* sink_ = nullptr;
  LogLimiter limiter_{};
  LogRecord record_{};
};

}  // namespace firmware
