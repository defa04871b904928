// Marching squares against analytic regions and the terrain function itself.
#include <gtest/gtest.h>

#include <cmath>

#include "render/contours.hpp"
#include "render/world.hpp"
#include "seed_scenario.hpp"
#include "svg_test_util.hpp"
#include "test_lcg.hpp"

namespace {

using render::HeightGrid;
using render::Polyline2;

constexpr double kPi = 3.14159265358979323846;

// Even-odd point-in-polygon over all loops (ray casting), the tests' own.
bool inside(const std::vector<Polyline2>& loops, double x, double y) { return svgtest::inside_evenodd(loops, x, y); }


TEST(Contours, RegionLoopsPaintExactlyTheTerrainAboveEachLevel) {
  const render::WorldView w = seed::world();
  const HeightGrid g = render::sample_terrain(w, 161, 161);  // 50 m cells
  // Away from a level by more than the interpolation error can reach: the
  // steepest slope of these peaks is about 2.2 m/m, over 1.5 cells.
  const double margin = 2.2 * 75.0;
  uavtest::Lcg rng;
  int checked = 0;
  for (double level : {200.0, 750.0, 1500.0, 2500.0, 3200.0}) {
    const std::vector<Polyline2> loops = render::region_loops(g, level);
    ASSERT_FALSE(loops.empty()) << level;
    for (int i = 0; i < 3000; ++i) {
      const double x = 8000.0 * rng.uniform();
      const double y = 8000.0 * rng.uniform();
      const double z = w.terrain_at(x, y);
      if (std::fabs(z - level) < margin) {
        continue;
      }
      ASSERT_EQ(inside(loops, x, y), z >= level) << "level " << level << " at " << x << "," << y << " z " << z;
      ++checked;
    }
  }
  EXPECT_GT(checked, 10000);
}

TEST(Contours, SingleGaussianPeakHasTheAnalyticArea) {
  // {h exp(-r^2/s^2) >= L} is a disc of radius s sqrt(ln(h/L)).
  render::WorldView w;
  w.x_max_m = 10000.0;
  w.y_max_m = 10000.0;
  w.z_max_m = 5000.0;
  w.peaks = {{5000.0, 5000.0, 3000.0, 1500.0}};
  const HeightGrid g = render::sample_terrain(w, 401, 401);
  for (double level : {300.0, 1000.0, 2000.0, 2900.0}) {
    const auto loops = render::region_loops(g, level);
    ASSERT_EQ(loops.size(), 1U) << level;
    const double r = 1500.0 * std::sqrt(std::log(3000.0 / level));
    EXPECT_NEAR(render::signed_area(loops[0]), kPi * r * r, 0.005 * kPi * r * r) << level;  // counter-clockwise
    const auto lines = render::isolines(g, level);
    ASSERT_EQ(lines.size(), 1U);
    for (const auto& [x, y] : lines[0]) {
      EXPECT_NEAR(std::hypot(x - 5000.0, y - 5000.0), r, 3.0);
    }
  }
}

TEST(Contours, RegionsCutByTheBorderCloseAlongIt) {
  // z = x on [0, 1000]^2: {z >= 400} is the rectangle [400, 1000] x [0, 1000].
  HeightGrid g;
  g.nx = 11;
  g.ny = 6;
  g.dx_m = 100.0;
  g.dy_m = 200.0;
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      g.z_m.push_back(static_cast<double>(i) * 100.0);
    }
  }
  const auto loops = render::region_loops(g, 400.0);
  ASSERT_EQ(loops.size(), 1U);
  EXPECT_NEAR(render::signed_area(loops[0]), 600.0 * 1000.0, 1e-6);
  const auto lines = render::isolines(g, 400.0);
  ASSERT_EQ(lines.size(), 1U);
  for (const auto& [x, y] : lines[0]) {
    EXPECT_NEAR(x, 400.0, 1e-9);
  }
  EXPECT_EQ(lines[0].size(), 6U);  // one crossing per grid row, open at both borders
}

TEST(Contours, SaddleIsResolvedByTheCellMean) {
  auto grid = [](double centre_high) {
    // 3x3 nodes, one cell of interest in the middle is not needed: 2x2 nodes.
    HeightGrid g;
    g.nx = 2;
    g.ny = 2;
    g.dx_m = 1.0;
    g.dy_m = 1.0;
    // (0,0) and (1,1) high; mean decides whether they connect.
    g.z_m = {10.0, 0.0, 0.0 + centre_high, 10.0};
    return g;
  };
  // mean = (10 + 0 + 0 + 10)/4 = 5: level 4 -> connected (one region), level 6 -> two.
  EXPECT_EQ(render::region_loops(grid(0.0), 4.0).size(), 1U);
  EXPECT_EQ(render::region_loops(grid(0.0), 6.0).size(), 2U);
}

TEST(Contours, SimplifyKeepsTheShapeWithinTolerance) {
  Polyline2 line;
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0 * 2.0 * kPi;
    line.emplace_back(100.0 * std::cos(t), 100.0 * std::sin(t));
  }
  line.pop_back();  // closed: no repeated first point
  const Polyline2 s = render::simplify(line, 0.5, true);
  EXPECT_LT(s.size(), line.size() / 2);
  EXPECT_GE(s.size(), 3U);
  for (const auto& p : line) {
    double best = 1e9;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto a = s[i];
      const auto b = s[(i + 1) % s.size()];
      const double vx = b.first - a.first;
      const double vy = b.second - a.second;
      double t = ((p.first - a.first) * vx + (p.second - a.second) * vy) / (vx * vx + vy * vy);
      t = std::fmax(0.0, std::fmin(1.0, t));
      best = std::fmin(best, std::hypot(p.first - a.first - t * vx, p.second - a.second - t * vy));
    }
    EXPECT_LE(best, 0.5 + 1e-9);
  }
  const Polyline2 straight = {{0, 0}, {1, 1e-6}, {2, 0}, {3, -1e-6}, {4, 0}};
  EXPECT_EQ(render::simplify(straight, 1e-3, false).size(), 2U);
}

TEST(Contours, RejectsBadGrids) {
  HeightGrid g;
  g.nx = 1;
  g.ny = 5;
  g.z_m.assign(5, 0.0);
  EXPECT_THROW((void)render::region_loops(g, 1.0), std::invalid_argument);
  render::WorldView w = seed::world();
  EXPECT_THROW((void)render::sample_terrain(w, 1, 10), std::invalid_argument);
  w.terrain_height_m = [](double, double) { return std::nan(""); };
  EXPECT_THROW((void)render::sample_terrain(w, 10, 10), std::invalid_argument);
}

}  // namespace
