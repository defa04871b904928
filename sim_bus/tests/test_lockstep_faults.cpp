// Each fault type of the schedules, flown in lockstep against the onboard
// application: the fault is injected (the simulator's record), seen on the
// bus (its evidence), counted by the planner (its own counters, exactly
// where the count is defined) and answered as docs/bus-protocol.md and
// docs/firmware.md say (heartbeat bits, degraded limits, bus state, replan
// or not, the last valid route kept where it must be). The shipped
// schedules of scenarios/faults/ are used where one exists.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>

#include "engine_monitor/telemetry_monitor.hpp"
#include "lockstep_fixture.hpp"

namespace {

using lockstep_fixture::kS;
namespace hn = hal::native;
using sim_bus::FaultType;
using sim_runner::LockstepRunner;

std::unique_ptr<LockstepRunner> runner(const sim_runner::Mission& m) {
  return std::make_unique<LockstepRunner>(m);
}

engine_monitor::TelemetryFaultSummary tele(const LockstepRunner& r) { return r.app().telemetry().fault_summary(); }

// Routes the autopilot activated within [from_s, to_s).
std::size_t activated_between(const LockstepRunner& r, double from_s, double to_s) {
  std::size_t n = 0;
  for (const sim_bus::RouteRecord& rec : r.sim().summary().routes) {
    const double t = static_cast<double>(rec.t_ns) * 1e-9;
    n += (rec.activated && t >= from_s && t < to_s) ? 1U : 0U;
  }
  return n;
}

// Heartbeats the simulator received within [from_s, to_s) (changes only).
template <typename Pred>
bool heartbeat_between(const LockstepRunner& r, double from_s, double to_s, Pred pred) {
  for (const sim_bus::HeartbeatSample& h : r.sim().summary().heartbeats) {
    const double t = static_cast<double>(h.t_ns) * 1e-9;
    if (t >= from_s && t < to_s && pred(h.hb)) {
      return true;
    }
  }
  return false;
}

const sim_bus::FaultRecord& record(const LockstepRunner& r, std::size_t i = 0) { return r.sim().summary().faults.at(i); }

// The mission with a fallback table that admits no route: its range is
// shorter than the way left to the goal (a lower bound on the length of any
// route) while the fault lasts; fallback_has_no_route() checks that against
// the simulator's truth. The shipped table plans a route over the seed
// terrain, so the hold-the-route behaviour needs this one.
constexpr double kNoRouteFallbackRangeM = 3000.0;
sim_runner::Mission without_fallback_route(sim_runner::Mission m) {
  m.app.profile.fallback.range_m = kNoRouteFallbackRangeM;
  return m;
}
bool fallback_has_no_route(const LockstepRunner& r) {
  const sim_bus::AircraftState& s = r.sim().aircraft();
  const planner::Vec3 goal = r.app().active_route().goal_m;
  const double d = std::hypot(goal.x() - s.e_m, goal.y() - s.n_m, goal.z() - s.u_m);
  return d > kNoRouteFallbackRangeM;
}

}  // namespace

TEST(LockstepFaults, StoppedEngineFrameMakesThePlannerFallBackAndHoldTheRoute) {
  // ENG_FAST silent 30..40 s. ENG_FAST carries the engine state, a required
  // input: stale after 3 periods -> degraded -> fallback table (LIMITS_A
  // Degraded, FALLBACK_TABLE), heartbeat StaleEngFast; this fallback table
  // admits no route (without_fallback_route), so the live route is held
  // (NO_SOLUTION, HoldingLastRoute) and flown on. After the frames return
  // the limits are live again.
  const sim_runner::Mission m = without_fallback_route(lockstep_fixture::seed_mission("scenarios/faults/stop-eng-fast.toml"));
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(29.9));
  const std::uint8_t route = r->app().active_route().route_id;
  const auto before = tele(*r);
  const std::uint64_t fallbacks = r->app().counters().fallback_entries;
  ASSERT_EQ(r->app().limits_mode(), firmware::LimitsMode::kLive);
  ASSERT_TRUE(fallback_has_no_route(*r));
  ASSERT_TRUE(r->run_until(36.0));
  ASSERT_TRUE(fallback_has_no_route(*r));
  EXPECT_EQ(r->app().limits_mode(), firmware::LimitsMode::kFallback);
  EXPECT_EQ(r->app().counters().fallback_entries, fallbacks + 1U);
  EXPECT_GT(tele(*r).stale_events, before.stale_events);
  const hn::PlnHeartbeat& hb = r->sim().summary().last_heartbeat;
  EXPECT_TRUE(hb.stale_eng_fast);
  EXPECT_FALSE(hb.stale_air_data);
  EXPECT_TRUE(hb.holding_last_route);
  EXPECT_EQ(hb.planner_state, hn::PlannerState::kNoSolution);
  const hn::PlnLimitsA& a = r->sim().summary().limits.back().a;
  EXPECT_TRUE(a.degraded);
  EXPECT_EQ(a.limits_source, hn::LimitsSource::kFallbackTable);
  EXPECT_EQ(r->app().active_route().route_id, route);
  EXPECT_EQ(r->sim().follower().route().route_id, route);
  ASSERT_TRUE(r->run_until(46.0));
  EXPECT_EQ(activated_between(*r, 30.0, 40.0), 0U);  // the last valid route was kept
  EXPECT_EQ(r->app().limits_mode(), firmware::LimitsMode::kLive);
  EXPECT_FALSE(r->sim().summary().last_heartbeat.stale_eng_fast);
  const sim_bus::FaultRecord& f = record(*r);
  EXPECT_EQ(f.frames_affected, 200U);  // 10 s of a 50 ms message
  EXPECT_TRUE(f.seen);
  EXPECT_NE(f.evidence & sim_bus::kEvidenceStale, 0U);
  EXPECT_NE(f.evidence & sim_bus::kEvidenceDegraded, 0U);
}

TEST(LockstepFaults, FrozenAirDataCounterIsCountedAsDuplicatesThenStale) {
  // AIR_DATA with its counter frozen 30..40 s: every frozen frame is a
  // duplicate (dropped and counted); after 3 periods without an accepted
  // frame the sender is frozen (stale, frozen_events) -> the static
  // pressure and OAT (required) are missing -> fallback; the route is held.
  const sim_runner::Mission m = without_fallback_route(lockstep_fixture::seed_mission("scenarios/faults/freeze-counter-air-data.toml"));
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(29.9));
  const auto before = tele(*r);
  const std::uint8_t route = r->app().active_route().route_id;
  ASSERT_TRUE(r->run_until(35.0));
  ASSERT_TRUE(fallback_has_no_route(*r));
  EXPECT_TRUE(r->sim().summary().last_heartbeat.stale_air_data);
  EXPECT_EQ(r->app().limits_mode(), firmware::LimitsMode::kFallback);
  EXPECT_NE(tele(*r).frozen_mask, 0U);
  ASSERT_TRUE(r->run_until(45.0));
  const auto after = tele(*r);
  const sim_bus::FaultRecord& f = record(*r);
  EXPECT_EQ(f.frames_affected, 200U);
  EXPECT_EQ(after.duplicates - before.duplicates, f.frames_affected);
  EXPECT_EQ(after.frozen_events, before.frozen_events + 1U);
  EXPECT_EQ(after.lost, before.lost);  // the counter resumes in sequence
  EXPECT_EQ(activated_between(*r, 30.0, 40.0), 0U);
  EXPECT_EQ(r->sim().follower().route().route_id == route || activated_between(*r, 40.0, 45.0) > 0U, true);
  EXPECT_EQ(r->app().limits_mode(), firmware::LimitsMode::kLive);
  EXPECT_TRUE(f.seen);
}

TEST(LockstepFaults, CorruptedEngAuxCrcIsCountedAndTheLimitsNeverGetOptimistic) {
  // ENG_AUX with a bad CRC-8 30..40 s: every such frame is rejected and
  // counted (crc_errors); ENG_AUX goes stale (heartbeat StaleEngAux) but it
  // is not a required input, so the limits stay live. Without the measured
  // full-throttle power the engine calibration is what the firmware holds
  // (docs/firmware.md, "Limits every cycle"): capped at 1, so the limits can
  // only become more conservative, never more optimistic; any replan is for
  // LIMITS_CHANGED.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/corrupt-crc-eng-aux.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(29.9));
  const auto before = tele(*r);
  const double theta_before = r->app().flight_limits().theta_max_rad;
  ASSERT_TRUE(r->run_until(39.9));
  EXPECT_TRUE(r->sim().summary().last_heartbeat.stale_eng_aux);
  EXPECT_EQ(r->app().limits_mode(), firmware::LimitsMode::kLive);
  EXPECT_LE(r->app().flight_limits().theta_max_rad, theta_before);
  EXPECT_TRUE(heartbeat_between(*r, 30.0, 40.0, [](const hn::PlnHeartbeat& h) { return h.health == hn::NodeHealth::kWarning; }));
  ASSERT_TRUE(r->run_until(45.0));
  const sim_bus::FaultRecord& f = record(*r);
  EXPECT_EQ(f.frames_affected, 50U);  // 10 s of a 200 ms message
  EXPECT_EQ(tele(*r).crc_errors - before.crc_errors, f.frames_affected);
  EXPECT_FALSE(r->sim().summary().last_heartbeat.stale_eng_aux);
  for (const sim_bus::RouteRecord& rec : r->sim().summary().routes) {
    if (rec.activated && rec.t_ns >= 30 * kS) {
      EXPECT_EQ(rec.reason, hn::ReplanReason::kLimitsChanged);  // only ever for the held (lower) calibration
    }
  }
  EXPECT_TRUE(f.seen);
}

TEST(LockstepFaults, NotAvailableShaftPowerIsCountedAndChangesNothingElse) {
  // ENG_FAST.ShaftPower sent as "not available" 30..40 s: authentic frames,
  // the value becomes NaN and is counted (not_available); shaft power is no
  // input of the limits (the full-throttle power comes from ENG_AUX), so
  // nothing degrades, no stale bit, no replan. No bus evidence is the right
  // answer here.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/not-available-eng-fast.toml");
  auto r = runner(m);
  // Baseline: ENG_AUX.CoolantTemp is always "not available" (air-cooled
  // engine): 5 per second, counted the same way; 15 s before the fault.
  ASSERT_TRUE(r->run_until(14.9));
  const std::uint64_t na0 = tele(*r).not_available;
  ASSERT_TRUE(r->run_until(29.9));
  const auto before = tele(*r);
  const std::uint64_t baseline = before.not_available - na0;
  const std::uint64_t epochs = r->app().counters().limits_epochs;
  ASSERT_TRUE(r->run_until(44.9));
  const sim_bus::FaultRecord& f = record(*r);
  EXPECT_EQ(f.frames_affected, 200U);
  EXPECT_EQ(baseline, 75U);
  EXPECT_EQ(tele(*r).not_available - before.not_available - baseline, f.frames_affected);
  EXPECT_EQ(tele(*r).crc_errors, before.crc_errors);
  EXPECT_EQ(r->app().counters().fallback_entries, 0U);
  EXPECT_EQ(r->app().counters().limits_epochs, epochs);
  EXPECT_EQ(activated_between(*r, 30.0, 45.0), 0U);
  EXPECT_FALSE(heartbeat_between(*r, 30.0, 45.0, [](const hn::PlnHeartbeat& h) { return h.stale_eng_fast; }));
  EXPECT_EQ(f.evidence, 0U);
}

TEST(LockstepFaults, ControllerErrorFramesMoveTheReportedCanErrorState) {
  // CRTL TX-passive error frames at 10 Hz 30..35 s, then one CRTL active:
  // each is counted (error_frames), the planner's port goes error-passive
  // and back; the heartbeat's CanErrorState says ERROR_PASSIVE meanwhile
  // (Health WARNING), ERROR_ACTIVE afterwards; the route is unaffected.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/error-frames.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(29.9));
  const auto before = tele(*r);
  ASSERT_TRUE(r->run_until(33.0));
  EXPECT_EQ(r->planner_port().bus_state(), hal::BusState::kErrorPassive);
  ASSERT_TRUE(r->run_until(40.0));
  EXPECT_EQ(r->planner_port().bus_state(), hal::BusState::kErrorActive);
  const std::uint64_t injected = record(*r, 0).frames_injected + record(*r, 1).frames_injected;
  EXPECT_EQ(record(*r, 0).frames_injected, 50U);
  EXPECT_EQ(record(*r, 1).frames_injected, 1U);
  EXPECT_EQ(tele(*r).error_frames - before.error_frames, injected);
  EXPECT_GE(tele(*r).error_passive_events, before.error_passive_events + 1U);
  EXPECT_TRUE(heartbeat_between(*r, 30.0, 36.0, [](const hn::PlnHeartbeat& h) {
    return h.can_error_state == hn::CanErrorState::kErrorPassive && h.health != hn::NodeHealth::kOk;
  }));
  EXPECT_EQ(r->sim().summary().last_heartbeat.can_error_state, hn::CanErrorState::kErrorActive);
  EXPECT_EQ(activated_between(*r, 30.0, 40.0), 0U);
  EXPECT_TRUE(record(*r, 0).seen);
}

TEST(LockstepFaults, BusOffStopsThePlannersControllerAndTheRouteIsSentAgainOnRecovery) {
  // The planner's controller bus-off 30..33 s: counted once, nothing sent
  // meanwhile (kRetryLater), Health ERROR while it lasts (so no heartbeat
  // can carry it); the first heartbeat after the restart reports BUS_OFF
  // (the worst state since the last heartbeat sent) with Health not OK; on
  // recovery the route is sent again at once.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/bus-off.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(29.9));
  const std::uint8_t route = r->app().active_route().route_id;
  const firmware::AppCounters c0 = r->app().counters();
  const std::uint64_t accepted0 = r->sim().summary().routes_accepted;
  ASSERT_TRUE(r->run_until(32.0));
  EXPECT_TRUE(r->planner_port().controller_bus_off());
  EXPECT_EQ(r->app().counters().bus_off_entries, c0.bus_off_entries + 1U);
  EXPECT_EQ(r->app().health(), hn::NodeHealth::kError);
  EXPECT_EQ(r->sim().summary().routes_accepted, accepted0);  // nothing gets through
  ASSERT_TRUE(r->run_until(33.3));
  EXPECT_FALSE(r->planner_port().controller_bus_off());
  EXPECT_EQ(r->app().counters().bus_recoveries, c0.bus_recoveries + 1U);
  EXPECT_GT(r->app().counters().route_transfers, c0.route_transfers);  // resent at once
  EXPECT_GT(r->sim().summary().routes_accepted, accepted0);
  ASSERT_TRUE(r->run_until(36.0));
  EXPECT_TRUE(heartbeat_between(*r, 33.0, 35.0, [](const hn::PlnHeartbeat& h) {
    return h.can_error_state == hn::CanErrorState::kBusOff && h.health != hn::NodeHealth::kOk;
  }));
  EXPECT_EQ(r->app().active_route().route_id, route);
  EXPECT_EQ(activated_between(*r, 30.0, 36.0), 0U);
  EXPECT_TRUE(record(*r).seen);
  EXPECT_NE(record(*r).evidence & sim_bus::kEvidenceCanError, 0U);
}

TEST(LockstepFaults, AFloodOfAliasingExtendedFramesNeverReachesThePlanner) {
  // 2 kHz of 29-bit frames whose low 11 bits are native ids, 30..40 s: the
  // native block filter (EFF in the mask) keeps every one out, so the
  // planner counts nothing and loses nothing (no RxDropSeen). Nothing on
  // the bus is the right answer. Control: without the filter the same
  // flood reaches the planner's telemetry as foreign frames. (The planner's
  // telemetry also counts the autopilot's ACKs as foreign: they are the
  // App's, not telemetry; the same flight without the flood is the baseline.)
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/flood.toml");
  auto base = runner(lockstep_fixture::seed_mission());
  ASSERT_TRUE(base->run_until(42.0));
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(42.0));
  EXPECT_EQ(record(*r).frames_injected, 20000U);
  EXPECT_EQ(tele(*r).foreign, tele(*base).foreign);
  EXPECT_EQ(tele(*r).frames, tele(*base).frames);
  EXPECT_EQ(r->planner_port().counters().rx_overflow, 0U);
  EXPECT_FALSE(heartbeat_between(*r, 30.0, 42.0, [](const hn::PlnHeartbeat& h) { return h.rx_drop_seen; }));
  EXPECT_FALSE(record(*r).seen);
  EXPECT_EQ(activated_between(*r, 30.0, 42.0), 0U);

  auto open = runner(m);
  const std::array<sim_bus::RxFilter, 1> all{sim_bus::RxFilter{0, 0}};
  ASSERT_EQ(open->planner_port().set_filters(all), sim_bus::BusStatus::kOk);
  ASSERT_TRUE(open->run_until(42.0));
  EXPECT_EQ(tele(*open).foreign - tele(*base).foreign, 20000U);
}

TEST(LockstepFaults, RefusedTransmissionsAreDroppedOrRetriedAndReported) {
  // The planner's send() answers kRetryLater with probability 0.5, 30..40 s:
  // every refusal is one tx_retry on its port; periodic frames are dropped
  // (tx_dropped), route frames retried with backoff; the heartbeat says
  // TxOverflowSeen; the route the autopilot flies does not change.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/tx-busy.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(29.9));
  const std::uint64_t retry0 = r->planner_port().counters().tx_retry;
  const std::uint64_t dropped0 = r->app().counters().tx_dropped;
  const std::uint8_t route = r->sim().follower().route().route_id;
  ASSERT_TRUE(r->run_until(46.0));
  const sim_bus::FaultRecord& f = record(*r);
  EXPECT_GT(f.frames_affected, 20U);
  EXPECT_EQ(r->planner_port().counters().tx_retry - retry0, f.frames_affected);
  EXPECT_GT(r->app().counters().tx_dropped, dropped0);
  EXPECT_GT(r->app().route_tx_counters().retries, 0U);
  EXPECT_TRUE(heartbeat_between(*r, 30.0, 42.0, [](const hn::PlnHeartbeat& h) { return h.tx_overflow_seen; }));
  EXPECT_EQ(r->sim().follower().route().route_id, route);
  EXPECT_EQ(activated_between(*r, 30.0, 46.0), 0U);
  EXPECT_TRUE(f.seen);
}

TEST(LockstepFaults, EngineFailureGlidesToALandingSiteGate) {
  // Engine failure at 60 s: ENG_FAST says FAULT, no speed, no power; the
  // limits become unusable and no mission replan runs. The onboard
  // application confirms the failure after its debounce, plans the glide in
  // that same step and sends it as an emergency route; the heartbeat says
  // ENGINE_OUT; the simulator glides (no thrust) to the site's gate.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/engine-failure.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(59.9));
  EXPECT_FALSE(r->app().engine_out().active());
  const std::uint64_t plans = r->app().counters().replans_started;
  ASSERT_TRUE(r->run_until(62.0));
  const firmware::EngineOut& eo = r->app().engine_out();
  ASSERT_TRUE(eo.active());
  const double detected_s = static_cast<double>(eo.detected_ns()) * 1e-9;
  EXPECT_GE(detected_s, 60.0 + 0.5);  // not before the 500 ms debounce
  EXPECT_LT(detected_s, 61.0);        // the ENG_FAST period and the debounce
  EXPECT_FALSE(r->app().limits_usable());
  EXPECT_EQ(r->app().counters().replans_started, plans);  // no mission replan
  // The glide route: made and in force in the very step of the detection.
  ASSERT_TRUE(eo.has_detection_plan());
  EXPECT_EQ(eo.detection_plan().status, glide::GlideStatus::kSiteRoute);
  EXPECT_TRUE(r->app().active_route().emergency);
  EXPECT_EQ(r->app().counters().engine_out_detections, 1U);
  EXPECT_EQ(r->sim().summary().last_heartbeat.planner_state, hn::PlannerState::kEngineOut);
  // The simulator flies it: no thrust.
  ASSERT_TRUE(r->run_until(64.0));
  EXPECT_TRUE(r->sim().gliding());
  EXPECT_EQ(r->sim().engine().outputs().state, sim_bus::EngineState::kFault);
  (void)r->run_until(900.0);  // stops where the glide ends (gate or ground)
  const sim_bus::GlideOutcome& g = r->sim().summary().glide;
  ASSERT_TRUE(g.ended);
  EXPECT_TRUE(g.reached_gate);
  EXPECT_FALSE(g.ground_contact);
  EXPECT_FALSE(g.site.empty());
  EXPECT_LE(std::fabs(g.gate_lateral_error_m), m.sim.autopilot.gate.lateral_tolerance_m);
  EXPECT_GE(g.min_clearance_m, m.sim.clearance_m);  // the required clearance kept before the gate
  EXPECT_GE(g.routes, 1U);
  EXPECT_TRUE(record(*r).seen);
  EXPECT_NE(record(*r).evidence & sim_bus::kEvidenceLimitsChanged, 0U);
}

TEST(LockstepFaults, ChtOverheatDeratesTheEngineAndThePlannerFollowsWithLowerLimits) {
  // 80 % cooling loss from 20 s: the CHT climbs over its limit (Overheat on
  // ENG_FAST), the ECU derates the engine, the measured available power
  // falls, the limits follow it down (new epochs) and routes are replanned
  // for LIMITS_CHANGED.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/cht-overheat.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(19.9));
  const double theta0 = r->app().flight_limits().theta_max_rad;
  const std::uint64_t epochs0 = r->app().counters().limits_epochs;
  ASSERT_TRUE(r->run_until(180.0));
  EXPECT_TRUE(r->sim().engine().outputs().overheat);
  EXPECT_LT(r->sim().engine().outputs().max_available_power_w, 0.9 * r->sim().config().engine.rated_power_w);
  EXPECT_GT(r->app().counters().limits_epochs, epochs0);
  EXPECT_LT(r->app().flight_limits().theta_max_rad, theta0);
  EXPECT_GE(activated_between(*r, 20.0, 180.0), 1U);
  for (const sim_bus::RouteRecord& rec : r->sim().summary().routes) {
    if (rec.activated && rec.t_ns > 20 * kS) {
      EXPECT_EQ(rec.reason, hn::ReplanReason::kLimitsChanged);
    }
  }
  EXPECT_TRUE(record(*r).seen);
}

TEST(LockstepFaults, AnOatStepChangesTheLimitsAndAReplanFollows) {
  // The air mass warms by 15 K at 60 s: the next AIR_DATA carries the OAT,
  // the limits drop (a new epoch within half a second), a LIMITS_CHANGED
  // replan follows within 1.5 s (inputs settle for 1 s).
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/oat-step.toml");
  auto r = runner(m);
  ASSERT_TRUE(r->run_until(59.9));
  const std::uint8_t epoch0 = r->app().limits_epoch();
  const double theta0 = r->app().flight_limits().theta_max_rad;
  ASSERT_TRUE(r->run_until(60.5));
  EXPECT_NE(r->app().limits_epoch(), epoch0);
  EXPECT_LT(r->app().flight_limits().theta_max_rad, theta0);
  ASSERT_TRUE(r->run_until(61.5));
  bool replanned = false;
  for (const sim_bus::RouteRecord& rec : r->sim().summary().routes) {
    replanned = replanned || (rec.activated && rec.t_ns >= 60 * kS && rec.reason == hn::ReplanReason::kLimitsChanged);
  }
  EXPECT_TRUE(replanned);
  EXPECT_TRUE(record(*r).seen);
  EXPECT_NE(record(*r).evidence & sim_bus::kEvidenceReplan, 0U);
}

TEST(LockstepFaults, EveryShippedScheduleRunsInLockstep) {
  // Each file loads, the planner's port takes bus_off / tx_busy, and the
  // flight runs past every scheduled fault.
  for (const char* f : {"bus-off", "cht-overheat", "corrupt-crc-eng-aux", "engine-failure", "error-frames", "flood",
                        "freeze-counter-air-data", "hot-day-power-loss", "hot-day-power-loss-late",
                        "inversion-gagg-ferrar", "not-available-eng-fast", "oat-step", "stop-eng-fast", "tx-busy"}) {
    SCOPED_TRACE(f);
    const sim_runner::Mission m = lockstep_fixture::seed_mission(std::string("scenarios/faults/") + f + ".toml");
    auto r = runner(m);
    (void)r->run_until(100.0);
    for (const sim_bus::FaultRecord& rec : r->sim().summary().faults) {
      EXPECT_TRUE(rec.started);
    }
    EXPECT_GT(r->app_steps(), 0U);
  }
}
