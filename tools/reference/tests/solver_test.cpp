// The reference solver on the shipped scenarios and on small worlds whose
// answer is known: every route it reports is accepted by the project's route
// checker (run here, independently of the solver's own final check), costs
// respect the lower bound, no-route cases are reported as such.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "reference/scenario.hpp"
#include "reference/solver.hpp"
#include "test_util.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace {

using uavref::Effort;
using uavref::SolveResult;

SolveResult solve_file(const std::string& path, Effort effort, uavcfg::Scenario* scenario_out = nullptr) {
  const uavcfg::Scenario s = uavcfg::load_scenario(path);
  if (scenario_out != nullptr) {
    *scenario_out = s;
  }
  uavref::SolveOptions opt;
  opt.effort = effort;
  return uavref::solve(uavref::problem_from_scenario(s), opt);
}

void expect_valid_route(const uavcfg::Scenario& s, const SolveResult& r) {
  ASSERT_EQ(r.status, "route") << s.path << ": " << r.reason;
  std::string why;
  EXPECT_TRUE(reftest::project_checker_accepts(s, r.route, why)) << s.path << ": " << why;
  EXPECT_NEAR(r.cost_m, uavref::route_length(r.route), 1e-6);
  EXPECT_GE(r.cost_m, r.lower_bound.value_m - 1e-6) << s.path;
}

// The scenario file solved at quick effort; its route must be valid.
SolveResult quick_route(const std::string& path) {
  uavcfg::Scenario s;
  SolveResult r = solve_file(path, Effort::kQuick, &s);
  expect_valid_route(s, r);
  return r;
}

}  // namespace

TEST(ReferenceSolver, SeedScenarioQuickEffortIsWithinOnePercentOfTheBestKnownRoute) {
  const SolveResult r = quick_route("scenarios/paper-uav1.toml");
  EXPECT_LE(r.cost_m, 1.01 * reftest::kSeedBestKnownM);
  // No route can beat the lower bound, and the bound is below the best known route.
  EXPECT_LE(r.lower_bound.value_m, reftest::kSeedBestKnownM);
  EXPECT_GT(r.lower_bound.value_m, r.lower_bound.climb_m);  // the relaxation adds the terrain
}

TEST(ReferenceSolver, EveryReportedRouteOnTheShippedScenariosPassesTheChecker) {
  // Fixed limits, no-fly zones with a start heading, an altitude-band table,
  // a high start.
  for (const char* f : {"scenarios/paper-uav2.toml", "scenarios/paper-nofly.toml", "scenarios/paper-uav1-profile.toml",
                        "scenarios/paper-uav1-high-start.toml"}) {
    (void)quick_route(f);
  }
}

TEST(ReferenceSolver, WalledInGoalHasNoRouteAndTheRelaxationProvesIt) {
  const SolveResult r = solve_file("scenarios/goal-walled.toml", Effort::kQuick);
  EXPECT_EQ(r.status, "none");
  EXPECT_TRUE(r.route.empty());
  EXPECT_TRUE(r.lower_bound.infeasible);
  EXPECT_TRUE(std::isinf(r.lower_bound.value_m));
}

TEST(ReferenceSolver, StartHeadingIntoTheWallIsProvenInfeasible) {
  // 200 m from the east wall, heading east, l_min 1000 m, turns of 30 deg:
  // every first segment leaves the box.
  const std::string f = reftest::temp_file(
      "wall.toml", reftest::scenario_text("[7800, 4000, 500]", "[1000, 1000, 500]", 20.0, 30.0, 1000.0,
                                          "start_heading_deg = 0\n"));
  const SolveResult r = solve_file(f, Effort::kQuick);
  EXPECT_EQ(r.status, "none");
  EXPECT_TRUE(r.lower_bound.infeasible);
}

TEST(ReferenceSolver, FlatWorldStraightLineIsTheRoute) {
  const std::string f = reftest::temp_file(
      "flat.toml", reftest::scenario_text("[1000, 1000, 500]", "[6000, 7000, 900]", 20.0, 40.0, 1000.0));
  const SolveResult r = quick_route(f);
  EXPECT_EQ(r.route.size(), 2U);
  EXPECT_NEAR(r.cost_m, std::sqrt(5000.0 * 5000.0 + 6000.0 * 6000.0 + 400.0 * 400.0), 1e-6);
  EXPECT_NEAR(r.lower_bound.value_m, r.cost_m, 1e-6);
}

TEST(ReferenceSolver, ClimbLimitedFlatWorldComesCloseToTheClimbBound) {
  // 1600 m up at 12 deg needs 7527 m of horizontal path; the straight line has
  // 5657 m: the route must detour, and the best routes climb at 12 deg all along
  // (length 1600 / sin 12 deg = 7695.5 m).
  const std::string f = reftest::temp_file(
      "climb.toml", reftest::scenario_text("[1000, 1000, 200]", "[5000, 5000, 1800]", 12.0, 45.0, 800.0));
  const SolveResult r = quick_route(f);
  const double bound = 1600.0 / std::sin(12.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(r.lower_bound.value_m, bound, 1e-6);
  EXPECT_LE(r.cost_m, 1.01 * bound);
}

TEST(ReferenceSolver, ResultsAreDeterministic) {
  // Search, refinement and polish all contribute (the climb-limited world needs a detour).
  const std::string f = reftest::temp_file(
      "climb2.toml", reftest::scenario_text("[1000, 1000, 200]", "[5000, 5000, 1800]", 12.0, 45.0, 800.0));
  const SolveResult a = solve_file(f, Effort::kQuick);
  const SolveResult b = solve_file(f, Effort::kQuick);
  ASSERT_EQ(a.status, "route");
  ASSERT_EQ(a.route.size(), b.route.size());
  for (std::size_t i = 0; i < a.route.size(); ++i) {
    EXPECT_EQ(a.route[i], b.route[i]);
  }
  EXPECT_EQ(a.expansions, b.expansions);
  EXPECT_EQ(a.refine_moves, b.refine_moves);
  EXPECT_EQ(a.lower_bound.value_m, b.lower_bound.value_m);
}
