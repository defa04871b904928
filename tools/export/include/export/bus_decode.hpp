#pragma once
// Bus-log decoding for `uav-plan decode`: turns candump frames into named
// signals with units and flags what a receiver would reject or notice: bad
// CRC, wrong DLC, counter gaps and repeats, stale periods (a gap longer than
// the message's stale timeout), unknown ids, not-available and out-of-range
// values, error frames, and route transfers (HDR, ORIGIN, WP..., END) with
// their CRC-16. Host code (heap, strings).
//
// The message descriptions come either from the built-in native table
// (hal/protocol/native_table.hpp, the single source of truth) or from a DBC
// file; both give the same MessageSet, decoded by the same generic code. The
// end-to-end rules (CRC-8 over [id lo, id hi, data 0..6], 4-bit counter) are
// the protocol's (hal::native::frame_crc8, hal::native::check_counter).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "export/dbc.hpp"
#include "export/json_writer.hpp"
#include "hal/can_frame.hpp"

namespace uavexport::bus {

enum class SignalKind : std::uint8_t { kValue, kInteger, kEnum, kFlag, kCounter, kCrc8 };

struct SignalSpec {
  std::string name;
  unsigned start_bit = 0;
  unsigned length = 0;
  bool little_endian = true;
  bool is_signed = false;
  SignalKind kind = SignalKind::kValue;
  double factor = 1.0;
  double offset = 0.0;
  bool has_range = false;  // [min, max] given
  double min = 0.0;
  double max = 0.0;
  std::string unit;
  std::optional<std::uint64_t> na_bits;                      // raw bit pattern meaning "not available"
  std::vector<std::pair<std::int64_t, std::string>> values;  // value table
  DbcValueType value_type = DbcValueType::kInteger;
  int decimals = 0;  // display precision implied by factor and offset
};

struct MessageSpec {
  std::uint32_t id = 0;  // without flag bits
  bool extended = false;
  std::string name;
  unsigned dlc = 0;
  std::uint64_t stale_timeout_us = 0;  // 0 = not monitored (event message)
  bool e2e = false;                    // Counter (48|4) + Crc8 (56|8)
  std::vector<SignalSpec> signals;
};

struct MessageSet {
  std::string description;
  std::vector<MessageSpec> messages;
  // nullptr for unknown ids, error and remote frames.
  [[nodiscard]] const MessageSpec* find(const hal::CanFrame& f) const;
};

// The built-in table with the given 11-bit id base (a multiple of 0x40, at
// most 0x7C0). Throws std::invalid_argument for another base.
[[nodiscard]] MessageSet native_message_set(std::uint16_t id_base = 0x300);
// From a DBC: StaleTimeoutMs (else 3 x GenMsgCycleTime), E2EProtected (else
// Counter 48|4 + Crc8 56|8 present) and per-signal NotAvailableRaw (explicit
// BA_ only: its BA_DEF_DEF_ placeholder means "none").
[[nodiscard]] MessageSet dbc_message_set(const DbcDatabase& db);

// Problem bits of a decoded frame.
enum Problem : std::uint32_t {
  kUnknownId = 1U << 0,
  kWrongDlc = 1U << 1,
  kBadCrc = 1U << 2,
  kCounterGap = 1U << 3,
  kCounterRepeat = 1U << 4,
  kStale = 1U << 5,
  kNotAvailable = 1U << 6,
  kOutOfRange = 1U << 7,
  kErrorFrame = 1U << 8,
  kRemoteFrame = 1U << 9,
  kRouteFailed = 1U << 10,
  kTimeBackwards = 1U << 11,
};
// Problems that make the log unhealthy (exit status 1 of `decode`).
inline constexpr std::uint32_t kIntegrityProblems =
    kWrongDlc | kBadCrc | kCounterGap | kCounterRepeat | kStale | kErrorFrame | kRouteFailed;

struct DecodedSignal {
  const SignalSpec* spec = nullptr;
  std::uint64_t raw = 0;
  double value = 0.0;  // physical; NaN when not available
  bool not_available = false;
  bool out_of_range = false;
  std::string text;  // "5200 rpm", "RUNNING", "n/a"
};

struct RouteReport {
  bool complete = false;  // END seen and every check passed
  std::uint32_t route_id = 0;
  std::uint32_t waypoints = 0;
  std::uint16_t crc_computed = 0;
  std::uint16_t crc_sent = 0;
  std::string text;
};

struct DecodedFrame {
  std::uint64_t time_us = 0;
  std::string iface;
  hal::CanFrame frame{};
  const MessageSpec* msg = nullptr;
  std::vector<DecodedSignal> signals;  // empty when the frame could not be trusted (DLC, CRC)
  std::uint32_t problems = 0;
  std::vector<std::string> notes;   // one human-readable note per problem
  std::vector<RouteReport> routes;  // transfers that ended with this frame
};

// What a receiver would reject or notice in a known message's frames:
// counted for each message and, as their sums, for the whole log.
struct FrameCounters {
  std::uint64_t bad_crc = 0;
  std::uint64_t wrong_dlc = 0;
  std::uint64_t counter_gaps = 0;
  std::uint64_t frames_lost = 0;
  std::uint64_t counter_repeats = 0;
  std::uint64_t stale_periods = 0;
  std::uint64_t not_available = 0;
  std::uint64_t out_of_range = 0;
};

struct MessageStats : FrameCounters {
  std::string name;
  std::uint64_t frames = 0;
  std::uint64_t longest_gap_us = 0;
  bool stale_at_end = false;
};

struct Summary : FrameCounters {
  std::uint64_t frames = 0;
  std::uint64_t decoded = 0;  // frames of a known message that passed DLC and CRC
  std::uint64_t unknown_ids = 0;
  std::uint64_t error_frames = 0;
  std::uint64_t remote_frames = 0;
  std::uint64_t routes_complete = 0;
  std::uint64_t routes_failed = 0;
  std::uint64_t time_backwards = 0;
  std::uint64_t recorder_drops = 0;  // candump -d "DROPCOUNT:" lines: frames lost before the log
  std::uint64_t first_us = 0;
  std::uint64_t last_us = 0;
  std::vector<MessageStats> per_message;                         // MessageSet order
  std::vector<std::pair<std::uint32_t, std::uint64_t>> unknown;  // raw id (with EFF flag) -> frames, ascending

  // Frames of an id the message set does not know are not clean either: the
  // log holds traffic nobody checked (a wrong id base, a wrong DBC, a foreign
  // node on the bus).
  [[nodiscard]] bool healthy() const {
    return bad_crc == 0 && wrong_dlc == 0 && counter_gaps == 0 && counter_repeats == 0 && stale_periods == 0 &&
           error_frames == 0 && routes_failed == 0 && recorder_drops == 0 && unknown_ids == 0;
  }
  // No data frame of the log belongs to the message set: the set (a DBC, an
  // id base) does not describe this log at all.
  [[nodiscard]] bool nothing_matched() const {
    return unknown_ids > 0 && unknown_ids + error_frames + remote_frames == frames;
  }
};

class LogDecoder {
 public:
  explicit LogDecoder(const MessageSet& set);
  // Frames in log order. `time_us` is the log's timestamp.
  [[nodiscard]] DecodedFrame decode(std::uint64_t time_us, std::string_view iface, const hal::CanFrame& frame);
  // End of log: messages whose last frame is older than their timeout are
  // stale at the end (counted), an open route transfer is incomplete. Returns
  // notes for the end of the output. Call once.
  [[nodiscard]] std::vector<std::string> finish();
  // A "DROPCOUNT: ..." line of candump -d: the recorder lost frames.
  void note_recorder_drop() { ++summary_.recorder_drops; }
  [[nodiscard]] const Summary& summary() const { return summary_; }

 private:
  struct MsgState {
    bool seen = false;
    std::uint64_t last_us = 0;
    bool have_counter = false;
    std::uint8_t counter = 0;
  };
  struct Transfer {
    bool open = false;
    std::uint64_t started_us = 0;
    std::uint32_t route_id = 0;
    std::uint32_t expected = 0;
    std::uint32_t received = 0;
    bool expect_origin = false;
    bool have_origin = false;
    std::uint16_t crc = 0xFFFF;
  };
  void route_frame(DecodedFrame& out);
  void route_timeout(std::uint64_t now_us, DecodedFrame* out, std::vector<std::string>* notes);
  void fail_route(DecodedFrame* out, std::vector<std::string>* notes, const std::string& text);
  // Adds n to one counter of `st` and of the summary, which keeps their sums.
  void count(MessageStats& st, std::uint64_t FrameCounters::*counter, std::uint64_t n = 1);

  const MessageSet& set_;
  std::vector<MsgState> state_;
  Transfer xfer_;
  Summary summary_;
  bool have_time_ = false;
  std::uint64_t last_time_us_ = 0;
};

// "1700000000.000500" from microseconds.
[[nodiscard]] std::string format_time(std::uint64_t time_us);
// One line per frame: time, interface, id, name, signals, then [PROBLEM: ...] notes.
[[nodiscard]] std::string format_frame_text(const DecodedFrame& f);
[[nodiscard]] std::string format_summary_text(const Summary& s);
void write_frame_json(JsonWriter& w, const DecodedFrame& f);
void write_summary_json(JsonWriter& w, const Summary& s);

}  // namespace uavexport::bus
