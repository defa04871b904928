#pragma once
// Route transfer over the native profile (shared by the firmware = sender and
// the simulated autopilot = receiver). Flight code: fixed capacity, no heap.
//
// Frame sequence of one transfer (never interleaved with another route):
//   PLN_ROUTE_HDR, [PLN_ROUTE_ORIGIN iff CoordFrame = ENU_FROM_ORIGIN],
//   PLN_ROUTE_WP index 0 .. N-1, PLN_ROUTE_END.
// RouteCrc16 (in END) = CRC-16/CCITT-FALSE over the 8 data bytes of HDR,
// ORIGIN (if sent) and every WP, in transmission order. The same route
// content (including route id) always gives the same frames and CRC, so a
// periodic re-broadcast is idempotent for the receiver.
//
// Receiver rules (RouteAssembler): a HDR (re)starts the assembly and a
// 1000 ms timer; the next frame must be exactly the expected one (ORIGIN, WP
// index k, END); anything else aborts with SEQUENCE_ERROR; END must repeat the
// header's id and count and match the CRC; the assembly times out after
// 1000 ms with INCOMPLETE_TIMEOUT. Every outcome is counted.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/config.hpp"
#include "hal/protocol/native.hpp"

namespace hal::native {

inline constexpr std::size_t kMaxWireRouteWaypoints = config::kMaxWireRouteWaypoints;  // wire-format maximum
inline constexpr std::size_t kMaxRouteFrames = kMaxWireRouteWaypoints + 3U;  // HDR + ORIGIN + WPs + END
inline constexpr std::uint64_t kRouteTransferTimeoutNs = 1000ULL * kNsPerMs;
inline constexpr std::uint8_t kRouteIdLatest = 0xFFU;  // in ROUTE_REQ only; never a route's id
inline constexpr double kRoutePlanTimeMaxS = 40.0;     // PlanTime saturates here (informational field)

struct RouteWaypoint {
  double east_m = 0.0;
  double north_m = 0.0;
  double up_m = 0.0;
};

// Everything in the header except the waypoint count, which comes from the span.
struct RouteDescription {
  std::uint8_t route_id = 0;  // 0..254
  std::uint8_t limits_epoch = 0;  // 0..15
  ReplanReason replan_reason = ReplanReason::kStartOfFlight;
  double route_length_m = 0.0;
  double plan_time_s = 0.0;  // clamped to 0..40 s
  CoordFrame coord_frame = CoordFrame::kScenarioLocal;
  PlnRouteOrigin origin{};  // used iff coord_frame == kEnuFromOrigin
  bool emergency = false;   // PLN_ROUTE_HDR.EmergencyRoute (engine-out glide route)
};

enum class RouteEncodeStatus : std::uint8_t {
  kOk,
  kNoWaypoints,
  kTooManyWaypoints,
  kInvalidRouteId,     // 255 is reserved
  kInvalidEpoch,       // > 15
  kInvalidLength,      // route length NaN, negative or above the signal range
  kInvalidOrigin,      // NaN or outside +-90 / +-180 deg
  kWaypointNotFinite,
  kWaypointOutOfRange,  // outside the WP signal range: never clamp a waypoint
  kEncoderError,        // table/codec rejected a value (should not happen)
};
[[nodiscard]] const char* to_string(RouteEncodeStatus s) noexcept;

// The encoded transfer: frames in transmission order plus its CRC.
struct RouteFrames {
  std::array<CanFrame, kMaxRouteFrames> frames{};
  std::size_t count = 0;
  std::uint16_t crc16 = 0;
  std::uint8_t route_id = 0;
  std::uint8_t num_waypoints = 0;
};

// Encodes a route. Cost: O(N) frames, each O(signals) + 8 CRC-16 byte steps.
// On any error `out` is left with count = 0.
[[nodiscard]] RouteEncodeStatus encode_route(const Codec& codec, const RouteDescription& desc,
                                             std::span<const RouteWaypoint> waypoints, RouteFrames& out) noexcept;

// CRC-16 contribution of one route frame (HDR, ORIGIN or WP data bytes).
[[nodiscard]] std::uint16_t route_crc_step(std::uint16_t crc, const CanFrame& f) noexcept;

// ---- sender: paced transmission with retry and backoff ------------------------------
struct RouteTxConfig {
  std::uint16_t frames_per_pump = 16;  // at most this many sends per pump() call (pacing)
  std::uint64_t backoff_initial_ns = 1ULL * kNsPerMs;  // first wait after kRetryLater
  std::uint64_t backoff_max_ns = 16ULL * kNsPerMs;     // doubling stops here
  std::uint8_t max_retries_per_frame = 6;              // then the transfer is abandoned
};
enum class RouteTxState : std::uint8_t { kIdle, kSending, kBackoff, kDone, kFailed };
struct RouteTxCounters {
  std::uint64_t transfers_started = 0;
  std::uint64_t transfers_completed = 0;
  std::uint64_t transfers_failed = 0;      // retries exhausted or port kFailed
  std::uint64_t transfers_superseded = 0;  // start() while a transfer was still running
  std::uint64_t frames_sent = 0;
  std::uint64_t retries = 0;
};

class RouteTransmitter {
 public:
  RouteTransmitter() noexcept = default;
  explicit RouteTransmitter(const RouteTxConfig& cfg) noexcept : cfg_(cfg) {}

  // Copies the frames (the caller may reuse its buffer at once). Starting a
  // new transfer abandons a running one (counted as superseded).
  void start(const RouteFrames& frames) noexcept;
  // Sends what pacing and backoff allow at `now_ns`. Never blocks. Cost:
  // at most frames_per_pump port sends.
  RouteTxState pump(CanPort& port, std::uint64_t now_ns) noexcept;
  [[nodiscard]] RouteTxState state() const noexcept { return state_; }
  [[nodiscard]] bool busy() const noexcept { return state_ == RouteTxState::kSending || state_ == RouteTxState::kBackoff; }
  [[nodiscard]] std::size_t next_frame() const noexcept { return next_; }
  [[nodiscard]] const RouteTxCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] std::uint8_t route_id() const noexcept { return frames_.route_id; }

 private:
  RouteTxConfig cfg_{};
  RouteFrames frames_{};
  std::size_t next_ = 0;
  std::uint8_t retries_this_frame_ = 0;
  std::uint64_t resume_at_ns_ = 0;
  RouteTxState state_ = RouteTxState::kIdle;
  RouteTxCounters counters_{};
};

// Periodic latest-value data: on kRetryLater drop the frame and count it on
// the port (fresh data follows next period). Returns the port's answer.
inline TxStatus send_latest_value(CanPort& port, const CanFrame& f) noexcept {
  const TxStatus s = port.send(f);
  if (s == TxStatus::kRetryLater) {
    port.note_tx_dropped();
  }
  return s;
}

// ---- receiver: assembler state machine ---------------------------------------------
enum class RouteRxEvent : std::uint8_t {
  kNotRouteFrame,  // not HDR/ORIGIN/WP/END of this codec's block: ignored
  kOrphan,         // ORIGIN/WP/END while no transfer is open: ignored, counted
  kBadFrame,       // route frame that failed to decode while no transfer was open: counted
  kStarted,        // HDR accepted, assembly open
  kProgress,       // frame accepted, assembly still open
  kDecided,        // a transfer ended: decision() holds the ACK to send. Takes
                   // precedence: if the frame that revealed a timeout was a HDR,
                   // the new assembly is open as well (see receiving()).
  kIdle,           // poll(): no transfer open
};

struct RouteDecision {
  RouteAckStatus status = RouteAckStatus::kRejectedOther;
  std::uint8_t route_id = 0;
  std::uint8_t waypoints_received = 0;
  std::uint16_t received_crc16 = 0;  // over what was received
  std::uint64_t decided_at_ns = 0;
};
// The ROUTE_ACK payload for a decision.
[[nodiscard]] constexpr PlnRouteAck to_ack(const RouteDecision& d) noexcept {
  return PlnRouteAck{d.route_id, d.status, d.waypoints_received, d.received_crc16};
}

struct RouteRxCounters {
  std::uint64_t transfers_started = 0;
  std::uint64_t accepted = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t sequence_errors = 0;
  std::uint64_t format_errors = 0;
  std::uint64_t capacity_rejections = 0;
  std::uint64_t superseded = 0;   // a new HDR arrived before the previous END
  std::uint64_t orphan_frames = 0;
  std::uint64_t bad_frames = 0;   // route-id frames that failed to decode (DLC, range, NA)
};

// Non-template engine; RouteAssembler<Capacity> below owns the storage.
class RouteAssemblerCore {
 public:
  RouteAssemblerCore(const Codec& codec, std::span<RouteWaypoint> buf_a, std::span<RouteWaypoint> buf_b) noexcept
      : codec_(codec), buf_{buf_a, buf_b} {}
  RouteAssemblerCore(const RouteAssemblerCore&) = delete;
  RouteAssemblerCore& operator=(const RouteAssemblerCore&) = delete;

  // Feed every received frame (non-route frames are ignored cheaply). O(signals).
  RouteRxEvent on_frame(const CanFrame& f, std::uint64_t now_ns) noexcept;
  // Call periodically: closes a transfer open for 1000 ms or more (kDecided);
  // else kProgress while a transfer is open, kIdle when none is.
  RouteRxEvent poll(std::uint64_t now_ns) noexcept;

  [[nodiscard]] bool receiving() const noexcept { return receiving_; }
  [[nodiscard]] const RouteDecision& decision() const noexcept { return decision_; }
  [[nodiscard]] const RouteRxCounters& counters() const noexcept { return counters_; }
  // Last transfer that passed every integrity check (valid after the first
  // kAccepted decision; unchanged by later failed transfers).
  [[nodiscard]] bool has_route() const noexcept { return has_route_; }
  [[nodiscard]] const PlnRouteHdr& route_header() const noexcept { return done_hdr_; }
  [[nodiscard]] bool route_has_origin() const noexcept { return done_has_origin_; }
  [[nodiscard]] const PlnRouteOrigin& route_origin() const noexcept { return done_origin_; }
  [[nodiscard]] std::span<const RouteWaypoint> route_waypoints() const noexcept {
    return std::span<const RouteWaypoint>(buf_[done_].data(), done_count_);
  }
  [[nodiscard]] std::uint16_t route_crc16() const noexcept { return done_crc_; }
  [[nodiscard]] std::uint64_t route_completed_at_ns() const noexcept { return done_at_ns_; }

 private:
  RouteRxEvent decide(RouteAckStatus s, std::uint64_t now_ns) noexcept;
  RouteRxEvent on_header(const CanFrame& f, std::uint64_t now_ns) noexcept;

  Codec codec_;
  std::array<std::span<RouteWaypoint>, 2> buf_;
  std::size_t work_ = 0;  // buffer being filled
  std::size_t done_ = 1;  // buffer holding the last accepted route
  bool receiving_ = false;
  bool expect_origin_ = false;
  bool have_origin_ = false;
  PlnRouteHdr hdr_{};
  PlnRouteOrigin origin_{};
  std::size_t received_ = 0;
  std::uint16_t crc_ = 0xFFFFU;
  std::uint64_t started_at_ns_ = 0;
  RouteDecision decision_{};
  RouteRxCounters counters_{};
  bool has_route_ = false;
  PlnRouteHdr done_hdr_{};
  bool done_has_origin_ = false;
  PlnRouteOrigin done_origin_{};
  std::size_t done_count_ = 0;
  std::uint16_t done_crc_ = 0;
  std::uint64_t done_at_ns_ = 0;
};

// Storage first (base-from-member), so the core's spans point at constructed arrays.
// Two buffers: a transfer in progress never disturbs the last accepted route.
template <std::size_t Capacity>
struct RouteBuffers {
  std::array<RouteWaypoint, Capacity> work_a{};
  std::array<RouteWaypoint, Capacity> work_b{};
};

template <std::size_t Capacity = kMaxWireRouteWaypoints>
class RouteAssembler : private RouteBuffers<Capacity>, public RouteAssemblerCore {
  static_assert(Capacity >= 1U && Capacity <= kMaxWireRouteWaypoints, "a route has 1..255 waypoints");

 public:
  explicit RouteAssembler(const Codec& codec) noexcept
      : RouteBuffers<Capacity>(), RouteAssemblerCore(codec, this->work_a, this->work_b) {}
  [[nodiscard]] static constexpr std::size_t capacity() noexcept { return Capacity; }
};

}  // namespace hal::native
