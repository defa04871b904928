// Route transfer: encoder, paced transmitter, assembler and every receiver failure path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "hal/crc.hpp"
#include "hal/protocol/route_transfer.hpp"

namespace {

using namespace hal::native;
using hal::CanFrame;
using hal::kNsPerMs;

// The seed's UAV1 route (docs/seed-scenario.md), in metres.
const std::vector<RouteWaypoint> kSeedRoute{{2000, 1000, 500},
                                            {3242.88, 1709.32, 622.507},
                                            {5737.77, 2607.75, 1399.62},
                                            {6726.58, 4560.34, 1492.76},
                                            {7000, 7000, 800}};

RouteDescription seed_desc() {
  RouteDescription d{};
  d.route_id = 1;
  d.limits_epoch = 1;
  d.replan_reason = ReplanReason::kStartOfFlight;
  d.route_length_m = 8941;
  d.plan_time_s = 4.31;
  return d;
}

RouteFrames encode_ok(const RouteDescription& d, const std::vector<RouteWaypoint>& w) {
  RouteFrames f{};
  const Codec c;
  EXPECT_EQ(encode_route(c, d, w, f), RouteEncodeStatus::kOk);
  return f;
}

// A CanPort that records frames and answers from a script.
class FakePort final : public hal::CanPort {
 public:
  hal::TxStatus send(const CanFrame& f) noexcept override {
    hal::TxStatus s = hal::TxStatus::kOk;
    if (!script.empty()) {
      s = script.front();
      script.erase(script.begin());
    }
    if (s == hal::TxStatus::kOk) {
      sent.push_back(f);
      ++c.tx_frames;
    } else if (s == hal::TxStatus::kRetryLater) {
      ++c.tx_retry;
    } else {
      ++c.tx_failed;
    }
    return s;
  }
  hal::RxStatus receive(CanFrame&) noexcept override { return hal::RxStatus::kEmpty; }
  [[nodiscard]] const hal::PortCounters& counters() const noexcept override { return c; }
  [[nodiscard]] hal::BusState bus_state() const noexcept override { return hal::BusState::kErrorActive; }
  void note_tx_dropped() noexcept override { ++c.tx_dropped; }
  std::vector<hal::TxStatus> script;
  std::vector<CanFrame> sent;
  hal::PortCounters c{};
};

// Independent CRC of a frame sequence: CRC-16/CCITT-FALSE over the data bytes of every frame but END.
std::uint16_t crc_over(const RouteFrames& f) {
  std::vector<std::uint8_t> bytes;
  for (std::size_t i = 0; i + 1 < f.count; ++i) {
    bytes.insert(bytes.end(), f.frames[i].data.begin(), f.frames[i].data.end());
  }
  return hal::crc16_ccitt_false(bytes);
}

TEST(RouteCrc, ReproducesCanNotesAppendixA) {
  // HDR and the five WP frames of docs/can-notes.md Appendix A (draft layout); its END says 0x9F00.
  const std::uint8_t frames[6][8] = {{0x01, 0x05, 0x01, 0x7E, 0x03, 0xD7, 0x00, 0x00},
                                     {0x00, 0x20, 0x4E, 0x00, 0x71, 0x02, 0x98, 0x3A},
                                     {0x01, 0xAD, 0x7E, 0x50, 0x2C, 0x04, 0x61, 0x3F},
                                     {0x02, 0x22, 0xE0, 0xE0, 0x5D, 0x06, 0xBC, 0x5D},
                                     {0x03, 0xC2, 0x06, 0x31, 0x22, 0x0B, 0x60, 0x61},
                                     {0x04, 0x70, 0x11, 0x01, 0x17, 0x11, 0x50, 0x46}};
  std::uint16_t crc = 0xFFFF;
  for (const auto& fr : frames) {
    CanFrame f{};
    f.len = 8;
    for (int i = 0; i < 8; ++i) f.data[static_cast<std::size_t>(i)] = fr[i];
    crc = route_crc_step(crc, f);
  }
  EXPECT_EQ(crc, 0x9F00);
}

TEST(RouteEncode, FrameSequenceAndCrc) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  const Codec c;
  ASSERT_EQ(f.count, kSeedRoute.size() + 2);
  EXPECT_EQ(f.frames[0].id, c.can_id(MsgId::kPlnRouteHdr));
  for (std::size_t i = 1; i <= kSeedRoute.size(); ++i) {
    EXPECT_EQ(f.frames[i].id, c.can_id(MsgId::kPlnRouteWp));
    EXPECT_EQ(f.frames[i].data[0], i - 1);  // WpIndex
  }
  const CanFrame& end = f.frames[f.count - 1];
  EXPECT_EQ(end.id, c.can_id(MsgId::kPlnRouteEnd));
  EXPECT_EQ(end.len, 4);
  EXPECT_EQ(f.crc16, crc_over(f));
  EXPECT_EQ(end.data[2] | (end.data[3] << 8), f.crc16);
  EXPECT_EQ(end.data[0], 1);
  EXPECT_EQ(end.data[1], 5);
}

TEST(RouteEncode, SameContentSameFramesDifferentContentDifferentCrc) {
  const RouteFrames a = encode_ok(seed_desc(), kSeedRoute);
  const RouteFrames b = encode_ok(seed_desc(), kSeedRoute);
  ASSERT_EQ(a.count, b.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    EXPECT_TRUE(hal::same_content(a.frames[i], b.frames[i])) << i;
  }
  EXPECT_EQ(a.crc16, b.crc16);
  auto moved = kSeedRoute;
  moved[2].up_m += 0.5;
  EXPECT_NE(encode_ok(seed_desc(), moved).crc16, a.crc16);
  auto d = seed_desc();
  d.limits_epoch = 2;
  EXPECT_NE(encode_ok(d, kSeedRoute).crc16, a.crc16);
}

TEST(RouteEncode, RejectsBadInputWithNamedStatus) {
  const Codec c;
  RouteFrames f{};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(encode_route(c, seed_desc(), {}, f), RouteEncodeStatus::kNoWaypoints);
  std::vector<RouteWaypoint> many(256, RouteWaypoint{1, 1, 1});
  EXPECT_EQ(encode_route(c, seed_desc(), many, f), RouteEncodeStatus::kTooManyWaypoints);
  many.resize(255);
  EXPECT_EQ(encode_route(c, seed_desc(), many, f), RouteEncodeStatus::kOk);
  EXPECT_EQ(f.count, 257U);
  auto d = seed_desc();
  d.route_id = 255;
  EXPECT_EQ(encode_route(c, d, kSeedRoute, f), RouteEncodeStatus::kInvalidRouteId);
  EXPECT_EQ(f.count, 0U);
  d = seed_desc();
  d.limits_epoch = 16;
  EXPECT_EQ(encode_route(c, d, kSeedRoute, f), RouteEncodeStatus::kInvalidEpoch);
  d = seed_desc();
  d.route_length_m = nan;
  EXPECT_EQ(encode_route(c, d, kSeedRoute, f), RouteEncodeStatus::kInvalidLength);
  d.route_length_m = -1;
  EXPECT_EQ(encode_route(c, d, kSeedRoute, f), RouteEncodeStatus::kInvalidLength);
  d = seed_desc();
  d.coord_frame = CoordFrame::kEnuFromOrigin;
  d.origin = PlnRouteOrigin{91, 0};
  EXPECT_EQ(encode_route(c, d, kSeedRoute, f), RouteEncodeStatus::kInvalidOrigin);
  auto w = kSeedRoute;
  w[3].north_m = nan;
  EXPECT_EQ(encode_route(c, seed_desc(), w, f), RouteEncodeStatus::kWaypointNotFinite);
  w = kSeedRoute;
  w[1].east_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(encode_route(c, seed_desc(), w, f), RouteEncodeStatus::kWaypointNotFinite);
  w = kSeedRoute;
  w[1].east_m = 60000;  // outside +-50 km: a waypoint is never clamped
  EXPECT_EQ(encode_route(c, seed_desc(), w, f), RouteEncodeStatus::kWaypointOutOfRange);
  w = kSeedRoute;
  w[4].up_m = -1200;
  EXPECT_EQ(encode_route(c, seed_desc(), w, f), RouteEncodeStatus::kWaypointOutOfRange);
  // Plan time is informational and saturates.
  d = seed_desc();
  d.plan_time_s = 99;
  EXPECT_EQ(encode_route(c, d, kSeedRoute, f), RouteEncodeStatus::kOk);
  PlnRouteHdr h{};
  hal::native::DecodeInfo info{};
  ASSERT_EQ(c.decode(f.frames[0], h, info), DecodeStatus::kOk);
  EXPECT_NEAR(h.plan_time_s, 40.0, 1e-9);
}

class Rx : public ::testing::Test {
 protected:
  RouteRxEvent feed(const RouteFrames& f, std::size_t from, std::size_t to, std::uint64_t t0 = 0) {
    RouteRxEvent e = RouteRxEvent::kNotRouteFrame;
    for (std::size_t i = from; i < to; ++i) {
      e = rx.on_frame(f.frames[i], t0 + i * kNsPerMs);
    }
    return e;
  }
  RouteRxEvent feed_all(const RouteFrames& f, std::uint64_t t0 = 0) { return feed(f, 0, f.count, t0); }
  Codec codec;
  RouteAssembler<> rx{codec};
};

TEST_F(Rx, RoundTripAccepted) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  EXPECT_EQ(rx.on_frame(f.frames[0], 0), RouteRxEvent::kStarted);
  EXPECT_TRUE(rx.receiving());
  EXPECT_EQ(feed(f, 1, f.count - 1), RouteRxEvent::kProgress);
  EXPECT_EQ(rx.on_frame(f.frames[f.count - 1], 10 * kNsPerMs), RouteRxEvent::kDecided);
  const RouteDecision& d = rx.decision();
  EXPECT_EQ(d.status, RouteAckStatus::kAccepted);
  EXPECT_EQ(d.route_id, 1);
  EXPECT_EQ(d.waypoints_received, 5);
  EXPECT_EQ(d.received_crc16, f.crc16);
  ASSERT_TRUE(rx.has_route());
  const auto wps = rx.route_waypoints();
  ASSERT_EQ(wps.size(), kSeedRoute.size());
  for (std::size_t i = 0; i < wps.size(); ++i) {
    EXPECT_NEAR(wps[i].east_m, kSeedRoute[i].east_m, 0.05 + 1e-9);   // 0.1 m steps
    EXPECT_NEAR(wps[i].north_m, kSeedRoute[i].north_m, 0.05 + 1e-9);
    EXPECT_NEAR(wps[i].up_m, kSeedRoute[i].up_m, 0.0625 + 1e-9);    // 0.125 m steps
  }
  EXPECT_EQ(rx.route_header().num_waypoints, 5);
  EXPECT_NEAR(rx.route_header().route_length_m, 8941, 1e-9);
  EXPECT_FALSE(rx.route_has_origin());
  EXPECT_EQ(rx.route_crc16(), f.crc16);
  EXPECT_EQ(rx.counters().accepted, 1U);
  const PlnRouteAck ack = to_ack(d);
  EXPECT_EQ(ack.ack_status, RouteAckStatus::kAccepted);
  EXPECT_EQ(ack.received_crc16, f.crc16);
}

TEST_F(Rx, RoundTripWithOrigin) {
  auto d = seed_desc();
  d.coord_frame = CoordFrame::kEnuFromOrigin;
  d.origin = PlnRouteOrigin{47.3977419, -8.5455938};
  const RouteFrames f = encode_ok(d, kSeedRoute);
  ASSERT_EQ(f.count, kSeedRoute.size() + 3);
  EXPECT_EQ(f.frames[1].id, codec.can_id(MsgId::kPlnRouteOrigin));
  EXPECT_EQ(feed_all(f), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
  ASSERT_TRUE(rx.route_has_origin());
  EXPECT_NEAR(rx.route_origin().latitude_deg, 47.3977419, 1e-7);
  EXPECT_NEAR(rx.route_origin().longitude_deg, -8.5455938, 1e-7);
}

TEST_F(Rx, RebroadcastOfTheSameRouteIsAcceptedAgainIdentically) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed_all(f);
  const auto first = rx.decision();
  feed_all(f, 5000 * kNsPerMs);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
  EXPECT_EQ(rx.decision().received_crc16, first.received_crc16);
  EXPECT_EQ(rx.counters().accepted, 2U);
}

TEST_F(Rx, TimeoutAfter1000ms) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, 3);  // HDR, WP0, WP1 at 0..2 ms
  EXPECT_EQ(rx.poll(999 * kNsPerMs), RouteRxEvent::kProgress);
  EXPECT_TRUE(rx.receiving());
  EXPECT_EQ(rx.poll(1000 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kIncompleteTimeout);
  EXPECT_EQ(rx.decision().waypoints_received, 2);
  EXPECT_FALSE(rx.receiving());
  EXPECT_EQ(rx.poll(1001 * kNsPerMs), RouteRxEvent::kIdle);
  EXPECT_EQ(rx.counters().timeouts, 1U);
  EXPECT_FALSE(rx.has_route());
  // The late rest of the transfer is orphaned.
  EXPECT_EQ(rx.on_frame(f.frames[3], 1001 * kNsPerMs), RouteRxEvent::kOrphan);
  EXPECT_EQ(rx.counters().orphan_frames, 1U);
}

TEST_F(Rx, TimeoutNoticedByTheNextFrameWhichMayStartANewTransfer) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, 2);
  // No poll(); the next HDR arrives 1.5 s later: the old transfer times out, the new one opens.
  EXPECT_EQ(rx.on_frame(f.frames[0], 1500 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kIncompleteTimeout);
  EXPECT_TRUE(rx.receiving());
  EXPECT_EQ(feed(f, 1, f.count, 1500 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
}

TEST_F(Rx, IndexGapAborts) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, 3);  // HDR, WP0, WP1
  EXPECT_EQ(rx.on_frame(f.frames[4], 3 * kNsPerMs), RouteRxEvent::kDecided);  // WP3: WP2 lost
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kSequenceError);
  EXPECT_EQ(rx.decision().waypoints_received, 2);
  EXPECT_EQ(rx.counters().sequence_errors, 1U);
  EXPECT_EQ(feed(f, 5, f.count), RouteRxEvent::kOrphan);
}

TEST_F(Rx, DuplicateWaypointAborts) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, 3);
  EXPECT_EQ(rx.on_frame(f.frames[2], 3 * kNsPerMs), RouteRxEvent::kDecided);  // WP1 again
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kSequenceError);
}

TEST_F(Rx, EndBeforeAllWaypointsAborts) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, f.count - 2);  // last WP lost
  EXPECT_EQ(rx.on_frame(f.frames[f.count - 1], 9 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kSequenceError);
  EXPECT_EQ(rx.decision().waypoints_received, 4);
}

TEST_F(Rx, ExtraWaypointAborts) {
  RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, f.count - 1);
  CanFrame extra{};
  ASSERT_EQ(codec.encode(PlnRouteWp{5, 1, 1, 1}, extra), EncodeStatus::kOk);
  EXPECT_EQ(rx.on_frame(extra, 9 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kSequenceError);
}

TEST_F(Rx, MissingOrUnexpectedOrigin) {
  auto d = seed_desc();
  d.coord_frame = CoordFrame::kEnuFromOrigin;
  const RouteFrames with = encode_ok(d, kSeedRoute);
  rx.on_frame(with.frames[0], 0);                                    // HDR says ORIGIN follows
  EXPECT_EQ(rx.on_frame(with.frames[2], kNsPerMs), RouteRxEvent::kDecided);  // WP0 instead
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kSequenceError);

  const RouteFrames without = encode_ok(seed_desc(), kSeedRoute);
  rx.on_frame(without.frames[0], 10 * kNsPerMs);
  EXPECT_EQ(rx.on_frame(with.frames[1], 11 * kNsPerMs), RouteRxEvent::kDecided);  // ORIGIN not announced
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kSequenceError);
  EXPECT_EQ(rx.counters().sequence_errors, 2U);
}

TEST_F(Rx, EndMismatchIsAFormatError) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  feed(f, 0, f.count - 1);
  CanFrame end{};
  ASSERT_EQ(codec.encode(PlnRouteEnd{2, 5, f.crc16}, end), EncodeStatus::kOk);  // wrong route id
  EXPECT_EQ(rx.on_frame(end, 9 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kRejectedFormat);
  feed(f, 0, f.count - 1, 20 * kNsPerMs);
  ASSERT_EQ(codec.encode(PlnRouteEnd{1, 4, f.crc16}, end), EncodeStatus::kOk);  // wrong count
  EXPECT_EQ(rx.on_frame(end, 30 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kRejectedFormat);
  EXPECT_EQ(rx.counters().format_errors, 2U);
}

TEST_F(Rx, CorruptedWaypointGivesCrcError) {
  RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  f.frames[3].data[4] ^= 0x10;  // still a valid WP frame, different north coordinate
  EXPECT_EQ(feed_all(f), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kCrcError);
  EXPECT_NE(rx.decision().received_crc16, f.crc16);
  EXPECT_EQ(rx.counters().crc_errors, 1U);
  EXPECT_FALSE(rx.has_route());
}

TEST_F(Rx, MalformedFramesMidTransfer) {
  RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  f.frames[2].len = 7;  // wrong DLC
  EXPECT_EQ(feed(f, 0, 3), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kRejectedFormat);
  EXPECT_EQ(rx.counters().bad_frames, 1U);
  // A waypoint with a not-available coordinate.
  RouteFrames g = encode_ok(seed_desc(), kSeedRoute);
  for (int i = 1; i <= 3; ++i) g.frames[1].data[static_cast<std::size_t>(i)] = 0;
  g.frames[1].data[3] = 0x08;  // WpEast bits 8..27 = 0x80000 = signed NA
  EXPECT_EQ(feed(g, 0, 2, 100 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kRejectedFormat);
  // A malformed HDR while idle is counted, nothing else happens.
  CanFrame bad = g.frames[0];
  bad.len = 3;
  EXPECT_EQ(rx.on_frame(bad, 200 * kNsPerMs), RouteRxEvent::kBadFrame);
  EXPECT_FALSE(rx.receiving());
  EXPECT_EQ(rx.counters().bad_frames, 3U);
}

TEST(RxCapacity, MoreWaypointsThanCapacityRejectedAtHeader) {
  const Codec c;
  RouteAssembler<4> small(c);
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);  // 5 waypoints
  EXPECT_EQ(small.on_frame(f.frames[0], 0), RouteRxEvent::kDecided);
  EXPECT_EQ(small.decision().status, RouteAckStatus::kRejectedCapacity);
  EXPECT_EQ(small.decision().route_id, 1);
  EXPECT_EQ(small.counters().capacity_rejections, 1U);
  for (std::size_t i = 1; i < f.count; ++i) {
    EXPECT_EQ(small.on_frame(f.frames[i], i * kNsPerMs), RouteRxEvent::kOrphan);
  }
  // Exactly at capacity is fine.
  const std::vector<RouteWaypoint> four(kSeedRoute.begin(), kSeedRoute.begin() + 4);
  const RouteFrames g = encode_ok(seed_desc(), four);
  RouteRxEvent e{};
  for (std::size_t i = 0; i < g.count; ++i) e = small.on_frame(g.frames[i], 100 * kNsPerMs);
  EXPECT_EQ(e, RouteRxEvent::kDecided);
  EXPECT_EQ(small.decision().status, RouteAckStatus::kAccepted);
  EXPECT_EQ(small.route_waypoints().size(), 4U);
}

TEST_F(Rx, NewHeaderSupersedesAnOpenTransfer) {
  const RouteFrames a = encode_ok(seed_desc(), kSeedRoute);
  auto d = seed_desc();
  d.route_id = 2;
  const RouteFrames b = encode_ok(d, kSeedRoute);
  feed(a, 0, 3);
  EXPECT_EQ(feed_all(b, 10 * kNsPerMs), RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
  EXPECT_EQ(rx.decision().route_id, 2);
  EXPECT_EQ(rx.counters().superseded, 1U);
}

TEST_F(Rx, OrphansAndForeignFramesAreIgnored) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  EXPECT_EQ(rx.on_frame(f.frames[1], 0), RouteRxEvent::kOrphan);
  EXPECT_EQ(rx.on_frame(f.frames[f.count - 1], 0), RouteRxEvent::kOrphan);
  CanFrame other{};
  ASSERT_EQ(codec.encode(EngTemp{400, 900, 350}, 0, other), EncodeStatus::kOk);
  EXPECT_EQ(rx.on_frame(other, 0), RouteRxEvent::kNotRouteFrame);
  CanFrame eff = f.frames[0];
  eff.id |= hal::kCanEffFlag;  // 29-bit frame with the HDR's low bits
  EXPECT_EQ(rx.on_frame(eff, 0), RouteRxEvent::kNotRouteFrame);
  EXPECT_EQ(rx.counters().orphan_frames, 2U);
  EXPECT_EQ(rx.counters().transfers_started, 0U);
}

TEST_F(Rx, LastAcceptedRouteSurvivesFailedTransfers) {
  const RouteFrames a = encode_ok(seed_desc(), kSeedRoute);
  feed_all(a);
  ASSERT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
  auto d = seed_desc();
  d.route_id = 7;
  auto w2 = kSeedRoute;
  w2[2] = RouteWaypoint{100, 200, 300};
  RouteFrames b = encode_ok(d, w2);
  b.frames[4].data[2] ^= 0x01;  // CRC error
  feed_all(b, 100 * kNsPerMs);
  ASSERT_EQ(rx.decision().status, RouteAckStatus::kCrcError);
  feed(b, 0, 3, 200 * kNsPerMs);  // and one that times out
  rx.poll(2000 * kNsPerMs);
  ASSERT_EQ(rx.decision().status, RouteAckStatus::kIncompleteTimeout);
  // Still route 1 with its waypoints, untouched by the aborted assemblies.
  EXPECT_EQ(rx.route_header().route_id, 1);
  EXPECT_NEAR(rx.route_waypoints()[2].east_m, kSeedRoute[2].east_m, 0.05 + 1e-9);
  // A good route 7 replaces it.
  feed_all(encode_ok(d, w2), 3000 * kNsPerMs);
  ASSERT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
  EXPECT_EQ(rx.route_header().route_id, 7);
  EXPECT_NEAR(rx.route_waypoints()[2].east_m, 100, 0.05 + 1e-9);
}

// ---- transmitter -------------------------------------------------------------------

TEST(RouteTx, PacedBurstsInOrder) {
  std::vector<RouteWaypoint> w(40, RouteWaypoint{10, 20, 30});
  for (std::size_t i = 0; i < w.size(); ++i) w[i].east_m = static_cast<double>(i) * 100.0;
  const RouteFrames f = encode_ok(seed_desc(), w);  // 42 frames
  FakePort port;
  RouteTransmitter tx(RouteTxConfig{16, kNsPerMs, 16 * kNsPerMs, 6});
  tx.start(f);
  EXPECT_EQ(tx.pump(port, 0), RouteTxState::kSending);
  EXPECT_EQ(port.sent.size(), 16U);
  EXPECT_EQ(tx.pump(port, kNsPerMs), RouteTxState::kSending);
  EXPECT_EQ(tx.pump(port, 2 * kNsPerMs), RouteTxState::kDone);
  ASSERT_EQ(port.sent.size(), f.count);
  for (std::size_t i = 0; i < f.count; ++i) EXPECT_TRUE(hal::same_content(port.sent[i], f.frames[i])) << i;
  EXPECT_EQ(tx.counters().transfers_completed, 1U);
  EXPECT_EQ(tx.pump(port, 3 * kNsPerMs), RouteTxState::kDone);  // idempotent when done
  EXPECT_EQ(port.sent.size(), f.count);
}

TEST(RouteTx, RetryLaterBacksOffThenResumesWithoutGapOrDuplicate) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);  // 7 frames
  FakePort port;
  port.script = {hal::TxStatus::kOk, hal::TxStatus::kOk, hal::TxStatus::kRetryLater, hal::TxStatus::kRetryLater};
  RouteTransmitter tx(RouteTxConfig{16, kNsPerMs, 16 * kNsPerMs, 6});
  tx.start(f);
  EXPECT_EQ(tx.pump(port, 0), RouteTxState::kBackoff);  // 2 sent, 3rd refused: wait 1 ms
  EXPECT_EQ(port.sent.size(), 2U);
  EXPECT_EQ(tx.pump(port, kNsPerMs - 1), RouteTxState::kBackoff);  // too early: nothing sent
  EXPECT_EQ(port.c.tx_retry, 1U);
  EXPECT_EQ(tx.pump(port, kNsPerMs), RouteTxState::kBackoff);  // refused again: wait 2 ms
  EXPECT_EQ(tx.pump(port, 3 * kNsPerMs - 1), RouteTxState::kBackoff);
  EXPECT_EQ(tx.pump(port, 3 * kNsPerMs), RouteTxState::kDone);
  ASSERT_EQ(port.sent.size(), f.count);
  for (std::size_t i = 0; i < f.count; ++i) EXPECT_TRUE(hal::same_content(port.sent[i], f.frames[i])) << i;
  EXPECT_EQ(tx.counters().retries, 2U);
  EXPECT_EQ(port.c.tx_dropped, 0U);
}

TEST(RouteTx, RetriesExhaustedAbandonsAndCountsDroppedFrames) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  FakePort port;
  port.script = {hal::TxStatus::kOk};
  for (int i = 0; i < 10; ++i) port.script.push_back(hal::TxStatus::kRetryLater);
  RouteTransmitter tx(RouteTxConfig{16, kNsPerMs, 4 * kNsPerMs, 3});
  tx.start(f);
  // t=0: frame 0 sent, frame 1 refused -> wait 1 ms; t=1: refused -> 2 ms; t=3: refused -> 4 ms;
  // t=7: refused with 3 retries used -> abandoned.
  EXPECT_EQ(tx.pump(port, 0), RouteTxState::kBackoff);
  EXPECT_EQ(tx.pump(port, 1 * kNsPerMs), RouteTxState::kBackoff);
  EXPECT_EQ(tx.pump(port, 3 * kNsPerMs), RouteTxState::kBackoff);
  EXPECT_EQ(tx.pump(port, 7 * kNsPerMs - 1), RouteTxState::kBackoff);
  const RouteTxState s = tx.pump(port, 7 * kNsPerMs);
  EXPECT_EQ(s, RouteTxState::kFailed);
  EXPECT_EQ(tx.counters().transfers_failed, 1U);
  EXPECT_EQ(tx.counters().retries, 3U);
  EXPECT_EQ(port.sent.size(), 1U);
  EXPECT_EQ(port.c.tx_dropped, f.count - 1);  // every abandoned frame counted
}

TEST(RouteTx, BackoffDoublesUpToTheCap) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  FakePort port;
  for (int i = 0; i < 5; ++i) port.script.push_back(hal::TxStatus::kRetryLater);
  RouteTransmitter tx(RouteTxConfig{16, kNsPerMs, 4 * kNsPerMs, 10});
  tx.start(f);
  std::uint64_t t = 0;
  ASSERT_EQ(tx.pump(port, t), RouteTxState::kBackoff);
  // Expected waits: 1, 2, 4, 4, 4 ms (capped), then frames flow.
  for (std::uint64_t wait : {1U, 2U, 4U, 4U}) {
    EXPECT_EQ(tx.pump(port, t + wait * kNsPerMs - 1), RouteTxState::kBackoff);
    t += wait * kNsPerMs;
    EXPECT_EQ(tx.pump(port, t), RouteTxState::kBackoff) << wait;
  }
  EXPECT_EQ(tx.pump(port, t + 4 * kNsPerMs - 1), RouteTxState::kBackoff);
  EXPECT_EQ(tx.pump(port, t + 4 * kNsPerMs), RouteTxState::kDone);
}

TEST(RouteTx, HardFailureAndSupersede) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  FakePort port;
  port.script = {hal::TxStatus::kOk, hal::TxStatus::kFailed};
  RouteTransmitter tx;
  tx.start(f);
  EXPECT_EQ(tx.pump(port, 0), RouteTxState::kFailed);
  EXPECT_EQ(tx.counters().transfers_failed, 1U);
  EXPECT_EQ(port.c.tx_dropped, f.count - 1);
  EXPECT_EQ(tx.pump(port, 10 * kNsPerMs), RouteTxState::kFailed);  // stays failed until restarted

  RouteTransmitter t2(RouteTxConfig{2, kNsPerMs, kNsPerMs, 1});
  FakePort p2;
  t2.start(f);
  EXPECT_EQ(t2.pump(p2, 0), RouteTxState::kSending);
  t2.start(f);  // re-broadcast while still sending
  EXPECT_EQ(t2.counters().transfers_superseded, 1U);
  EXPECT_EQ(t2.next_frame(), 0U);
}

TEST(RouteTx, EndToEndThroughAFlakyPortIsAccepted) {
  const RouteFrames f = encode_ok(seed_desc(), kSeedRoute);
  FakePort port;
  port.script = {hal::TxStatus::kOk, hal::TxStatus::kRetryLater, hal::TxStatus::kOk, hal::TxStatus::kRetryLater};
  RouteTransmitter tx;
  tx.start(f);
  for (std::uint64_t t = 0; t < 100 && tx.busy(); ++t) tx.pump(port, t * kNsPerMs);
  ASSERT_EQ(tx.state(), RouteTxState::kDone);
  const Codec c;
  RouteAssembler<> rx(c);
  RouteRxEvent e{};
  for (const CanFrame& fr : port.sent) e = rx.on_frame(fr, 5 * kNsPerMs);
  EXPECT_EQ(e, RouteRxEvent::kDecided);
  EXPECT_EQ(rx.decision().status, RouteAckStatus::kAccepted);
}

TEST(TxPolicy, LatestValueDataIsDroppedAndCountedOnRetryLater) {
  FakePort port;
  port.script = {hal::TxStatus::kRetryLater, hal::TxStatus::kOk, hal::TxStatus::kFailed};
  CanFrame f{};
  f.id = 0x310;
  EXPECT_EQ(send_latest_value(port, f), hal::TxStatus::kRetryLater);
  EXPECT_EQ(port.c.tx_dropped, 1U);
  EXPECT_EQ(send_latest_value(port, f), hal::TxStatus::kOk);
  EXPECT_EQ(send_latest_value(port, f), hal::TxStatus::kFailed);
  EXPECT_EQ(port.c.tx_dropped, 1U);  // a hard failure is not a policy drop
  EXPECT_EQ(port.sent.size(), 1U);
}

}  // namespace
