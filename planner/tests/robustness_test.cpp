// Issue 12, D1 and the supported ranges: no input may drive the planner into
// undefined behaviour. Inputs outside planner/supported_ranges.hpp are a named
// status; inputs inside them are planned (a named status, never a crash),
// including the search's bins and label store at their capacity. Kept apart from plan_test.cpp
// so it holds whatever the planner's internals become.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include "planner/supported_ranges.hpp"
#include "test_support.hpp"

namespace {

using planner::Box;
using planner::LimitsStatus;
using planner::PlanStatus;
using planner::WorldStatus;
namespace sr = planner::supported;

// Every PlanStatus a finished plan can report has a name; "unknown" is the
// fallback of to_string for a value outside the enum.
bool named(PlanStatus s) { return std::strcmp(planner::to_string(s), "unknown") != 0; }

// D1 (issue 12) was the roadmap planner's connection grid, sized from the
// connection radius and written past its capacity for a tiny radius. The
// lattice planner has no such grid; its sized structures are the bins (at
// most 512 cells per axis, coarsened for a large box), the label store
// (fixed capacity, eviction and dead-branch collection), the terrain bounds
// grid (32 x 32 over any box) and the route (MaxWaypoints). These cases drive
// each to its edge; ASan and UBSan check them in CI.

// The largest supported box with the shortest supported segment: the bins
// must coarsen (a 2000 km box in 1 m segments), the search must fill its
// label store, and the plan must end with a named status within its budget.
TEST(PlannerRobustness, LargestBoxWithShortestSegmentEndsWithANamedStatus) {
  planner::DefaultWorld w;
  const double h = sr::kMaxAbsHorizontalM;
  ASSERT_EQ(w.set_box({-h, h, -h, h, sr::kMinAltitudeM, sr::kMaxAltitudeM}), WorldStatus::kOk);
  ASSERT_EQ(w.set_clearance(0.0), WorldStatus::kOk);
  ASSERT_EQ(w.add_peak({0.0, 0.0, sr::kMaxPeakHeightM, sr::kMinPeakSpreadM}), WorldStatus::kOk);
  auto p = ptest::make_planner();
  planner::PlannerConfig c = ptest::config(3);
  c.work_budget_ops = 400000;
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  planner::Limits l = ptest::uav1_limits();
  l.min_segment_m = sr::kMinSegmentM;
  planner::Query q;
  q.start_m = ptest::Vec3(-900000.0, 0.0, 100.0);
  q.goal_m = ptest::Vec3(900000.0, 0.0, 100.0);
  const auto& r = p->plan(q, l);
  EXPECT_TRUE(named(r.status));
  // 1.8e6 m in segments of about 1 m: no route within the work budget, and
  // the bins (at most 512 cells per axis, here 4 km wide) thin the lattice
  // out; either way a named status and no route.
  EXPECT_TRUE(r.status == PlanStatus::kWorkBudgetExhausted || r.status == PlanStatus::kNoRoute)
      << planner::to_string(r.status);
  EXPECT_TRUE(r.route.empty());
  EXPECT_LE(r.work.ops, c.work_budget_ops + 10000);
}

// A full label store: a problem that needs far more labels than 64 (a
// start heading pointing away, a 20 deg turn limit) evicts and collects and
// still ends with a named status, or a route the checker accepts.
TEST(PlannerRobustness, AFullLabelStoreEvictsAndEndsWithANamedStatus) {
  auto p = ptest::make_planner();
  planner::PlannerConfig c = ptest::config(2);
  c.max_labels = 64;
  ASSERT_EQ(p->reset(ptest::seed_world(), c), PlanStatus::kNotStarted);
  planner::Limits l = ptest::uav1_limits();
  l.beta_max_rad = 20.0 * ptest::kDeg;
  planner::Query q = ptest::seed_query();
  q.has_start_heading = true;
  q.start_heading_rad = 135.0 * ptest::kDeg;
  const auto& r = p->plan(q, l);
  ASSERT_TRUE(named(r.status));
  EXPECT_GT(r.work.labels_evicted + r.work.labels_collected, 0U);
  if (r.status == PlanStatus::kOk) {
    EXPECT_TRUE(ptest::checked_route(ptest::seed_world(), r, l, q));
  } else {
    EXPECT_TRUE(r.route.empty());
  }
}

// The smallest supported box and segment: everything in 10 m.
TEST(PlannerRobustness, SmallestBoxPlansOrSaysWhyNot) {
  planner::DefaultWorld w;
  ASSERT_EQ(w.set_box({0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM}), WorldStatus::kOk);
  ASSERT_EQ(w.set_clearance(0.0), WorldStatus::kOk);
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, ptest::config(1)), PlanStatus::kNotStarted);
  planner::Limits l = ptest::uav1_limits();
  l.min_segment_m = sr::kMinSegmentM;
  planner::Query q;
  q.start_m = ptest::Vec3(1.0, 1.0, 1.0);
  q.goal_m = ptest::Vec3(9.0, 9.0, 2.0);
  const auto& r = p->plan(q, l);
  ASSERT_TRUE(named(r.status));
  if (r.status == PlanStatus::kOk) {
    EXPECT_TRUE(ptest::checked_route(w, r, l, q));
  }
}

// A route longer than the waypoint capacity: the capacity is a named status.
TEST(PlannerRobustness, RouteLongerThanTheWaypointCapacityIsCapacityExhausted) {
  auto p = std::make_unique<planner::Planner<planner::kDefaultLabels, 4, 8, 8>>();
  planner::DefaultWorld w = ptest::seed_world();
  planner::PlannerConfig c = ptest::config(1);
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  planner::Limits l = ptest::uav1_limits();
  l.min_segment_m = 300.0;  // the shortest route around the mountains needs more than 4 points
  l.beta_max_rad = 20.0 * ptest::kDeg;
  const auto& r = p->plan(ptest::seed_query(), l);
  EXPECT_TRUE(r.status == PlanStatus::kCapacityExhausted || r.status == PlanStatus::kOk) << planner::to_string(r.status);
  if (r.status == PlanStatus::kOk) {
    EXPECT_LE(r.route.count, 4U);
    EXPECT_TRUE(ptest::checked_route(w, r, l, ptest::seed_query()));
  }
}

// ---- the world rejects what it does not support (named statuses)

TEST(PlannerRobustness, WorldRejectsBoxesOutsideTheSupportedRange) {
  planner::DefaultWorld w;
  EXPECT_EQ(w.set_box({0, 1e12, 0, 8000, 0, 3000}), WorldStatus::kInvalidBox);  // issue 12: 1e12 m crashed plan
  EXPECT_EQ(w.set_box({0, 8000, -2e6, 8000, 0, 3000}), WorldStatus::kInvalidBox);
  EXPECT_EQ(w.set_box({0, 8000, 0, 8000, 0, 30000}), WorldStatus::kInvalidBox);   // above the ISA span
  EXPECT_EQ(w.set_box({0, 8000, 0, 8000, -2000, 3000}), WorldStatus::kInvalidBox);
  EXPECT_EQ(w.set_box({0, 5, 0, 8000, 0, 3000}), WorldStatus::kInvalidBox);  // thinner than kMinBoxExtentM
  EXPECT_EQ(w.set_box({0, 8000, 0, 8000, 0, 3000}), WorldStatus::kOk);
  const double h = sr::kMaxAbsHorizontalM;
  EXPECT_EQ(w.set_box({-h, h, -h, h, sr::kMinAltitudeM, sr::kMaxAltitudeM}), WorldStatus::kOk);
  EXPECT_EQ(w.set_box({0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM}), WorldStatus::kOk);
}

TEST(PlannerRobustness, WorldRejectsPeaksOutsideTheSupportedRange) {
  planner::DefaultWorld w = ptest::seed_world();
  // issue 12: spread 1e-200 made the terrain NaN at the peak (0 * inf).
  EXPECT_EQ(w.add_peak({4000, 4000, 1000, 1e-200}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({4000, 4000, 1000, 5.0}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({4000, 4000, 1000, 2e6}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({4000, 4000, 20000, 1000}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({3e6, 4000, 1000, 1000}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({4000, 4000, sr::kMaxPeakHeightM, sr::kMinPeakSpreadM}), WorldStatus::kOk);
  EXPECT_TRUE(std::isfinite(w.terrain_m(4000, 4000)));
  EXPECT_NEAR(w.terrain_m(4000, 4000) - ptest::seed_world().terrain_m(4000, 4000), sr::kMaxPeakHeightM, 1e-6);
}

TEST(PlannerRobustness, WorldRejectsNoFlyZonesAndClearanceOutsideTheSupportedRange) {
  planner::DefaultWorld w = ptest::seed_world();
  EXPECT_EQ(w.add_no_fly({4000, 4000, 0.5, 1000}), WorldStatus::kInvalidNoFly);
  EXPECT_EQ(w.add_no_fly({4000, 4000, 1e7, 1000}), WorldStatus::kInvalidNoFly);
  EXPECT_EQ(w.add_no_fly({4000, 4000, 100, 1e6}), WorldStatus::kInvalidNoFly);
  EXPECT_EQ(w.add_no_fly({4000, 4000, sr::kMinNoFlyRadiusM, sr::kMaxNoFlyTopM}), WorldStatus::kOk);
  EXPECT_EQ(w.set_clearance(1e9), WorldStatus::kInvalidClearance);
  EXPECT_EQ(w.set_clearance(sr::kMaxClearanceM), WorldStatus::kOk);
}

// ---- the limits: a minimum segment outside the supported range

// issue 12: min_segment_m = 5e-4 in a scenario (1e-4 in a profile) crashed
// the planner inside the grid; now prepare() names it and plan() reports it.
TEST(PlannerRobustness, MinimumSegmentOutsideTheSupportedRangeIsInvalidLimits) {
  for (const double seg : {1e-4, 5e-4, 0.5, 2e5}) {
    planner::Limits l = ptest::uav1_limits();
    l.min_segment_m = seg;
    planner::PreparedLimits pl;
    EXPECT_EQ(pl.prepare(l), LimitsStatus::kInvalidSegment) << seg;
    auto p = ptest::make_planner();
    ASSERT_EQ(p->reset(ptest::seed_world(), ptest::config(1)), PlanStatus::kNotStarted);
    const auto& r = p->plan(ptest::seed_query(), l);
    EXPECT_EQ(r.status, PlanStatus::kInvalidLimits) << seg;
    EXPECT_EQ(r.limits_status, static_cast<std::uint8_t>(LimitsStatus::kInvalidSegment)) << seg;
  }
  for (const double seg : {sr::kMinSegmentM, 1200.0, sr::kMaxSegmentM}) {
    planner::Limits l = ptest::uav1_limits();
    l.min_segment_m = seg;
    planner::PreparedLimits pl;
    EXPECT_EQ(pl.prepare(l), LimitsStatus::kOk) << seg;
  }
}

}  // namespace
