// Route transfer, TX policy, publication rates and heartbeat contents, seen
// from the bus: the scripted autopilot assembles the route with the hal
// RouteAssembler (an independent receiver) and decodes every planner frame.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "expect.hpp"
#include "rig.hpp"

namespace {

using hal::native::MsgId;
using hal::native::NodeHealth;
using hal::native::PlannerState;

firmware::App g_app;

class Transfer : public ::testing::Test {
 protected:
  void SetUp() override {
    rig = std::make_unique<fwtest::Rig>(fwtest::paper_config(), g_app);
    ASSERT_EQ(rig->init(), firmware::InitStatus::kOk);
  }
  void fly() { ASSERT_TRUE(rig->fly_to_first_route()) << rig->log.dump(); }
  std::unique_ptr<fwtest::Rig> rig;
};

TEST_F(Transfer, TheAutopilotReceivesTheActiveRouteAndItIsRebroadcastEveryFiveSeconds) {
  fly();
  const firmware::ActiveRoute& r = g_app.active_route();
  ASSERT_EQ(rig->peer.routes().size(), 1U);
  const fwtest::RouteSeen& seen = rig->peer.routes().front();
  EXPECT_EQ(seen.header.route_id, r.route_id);
  EXPECT_EQ(seen.header.num_waypoints, r.route.count);
  EXPECT_EQ(seen.header.coord_frame, hal::native::CoordFrame::kScenarioLocal);
  EXPECT_EQ(seen.header.limits_epoch, r.limits_epoch);
  EXPECT_NEAR(seen.header.route_length_m, r.cost_m, 0.5);  // RouteLength: 1 m steps
  ASSERT_EQ(seen.waypoints.size(), r.route.count);
  for (std::size_t i = 0; i < r.route.count; ++i) {
    EXPECT_NEAR(seen.waypoints[i].east_m, r.route.points[i].x(), 0.05 + 1e-9);
    EXPECT_NEAR(seen.waypoints[i].north_m, r.route.points[i].y(), 0.05 + 1e-9);
    EXPECT_NEAR(seen.waypoints[i].up_m, r.route.points[i].z(), 0.0625 + 1e-9);
  }
  // What the autopilot flies keeps the clearance (the planner's margin covers
  // the quantisation) and the limits within the quantisation.
  std::uint32_t v = 0;
  EXPECT_TRUE(fwtest::route_ok(rig->cfg.world, fwtest::to_route(seen),
                               fwtest::widened(fwtest::truth_limits(rig->cfg, rig->peer.truth)),
                               fwtest::start_options(r), &v))
      << std::hex << v;
  rig->run_s(20.0);
  // 20 s: four re-broadcasts, identical frames (same CRC), each accepted.
  ASSERT_EQ(rig->peer.routes().size(), 5U);
  for (const auto& s : rig->peer.routes()) {
    EXPECT_EQ(s.crc16, seen.crc16);
    EXPECT_EQ(s.header.route_id, r.route_id);
  }
  for (std::size_t i = 1; i < rig->peer.routes().size(); ++i) {
    const std::uint64_t dt = rig->peer.routes()[i].at_ns - rig->peer.routes()[i - 1].at_ns;
    EXPECT_GE(dt, rig->cfg.route_rebroadcast_ns);
    EXPECT_LE(dt, rig->cfg.route_rebroadcast_ns + rig->step_ns);
  }
  EXPECT_EQ(g_app.counters().route_rebroadcasts, 4U);
  EXPECT_EQ(g_app.counters().acks_accepted, 5U);
  EXPECT_EQ(rig->peer.assembler().counters().crc_errors, 0U);
}

TEST_F(Transfer, EnuScenariosSendTheOrigin) {
  firmware::AppConfig cfg = fwtest::paper_config();
  cfg.coord_frame = hal::native::CoordFrame::kEnuFromOrigin;
  cfg.origin = {46.5, 7.25};
  rig = std::make_unique<fwtest::Rig>(cfg, g_app);
  ASSERT_EQ(rig->init(), firmware::InitStatus::kOk);
  fly();
  ASSERT_TRUE(rig->peer.assembler().route_has_origin());
  EXPECT_EQ(rig->peer.routes().back().header.coord_frame, hal::native::CoordFrame::kEnuFromOrigin);
  EXPECT_NEAR(rig->peer.assembler().route_origin().latitude_deg, 46.5, 1e-7);
  EXPECT_NEAR(rig->peer.assembler().route_origin().longitude_deg, 7.25, 1e-7);
}

TEST_F(Transfer, RouteRequestResendsTheActiveRoute) {
  // Before any route: counted, nothing sent.
  rig->peer.send_route_request(hal::native::RouteRequestType::kResend);
  rig->cycle();
  EXPECT_EQ(g_app.counters().route_requests_no_route, 1U);
  EXPECT_EQ(g_app.counters().route_transfers, 0U);
  fly();
  const std::uint8_t id = g_app.active_route().route_id;
  const auto transfers = g_app.counters().route_transfers;
  const auto accepted = rig->peer.transfers_accepted();
  rig->peer.send_route_request(hal::native::RouteRequestType::kResend);  // 0xFF: the latest
  rig->cycle();
  rig->cycle();
  EXPECT_EQ(g_app.counters().route_transfers, transfers + 1U);
  EXPECT_EQ(g_app.counters().resends_on_request, 1U);
  EXPECT_EQ(rig->peer.transfers_accepted(), accepted + 1U);
  EXPECT_EQ(rig->peer.routes().back().header.route_id, id);
  // A request for a route that is no longer kept: the active one is sent.
  rig->peer.send_route_request(hal::native::RouteRequestType::kResend, static_cast<std::uint8_t>(id + 7U));
  rig->cycle();
  rig->cycle();
  EXPECT_EQ(g_app.counters().route_requests_unknown_id, 1U);
  EXPECT_EQ(rig->peer.transfers_accepted(), accepted + 2U);
  EXPECT_EQ(rig->peer.routes().back().header.route_id, id);
  // The same request frame twice (a gateway repeating it): acted on once.
  hal::native::Codec codec;
  hal::CanFrame f;
  ASSERT_EQ(codec.encode(hal::native::PlnRouteReq{0xFF, hal::native::RouteRequestType::kResend}, 9, f),
            hal::native::EncodeStatus::kOk);
  rig->peer.send_raw(f);
  rig->peer.send_raw(f);
  rig->cycle();
  rig->cycle();
  EXPECT_EQ(g_app.counters().command_duplicates, 1U);
  EXPECT_EQ(g_app.counters().resends_on_request, 3U);
  // A corrupted request: counted as invalid, ignored.
  f.data[7] ^= 0xFFU;
  rig->peer.send_raw(f);
  rig->cycle();
  EXPECT_EQ(g_app.counters().command_invalid, 1U);
  EXPECT_EQ(g_app.counters().resends_on_request, 3U);
}

TEST_F(Transfer, BadAcksAreAnsweredWithUpToThreeResendsThenReported) {
  rig->peer.reject_next_transfers = 5;
  ASSERT_TRUE(rig->run_until([&] { return g_app.route_rejected(); }, 5.0)) << rig->log.dump();
  // The original transfer and three resends, all rejected.
  EXPECT_EQ(rig->peer.transfers_decided(), 4U);
  EXPECT_EQ(g_app.counters().resends_on_bad_ack, 3U);
  EXPECT_EQ(g_app.counters().acks_rejected, 4U);
  EXPECT_EQ(g_app.counters().routes_given_up, 1U);
  rig->run_s(1.2);
  EXPECT_EQ(rig->peer.transfers_decided(), 4U);  // no further resend on its own
  EXPECT_EQ(rig->peer.heartbeats().back().health, NodeHealth::kError);
  EXPECT_EQ(g_app.health(), NodeHealth::kError);
  // The 5 s re-broadcasts go on: the fifth transfer is rejected too (no
  // more resends), the sixth accepted: the report clears.
  ASSERT_TRUE(rig->run_until([&] { return g_app.route_acknowledged(); }, 12.0));
  EXPECT_EQ(rig->peer.transfers_decided(), 6U);
  EXPECT_EQ(g_app.counters().resends_on_bad_ack, 3U);
  EXPECT_FALSE(g_app.route_rejected());
  rig->run_s(1.2);
  EXPECT_EQ(rig->peer.heartbeats().back().health, NodeHealth::kOk);
  // An ACK for another route id changes nothing.
  hal::native::Codec codec;
  hal::CanFrame f;
  const hal::native::PlnRouteAck stale{static_cast<std::uint8_t>(g_app.active_route().route_id + 1U),
                                       hal::native::RouteAckStatus::kCrcError, 0, 0};
  ASSERT_EQ(codec.encode(stale, 3, f), hal::native::EncodeStatus::kOk);
  rig->peer.send_raw(f);
  rig->cycle();
  EXPECT_EQ(g_app.counters().acks_stale, 1U);
  EXPECT_EQ(g_app.counters().resends_on_bad_ack, 3U);
}

TEST_F(Transfer, PeriodicFramesAreDroppedOnRetryLaterAndCounted) {
  fly();
  rig->run_s(1.5);
  const auto dropped = g_app.counters().tx_dropped;
  const auto port_dropped = rig->app_port.counters().tx_dropped;
  const auto lost_a = rig->peer.limits_a_lost();
  const auto a_frames = rig->peer.limits_a().size();
  rig->app_port.force_tx_status(hal::TxStatus::kRetryLater, 4);
  rig->run_s(1.0);  // ~13 periodic frames are due in that second, no route frame
  EXPECT_EQ(g_app.counters().tx_dropped - dropped, 4U);
  EXPECT_EQ(rig->app_port.counters().tx_dropped - port_dropped, 4U);
  rig->run_s(0.5);
  // Dropped, not re-queued: the receiver sees a counter gap, and no burst of
  // old frames afterwards (one LIMITS_A per 100 ms).
  EXPECT_GE(rig->peer.limits_a_lost() - lost_a, 1U);
  EXPECT_LE(rig->peer.limits_a().size() - a_frames, 15U);
  bool reported = false;
  for (const auto& hb : rig->peer.heartbeats()) {
    reported = reported || hb.tx_overflow_seen;
  }
  EXPECT_TRUE(reported);
  // Only until the next heartbeat: one more heartbeat period (at most 1 s)
  // after the flagged one, the flag is clear.
  rig->run_s(1.5);
  EXPECT_FALSE(rig->peer.heartbeats().back().tx_overflow_seen);
  // kFailed is counted separately.
  const auto failed = g_app.counters().tx_failed;
  rig->app_port.force_tx_status(hal::TxStatus::kFailed, 3);
  rig->run_s(0.3);
  EXPECT_EQ(g_app.counters().tx_failed - failed, 3U);
  EXPECT_EQ(rig->app_port.counters().tx_failed, 3U);
}

// Answers kRetryLater for route frames (ids 0x320..0x323) a number of times.
class RouteFrameBackpressure final : public sim_bus::TxFaultHook {
 public:
  explicit RouteFrameBackpressure(int n) : remaining_(n) {}
  hal::TxStatus before_send(const hal::CanFrame& f, std::uint64_t) noexcept override {
    const std::uint32_t id = f.raw_id();
    if (id >= 0x320U && id <= 0x323U && remaining_ > 0) {
      --remaining_;
      ++refused_;
      return hal::TxStatus::kRetryLater;
    }
    return hal::TxStatus::kOk;
  }
  int refused() const { return refused_; }

 private:
  int remaining_;
  int refused_ = 0;
};

TEST_F(Transfer, RouteFramesAreRetriedWithBackoff) {
  RouteFrameBackpressure hook(3);
  rig->app_port.set_tx_fault_hook(&hook);
  fly();
  EXPECT_EQ(hook.refused(), 3);
  EXPECT_EQ(g_app.route_tx_counters().retries, 3U);
  EXPECT_EQ(g_app.route_tx_counters().transfers_failed, 0U);
  EXPECT_EQ(rig->peer.transfers_accepted(), 1U);  // complete despite the refusals
  EXPECT_EQ(rig->peer.assembler().counters().sequence_errors, 0U);
  rig->app_port.set_tx_fault_hook(nullptr);
}

TEST_F(Transfer, AnAbandonedTransferIsRecoveredByTheNextRebroadcast) {
  RouteFrameBackpressure hook(1000);  // far beyond the retries of one transfer
  rig->app_port.set_tx_fault_hook(&hook);
  ASSERT_TRUE(rig->run_until([&] { return g_app.route_tx_counters().transfers_failed > 0U; }, 5.0));
  EXPECT_GT(g_app.route_tx_counters().retries, 0U);
  EXPECT_EQ(rig->peer.transfers_accepted(), 0U);
  rig->app_port.set_tx_fault_hook(nullptr);
  ASSERT_TRUE(rig->run_until([&] { return rig->peer.transfers_accepted() == 1U; },
                             static_cast<double>(rig->cfg.route_rebroadcast_ns) * 1e-9 + 1.0));
  rig->cycle();  // the ACK reaches the planner in the next cycle
  EXPECT_TRUE(g_app.route_acknowledged());
}

TEST_F(Transfer, PublicationRatesFollowTheTable) {
  fly();
  rig->run_s(1.0);
  const std::size_t a0 = rig->peer.limits_a().size();
  const std::size_t b0 = rig->peer.limits_b().size();
  const std::size_t h0 = rig->peer.heartbeats().size();
  const auto epochs0 = g_app.counters().limits_epochs;
  rig->run_s(10.0);
  ASSERT_EQ(g_app.counters().limits_epochs, epochs0);  // steady limits: periodic frames only
  EXPECT_EQ(rig->peer.limits_a().size() - a0, 10U * 1000U / hal::native::message_def(MsgId::kPlnLimitsA).period_ms);
  EXPECT_EQ(rig->peer.limits_b().size() - b0, 10U * 1000U / hal::native::message_def(MsgId::kPlnLimitsB).period_ms);
  EXPECT_EQ(rig->peer.heartbeats().size() - h0, 10U);
  // Uptime counts seconds from the first step.
  const auto& hbs = rig->peer.heartbeats();
  for (std::size_t i = h0 + 1; i < hbs.size(); ++i) {
    EXPECT_EQ(hbs[i].uptime_s, hbs[i - 1].uptime_s + 1.0);
  }
  EXPECT_EQ(hbs.back().uptime_s, std::floor(static_cast<double>(g_app.uptime_ns()) * 1e-9));
}

TEST_F(Transfer, LimitsFramesCarryTheLiveLimits) {
  fly();
  rig->run_s(1.0);
  const perf_model::FlightLimits truth = fwtest::truth_flight_limits(rig->cfg, rig->peer.truth);
  const hal::native::PlnLimitsA& a = rig->peer.limits_a().back();
  const hal::native::PlnLimitsB& b = rig->peer.limits_b().back();
  // The planner computed from the frames' quantised values (power in 10 W
  // steps moves theta by up to ~0.02 deg); the signals add 0.005 deg.
  EXPECT_NEAR(a.theta_max_deg, truth.theta_max_rad * fwtest::kRadToDeg, 0.03);
  EXPECT_NEAR(a.beta_max_deg, truth.beta_max_rad * fwtest::kRadToDeg, 0.03);
  EXPECT_NEAR(a.l_min_m, truth.min_segment_m, 0.5);
  EXPECT_TRUE(a.limits_valid);
  EXPECT_FALSE(a.degraded);
  EXPECT_EQ(a.limits_source, hal::native::LimitsSource::kLive);
  EXPECT_NEAR(b.range_m, truth.range_m, 50.0);
  EXPECT_NEAR(b.endurance_s, truth.endurance_s, 15.0);
  EXPECT_NEAR(b.max_climb_rate_mps, truth.climb_rate_max_mps, 0.05);
  EXPECT_NEAR(b.planning_airspeed_mps, truth.cruise_speed_mps, 0.005);
  EXPECT_EQ(a.limits_epoch, b.limits_epoch);
}

TEST_F(Transfer, HeartbeatReportsStateHealthAndStaleInputs) {
  // Nothing on the bus yet but the planner: DEGRADED, every input stale.
  rig->peer.enable_all(false);
  rig->run_s(1.1);
  ASSERT_FALSE(rig->peer.heartbeats().empty());
  hal::native::PlnHeartbeat hb = rig->peer.heartbeats().back();
  EXPECT_EQ(hb.planner_state, PlannerState::kDegraded);
  EXPECT_EQ(hb.health, NodeHealth::kWarning);
  EXPECT_EQ(hb.can_error_state, hal::native::CanErrorState::kErrorActive);
  EXPECT_TRUE(hb.stale_eng_fast && hb.stale_air_data && hb.stale_nav && hb.stale_goal);
  EXPECT_FALSE(hb.holding_last_route || hb.tx_overflow_seen || hb.rx_drop_seen);
  // Everything arrives: INIT until the first route, then NOMINAL and OK.
  rig->peer.enable_all(true);
  fly();
  rig->run_s(2.0);
  hb = rig->peer.heartbeats().back();
  EXPECT_EQ(hb.planner_state, PlannerState::kNominal);
  EXPECT_EQ(hb.health, NodeHealth::kOk);
  EXPECT_FALSE(hb.stale_eng_fast || hb.stale_eng_temp || hb.stale_eng_aux || hb.stale_fuel || hb.stale_air_data ||
               hb.stale_air_speed || hb.stale_nav || hb.stale_goal);
  bool saw_init = false;
  for (const auto& h : rig->peer.heartbeats()) {
    saw_init = saw_init || h.planner_state == PlannerState::kInit;
  }
  EXPECT_TRUE(saw_init);
}

TEST(TwoPorts, TheSecondPortFeedsTheMonitorAndCommandsComeOnlyFromTheTxPort) {
  firmware::AppConfig cfg = fwtest::paper_config();
  cfg.telemetry.port_count = 2;
  cfg.telemetry.ports[1] = {true, false, false};  // a second native bus (e.g. a redundant one)
  fwtest::Rig rig(cfg, g_app);
  hal::ManualClock& clock = rig.clock;
  sim_bus::VirtualBus bus2(clock, "vcan1");
  sim_bus::VirtualPort& app2 = bus2.attach("planner2", fwtest::app_port_options());
  sim_bus::VirtualPort& other = bus2.attach("other");
  std::array<hal::CanPort*, 2> ports{&rig.app_port, &app2};
  ASSERT_EQ(g_app.init(cfg, ports, &rig.log), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  const auto transfers = g_app.counters().route_transfers;
  const auto frames1 = g_app.telemetry().port(1).frames;
  // A resend request on the second bus is telemetry-side traffic, not a command.
  hal::native::Codec codec;
  hal::CanFrame f;
  ASSERT_EQ(codec.encode(hal::native::PlnRouteReq{0xFF, hal::native::RouteRequestType::kResend}, 0, f),
            hal::native::EncodeStatus::kOk);
  (void)other.send(f);
  rig.cycle();
  rig.cycle();
  EXPECT_EQ(g_app.telemetry().port(1).frames, frames1 + 1U);
  EXPECT_EQ(g_app.counters().route_requests, 0U);
  EXPECT_EQ(g_app.counters().route_transfers, transfers);
  // Nothing is ever sent on the second port.
  EXPECT_EQ(app2.counters().tx_frames, 0U);
  // Its bus state is reported too.
  app2.enter_bus_off();
  rig.run_s(1.5);
  EXPECT_EQ(rig.peer.heartbeats().back().can_error_state, hal::native::CanErrorState::kBusOff);
  EXPECT_EQ(g_app.counters().bus_off_entries, 1U);
}

}  // namespace
