// The flyability study's headline (docs/flyability.md), asserted so that a
// change shows: on the seed scenario, routes planned with the engine model's
// limits are NOT tracked with 50 % less max cross-track error than routes
// planned with generic limits (beta 90 deg, theta 45 deg).
//  - At 500 m the shortest route's climbs and turns lie within both limit
//    sets: the planner returns the same route for both, so the errors are
//    the same (the implication is checked, not just the numbers).
//  - At 3000 m the generic route dives more steeply than the model's theta
//    (which the seed applies to dives too): the engine-aware route is longer
//    and slower, and is not tracked 50 % better (ISA worse, ISA+20 a little
//    better).
//  - Addendum: with a start heading 80 deg right of the bearing to the goal
//    (re-tasking in flight), the generic route's turn onto its first leg
//    exceeds the engine's beta_max; the aircraft cannot fly it without a wide
//    overshoot, and the engine-aware route is tracked with less max
//    cross-track error, but still not 50 % less.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_runner/flyability.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace {

constexpr double kRadToDeg = 57.29577951308232;

const sim_runner::FlyabilityStudy& study() {
  static const sim_runner::FlyabilityStudy s = [] {
    sim_runner::FlyabilityOptions o;
    o.closed_loop = false;  // the static plans carry the comparison
    return sim_runner::run_flyability(uavcfg::load_profile("profiles/uav1.toml"),
                                      uavcfg::load_scenario("scenarios/paper-uav1.toml"), o);
  }();
  return s;
}

const sim_runner::FlyabilityRow& row(sim_runner::LimitsKind k, double z, double dt, bool addendum = false) {
  for (const sim_runner::FlyabilityRow& r : addendum ? study().addendum : study().rows) {
    if (r.c.limits == k && r.c.start_altitude_m == z && r.c.isa_offset_k == dt) {
      return r;
    }
  }
  throw std::logic_error("no such case");
}

bool same_points(const sim_runner::FlyabilityRow& a, const sim_runner::FlyabilityRow& b) {
  if (a.route.size() != b.route.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.route.size(); ++i) {
    if (a.route[i].east_m != b.route[i].east_m || a.route[i].north_m != b.route[i].north_m ||
        a.route[i].up_m != b.route[i].up_m) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST(Flyability, EveryCaseIsPlannedAndFlownToTheGoal) {
  ASSERT_EQ(study().rows.size(), 8U);
  for (const sim_runner::FlyabilityRow& r : study().rows) {
    SCOPED_TRACE(std::string(sim_runner::to_string(r.c.limits)) + " " + std::to_string(r.c.start_altitude_m) + " m dT " +
                 std::to_string(r.c.isa_offset_k));
    ASSERT_GE(r.route.size(), 2U) << r.plan_status;
    EXPECT_TRUE(r.flight.flown);
    EXPECT_TRUE(r.flight.goal_reached);
    EXPECT_FALSE(r.flight.terrain_impact);
    // A 3000 m start sits on the seed box's ceiling: the study raises it.
    EXPECT_EQ(r.ceiling_m, r.c.start_altitude_m >= study().scenario_ceiling_m ? 4000.0 : study().scenario_ceiling_m);
  }
}

TEST(Flyability, WhereTheGenericRouteFitsTheEngineLimitsTheEngineRouteCostsTheSame) {
  for (double dt : {0.0, 20.0}) {
    const auto& e = row(sim_runner::LimitsKind::kEngine, 500.0, dt);
    const auto& g = row(sim_runner::LimitsKind::kGeneric, 500.0, dt);
    // The generic optimum obeys the engine model's limits ...
    EXPECT_LE(g.route_max_climb_deg, e.theta_max_deg);
    EXPECT_LE(g.route_max_turn_deg, e.beta_max_deg);
    // ... so the engine-limited route costs no more than it, up to the
    // planner's own spread (the lattice follows the limits, so the two
    // searches explore different lattices and need not return the same
    // points), and both fly to the goal.
    EXPECT_LE(e.route_cost_m, 1.01 * g.route_cost_m);
    EXPECT_GE(e.route_cost_m, 0.99 * g.route_cost_m);
    EXPECT_LE(e.route_max_climb_deg, e.theta_max_deg);
    EXPECT_TRUE(e.flight.goal_reached);
    EXPECT_TRUE(g.flight.goal_reached);
  }
}

TEST(Flyability, WhereTheDiveLimitBindsTheEngineRouteIsLongerAndSlower) {
  for (double dt : {0.0, 20.0}) {
    const auto& e = row(sim_runner::LimitsKind::kEngine, 3000.0, dt);
    const auto& g = row(sim_runner::LimitsKind::kGeneric, 3000.0, dt);
    EXPECT_GT(g.route_max_climb_deg, e.theta_max_deg);  // the generic route dives beyond the model's theta
    EXPECT_FALSE(same_points(e, g));
    EXPECT_GT(e.route_cost_m, g.route_cost_m);  // the constrained route cannot be shorter
    EXPECT_GT(e.flight.time_to_goal_s, g.flight.time_to_goal_s);
  }
}

TEST(Flyability, TheFiftyPercentTargetIsMissedInEveryCondition) {
  // Headline of docs/flyability.md: engine-aware / generic max cross-track
  // error is 1.00 at 500 m and about 1 (not 0.5) at 3000 m.
  for (double z : {500.0, 3000.0}) {
    for (double dt : {0.0, 20.0}) {
      const double q = sim_runner::max_cross_track_ratio(study(), z, dt);
      ASSERT_TRUE(std::isfinite(q));
      EXPECT_GT(q, 0.5) << z << " m, dT " << dt;
    }
  }
}

// ---- addendum: a start heading the generic route cannot turn from -----------------------
double wrap_deg(double a) { return std::remainder(a, 360.0); }

TEST(Flyability, AddendumEveryCaseStartsOnTheHeadingAndReachesTheGoal) {
  ASSERT_EQ(study().addendum.size(), 8U);
  for (const sim_runner::FlyabilityRow& r : study().addendum) {
    SCOPED_TRACE(std::string(sim_runner::to_string(r.c.limits)) + " " + std::to_string(r.c.start_altitude_m) + " m dT " +
                 std::to_string(r.c.isa_offset_k));
    ASSERT_TRUE(r.addendum);
    ASSERT_GE(r.route.size(), 2U) << r.plan_status;
    EXPECT_TRUE(r.flight.flown);
    EXPECT_TRUE(r.flight.goal_reached);
    EXPECT_FALSE(r.flight.terrain_impact);
    // The heading is the bearing to the goal turned 80 deg clockwise.
    const double bearing = std::atan2(r.route.back().north_m - r.route.front().north_m,
                                      r.route.back().east_m - r.route.front().east_m) * kRadToDeg;
    EXPECT_NEAR(wrap_deg(bearing - r.start_heading_deg), 80.0, 1e-9);
    // The reported start turn is the heading change onto the first leg.
    const double first = std::atan2(r.route[1].north_m - r.route[0].north_m, r.route[1].east_m - r.route[0].east_m) *
                         kRadToDeg;
    EXPECT_NEAR(std::fabs(wrap_deg(first - r.start_heading_deg)), r.start_turn_deg, 1e-9);
    EXPECT_NEAR(r.start_turn.turn_deg, r.start_turn_deg, 1e-9);
    // The turn begins at the start point: the arc of radius r ends
    // r (1 - cos dpsi) off the first leg; L1 guidance cuts inside it, so the
    // measured maximum stays below, and the start turn dominates: the flight
    // from the heading has a larger error than the same condition started on
    // the first leg.
    EXPECT_NEAR(r.start_turn.arc_offset_m, r.start_turn.radius_m * (1.0 - std::cos(r.start_turn_deg / kRadToDeg)),
                1e-6);
    EXPECT_LT(r.flight.max_cross_track_m, r.start_turn.arc_offset_m);
    const auto& on_first_leg = row(r.c.limits, r.c.start_altitude_m, r.c.isa_offset_k);
    EXPECT_GT(r.flight.max_cross_track_m, on_first_leg.flight.max_cross_track_m);
  }
}

TEST(Flyability, AddendumTheGenericStartTurnExceedsBetaMaxAndIsTrackedWorse) {
  for (double z : {500.0, 3000.0}) {
    for (double dt : {0.0, 20.0}) {
      SCOPED_TRACE(std::to_string(z) + " m dT " + std::to_string(dt));
      const auto& e = row(sim_runner::LimitsKind::kEngine, z, dt, true);
      const auto& g = row(sim_runner::LimitsKind::kGeneric, z, dt, true);
      // The limit binds: the engine route's turn onto its first leg obeys the
      // model's beta_max at the start, the generic optimum's does not (but
      // obeys its own 90 deg).
      EXPECT_LE(e.start_turn_deg, e.beta_max_deg + 1e-6);
      EXPECT_GT(g.start_turn_deg, e.beta_max_deg);
      EXPECT_LE(g.start_turn_deg, g.beta_max_deg + 1e-6);
      EXPECT_FALSE(same_points(e, g));
      EXPECT_GT(e.route_cost_m, g.route_cost_m);  // the constrained route cannot be shorter
      // Measured: the generic route's start turn throws the aircraft further
      // off (larger max and mean cross-track error).
      EXPECT_LT(e.flight.max_cross_track_m, g.flight.max_cross_track_m);
      EXPECT_LT(e.flight.mean_cross_track_m, g.flight.mean_cross_track_m);
      const double q = sim_runner::max_cross_track_ratio(study(), z, dt, true);
      EXPECT_DOUBLE_EQ(q, e.flight.max_cross_track_m / g.flight.max_cross_track_m);
      // Headline of the addendum (docs/flyability.md): better, but the 50 %
      // goal is still missed; narrowly at 3000 m ISA+20 (0.503), so a change
      // that tips it shows here and the document must say so.
      EXPECT_LT(q, 1.0);
      EXPECT_GT(q, 0.5);
    }
  }
  // At 500 m (where the routes without a start heading are identical) only
  // the start turn separates the two limit sets: the engine route's interior
  // turns also obey its beta_max.
  for (double dt : {0.0, 20.0}) {
    const auto& e = row(sim_runner::LimitsKind::kEngine, 500.0, dt, true);
    EXPECT_LE(e.route_max_turn_deg, e.beta_max_deg);
  }
}

TEST(Flyability, RouteShapeMeasuresClimbAndTurn) {
  // Independent check of the helper the study reports with: a 3-4-5 climb
  // and a right angle.
  const std::vector<hal::native::RouteWaypoint> r{{0.0, 0.0, 0.0}, {400.0, 0.0, 300.0}, {400.0, 500.0, 300.0}};
  const sim_runner::RouteShape s = sim_runner::route_shape(r);
  EXPECT_NEAR(s.max_climb_deg, std::atan2(3.0, 4.0) * 57.29577951308232, 1e-9);
  EXPECT_NEAR(s.max_turn_deg, 90.0, 1e-9);
}

// issue 12: "0.50 (49.7 % less)" next to "met in 0 of 4" read as a
// contradiction: the ratio is printed with three decimals.
TEST(Flyability, RatioTextDoesNotRoundOntoTheGoal) {
  EXPECT_EQ(sim_runner::cross_track_ratio_text(0.503), "0.503 (49.7 % less)");
  EXPECT_EQ(sim_runner::cross_track_ratio_text(0.5), "0.500 (50.0 % less)");
  EXPECT_EQ(sim_runner::cross_track_ratio_text(1.06), "1.060 (6.0 % more)");
  EXPECT_EQ(sim_runner::cross_track_ratio_text(1.0), "1.000 (the same)");
  EXPECT_EQ(sim_runner::cross_track_ratio_text(std::nan("")), "n/a");
}
