// Replan decisions through the application on the in-process bus: start of
// flight, hysteresis, new goal (also during a plan), route violation below
// the hysteresis, fallback entered / left, no route -> hold + retry on the
// next change, REPLAN_NOW, time slicing, start below the clearance.
// Expected limits come from the truth the peer sends (support/expect.hpp);
// routes are checked with the independent route checker.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "expect.hpp"
#include "rig.hpp"

namespace {

using fwtest::kRadToDeg;
using hal::native::MsgId;
using hal::native::PlannerState;
using hal::native::ReplanReason;
namespace rr = firmware::replan_reason;

firmware::App g_app;
firmware::App g_app_b;

std::size_t bit_index(std::uint16_t bit) {
  std::size_t i = 0;
  while (i < 16U && (bit >> i) != 1U) {
    ++i;
  }
  return i;
}

std::uint64_t reason_count(const firmware::App& app, std::uint16_t bit) {
  return app.counters().replan_reasons[bit_index(bit)];
}

TEST(Decision, NoPlanWithoutTelemetryThenStartOfFlightOnceInputsSettle) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  rig.peer.enable_all(false);
  rig.run_s(3.0);
  EXPECT_EQ(g_app.counters().replans_started, 0U);
  EXPECT_EQ(g_app.state(), PlannerState::kDegraded);
  ASSERT_GE(rig.peer.heartbeats().size(), 3U);
  const hal::native::PlnHeartbeat& hb = rig.peer.heartbeats().back();
  EXPECT_EQ(hb.planner_state, PlannerState::kDegraded);
  EXPECT_TRUE(hb.stale_eng_fast && hb.stale_eng_temp && hb.stale_eng_aux && hb.stale_fuel && hb.stale_air_data &&
              hb.stale_air_speed && hb.stale_nav && hb.stale_goal);
  ASSERT_FALSE(rig.peer.limits_a().empty());
  EXPECT_TRUE(rig.peer.limits_a().back().degraded);
  EXPECT_EQ(rig.peer.limits_a().back().limits_source, hal::native::LimitsSource::kFallbackTable);

  // Telemetry arrives, but no goal on the bus: the scenario's goal is used,
  // after the inputs have been stable for inputs_settle_ns.
  rig.peer.truth.send_goal = false;
  rig.peer.enable_all(true);
  rig.cycle();
  const std::uint64_t live_at = rig.clock.now_ns() - rig.step_ns;
  ASSERT_EQ(g_app.limits_mode(), firmware::LimitsMode::kLive);
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().replans_started > 0U; }, 3.0));
  const std::uint64_t plan_at = rig.clock.now_ns() - rig.step_ns;
  EXPECT_GE(plan_at - live_at, rig.cfg.inputs_settle_ns);
  EXPECT_LT(plan_at - live_at, rig.cfg.inputs_settle_ns + 2U * rig.step_ns);
  EXPECT_EQ(reason_count(g_app, rr::kStartOfFlight), 1U);
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().valid; }, 3.0));
  const firmware::ActiveRoute& r = g_app.active_route();
  EXPECT_EQ(r.bus_reason, ReplanReason::kStartOfFlight);
  EXPECT_EQ(r.route.points[r.route.count - 1U], rig.cfg.default_goal_m);
  EXPECT_EQ(r.route.points[0], planner::Vec3(2000.0, 1000.0, 500.0));  // from the nav position
  EXPECT_TRUE(fwtest::route_ok(rig.cfg.world, r.route, fwtest::truth_limits(rig.cfg, rig.peer.truth),
                               fwtest::start_options(r), nullptr));
  rig.run_s(1.0);
  EXPECT_EQ(g_app.state(), PlannerState::kNominal);

  // A goal on the bus that differs from the scenario's: NEW_GOAL.
  rig.peer.truth.send_goal = true;
  rig.peer.truth.goal_east_m = 6500.0;
  rig.peer.truth.goal_north_m = 7500.0;
  rig.peer.truth.goal_up_m = 900.0;
  rig.peer.truth.goal_id = 7;
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().route_id != r.route_id; }, 5.0)) << rig.log.dump();
  const firmware::ActiveRoute& r2 = g_app.active_route();
  EXPECT_EQ(r2.bus_reason, ReplanReason::kNewGoal);
  EXPECT_EQ(r2.route.points[r2.route.count - 1U], planner::Vec3(6500.0, 7500.0, 900.0));
  EXPECT_EQ(reason_count(g_app, rr::kNewGoal), 1U);
}

TEST(Decision, HysteresisDecidesWhetherALimitsChangeReplans) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  rig.run_s(1.0);
  const planner::Box& box = rig.cfg.world.box();
  const planner::Limits ref = fwtest::truth_limits(rig.cfg, rig.peer.truth);

  // 1 % less power: every band moves by less than 0.5 deg (checked here) -> no replan.
  fwtest::Truth t = rig.peer.truth;
  t.health = 0.99;
  const fwtest::BandDelta small = fwtest::band_delta(fwtest::truth_limits(rig.cfg, t), ref, box);
  ASSERT_LT(small.theta_rad, rig.cfg.hysteresis.theta_rad);
  ASSERT_LT(small.beta_rad, rig.cfg.hysteresis.beta_rad);
  rig.peer.truth.health = 0.99;
  const auto replans = g_app.counters().replans_started;
  const auto epochs = g_app.counters().limits_epochs;
  rig.run_s(3.0);
  EXPECT_EQ(g_app.counters().replans_started, replans);
  EXPECT_EQ(g_app.counters().limits_epochs, epochs);  // the epoch follows the same threshold

  // 5 % less power: some band moves by more than 0.5 deg -> replan, new epoch.
  t.health = 0.95;
  const fwtest::BandDelta big = fwtest::band_delta(fwtest::truth_limits(rig.cfg, t), ref, box);
  ASSERT_GT(big.theta_rad, rig.cfg.hysteresis.theta_rad);
  rig.peer.truth.health = 0.95;
  rig.run_s(0.5);
  EXPECT_EQ(g_app.counters().replans_started, replans + 1U);
  EXPECT_EQ(reason_count(g_app, rr::kLimitsChanged), 1U);
  EXPECT_EQ(g_app.counters().limits_epochs, epochs + 1U);

  // Range: 3 % less fuel stays inside the 5 % hysteresis, 7 % more does not.
  rig.run_s(1.0);
  const auto replans2 = g_app.counters().replans_started;
  const double range0 = fwtest::truth_limits(rig.cfg, rig.peer.truth).range_m;
  t = rig.peer.truth;
  t.fuel_kg *= 0.97;
  ASSERT_LT(std::fabs(fwtest::truth_limits(rig.cfg, t).range_m - range0), rig.cfg.hysteresis.range_fraction * range0);
  rig.peer.truth.fuel_kg = t.fuel_kg;
  rig.run_s(3.0);
  EXPECT_EQ(g_app.counters().replans_started, replans2);
  t.fuel_kg *= 0.93;
  ASSERT_GT(std::fabs(fwtest::truth_limits(rig.cfg, t).range_m - range0), rig.cfg.hysteresis.range_fraction * range0);
  rig.peer.truth.fuel_kg = t.fuel_kg;
  rig.run_s(0.5);
  EXPECT_EQ(g_app.counters().replans_started, replans2 + 1U);
  EXPECT_EQ(reason_count(g_app, rr::kLimitsChanged), 2U);
}

TEST(Decision, NewGoalDuringAPlanAbortsItAndThePlanGoesToTheNewGoal) {
  firmware::AppConfig cfg = fwtest::paper_config();
  cfg.plan_ops_per_step = 2000;  // the first plan (about 90 000 operations) then spans many cycles
  fwtest::Rig rig(cfg, g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.run_until([&] { return g_app.planning(); }, 3.0));
  rig.run_s(0.2);
  ASSERT_TRUE(g_app.planning());
  rig.peer.truth.goal_east_m = 7500.0;
  rig.peer.truth.goal_north_m = 6000.0;
  rig.peer.truth.goal_id = 2;
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().valid; }, 10.0)) << rig.log.dump();
  EXPECT_EQ(g_app.counters().replans_aborted, 1U);
  EXPECT_EQ(g_app.counters().replans_started, 2U);
  const firmware::ActiveRoute& r = g_app.active_route();
  EXPECT_EQ(r.route.points[r.route.count - 1U], planner::Vec3(7500.0, 6000.0, 800.0));
  EXPECT_EQ(r.bus_reason, ReplanReason::kNewGoal);
  EXPECT_GT(g_app.counters().plan_steps, 10U);
}

// A hysteresis so wide that no limits change replans by itself.
firmware::AppConfig wide_hysteresis_config() {
  firmware::AppConfig cfg = fwtest::paper_config();
  cfg.hysteresis.theta_rad = 40.0 / kRadToDeg;
  cfg.hysteresis.beta_rad = 40.0 / kRadToDeg;
  cfg.hysteresis.range_fraction = 0.9;
  return cfg;
}

TEST(Decision, RouteViolationStartsAReplanEvenBelowTheHysteresis) {
  fwtest::Rig rig(wide_hysteresis_config(), g_app);
  const firmware::AppConfig& cfg = rig.cfg;
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  rig.run_s(1.0);
  const firmware::ActiveRoute before = g_app.active_route();
  // A sick engine (43 %): the climb limits fall below the route's first climb
  // (checked here with the independent checker).
  rig.peer.truth.health = 0.43;
  const planner::Limits sick = fwtest::truth_limits(rig.cfg, rig.peer.truth);
  std::uint32_t violations = 0;
  ASSERT_FALSE(fwtest::route_ok(rig.cfg.world, before.route, sick, planner::CheckOptions{}, &violations));
  ASSERT_NE(violations & planner::kViolationClimb, 0U);
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().replans_started == 2U && !g_app.planning(); },
                            1.0 + static_cast<double>(cfg.violation_check_period_ns) * 1e-9))
      << rig.log.dump();
  EXPECT_EQ(reason_count(g_app, rr::kRouteViolates), 1U);
  EXPECT_EQ(reason_count(g_app, rr::kLimitsChanged), 0U);
  EXPECT_GE(g_app.counters().violations_found, 1U);
  const firmware::ActiveRoute& now = g_app.active_route();
  if (now.route_id != before.route_id) {
    EXPECT_EQ(now.bus_reason, ReplanReason::kRouteViolatesLimits);
    EXPECT_TRUE(fwtest::route_ok(rig.cfg.world, now.route, sick, fwtest::start_options(now), &violations))
        << std::hex << violations;
  } else {
    EXPECT_TRUE(g_app.holding_last_route());  // no route under the new limits: the old one stays
  }
  // Known bad, nothing changed since: no further attempts (not every cycle).
  const auto attempts = g_app.counters().replans_started;
  rig.run_s(3.0);
  EXPECT_EQ(g_app.counters().replans_started, attempts);
}

// Off the route: an aircraft far below its climbing route cannot make the
// climb to the next waypoint from where it is. The App checks the route as it
// must now be flown and replans from the aircraft; a few metres below (within
// AppConfig::rejoin_below_m) it keeps the route.
TEST(Decision, FarBelowAClimbingRouteReplansFromTheAircraft) {
  // No limits change replans by itself (the engine is made weaker below).
  fwtest::Rig rig(wide_hysteresis_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  rig.run_s(1.0);
  const firmware::ActiveRoute before = g_app.active_route();
  const planner::DefaultWorld& w = rig.cfg.world;
  const double l_min = fwtest::truth_limits(rig.cfg, rig.peer.truth).min_segment_m;
  // A climbing segment long enough that a point on it still has its end
  // waypoint more than l_min ahead.
  std::size_t seg = before.route.count;
  for (std::size_t i = 0; i + 1 < before.route.count; ++i) {
    const planner::Vec3 d = before.route.points[i + 1] - before.route.points[i];
    if (d.z() > 1.0 && std::hypot(d.x(), d.y()) > 1.1 * l_min) {
      seg = i;
      break;
    }
  }
  ASSERT_LT(seg, before.route.count) << "the seed route has no long climbing segment";
  planner::DefaultRoute rest{};
  for (std::size_t i = seg; i < before.route.count; ++i) {
    rest.points[rest.count++] = before.route.points[i];
  }
  // The weakest engine under which the route from that segment still fits:
  // the route keeps the limits, only the aircraft's place will not.
  double health = 1.0;
  for (double h = 1.0; h >= 0.3; h -= 0.005) {
    fwtest::Truth t = rig.peer.truth;
    t.health = h;
    if (!fwtest::route_ok(w, rest, fwtest::truth_limits(rig.cfg, t), planner::CheckOptions{}, nullptr)) {
      break;
    }
    health = h;
  }
  rig.peer.truth.health = health;
  const planner::Limits limits = fwtest::truth_limits(rig.cfg, rig.peer.truth);
  const planner::Vec3 a = before.route.points[seg];
  const planner::Vec3 b = before.route.points[seg + 1];
  const double seg_h_m = std::hypot(b.x() - a.x(), b.y() - a.y());
  const planner::Vec3 on_route = a + (b - a) * (1.0 - 1.02 * l_min / seg_h_m);
  const double h_m = std::hypot(b.x() - on_route.x(), b.y() - on_route.y());
  // Deep enough below that the straight climb to b is 2 deg steeper than the
  // climb limit of every band it can cross (400 m below the route up to b).
  double theta_max = limits.band_count == 0U ? limits.theta_max_rad : 0.0;
  for (std::size_t k = 0; k < limits.band_count; ++k) {
    const double lo_m = limits.band_base_m + static_cast<double>(k) * limits.band_step_m;
    if (lo_m + limits.band_step_m >= on_route.z() - 400.0 && lo_m <= b.z()) {
      theta_max = std::max(theta_max, limits.bands[k].theta_max_rad);
    }
  }
  const double deficit_m = h_m * std::tan(theta_max + 2.0 / kRadToDeg) - (b.z() - on_route.z());
  ASSERT_GT(deficit_m, rig.cfg.rejoin_below_m);
  const planner::Vec3 low(on_route.x(), on_route.y(), on_route.z() - deficit_m);
  ASSERT_GT(low.z(), w.terrain_m(low.x(), low.y()) + w.clearance_m())
      << "the test point must be flyable (health " << health << ", deficit " << deficit_m << " m)";
  // Independent oracle: the route from that point on, checked by the planner's
  // route checker, breaks the climb limit.
  planner::DefaultRoute flown{};
  flown.points[flown.count++] = low;
  for (std::size_t i = seg + 1; i < before.route.count; ++i) {
    flown.points[flown.count++] = before.route.points[i];
  }
  std::uint32_t violations = 0;
  ASSERT_FALSE(fwtest::route_ok(w, flown, limits, planner::CheckOptions{}, &violations));
  ASSERT_NE(violations & planner::kViolationClimb, 0U);

  // A few metres below the same point: the route is kept.
  rig.peer.truth.east_m = on_route.x();
  rig.peer.truth.north_m = on_route.y();
  rig.peer.truth.up_m = on_route.z() - 0.5 * rig.cfg.rejoin_below_m;
  const double heading_deg = std::atan2(b.x() - a.x(), b.y() - a.y()) * kRadToDeg;
  rig.peer.truth.heading_deg = heading_deg;
  rig.run_s(3.0);
  EXPECT_EQ(g_app.counters().replans_started, 1U) << rig.log.dump();
  EXPECT_EQ(g_app.counters().flown_checks, 0U);
  EXPECT_EQ(g_app.active_route().route_id, before.route_id);

  // Far below: a replan from where the aircraft is.
  rig.peer.truth.up_m = low.z();
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().replans_started == 2U && !g_app.planning(); },
                            1.0 + static_cast<double>(rig.cfg.violation_check_period_ns) * 1e-9))
      << rig.log.dump();
  EXPECT_GE(g_app.counters().flown_checks, 1U);
  EXPECT_GE(g_app.counters().violations_found, 1U);
  EXPECT_EQ(reason_count(g_app, rr::kRouteViolates), 1U);
  const firmware::ActiveRoute& now = g_app.active_route();
  if (now.route_id != before.route_id) {
    EXPECT_EQ(now.bus_reason, ReplanReason::kRouteViolatesLimits);
    EXPECT_NEAR((now.route.points[0] - low).norm(), 0.0, 0.5);  // nav quantisation
    EXPECT_TRUE(fwtest::route_ok(w, now.route, limits, fwtest::start_options(now), &violations))
        << std::hex << violations;
  } else {
    EXPECT_TRUE(g_app.holding_last_route());
  }
}

TEST(Decision, FallbackWithoutARouteHoldsTheLiveRouteUntilTelemetryReturns) {
  firmware::AppConfig cfg = fwtest::paper_config();
  // A fallback table whose range is shorter than the way left to the goal:
  // no route can exist under it (the straight line is a lower bound on the
  // length of every route), whatever the planner does.
  cfg.profile.fallback.range_m = 3000.0;
  fwtest::Rig rig(cfg, g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  rig.run_s(1.0);
  const firmware::ActiveRoute first = g_app.active_route();
  {
    const fwtest::Truth& t = rig.peer.truth;
    const double to_goal_m = std::hypot(t.goal_east_m - t.east_m, t.goal_north_m - t.north_m, t.goal_up_m - t.up_m);
    ASSERT_GT(to_goal_m, cfg.profile.fallback.range_m);
  }
  // The engine ECU goes silent: no power, no engine state -> degraded.
  rig.peer.enable(MsgId::kEngFast, false);
  rig.peer.enable(MsgId::kEngAux, false);
  ASSERT_TRUE(rig.run_until([&] { return g_app.limits_mode() == firmware::LimitsMode::kFallback; }, 2.0));
  const std::uint64_t fallback_at = rig.clock.now_ns() - rig.step_ns;
  EXPECT_EQ(g_app.state(), PlannerState::kDegraded);
  EXPECT_TRUE(rig.peer.limits_a().back().degraded);
  EXPECT_EQ(rig.peer.limits_a().back().limits_source, hal::native::LimitsSource::kFallbackTable);
  // After the settle time: a plan under the fallback table, which admits no
  // route, so the live route stays in force and the heartbeat says so.
  ASSERT_TRUE(rig.run_until([&] { return reason_count(g_app, rr::kFallbackEntered) == 1U && !g_app.planning(); },
                            3.0));
  EXPECT_GE(rig.clock.now_ns() - rig.step_ns - fallback_at, rig.cfg.inputs_settle_ns);
  EXPECT_TRUE(g_app.holding_last_route());
  EXPECT_EQ(g_app.active_route().route_id, first.route_id);
  rig.run_s(1.5);
  EXPECT_TRUE(rig.peer.heartbeats().back().holding_last_route);
  EXPECT_EQ(rig.peer.heartbeats().back().planner_state, PlannerState::kNoSolution);
  const auto attempts = g_app.counters().replans_started;
  rig.run_s(3.0);
  EXPECT_EQ(g_app.counters().replans_started, attempts);  // nothing changed: no retry yet
  // The ECU comes back: live again, settled -> "fallback left" -> a live route.
  rig.peer.enable_all(true);
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().route_id != first.route_id; }, 4.0)) << rig.log.dump();
  EXPECT_EQ(reason_count(g_app, rr::kFallbackLeft), 1U);
  EXPECT_EQ(g_app.active_route().bus_reason, ReplanReason::kLimitsChanged);
  EXPECT_EQ(g_app.active_route().planned_mode, firmware::LimitsMode::kLive);
  EXPECT_FALSE(g_app.no_solution());
  rig.run_s(1.5);
  EXPECT_EQ(rig.peer.heartbeats().back().planner_state, PlannerState::kNominal);
}

TEST(Decision, FallbackEnteredReplansUnderTheFallbackTable) {
  firmware::AppConfig cfg = fwtest::paper_config();
  cfg.profile.fallback.max_climb_rad = 20.0 / kRadToDeg;  // a table this terrain can be flown with
  fwtest::Rig rig(cfg, g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  rig.run_s(1.0);
  const std::uint8_t first = g_app.active_route().route_id;
  rig.peer.enable(MsgId::kEngFast, false);
  rig.peer.enable(MsgId::kEngAux, false);
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().route_id != first; }, 4.0)) << rig.log.dump();
  const firmware::ActiveRoute& fb = g_app.active_route();
  EXPECT_EQ(fb.bus_reason, ReplanReason::kFallbackEntered);
  EXPECT_EQ(fb.planned_mode, firmware::LimitsMode::kFallback);
  std::uint32_t v = 0;
  EXPECT_TRUE(fwtest::route_ok(rig.cfg.world, fb.route, fwtest::fallback_limits(rig.cfg), fwtest::start_options(fb), &v))
      << std::hex << v;
  EXPECT_EQ(g_app.counters().fallback_entries, 1U);
  rig.run_s(0.2);
  EXPECT_EQ(rig.peer.routes().back().header.replan_reason, ReplanReason::kFallbackEntered);
}

TEST(Decision, NoRouteHoldsTheLastRouteAndRetriesOnlyOnAChangeOrTheRetryTimer) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  rig.run_s(1.0);
  const firmware::ActiveRoute held = g_app.active_route();
  // A goal inside the ridge (below terrain + clearance): nothing can reach it.
  rig.peer.truth.goal_east_m = 3000.0;
  rig.peer.truth.goal_north_m = 4000.0;
  rig.peer.truth.goal_up_m = 2950.0;
  rig.peer.truth.goal_id = 9;
  ASSERT_TRUE(rig.run_until([&] { return g_app.no_solution(); }, 3.0));
  const auto attempts = g_app.counters().replans_started;
  EXPECT_EQ(g_app.counters().no_solution, 1U);
  // The route in force leads to the old goal, so it cannot be kept.
  EXPECT_EQ(g_app.counters().routes_kept, 0U);
  EXPECT_TRUE(g_app.holding_last_route());
  EXPECT_EQ(g_app.active_route().route_id, held.route_id);
  rig.run_s(1.5);
  const hal::native::PlnHeartbeat& hb = rig.peer.heartbeats().back();
  EXPECT_EQ(hb.planner_state, PlannerState::kNoSolution);
  EXPECT_TRUE(hb.holding_last_route);
  EXPECT_EQ(hb.health, hal::native::NodeHealth::kError);
  // Nothing changes: no new attempt for a while (not every cycle).
  rig.run_s(5.0);
  EXPECT_EQ(g_app.counters().replans_started, attempts);
  // A limits change beyond the hysteresis is a change: one retry, fails again.
  rig.peer.truth.health = 0.9;
  rig.run_s(1.0);
  EXPECT_EQ(g_app.counters().replans_started, attempts + 1U);
  EXPECT_EQ(g_app.counters().no_solution, 2U);
  // The slow retry timer (no_solution_retry_ns after the last attempt).
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().replans_started == attempts + 2U; },
                            static_cast<double>(rig.cfg.no_solution_retry_ns) * 1e-9 + 1.0));
  EXPECT_EQ(reason_count(g_app, rr::kRetry), 1U);
  EXPECT_EQ(g_app.active_route().route_id, held.route_id);
  // A reachable goal: planned, held route replaced, the flag clears.
  rig.peer.truth.goal_east_m = 7000.0;
  rig.peer.truth.goal_north_m = 7000.0;
  rig.peer.truth.goal_up_m = 800.0;
  rig.peer.truth.goal_id = 10;
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().route_id != held.route_id; }, 3.0));
  EXPECT_FALSE(g_app.no_solution());
  rig.run_s(1.5);
  EXPECT_FALSE(rig.peer.heartbeats().back().holding_last_route);
  EXPECT_EQ(rig.peer.heartbeats().back().planner_state, PlannerState::kNominal);
}

TEST(Decision, ReplanNowRequestReplansWithOperatorRequest) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  const std::uint8_t first = g_app.active_route().route_id;
  rig.peer.send_route_request(hal::native::RouteRequestType::kReplanNow);
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().route_id != first; }, 2.0));
  EXPECT_EQ(g_app.counters().route_requests_replan, 1U);
  EXPECT_EQ(g_app.active_route().bus_reason, ReplanReason::kOperatorRequest);
  rig.run_s(0.2);
  EXPECT_EQ(rig.peer.routes().back().header.replan_reason, ReplanReason::kOperatorRequest);
}

// Same inputs, very different work per step: bit-identical routes.
TEST(Decision, TimeSlicingDoesNotChangeTheRoute) {
  firmware::AppConfig small = fwtest::paper_config();
  small.plan_ops_per_step = 97;
  firmware::AppConfig large = small;
  large.plan_ops_per_step = 10'000'000;
  fwtest::Rig a(small, g_app);
  fwtest::Rig b(large, g_app_b);
  ASSERT_EQ(a.init(), firmware::InitStatus::kOk);
  ASSERT_EQ(b.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(a.fly_to_first_route(60.0));
  ASSERT_TRUE(b.fly_to_first_route(60.0));
  const auto same = [](const firmware::ActiveRoute& x, const firmware::ActiveRoute& y) {
    EXPECT_EQ(x.route.count, y.route.count);
    for (std::size_t i = 0; i < x.route.count && i < y.route.count; ++i) {
      EXPECT_EQ(x.route.points[i], y.route.points[i]) << "waypoint " << i;
    }
    EXPECT_EQ(x.cost_m, y.cost_m);
    EXPECT_EQ(x.plan_ops, y.plan_ops);
  };
  same(g_app.active_route(), g_app_b.active_route());
  EXPECT_GT(g_app.counters().plan_steps, 100U);  // sliced thin: hundreds of steps
  EXPECT_EQ(g_app_b.counters().plan_steps, 1U);  // one step did it all
  // No step ran more than one unit of work past its budget (the largest unit
  // is far below the budget): ops / steps stays close to the budget.
  EXPECT_LE(static_cast<double>(g_app.counters().plan_ops) / static_cast<double>(g_app.counters().plan_steps),
            2.0 * static_cast<double>(small.plan_ops_per_step));
  // A replan under the new limits (about 80 000 operations: some 800 steps
  // of 97), sliced differently again.
  a.peer.truth.health = 0.7;
  b.peer.truth.health = 0.7;
  const std::uint8_t ida = g_app.active_route().route_id;
  const std::uint8_t idb = g_app_b.active_route().route_id;
  ASSERT_TRUE(a.run_until([&] { return g_app.active_route().route_id != ida; }, 90.0));
  ASSERT_TRUE(b.run_until([&] { return g_app_b.active_route().route_id != idb; }, 30.0));
  same(g_app.active_route(), g_app_b.active_route());
}

// Route checks run in slices of check_evals_per_step evaluations: with a
// budget of 5 per step the same routes are activated (later), each step
// stays within 5 + 3 evaluations, and the periodic check still finds the
// route that breaks a sick engine's limits.
TEST(Decision, RouteChecksInSlicesGiveTheSameRoutesAndVerdicts) {
  firmware::AppConfig thin = fwtest::paper_config();
  thin.check_evals_per_step = 5;
  thin.hysteresis.theta_rad = 40.0 / kRadToDeg;  // only the violation check can replan
  thin.hysteresis.beta_rad = 40.0 / kRadToDeg;
  thin.hysteresis.range_fraction = 0.9;
  firmware::AppConfig whole = thin;
  whole.check_evals_per_step = 1'000'000;
  fwtest::Rig a(thin, g_app);
  fwtest::Rig b(whole, g_app_b);
  ASSERT_EQ(a.init(), firmware::InitStatus::kOk);
  ASSERT_EQ(b.init(), firmware::InitStatus::kOk);
  std::uint64_t max_evals = 0;
  const auto cycle_a = [&] {
    const std::uint64_t before = g_app.counters().check_evals;
    a.cycle();
    max_evals = std::max(max_evals, g_app.counters().check_evals - before);
  };
  for (int i = 0; i < 1200 && !g_app.active_route().valid; ++i) {
    cycle_a();
  }
  ASSERT_TRUE(b.run_until([&] { return g_app_b.active_route().valid; }, 10.0));
  ASSERT_TRUE(g_app.active_route().valid);
  // The check of the new route, whole in one step there, ~180 steps here.
  EXPECT_GT(g_app.counters().check_steps, 100U);
  EXPECT_EQ(g_app_b.counters().check_steps, 1U);
  EXPECT_EQ(g_app.counters().check_evals, g_app_b.counters().check_evals);
  const firmware::ActiveRoute& ra = g_app.active_route();
  const firmware::ActiveRoute& rb = g_app_b.active_route();
  ASSERT_EQ(ra.route.count, rb.route.count);
  for (std::size_t i = 0; i < ra.route.count; ++i) {
    EXPECT_EQ(ra.route.points[i], rb.route.points[i]) << i;
  }
  EXPECT_LE(max_evals, thin.check_evals_per_step + 5U);
  EXPECT_GT(ra.activated_ns - rb.activated_ns, 100U * a.step_ns);

  // A sick engine: the periodic check (sliced) finds the violation.
  a.peer.truth.health = 0.43;
  b.peer.truth.health = 0.43;
  const std::uint8_t ida = ra.route_id;
  for (int i = 0; i < 600 && g_app.counters().violations_found == 0U; ++i) {
    cycle_a();
  }
  ASSERT_TRUE(b.run_until([&] { return g_app_b.counters().violations_found > 0U; }, 5.0));
  EXPECT_EQ(g_app.counters().violations_found, 1U);
  EXPECT_LE(max_evals, thin.check_evals_per_step + 5U);
  ASSERT_TRUE(a.run_until([&] { return g_app.counters().replans_started == 2U; }, 1.0));
  EXPECT_EQ(reason_count(g_app, rr::kRouteViolates), 1U);
  EXPECT_EQ(reason_count(g_app_b, rr::kRouteViolates), 1U);
  (void)ida;
}

TEST(Decision, StartBelowTheClearanceIsLiftedToIt) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  rig.peer.truth.up_m = 120.0;  // terrain there ~35 m, clearance 100 m
  ASSERT_TRUE(rig.fly_to_first_route());
  const planner::DefaultWorld& w = rig.cfg.world;
  const double floor_m = w.terrain_m(2000.0, 1000.0) + w.clearance_m() + g_app.config().planner.clearance_margin_m;
  EXPECT_GT(floor_m, 120.0);
  EXPECT_EQ(g_app.counters().start_lifts, 1U);
  const firmware::ActiveRoute& r = g_app.active_route();
  EXPECT_DOUBLE_EQ(r.route.points[0].z(), floor_m + rig.cfg.start_lift_m);
  EXPECT_TRUE(fwtest::route_ok(w, r.route, fwtest::truth_limits(rig.cfg, rig.peer.truth), fwtest::start_options(r),
                               nullptr));
}

TEST(Decision, AtTheGoalOnlyANewGoalOrARequestPlans) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  // Arrived: 300 m from the goal, less than one minimum segment (1200 m).
  rig.peer.truth.east_m = 6800.0;
  rig.peer.truth.north_m = 6780.0;
  rig.peer.truth.up_m = 800.0;
  rig.peer.truth.heading_deg = 265.0;  // loitering, now heading west
  rig.run_s(2.0);  // (the jump itself may replan once: the frames of the new place arrive one by one)
  EXPECT_TRUE(g_app.near_goal());
  const auto attempts = g_app.counters().replans_started;
  const auto routes = g_app.counters().routes_activated;
  rig.peer.truth.health = 0.8;  // far beyond the hysteresis
  rig.run_s(12.0);              // and longer than the retry timer
  EXPECT_EQ(g_app.counters().replans_started, attempts);
  EXPECT_EQ(g_app.state(), PlannerState::kNominal);
  EXPECT_EQ(g_app.health(), hal::native::NodeHealth::kOk);
  // A new goal far away is planned at once.
  rig.peer.truth.goal_east_m = 1500.0;
  rig.peer.truth.goal_north_m = 6500.0;
  rig.peer.truth.goal_id = 4;
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().routes_activated == routes + 1U; }, 3.0)) << rig.log.dump();
  EXPECT_FALSE(g_app.near_goal());
  EXPECT_EQ(g_app.active_route().bus_reason, ReplanReason::kNewGoal);
}

// Near the goal in a straight line but not along the route: a goal 500 m
// above the aircraft, 300 m away, is reached by a route that climbs around
// to it, much longer than l_min. That is not the end of the flight: a limits
// change still replans (the end is the route's last l_min, not a distance).
TEST(Decision, NearTheGoalWithTheRouteStillToFlyLimitsChangesReplan) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  const auto routes = g_app.counters().routes_activated;
  rig.peer.truth.goal_east_m = rig.peer.truth.east_m + 300.0;
  rig.peer.truth.goal_north_m = rig.peer.truth.north_m;
  rig.peer.truth.goal_up_m = rig.peer.truth.up_m + 500.0;
  rig.peer.truth.goal_id = 5;
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().routes_activated == routes + 1U; }, 5.0)) << rig.log.dump();
  const firmware::ActiveRoute& r = g_app.active_route();
  const planner::Vec3 here(rig.peer.truth.east_m, rig.peer.truth.north_m, rig.peer.truth.up_m);
  const planner::Vec3 goal(rig.peer.truth.goal_east_m, rig.peer.truth.goal_north_m, rig.peer.truth.goal_up_m);
  const double l_min = fwtest::truth_limits(rig.cfg, rig.peer.truth).min_segment_m;
  ASSERT_LT((goal - here).norm(), l_min);
  double route_m = 0.0;
  for (std::size_t i = 0; i + 1 < r.route.count; ++i) {
    route_m += (r.route.points[i + 1] - r.route.points[i]).norm();
  }
  ASSERT_GT(route_m, 2.0 * l_min);
  rig.run_s(2.0);
  EXPECT_FALSE(g_app.near_goal());
  const auto attempts = g_app.counters().replans_started;
  rig.peer.truth.health = 0.8;  // far beyond the hysteresis
  ASSERT_TRUE(rig.run_until([&] { return g_app.counters().replans_started == attempts + 1U; }, 3.0))
      << rig.log.dump();
  EXPECT_EQ(reason_count(g_app, rr::kLimitsChanged), 1U);
}

TEST(Decision, UnusableLimitsStopReplanningAndAreReported) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  ASSERT_TRUE(rig.fly_to_first_route());
  const std::uint8_t id = g_app.active_route().route_id;
  // 5 % of the power: no level flight, no range: nothing the planner can use.
  rig.peer.truth.health = 0.05;
  ASSERT_EQ(fwtest::truth_flight_limits(rig.cfg, rig.peer.truth).range_m, 0.0);
  rig.run_s(3.0);
  EXPECT_FALSE(g_app.limits_usable());
  EXPECT_GT(g_app.counters().unusable_limits_cycles, 0U);
  EXPECT_EQ(g_app.counters().replans_started, 1U);
  EXPECT_EQ(g_app.active_route().route_id, id);
  EXPECT_FALSE(rig.peer.limits_a().back().limits_valid);
  const hal::native::PlnHeartbeat& hb = rig.peer.heartbeats().back();
  EXPECT_EQ(hb.planner_state, PlannerState::kNoSolution);
  EXPECT_EQ(hb.health, hal::native::NodeHealth::kError);
  EXPECT_EQ(rig.log.count(firmware::LogEvent::kLimitsUnusable), 3U);  // once per second, not per cycle
  // Some power back (60 %): usable again, and different from what the route
  // was planned with: a new route.
  rig.peer.truth.health = 0.6;
  ASSERT_TRUE(rig.run_until([&] { return g_app.active_route().route_id != id; }, 3.0));
  EXPECT_TRUE(rig.peer.limits_a().back().limits_valid);
  EXPECT_EQ(g_app.active_route().bus_reason, ReplanReason::kLimitsChanged);
  rig.run_s(1.5);
  EXPECT_EQ(rig.peer.heartbeats().back().planner_state, PlannerState::kNominal);
}

TEST(Decision, TurnAirspeedIsTheFilteredTasAndMassFollowsTheFuel) {
  fwtest::Rig rig(fwtest::paper_config(), g_app);
  ASSERT_EQ(rig.init(), firmware::InitStatus::kOk);
  rig.peer.truth.tas_mps = 40.0;  // well below the cruise speed: the model uses it as is
  rig.run_s(5.0);
  ASSERT_EQ(g_app.limits_mode(), firmware::LimitsMode::kLive);
  EXPECT_NEAR(g_app.filtered_tas_mps(), 40.0, 1e-6);
  EXPECT_NEAR(g_app.flight_limits().turn_airspeed_mps, 40.0, 0.01);
  // A TAS step to 45 m/s: after n = 31 AIR_SPEED samples at 45 (about tau,
  // 3 s) the filter has covered 1 - (tau / (tau + dt))^n of the step.
  rig.peer.truth.tas_mps = 45.0;
  const std::uint64_t first = rig.peer.sent(MsgId::kAirSpeed);
  while (rig.peer.sent(MsgId::kAirSpeed) < first + 31U) {
    rig.cycle();
  }
  const double expected = 40.0 + 5.0 * (1.0 - std::pow(3.0 / 3.1, 31.0));
  EXPECT_NEAR(g_app.filtered_tas_mps(), expected, 0.01);  // 0.01 m/s: the signal's resolution
  EXPECT_NEAR(g_app.flight_limits().turn_airspeed_mps, g_app.filtered_tas_mps(), 1e-9);
  // Mass = dry mass + fuel on board (= take-off mass minus the fuel burnt).
  const double dry = perf_model::dry_mass_kg(rig.cfg.profile);
  EXPECT_NEAR(g_app.flight_limits().mass_kg, dry + rig.peer.truth.fuel_kg, 0.01);
  rig.peer.truth.fuel_kg = 3.0;
  rig.run_s(2.0);
  EXPECT_NEAR(g_app.flight_limits().mass_kg, dry + 3.0, 0.01);
  // FUEL_STATE lost: the last value is kept (not a full tank).
  rig.peer.enable(MsgId::kFuelState, false);
  rig.run_s(5.0);
  EXPECT_FALSE(g_app.telemetry().state().fresh(engine_monitor::Quantity::kFuelRemaining));
  EXPECT_NEAR(g_app.flight_limits().mass_kg, dry + 3.0, 0.01);
  EXPECT_NEAR(g_app.flight_limits().fuel_kg, 3.0, 0.01);
}

}  // namespace
