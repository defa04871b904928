// The lockstep runner: the onboard application (firmware::App) and the
// simulator on one in-process bus. Determinism of the whole loop, the main
// job's 30 % power loss on a hot day (limits, replan, the new route against
// the truth's climb capability, goal and clearance), the last valid route
// kept when no route fits, and the replay of a recording into a fresh
// application.
#include <cstdio>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "candump_line.hpp"
#include "hal/linux/socketcan_port.hpp"
#include "lockstep_fixture.hpp"
#include "planner/route_checker.hpp"
#include "sim_bus/aircraft.hpp"
#include "sim_bus/atmosphere.hpp"
#include "sim_bus/candump_log.hpp"
#include "sim_bus/engine.hpp"
#include "sim_runner/replay.hpp"
#include "sim_runner/report.hpp"

namespace {

using candump_line::is_candump_line;
using lockstep_fixture::kRadToDeg;
using lockstep_fixture::kS;
namespace hn = hal::native;

// The truth's steepest steady climb (deg) at altitude z: the best over the
// speeds the simulated autopilot climbs at (at least the minimum-drag speed
// and 1.2 stall speeds) of asin((T - D) / W), T = eta P_full / V with the
// simulator's own lapse law and the engine's health, D from the drag polar at
// n = 1. Written here from the truth models' parameters, independently of the
// planner's model.
double truth_max_climb_deg(const sim_runner::Mission& m, double z_m, double isa_offset_k, double health) {
  sim_bus::Atmosphere atmo;
  sim_bus::AtmosphereConfig ac = m.sim.atmosphere;
  ac.isa_offset_k = isa_offset_k;
  EXPECT_EQ(atmo.configure(ac), sim_bus::AtmosphereStatus::kOk);
  const sim_bus::AirState air = atmo.at(z_m);
  const sim_bus::AirframeParams& af = m.sim.airframe;
  const double mass = af.mass_empty_kg + af.fuel_mass_kg;
  const double w = mass * 9.80665;
  const double p = m.sim.engine.rated_power_w * sim_bus::lapse_ratio(m.sim.engine.lapse, air) * health;
  const double rho = air.density_kgpm3;
  const double v_md = std::sqrt(2.0 * w / (rho * af.wing_area_m2)) * std::pow(af.k_induced / af.cd0, 0.25);
  const double v_stall = std::sqrt(2.0 * w / (rho * af.wing_area_m2 * af.cl_max));
  double best = -1.0;
  for (double v = std::max(v_md, 1.2 * v_stall); v <= 80.0; v += 0.01) {
    const double q = 0.5 * air.density_kgpm3 * v * v;
    const double cl = w / (q * af.wing_area_m2);
    const double drag = q * af.wing_area_m2 * (af.cd0 + af.k_induced * cl * cl);
    const double thrust = af.prop_efficiency * p / v;
    best = std::max(best, (thrust - drag) / w);
  }
  return std::asin(std::clamp(best, -1.0, 1.0)) * kRadToDeg;
}

sim_runner::LockstepOptions capturing(std::string* log) {
  sim_runner::LockstepOptions o;
  o.log_capture = log;
  return o;
}

// A lockstep run of a mission with its candump log captured in `log`.
struct LoggedRun {
  std::string log;
  sim_runner::LockstepRunner runner;
  explicit LoggedRun(const sim_runner::Mission& m) : runner(m, capturing(&log)) {}
  // Flies the mission to its end and closes the log; why it stopped.
  sim_runner::StopReason run() {
    const sim_runner::StopReason why = runner.run();
    runner.close_log();
    return why;
  }
};

std::string run_log(const sim_runner::Mission& m) {
  LoggedRun r(m);
  EXPECT_EQ(r.run(), sim_runner::StopReason::kGoalReached);
  return r.log;
}

sim_runner::MissionReport report_of(const sim_runner::LockstepRunner& r, const sim_runner::Mission& m) {
  return sim_runner::build_report(sim_runner::lockstep_report_inputs(r, m));
}

const sim_bus::LimitsSample* first_limits_after(const sim_bus::Summary& s, std::uint64_t t_ns, std::uint8_t epoch_not) {
  for (const sim_bus::LimitsSample& l : s.limits) {
    if (l.t_ns >= t_ns && l.a.limits_epoch != epoch_not) {
      return &l;
    }
  }
  return nullptr;
}

const sim_bus::LimitsSample* last_limits_before(const sim_bus::Summary& s, std::uint64_t t_ns) {
  const sim_bus::LimitsSample* out = nullptr;
  for (const sim_bus::LimitsSample& l : s.limits) {
    if (l.t_ns >= t_ns) {
      break;
    }
    out = &l;
  }
  return out;
}

}  // namespace

TEST(Lockstep, ThePlannersPortHasTheSocketCanBackendsNativeFilter) {
  for (std::uint16_t base : {std::uint16_t{0x300}, std::uint16_t{0x000}, std::uint16_t{0x7C0}}) {
    const sim_bus::RxFilter f = sim_runner::native_block_rx_filter(base);
    const hal::socketcan::FilterSpec g = hal::socketcan::native_block_filter(base);
    EXPECT_EQ(f.id, g.id);
    EXPECT_EQ(f.mask, g.mask);
  }
  // And it is installed: a 29-bit frame whose low 11 bits are a native id,
  // a remote frame and a neighbour's id do not reach the App's port.
  sim_runner::LockstepRunner r(lockstep_fixture::seed_mission());
  sim_bus::VirtualPort& other = r.bus().attach("intruder");
  const std::uint64_t before = r.planner_port().rx_pending();
  hal::CanFrame f;
  f.len = 8;
  f.id = hal::kCanEffFlag | (0x155U << 11U) | 0x310U;
  ASSERT_EQ(other.send(f), hal::TxStatus::kOk);
  f.id = hal::kCanRtrFlag | 0x310U;
  ASSERT_EQ(other.send(f), hal::TxStatus::kOk);
  f.id = 0x340U;
  ASSERT_EQ(other.send(f), hal::TxStatus::kOk);
  EXPECT_EQ(r.planner_port().rx_pending(), before);
  f.id = 0x310U;  // a native id does arrive
  ASSERT_EQ(other.send(f), hal::TxStatus::kOk);
  EXPECT_EQ(r.planner_port().rx_pending(), before + 1U);
}

TEST(Lockstep, SameSeedGivesByteIdenticalLogs) {
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/hot-day-power-loss.toml");
  const std::string a = run_log(m);
  const std::string b = run_log(m);
  ASSERT_GT(a.size(), 100000U);
  EXPECT_TRUE(a == b) << "two runs with the same seed differ";
  // candump -L lines with exactly 6 decimals.
  std::istringstream in(a);
  std::string line;
  std::size_t n = 0;
  std::size_t bad = 0;
  while (std::getline(in, line)) {
    ++n;
    bad += is_candump_line(line, "vcan0") ? 0U : 1U;
  }
  EXPECT_EQ(bad, 0U);
  EXPECT_GT(n, 20000U);
  // Another seed changes the air-data noise and with it the log.
  sim_runner::Mission m2 = m;
  m2.sim.seed = m.sim.seed + 1;
  EXPECT_FALSE(run_log(m2) == a);
}

TEST(Lockstep, ThirtyPercentPowerLossOnAHotDayDropsTheLimitsReplansAndReachesTheGoal) {
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/hot-day-power-loss.toml");
  ASSERT_EQ(m.faults.faults.size(), 2U);
  const sim_bus::FaultSpec& loss = m.faults.faults[1];
  ASSERT_EQ(loss.type, sim_bus::FaultType::kEnginePowerLoss);
  ASSERT_DOUBLE_EQ(loss.fraction, 0.3);
  const std::uint64_t t_loss = loss.start_ns;

  sim_runner::LockstepRunner r(m);
  ASSERT_EQ(r.run(), sim_runner::StopReason::kGoalReached);
  const sim_bus::Summary& s = r.sim().summary();

  // The truth: the available power drops by 30 % at the loss.
  double p_before = NAN;
  double p_after = NAN;
  for (const sim_runner::TrackSample& t : r.recorder().track()) {
    if (t.t_s < static_cast<double>(t_loss) * 1e-9 - 0.5) {
      p_before = t.power_available_w;
    } else if (t.t_s > static_cast<double>(t_loss) * 1e-9 + 0.5 && std::isnan(p_after)) {
      p_after = t.power_available_w;
    }
  }
  EXPECT_NEAR(p_after / p_before, 0.7, 0.01);

  // The planner: a new limits epoch within half a second of the loss (the
  // next ENG_AUX, 200 ms, carries it), theta_max lower by the truth's ratio
  // of excess thrust (the model is calibrated by the measured power).
  const sim_bus::LimitsSample* before = last_limits_before(s, t_loss);
  ASSERT_NE(before, nullptr);
  const sim_bus::LimitsSample* after = first_limits_after(s, t_loss, before->a.limits_epoch);
  ASSERT_NE(after, nullptr);
  EXPECT_LE(after->t_ns, t_loss + 500'000'000ULL);
  EXPECT_EQ(after->a.limits_source, hn::LimitsSource::kLive);
  EXPECT_FALSE(after->a.degraded);
  const double z_at_loss = [&]() -> double {
    for (const sim_runner::TrackSample& t : r.recorder().track()) {
      if (t.t_s >= static_cast<double>(t_loss) * 1e-9) {
        return t.u_m;
      }
    }
    return NAN;
  }();
  const double truth_full = truth_max_climb_deg(m, z_at_loss, 20.0, 1.0);
  const double truth_weak = truth_max_climb_deg(m, z_at_loss, 20.0, 0.7);
  const double published_ratio = std::sin(after->a.theta_max_deg / kRadToDeg) / std::sin(before->a.theta_max_deg / kRadToDeg);
  const double truth_ratio = std::sin(truth_weak / kRadToDeg) / std::sin(truth_full / kRadToDeg);
  EXPECT_NEAR(published_ratio, truth_ratio, 0.01) << "theta " << before->a.theta_max_deg << " -> " << after->a.theta_max_deg
                                                  << " deg; truth " << truth_full << " -> " << truth_weak << " deg";
  // The health-calibrated model agrees with the truth at this altitude (the
  // lapse laws differ, the calibration absorbs it where it is measured).
  EXPECT_NEAR(before->a.theta_max_deg, truth_full, 0.5);
  EXPECT_NEAR(after->a.theta_max_deg, truth_weak, 0.5);
  EXPECT_LT(after->a.theta_max_deg, before->a.theta_max_deg - 5.0);

  // A replan for LIMITS_CHANGED follows within 1.5 s (inputs settle for 1 s),
  // and the autopilot accepts and flies it.
  const sim_bus::RouteRecord* replan = nullptr;
  for (const sim_bus::RouteRecord& rec : s.routes) {
    if (rec.activated && rec.t_ns >= t_loss) {
      replan = &rec;
      break;
    }
  }
  ASSERT_NE(replan, nullptr);
  EXPECT_EQ(replan->reason, hn::ReplanReason::kLimitsChanged);
  EXPECT_LE(replan->t_ns, t_loss + 1'500'000'000ULL);
  EXPECT_EQ(replan->ack, hn::RouteAckStatus::kAccepted);
  EXPECT_EQ(replan->limits_epoch, after->a.limits_epoch);

  // The new route obeys the new limits: every climbing segment is within
  // what the weakened truth aircraft can climb at the segment's top.
  const sim_runner::BusRoute* route = nullptr;
  for (const sim_runner::BusRoute& b : r.routes().routes()) {
    if (b.header.route_id == replan->route_id && b.crc16 == replan->crc16) {
      route = &b;
    }
  }
  ASSERT_NE(route, nullptr);
  ASSERT_GE(route->waypoints.size(), 2U);
  for (std::size_t k = 0; k + 1 < route->waypoints.size(); ++k) {
    const auto& a = route->waypoints[k];
    const auto& b = route->waypoints[k + 1];
    const double climb = std::atan2(b.up_m - a.up_m, std::hypot(b.east_m - a.east_m, b.north_m - a.north_m)) * kRadToDeg;
    if (climb > 0.0) {
      EXPECT_LE(climb, truth_max_climb_deg(m, b.up_m, 20.0, 0.7)) << "segment " << k;
    }
  }

  // The mission: goal reached, clearance kept, both faults seen.
  EXPECT_TRUE(s.goal_reached);
  EXPECT_FALSE(s.terrain_impact);
  EXPECT_GE(s.min_clearance_m, m.sim.clearance_m);
  ASSERT_EQ(s.faults.size(), 2U);
  EXPECT_TRUE(s.faults[0].seen);
  EXPECT_TRUE(s.faults[1].seen);
  EXPECT_NE(s.faults[1].evidence & sim_bus::kEvidenceReplan, 0U);
  EXPECT_EQ(r.app().counters().no_solution, 0U);

  // The report says the same.
  const sim_runner::MissionReport rep = report_of(r, m);
  EXPECT_TRUE(rep.passed);
  ASSERT_EQ(rep.events.size(), 2U);
  const sim_runner::EventLimits& ev = rep.events[1];
  EXPECT_TRUE(ev.has_before);
  EXPECT_TRUE(ev.has_after);
  EXPECT_TRUE(ev.replanned);
  EXPECT_DOUBLE_EQ(ev.before.theta_max_deg, before->a.theta_max_deg);
  EXPECT_NEAR(ev.after.power_available_w / ev.before.power_available_w, 0.7, 0.01);
  ASSERT_EQ(rep.routes.size(), 3U);
  EXPECT_EQ(rep.routes[1].reason, "LIMITS_CHANGED");
  // The third route: the weakened aircraft, still at cruise speed, fell more
  // than rejoin_below_m below the new route's first climb, and the App
  // planned again from where it was (the simulator's own vertical error, on
  // its side of the bus, says so at the last sample before the replan).
  EXPECT_EQ(rep.routes[2].reason, "ROUTE_VIOLATES_LIMITS");
  const sim_bus::RouteRecord* third = nullptr;
  for (const sim_bus::RouteRecord& rec : s.routes) {
    if (rec.activated && rec.t_ns > replan->t_ns) {
      third = &rec;
      break;
    }
  }
  ASSERT_NE(third, nullptr);
  // Within the second before the replan (the App decides on its nav frames
  // and projects onto the nearest segment, the simulator measures against
  // the leg it flies: 2 m allowed for the difference).
  double lowest_m = 0.0;
  for (const sim_runner::TrackSample& t : r.recorder().track()) {
    const double third_s = static_cast<double>(third->t_ns) * 1e-9;
    if (t.t_s >= third_s - 1.0 && t.t_s <= third_s) {
      lowest_m = std::min(lowest_m, t.vertical_m);
    }
  }
  EXPECT_LT(lowest_m, -m.app.rejoin_below_m + 2.0);
}

TEST(Lockstep, APowerLossOnTheSecondPeaksShoulderIsReplannedUnderTheWeakenedEngine) {
  // Power loss at 90 s on the shoulder of the second peak (hot day): the
  // replan from there under the reduced limits finds a route (the roadmap
  // planner found none here), the heartbeat stays nominal, and the new route
  // keeps the weakened truth's climb limits (checked against the truth, not
  // the planner's limits) all the way to the goal.
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/hot-day-power-loss-late.toml");
  const std::uint64_t t_loss = m.faults.faults.at(1).start_ns;
  sim_runner::LockstepRunner r(m);
  ASSERT_TRUE(r.run_until(static_cast<double>(t_loss) * 1e-9 - 0.1));
  const std::uint8_t route_before = r.app().active_route().route_id;
  const std::uint64_t plans_before = r.app().counters().replans_started;
  ASSERT_TRUE(r.app().active_route().valid);
  ASSERT_TRUE(r.run_until(static_cast<double>(t_loss) * 1e-9 + 3.0));
  EXPECT_GT(r.app().counters().replans_started, plans_before);
  EXPECT_EQ(r.app().counters().no_solution, 0U);
  EXPECT_FALSE(r.app().holding_last_route());
  EXPECT_EQ(r.app().state(), hn::PlannerState::kNominal);
  ASSERT_NE(r.app().active_route().route_id, route_before);
  EXPECT_EQ(r.app().active_route().bus_reason, hn::ReplanReason::kLimitsChanged);
  const hn::PlnHeartbeat& hb = r.sim().summary().last_heartbeat;
  EXPECT_EQ(hb.planner_state, hn::PlannerState::kNominal);
  EXPECT_FALSE(hb.holding_last_route);
  const std::uint8_t new_route = r.app().active_route().route_id;
  EXPECT_EQ(r.sim().follower().route().route_id, new_route);
  const sim_bus::SimRoute& flown = r.sim().follower().route();
  for (std::size_t k = 0; k + 1 < flown.count; ++k) {
    const auto& a = flown.points[k];
    const auto& b = flown.points[k + 1];
    const double climb = std::atan2(b.u_m - a.u_m, std::hypot(b.e_m - a.e_m, b.n_m - a.n_m)) * kRadToDeg;
    if (climb > 0.0) {
      EXPECT_LE(climb, truth_max_climb_deg(m, b.u_m, 20.0, 0.7)) << "segment " << k;
    }
  }
  ASSERT_EQ(r.run(), sim_runner::StopReason::kGoalReached);
  EXPECT_EQ(r.app().counters().no_solution, 0U);
  EXPECT_TRUE(r.sim().summary().goal_reached);
  EXPECT_GE(r.sim().summary().min_clearance_m, 100.0);
}

namespace {
sim_runner::Mission high_start_mission() {
  sim_runner::MissionFiles f;
  f.scenario_path = "scenarios/paper-uav1-high-start.toml";
  f.profile_path = "profiles/uav1.toml";
  return sim_runner::load_mission(f);
}

// Mission time of the first route activation (or -1 within `limit_s`).
double first_route_s(sim_runner::LockstepRunner& r, double limit_s) {
  for (double t = 0.5; t <= limit_s; t += 0.5) {
    if (!r.run_until(t)) {
      return -1.0;
    }
    if (r.app().active_route().valid) {
      return static_cast<double>(r.app().active_route().activated_ns) * 1e-9;
    }
  }
  return -1.0;
}
}  // namespace

TEST(Lockstep, FromAHighStartTheDescentLimitedMissionIsPlannedAtOnceAndFlown) {
  // From 3000 m the 2200 m descent to the goal is close to theta_max. The
  // planner's own attempts are the only retry policy
  // (the same as uav-plan's); the first plan finds a route, no NO_SOLUTION is
  // ever reported, and the flight reaches the goal above the clearance.
  const sim_runner::Mission m = high_start_mission();
  sim_runner::LockstepRunner r(m);
  const double first_s = first_route_s(r, 20.0);
  ASSERT_GE(first_s, 0.0);
  EXPECT_LE(first_s, 10.0);
  EXPECT_EQ(r.app().counters().no_solution, 0U);
  EXPECT_EQ(r.app().counters().replans_started, 1U);
  ASSERT_EQ(r.run(), sim_runner::StopReason::kGoalReached);
  EXPECT_TRUE(r.sim().summary().goal_reached);
  EXPECT_EQ(r.app().counters().no_solution, 0U);
  EXPECT_GE(r.sim().summary().min_clearance_m, 100.0);
}

TEST(Lockstep, AReplayOfTheRecordingIntoAFreshApplicationYieldsTheSameRoutes) {
  const sim_runner::Mission m = lockstep_fixture::seed_mission("scenarios/faults/hot-day-power-loss.toml");
  LoggedRun logged(m);
  ASSERT_EQ(logged.run(), sim_runner::StopReason::kGoalReached);
  const sim_runner::LockstepRunner& r = logged.runner;
  const auto records = sim_bus::parse_candump_log(logged.log, "lockstep");
  const sim_runner::ReplayResult res = sim_runner::replay_log(records, m.app);
  ASSERT_GE(res.recorded_routes.size(), 2U);
  EXPECT_GT(res.planner_frames, 1000U);
  const sim_runner::RouteComparison c = sim_runner::compare_routes(res.recorded_routes, res.replayed_routes);
  EXPECT_TRUE(c.same) << c.detail;
  EXPECT_EQ(c.max_point_error_m, 0.0);
  // The routes in the log are the ones the autopilot accepted.
  std::size_t activated = 0;
  for (const sim_bus::RouteRecord& rec : r.sim().summary().routes) {
    if (!rec.activated) {
      continue;
    }
    ASSERT_LT(activated, res.recorded_routes.size());
    EXPECT_EQ(rec.route_id, res.recorded_routes[activated].header.route_id);
    EXPECT_EQ(rec.crc16, res.recorded_routes[activated].crc16);
    ++activated;
  }
  EXPECT_EQ(activated, res.recorded_routes.size());
  // Control: the same recording replayed at another loop rate puts frames
  // into other cycles, so the plans start from other positions.
  sim_runner::ReplayOptions other;
  other.rate_hz = 15.0;
  const sim_runner::ReplayResult res2 = sim_runner::replay_log(records, m.app, other);
  EXPECT_FALSE(sim_runner::compare_routes(res.recorded_routes, res2.replayed_routes).same);
  // ... but within a few tens of metres the routes agree.
  sim_runner::RouteTolerance tol;
  tol.waypoint_m = 50.0;
  tol.start_m = 50.0;
  EXPECT_TRUE(sim_runner::compare_routes(res.recorded_routes, res2.replayed_routes, tol).same);
}
