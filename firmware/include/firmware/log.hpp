#pragma once
// Log output of the onboard application. Flight code only fills fixed
// buffers (TextBuffer, LogRecord) and hands each record to a LogSink; what a
// sink does with it (the Linux process writes a line to stderr, a test keeps
// the last records, an MCU image may drop them) is outside flight code.
//
// Rate limiting happens before formatting (LogLimiter): per event kind at
// most one record per min_interval_ns; records suppressed in between are
// counted and reported in the next record of that kind. So a fault that
// repeats every cycle (a flood, a bus-off) costs one formatted line per
// interval, and the sink never sees more than kCount records per interval.
//
// Cost: TextBuffer appends are O(characters) (hal::TextWriter); no heap, no
// libc formatting.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "firmware/config.hpp"
#include "hal/text_writer.hpp"

namespace firmware {

enum class LogLevel : std::uint8_t { kError = 0, kWarning = 1, kInfo = 2, kDebug = 3 };

// One rate-limiter slot per kind.
enum class LogEvent : std::uint8_t {
  kStartup,
  kBusState,       // controller state changes, bus-off, link down, recovery
  kTelemetry,      // fallback limits entered / left
  kLimits,         // new limits epoch
  kLimitsUnusable, // the planner cannot use this cycle's limits
  kGoal,           // new goal, goal reached
  kPlan,           // replan started / aborted
  kRoute,          // route activated
  kNoSolution,     // plan failed: holding the last route
  kRouteCheck,     // the independent checker rejected a planner route
  kRouteTransfer,  // transfer failed / resent / given up
  kRouteAck,       // ACCEPTED from the autopilot
  kRouteReject,    // any other ACK status
  kRouteRequest,   // REQ from the autopilot
  kRxBudget,       // receive budget hit
  kTx,             // periodic frame dropped or failed
  kClock,          // time went backwards
  kEngineOut,      // engine failure confirmed / rejected / restarted, glide plans
  kHold,           // escape hold entered, or none clear
  kCount
};
inline constexpr std::size_t kLogEventCount = static_cast<std::size_t>(LogEvent::kCount);

[[nodiscard]] const char* to_string(LogLevel l) noexcept;
[[nodiscard]] const char* to_string(LogEvent e) noexcept;

// Log text of a fixed capacity, formatted by hal::TextWriter (the project's
// one bounded writer): appends until full, then marks the text truncated
// (the last character becomes '~'). Never writes past the array.
class TextBuffer {
 public:
  TextBuffer& str(std::string_view s) noexcept;
  TextBuffer& chr(char c) noexcept;
  TextBuffer& u64(std::uint64_t v) noexcept;
  TextBuffer& i64(std::int64_t v) noexcept;
  // Upper-case hexadecimal, zero-padded to at least min_digits (<= 16).
  TextBuffer& hex(std::uint64_t v, unsigned min_digits = 1) noexcept;
  // Fixed-point decimal with `decimals` (0..9) digits, rounded half away
  // from zero; "nan", "inf", "-inf" for non-finite values; magnitudes of
  // 1e15 and above print as "big" (a log line, not a data channel).
  TextBuffer& fixed(double v, unsigned decimals) noexcept;
  [[nodiscard]] std::string_view view() const noexcept { return {buf_.data(), len_}; }
  [[nodiscard]] std::size_t size() const noexcept { return len_; }
  [[nodiscard]] bool truncated() const noexcept { return truncated_; }
  void clear() noexcept {
    len_ = 0;
    truncated_ = false;
  }

 private:
  template <typename Append>
  TextBuffer& append(Append&& fn) noexcept;

  std::array<char, kLogTextCapacity> buf_{};
  std::size_t len_ = 0;
  bool truncated_ = false;
};

struct LogRecord {
  std::uint64_t time_ns = 0;  // the step's now_ns (flight clock)
  LogLevel level = LogLevel::kInfo;
  LogEvent event = LogEvent::kStartup;
  std::uint32_t suppressed = 0;  // records of this kind dropped by the limiter since the last one
  TextBuffer text{};
};

class LogSink {
 public:
  // Asked before anything is formatted or rate-limited: a level the sink
  // drops costs nothing and does not use up the event's rate-limit slot.
  [[nodiscard]] virtual bool enabled(LogLevel level) const noexcept = 0;
  virtual void write(const LogRecord& record) noexcept = 0;

 protected:
  ~LogSink() = default;
};

// Per-kind rate limiter (monotonic time in, verdict out).
class LogLimiter {
 public:
  void set_min_interval_ns(std::uint64_t ns) noexcept { min_interval_ns_ = ns; }
  void reset() noexcept;
  // True when a record of `e` may be emitted now (then `suppressed` gets the
  // number dropped since the last emitted one and the slot restarts); false
  // counts one more suppressed record.
  [[nodiscard]] bool admit(LogEvent e, std::uint64_t now_ns, std::uint32_t& suppressed) noexcept;
  [[nodiscard]] std::uint64_t total_suppressed() const noexcept { return total_suppressed_; }

 private:
  struct Slot {
    bool used = false;
    std::uint64_t last_ns = 0;
    std::uint32_t suppressed = 0;
  };
  std::array<Slot, kLogEventCount> slots_{};
  std::uint64_t min_interval_ns_ = 1'000'000'000ULL;
  std::uint64_t total_suppressed_ = 0;
};

}  // namespace firmware
