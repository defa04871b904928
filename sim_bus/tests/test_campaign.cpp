// The Monte Carlo campaign (docs/campaign.md), in process:
//  - the Wilson interval against its defining score equation and a published
//    value (n = 1000, no events: upper bound 0.38 %);
//  - the design-point limits against the seed's Table 2 (UAV1 at 1000 m ISA:
//    theta_max 26.87 deg, beta_max 47.34 deg, as the profile was fitted);
//  - missions: a function of (seed, index); every drawn value inside its
//    documented range, the start above the terrain by the documented margin
//    (terrain from our own Gaussian sum), the fault shares near their
//    settings;
//  - the safe-start check against geometry: facing a wall it fails, turned
//    away it passes;
//  - the outcomes against the simulator's truth as recorded along the track
//    (clearance from our own terrain evaluation, contact, goal);
//  - worker processes: the same results for --jobs 1 and 3.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include "sim_runner/campaign.hpp"
#include "sim_runner/campaign_report.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/toml_reader.hpp"

namespace {

using sim_runner::Policy;

constexpr double kZ95 = 1.959963984540054;

sim_runner::CampaignSetup setup(std::uint64_t seed, std::size_t missions) {
  sim_runner::CampaignSetup s;
  s.options.seed = seed;
  s.options.missions = missions;
  s.options.engine_failure_share = 0.0;  // the powered missions; the engine-failure tests set their own share
  s.aircraft.push_back({"uav1", uavcfg::load_profile("profiles/uav1.toml")});
  s.aircraft.push_back({"uav2", uavcfg::load_profile("profiles/uav2.toml")});
  return s;
}

double terrain(const uavcfg::Scenario& s, double x, double y) {
  double z = 0.0;
  for (const auto& p : s.world.peaks()) {
    z += p.height_m * std::exp(-((x - p.x_m) * (x - p.x_m) + (y - p.y_m) * (y - p.y_m)) / (p.spread_m * p.spread_m));
  }
  return z;
}

// The lowest height of a flown track above the test's own terrain.
double lowest_above_terrain(const std::vector<sim_runner::TrackSample>& track, const uavcfg::Scenario& sc) {
  double low = 1e9;
  for (const sim_runner::TrackSample& t : track) {
    low = std::min(low, t.u_m - terrain(sc, t.e_m, t.n_m));
  }
  return low;
}

}  // namespace

TEST(Campaign, WilsonIntervalSolvesTheScoreEquation) {
  for (const auto& [k, n] : std::vector<std::pair<std::size_t, std::size_t>>{
           {1, 10}, {5, 10}, {9, 10}, {3, 1000}, {47, 1000}, {980, 1000}, {500, 1000}}) {
    const sim_runner::Interval w = sim_runner::wilson_interval(k, n);
    const double p = static_cast<double>(k) / static_cast<double>(n);
    const double nn = static_cast<double>(n);
    ASSERT_LT(w.lo, p);
    ASSERT_GT(w.hi, p);
    // Both ends are the p0 at which the score statistic equals z.
    EXPECT_NEAR(std::fabs(p - w.lo) / std::sqrt(w.lo * (1.0 - w.lo) / nn), kZ95, 1e-9) << k << "/" << n;
    EXPECT_NEAR(std::fabs(p - w.hi) / std::sqrt(w.hi * (1.0 - w.hi) / nn), kZ95, 1e-9) << k << "/" << n;
  }
  // No events in 1000: [0, z^2 / (n + z^2)] = [0, 0.003827].
  const sim_runner::Interval zero = sim_runner::wilson_interval(0, 1000);
  EXPECT_EQ(zero.lo, 0.0);
  EXPECT_NEAR(zero.hi, 0.003827, 5e-6);
  const sim_runner::Interval all = sim_runner::wilson_interval(50, 50);
  EXPECT_EQ(all.hi, 1.0);
  EXPECT_NEAR(all.lo, 50.0 / (50.0 + kZ95 * kZ95), 1e-12);
  const sim_runner::Interval none = sim_runner::wilson_interval(0, 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
}

TEST(Campaign, DesignPointLimitsAreTheSeedsTable2) {
  const auto p = uavcfg::load_profile("profiles/uav1.toml");
  const planner::Limits d = sim_runner::design_point_limits(p);
  EXPECT_NEAR(d.theta_max_rad * 180.0 / std::numbers::pi, 26.87, 0.01);
  EXPECT_NEAR(d.beta_max_rad * 180.0 / std::numbers::pi, 47.34, 0.01);
  EXPECT_EQ(d.band_count, 0U);  // one value for the whole flight
  EXPECT_DOUBLE_EQ(d.min_segment_m, 1200.0);
  const planner::Limits g = sim_runner::generic_limits(p, sim_runner::CampaignOptions{});
  EXPECT_DOUBLE_EQ(g.theta_max_rad, std::numbers::pi / 4.0);
  EXPECT_DOUBLE_EQ(g.beta_max_rad, std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(g.min_segment_m, d.min_segment_m);
}

TEST(Campaign, MissionsAreAFunctionOfSeedAndIndexAndStayInTheirRanges) {
  const sim_runner::CampaignSetup s = setup(7, 120);
  std::size_t power = 0;
  std::size_t cht = 0;
  std::size_t drop = 0;
  std::size_t bias = 0;
  std::size_t uav2 = 0;
  for (std::size_t i = 0; i < s.options.missions; ++i) {
    const sim_runner::DrawnMission d = sim_runner::draw_mission(s, i);
    const sim_runner::CampaignMission& m = d.mission;
    const sim_runner::DrawnMission again = sim_runner::draw_mission(s, i);
    ASSERT_EQ(m.seed, again.mission.seed);
    ASSERT_EQ(m.start_m, again.mission.start_m);
    ASSERT_EQ(m.faults.power_loss_fraction, again.mission.faults.power_loss_fraction);
    ASSERT_EQ(d.scenario_text, again.scenario_text);
    EXPECT_EQ(m.index, i);
    EXPECT_GE(m.isa_offset_k, -10.0);
    EXPECT_LE(m.isa_offset_k, 30.0);
    EXPECT_GE(m.start_m[2], 300.0);
    EXPECT_LE(m.start_m[2], 3000.0);
    EXPECT_GE(m.start_m[2], terrain(d.scenario, m.start_m[0], m.start_m[1]) + 100.0 + 150.0 - 1e-6) << i;
    EXPECT_LE(m.start_m[2], m.box_top_m - 150.0 + 1e-6);
    EXPECT_NEAR(d.scenario.query.start_m.z(), m.start_m[2], 1e-9);
    EXPECT_EQ(d.scenario.isa_offset_k.value_or(-99.0), m.isa_offset_k);
    const sim_runner::MissionFaults& f = m.faults;
    if (f.power_loss) {
      ++power;
      EXPECT_GE(f.power_loss_fraction, 0.10);
      EXPECT_LE(f.power_loss_fraction, 0.60);
      EXPECT_GE(f.power_loss_at_s, 10.0);
    }
    cht += f.cht_overheat ? 1U : 0U;
    bias += f.sensor_bias ? 1U : 0U;
    drop += f.dropouts > 0 ? 1U : 0U;
    EXPECT_LE(f.dropouts, sim_runner::kMaxDropouts);
    for (std::size_t k = 0; k < f.dropouts; ++k) {
      EXPECT_GE(f.dropout[k].duration_s, 0.5);
      EXPECT_LE(f.dropout[k].duration_s, 20.0);
    }
    if (f.sensor_bias) {
      EXPECT_LE(std::fabs(f.pressure_bias_pa), 300.0);
      EXPECT_LE(std::fabs(f.oat_bias_k), 3.0);
      EXPECT_LE(std::fabs(f.tas_bias_mps), 2.0);
    }
    EXPECT_FALSE(f.engine_failure);  // share 0 by default
    uav2 += m.aircraft == 1 ? 1U : 0U;
    // The schedule carries what was drawn.
    const sim_bus::FaultSchedule fs = sim_runner::make_fault_schedule(m);
    EXPECT_EQ(fs.faults.size(),
              (f.power_loss ? 1U : 0U) + (f.cht_overheat ? 1U : 0U) + std::size_t{f.dropouts});
    EXPECT_EQ(fs.truth.air_data.has_value(), f.sensor_bias);
  }
  // Shares near their settings: within 4.5 binomial standard deviations.
  const auto near = [&s](std::size_t k, double share) {
    const double n = static_cast<double>(s.options.missions);
    return std::fabs(static_cast<double>(k) - n * share) <= 4.5 * std::sqrt(n * share * (1.0 - share));
  };
  EXPECT_TRUE(near(power, s.options.power_loss_share)) << power;
  EXPECT_TRUE(near(cht, s.options.cht_overheat_share)) << cht;
  EXPECT_TRUE(near(drop, s.options.dropout_share)) << drop;
  EXPECT_TRUE(near(bias, s.options.sensor_bias_share)) << bias;
  EXPECT_TRUE(near(uav2, 0.5)) << uav2;
  // Another campaign seed gives other missions.
  EXPECT_NE(sim_runner::draw_mission(setup(8, 1), 0).mission.start_m,
            sim_runner::draw_mission(s, 0).mission.start_m);
}

TEST(Campaign, SafeStartCheckFailsFacingAWallAndPassesTurnedAway) {
  const std::string toml =
      "[world]\nx_m = [0.0, 10000.0]\ny_m = [0.0, 10000.0]\nz_m = [0.0, 4000.0]\nclearance_m = 100.0\n"
      "[[world.peak]]\nx_m = 5000.0\ny_m = 3700.0\nheight_m = 3000.0\nspread_m = 800.0\n"
      "[mission]\nstart_m = [5000.0, 2600.0, 1200.0]\ngoal_m = [8000.0, 8000.0, 1500.0]\n"
      "[limits]\nmax_climb_deg = 20.0\nmax_turn_deg = 40.0\nmin_segment_m = 1000.0\nrange_m = 285000.0\n"
      "[planner]\nseed = 1\n";
  const uavcfg::Scenario sc = uavcfg::parse_scenario(uavcfg::Document::from_text("wall", toml), nullptr);
  const auto p = uavcfg::load_profile("profiles/uav1.toml");
  // Geometry: straight ahead (north) the terrain passes the start altitude
  // within the 10 s (~0.5 km) the autopilot flies wings level before its
  // hold; behind (south) it only falls, 650 m or more below the start.
  double ahead = 0.0;
  double behind = 0.0;
  for (double d = 0.0; d <= 500.0; d += 10.0) {
    ahead = std::max(ahead, terrain(sc, 5000.0, 2600.0 + d));
  }
  for (double d = 0.0; d <= 3000.0; d += 10.0) {
    for (double side = -1300.0; side <= 1300.0; side += 100.0) {
      behind = std::max(behind, terrain(sc, 5000.0 + side, 2600.0 - d));
    }
  }
  ASSERT_GT(ahead, 1200.0);
  ASSERT_LT(behind, 1200.0 - 100.0 - 600.0);
  EXPECT_FALSE(sim_runner::safe_airborne_start(p, sc, 90.0));   // north, into the peak
  EXPECT_TRUE(sim_runner::safe_airborne_start(p, sc, -90.0));  // south, away from it
}

TEST(Campaign, OutcomesAgreeWithTheTruthAlongTheTrack) {
  const sim_runner::CampaignSetup s = setup(1, 3);
  bool saw_contact = false;
  bool saw_goal = false;
  for (std::size_t i = 0; i < s.options.missions; ++i) {
    sim_runner::MissionTraces tr;
    const sim_runner::MissionResult r = sim_runner::run_campaign_mission(s, i, &tr);
    const sim_runner::DrawnMission d = sim_runner::draw_mission(s, i);
    for (std::size_t k = 0; k < sim_runner::kPolicyCount; ++k) {
      const sim_runner::PolicyOutcome& o = r.outcome[k];
      const auto& track = tr.policy[k].track;
      ASSERT_GE(track.size(), 2U);
      double low = 1e9;
      double closest = 1e9;
      for (const sim_runner::TrackSample& t : track) {
        low = std::min(low, t.u_m - terrain(d.scenario, t.e_m, t.n_m));
        closest = std::min(closest, std::hypot(t.e_m - r.mission.goal_m[0], t.n_m - r.mission.goal_m[1]));
      }
      // The outcome's minimum is taken at every physics step, the track every
      // second: never above the sampled minimum, and not far below it.
      EXPECT_LE(o.min_clearance_m, low + 1e-6) << "mission " << i << " policy " << k;
      EXPECT_GE(o.min_clearance_m, low - 60.0) << "mission " << i << " policy " << k;
      const double last = track.back().u_m - terrain(d.scenario, track.back().e_m, track.back().n_m);
      EXPECT_EQ(o.ground_contact, last < 0.0) << "mission " << i << " policy " << k;
      EXPECT_EQ(o.clearance_violation, o.time_below_clearance_s > 0.0);
      if (o.ground_contact) {
        EXPECT_TRUE(o.clearance_violation);
        EXPECT_FALSE(o.goal_reached);
        saw_contact = true;
      }
      if (o.goal_reached) {
        EXPECT_LE(closest, 150.0);
        saw_goal = true;
      } else if (!o.ground_contact) {
        EXPECT_GT(closest, 50.0);
      }
      EXPECT_EQ(o.route, !tr.policy[k].routes.empty());
      EXPECT_FALSE(o.landed_at_site);  // no engine out in this build
    }
  }
  // The three missions of seed 1 hold both kinds (mission 0: all three
  // policies hit the rising terrain on the first climb).
  EXPECT_TRUE(saw_contact);
  EXPECT_TRUE(saw_goal);
}

TEST(Campaign, ResultsDoNotDependOnTheNumberOfWorkerProcesses) {
  const sim_runner::CampaignSetup s = setup(5, 6);
  const auto one = sim_runner::run_campaign(s, 1);
  const auto three = sim_runner::run_campaign(s, 3);
  ASSERT_EQ(one.size(), 6U);
  ASSERT_EQ(three.size(), 6U);
  std::ostringstream a;
  std::ostringstream b;
  sim_runner::write_campaign_json(s, one, a);
  sim_runner::write_campaign_json(s, three, b);
  EXPECT_EQ(a.str(), b.str());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(three[i].mission.index, i);
  }
}

// What engine awareness buys, in one mission the full campaign shows
// (docs/campaign.md, example flights): seed 1, mission 53, UAV1 climbing
// from 1678 m on a cold day with an air-data bias. Both offline policies
// plan one route at limits the aircraft does not have at that altitude and
// fly into the rising terrain; the engine-aware policy plans within the live
// limits, replans, and reaches the goal with the clearance kept. Checked on
// the flown tracks against our own terrain evaluation, not on the outcome
// flags.
TEST(Campaign, EngineAwareKeepsTheClearanceWhereTheOfflinePoliciesHitTheTerrain) {
  const sim_runner::CampaignSetup s = setup(1, 1000);
  sim_runner::MissionTraces tr;
  const sim_runner::MissionResult r = sim_runner::run_campaign_mission(s, 53, &tr);
  const sim_runner::DrawnMission d = sim_runner::draw_mission(s, 53);
  const auto lowest = [&](Policy p) {
    return lowest_above_terrain(tr.policy[static_cast<std::size_t>(p)].track, d.scenario);
  };
  const auto closest_to_goal = [&](Policy p) {
    double c = 1e9;
    for (const sim_runner::TrackSample& t : tr.policy[static_cast<std::size_t>(p)].track) {
      c = std::min(c, std::hypot(t.e_m - r.mission.goal_m[0], t.n_m - r.mission.goal_m[1]));
    }
    return c;
  };
  EXPECT_GE(lowest(Policy::kEngineAware), 100.0);  // the scenario's required clearance
  EXPECT_LE(closest_to_goal(Policy::kEngineAware), 150.0);
  EXPECT_LT(lowest(Policy::kDesignPoint), 0.0);
  EXPECT_LT(lowest(Policy::kGeneric), 0.0);
  // The offline routes climb more steeply than the engine-aware first route.
  const sim_runner::PolicyOutcome& ea = r.outcome[static_cast<std::size_t>(Policy::kEngineAware)];
  const sim_runner::PolicyOutcome& dp = r.outcome[static_cast<std::size_t>(Policy::kDesignPoint)];
  EXPECT_LT(ea.planned_theta_deg, dp.planned_theta_deg);
  EXPECT_GE(ea.routes_flown, 2U);
}

// The counts and the feasibility witness on hand-made results.
TEST(Campaign, CountsAndTheFeasibilityWitnessOnHandMadeResults) {
  std::vector<sim_runner::MissionResult> v(4);
  const auto at = [&v](std::size_t i, Policy p) -> sim_runner::PolicyOutcome& {
    return v[i].outcome[static_cast<std::size_t>(p)];
  };
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i].mission.index = static_cast<std::uint32_t>(i);
    for (Policy p : sim_runner::kPolicies) {
      at(i, p).route = true;
      at(i, p).goal_reached = true;
    }
  }
  // 0: all safe. 1: engine-aware contact, design-point safe at the goal.
  // 2: engine-aware violation, both others unsafe. 3: engine-aware without a
  // route, generic safe at the goal but below stall once.
  at(1, Policy::kEngineAware) = {};
  at(1, Policy::kEngineAware).route = true;
  at(1, Policy::kEngineAware).ground_contact = true;
  at(1, Policy::kEngineAware).clearance_violation = true;
  at(2, Policy::kEngineAware).clearance_violation = true;
  at(2, Policy::kDesignPoint).clearance_violation = true;
  at(2, Policy::kGeneric).ground_contact = true;
  at(2, Policy::kGeneric).clearance_violation = true;
  at(2, Policy::kGeneric).goal_reached = false;
  at(3, Policy::kEngineAware).route = false;
  at(3, Policy::kEngineAware).goal_reached = false;
  at(3, Policy::kDesignPoint).goal_reached = false;
  at(3, Policy::kGeneric).stall = true;
  EXPECT_STREQ(sim_runner::feasible_witness(v[0]), "design-point");
  EXPECT_STREQ(sim_runner::feasible_witness(v[1]), "design-point");
  EXPECT_EQ(sim_runner::feasible_witness(v[2]), nullptr);
  EXPECT_EQ(sim_runner::feasible_witness(v[3]), nullptr);
  const sim_runner::PolicyCounts ea = sim_runner::count(v, Policy::kEngineAware);
  using O = sim_runner::Outcome;
  EXPECT_EQ(ea.missions, 4U);
  EXPECT_EQ(ea.count[static_cast<std::size_t>(O::kGoalReached)], 2U);
  EXPECT_EQ(ea.count[static_cast<std::size_t>(O::kClearanceViolation)], 2U);
  EXPECT_EQ(ea.count[static_cast<std::size_t>(O::kGroundContact)], 1U);
  EXPECT_EQ(ea.count[static_cast<std::size_t>(O::kNoRoute)], 1U);
  EXPECT_EQ(sim_runner::count(v, Policy::kGeneric).count[static_cast<std::size_t>(O::kStall)], 1U);
  EXPECT_EQ(sim_runner::engine_aware_exceptions(v), (std::vector<std::size_t>{1, 2}));
  const sim_runner::PolicyCounts routed = sim_runner::count(
      v, Policy::kEngineAware, [](const sim_runner::MissionResult& r) { return r.outcome[0].route; });
  EXPECT_EQ(routed.missions, 3U);
}

TEST(Campaign, TheClimbMarginReachesTheApplicationOnly) {
  sim_runner::CampaignSetup s = setup(1, 10);
  const sim_runner::DrawnMission d = sim_runner::draw_mission(s, 2);
  const double product = sim_runner::make_campaign_mission(s, d).app.planning_margin.theta_rad;
  EXPECT_NEAR(product * 180.0 / std::numbers::pi, 0.5, 1e-12);  // the product's default
  s.options.engine_aware_climb_margin_deg = 3.0;
  EXPECT_NEAR(sim_runner::make_campaign_mission(s, d).app.planning_margin.theta_rad, 3.0 * std::numbers::pi / 180.0,
              1e-15);
  EXPECT_EQ(sim_runner::draw_mission(s, 2).mission.start_m, d.mission.start_m);  // the same mission
  s.options.engine_aware_climb_margin_deg = 25.0;
  EXPECT_THROW(sim_runner::validate(s.options), std::invalid_argument);
}

// The climb transition (firmware/climb_transition.hpp) against the
// simulator's truth: mission 0 of seed 1, whose first route climbed from
// the start at cruise speed and whose flight went into the terrain 13 s
// later without the transition (docs/campaign.md, 6.1). Checked on the
// flown tracks against our own terrain evaluation.
TEST(Campaign, ClimbTransitionKeepsTheClearanceWhereTheDirectClimbFellBehind) {
  sim_runner::CampaignSetup s = setup(1, 1000);
  const sim_runner::DrawnMission d = sim_runner::draw_mission(s, 0);
  const auto lowest = [&](const sim_runner::MissionTraces& tr) { return lowest_above_terrain(tr.policy[0].track, d.scenario); };
  const auto closest_to_goal = [&](const sim_runner::MissionTraces& tr) {
    double c = 1e9;
    for (const sim_runner::TrackSample& t : tr.policy[0].track) {
      c = std::min(c, std::hypot(t.e_m - d.mission.goal_m[0], t.n_m - d.mission.goal_m[1]));
    }
    return c;
  };
  sim_runner::MissionTraces with;
  (void)sim_runner::run_campaign_mission(s, 0, &with);
  s.options.engine_aware_climb_transition = false;
  sim_runner::MissionTraces without;
  (void)sim_runner::run_campaign_mission(s, 0, &without);
  EXPECT_LT(lowest(without), 100.0);  // below the required clearance (into the terrain)
  EXPECT_GE(lowest(with), 100.0);     // the scenario's required clearance kept
  EXPECT_LE(closest_to_goal(with), 150.0);
  // The first route of the fix starts with a straight lead-in along the start
  // heading, at most as steep as the route's later climb.
  ASSERT_FALSE(with.policy[0].routes.empty());
  const auto& r0 = with.policy[0].routes.front();
  ASSERT_GE(r0.size(), 3U);
  const double h = d.mission.start_heading_deg * std::numbers::pi / 180.0;
  const double de = r0[1].east_m - r0[0].east_m;
  const double dn = r0[1].north_m - r0[0].north_m;
  EXPECT_NEAR(std::atan2(dn, de), std::remainder(h, 2.0 * std::numbers::pi), 0.01);
  const double lead = std::atan2(r0[1].up_m - r0[0].up_m, std::hypot(de, dn));
  const double next = std::atan2(r0[2].up_m - r0[1].up_m, std::hypot(r0[2].east_m - r0[1].east_m, r0[2].north_m - r0[1].north_m));
  EXPECT_LE(lead, next);
}

// Landing sites of the engine-failure missions: 1-3 per mission, on low
// flat ground inside the box, apart (our own terrain evaluation); the rest of
// the mission is the one drawn without engine failures.
TEST(Campaign, EngineFailureMissionsGetSitesOnLowFlatGround) {
  sim_runner::CampaignSetup s = setup(3, 60);
  s.options.engine_failure_share = 1.0;
  sim_runner::CampaignSetup none = setup(3, 60);
  for (std::size_t i = 0; i < 60; ++i) {
    const sim_runner::DrawnMission d = sim_runner::draw_mission(s, i);
    const sim_runner::DrawnMission p = sim_runner::draw_mission(none, i);
    EXPECT_EQ(d.mission.start_m, p.mission.start_m) << i;
    EXPECT_EQ(d.mission.faults.power_loss_at_s, p.mission.faults.power_loss_at_s) << i;
    EXPECT_EQ(p.mission.site_count, 0U) << i;
    ASSERT_TRUE(d.mission.faults.engine_failure) << i;
    const planner::Box& b = d.scenario.world.box();
    double relief = 0.0;
    for (int a = 0; a <= 24; ++a) {
      for (int k = 0; k <= 24; ++k) {
        relief = std::max(relief, terrain(d.scenario, b.x_min_m + (b.x_max_m - b.x_min_m) * a / 24.0,
                                          b.y_min_m + (b.y_max_m - b.y_min_m) * k / 24.0));
      }
    }
    EXPECT_LE(d.mission.site_count, 3U) << i;
    EXPECT_EQ(d.scenario.world.sites().size(), d.mission.site_count) << i;
    for (std::size_t k = 0; k < d.mission.site_count; ++k) {
      const sim_runner::CampaignSite& st = d.mission.sites[k];
      const double t = terrain(d.scenario, st.x_m, st.y_m);
      EXPECT_NEAR(st.elevation_m, t + 1.5, 0.06) << i;
      EXPECT_LE(t, 0.2 * relief + 1.0) << i;
      for (double dx : {-400.0, 400.0}) {
        EXPECT_LE(std::fabs(terrain(d.scenario, st.x_m + dx, st.y_m) - t), 10.5) << i;
        EXPECT_LE(std::fabs(terrain(d.scenario, st.x_m, st.y_m + dx) - t), 10.5) << i;
      }
      EXPECT_GE(st.x_m, b.x_min_m + 1199.0);
      EXPECT_LE(st.x_m, b.x_max_m - 1199.0);
      for (std::size_t j = 0; j < k; ++j) {
        EXPECT_GE(std::hypot(st.x_m - d.mission.sites[j].x_m, st.y_m - d.mission.sites[j].y_m), 2499.0) << i;
      }
    }
  }
}

// landed_at_site against the track: in engine-failure missions the
// engine-aware flights that landed ended (before the time limit, above the
// terrain by our own evaluation) within 3.5 km of a site and less than 400 m
// above it; the offline policies, which have no glide route, never land.
TEST(Campaign, LandedAtSiteAgreesWithTheTrack) {
  sim_runner::CampaignSetup s = setup(1, 40);
  s.options.engine_failure_share = 1.0;
  std::size_t landed = 0;
  for (std::size_t i = 0; i < 12; ++i) {
    const sim_runner::DrawnMission d = sim_runner::draw_mission(s, i);
    sim_runner::MissionTraces tr;
    const sim_runner::MissionResult r = sim_runner::run_campaign_mission(s, i, &tr);
    for (Policy p : sim_runner::kPolicies) {
      const sim_runner::PolicyOutcome& o = r.outcome[static_cast<std::size_t>(p)];
      const auto& track = tr.policy[static_cast<std::size_t>(p)].track;
      ASSERT_FALSE(track.empty());
      if (p != Policy::kEngineAware) {
        EXPECT_FALSE(o.landed_at_site) << i;
        continue;
      }
      if (!o.landed_at_site) {
        continue;
      }
      ++landed;
      const sim_runner::TrackSample& last = track.back();
      double near = 1e9;
      double above = 1e9;
      for (std::size_t k = 0; k < d.mission.site_count; ++k) {
        const double dist = std::hypot(last.e_m - d.mission.sites[k].x_m, last.n_m - d.mission.sites[k].y_m);
        if (dist < near) {
          near = dist;
          above = last.u_m - d.mission.sites[k].elevation_m;
        }
      }
      EXPECT_TRUE(o.engine_failed) << i;
      EXPECT_LE(near, 3500.0) << i;
      EXPECT_LT(above, 400.0) << i;
      EXPECT_GT(last.u_m - terrain(d.scenario, last.e_m, last.n_m), 0.0) << i;
      EXPECT_LT(o.mission_time_s, d.mission.faults.engine_failure_at_s + 2400.0) << i;  // the glide ended
    }
  }
  EXPECT_GE(landed, 1U);
}

// Mission 704 of the 1000-mission campaign: the engine fails at 29 s on a
// climb's lead-in, at 53 m/s, twice the best-glide speed. A glide route whose
// first turn has the best-glide radius is not flyable from there: the
// aircraft flew on 500 m outside it into rising ground. Planned on the circle
// of the speed it has (EngineOut::glide_model), it reaches the site's gate.
// Oracle: the simulator's truth (its engine-out record and the track over the
// terrain); the airspeed at the failure is read off the track, not the App.
TEST(Campaign, EngineFailureAboveBestGlideSpeedStillReachesTheSite) {
  sim_runner::CampaignSetup s = setup(1, 1000);
  s.options.engine_failure_share = sim_runner::CampaignOptions{}.engine_failure_share;  // the campaign's draw
  const sim_runner::DrawnMission d = sim_runner::draw_mission(s, 704);
  ASSERT_TRUE(d.mission.faults.engine_failure);
  sim_runner::MissionTraces tr;
  const sim_runner::MissionResult r = sim_runner::run_campaign_mission(s, 704, &tr);
  const sim_runner::PolicyOutcome& ea = r.outcome[static_cast<std::size_t>(Policy::kEngineAware)];
  ASSERT_TRUE(ea.engine_failed);
  const auto& track = tr.policy[static_cast<std::size_t>(Policy::kEngineAware)].track;
  double tas_at_failure = 0.0;
  for (const sim_runner::TrackSample& t : track) {
    if (t.t_s <= ea.engine_failed_at_s) {
      tas_at_failure = t.airspeed_mps;
    }
  }
  const double lowest = lowest_above_terrain(track, d.scenario);
  EXPECT_GT(tas_at_failure, 45.0);  // the case it stands for: far above best glide (about 26 m/s)
  EXPECT_TRUE(ea.landed_at_site);
  EXPECT_FALSE(ea.ground_contact);
  EXPECT_GE(lowest, 100.0);  // the scenario's required clearance, kept to the gate
}

// Mission 250 of the 1000-mission campaign: a power loss of 34 % at 38 s,
// 1064 m below a goal 3.5 km away. Under the live limits (11.9 deg of climb,
// 41.7 deg of turn per waypoint with l_min 1200 m) the planner finds no
// route from the aircraft, and the route in force climbs more than the
// aircraft can: flown on, it ended on the rising ground before the goal.
// The App's escape hold (escape_hold.hpp) circles over clear ground,
// climbing, until a plan from the hold fits. Oracle: the simulator's truth
// (the routes its autopilot accepted, with their reason; the flight over the
// terrain).
TEST(Campaign, ClimbDeficitWithoutARouteEscapesIntoAHoldAndReachesTheGoal) {
  sim_runner::CampaignSetup s = setup(1, 1000);
  s.options.engine_failure_share = sim_runner::CampaignOptions{}.engine_failure_share;  // the campaign's draw
  const sim_runner::DrawnMission d = sim_runner::draw_mission(s, 250);
  ASSERT_FALSE(d.mission.faults.engine_failure);
  sim_runner::MissionTraces tr;
  const sim_runner::MissionResult r = sim_runner::run_campaign_mission(s, 250, &tr);
  const sim_runner::PolicyOutcome& ea = r.outcome[static_cast<std::size_t>(Policy::kEngineAware)];
  EXPECT_GE(ea.holds, 1U);
  EXPECT_GE(ea.plans_without_route, 1U);
  EXPECT_TRUE(ea.goal_reached);
  EXPECT_FALSE(ea.ground_contact);
  EXPECT_FALSE(ea.clearance_violation);
  EXPECT_GE(lowest_above_terrain(tr.policy[static_cast<std::size_t>(Policy::kEngineAware)].track, d.scenario),
            100.0);  // the scenario's required clearance
}
