// The escape hold's search (escape_hold.hpp). Oracle: the terrain itself,
// evaluated densely over each footprint the search accepts (World::terrain_m,
// not the cell grid the search reads), and hand-placed peaks, zones and box
// edges that must turn candidates away.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/escape_hold.hpp"

namespace {

using firmware::AppWorld;
using firmware::HoldConfig;
using firmware::HoldSearch;
using firmware::HoldStatus;
using firmware::HoldTerrainBounds;

constexpr double kPi = 3.14159265358979323846;
constexpr double kClearance = 100.0;
constexpr double kMargin = 30.0;

AppWorld open_world() {
  AppWorld w;
  EXPECT_EQ(w.set_box({0, 10000, 0, 10000, 0, 4000}), planner::WorldStatus::kOk);
  EXPECT_EQ(w.set_clearance(kClearance), planner::WorldStatus::kOk);
  return w;
}

HoldTerrainBounds grid(const AppWorld& w) {
  HoldTerrainBounds b;
  b.build(w);
  return b;
}

// Highest terrain within `r` of the segment a-b, sampled every 20 m.
double sampled_max(const AppWorld& w, double ax, double ay, double bx, double by, double r) {
  double m = 0.0;
  const double x0 = std::fmin(ax, bx) - r;
  const double x1 = std::fmax(ax, bx) + r;
  const double y0 = std::fmin(ay, by) - r;
  const double y1 = std::fmax(ay, by) + r;
  for (double y = y0; y <= y1; y += 20.0) {
    for (double x = x0; x <= x1; x += 20.0) {
      const double dx = bx - ax;
      const double dy = by - ay;
      const double l2 = dx * dx + dy * dy;
      double t = l2 > 0.0 ? ((x - ax) * dx + (y - ay) * dy) / l2 : 0.0;
      t = std::fmin(1.0, std::fmax(0.0, t));
      if (std::hypot(x - (ax + dx * t), y - (ay + dy * t)) <= r) {
        m = std::fmax(m, w.terrain_m(x, y));
      }
    }
  }
  return m;
}

// The accepted footprint keeps the clearance, by the terrain itself.
void expect_clear(const AppWorld& w, const planner::Vec3& a, double turn_r, const HoldSearch& h, const HoldConfig& c) {
  ASSERT_EQ(h.status, HoldStatus::kFound);
  const double ceiling = a.z() - kClearance - kMargin;
  EXPECT_LE(sampled_max(w, h.point_m.x(), h.point_m.y(), h.point_m.x(), h.point_m.y(), c.loiter_radius_m + c.margin_m),
            ceiling);
  EXPECT_LE(sampled_max(w, a.x(), a.y(), h.point_m.x(), h.point_m.y(), 2.0 * turn_r + c.margin_m), ceiling);
}

TEST(EscapeHold, OpenTerrainTakesThePointAheadAtTheHoldHeight) {
  const AppWorld w = open_world();
  const HoldConfig c{};
  const planner::Vec3 a(5000, 5000, 1500);
  const HoldSearch h = firmware::find_hold(w, grid(w), a, 0.0, 2500.0, 150.0, kMargin, c);
  ASSERT_EQ(h.status, HoldStatus::kFound);
  EXPECT_EQ(h.candidate, 0U);
  EXPECT_NEAR(h.point_m.x(), 5000.0 + c.lead_m, 1e-6);
  EXPECT_NEAR(h.point_m.y(), 5000.0, 1e-6);
  EXPECT_EQ(h.point_m.z(), 2500.0);  // climbs to the height asked for
  // Never below the aircraft, never above the box.
  EXPECT_EQ(firmware::find_hold(w, grid(w), a, 0.0, 800.0, 150.0, kMargin, c).point_m.z(), 1500.0);
  EXPECT_EQ(firmware::find_hold(w, grid(w), a, 0.0, 9000.0, 150.0, kMargin, c).point_m.z(), 4000.0);
}

TEST(EscapeHold, TurnsAwayFromRisingGroundAndKeepsTheClearanceOverTheWholeFootprint) {
  AppWorld w = open_world();
  // A ridge ahead (east) and to the north-east; lower ground behind.
  ASSERT_EQ(w.add_peak({6500, 5000, 1600, 900}), planner::WorldStatus::kOk);
  ASSERT_EQ(w.add_peak({6000, 6300, 1400, 700}), planner::WorldStatus::kOk);
  ASSERT_EQ(w.add_peak({3000, 3000, 400, 1500}), planner::WorldStatus::kOk);
  const HoldConfig c{};
  const planner::Vec3 a(5000, 5000, 1200);
  const double turn_r = 150.0;
  const HoldSearch h = firmware::find_hold(w, grid(w), a, 0.0, 2000.0, turn_r, kMargin, c);
  expect_clear(w, a, turn_r, h, c);
  EXPECT_GT(h.candidate, 0U);
  // Not towards the ridge: no further east, and farther from its crest.
  EXPECT_LE(h.point_m.x(), a.x() + 1e-6);
  EXPECT_GT(std::hypot(h.point_m.x() - 6500.0, h.point_m.y() - 5000.0), std::hypot(a.x() - 6500.0, a.y() - 5000.0));
  EXPECT_GT(h.cells_read, 0U);
}

TEST(EscapeHold, EveryCandidateTheSearchTakesIsClearOnRandomTerrain) {
  // Deterministic pseudo-random worlds (a fixed LCG): whatever the search
  // accepts must be clear by the terrain itself.
  std::uint64_t s = 12345;
  const auto next = [&s]() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11) / 9007199254740992.0;
  };
  int found = 0;
  int refused = 0;
  for (int k = 0; k < 60; ++k) {
    AppWorld w = open_world();
    const int peaks = 2 + static_cast<int>(next() * 8.0);
    for (int i = 0; i < peaks; ++i) {
      (void)w.add_peak({next() * 10000.0, next() * 10000.0, 200.0 + next() * 2000.0, 300.0 + next() * 1500.0});
    }
    const planner::Vec3 a(1500.0 + next() * 7000.0, 1500.0 + next() * 7000.0, 600.0 + next() * 2500.0);
    const double heading = next() * 2.0 * kPi;
    const double turn_r = 60.0 + next() * 300.0;
    const HoldConfig c{};
    const HoldSearch h = firmware::find_hold(w, grid(w), a, heading, a.z() + 300.0, turn_r, kMargin, c);
    if (h.status == HoldStatus::kFound) {
      ++found;
      expect_clear(w, a, turn_r, h, c);
    } else {
      ++refused;
      EXPECT_EQ(h.status, HoldStatus::kNoClearHold);
    }
  }
  EXPECT_GT(found, 10);   // the search is not simply refusing
  EXPECT_GT(refused, 0);  // nor accepting everything
}

TEST(EscapeHold, RefusesWhenTheAircraftIsLowAmongPeaksOrAtTheBoxEdgeOrByAZone) {
  const HoldConfig c{};
  {
    AppWorld w = open_world();
    ASSERT_EQ(w.add_peak({5000, 5000, 1000, 3000}), planner::WorldStatus::kOk);  // a broad hill under it
    const planner::Vec3 a(5000, 5000, 1100);  // 100 m above it: below clearance + margin
    EXPECT_EQ(firmware::find_hold(w, grid(w), a, 0.0, 2000.0, 150.0, kMargin, c).status, HoldStatus::kNoClearHold);
  }
  {
    const AppWorld w = open_world();
    // Near a corner: the 700 m circle of every candidate near the aircraft
    // crosses the edge; a far one towards the inside fits.
    const planner::Vec3 a(300, 300, 1500);
    const HoldSearch h = firmware::find_hold(w, grid(w), a, 0.0, 2000.0, 150.0, kMargin, c);
    ASSERT_EQ(h.status, HoldStatus::kFound);
    EXPECT_GE(h.point_m.x() - (c.loiter_radius_m + c.margin_m), 0.0);
    EXPECT_GE(h.point_m.y() - (c.loiter_radius_m + c.margin_m), 0.0);
  }
  {
    AppWorld w = open_world();
    // A zone reaching above the aircraft all around: nothing is clear.
    ASSERT_EQ(w.add_no_fly({5000, 5000, 2500, 3000}), planner::WorldStatus::kOk);
    const planner::Vec3 a(5000, 5000, 1500);
    EXPECT_EQ(firmware::find_hold(w, grid(w), a, 0.0, 2000.0, 150.0, kMargin, c).status, HoldStatus::kNoClearHold);
    // The same zone below the aircraft is no obstacle.
    const planner::Vec3 above(5000, 5000, 3200);
    EXPECT_EQ(firmware::find_hold(w, grid(w), above, 0.0, 3300.0, 150.0, kMargin, c).status, HoldStatus::kFound);
  }
}

TEST(EscapeHold, DisabledInvalidInputsAndConfiguration) {
  const AppWorld w = open_world();
  const planner::Vec3 a(5000, 5000, 1500);
  HoldConfig off{};
  off.enabled = false;
  EXPECT_EQ(firmware::find_hold(w, grid(w), a, 0.0, 2000.0, 150.0, kMargin, off).status, HoldStatus::kDisabled);
  const HoldConfig c{};
  EXPECT_EQ(firmware::find_hold(w, grid(w), planner::Vec3(NAN, 0, 0), 0.0, 2000.0, 150.0, kMargin, c).status,
            HoldStatus::kInvalidInput);
  EXPECT_EQ(firmware::find_hold(w, grid(w), a, 0.0, 2000.0, 0.0, kMargin, c).status, HoldStatus::kInvalidInput);
  EXPECT_EQ(firmware::find_hold(w, HoldTerrainBounds{}, a, 0.0, 2000.0, 150.0, kMargin, c).status,
            HoldStatus::kInvalidInput);  // no grid built
  EXPECT_TRUE(firmware::valid(c));
  HoldConfig bad = c;
  bad.loiter_radius_m = 10.0;
  EXPECT_FALSE(firmware::valid(bad));
  bad = c;
  bad.far_m = bad.near_m - 1.0;
  EXPECT_FALSE(firmware::valid(bad));
  bad = c;
  bad.margin_m = NAN;
  EXPECT_FALSE(firmware::valid(bad));
}

}  // namespace
