// Issue 12, D1 and the supported ranges: no input may drive the planner into
// undefined behaviour. Inputs outside planner/supported_ranges.hpp are a named
// status; inputs inside them are planned (a named status, never a crash),
// including the connection grid at its capacity. Kept apart from plan_test.cpp
// so it holds whatever the planner's internals become.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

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

// Edges the roadmap should have by its definition, counted by brute force:
// ordered pairs (u, v) at a 3-D distance in [connect_min, connect_max], each
// node keeping at most EdgesPerNode. With no pair in the annulus this is 0
// whatever the grid does.
std::size_t pairs_in_annulus(const ptest::DefaultPlanner& p) {
  std::size_t n = 0;
  const double lo = p.connect_min_m();
  const double hi = p.connect_max_m();
  for (std::size_t i = 0; i < p.node_count(); ++i) {
    std::size_t k = 0;
    for (std::size_t j = 0; j < p.node_count(); ++j) {
      const double d = (p.node(i) - p.node(j)).norm();
      if (i != j && d >= lo && d <= hi) {
        ++k;
      }
    }
    n += k < ptest::DefaultPlanner::kEdgesPerNode ? k : ptest::DefaultPlanner::kEdgesPerNode;
  }
  return n;
}

std::size_t stored_edges(const ptest::DefaultPlanner& p) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < p.node_count(); ++i) {
    n += p.out_degree(i);
  }
  return n;
}

// D1 itself: a connection radius so small against the box (1e10 times) that the grid
// sizing (cells of half the radius, coarsened 64 times by 1.25) still needs
// millions of cells. Before the fix the cell count was used anyway and the
// counting sort wrote far past cell_start_ (SIGSEGV, ASan: index 514 of 513).
TEST(PlannerRobustness, ConnectionGridStaysWithinItsCapacityForATinyRadius) {
  auto p = ptest::make_planner();
  planner::PlannerConfig c = ptest::config(1);
  c.connect_min_m = 1e-7;
  c.connect_max_m = 2e-7;
  ASSERT_EQ(p->reset(ptest::seed_world(), c), PlanStatus::kNotStarted);
  const auto& r = p->plan(ptest::seed_query(), ptest::uav1_limits());
  EXPECT_TRUE(named(r.status)) << static_cast<int>(r.status);
  EXPECT_EQ(r.status, PlanStatus::kNoRoute);  // no two nodes 0.1..0.2 um apart: no edges
  ASSERT_TRUE(p->roadmap_ready());
  EXPECT_EQ(p->node_count(), 300U);
  EXPECT_EQ(stored_edges(*p), pairs_in_annulus(*p));
}

// The same grid at the largest supported box and the shortest supported
// segment: the grid must coarsen to its capacity, and the roadmap must still
// be exactly the pairs in the annulus.
TEST(PlannerRobustness, LargestBoxWithShortestSegmentBuildsTheExactRoadmap) {
  planner::DefaultWorld w;
  const double h = sr::kMaxAbsHorizontalM;
  ASSERT_EQ(w.set_box({-h, h, -h, h, sr::kMinAltitudeM, sr::kMaxAltitudeM}), WorldStatus::kOk);
  ASSERT_EQ(w.set_clearance(0.0), WorldStatus::kOk);
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, ptest::config(3)), PlanStatus::kNotStarted);
  planner::Limits l = ptest::uav1_limits();
  l.min_segment_m = sr::kMinSegmentM;
  planner::Query q;
  q.start_m = ptest::Vec3(-1000.0, 0.0, 100.0);
  q.goal_m = ptest::Vec3(1000.0, 0.0, 100.0);
  const auto& r = p->plan(q, l);
  EXPECT_TRUE(named(r.status));
  ASSERT_TRUE(p->roadmap_ready());
  EXPECT_EQ(stored_edges(*p), pairs_in_annulus(*p));
}

// A connection radius comparable to the box: the grid is fine, and the same
// oracle holds (the oracle is not vacuous: here there are many edges).
TEST(PlannerRobustness, RoadmapOracleHoldsOnTheSeedScenario) {
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(ptest::seed_world(), ptest::config(1)), PlanStatus::kNotStarted);
  const auto& r = p->plan(ptest::seed_query(), ptest::uav1_limits());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  const std::size_t want = pairs_in_annulus(*p);
  EXPECT_GT(want, 1000U);
  EXPECT_EQ(stored_edges(*p), want);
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
