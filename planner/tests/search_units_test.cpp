// The search's units against independent oracles: the turn bound against
// random turn-limited polylines (it must never exceed their length) and a
// brute-force arc-plus-line search; the terrain bounds grid against dense
// terrain sampling; the label store's heap and index against std containers;
// the lattice's bins and turn fan against their definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include "planner/label_store.hpp"
#include "planner/lattice.hpp"
#include "planner/terrain_bounds.hpp"
#include "planner/turn_bound.hpp"
#include "test_support.hpp"

using namespace planner;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Shortest "arc of radius rho turning toward the target, then straight"
// path found by scanning the arc angle finely: an independent evaluation of
// the C S paths (the straight part must point at the target).
double brute_cs(double rho, double x, double y) {
  double best = 1e300;
  for (int side = -1; side <= 1; side += 2) {
    const double cy = side * rho;  // centre (0, cy)
    for (int k = 0; k < 200000; ++k) {
      const double a = 2.0 * kPi * k / 200000.0;
      // Point and heading after turning by a on the circle.
      const double px = rho * std::sin(a);
      const double py = cy - side * rho * std::cos(a);
      const double hx = std::cos(a);
      const double hy = side * std::sin(a);
      const double dx = x - px;
      const double dy = y - py;
      const double along = dx * hx + dy * hy;
      const double across = std::fabs(dx * hy - dy * hx);
      if (along > 0.0 && across < 1e-3 * (1.0 + along)) {
        best = std::min(best, rho * a + along);
      }
    }
  }
  return best;
}

}  // namespace

TEST(TurnBound, ArcThenLineMatchesABruteForceScan) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-6000.0, 6000.0);
  const double rho = 1500.0;
  int checked = 0;
  for (int i = 0; i < 40; ++i) {
    const double x = u(rng);
    const double y = u(rng);
    // Outside both turning circles: the optimum is an arc and a line.
    if (std::hypot(x, y - rho) < rho * 1.05 || std::hypot(x, y + rho) < rho * 1.05) {
      continue;
    }
    const double ref = brute_cs(rho, x, y);
    const double got = dubins_to_point(rho, x, y);
    EXPECT_NEAR(got, ref, 2.0) << x << " " << y;
    EXPECT_LE(got, ref + 0.01) << x << " " << y;  // a bound: never above the true optimum
    ++checked;
  }
  EXPECT_GE(checked, 20);
  // Straight ahead: the distance; straight behind at 2 rho to the side: half a turn.
  EXPECT_NEAR(dubins_to_point(rho, 5000.0, 0.0), 5000.0, 1e-6);
  EXPECT_NEAR(dubins_to_point(rho, 0.0, 2.0 * rho), kPi * rho, 0.05);
}

TEST(TurnBound, NeverExceedsTheLengthOfATurnLimitedPolyline) {
  // The claim the heuristic rests on: any polyline whose segments are at
  // least l_min and whose turns (including a first turn from the heading)
  // are at most beta is at least turn_bound long, horizontally.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int cases = 0;
  for (double beta_deg : {20.0, 35.0, 50.0, 70.0}) {
    const double beta = beta_deg * kPi / 180.0;
    for (double lmin : {500.0, 1200.0}) {
      const double rho = lmin / (2.0 * std::tan(beta / 2.0));
      for (int trial = 0; trial < 400; ++trial) {
        double x = 0.0;
        double y = 0.0;
        double psi = 0.0;  // heading: +x
        double length = 0.0;
        const int n = 1 + static_cast<int>(unit(rng) * 7.0);
        for (int k = 0; k < n; ++k) {
          psi += (2.0 * unit(rng) - 1.0) * beta;
          const double l = lmin * (1.0 + 2.0 * unit(rng));
          x += l * std::cos(psi);
          y += l * std::sin(psi);
          length += l;
        }
        const double b = turn_bound(rho, std::cos(beta), std::sin(beta), 1.0, 0.0, x, y);
        EXPECT_LE(b, length * (1.0 + 1e-9) + 1e-6) << beta_deg << " " << lmin << " " << trial;
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 4 * 2 * 400);
}

TEST(TurnBound, FastAtanMatchesLibm) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1e4, 1e4);
  double worst = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double y = u(rng);
    const double x = u(rng);
    worst = std::max(worst, std::fabs(turn_detail::fast_atan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 1e-7);  // the documented error the bound allows for (kAngleSlack is 10x)
}

TEST(TerrainBounds, BoundsTheTerrainAtPointsAndAlongSegments) {
  auto w = ptest::seed_world();
  ASSERT_EQ(w.add_peak({6500, 1500, 800, 400}), WorldStatus::kOk);  // a narrow one
  TerrainBounds<32> tb;
  tb.build(w);
  ASSERT_TRUE(tb.valid());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 8000.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng);
    const double y = u(rng);
    EXPECT_GE(tb.at(x, y), w.terrain_m(x, y)) << x << " " << y;
  }
  double slack_sum = 0.0;
  for (int i = 0; i < 500; ++i) {
    const double x0 = u(rng);
    const double y0 = u(rng);
    const double x1 = u(rng);
    const double y1 = u(rng);
    const double bound = tb.along(x0, y0, x1, y1);
    double top = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double t = k / 2000.0;
      top = std::max(top, w.terrain_m(x0 + (x1 - x0) * t, y0 + (y1 - y0) * t));
    }
    EXPECT_GE(bound, top) << i;
    slack_sum += bound - top;
  }
  // And it is a useful bound, not the box ceiling: on average within a few
  // hundred metres of the sampled maximum.
  EXPECT_LT(slack_sum / 500.0, 800.0);
}

TEST(LabelStore, HeapOrderAndIndexAgreeWithStdContainers) {
  static LabelStore<256> store;
  store.reset(256);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> uf(0.0, 50.0);
  std::map<std::uint32_t, std::uint16_t> index;
  std::set<std::uint16_t> open;
  std::size_t closed_kept = 0;  // popped and not released: they hold their slot
  // Reference order: the store's documented order.
  auto before = [&](std::uint16_t a, std::uint16_t b) {
    const SearchLabel& la = store[a];
    const SearchLabel& lb = store[b];
    const auto fa = static_cast<std::uint32_t>(la.f);
    const auto fb = static_cast<std::uint32_t>(lb.f);
    return std::make_tuple(fa, la.excess, -la.g, a) < std::make_tuple(fb, lb.excess, -lb.g, b);
  };
  for (int step = 0; step < 20000; ++step) {
    const double r = uf(rng);
    if (r < 30.0 && open.size() < 200) {
      const auto key = static_cast<std::uint32_t>(rng() % 4000U);
      if (index.count(key) != 0U) {
        EXPECT_NE(store.find(key), LabelStore<256>::kNone);
        continue;
      }
      EXPECT_EQ(store.find(key), LabelStore<256>::kNone);
      const std::uint16_t i = store.alloc();
      if (i == LabelStore<256>::kNone) {
        // Full: only when every slot holds a label.
        EXPECT_EQ(open.size() + closed_kept, 256U);
        break;
      }
      SearchLabel& l = store[i];
      l.f = static_cast<float>(10.0 + uf(rng));
      l.g = static_cast<float>(uf(rng));
      l.excess = static_cast<float>(std::floor(uf(rng) / 10.0));
      l.key = key;
      store.insert(key, i);
      store.push(i);
      index[key] = i;
      open.insert(i);
    } else if (!open.empty()) {
      const std::uint16_t expect = *std::min_element(open.begin(), open.end(), before);
      const std::uint16_t got = store.pop();
      ASSERT_EQ(got, expect) << step;
      open.erase(got);
      if (r > 45.0) {  // sometimes free it (a blocked label)
        store.erase(store[got].key);
        index.erase(store[got].key);
        store.release(got);
      } else {
        ++closed_kept;
      }
    }
    EXPECT_EQ(store.open_count(), open.size());
  }
  for (const auto& [k, i] : index) {
    EXPECT_EQ(store.find(k), i);
  }
}

// collect() frees the dead branches of the search tree and nothing an open
// label or the label being expanded still needs: a tree built by hand, with
// the expected survivors worked out from its shape.
TEST(LabelStore, CollectKeepsTheAncestryOfOpenLabelsAndTheLabelBeingExpanded) {
  static LabelStore<64> store;
  using S = LabelStore<64>;
  auto add = [&](std::uint32_t key, std::uint16_t parent, bool close) {
    const std::uint16_t i = store.alloc();
    store[i].key = key;
    store[i].parent = parent;
    store[i].f = static_cast<float>(100 + key);
    store.insert(key, i);
    store.push(i);
    if (close) {
      EXPECT_EQ(store.pop(), i);  // the smallest f is the newest here
    }
    return i;
  };
  for (const bool with_live : {false, true}) {
    store.reset(64);
    // root(0) -> a(1) -> b(2) [closed, no children: the label being expanded]
    //         -> c(3) -> d(4, open)
    //         -> e(5) [closed, dead]
    const std::uint16_t root = add(0, S::kNone, true);
    const std::uint16_t a = add(1, root, true);
    const std::uint16_t b = add(2, a, true);
    const std::uint16_t c = add(3, root, true);
    const std::uint16_t e = add(5, root, true);
    const std::uint16_t d = add(4, c, false);
    const std::size_t freed = store.collect(root, with_live ? b : S::kNone);
    // Without `live`, a and b are dead branches too; with it they stay.
    EXPECT_EQ(freed, with_live ? 1U : 3U);
    EXPECT_EQ(store.find(5), S::kNone);
    EXPECT_EQ(store.find(0), root);
    EXPECT_EQ(store.find(3), c);
    EXPECT_EQ(store.find(4), d);
    EXPECT_EQ(store.find(1) == a, with_live);
    EXPECT_EQ(store.find(2) == b, with_live);
    // A freed slot is reused: never one that is still in the tree.
    const std::uint16_t n = store.alloc();
    EXPECT_NE(n, root);
    EXPECT_NE(n, c);
    EXPECT_NE(n, d);
    if (with_live) {
      EXPECT_EQ(n, e);
    }
  }
}

TEST(Lattice, BinsAndTurnFan) {
  LatticeParams p;
  p.bin_xy_m = 600.0;
  p.bin_z_m = 50.0;
  p.heading_bins = 24;
  LatticeBins bins;
  bins.setup(Box{0, 8000, 0, 8000, 0, 3000}, p);
  // Same cell, same heading bin, same altitude band: same key; otherwise not.
  EXPECT_EQ(bins.key(100, 100, 510, 1, 0), bins.key(500, 400, 540, 1, 0.01));
  EXPECT_NE(bins.key(100, 100, 510, 1, 0), bins.key(700, 100, 510, 1, 0));
  EXPECT_NE(bins.key(100, 100, 510, 1, 0), bins.key(100, 100, 560, 1, 0));
  EXPECT_NE(bins.key(100, 100, 510, 1, 0), bins.key(100, 100, 510, 0, 1));
  EXPECT_NE(bins.key(100, 100, 510, 1, 0), LatticeBins::kStartKey);
  // The diamond angle is monotone in the true angle.
  double last = -1.0;
  for (int k = 0; k < 3600; ++k) {
    const double a = 2.0 * kPi * k / 3600.0;
    const double d = LatticeBins::diamond(std::cos(a), std::sin(a));
    EXPECT_GE(d, last - 1e-12) << k;
    last = d;
  }
  // The turn fan spans exactly +-beta (less the margin), evenly.
  TurnFan fan;
  fan.reset();
  Directions out;
  const double beta = 40.0 * kPi / 180.0;
  fan.cone(1.0, 0.0, beta, 4, out);
  ASSERT_EQ(out.n, 9U);
  for (std::size_t k = 0; k < out.n; ++k) {
    const double a = std::atan2(out.y[k], out.x[k]);
    const double want = beta * (static_cast<double>(k) - 4.0) / 4.0;
    EXPECT_NEAR(a, want, beta * kLatticeInside + 1e-12) << k;
    EXPECT_LE(std::fabs(a), beta);
    EXPECT_NEAR(std::hypot(out.x[k], out.y[k]), 1.0, 1e-12);
  }
}

namespace {
// The pattern the search uses to store a point (lattice_search.hpp, push):
// GCC 12.2 at -O2 with SLP vectorisation dropped the float rounding of the
// first two lanes. The project builds with -fno-tree-slp-vectorize
// (cmake/UavCommon.cmake); this catches the flag getting lost.
struct Lanes {
  double a, b, c;
  constexpr Lanes(double x, double y, double z) noexcept : a(x), b(y), c(z) {}
};
[[gnu::noinline]] Lanes round_lanes(double x, double y, double z) {
  return Lanes(static_cast<double>(static_cast<float>(x)), static_cast<double>(static_cast<float>(y)),
               static_cast<double>(static_cast<float>(z)));
}
}  // namespace

TEST(Build, FloatRoundingOfAdjacentLanesIsKept) {
  volatile double v = 930.448825001;  // not a float value
  const double x = v;
  const Lanes l = round_lanes(x, x + 1.0, x + 2.0);
  EXPECT_EQ(l.a, static_cast<double>(static_cast<float>(x)));
  EXPECT_EQ(l.b, static_cast<double>(static_cast<float>(x + 1.0)));
  EXPECT_EQ(l.c, static_cast<double>(static_cast<float>(x + 2.0)));
  EXPECT_NE(l.a, x);
}
