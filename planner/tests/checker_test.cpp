// The independent route checker against published figures (the seed's own
// routes: climb angles and cost printed in the paper, docs/seed-scenario.md) and
// hand-built routes that break exactly one limit each.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>

#include "planner/route_checker.hpp"
#include "test_support.hpp"

using namespace planner;

namespace {

Route<16> route(std::initializer_list<Vec3> pts) {
  Route<16> r;
  for (const Vec3& p : pts) {
    r.points[r.count++] = p;
  }
  return r;
}

DefaultWorld flat_world() {
  DefaultWorld w;
  EXPECT_EQ(w.set_box({0, 20000, 0, 20000, 0, 5000}), WorldStatus::kOk);
  EXPECT_EQ(w.set_clearance(100.0), WorldStatus::kOk);
  return w;
}

Limits loose() {
  Limits l;
  l.theta_max_rad = 30 * ptest::kDeg;
  l.beta_max_rad = 60 * ptest::kDeg;
  l.min_segment_m = 1000.0;
  l.range_m = 100000.0;
  return l;
}

std::uint32_t check(const DefaultWorld& w, const Route<16>& r, const Limits& l, RouteCheck<16>& out,
                    const CheckOptions& o = {}) {
  check_route(w, r, l, o, out);
  return out.violations;
}

}  // namespace

TEST(RouteChecker, SeedRoutesReproducePublishedClimbAnglesAndCost) {
  const auto w = ptest::seed_world();
  // Seed UAV1 and UAV2 routes (hm in the paper, here m).
  const Route<16> uav1 = route({{2000, 1000, 500}, {3242.88, 1709.32, 622.507}, {5737.77, 2607.75, 1399.62},
                                {6726.58, 4560.34, 1492.76}, {7000, 7000, 800}});
  const Route<16> uav2 = route({{2000, 1000, 500}, {3523.9, 1625.42, 695.508}, {5546.9, 2300.89, 765.793},
                                {7042.32, 4157.32, 1341.17}, {7000, 7000, 800}});
  RouteCheck<16> c1;
  RouteCheck<16> c2;
  check(w, uav1, ptest::uav1_limits(), c1);
  check(w, uav2, ptest::uav2_limits(), c2);
  const double want1[] = {4.89, 16.34, 2.44, 15.76};
  const double want2[] = {6.77, 1.89, 13.57, 10.78};
  ASSERT_EQ(c1.segments, 4U);
  // The paper prints two decimals from waypoints rounded to 1e-4 hm; its
  // 16.34 deg comes out as 16.334 deg from the printed waypoints.
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(std::fabs(c1.climb_deg[k]), want1[k], 0.01) << k;
    EXPECT_NEAR(std::fabs(c2.climb_deg[k]), want2[k], 0.01) << k;
  }
  EXPECT_NEAR(c1.total_m, 8941.0, 1.0);
  EXPECT_NEAR(c2.total_m, 9139.0, 1.0);
  // Sign convention: climbs positive, the last segment descends to the goal.
  EXPECT_GT(c1.climb_deg[0], 0.0);
  EXPECT_LT(c1.climb_deg[3], 0.0);
}

TEST(RouteChecker, ComputesTurnsLikeTheDefinition) {
  const auto w = flat_world();
  RouteCheck<16> c;
  const auto r = route({{1000, 1000, 500}, {3000, 1000, 500}, {5000, 2000, 600}, {6000, 3500, 600}});
  EXPECT_EQ(check(w, r, loose(), c), kViolationNone);
  EXPECT_TRUE(c.ok);
  EXPECT_NEAR(c.turn_deg[1], std::atan2(1000.0, 2000.0) * 180.0 / std::numbers::pi, 1e-12);
  EXPECT_NEAR(c.turn_deg[2], (std::atan2(1500.0, 1000.0) - std::atan2(1000.0, 2000.0)) * 180.0 / std::numbers::pi,
              1e-12);
  EXPECT_EQ(c.turn_deg[0], 0.0);
  EXPECT_NEAR(c.climb_deg[1], std::atan(100.0 / std::hypot(2000.0, 1000.0)) * 180.0 / std::numbers::pi, 1e-12);
  EXPECT_NEAR(c.min_clearance_m, 500.0, 1e-9);
  // Left and right turns carry their sign; wrap-around at +-180 deg.
  const auto zig = route({{1000, 5000, 500}, {3000, 5000, 500}, {4500, 6000, 500}, {6000, 5000, 500}});
  check(w, zig, loose(), c);
  EXPECT_GT(c.turn_deg[1], 0.0);
  EXPECT_LT(c.turn_deg[2], 0.0);
  const auto west = route({{9000, 5000, 500}, {7000, 5100, 500}, {5000, 4900, 500}});
  check(w, west, loose(), c);
  // Headings 177.1 deg and -174.3 deg: the turn is 8.6 deg, not 351.4 deg.
  EXPECT_NEAR(std::fabs(c.turn_deg[1]), (std::atan2(100.0, 2000.0) + std::atan2(200.0, 2000.0)) * 180.0 / std::numbers::pi,
              1e-9);
}

TEST(RouteChecker, FlagsEachViolatedLimit) {
  auto w = flat_world();
  RouteCheck<16> c;
  const Limits l = loose();
  // Climb 31 deg > 30.
  const double dz = 2000.0 * std::tan(31 * ptest::kDeg);
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500 + dz}}), l, c), kViolationClimb);
  EXPECT_EQ(c.first_bad_segment, 0U);
  // Turn 61 deg > 60.
  const double a = 61 * ptest::kDeg;
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500}, {3000 + 2000 * std::cos(a), 1000 + 2000 * std::sin(a), 500}}),
                  l, c),
            kViolationTurn);
  EXPECT_EQ(c.first_bad_waypoint, 1U);
  // Segment 999 m < 1000.
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {1999, 1000, 500}}), l, c), kViolationSegmentShort);
  // Range.
  Limits short_range = l;
  short_range.range_m = 3000.0;
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500}, {5000, 1000, 500}}), short_range, c),
            kViolationRange);
  // Outside the box.
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {1000, -1500, 500}}), l, c), kViolationOutsideBox);
  // Below clearance over flat ground.
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 99}}), l, c), kViolationClearance);
  EXPECT_NEAR(c.min_clearance_m, 99.0, 1e-9);
  // No-fly zone crossed below its top, and the same path above it.
  ASSERT_EQ(w.add_no_fly({6000, 6000, 500, 1000}), WorldStatus::kOk);
  EXPECT_EQ(check(w, route({{4000, 6000, 900}, {8000, 6000, 900}}), l, c), kViolationNoFly);
  EXPECT_EQ(check(w, route({{4000, 6000, 1100}, {8000, 6000, 1100}}), l, c), kViolationNone);
  // Start heading: first segment due east, heading 70 deg: start turn 70 > 60.
  CheckOptions o;
  o.has_start_heading = true;
  o.start_heading_rad = 70 * ptest::kDeg;
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500}}), l, c, o), kViolationStartTurn);
  EXPECT_NEAR(c.turn_deg[0], -70.0, 1e-9);
  o.start_heading_rad = 50 * ptest::kDeg;
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500}}), l, c, o), kViolationNone);
  // Endpoints.
  o.check_endpoints = true;
  o.start_m = Vec3(1000, 1000, 500);
  o.goal_m = Vec3(3000, 1000, 510);
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500}}), l, c, o), kViolationGoalMismatch);
  // Too few points.
  EXPECT_EQ(check(w, route({{1000, 1000, 500}}), l, c), kViolationTooFewPoints);
}

TEST(RouteChecker, ClearanceBetweenSamplesIsProvenNotAssumed) {
  DefaultWorld w;
  ASSERT_EQ(w.set_box({0, 10000, 0, 10000, 0, 3000}), WorldStatus::kOk);
  ASSERT_EQ(w.set_clearance(100.0), WorldStatus::kOk);
  ASSERT_EQ(w.add_peak({5000, 5000, 1000, 1000}), WorldStatus::kOk);
  const Limits l = loose();
  RouteCheck<16> c;
  // Level over the summit with 1 cm to spare: proven.
  EXPECT_EQ(check(w, route({{3000, 5000, 1100.01}, {7000, 5000, 1100.01}}), l, c), kViolationNone);
  EXPECT_NEAR(c.min_clearance_m, 100.01, 1e-6);
  // Exactly at the clearance over the summit: cannot be proven.
  check(w, route({{3000, 5000, 1100.0}, {7000, 5000, 1100.0}}), l, c);
  EXPECT_NE(c.violations & (kViolationClearance | kViolationClearanceUnproven), 0U);
  // A needle peak (spread 10 m, the narrowest supported) between two 50 m
  // samples: every sample has 398 m of clearance, the point between them is
  // inside the needle. Found by the Lipschitz bound and subdivision, not by
  // the samples.
  DefaultWorld needle;
  ASSERT_EQ(needle.set_box({0, 10000, 0, 10000, 0, 3000}), WorldStatus::kOk);
  ASSERT_EQ(needle.set_clearance(100.0), WorldStatus::kOk);
  ASSERT_EQ(needle.add_peak({5000, 5000, 1000, 10}), WorldStatus::kOk);
  for (int k = 0; k <= 80; ++k) {
    ASSERT_GT(500.0 - needle.terrain_m(3025.0 + 50.0 * k, 5000.0), 398.0);
  }
  check(needle, route({{3025, 5000, 500}, {7025, 5000, 500}}), l, c);
  EXPECT_NE(c.violations & kViolationClearance, 0U);
  EXPECT_EQ(c.first_bad_segment, 0U);
}

TEST(RouteChecker, BandLimitsApplyByAltitude) {
  const auto w = flat_world();
  Limits l = loose();
  l.band_count = 2;
  l.band_base_m = 0.0;
  l.band_step_m = 1000.0;
  l.bands[0] = {30 * ptest::kDeg, 60 * ptest::kDeg};
  l.bands[1] = {10 * ptest::kDeg, 20 * ptest::kDeg};
  RouteCheck<16> c;
  // A 15 deg climb within band 0 is fine, across into band 1 it is not.
  const double h = 2000.0;
  const double dz = h * std::tan(15 * ptest::kDeg);
  EXPECT_EQ(check(w, route({{1000, 1000, 300}, {3000, 1000, 300 + dz}}), l, c), kViolationNone);
  EXPECT_EQ(check(w, route({{1000, 1000, 800}, {3000, 1000, 800 + dz}}), l, c), kViolationClimb);
  // A 30 deg turn at 500 m is fine, at 1500 m it exceeds band 1's 20 deg.
  const double a = 30 * ptest::kDeg;
  EXPECT_EQ(check(w, route({{1000, 1000, 500}, {3000, 1000, 500}, {3000 + 2000 * std::cos(a), 1000 + 2000 * std::sin(a), 500}}),
                  l, c),
            kViolationNone);
  EXPECT_EQ(check(w, route({{1000, 1000, 1500}, {3000, 1000, 1500}, {3000 + 2000 * std::cos(a), 1000 + 2000 * std::sin(a), 1500}}),
                  l, c),
            kViolationTurn);
}
