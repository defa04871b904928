#pragma once
// TelemetryMonitor: every received CAN frame goes through on_frame(); once
// per cycle update() turns what arrived into a TelemetryState, decides
// staleness and the degraded flag. Validation happens per message:
//
//  native (11-bit): DLC, CRC-8 (over id and payload), 4-bit counter: gap ->
//    lost += d - 1 and accept; d == 0 -> duplicate, dropped; a counter that
//    stays frozen makes the message stale (no accepted frame for 3 periods)
//    and is reported as frozen;
//  DroneCAN (29-bit): transfer reassembly (toggle, transfer id, transfer
//    CRC, 2 s timeout), duplicate transfers dropped;
//  J1939 (29-bit): DLC, PGN, J1939 not-available / error / reserved codes;
//  all: plausibility range per quantity (value rejected and counted),
//    "not available" -> NaN with the age of the last valid value kept.
//
// Source priority per quantity (TelemetryConfig::source_priority): the first
// source, in priority order, whose value is fresh supplies the quantity;
// fallback-grade values (J1939 AMB baro, DroneCAN ECU baro as static
// pressure) only when no normal-grade source is fresh.
//
// Time is the caller's monotonic now_ns (hal::Clock); a decreasing now_ns is
// counted (clock_regressions) and treated as the last seen time.
//
// Cost: on_frame O(1) for native, J1939 and foreign frames; DroneCAN adds an
// O(kDroneCanRxSlots) slot search and one CRC per complete transfer.
// update() O(kQuantityCount * sources * 2 + messages + ports). No heap, no
// exceptions; all memory is inside the object (21 KiB on x86-64: 8.4 KiB
// DroneCAN reassembly for 4 ports, ~8 KiB value candidates). Measured on the
// project's 2-core Xeon host (-O2, noisy): native frame ~0.3 us including the
// codec's decode, a 7-frame ICE-status transfer ~2 us, J1939 frame ~35 ns,
// foreign frame ~10 ns, update() ~0.6 us (docs/telemetry.md).
#include <array>
#include <cstddef>
#include <cstdint>

#include "engine_monitor/dronecan.hpp"
#include "engine_monitor/j1939.hpp"
#include "engine_monitor/telemetry.hpp"
#include "engine_monitor/telemetry_config.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/protocol/native.hpp"

namespace engine_monitor {

// What on_frame() did with one frame.
enum class FrameStatus : std::uint8_t {
  kAccepted,        // decoded; values offered to the state
  kPartial,         // DroneCAN frame accepted into a transfer still in progress
  kDuplicate,       // repeated counter / transfer id: dropped
  kBadDlc,          // wrong payload length for the message: dropped
  kBadCrc,          // CRC-8 (native) mismatch: dropped
  kTransferError,   // DroneCAN transfer rejected (toggle, CRC, missing frame, ...)
  kDiscarded,       // later frame of a DroneCAN transfer already rejected (counted once)
  kMalformed,       // complete message whose content cannot be decoded
  kErrorFrame,      // controller/bus error frame: counted, bus state updated
  kForeign,         // not ours (unknown id, other protocol, remote frame, filtered node)
  kBadPort,         // port index outside the configuration
  kNotConfigured,   // init() not called or the configuration was rejected
};

[[nodiscard]] constexpr const char* to_string(FrameStatus s) noexcept {
  switch (s) {
    case FrameStatus::kAccepted: return "accepted";
    case FrameStatus::kPartial: return "partial";
    case FrameStatus::kDuplicate: return "duplicate";
    case FrameStatus::kBadDlc: return "bad-dlc";
    case FrameStatus::kBadCrc: return "bad-crc";
    case FrameStatus::kTransferError: return "transfer-error";
    case FrameStatus::kDiscarded: return "discarded";
    case FrameStatus::kMalformed: return "malformed";
    case FrameStatus::kErrorFrame: return "error-frame";
    case FrameStatus::kForeign: return "foreign";
    case FrameStatus::kBadPort: return "bad-port";
    case FrameStatus::kNotConfigured: return "not-configured";
  }
  return "unknown";
}

// Per-message counters (monotonic).
struct MessageCounters {
  std::uint64_t accepted = 0;
  std::uint64_t dlc_errors = 0;
  std::uint64_t crc_errors = 0;        // native CRC-8
  std::uint64_t lost = 0;              // counter / transfer-id gaps
  std::uint64_t duplicates = 0;        // repeated counter / transfer id
  std::uint64_t transfer_errors = 0;   // DroneCAN reassembly failures for this type
  std::uint64_t decode_errors = 0;     // complete but undecodable (bad length, bad enum)
  std::uint64_t range_rejected = 0;    // values outside the plausibility range
  std::uint64_t not_available = 0;     // values reported as not available
  std::uint64_t sensor_errors = 0;     // J1939 error indicator (0xFE / 0xFExx)
  std::uint64_t stale_events = 0;      // fresh -> stale transitions
  std::uint64_t frozen_events = 0;     // stale while duplicates kept arriving
};

// Per-port counters and the bus state seen through error frames.
struct PortCounters {
  hal::BusState bus_state = hal::BusState::kErrorActive;
  std::uint64_t frames = 0;              // every frame handed to on_frame
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t error_passive_events = 0;
  std::uint64_t error_warning_events = 0;
  std::uint64_t restarted_events = 0;
  std::uint64_t recovered_implicitly = 0;  // data frame seen while bus-off: bus works again
  std::uint64_t controller_overflows = 0;  // CRTL RX/TX overflow
  std::uint64_t protocol_errors = 0;
  std::uint64_t transceiver_errors = 0;
  std::uint64_t ack_errors = 0;
  std::uint64_t tx_timeouts = 0;
  std::uint64_t lost_arbitration = 0;
  std::uint64_t bus_errors = 0;
  std::uint64_t foreign_standard = 0;    // 11-bit frames that are not ours
  std::uint64_t foreign_extended = 0;    // 29-bit frames that are not ours (incl. filtered nodes)
  std::uint64_t remote_frames = 0;
  std::uint64_t invalid_frames = 0;      // len > 8
  std::uint8_t tx_error_count = 0;       // last CNT error frame
  std::uint8_t rx_error_count = 0;
};

// Everything the heartbeat and the tests need, in one value. Totals are sums
// of monotonic counters, so they never decrease either; the masks and
// bus_state describe the present.
struct TelemetryFaultSummary {
  std::uint64_t frames = 0;
  std::uint64_t accepted = 0;
  std::uint64_t dlc_errors = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t lost = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t transfer_errors = 0;
  std::uint64_t decode_errors = 0;
  std::uint64_t range_rejected = 0;
  std::uint64_t not_available = 0;
  std::uint64_t sensor_errors = 0;
  std::uint64_t stale_events = 0;
  std::uint64_t frozen_events = 0;
  std::uint64_t foreign = 0;             // standard + extended + remote
  std::uint64_t invalid_frames = 0;      // len > 8, bad port
  std::uint64_t error_frames = 0;
  std::uint64_t bus_off_events = 0;
  std::uint64_t error_passive_events = 0;
  std::uint64_t error_warning_events = 0;
  std::uint64_t restarted_events = 0;
  std::uint64_t controller_overflows = 0;
  std::uint64_t dronecan_transfers = 0;
  std::uint64_t dronecan_malformed = 0;  // RxCounters::malformed() over all ports
  std::uint64_t dronecan_slots_exhausted = 0;
  std::uint64_t clock_regressions = 0;
  std::uint64_t degraded_entries = 0;    // times degraded() went false -> true
  std::uint32_t fresh_mask = 0;          // bit(TelemetryMessage): fresh now
  std::uint32_t stale_mask = 0;          // expected (decoder enabled) but stale or never received
  std::uint32_t frozen_mask = 0;         // stale because the sender's counter is frozen
  std::uint16_t degraded_reasons = 0;    // degraded_reason bits
  hal::BusState worst_bus_state = hal::BusState::kErrorActive;
};

class TelemetryMonitor {
 public:
  TelemetryMonitor() noexcept;

  // Validates and installs `cfg`, resets all state and counters. Until it
  // succeeds every frame is refused (kNotConfigured) and degraded() is true.
  ConfigStatus init(const TelemetryConfig& cfg) noexcept;

  // One received frame on port 0 / on `port`. now_ns: monotonic receive or
  // processing time (not the frame's kernel timestamp).
  FrameStatus on_frame(const hal::CanFrame& frame, std::uint64_t now_ns) noexcept;
  FrameStatus on_frame(std::uint8_t port, const hal::CanFrame& frame, std::uint64_t now_ns) noexcept;

  // Recomputes state(), freshness and degraded() for `now_ns`.
  void update(std::uint64_t now_ns) noexcept;

  [[nodiscard]] const TelemetryState& state() const noexcept { return state_; }
  // True when any required input (TelemetryConfig::required) is not fresh or
  // a port with an active decoder is bus-off: use the fallback limits.
  [[nodiscard]] bool degraded() const noexcept { return degraded_reasons_ != 0U; }
  [[nodiscard]] std::uint16_t degraded_reasons() const noexcept { return degraded_reasons_; }
  [[nodiscard]] std::uint32_t fresh_mask() const noexcept { return fresh_mask_; }
  [[nodiscard]] std::uint32_t stale_mask() const noexcept { return stale_mask_; }
  [[nodiscard]] bool message_fresh(TelemetryMessage m) const noexcept { return (fresh_mask_ & bit(m)) != 0U; }

  [[nodiscard]] const MessageCounters& counters(TelemetryMessage m) const noexcept {
    return messages_[to_index(m)].counters;
  }
  [[nodiscard]] const PortCounters& port(std::uint8_t p) const noexcept {
    return ports_[p < kTelemetryMaxPorts ? p : 0U];
  }
  [[nodiscard]] const dronecan::RxCounters& dronecan_counters(std::uint8_t p) const noexcept {
    return reassembly_[p < kTelemetryMaxPorts ? p : 0U].counters();
  }
  [[nodiscard]] TelemetryFaultSummary fault_summary() const noexcept;
  [[nodiscard]] const TelemetryConfig& config() const noexcept { return cfg_; }
  // Elementary steps done so far (frames, slot probes, candidates scanned):
  // lets tests bound the work of a frame flood without timing it.
  [[nodiscard]] std::uint64_t work_units() const noexcept { return work_units_; }

 private:
  // --- shared by the decoders (dronecan, j1939, native in telemetry_native.cpp)
  enum class Grade : std::uint8_t { kNormal = 0, kFallback = 1 };
  // Offers a valid value (1..4 components) of `q` from message `m`, observed
  // at `stamp_ns`; applies the plausibility range to the first
  // checked_components(q) components (out of range -> rejected, counted, false).
  bool offer(Quantity q, TelemetryMessage m, const double* values, std::size_t count, bool estimated,
             std::uint64_t stamp_ns, Grade grade = Grade::kNormal) noexcept;
  bool offer(Quantity q, TelemetryMessage m, double value, bool estimated, std::uint64_t now_ns,
             Grade grade = Grade::kNormal) noexcept {
    return offer(q, m, &value, 1U, estimated, now_ns, grade);
  }
  // The sender says "not available" for `q`: NaN from now on, age kept.
  void offer_not_available(Quantity q, TelemetryMessage m, std::uint64_t now_ns,
                           Grade grade = Grade::kNormal) noexcept;
  // Same without counting (J1939 error indicators, derived quantities).
  void mark_not_available(Quantity q, TelemetryMessage m, std::uint64_t now_ns,
                          Grade grade = Grade::kNormal) noexcept;
  // Offers `value` unless NaN (then "not available"); inf fails the range check.
  void offer_or_na(Quantity q, TelemetryMessage m, double value, bool estimated, std::uint64_t now_ns,
                   Grade grade = Grade::kNormal) noexcept;

  // Protected-message bookkeeping for the native decoder.
  enum class CounterVerdict : std::uint8_t { kAccept, kDuplicate };
  CounterVerdict check_counter(TelemetryMessage m, std::uint8_t counter, std::uint64_t now_ns) noexcept;
  void note_accepted(TelemetryMessage m, std::uint64_t now_ns) noexcept;
  MessageCounters& mutable_counters(TelemetryMessage m) noexcept { return messages_[to_index(m)].counters; }

  struct Candidate {
    std::array<double, 4> v{};
    std::uint64_t valid_ns = 0;   // last valid value
    std::uint64_t report_ns = 0;  // last report, valid or not
    std::uint64_t stale_ns = 0;   // stale timeout of the supplying message
    bool has_value = false;
    bool reported = false;
    bool last_na = false;
    bool estimated = false;
  };
  struct MessageSlot {
    bool enabled = false;          // its decoder runs on some port
    std::uint64_t period_ns = 0;
    std::uint64_t stale_ns = 0;
    bool ever = false;
    std::uint64_t last_accept_ns = 0;
    bool have_counter = false;
    std::uint8_t last_counter = 0;
    bool dup_seen = false;
    std::uint64_t last_dup_ns = 0;
    bool stale = true;
    bool frozen = false;
    MessageCounters counters{};
  };

  FrameStatus handle_error_frame(PortCounters& pc, const hal::CanFrame& f) noexcept;
  FrameStatus handle_dronecan(std::uint8_t port, const hal::CanFrame& f, std::uint64_t now_ns) noexcept;
  // A decoded DroneCAN payload: false (a decode error, counted) unless ps is
  // kOk; else the transfer ids skipped since the last one count as lost and
  // m is accepted.
  bool accept_dronecan(dronecan::PayloadStatus ps, TelemetryMessage m, const dronecan::Transfer& t,
                       std::uint64_t now_ns) noexcept;
  // accept_dronecan(), then the payload's one value offered as q (NaN: not available).
  FrameStatus offer_dronecan(dronecan::PayloadStatus ps, TelemetryMessage m, const dronecan::Transfer& t, Quantity q,
                             float value, std::uint64_t now_ns) noexcept;
  FrameStatus handle_j1939(const hal::CanFrame& f, std::uint64_t now_ns) noexcept;
  FrameStatus handle_native(const hal::CanFrame& f, std::uint64_t now_ns) noexcept;
  // DLC, CRC and counter verdict for a decoded native frame; kAccepted = use it.
  FrameStatus native_gate(TelemetryMessage m, hal::native::DecodeStatus st, const hal::native::DecodeInfo& info,
                          std::uint64_t now_ns) noexcept;
  // False (and counted) when the codec flagged signal `bit` out of its range.
  bool in_range(TelemetryMessage m, const hal::native::DecodeInfo& info, std::uint32_t bit) noexcept;
  using NativeInfo = hal::native::DecodeInfo;
  // offer_or_na(q, m, value) (not estimated) when in_range(m, info, bit).
  void offer_in_range(Quantity q, TelemetryMessage m, const NativeInfo& info, std::uint32_t bit, double value,
                      std::uint64_t now_ns) noexcept;
  // Decodes one native input message `Msg` and, when native_gate() accepts
  // it, maps it into the state by the take_native() overload of that message.
  template <typename Msg>
  FrameStatus decode_native(const hal::CanFrame& f, TelemetryMessage m, std::uint64_t now_ns) noexcept;
  void take_native(const hal::native::EngFast&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::EngTemp&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::EngAux&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::FuelState&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::AirData&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::AirSpeed&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::NavPos&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::NavAlt&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::NavVel&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::MsnGoalH&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  void take_native(const hal::native::MsnGoalV&, TelemetryMessage, const NativeInfo&, std::uint64_t) noexcept;
  // Native messages whose quantity spans two frames (NAV_POS + NAV_ALT,
  // MSN_GOAL_H + MSN_GOAL_V) are staged here and offered as one value,
  // stamped with the older part, when both parts are fresh.
  struct NavStage {
    bool pos_valid = false;
    double east_m = 0.0;
    double north_m = 0.0;
    std::uint64_t pos_ns = 0;
    bool alt_valid = false;
    double up_m = 0.0;
    std::uint64_t alt_ns = 0;
    bool nav_invalid = false;  // last NAV_ALT said NavStatus = INVALID
    bool nav_degraded = false;
  };
  struct GoalStage {
    bool h_valid = false;
    double east_m = 0.0;
    double north_m = 0.0;
    std::uint8_t h_id = 0;
    std::uint64_t h_ns = 0;
    bool v_valid = false;
    double up_m = 0.0;
    std::uint8_t v_id = 0;
    std::uint64_t v_ns = 0;
  };
  // One half of a two-frame quantity: staged (valid, stamped now_ns, true
  // returned: the caller copies its values) when its signals are in range and
  // `given` (not NA); else invalid, and q "not available" when only NA failed.
  bool stage_half(bool in_range_ok, bool given, bool& valid, std::uint64_t& stamp_ns, Quantity q, TelemetryMessage m,
                  std::uint64_t now_ns) noexcept;
  void offer_position(std::uint64_t now_ns) noexcept;
  void offer_goal(std::uint64_t now_ns) noexcept;
  [[nodiscard]] std::size_t checked_components(Quantity q) const noexcept;
  void write_state(Quantity q, const Candidate* c) noexcept;
  void map_ice_status(const dronecan::IceStatus& s, std::uint64_t now_ns) noexcept;
  // Decodes one J1939 frame of message m with `decode`: malformed (counted)
  // or accepted and mapped into the state by the take_j1939() overload of Msg.
  template <typename Msg>
  FrameStatus decode_j1939(j1939::DecodeStatus (*decode)(const hal::CanFrame&, Msg&), const hal::CanFrame& f,
                           TelemetryMessage m, std::uint64_t now_ns) noexcept;
  void take_j1939(const j1939::Eec1& e, TelemetryMessage m, std::uint64_t now_ns) noexcept;
  void take_j1939(const j1939::Et1& e, TelemetryMessage m, std::uint64_t now_ns) noexcept;
  void take_j1939(const j1939::Amb& a, TelemetryMessage m, std::uint64_t now_ns) noexcept;
  void take_j1939(const j1939::Lfe& l, TelemetryMessage m, std::uint64_t now_ns) noexcept;
  void offer_j1939(Quantity q, TelemetryMessage m, const j1939::Param& p, bool estimated, std::uint64_t now_ns,
                   Grade grade = Grade::kNormal) noexcept;
  void resolve(Quantity q, std::uint64_t now_ns) noexcept;
  std::uint64_t clamp_time(std::uint64_t now_ns) noexcept;

  bool configured_ = false;
  TelemetryConfig cfg_{};
  hal::native::Codec codec_{};
  std::array<std::uint8_t, kTelemetrySourceCount> order_{};  // candidate index by priority rank
  NavStage nav_{};
  GoalStage goal_{};
  std::uint64_t bad_port_frames_ = 0;
  TelemetryState state_{};
  std::array<std::array<std::array<Candidate, 2>, kTelemetrySourceCount>, kQuantityCount> cand_{};
  std::array<MessageSlot, kTelemetryMessageCount> messages_{};
  std::array<PortCounters, kTelemetryMaxPorts> ports_{};
  std::array<dronecan::Reassembler, kTelemetryMaxPorts> reassembly_{};
  std::uint64_t last_now_ns_ = 0;
  std::uint64_t clock_regressions_ = 0;
  std::uint64_t degraded_entries_ = 0;
  std::uint64_t work_units_ = 0;
  std::uint16_t degraded_reasons_ = degraded_reason::kNotConfigured;
  std::uint32_t fresh_mask_ = 0;
  std::uint32_t stale_mask_ = 0;
};

}  // namespace engine_monitor
