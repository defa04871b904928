// Lockstep (ManualClock, in-process bus): the engine loses 30 % of its power
// at 1000 m. Expectations come from outside the application:
//  - the health factor is the ratio the peer applied to its own lapse model;
//  - theta_max before / after is the model's published figure for UAV1 at
//    1000 m ISA, take-off mass (docs/performance-model.md section 6:
//    26.87 deg -> 16.65 deg after a 30 % power loss);
//  - the new route is checked by the independent route checker against limits
//    computed here from the truth the peer sent.
#include <gtest/gtest.h>

#include <cmath>

#include "expect.hpp"
#include "rig.hpp"

namespace {

using fwtest::kRadToDeg;
using hal::native::MsgId;
firmware::App g_app;

}  // namespace

TEST(Lockstep, ThirtyPercentPowerLossAtAltitudeDropsLimitsAndReplans) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  // Cruising at 1000 m, full tank (the model's design condition), flying
  // whatever route the planner sends at the planning airspeed.
  rig.peer.truth.up_m = 1000.0;
  rig.peer.truth.fuel_kg = perf_model::fuel_capacity_kg(rig.cfg.profile);
  rig.peer.follow_route = true;
  rig.peer.fly_planning_airspeed = false;  // hold altitude-independent TAS: the turn limit is not under test
  rig.peer.truth.tas_mps = 50.0;
  ASSERT_TRUE(rig.fly_to_first_route()) << rig.log.dump();
  // Level cruise at 1000 m: keep the truth at that altitude for the comparison.
  rig.peer.follow_route = false;
  rig.run_s(2.0);

  const perf_model::FlightLimits before = g_app.flight_limits();
  ASSERT_EQ(g_app.limits_mode(), firmware::LimitsMode::kLive);
  EXPECT_NEAR(before.health_factor, 1.0, 1e-3);  // the peer's lapse = the model's corrected (8)
  EXPECT_NEAR(before.theta_max_rad * kRadToDeg, 26.87, 0.05);
  const std::uint8_t route_before = g_app.active_route().route_id;
  const std::uint8_t epoch_before = g_app.limits_epoch();
  const auto replans_before = g_app.counters().replans_started;
  const auto routes_before = g_app.counters().routes_activated;
  const auto limits_changed_before = g_app.counters().replan_reasons[2];

  // The engine loses 30 %: from now on ENG_AUX carries 0.7 x the available power.
  rig.peer.truth.health = 0.7;
  const std::uint64_t aux_before = rig.peer.sent(MsgId::kEngAux);
  int cycles = 0;
  while (rig.peer.sent(MsgId::kEngAux) == aux_before && cycles < 20) {
    // Before the first frame that carries the loss, nothing may change.
    EXPECT_NEAR(g_app.flight_limits().health_factor, 1.0, 1e-3);
    rig.cycle();
    ++cycles;
  }
  ASSERT_GT(rig.peer.sent(MsgId::kEngAux), aux_before);
  // The cycle that received the frame has already recomputed and published.
  const perf_model::FlightLimits& after = g_app.flight_limits();
  EXPECT_NEAR(after.health_factor, 0.7, 2e-3);
  EXPECT_NEAR(after.theta_max_rad * kRadToDeg, 16.65, 0.05);
  EXPECT_LT(after.climb_rate_max_mps, before.climb_rate_max_mps);
  EXPECT_NE(g_app.limits_epoch(), epoch_before);
  ASSERT_FALSE(rig.peer.limits_a().empty());
  const hal::native::PlnLimitsA& a = rig.peer.limits_a().back();
  EXPECT_EQ(rig.peer.limits_a_times().back(), rig.clock.now_ns() - rig.step_ns);  // sent in that same cycle
  EXPECT_NEAR(a.theta_max_deg, 16.65, 0.06);
  EXPECT_EQ(a.limits_epoch, g_app.limits_epoch());
  // ... and started a replan for LIMITS_CHANGED in that same cycle.
  EXPECT_EQ(g_app.counters().replans_started, replans_before + 1U);
  EXPECT_EQ(g_app.counters().replan_reasons[2], limits_changed_before + 1U);

  // The replan completes and the autopilot receives and accepts the new route.
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().routes_activated > routes_before && g_app.route_acknowledged(); },
                            5.0))
      << rig.log.dump();
  const firmware::ActiveRoute& now_route = g_app.active_route();
  EXPECT_NE(now_route.route_id, route_before);
  EXPECT_EQ(now_route.bus_reason, hal::native::ReplanReason::kLimitsChanged);
  ASSERT_FALSE(rig.peer.routes().empty());
  const fwtest::RouteSeen& seen = rig.peer.routes().back();
  EXPECT_EQ(seen.header.route_id, now_route.route_id);
  EXPECT_EQ(seen.header.replan_reason, hal::native::ReplanReason::kLimitsChanged);
  EXPECT_EQ(seen.header.limits_epoch, g_app.limits_epoch());

  // The new route obeys the new limits (independent checker, limits from the truth).
  const planner::Limits truth_new = fwtest::truth_limits(rig.cfg, rig.peer.truth);
  planner::RouteCheck<firmware::kMaxRouteWaypoints> chk;
  planner::CheckOptions opt;
  opt.has_start_heading = now_route.has_start_heading;
  opt.start_heading_rad = now_route.start_heading_rad;
  EXPECT_TRUE(planner::check_route(rig.cfg.world, now_route.route, truth_new, opt, chk))
      << "violations 0x" << std::hex << chk.violations;
  // What the autopilot flies (the quantised copy) obeys them too, within the quantisation.
  EXPECT_TRUE(planner::check_route(rig.cfg.world, fwtest::to_route(seen), fwtest::widened(truth_new), opt, chk))
      << "violations 0x" << std::hex << chk.violations;
  // The theta bands the route was planned with are the dropped ones, less
  // the planning margin.
  const std::size_t b1000 = firmware::band_index(now_route.planned_limits, 1000.0);
  EXPECT_NEAR(now_route.planned_limits.bands[b1000].theta_max_rad,
              truth_new.bands[b1000].theta_max_rad - rig.cfg.planning_margin.theta_rad, 2e-4);
  EXPECT_LT(now_route.planned_limits.bands[b1000].theta_max_rad * kRadToDeg, 17.0);
}

// After a power loss the engine health calibration must survive the loss of
// its measurement: with ENG_AUX silent and the engine at part throttle there
// is no full-throttle power reading, and returning to health 1 would publish
// the healthy engine's (optimistic) limits.
TEST(Lockstep, HealthCalibrationIsHeldWhileUnmeasured) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  rig.peer.truth.up_m = 1000.0;
  rig.peer.truth.fuel_kg = perf_model::fuel_capacity_kg(rig.cfg.profile);
  rig.peer.truth.throttle_pct = 70.0;  // part throttle: shaft power does not calibrate
  rig.peer.fly_planning_airspeed = false;
  ASSERT_TRUE(rig.fly_to_first_route()) << rig.log.dump();
  rig.peer.truth.health = 0.7;
  rig.run_s(2.0);
  ASSERT_NEAR(g_app.flight_limits().health_factor, 0.7, 2e-3);
  const double theta_tired = g_app.flight_limits().theta_max_rad;

  rig.peer.enable(MsgId::kEngAux, false);  // the only full-throttle power source goes silent
  rig.run_s(3.0);                           // well past its 3-period stale timeout
  EXPECT_EQ(g_app.limits_mode(), firmware::LimitsMode::kLive);
  EXPECT_NEAR(g_app.flight_limits().health_factor, 0.7, 2e-3);
  EXPECT_NEAR(g_app.flight_limits().theta_max_rad, theta_tired, 1e-6);
  // Held from the cycle ENG_AUX went stale (3 x 200 ms) to the end of the 3 s.
  const auto expected_cycles = static_cast<std::uint64_t>((3.0 - 0.6 - 0.1) * 1e9 / static_cast<double>(rig.step_ns));
  EXPECT_GE(g_app.counters().health_held_cycles, expected_cycles);

  // A new measurement replaces the held value.
  rig.peer.truth.health = 0.9;
  rig.peer.enable(MsgId::kEngAux, true);
  rig.run_s(2.0);
  EXPECT_NEAR(g_app.flight_limits().health_factor, 0.9, 2e-3);
  const auto held = g_app.counters().health_held_cycles;
  rig.run_s(1.0);
  EXPECT_EQ(g_app.counters().health_held_cycles, held);
}
