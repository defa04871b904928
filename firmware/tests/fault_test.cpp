// Bus faults through the application (VirtualBus + scripted peer): bad CRC,
// wrong DLC, counter gap, duplicate, frozen counter, stale input, raw
// not-available values, error frames and bus-off, a flood of foreign 29-bit
// traffic. Each test ends with the fault counted (exact numbers where the
// test controls them), reported on the bus (heartbeat bits / health /
// LIMITS_A flags, decoded by the peer), no crash, and the last valid route
// still in force: same route id, bit-identical waypoints, no replan.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "rig.hpp"

namespace {

using engine_monitor::TelemetryMessage;
using hal::native::MsgId;
using hal::native::NodeHealth;
using hal::native::PlannerState;

firmware::App g_app;

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    rig = std::make_unique<fwtest::Rig>(fwtest::paper_config(), g_app);
    ASSERT_EQ(rig->init(), firmware::InitStatus::kOk);
    // A tired engine (80 % of its rated power): the limits depend on the live
    // power measurement, so telemetry that returns piecemeal after an outage
    // (ENG_FAST before ENG_AUX) gives different limits for a few cycles.
    rig->peer.truth.health = 0.8;
    ASSERT_TRUE(rig->fly_to_first_route()) << rig->log.dump();
    rig->run_s(2.0);
    ASSERT_EQ(g_app.state(), PlannerState::kNominal);
    ASSERT_EQ(g_app.health(), NodeHealth::kOk);
    route = g_app.active_route();
    replans = g_app.counters().replans_started;
    hb_seen = rig->peer.heartbeats().size();
    a_seen = rig->peer.limits_a().size();
  }

  void expect_route_kept() {
    const firmware::ActiveRoute& now = g_app.active_route();
    ASSERT_TRUE(now.valid);
    EXPECT_EQ(now.route_id, route.route_id);
    ASSERT_EQ(now.route.count, route.route.count);
    for (std::size_t i = 0; i < now.route.count; ++i) {
      EXPECT_EQ(now.route.points[i], route.route.points[i]) << "waypoint " << i;
    }
    EXPECT_EQ(g_app.counters().replans_started, replans);
    EXPECT_EQ(g_app.counters().no_solution, 0U);
  }

  // Heartbeats / LIMITS_A the peer decoded since SetUp (or since the last call).
  std::vector<hal::native::PlnHeartbeat> new_heartbeats() {
    const auto& all = rig->peer.heartbeats();
    std::vector<hal::native::PlnHeartbeat> out(all.begin() + static_cast<std::ptrdiff_t>(hb_seen), all.end());
    hb_seen = all.size();
    return out;
  }
  std::vector<hal::native::PlnLimitsA> new_limits_a() {
    const auto& all = rig->peer.limits_a();
    std::vector<hal::native::PlnLimitsA> out(all.begin() + static_cast<std::ptrdiff_t>(a_seen), all.end());
    a_seen = all.size();
    return out;
  }
  static bool any_health_at_least(const std::vector<hal::native::PlnHeartbeat>& hbs, NodeHealth h) {
    for (const auto& hb : hbs) {
      if (static_cast<int>(hb.health) >= static_cast<int>(h)) {
        return true;
      }
    }
    return false;
  }
  const engine_monitor::MessageCounters& counters(TelemetryMessage m) const { return g_app.telemetry().counters(m); }

  std::unique_ptr<fwtest::Rig> rig;
  firmware::ActiveRoute route;
  std::uint64_t replans = 0;
  std::size_t hb_seen = 0;
  std::size_t a_seen = 0;
};

TEST_F(Faults, BadCrcFramesAreDroppedCountedAndReported) {
  rig->peer.inject(MsgId::kEngAux, fwtest::Fault::kBadCrc, 2);  // 400 ms: below the 600 ms stale timeout
  rig->run_s(3.0);
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngAux).crc_errors, 2U);
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngAux).stale_events, 0U);
  EXPECT_EQ(g_app.limits_mode(), firmware::LimitsMode::kLive);
  const auto hbs = new_heartbeats();
  EXPECT_TRUE(any_health_at_least(hbs, NodeHealth::kWarning));  // the heartbeat after the fault
  EXPECT_EQ(hbs.back().health, NodeHealth::kOk);                // ... and only that one
  expect_route_kept();
}

TEST_F(Faults, WrongDlcIsRejectedCountedAndReported) {
  rig->peer.inject(MsgId::kAirData, fwtest::Fault::kWrongDlc, 2);  // 100 ms < 150 ms stale
  rig->run_s(3.0);
  EXPECT_EQ(counters(TelemetryMessage::kNativeAirData).dlc_errors, 2U);
  EXPECT_EQ(counters(TelemetryMessage::kNativeAirData).stale_events, 0U);
  EXPECT_TRUE(any_health_at_least(new_heartbeats(), NodeHealth::kWarning));
  expect_route_kept();
}

TEST_F(Faults, CounterGapCountsTheLostFramesAndKeepsTheData) {
  const auto accepted = counters(TelemetryMessage::kNativeEngFast).accepted;
  rig->peer.inject(MsgId::kEngFast, fwtest::Fault::kCounterGap, 1);
  rig->run_s(2.0);
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngFast).lost, 3U);
  // The frame after the gap is accepted: every frame sent in 2 s arrived.
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngFast).accepted - accepted, 40U);
  EXPECT_TRUE(any_health_at_least(new_heartbeats(), NodeHealth::kWarning));
  expect_route_kept();
}

TEST_F(Faults, DuplicatesAreDroppedAndCounted) {
  rig->peer.inject(MsgId::kEngFast, fwtest::Fault::kDuplicate, 3);
  rig->run_s(2.0);
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngFast).duplicates, 3U);
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngFast).lost, 0U);
  EXPECT_TRUE(any_health_at_least(new_heartbeats(), NodeHealth::kWarning));
  expect_route_kept();
}

TEST_F(Faults, FrozenCounterMakesTheInputStaleAndIsReportedFrozen) {
  rig->peer.inject(MsgId::kEngTemp, fwtest::Fault::kFreezeCounter, 15);  // 3 s of a stuck sender
  rig->run_s(2.0);
  const auto& c = counters(TelemetryMessage::kNativeEngTemp);
  EXPECT_GE(c.duplicates, 9U);
  EXPECT_EQ(c.frozen_events, 1U);
  EXPECT_NE(g_app.telemetry().fault_summary().frozen_mask & engine_monitor::bit(TelemetryMessage::kNativeEngTemp),
            0U);
  auto hbs = new_heartbeats();
  ASSERT_FALSE(hbs.empty());
  EXPECT_TRUE(hbs.back().stale_eng_temp);
  EXPECT_FALSE(hbs.back().stale_eng_fast);
  rig->run_s(3.0);  // the sender recovers
  hbs = new_heartbeats();
  EXPECT_FALSE(hbs.back().stale_eng_temp);
  EXPECT_EQ(c.frozen_events, 1U);
  expect_route_kept();
}

TEST_F(Faults, StaleInputsAreFlaggedAndTheRouteIsKept) {
  rig->peer.enable(MsgId::kAirSpeed, false);
  rig->peer.enable(MsgId::kEngTemp, false);
  rig->run_s(2.0);
  EXPECT_EQ(counters(TelemetryMessage::kNativeAirSpeed).stale_events, 1U);
  EXPECT_TRUE(std::isnan(g_app.filtered_tas_mps()));  // no live TAS: the model turns at the cruise speed
  auto hbs = new_heartbeats();
  ASSERT_FALSE(hbs.empty());
  EXPECT_TRUE(hbs.back().stale_air_speed);
  EXPECT_TRUE(hbs.back().stale_eng_temp);
  EXPECT_FALSE(hbs.back().stale_air_data);
  EXPECT_EQ(g_app.limits_mode(), firmware::LimitsMode::kLive);  // neither is needed for the limits
  // Navigation lost: the planner cannot plan, says DEGRADED, keeps the route.
  rig->peer.enable(MsgId::kNavPos, false);
  rig->peer.enable(MsgId::kNavAlt, false);
  rig->peer.enable(MsgId::kNavVel, false);
  rig->run_s(3.0);
  hbs = new_heartbeats();
  EXPECT_TRUE(hbs.back().stale_nav);
  EXPECT_EQ(hbs.back().planner_state, PlannerState::kDegraded);
  EXPECT_EQ(hbs.back().health, NodeHealth::kWarning);
  rig->peer.enable_all(true);
  rig->run_s(2.0);
  hbs = new_heartbeats();
  EXPECT_FALSE(hbs.back().stale_nav);
  EXPECT_FALSE(hbs.back().stale_air_speed);
  EXPECT_EQ(hbs.back().planner_state, PlannerState::kNominal);
  expect_route_kept();
}

TEST_F(Faults, RawNotAvailableValuesBecomeNaNAndAreCounted) {
  rig->peer.inject(MsgId::kEngFast, fwtest::Fault::kNotAvailable, 10);
  rig->peer.inject(MsgId::kAirSpeed, fwtest::Fault::kNotAvailable, 5);
  rig->run_s(0.2);
  EXPECT_TRUE(std::isnan(g_app.telemetry().state().engine_speed_rpm));
  EXPECT_TRUE(std::isnan(g_app.telemetry().state().shaft_power_w));
  rig->run_s(2.0);
  // EngineSpeed, ShaftPower and Throttle of 10 frames, both airspeeds and the wind of 5.
  EXPECT_EQ(counters(TelemetryMessage::kNativeEngFast).not_available, 30U);
  EXPECT_EQ(counters(TelemetryMessage::kNativeAirSpeed).not_available, 15U);
  // The available power comes from ENG_AUX: the limits stayed live throughout.
  EXPECT_EQ(g_app.counters().fallback_entries, 0U);
  EXPECT_FALSE(std::isnan(g_app.telemetry().state().engine_speed_rpm));
  expect_route_kept();
}

TEST_F(Faults, ControllerErrorFramesAreReportedInTheHeartbeat) {
  std::array<std::uint8_t, 8> data{};
  data[1] = hal::kCanErrCrtlTxPassive;
  rig->app_port.inject_controller_error(hal::kCanErrCrtl, data);
  rig->run_s(1.5);
  EXPECT_EQ(rig->app_port.bus_state(), hal::BusState::kErrorPassive);
  auto hbs = new_heartbeats();
  ASSERT_FALSE(hbs.empty());
  EXPECT_EQ(hbs.back().can_error_state, hal::native::CanErrorState::kErrorPassive);
  EXPECT_EQ(hbs.back().health, NodeHealth::kWarning);
  EXPECT_GE(g_app.telemetry().fault_summary().error_frames, 1U);
  rig->app_port.restart();  // RESTARTED with CRTL_ACTIVE
  rig->run_s(2.5);
  hbs = new_heartbeats();
  EXPECT_EQ(hbs.back().can_error_state, hal::native::CanErrorState::kErrorActive);
  EXPECT_EQ(hbs.back().health, NodeHealth::kOk);
  expect_route_kept();
}

TEST_F(Faults, BusOffIsSurvivedReportedAndRecovered) {
  const auto transfers = g_app.counters().route_transfers;
  const auto dropped = g_app.counters().tx_dropped;
  rig->app_port.enter_bus_off();
  rig->run_s(2.0);
  EXPECT_EQ(g_app.counters().bus_off_entries, 1U);
  EXPECT_GT(g_app.counters().tx_dropped, dropped);  // periodic frames dropped and counted, not queued
  EXPECT_GE(rig->app_port.counters().tx_dropped, g_app.counters().tx_dropped);
  EXPECT_EQ(g_app.state(), PlannerState::kDegraded);  // nothing received: nav and engine data stale
  EXPECT_EQ(g_app.health(), NodeHealth::kError);
  EXPECT_EQ(g_app.counters().replans_started, replans);  // no plan while the route cannot be sent
  const std::size_t hb_before = rig->peer.heartbeats().size();
  EXPECT_EQ(new_heartbeats().size(), 0U);  // nothing gets out
  rig->app_port.restart();
  rig->run_s(3.0);
  EXPECT_EQ(g_app.counters().bus_recoveries, 1U);
  const auto hbs = new_heartbeats();
  ASSERT_GT(rig->peer.heartbeats().size(), hb_before);
  // The first heartbeat after the outage reports it; later ones are clean.
  EXPECT_EQ(hbs.front().can_error_state, hal::native::CanErrorState::kBusOff);
  EXPECT_TRUE(hbs.front().tx_overflow_seen);
  EXPECT_EQ(hbs.back().can_error_state, hal::native::CanErrorState::kErrorActive);
  EXPECT_EQ(hbs.back().planner_state, PlannerState::kNominal);
  // The route went out again right after the recovery and was accepted.
  EXPECT_GT(g_app.counters().route_transfers, transfers);
  EXPECT_EQ(rig->peer.routes().back().header.route_id, route.route_id);
  EXPECT_TRUE(g_app.route_acknowledged());
  expect_route_kept();
}

TEST_F(Faults, LinkDownIsSurvivedReportedAndRecovered) {
  const auto transfers = g_app.counters().route_transfers;
  rig->app_port.set_link_up(false);  // ENETDOWN: send() kFailed, receive() kError
  rig->run_s(2.0);
  EXPECT_EQ(g_app.counters().link_down_entries, 1U);
  EXPECT_GT(g_app.counters().tx_failed, 0U);
  EXPECT_GT(g_app.counters().rx_errors, 0U);
  EXPECT_EQ(g_app.health(), NodeHealth::kError);
  EXPECT_EQ(g_app.counters().replans_started, replans);
  EXPECT_EQ(new_heartbeats().size(), 0U);
  rig->app_port.set_link_up(true);
  rig->run_s(3.0);
  EXPECT_EQ(g_app.counters().bus_recoveries, 1U);
  const auto hbs = new_heartbeats();
  ASSERT_FALSE(hbs.empty());
  EXPECT_EQ(hbs.front().can_error_state, hal::native::CanErrorState::kLinkDown);
  EXPECT_EQ(hbs.back().can_error_state, hal::native::CanErrorState::kErrorActive);
  EXPECT_EQ(hbs.back().health, NodeHealth::kOk);
  EXPECT_GT(g_app.counters().route_transfers, transfers);
  EXPECT_EQ(rig->peer.routes().back().header.route_id, route.route_id);
  expect_route_kept();
}

TEST_F(Faults, FloodOfForeignExtendedFramesIsCountedAndHarmless) {
  const auto foreign0 = g_app.telemetry().port(0).foreign_extended;
  // 300 29-bit frames per 50 ms cycle for 2 s (6000 frames/s: a saturated bus).
  std::uint64_t flood = 0;
  for (int k = 0; k < 40; ++k) {
    for (int i = 0; i < 300; ++i) {
      hal::CanFrame f;
      f.id = hal::kCanEffFlag | (0x18FF0000U + static_cast<std::uint32_t>(i));
      f.len = 8;
      rig->peer.send_raw(f);
      ++flood;
    }
    rig->cycle();
  }
  EXPECT_EQ(g_app.telemetry().port(0).foreign_extended - foreign0, flood);  // every one seen and classified
  EXPECT_EQ(g_app.counters().rx_budget_hits, 0U);
  EXPECT_EQ(rig->app_port.counters().rx_overflow, 0U);
  EXPECT_EQ(g_app.counters().fallback_entries, 0U);
  // A burst larger than the socket queue: frames are lost (and reported),
  // the receive budget is hit (and counted), the rest waits for the next cycle.
  for (int i = 0; i < 3000; ++i) {
    hal::CanFrame f;
    f.id = hal::kCanEffFlag | 0x0CFE6C00U;
    f.len = 8;
    rig->peer.send_raw(f);
  }
  rig->run_s(2.0);
  EXPECT_GT(rig->app_port.counters().rx_overflow, 0U);
  EXPECT_GE(g_app.counters().rx_budget_hits, 1U);
  bool rx_drop_reported = false;
  for (const auto& hb : new_heartbeats()) {
    rx_drop_reported = rx_drop_reported || hb.rx_drop_seen;
  }
  EXPECT_TRUE(rx_drop_reported);
  rig->run_s(2.0);
  EXPECT_EQ(g_app.state(), PlannerState::kNominal);
  // The budget hit repeats every cycle of the burst; the log says it at most
  // once per log_min_interval_ns and counts the rest.
  EXPECT_LE(rig->log.count(firmware::LogEvent::kRxBudget), 2U);
  if (g_app.counters().rx_budget_hits > 1U) {
    EXPECT_GT(g_app.log_suppressed(), 0U);
  }
  expect_route_kept();
}

TEST_F(Faults, NativeBlockFilterKeepsTheFloodOutOfTheApplication) {
  // What the SocketCAN backend installs (hal::socketcan::native_block_filter).
  const sim_bus::RxFilter f{0x300U, hal::kCanEffFlag | hal::kCanRtrFlag | 0x7C0U};
  ASSERT_EQ(rig->app_port.set_filters(std::span<const sim_bus::RxFilter>(&f, 1)), sim_bus::BusStatus::kOk);
  const auto extended0 = g_app.telemetry().port(0).foreign_extended;
  const auto wire0 = rig->bus.frames_on_wire();
  for (int k = 0; k < 20; ++k) {
    for (int i = 0; i < 500; ++i) {
      hal::CanFrame x;
      x.id = hal::kCanEffFlag | (0x00000300U + (static_cast<std::uint32_t>(i) << 11U));  // low 11 bits = 0x300
      x.len = 8;
      rig->peer.send_raw(x);
    }
    rig->cycle();
  }
  EXPECT_GE(rig->bus.frames_on_wire() - wire0, 10000U);
  EXPECT_EQ(g_app.telemetry().port(0).foreign_extended, extended0);  // not one reached the application
  EXPECT_EQ(rig->app_port.counters().rx_overflow, 0U);
  EXPECT_EQ(g_app.counters().rx_budget_hits, 0U);
  expect_route_kept();
}

}  // namespace
