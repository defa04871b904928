// The resumable route check (RouteCheckSession): sliced into steps of any
// budget it gives exactly check_route()'s result, field by field and bit for
// bit, and no step does more than its budget + 5 evaluation units. Routes are
// random (own generator) in a world at the default capacity (8 peaks, 8
// no-fly zones), many of them grazing the terrain so that the clearance
// proof subdivides.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>

#include "planner/config.hpp"
#include "planner/route_checker.hpp"

using namespace planner;

namespace {

constexpr std::size_t kN = kDefaultMaxWaypoints;
using Check = RouteCheck<kN>;
using Session = RouteCheckSession<DefaultWorld, kN>;

struct Lcg {
  std::uint64_t s;
  double uniform() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(s >> 11U) * (1.0 / 9007199254740992.0);
  }
};

DefaultWorld crowded_world() {
  DefaultWorld w;
  EXPECT_EQ(w.set_box({0, 20000, 0, 20000, 0, 4000}), WorldStatus::kOk);
  EXPECT_EQ(w.set_clearance(100.0), WorldStatus::kOk);
  Lcg g{7};
  for (std::size_t i = 0; i < DefaultWorld::kMaxPeaks; ++i) {
    EXPECT_EQ(w.add_peak({2000 + 16000 * g.uniform(), 2000 + 16000 * g.uniform(), 600 + 1500 * g.uniform(),
                          700 + 1500 * g.uniform()}),
              WorldStatus::kOk);
  }
  for (std::size_t i = 0; i < DefaultWorld::kMaxNoFly; ++i) {
    EXPECT_EQ(w.add_no_fly({20000 * g.uniform(), 20000 * g.uniform(), 300 + 600 * g.uniform(), 500 + 1500 * g.uniform()}),
              WorldStatus::kOk);
  }
  return w;
}

Limits limits() {
  Limits l;
  l.theta_max_rad = 0.3;
  l.beta_max_rad = 1.2;
  l.min_segment_m = 200.0;
  l.range_m = 1e6;
  return l;
}

// A level route of 800 m legs turning by up to 30 deg, at the height of the
// highest terrain under it (sampled every 5 m) + clearance + a lift: for a
// third of the routes under a metre (grazing: the proof must subdivide), for
// a sixth below zero (a clearance violation), else hundreds of metres.
Route<kN> random_route(const DefaultWorld& w, Lcg& g, std::size_t n) {
  Route<kN> r;
  double x = 3000 + 14000 * g.uniform();
  double y = 3000 + 14000 * g.uniform();
  double heading = 6.283 * g.uniform();
  for (std::size_t i = 0; i < n; ++i) {
    r.points[i] = Vec3(x, y, 0.0);
    heading += (g.uniform() - 0.5) * 1.04;
    x = std::fmin(19900.0, std::fmax(100.0, x + 800.0 * std::cos(heading)));
    y = std::fmin(19900.0, std::fmax(100.0, y + 800.0 * std::sin(heading)));
  }
  r.count = n;
  double top = 0.0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3 a = r.points[i];
    const Vec3 b = r.points[i + 1];
    const int m = 1 + static_cast<int>((b - a).norm() / 5.0);
    for (int k = 0; k <= m; ++k) {
      const Vec3 p = a + (b - a) * (static_cast<double>(k) / m);
      top = std::fmax(top, w.terrain_m(p.x(), p.y()));
    }
  }
  const double u = g.uniform();
  const double lift = u < 0.33 ? 0.05 + 1.0 * g.uniform() : (u < 0.5 ? -20.0 * g.uniform() - 1.0 : 300.0 * g.uniform());
  for (std::size_t i = 0; i < n; ++i) {
    r.points[i].z() = std::fmin(3999.0, top + 100.0 + lift);
  }
  return r;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const Check& a, const Check& b) {
  EXPECT_EQ(a.ok, b.ok);
  EXPECT_EQ(a.violations, b.violations);
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_EQ(a.terrain_evals, b.terrain_evals);
  EXPECT_EQ(a.first_bad_segment, b.first_bad_segment);
  EXPECT_EQ(a.first_bad_waypoint, b.first_bad_waypoint);
  EXPECT_EQ(a.min_clearance_segment, b.min_clearance_segment);
  EXPECT_TRUE(same_bits(a.total_m, b.total_m));
  EXPECT_TRUE(same_bits(a.min_clearance_m, b.min_clearance_m));
  for (std::size_t i = 0; i < kN; ++i) {
    EXPECT_TRUE(same_bits(a.length_m[i], b.length_m[i])) << i;
    EXPECT_TRUE(same_bits(a.climb_deg[i], b.climb_deg[i])) << i;
    EXPECT_TRUE(same_bits(a.turn_deg[i], b.turn_deg[i])) << i;
  }
}

}  // namespace

TEST(RouteCheckSession, AnySlicingGivesCheckRoutesResultBitForBit) {
  const DefaultWorld w = crowded_world();
  const Limits l = limits();
  Lcg g{42};
  std::size_t failing = 0;
  std::size_t subdivided = 0;
  const std::uint64_t budgets[] = {1, 2, 5, 64, 4096};
  for (int trial = 0; trial < 80; ++trial) {
    const std::size_t n = 2 + static_cast<std::size_t>(g.uniform() * 14.0);
    const Route<kN> r = random_route(w, g, n);
    CheckOptions opt;
    opt.has_start_heading = trial % 2 == 0;
    opt.start_heading_rad = std::atan2(r.points[1].y() - r.points[0].y(), r.points[1].x() - r.points[0].x()) + 0.5 * g.uniform();
    Check whole;
    const bool verdict = check_route(w, r, l, opt, whole);
    failing += verdict ? 0U : 1U;
    std::uint64_t samples = 0;
    for (std::size_t k = 0; k < whole.segments; ++k) {
      samples += static_cast<std::uint64_t>(std::ceil(whole.length_m[k] / kCheckStepM)) + 1U;
    }
    subdivided += whole.terrain_evals > samples ? 1U : 0U;
    for (const std::uint64_t budget : budgets) {
      Check sliced;
      Session s;
      bool done = s.begin(w, r, l, opt, sliced);
      std::uint64_t steps = 0;
      while (!done) {
        const std::uint64_t before = s.work();
        done = s.step(budget);
        ASSERT_LE(s.work() - before, budget + 5U) << "trial " << trial << " budget " << budget;
        ASSERT_LT(++steps, 10'000'000U);
      }
      EXPECT_TRUE(s.step(budget));  // a finished session stays finished
      EXPECT_EQ(sliced.ok, verdict);
      expect_same(sliced, whole);
      if (budget == 1U && whole.terrain_evals > 10U) {
        EXPECT_GT(steps, whole.terrain_evals / 4U) << "the check was really sliced";
      }
    }
  }
  // The routes exercised both verdicts and the subdivision.
  EXPECT_GT(failing, 5U);
  EXPECT_LT(failing, 70U);
  EXPECT_GT(subdivided, 5U);
}

TEST(RouteCheckSession, InvalidRoutesAreDecidedAtBegin) {
  const DefaultWorld w = crowded_world();
  Route<kN> r;
  r.points[0] = Vec3(100, 100, 3000);
  r.count = 1;
  Check out;
  Session s;
  EXPECT_TRUE(s.begin(w, r, limits(), {}, out));
  EXPECT_FALSE(out.ok);
  EXPECT_EQ(out.violations, static_cast<std::uint32_t>(kViolationTooFewPoints));
  r.count = 2;
  r.points[1] = Vec3(std::nan(""), 0, 0);
  EXPECT_TRUE(s.begin(w, r, limits(), {}, out));
  EXPECT_EQ(out.violations, static_cast<std::uint32_t>(kViolationNotFinite));
  EXPECT_EQ(s.work(), 0U);
}
