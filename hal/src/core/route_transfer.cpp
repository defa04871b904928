// Route transfer: encoder, paced transmitter and receive-side assembler.
#include "hal/protocol/route_transfer.hpp"

#include <string_view>

#include "detmath/detmath.hpp"
#include "hal/crc.hpp"

namespace hal::native {
namespace detail {
void route_signal_missing();  // never defined: a missing name fails the build
}  // namespace detail
namespace {

// By value and by name comparison only: no pointer test in constant evaluation
// (GCC's UBSan instrumentation makes those non-constant).
consteval SignalDef must_find(MsgId m, std::string_view name) {
  for (const SignalDef& s : message_signals(m)) {
    if (std::string_view(s.name) == name) {
      return s;
    }
  }
  detail::route_signal_missing();
  return SignalDef{};
}

constexpr SignalDef kWpEast = must_find(MsgId::kPlnRouteWp, "WpEast");
constexpr SignalDef kWpNorth = must_find(MsgId::kPlnRouteWp, "WpNorth");
constexpr SignalDef kWpUp = must_find(MsgId::kPlnRouteWp, "WpUp");
constexpr SignalDef kRouteLength = must_find(MsgId::kPlnRouteHdr, "RouteLength");
constexpr SignalDef kLat = must_find(MsgId::kPlnRouteOrigin, "OriginLatitude");
constexpr SignalDef kLon = must_find(MsgId::kPlnRouteOrigin, "OriginLongitude");

[[nodiscard]] constexpr bool within(const SignalDef& s, double v) noexcept { return v >= s.min && v <= s.max; }
using detmath::finite;  // NaN and inf fail

[[nodiscard]] bool is_route_msg(MsgId m) noexcept {
  return m == MsgId::kPlnRouteHdr || m == MsgId::kPlnRouteOrigin || m == MsgId::kPlnRouteWp ||
         m == MsgId::kPlnRouteEnd;
}

}  // namespace

const char* to_string(RouteEncodeStatus s) noexcept {
  switch (s) {
    case RouteEncodeStatus::kOk: return "ok";
    case RouteEncodeStatus::kNoWaypoints: return "route has no waypoints";
    case RouteEncodeStatus::kTooManyWaypoints: return "route has more than 255 waypoints";
    case RouteEncodeStatus::kInvalidRouteId: return "route id 255 is reserved";
    case RouteEncodeStatus::kInvalidEpoch: return "limits epoch above 15";
    case RouteEncodeStatus::kInvalidLength: return "route length not finite or out of range";
    case RouteEncodeStatus::kInvalidOrigin: return "ENU origin not finite or out of range";
    case RouteEncodeStatus::kWaypointNotFinite: return "waypoint coordinate not finite";
    case RouteEncodeStatus::kWaypointOutOfRange: return "waypoint outside the transfer's coordinate range";
    case RouteEncodeStatus::kEncoderError: return "frame encoder rejected a value";
  }
  return "unknown";
}

std::uint16_t route_crc_step(std::uint16_t crc, const CanFrame& f) noexcept {
  return crc16_ccitt_false(std::span<const std::uint8_t>(f.data.data(), 8U), crc);
}

RouteEncodeStatus encode_route(const Codec& codec, const RouteDescription& desc,
                               std::span<const RouteWaypoint> waypoints, RouteFrames& out) noexcept {
  out.count = 0;
  if (waypoints.empty()) {
    return RouteEncodeStatus::kNoWaypoints;
  }
  if (waypoints.size() > kMaxWireRouteWaypoints) {
    return RouteEncodeStatus::kTooManyWaypoints;
  }
  if (desc.route_id == kRouteIdLatest) {
    return RouteEncodeStatus::kInvalidRouteId;
  }
  if (desc.limits_epoch > 15U) {
    return RouteEncodeStatus::kInvalidEpoch;
  }
  if (!within(kRouteLength, desc.route_length_m)) {  // NaN fails too
    return RouteEncodeStatus::kInvalidLength;
  }
  const bool with_origin = desc.coord_frame == CoordFrame::kEnuFromOrigin;
  if (with_origin && !(within(kLat, desc.origin.latitude_deg) && within(kLon, desc.origin.longitude_deg))) {
    return RouteEncodeStatus::kInvalidOrigin;
  }
  for (const RouteWaypoint& w : waypoints) {
    if (!finite(w.east_m) || !finite(w.north_m) || !finite(w.up_m)) {
      return RouteEncodeStatus::kWaypointNotFinite;
    }
    if (!within(kWpEast, w.east_m) || !within(kWpNorth, w.north_m) || !within(kWpUp, w.up_m)) {
      return RouteEncodeStatus::kWaypointOutOfRange;
    }
  }
  // Plan time is informational: NaN stays "not available", the rest saturates.
  double plan_time = desc.plan_time_s;
  if (plan_time < 0.0) {
    plan_time = 0.0;
  } else if (plan_time > kRoutePlanTimeMaxS) {
    plan_time = kRoutePlanTimeMaxS;
  }

  const auto n = static_cast<std::uint8_t>(waypoints.size());
  std::size_t k = 0;
  std::uint16_t crc = 0xFFFFU;
  const PlnRouteHdr hdr{desc.route_id, n,         desc.limits_epoch, desc.replan_reason, desc.route_length_m,
                        plan_time,     desc.coord_frame, desc.emergency};
  if (codec.encode(hdr, out.frames[k]) != EncodeStatus::kOk) {
    return RouteEncodeStatus::kEncoderError;
  }
  crc = route_crc_step(crc, out.frames[k++]);
  if (with_origin) {
    if (codec.encode(desc.origin, out.frames[k]) != EncodeStatus::kOk) {
      return RouteEncodeStatus::kEncoderError;
    }
    crc = route_crc_step(crc, out.frames[k++]);
  }
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    const PlnRouteWp wp{static_cast<std::uint8_t>(i), waypoints[i].east_m, waypoints[i].north_m, waypoints[i].up_m};
    if (codec.encode(wp, out.frames[k]) != EncodeStatus::kOk) {
      return RouteEncodeStatus::kEncoderError;
    }
    crc = route_crc_step(crc, out.frames[k++]);
  }
  if (codec.encode(PlnRouteEnd{desc.route_id, n, crc}, out.frames[k]) != EncodeStatus::kOk) {
    return RouteEncodeStatus::kEncoderError;
  }
  ++k;
  out.count = k;
  out.crc16 = crc;
  out.route_id = desc.route_id;
  out.num_waypoints = n;
  return RouteEncodeStatus::kOk;
}

// ---- transmitter ------------------------------------------------------------------

void RouteTransmitter::start(const RouteFrames& frames) noexcept {
  if (busy()) {
    ++counters_.transfers_superseded;
  }
  frames_ = frames;
  next_ = 0;
  retries_this_frame_ = 0;
  resume_at_ns_ = 0;
  if (frames_.count == 0U) {
    state_ = RouteTxState::kIdle;
    return;
  }
  state_ = RouteTxState::kSending;
  ++counters_.transfers_started;
}

RouteTxState RouteTransmitter::pump(CanPort& port, std::uint64_t now_ns) noexcept {
  if (state_ == RouteTxState::kBackoff) {
    if (now_ns < resume_at_ns_) {
      return state_;
    }
    state_ = RouteTxState::kSending;
  }
  if (state_ != RouteTxState::kSending) {
    return state_;
  }
  for (std::uint16_t sent = 0; sent < cfg_.frames_per_pump && next_ < frames_.count; ++sent) {
    const TxStatus s = port.send(frames_.frames[next_]);
    if (s == TxStatus::kOk) {
      ++next_;
      ++counters_.frames_sent;
      retries_this_frame_ = 0;
      continue;
    }
    if (s == TxStatus::kRetryLater && retries_this_frame_ < cfg_.max_retries_per_frame) {
      ++counters_.retries;
      std::uint64_t wait = cfg_.backoff_initial_ns;
      for (std::uint8_t i = 0; i < retries_this_frame_ && wait < cfg_.backoff_max_ns; ++i) {
        wait *= 2U;
      }
      wait = wait > cfg_.backoff_max_ns ? cfg_.backoff_max_ns : wait;
      ++retries_this_frame_;
      resume_at_ns_ = now_ns + wait;
      state_ = RouteTxState::kBackoff;
      return state_;
    }
    // Retries exhausted or a hard failure: give up the rest of this transfer;
    // the next re-broadcast (or an ACK-driven resend) starts over.
    for (std::size_t i = next_; i < frames_.count; ++i) {
      port.note_tx_dropped();
    }
    ++counters_.transfers_failed;
    state_ = RouteTxState::kFailed;
    return state_;
  }
  if (next_ >= frames_.count) {
    ++counters_.transfers_completed;
    state_ = RouteTxState::kDone;
  }
  return state_;
}

// ---- assembler ----------------------------------------------------------------------

RouteRxEvent RouteAssemblerCore::decide(RouteAckStatus s, std::uint64_t now_ns) noexcept {
  decision_ = RouteDecision{s, hdr_.route_id, static_cast<std::uint8_t>(received_), crc_, now_ns};
  receiving_ = false;
  switch (s) {
    case RouteAckStatus::kAccepted: ++counters_.accepted; break;
    case RouteAckStatus::kCrcError: ++counters_.crc_errors; break;
    case RouteAckStatus::kIncompleteTimeout: ++counters_.timeouts; break;
    case RouteAckStatus::kSequenceError: ++counters_.sequence_errors; break;
    case RouteAckStatus::kRejectedCapacity: ++counters_.capacity_rejections; break;
    case RouteAckStatus::kRejectedFormat:
    case RouteAckStatus::kRejectedLimits:
    case RouteAckStatus::kRejectedOther: ++counters_.format_errors; break;
  }
  return RouteRxEvent::kDecided;
}

RouteRxEvent RouteAssemblerCore::poll(std::uint64_t now_ns) noexcept {
  if (receiving_ && now_ns - started_at_ns_ >= kRouteTransferTimeoutNs) {
    return decide(RouteAckStatus::kIncompleteTimeout, now_ns);
  }
  return receiving_ ? RouteRxEvent::kProgress : RouteRxEvent::kIdle;
}

RouteRxEvent RouteAssemblerCore::on_header(const CanFrame& f, std::uint64_t now_ns) noexcept {
  PlnRouteHdr h{};
  DecodeInfo info{};
  if (codec_.decode(f, h, info) != DecodeStatus::kOk) {
    ++counters_.bad_frames;
    return receiving_ ? decide(RouteAckStatus::kRejectedFormat, now_ns) : RouteRxEvent::kBadFrame;
  }
  if (receiving_) {
    ++counters_.superseded;
    receiving_ = false;
  }
  ++counters_.transfers_started;
  hdr_ = h;
  received_ = 0;
  crc_ = route_crc_step(0xFFFFU, f);
  if (h.num_waypoints > buf_[work_].size()) {
    return decide(RouteAckStatus::kRejectedCapacity, now_ns);
  }
  receiving_ = true;
  expect_origin_ = h.coord_frame == CoordFrame::kEnuFromOrigin;
  have_origin_ = false;
  started_at_ns_ = now_ns;
  return RouteRxEvent::kStarted;
}

RouteRxEvent RouteAssemblerCore::on_frame(const CanFrame& f, std::uint64_t now_ns) noexcept {
  MsgId m{};
  if (codec_.identify(f, m) != DecodeStatus::kOk || !is_route_msg(m)) {
    return RouteRxEvent::kNotRouteFrame;
  }
  bool timed_out = false;
  if (receiving_ && now_ns - started_at_ns_ >= kRouteTransferTimeoutNs) {
    static_cast<void>(decide(RouteAckStatus::kIncompleteTimeout, now_ns));
    timed_out = true;
  }
  const auto done = [&](RouteRxEvent e) { return timed_out ? RouteRxEvent::kDecided : e; };

  if (m == MsgId::kPlnRouteHdr) {
    return done(on_header(f, now_ns));
  }
  if (!receiving_) {
    ++counters_.orphan_frames;
    return done(RouteRxEvent::kOrphan);
  }
  DecodeInfo info{};
  if (m == MsgId::kPlnRouteOrigin) {
    PlnRouteOrigin o{};
    if (codec_.decode(f, o, info) != DecodeStatus::kOk || info.na_mask != 0U) {
      ++counters_.bad_frames;
      return decide(RouteAckStatus::kRejectedFormat, now_ns);
    }
    if (!expect_origin_ || have_origin_) {
      return decide(RouteAckStatus::kSequenceError, now_ns);
    }
    origin_ = o;
    have_origin_ = true;
    crc_ = route_crc_step(crc_, f);
    return RouteRxEvent::kProgress;
  }
  if (m == MsgId::kPlnRouteWp) {
    PlnRouteWp w{};
    if (codec_.decode(f, w, info) != DecodeStatus::kOk || info.na_mask != 0U) {
      ++counters_.bad_frames;
      return decide(RouteAckStatus::kRejectedFormat, now_ns);
    }
    if ((expect_origin_ && !have_origin_) || w.index != received_ || received_ >= hdr_.num_waypoints) {
      return decide(RouteAckStatus::kSequenceError, now_ns);
    }
    buf_[work_][received_] = RouteWaypoint{w.east_m, w.north_m, w.up_m};
    ++received_;
    crc_ = route_crc_step(crc_, f);
    return RouteRxEvent::kProgress;
  }
  // END
  PlnRouteEnd e{};
  if (codec_.decode(f, e, info) != DecodeStatus::kOk) {
    ++counters_.bad_frames;
    return decide(RouteAckStatus::kRejectedFormat, now_ns);
  }
  if (e.route_id != hdr_.route_id || e.num_waypoints != hdr_.num_waypoints) {
    return decide(RouteAckStatus::kRejectedFormat, now_ns);
  }
  if (received_ != hdr_.num_waypoints || (expect_origin_ && !have_origin_)) {
    return decide(RouteAckStatus::kSequenceError, now_ns);
  }
  if (e.route_crc16 != crc_) {
    return decide(RouteAckStatus::kCrcError, now_ns);
  }
  // Accepted: the filled buffer becomes the current route, the other one is
  // reused for the next transfer.
  done_ = work_;
  work_ = 1U - work_;
  has_route_ = true;
  done_hdr_ = hdr_;
  done_has_origin_ = have_origin_;
  done_origin_ = origin_;
  done_count_ = received_;
  done_crc_ = crc_;
  done_at_ns_ = now_ns;
  return decide(RouteAckStatus::kAccepted, now_ns);
}

}  // namespace hal::native
