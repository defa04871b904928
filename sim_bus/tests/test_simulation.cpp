// The simulator on the bus: publication rates and counters, decoded values
// against the truth, route transfers (good, corrupted, incomplete,
// re-broadcast), limits and heartbeats, byte-identical logs, and no
// allocation per step.
#include <gtest/gtest.h>

#include <cmath>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "alloc_probe.hpp"
#include "require.hpp"
#include "sim_bus/summary_json.hpp"
#include "sim_harness.hpp"

namespace {

using sim_harness::Harness;
using sim_harness::hn::MsgId;
namespace hn = hal::native;

constexpr std::uint64_t kS = 1'000'000'000ULL;

TEST(Simulation, PublishesEveryInputAtItsNominalRateWithItsOwnCounter) {
  Harness h;
  h.run_until(10 * kS - 1);
  struct Expect {
    MsgId m;
    std::size_t n;
  };
  // 10 s of traffic: period from the protocol table.
  for (const Expect& e : {Expect{MsgId::kEngFast, 200}, Expect{MsgId::kEngTemp, 50}, Expect{MsgId::kEngAux, 50},
                          Expect{MsgId::kFuelState, 10}, Expect{MsgId::kAirData, 200}, Expect{MsgId::kAirSpeed, 100},
                          Expect{MsgId::kNavPos, 100}, Expect{MsgId::kNavAlt, 100}, Expect{MsgId::kNavVel, 100},
                          Expect{MsgId::kMsnGoalH, 10}, Expect{MsgId::kMsnGoalV, 10}}) {
    const auto frames = h.of(e.m);
    EXPECT_EQ(frames.size(), e.n) << hn::to_string(e.m);
    // Spacing equals the period; counters advance by one per frame.
    for (std::size_t i = 1; i < frames.size(); ++i) {
      EXPECT_EQ(frames[i].t_ns - frames[i - 1].t_ns, hn::period_ns(e.m)) << hn::to_string(e.m);
      hn::DecodeInfo a, b;
      std::array<double, 32> va{}, vb{};
      ASSERT_TRUE(hn::is_authentic(h.codec.decode_values(frames[i - 1].frame, std::span<double>(va.data(), hn::message_signals(e.m).size()), a)));
      ASSERT_TRUE(hn::is_authentic(h.codec.decode_values(frames[i].frame, std::span<double>(vb.data(), hn::message_signals(e.m).size()), b)));
      std::uint8_t lost = 0;
      EXPECT_EQ(hn::check_counter(a.counter, b.counter, lost), hn::CounterCheck::kInSequence);
    }
  }
  // No route yet: the autopilot asks for one every second.
  const auto reqs = h.of(MsgId::kPlnRouteReq);
  EXPECT_EQ(reqs.size(), 10U);
  hn::PlnRouteReq req;
  hn::DecodeInfo info;
  ASSERT_EQ(h.codec.decode(reqs.back().frame, req, info), hn::DecodeStatus::kOk);
  EXPECT_EQ(req.requested_route_id, hn::kRouteIdLatest);
  EXPECT_EQ(req.request_type, hn::RouteRequestType::kResend);
}

TEST(Simulation, PublishedValuesDecodeToTheTruth) {
  Harness h;
  h.run_until(3 * kS);
  const auto& s = h.sim.aircraft();
  hn::DecodeInfo info;
  hn::NavPos pos;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kNavPos).back().frame, pos, info), hn::DecodeStatus::kOk);
  // The last NAV_POS was sent at 2.9 s or later: within one 100 ms period of flight.
  EXPECT_NEAR(pos.east_m, s.e_m, 0.11 * s.airspeed_mps);
  EXPECT_NEAR(pos.north_m, s.n_m, 0.11 * s.airspeed_mps);
  hn::NavAlt alt;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kNavAlt).back().frame, alt, info), hn::DecodeStatus::kOk);
  EXPECT_NEAR(alt.up_m, 500.0, 2.0);
  // Initial heading: towards the goal, atan2(5000, 6000) = 39.8 deg.
  EXPECT_NEAR(alt.heading_deg, std::atan2(5000.0, 6000.0) * 180.0 / std::numbers::pi, 0.5);
  EXPECT_EQ(alt.nav_status, hn::NavStatus::kValid);
  hn::AirData ad;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kAirData).back().frame, ad, info), hn::DecodeStatus::kOk);
  // ISA at 500 m: 95460.8 Pa, 284.9 K (ICAO table), noise 1 Pa / 0.05 K.
  EXPECT_NEAR(ad.static_pressure_pa, 95460.8, 30.0);
  EXPECT_NEAR(ad.oat_k, 284.90, 0.3);
  hn::EngAux aux;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kEngAux).back().frame, aux, info), hn::DecodeStatus::kOk);
  EXPECT_NEAR(aux.max_available_power_w, h.sim.engine().outputs().max_available_power_w, 15.0);
  EXPECT_TRUE(std::isnan(aux.coolant_temp_k));  // air-cooled: sent as not available
  hn::EngFast fast;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kEngFast).back().frame, fast, info), hn::DecodeStatus::kOk);
  EXPECT_EQ(fast.engine_state, hn::EngineState::kRunning);
  EXPECT_GT(fast.shaft_power_w, 5000.0);
  hn::MsnGoalH gh;
  ASSERT_EQ(h.codec.decode(h.of(MsgId::kMsnGoalH).back().frame, gh, info), hn::DecodeStatus::kOk);
  EXPECT_DOUBLE_EQ(gh.east_m, 7000.0);
  EXPECT_EQ(gh.goal_id, 3U);
}

hn::PlnRouteAck last_ack(const Harness& h) {
  const auto acks = h.of(MsgId::kPlnRouteAck);
  EXPECT_FALSE(acks.empty());
  hn::PlnRouteAck a;
  hn::DecodeInfo info;
  if (!acks.empty()) {
    EXPECT_EQ(h.codec.decode(acks.back().frame, a, info), hn::DecodeStatus::kOk);
  }
  return a;
}

TEST(Simulation, AcceptsAGoodRouteAndFliesIt) {
  Harness h;
  h.run_until(1 * kS);
  h.send_route(7, sim_harness::straight_route_from_start());
  h.run_until(2 * kS);
  const hn::PlnRouteAck ack = last_ack(h);
  EXPECT_EQ(ack.route_id, 7U);
  EXPECT_EQ(ack.ack_status, hn::RouteAckStatus::kAccepted);
  EXPECT_EQ(ack.waypoints_received, 3U);
  EXPECT_TRUE(h.sim.follower().has_route());
  EXPECT_EQ(h.sim.summary().routes_activated, 1U);
  ASSERT_EQ(h.sim.summary().routes.size(), 1U);
  EXPECT_TRUE(h.sim.summary().routes[0].activated);
  // 3-D length of the polyline: sqrt(2000^2+2000^2+100^2) + sqrt(3000^2+4000^2+200^2).
  EXPECT_NEAR(h.sim.summary().routes[0].length_m, std::sqrt(8.01e6) + std::sqrt(25.04e6), 1.0);
  const std::size_t reqs = h.of(MsgId::kPlnRouteReq).size();
  h.run_until(60 * kS);
  EXPECT_EQ(h.of(MsgId::kPlnRouteReq).size(), reqs);  // no more requests with a route
  EXPECT_LT(h.sim.summary().tracking.max_cross_track_m, 30.0);
  EXPECT_GT(h.sim.summary().tracking.tracked_s, 55.0);
}

TEST(Simulation, RejectsACorruptedTransferWithCrcErrorAndKeepsAsking) {
  Harness h;
  h.run_until(1 * kS);
  h.send_route(9, sim_harness::straight_route_from_start(), [](hn::RouteFrames& fr) {
    fr.frames[2].data[3] ^= 0x01;  // one bit of waypoint 1's east coordinate
  });
  h.run_until(3 * kS);
  hn::PlnRouteAck ack = last_ack(h);
  EXPECT_EQ(ack.route_id, 9U);
  EXPECT_EQ(ack.ack_status, hn::RouteAckStatus::kCrcError);
  EXPECT_FALSE(h.sim.follower().has_route());
  EXPECT_EQ(h.sim.summary().routes_rejected, 1U);
  const std::size_t reqs = h.of(MsgId::kPlnRouteReq).size();
  h.run_until(5 * kS);
  EXPECT_GT(h.of(MsgId::kPlnRouteReq).size(), reqs);
  // The same route sent intact is accepted.
  h.send_route(9, sim_harness::straight_route_from_start());
  h.run_until(6 * kS);
  ack = last_ack(h);
  EXPECT_EQ(ack.ack_status, hn::RouteAckStatus::kAccepted);
  EXPECT_TRUE(h.sim.follower().has_route());
}

TEST(Simulation, IncompleteTransferTimesOut) {
  Harness h;
  h.run_until(1 * kS);
  h.send_route(4, sim_harness::straight_route_from_start(), [](hn::RouteFrames& fr) { --fr.count; });  // no END
  h.run_until(1 * kS + 900'000'000);
  EXPECT_TRUE(h.of(MsgId::kPlnRouteAck).empty());
  h.run_until(2 * kS + 200'000'000);
  const hn::PlnRouteAck ack = last_ack(h);
  EXPECT_EQ(ack.route_id, 4U);
  EXPECT_EQ(ack.ack_status, hn::RouteAckStatus::kIncompleteTimeout);
}

TEST(Simulation, ReBroadcastIsAcknowledgedWithoutRestartingTheRoute) {
  Harness h;
  h.send_route(2, sim_harness::straight_route_from_start());
  h.run_until(20 * kS);
  const std::size_t leg = h.sim.follower().errors().leg;
  h.send_route(2, sim_harness::straight_route_from_start());
  h.run_until(21 * kS);
  EXPECT_EQ(last_ack(h).ack_status, hn::RouteAckStatus::kAccepted);
  EXPECT_EQ(h.sim.summary().route_rebroadcasts, 1U);
  EXPECT_EQ(h.sim.summary().routes_activated, 1U);
  EXPECT_EQ(h.sim.summary().replans, 0U);
  EXPECT_EQ(h.sim.follower().errors().leg, leg);
  // A different route is a replan.
  h.send_route(3, {{h.sim.aircraft().e_m, h.sim.aircraft().n_m, 600.0}, {7000.0, 7000.0, 800.0}});
  h.run_until(22 * kS);
  EXPECT_EQ(h.sim.summary().replans, 1U);
  EXPECT_EQ(h.sim.summary().routes_activated, 2U);
}

TEST(Simulation, RejectsRoutesThatBreakTheLimitsWhenAskedTo) {
  auto cfg = sim_harness::base_config();
  cfg.autopilot.check_limits = true;
  Harness h(cfg);
  hn::PlnLimitsA la;
  la.theta_max_deg = 10.0;
  la.beta_max_deg = 30.0;
  la.l_min_m = 1200.0;
  la.limits_valid = true;
  h.send(la, MsgId::kPlnLimitsA);
  h.run_until(50'000'000);
  // 45 deg turn at the second waypoint > 30 deg.
  h.send_route(5, {{2000, 1000, 500}, {4000, 1000, 500}, {6000, 3000, 500}});
  h.run_until(100'000'000);
  EXPECT_EQ(last_ack(h).ack_status, hn::RouteAckStatus::kRejectedLimits);
  EXPECT_FALSE(h.sim.follower().has_route());
  h.send(la, MsgId::kPlnLimitsA);
  h.send_route(6, {{2000, 1000, 500}, {4000, 1000, 500}, {6000, 1800, 500}});  // 21.8 deg
  h.run_until(150'000'000);
  EXPECT_EQ(last_ack(h).ack_status, hn::RouteAckStatus::kAccepted);
}

TEST(Simulation, FliesThePlanningAirspeedWhileItIsFresh) {
  Harness h;
  hn::PlnLimitsB lb;
  lb.range_m = 200000.0;
  lb.endurance_s = 9000.0;
  lb.max_climb_rate_mps = 5.0;
  lb.planning_airspeed_mps = 42.0;
  h.run_until(40 * kS, [&](Harness& hh) {
    if (hh.clock.now_ns() % 500'000'000 == 0) {
      hh.send(lb, MsgId::kPlnLimitsB);
    }
  });
  EXPECT_DOUBLE_EQ(h.sim.commanded_speed_mps(), 42.0);
  EXPECT_NEAR(h.sim.aircraft().airspeed_mps, 42.0, 0.3);
  ASSERT_FALSE(h.sim.summary().limits.empty());
  EXPECT_TRUE(h.sim.summary().limits.back().has_b);
  EXPECT_DOUBLE_EQ(h.sim.summary().limits.back().b.planning_airspeed_mps, 42.0);
  EXPECT_EQ(h.sim.summary().limits.size(), 1U);  // same content: recorded once
  // Stale after 3 x 500 ms: back to the profile's cruise policy (k * v_max > 42 m/s).
  h.run_until(43 * kS);
  EXPECT_GT(h.sim.commanded_speed_mps(), 45.0);
}

TEST(Simulation, RecordsHeartbeatChanges) {
  Harness h;
  hn::PlnHeartbeat hb;
  hb.planner_state = hn::PlannerState::kNominal;
  h.run_until(3 * kS, [&](Harness& hh) {
    if (hh.clock.now_ns() % kS == 0) {
      hh.send(hb, MsgId::kPlnHeartbeat);
    }
  });
  hb.planner_state = hn::PlannerState::kDegraded;
  hb.stale_eng_fast = true;
  h.send(hb, MsgId::kPlnHeartbeat);
  h.run_until(4 * kS);
  const auto& s = h.sim.summary();
  EXPECT_EQ(s.heartbeat_frames, 5U);
  ASSERT_EQ(s.heartbeats.size(), 2U);
  EXPECT_EQ(s.heartbeats[0].hb.planner_state, hn::PlannerState::kNominal);
  EXPECT_EQ(s.heartbeats[1].hb.planner_state, hn::PlannerState::kDegraded);
  EXPECT_TRUE(s.last_heartbeat.stale_eng_fast);
  EXPECT_NE(s.heartbeat_flags_seen & sim_bus::kEvidenceStale, 0U);
  // A corrupted heartbeat is counted, not used.
  hal::CanFrame f;
  (void)h.codec.encode(hb, 0, f);
  f.data[7] ^= 0xFF;
  (void)h.planner.send(f);
  h.run_until(4 * kS + 50'000'000);
  EXPECT_EQ(h.sim.summary().bad_frames, 1U);
  EXPECT_EQ(h.sim.summary().heartbeat_frames, 5U);
}

// Flies `h` along the straight route from the start to `until_ns`, its bus
// recorded into `log` as a candump text log; false when the recorder could not
// be tapped in. The recorder lives only for this flight: fly `h` no further.
::testing::AssertionResult fly_logged(Harness& h, std::uint64_t until_ns, std::string& log) {
  sim_bus::CandumpLogWriter w;
  w.capture(&log, "vcan0");
  const bool tapped = h.bus.add_tap(w);
  h.send_route(1, sim_harness::straight_route_from_start());
  h.run_until(until_ns);
  return tapped ? ::testing::AssertionSuccess() : ::testing::AssertionFailure() << "add_tap failed";
}

std::string run_logged(std::uint64_t seed) {
  auto cfg = sim_harness::base_config();
  cfg.seed = seed;
  Harness h(cfg);
  std::string log;
  EXPECT_TRUE(fly_logged(h, 30 * kS, log));
  return log;
}

TEST(Simulation, SameSeedGivesByteIdenticalLogs) {
  const std::string a = run_logged(11);
  const std::string b = run_logged(11);
  const std::string c = run_logged(12);
  EXPECT_GT(a.size(), 100000U);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // the air-data noise differs
  // Every line parses back as a candump -L record with 6 decimals.
  const auto recs = sim_bus::parse_candump_log(a, "log");
  EXPECT_GT(recs.size(), 93U * 30U);  // 93 periodic frames per second, plus the route and its ACK
  EXPECT_EQ(a.substr(0, 20), "(0000000000.000000) ");
}

TEST(Simulation, StepDoesNotAllocate) {
  Harness h;
  h.run_until(2 * kS);
  h.send_route(1, sim_harness::straight_route_from_start());
  h.rx.reserve(100000);
  {
    alloc_probe::Scope negative;
    std::vector<int> v(8);
    ASSERT_GT(negative.counts().total(), 0U);
  }
  hal::CanFrame f;
  alloc_probe::Scope scope;
  for (int i = 0; i < 3000; ++i) {  // 30 s, with the route transfer and its ACK inside
    h.sim.step(h.clock.now_ns());
    while (h.planner.receive(f) == hal::RxStatus::kFrame) {
    }
    h.clock.advance_ns(10'000'000);
  }
  EXPECT_EQ(scope.counts().total(), 0U);
  EXPECT_TRUE(h.sim.follower().has_route());
}

TEST(Simulation, NextWakeupPointsAtTheNextDueFrame) {
  Harness h;
  h.sim.step(0);
  const std::uint64_t w = h.sim.next_wakeup_ns();
  EXPECT_GT(w, 0U);
  EXPECT_LE(w, 20'000'000U);  // at most one physics step away
  // Event-driven stepping gives the same frames as fixed 1 ms ticks.
  Harness a, b;
  while (a.clock.now_ns() < 3 * kS) {
    a.sim.step(a.clock.now_ns());
    a.drain();
    const std::uint64_t next = a.sim.next_wakeup_ns();
    ASSERT_GT(next, a.clock.now_ns());
    a.clock.set_ns(next);
  }
  b.tick_ns = 1'000'000;
  b.run_until(a.clock.now_ns() - 1);
  ASSERT_EQ(a.rx.size(), b.rx.size());
  for (std::size_t i = 0; i < a.rx.size(); ++i) {
    EXPECT_TRUE(hal::same_content(a.rx[i].frame, b.rx[i].frame)) << i;
    EXPECT_EQ(a.rx[i].frame.timestamp_ns, b.rx[i].frame.timestamp_ns) << i;
  }
}

TEST(Simulation, RejectsBadConfiguration) {
  hal::ManualClock clock;
  sim_bus::VirtualBus bus(clock);
  auto& port = bus.attach("sim");
  auto cfg = sim_harness::base_config();
  cfg.physics_step_ns = 0;
  EXPECT_THROW({ sim_bus::Simulation sim(cfg, port); }, std::invalid_argument);
  cfg = sim_harness::base_config();
  cfg.publish.id_base = 0x301;
  EXPECT_THROW({ sim_bus::Simulation sim(cfg, port); }, std::invalid_argument);
  cfg = sim_harness::base_config();
  cfg.airframe.wing_area_m2 = -1.0;
  EXPECT_THROW({ sim_bus::Simulation sim(cfg, port); }, std::invalid_argument);
}

TEST(Simulation, SummaryJsonParsesAndCarriesTheRun) {
  if (std::system("/usr/bin/python3 -c 'import json' 2>/dev/null") != 0) {
    UAV_SKIP_OR_FAIL("UAV_REQUIRE_TOOLS", "needs /usr/bin/python3 to parse the JSON independently");
  }
  Harness h;
  sim_bus::FaultSchedule sched;
  sched.source = "test";
  sim_bus::FaultSpec stop;
  stop.type = sim_bus::FaultType::kStopMessage;
  stop.message = MsgId::kEngFast;
  stop.start_ns = 2 * kS;
  stop.end_ns = 3 * kS;
  stop.label = "fault[0] stop_message ENG_FAST";
  sched.faults.push_back(stop);
  h.sim.set_fault_schedule(sched);
  h.send_route(1, sim_harness::straight_route_from_start());
  hn::PlnLimitsA la;
  la.theta_max_deg = NAN;  // not available: must come out as null
  la.limits_valid = true;
  h.send(la, MsgId::kPlnLimitsA);
  h.run_until(5 * kS);
  const auto path = (std::filesystem::temp_directory_path() / "sim_summary_test.json").string();
  {
    std::ofstream os(path);
    sim_bus::write_summary_json(h.sim.summary(), os);
  }
  const std::string check =
      "/usr/bin/python3 -c \"import json,sys; d=json.load(open(sys.argv[1])); "
      "assert d['routes']['activated']==1; assert d['routes']['records'][0]['ack']=='ACCEPTED'; "
      "assert d['limits'][0]['theta_max_deg'] is None; assert d['limits'][0]['source']=='LIVE'; "
      "assert d['faults'][0]['type']=='stop_message'; assert d['faults'][0]['frames_affected']==20; "
      "assert d['faults'][0]['expected']==['stale','degraded']; assert d['frames']['sent']['ENG_FAST']==81; "
      "assert d['time_to_goal_s'] is None; assert abs(d['mission_time_s']-5.0)<1e-9\" " + path;
  // 0..5 s inclusive: 101 ENG_FAST slots, 20 of them stopped.
  EXPECT_EQ(std::system(check.c_str()), 0) << path;
  std::filesystem::remove(path);
}

TEST(Simulation, ARecordedLogReplaysTheSameFramesAtTheSameTimes) {
  Harness h;
  std::string log;
  ASSERT_TRUE(fly_logged(h, 10 * kS, log));
  // What the planner's port saw, replayed from the text log into a fresh port.
  hal::ManualClock clock(0);
  sim_bus::CandumpReplayPort replay(sim_bus::parse_candump_log(log, "run"), clock, 0);
  std::vector<hal::CanFrame> replayed;
  hal::CanFrame f;
  while (!replay.finished()) {
    while (replay.receive(f) == hal::RxStatus::kFrame) {
      replayed.push_back(f);
    }
    clock.advance_ns(1'000'000);
  }
  // The log also holds the planner port's own frames (the route), which that port did not receive.
  std::vector<hal::CanFrame> expected;
  for (const auto& r : h.rx) {
    expected.push_back(r.frame);
  }
  std::size_t j = 0;
  for (const auto& e : expected) {
    while (j < replayed.size() && !(hal::same_content(replayed[j], e) && replayed[j].timestamp_ns == e.timestamp_ns)) {
      ++j;
    }
    ASSERT_LT(j, replayed.size()) << "frame missing from the replay";
    ++j;
  }
  EXPECT_EQ(replayed.size(), expected.size() + 5U);  // + HDR, 3 WP, END sent by the planner port
}

TEST(Simulation, FliesTheSeedRouteOverTheSeedTerrainToTheGoal) {
  auto cfg = sim_harness::base_config();
  cfg.peaks = {{3000, 4000, 3000, 1500}, {5000, 4500, 3000, 1200}};
  cfg.clearance_m = 100.0;
  Harness h(cfg);
  // The seed's own UAV1 result (docs/seed-scenario.md), 8941 m, climbs up to 16.3 deg.
  const std::vector<hn::RouteWaypoint> seed{{2000, 1000, 500},
                                            {3242.88, 1709.32, 622.507},
                                            {5737.77, 2607.75, 1399.62},
                                            {6726.58, 4560.34, 1492.76},
                                            {7000, 7000, 800}};
  h.send_route(1, seed);
  h.tick_ns = 20'000'000;
  h.run_until(600 * kS);
  const auto& s = h.sim.summary();
  EXPECT_TRUE(s.goal_reached);
  EXPECT_FALSE(s.terrain_impact);
  EXPECT_EQ(s.time_below_clearance_s, 0.0);
  // The route clears the terrain by far more than 100 m; the flown track stays close to it.
  EXPECT_GT(s.min_clearance_m, 300.0);
  EXPECT_LT(s.tracking.max_vertical_m, 30.0);
  EXPECT_LT(s.tracking.mean_cross_track_m, 10.0);
  // 8.94 km at no less than the climb speed (~23 m/s) and no more than the top speed (~54 m/s in the dive).
  EXPECT_GT(s.time_to_goal_s, 8941.0 / 54.0);
  EXPECT_LT(s.time_to_goal_s, 8941.0 / 23.0);
  EXPECT_GT(s.fuel_used_kg, 0.0);
}

TEST(Simulation, TheLogDecodesWithTheProjectsDbcInPythonCan) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  const std::string root = src != nullptr ? src : ".";
  const std::string dbc = root + "/hal/dbc/uav_native.dbc";
  if (std::system("/usr/bin/python3 -c 'import can, canmatrix' 2>/dev/null") != 0 || !std::filesystem::exists(dbc)) {
    UAV_SKIP_OR_FAIL("UAV_REQUIRE_TOOLS", "needs /usr/bin/python3 with python3-can and python3-canmatrix, and " << dbc);
  }
  const auto path = (std::filesystem::temp_directory_path() / "sim_dbc_check.log").string();
  Harness h;
  {
    sim_bus::CandumpLogWriter w;
    w.open(path, "vcan0");
    ASSERT_TRUE(h.bus.add_tap(w));
    h.send_route(1, sim_harness::straight_route_from_start());
    h.run_until(5 * kS - 1);
    w.close();
  }
  const auto& s = h.sim.aircraft();
  // 0..4.99 s: 100 ENG_FAST, 50 NAV_POS, 5 FUEL_STATE, one route transfer and its ACK.
  std::ostringstream cmd;
  cmd << "/usr/bin/python3 " << root << "/sim_bus/tests/decode_log_with_dbc.py " << path << " " << dbc
      << " ENG_FAST=100 NAV_POS=50 FUEL_STATE=5 PLN_ROUTE_WP=3 PLN_ROUTE_ACK=1"
      << " NAV_POS.PositionEast~" << s.e_m << "~" << 0.1 * s.airspeed_mps
      << " NAV_ALT.PositionUp~" << s.u_m << "~2 PLN_ROUTE_ACK.AckStatus~0~0";
  EXPECT_EQ(std::system(cmd.str().c_str()), 0) << cmd.str();
  std::filesystem::remove(path);
}

}  // namespace
