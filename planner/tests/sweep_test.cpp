// The seed scenario's figure, in-process: seeds 1..100 for UAV1 and UAV2.
// Every seed must give a route that passes the independent checker and costs
// <= 8453 m (1 % above the best known route, 8369.46 m), with a median of at
// most 8390 m; no route may beat the 8338.8 m lower bound (which would mean
// a broken cost or checker).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "test_support.hpp"

using namespace planner;

namespace {

void sweep(const Limits& limits, const char* name) {
  auto p = ptest::make_planner();
  const auto w = ptest::seed_world();
  const Query q = ptest::seed_query();
  const double threshold = 8453.0;
  int routes = 0;
  int within = 0;
  int checker_failures = 0;
  std::vector<double> costs;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    ASSERT_EQ(p->reset(w, ptest::config(seed)), PlanStatus::kNotStarted);
    const auto& r = p->plan(q, limits);
    if (r.status != PlanStatus::kOk) {
      continue;
    }
    ++routes;
    const auto verdict = ptest::checked_route(w, r, limits, q);
    if (!verdict) {
      ++checker_failures;
      ADD_FAILURE() << name << " seed " << seed << ": " << verdict.message();
    }
    EXPECT_GE(r.route.cost_m, ptest::kLowerBoundM) << name << " seed " << seed;
    costs.push_back(r.route.cost_m);
    within += r.route.cost_m <= threshold ? 1 : 0;
  }
  std::sort(costs.begin(), costs.end());
  std::printf("%s: %d/100 routes, %d within %.0f m, checker failures %d, cost min %.1f median %.1f max %.1f\n",
              name, routes, within, threshold, checker_failures, costs.empty() ? 0.0 : costs.front(),
              costs.empty() ? 0.0 : costs[costs.size() / 2], costs.empty() ? 0.0 : costs.back());
  EXPECT_EQ(checker_failures, 0);
  EXPECT_EQ(routes, 100);
  EXPECT_EQ(within, 100);
  ASSERT_FALSE(costs.empty());
  EXPECT_LE(costs[costs.size() / 2], 8390.0);
}

}  // namespace

TEST(Sweep, Uav1Seeds1To100) { sweep(ptest::uav1_limits(), "UAV1"); }
TEST(Sweep, Uav2Seeds1To100) { sweep(ptest::uav2_limits(), "UAV2"); }
