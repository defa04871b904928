// Planner behaviour on the seed scenario and variations: results, statuses,
// determinism, time slicing, work budget, replanning and world updates.
// Every route is run through the independent checker (checked_route).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "test_support.hpp"

using namespace planner;
using ptest::checked_route;
using ptest::config;
using ptest::seed_query;
using ptest::seed_world;
using ptest::uav1_limits;
using ptest::uav2_limits;

namespace {

bool same_work(const WorkCounters& a, const WorkCounters& b) {
  return a.attempts == b.attempts && a.improvements == b.improvements && a.labels_pushed == b.labels_pushed && a.labels_improved == b.labels_improved &&
         a.labels_expanded == b.labels_expanded && a.labels_blocked == b.labels_blocked &&
         a.labels_evicted == b.labels_evicted && a.goal_links_tried == b.goal_links_tried &&
         a.goal_links_found == b.goal_links_found && a.segments_certified == b.segments_certified &&
         a.terrain_evals == b.terrain_evals && a.bound_evals == b.bound_evals &&
         a.refine_candidates == b.refine_candidates && a.refine_certified == b.refine_certified &&
         a.refine_accepted == b.refine_accepted && a.refine_removed == b.refine_removed && a.ops == b.ops;
}

// The seed mission planned by p under UAV 1's limits: status ok, and a route
// the independent checker certifies on w.
template <class P, class W>
::testing::AssertionResult plans_seed_mission(P& p, const W& w) {
  const auto& r = p.plan(seed_query(), uav1_limits());
  if (r.status != PlanStatus::kOk) {
    return ::testing::AssertionFailure() << "status " << to_string(r.status);
  }
  return checked_route(w, r, uav1_limits(), seed_query());
}

// Plans q under l after a fresh reset with each seed 1..seeds: every route
// is found and passes the independent checker; more(route, seed) adds the
// case's own expectations.
template <class More>
void plan_each_seed(DefaultPlanner& p, const DefaultWorld& w, const Query& q, const Limits& l, std::uint64_t seeds,
                    More&& more) {
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    ASSERT_EQ(p.reset(w, config(seed)), PlanStatus::kNotStarted);
    const auto& r = p.plan(q, l);
    ASSERT_EQ(r.status, PlanStatus::kOk) << seed;
    EXPECT_TRUE(checked_route(w, r, l, q)) << seed;
    more(r, seed);
  }
}
void plan_each_seed(DefaultPlanner& p, const DefaultWorld& w, const Query& q, const Limits& l, std::uint64_t seeds) {
  plan_each_seed(p, w, q, l, seeds, [](const auto&, std::uint64_t) {});
}

// No constructor runs at start-up for a planner with static storage.
constinit DefaultPlanner g_static_planner;

}  // namespace

TEST(Plan, SeedScenarioBothUavs) {
  auto p = ptest::make_planner();
  const auto w = seed_world();
  for (const Limits& l : {uav1_limits(), uav2_limits()}) {
    ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
    const auto& r = p->plan(seed_query(), l);
    ASSERT_EQ(r.status, PlanStatus::kOk);
    EXPECT_TRUE(checked_route(w, r, l, seed_query()));
    EXPECT_TRUE(r.refined);
    EXPECT_GE(r.route.cost_m, ptest::kLowerBoundM);
    EXPECT_LE(r.route.cost_m, ptest::kBestKnownM * 1.01);
    EXPECT_EQ(r.last_search, SearchOutcome::kFound);  // the first lattice holds a route
    // The first plan is cheap here, so at least one improvement round ran.
    EXPECT_GE(r.work.improvements, 1U);
    EXPECT_LE(r.work.improvements, PlannerConfig{}.improve_rounds);
    EXPECT_EQ(r.work.attempts, 1U + r.work.improvements);
    EXPECT_GT(r.work.labels_expanded, 0U);
    EXPECT_GT(r.work.goal_links_found, 0U);
    EXPECT_GT(r.work.segments_certified, 0U);
  }
}

TEST(Plan, ConstinitPlannerIsUsable) {
  const auto w = seed_world();
  ASSERT_EQ(g_static_planner.reset(w, config(3)), PlanStatus::kNotStarted);
  EXPECT_TRUE(plans_seed_mission(g_static_planner, w));
}

TEST(Plan, SameSeedGivesBitIdenticalRoutesAndWork) {
  auto a = ptest::make_planner();
  auto b = ptest::make_planner();
  const auto w = seed_world();
  for (std::uint64_t seed : {1ULL, 2ULL, 42ULL}) {
    ASSERT_EQ(a->reset(w, config(seed)), PlanStatus::kNotStarted);
    ASSERT_EQ(b->reset(w, config(seed)), PlanStatus::kNotStarted);
    const auto ra = a->plan(seed_query(), uav1_limits());
    const auto rb = b->plan(seed_query(), uav1_limits());
    ASSERT_EQ(ra.status, PlanStatus::kOk);
    EXPECT_TRUE(ptest::same_route(ra.route, rb.route)) << seed;
    EXPECT_TRUE(same_work(ra.work, rb.work)) << seed;
    // And again on the same object after a reset.
    ASSERT_EQ(a->reset(w, config(seed)), PlanStatus::kNotStarted);
    const auto& rc = a->plan(seed_query(), uav1_limits());
    EXPECT_TRUE(ptest::same_route(ra.route, rc.route)) << seed;
  }
  // Different seeds give different lattices and (here) different routes.
  ASSERT_EQ(a->reset(w, config(5)), PlanStatus::kNotStarted);
  const auto r5 = a->plan(seed_query(), uav1_limits());
  ASSERT_EQ(a->reset(w, config(6)), PlanStatus::kNotStarted);
  const auto r6 = a->plan(seed_query(), uav1_limits());
  EXPECT_FALSE(ptest::same_route(r5.route, r6.route));
}

TEST(Plan, TimeSlicedResultIsBitIdentical) {
  auto ref = ptest::make_planner();
  auto sliced = ptest::make_planner();
  const auto w = seed_world();
  ASSERT_EQ(ref->reset(w, config(9)), PlanStatus::kNotStarted);
  const auto whole = ref->plan(seed_query(), uav1_limits());
  ASSERT_EQ(whole.status, PlanStatus::kOk);
  for (std::uint64_t budget : {1ULL, 7ULL, 64ULL, 1000ULL, 12345ULL}) {
    ASSERT_EQ(sliced->reset(w, config(9)), PlanStatus::kNotStarted);
    ASSERT_EQ(sliced->begin(seed_query(), uav1_limits()), PlanStatus::kRunning);
    std::size_t steps = 0;
    StepStatus st = StepStatus::kRunning;
    while (st == StepStatus::kRunning && steps < 10000000) {
      st = sliced->step(budget);
      ++steps;
      if (st == StepStatus::kRunning) {
        ASSERT_EQ(sliced->result().status, PlanStatus::kRunning);
      }
    }
    const auto& r = sliced->result();
    ASSERT_EQ(r.status, PlanStatus::kOk) << budget;
    EXPECT_TRUE(ptest::same_route(whole.route, r.route)) << budget;
    EXPECT_TRUE(same_work(whole.work, r.work)) << budget;
    // Each step returns soon after its budget: no more steps than needed.
    EXPECT_GE(steps, whole.work.ops / (budget + 1000)) << budget;
    EXPECT_LE(steps, whole.work.ops / budget + 2) << budget;
  }
  // A replan (limits change) is sliceable too.
  ASSERT_EQ(sliced->begin(seed_query(), uav2_limits()), PlanStatus::kRunning);
  for (std::size_t i = 0; i < 1000000 && sliced->step(50) == StepStatus::kRunning; ++i) {
  }
  const auto sliced_replan = sliced->result();
  const auto& whole_replan = ref->plan(seed_query(), uav2_limits());
  EXPECT_TRUE(ptest::same_route(sliced_replan.route, whole_replan.route));
}

TEST(Plan, UnjitteredLattice) {
  // jitter = 0: the lattice's lengths are exactly len_short/len_long l_min.
  auto p = ptest::make_planner();
  const auto w = seed_world();
  PlannerConfig c = config(4);
  c.jitter = 0.0;
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  const auto& r = p->plan(seed_query(), uav1_limits());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(checked_route(w, r, uav1_limits(), seed_query()));
  EXPECT_LE(r.route.cost_m, ptest::kBestKnownM * 1.01);
}

TEST(Plan, InvalidStartAndGoal) {
  auto p = ptest::make_planner();
  auto w = seed_world();
  ASSERT_EQ(w.add_no_fly({7000, 3000, 400, 2000}), WorldStatus::kOk);
  ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
  struct Case {
    Vec3 start, goal;
    PlanStatus status;
    PointFault fault;
  };
  const Case cases[] = {
      {{-10, 1000, 500}, {7000, 7000, 800}, PlanStatus::kStartInvalid, PointFault::kOutsideBox},
      {{2000, 1000, 3100}, {7000, 7000, 800}, PlanStatus::kStartInvalid, PointFault::kOutsideBox},
      {{3000, 4000, 2000}, {7000, 7000, 800}, PlanStatus::kStartInvalid, PointFault::kBelowClearance},
      {{2000, 1000, std::nan("")}, {7000, 7000, 800}, PlanStatus::kStartInvalid, PointFault::kNotFinite},
      {{2000, 1000, 500}, {5000, 4500, 2900}, PlanStatus::kGoalInvalid, PointFault::kBelowClearance},  // in the mountain
      {{2000, 1000, 500}, {7000, 3000, 1500}, PlanStatus::kGoalInvalid, PointFault::kInNoFly},
      {{2000, 1000, 500}, {9000, 7000, 800}, PlanStatus::kGoalInvalid, PointFault::kOutsideBox},
  };
  for (const Case& c : cases) {
    Query q;
    q.start_m = c.start;
    q.goal_m = c.goal;
    const auto& r = p->plan(q, uav1_limits());
    EXPECT_EQ(r.status, c.status);
    EXPECT_EQ(c.status == PlanStatus::kStartInvalid ? r.start_fault : r.goal_fault, c.fault);
    EXPECT_TRUE(r.route.empty());
  }
  // A non-finite heading is an invalid start too.
  Query q = seed_query();
  q.has_start_heading = true;
  q.start_heading_rad = INFINITY;
  EXPECT_EQ(p->plan(q, uav1_limits()).status, PlanStatus::kStartInvalid);
  // The planner stays usable: a valid query still plans.
  EXPECT_TRUE(plans_seed_mission(*p, w));
}

TEST(Plan, GoalWalledOffByNoFlyZones) {
  auto w = seed_world();
  // Eight overlapping cylinders up to the box ceiling on a 1500 m ring
  // around the goal: no way in, over or between.
  const Vec3 goal(7000, 7000, 800);
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * det::kPi * k / 8.0;
    ASSERT_EQ(w.add_no_fly({goal.x() + 1500 * std::cos(a), goal.y() + 1500 * std::sin(a), 700, 3000}),
              WorldStatus::kOk);
  }
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
  Query q = seed_query();
  q.goal_m = goal;
  const auto& r = p->plan(q, uav1_limits());
  EXPECT_EQ(r.status, PlanStatus::kNoRoute);
  EXPECT_TRUE(r.route.empty());
  // Every attempt was used; the result says how far the last one got.
  EXPECT_EQ(r.work.attempts, PlannerConfig{}.attempts);
  EXPECT_GT(r.work.labels_expanded, 0U);
  EXPECT_TRUE(r.last_search == SearchOutcome::kExhausted || r.last_search == SearchOutcome::kCapacity);
  EXPECT_TRUE(r.last_search != SearchOutcome::kCapacity || r.work.labels_evicted > 0U);
}

TEST(Plan, CapacityExhausted) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  PlannerConfig over = config(1);
  over.max_labels = static_cast<std::uint16_t>(DefaultPlanner::kMaxLabels + 1);
  EXPECT_EQ(p->reset(w, over), PlanStatus::kCapacityExhausted);
  // A planner whose routes may hold only 2 waypoints: the straight line is
  // blocked by the mountain, every route needs more.
  auto small = std::make_unique<Planner<kDefaultLabels, 2, 8, 8>>();
  ASSERT_EQ(small->reset(w, config(1)), PlanStatus::kNotStarted);
  const auto& r = small->plan(seed_query(), uav1_limits());
  EXPECT_EQ(r.status, PlanStatus::kCapacityExhausted);
  EXPECT_TRUE(r.route.empty());
  // Few labels on a problem that needs many (a start heading away from the
  // goal, tight turns): the search fills its capacity, evicts, and ends
  // with a named status or a valid route, never a bad one.
  PlannerConfig tiny = config(1);
  tiny.max_labels = 64;
  tiny.escalate_after = 0;
  ASSERT_EQ(p->reset(w, tiny), PlanStatus::kNotStarted);
  Query q = seed_query();
  q.has_start_heading = true;
  q.start_heading_rad = det::kPi;
  Limits l = uav1_limits();
  l.beta_max_rad = 30.0 * ptest::kDeg;
  const auto& rt = p->plan(q, l);
  EXPECT_GT(rt.work.labels_evicted, 0U);
  if (rt.status == PlanStatus::kOk) {
    EXPECT_TRUE(checked_route(w, rt, l, q));
  } else {
    EXPECT_TRUE(rt.status == PlanStatus::kCapacityExhausted || rt.status == PlanStatus::kNoRoute)
        << to_string(rt.status);
    EXPECT_TRUE(rt.route.empty());
  }
  // World capacity: a ninth peak does not fit the default world.
  DefaultWorld full = w;
  for (int i = 0; i < 6; ++i) {
    ASSERT_EQ(full.add_peak({100.0 * i, 100, 10, 10}), WorldStatus::kOk);
  }
  EXPECT_EQ(full.add_peak({1, 1, 10, 10}), WorldStatus::kCapacityExhausted);
}

TEST(Plan, WorkBudgetExhausted) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  PlannerConfig c = config(2);
  c.improve_rounds = 0;
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  const auto full = p->plan(seed_query(), uav1_limits());
  ASSERT_EQ(full.status, PlanStatus::kOk);
  // Runs out during the search: no route.
  c.work_budget_ops = 1000;
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  const auto& early = p->plan(seed_query(), uav1_limits());
  EXPECT_EQ(early.status, PlanStatus::kWorkBudgetExhausted);
  EXPECT_TRUE(early.route.empty());
  EXPECT_GE(early.work.ops, 1000U);
  EXPECT_LT(early.work.ops, 1000U + 2000U);  // stops within one unit of work
  // Runs out during refinement: the route found so far is valid, not refined.
  c.work_budget_ops = full.work.ops - 200;
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  const auto& late = p->plan(seed_query(), uav1_limits());
  EXPECT_EQ(late.status, PlanStatus::kWorkBudgetExhausted);
  ASSERT_FALSE(late.route.empty());
  EXPECT_FALSE(late.refined);
  EXPECT_TRUE(checked_route(w, late, uav1_limits(), seed_query()));
  EXPECT_GE(late.route.cost_m, full.route.cost_m);
  // Runs out during an improvement round: the refined route of the first
  // round stands, and the plan is ok (improvement is optional).
  c.improve_rounds = 2;
  c.improve_budget_ops = 1000000;
  c.work_budget_ops = full.work.ops + 500;
  ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
  const auto& improving = p->plan(seed_query(), uav1_limits());
  EXPECT_EQ(improving.status, PlanStatus::kOk);
  EXPECT_TRUE(improving.refined);
  EXPECT_TRUE(ptest::same_route(improving.route, full.route));
  EXPECT_EQ(improving.work.improvements, 1U);
}

TEST(Plan, ImprovementRoundsOnlyShortenAndStayInTheirBudget) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    PlannerConfig c = config(seed);
    c.improve_rounds = 0;
    ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
    const auto one = p->plan(seed_query(), uav2_limits());
    ASSERT_EQ(one.status, PlanStatus::kOk);
    c.improve_rounds = 3;
    c.improve_budget_ops = 60000;
    ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
    const auto& more = p->plan(seed_query(), uav2_limits());
    ASSERT_EQ(more.status, PlanStatus::kOk);
    EXPECT_TRUE(checked_route(w, more, uav2_limits(), seed_query()));
    EXPECT_LE(more.route.cost_m, one.route.cost_m) << seed;
    EXPECT_LE(more.work.improvements, 3U);
    // A round starts only below the budget; each round is one more search.
    EXPECT_EQ(more.work.attempts, 1U + more.work.improvements);
  }
}

TEST(Plan, InvalidInputsAreNamed) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  DefaultWorld empty;  // zero box
  EXPECT_EQ(p->reset(empty, config(1)), PlanStatus::kInvalidWorld);
  EXPECT_EQ(p->result().world_status, WorldStatus::kInvalidBox);
  EXPECT_EQ(p->plan(seed_query(), uav1_limits()).status, PlanStatus::kInvalidConfig);
  PlannerConfig bad = config(1);
  bad.len_short = 0.5;  // segments shorter than l_min
  EXPECT_EQ(p->reset(w, bad), PlanStatus::kInvalidConfig);
  bad = config(1);
  bad.attempts = 0;
  EXPECT_EQ(p->reset(w, bad), PlanStatus::kInvalidConfig);
  ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
  Limits l = uav1_limits();
  l.beta_max_rad = -1.0;
  const auto& r = p->plan(seed_query(), l);
  EXPECT_EQ(r.status, PlanStatus::kInvalidLimits);
  EXPECT_EQ(r.limits_status, static_cast<std::uint8_t>(LimitsStatus::kInvalidTurn));
  // Every rejection was counted, by cause, and the counters survive reset().
  const PlannerFaults& f = p->faults();
  EXPECT_EQ(f.invalid_world, 1U);
  EXPECT_EQ(f.invalid_config, 3U);  // the plan without configuration, len_short 0.5, attempts 0
  EXPECT_EQ(f.invalid_limits, 1U);
  // A bad world update keeps the old world: planning still works.
  EXPECT_EQ(p->update_world(empty), PlanStatus::kInvalidWorld);
  EXPECT_EQ(p->faults().invalid_world, 2U);
  EXPECT_TRUE(plans_seed_mission(*p, w));
}

TEST(Plan, StartHeadingAwayFromTheGoalForcesATurningDetour) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
  const double free_cost = p->plan(seed_query(), uav1_limits()).route.cost_m;
  // Flying north-west while the goal lies north-east: the route must turn
  // round in steps of at most beta_max (from the heading at the start, and at
  // every waypoint), so it is clearly longer than the free route.
  Query q = seed_query();
  q.has_start_heading = true;
  q.start_heading_rad = 135.0 * ptest::kDeg;
  const auto& r = p->plan(q, uav1_limits());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(checked_route(w, r, uav1_limits(), q));
  EXPECT_GT(r.route.cost_m, free_cost + 500.0);
  // Due west, and into the nearby corner (225 deg, which the earlier
  // roadmap planner never solved): every seed finds a way round.
  for (const double heading_deg : {180.0, 225.0}) {
    q.start_heading_rad = heading_deg * ptest::kDeg;
    SCOPED_TRACE(heading_deg);
    plan_each_seed(*p, w, q, uav1_limits(), 6, [&](const auto& rw, std::uint64_t) {
      EXPECT_GT(rw.route.cost_m, free_cost + 500.0);
    });
  }
}

TEST(Plan, TightClimbLimitForcesALongerRoute) {
  // Goal 2300 m above the start and theta_max = 15 deg: any route is at least
  // 2300 / sin(15 deg) = 8887 m long (geometry, not the planner), longer than
  // the free optimum (8369 m): the route has to detour to gain height.
  const auto w = seed_world();
  auto p = ptest::make_planner();
  Limits l = uav1_limits();
  l.theta_max_rad = 15.0 * ptest::kDeg;
  Query q = seed_query();
  q.goal_m = Vec3(7000, 7000, 2800);
  const double bound = 2300.0 / std::sin(15.0 * ptest::kDeg);
  ASSERT_GT(bound, ptest::kBestKnownM);
  ASSERT_NEAR(bound, ptest::climb_lower_bound(q.start_m, q.goal_m, l.theta_max_rad), 1e-6);
  plan_each_seed(*p, w, q, l, 5, [&](const auto& r, std::uint64_t seed) {
    EXPECT_GE(r.route.cost_m, bound);
    // The route climbs at the limit nearly all the way: within 1 % of the
    // geometric bound (the earlier roadmap planner needed about 20 km).
    EXPECT_LE(r.route.cost_m, bound * 1.01) << seed;
  });
}

TEST(Plan, DescentLimitedFromAHighStart) {
  // 2900 m down to 300 m at 14 deg: at least 2600 sqrt(1 + 1/tan^2 14deg) =
  // 10 747 m, longer than the direct line; the route loses height on a
  // longer horizontal path.
  auto w = ptest::seed_world();
  auto p = ptest::make_planner();
  Limits l = uav1_limits();
  l.theta_max_rad = 14.0 * ptest::kDeg;
  Query q;
  q.start_m = Vec3(6500, 1500, 2900);
  q.goal_m = Vec3(1500, 6500, 300);
  const double bound = ptest::climb_lower_bound(q.start_m, q.goal_m, l.theta_max_rad);
  ASSERT_GT(bound, (q.goal_m - q.start_m).norm() * 1.3);
  plan_each_seed(*p, w, q, l, 5, [&](const auto& r, std::uint64_t seed) {
    EXPECT_GE(r.route.cost_m, bound);
    EXPECT_LE(r.route.cost_m, bound * 1.01) << seed;
  });
}

TEST(Plan, ShortSegmentsAndTightTurns) {
  // l_min 600 m and 30 deg of turn round the seed's mountains: every seed
  // finds a route within 1 % of the clearance-only lower bound.
  const auto w = seed_world();
  auto p = ptest::make_planner();
  Limits l = uav1_limits();
  l.min_segment_m = 600.0;
  l.beta_max_rad = 30.0 * ptest::kDeg;
  plan_each_seed(*p, w, seed_query(), l, 5, [](const auto& r, std::uint64_t seed) {
    EXPECT_LE(r.route.cost_m, ptest::kLowerBoundM * 1.01) << seed;
  });
}

TEST(Plan, TightTurnLimit) {
  // beta_max = 30 deg: the route bends round the mountain in smaller steps.
  const auto w = seed_world();
  auto p = ptest::make_planner();
  Limits l = uav1_limits();
  l.beta_max_rad = 30.0 * ptest::kDeg;
  plan_each_seed(*p, w, seed_query(), l, 6);
  // 20 deg (the earlier roadmap planner: 1 roadmap in 40): still found.
  l.beta_max_rad = 20.0 * ptest::kDeg;
  plan_each_seed(*p, w, seed_query(), l, 3);
}

TEST(Plan, ImpossibleLimitsGiveNoRouteNotABadRoute) {
  // One degree of turn: the mountain cannot be passed; the planner must say
  // so instead of returning a route that breaks a limit.
  const auto w = seed_world();
  auto p = ptest::make_planner();
  Limits l = uav1_limits();
  l.beta_max_rad = 1.0 * ptest::kDeg;
  ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
  EXPECT_EQ(p->plan(seed_query(), l).status, PlanStatus::kNoRoute);
  // Straight-line flight only (beta = 0, as perf_model reports without a
  // sustained turn): no route either.
  l.beta_max_rad = 0.0;
  EXPECT_EQ(p->plan(seed_query(), l).status, PlanStatus::kNoRoute);
}

TEST(Plan, AltitudeBandLimits) {
  // Climb and turn limits that shrink with altitude (as perf_model's
  // band table does): every segment and waypoint is checked in its band.
  const auto w = seed_world();
  Limits l = uav1_limits();
  l.band_count = 12;
  l.band_base_m = 0.0;
  l.band_step_m = 250.0;
  for (std::size_t i = 0; i < l.band_count; ++i) {
    l.bands[i].theta_max_rad = (26.87 - 1.5 * static_cast<double>(i)) * ptest::kDeg;
    l.bands[i].beta_max_rad = (47.34 - 2.0 * static_cast<double>(i)) * ptest::kDeg;
  }
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(1)), PlanStatus::kNotStarted);
  const auto& r = p->plan(seed_query(), l);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(checked_route(w, r, l, seed_query()));
}

TEST(Plan, ReplanAfterLimitsChangeMatchesFreshPlan) {
  // The lattice keeps nothing between plans: a replan with new limits is
  // exactly the plan a fresh planner makes with them.
  const auto w = seed_world();
  auto p = ptest::make_planner();
  auto fresh = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(11)), PlanStatus::kNotStarted);
  const auto first = p->plan(seed_query(), uav1_limits());
  ASSERT_EQ(first.status, PlanStatus::kOk);
  const auto re = p->plan(seed_query(), uav2_limits());
  ASSERT_EQ(re.status, PlanStatus::kOk);
  EXPECT_TRUE(checked_route(w, re, uav2_limits(), seed_query()));
  ASSERT_EQ(fresh->reset(w, config(11)), PlanStatus::kNotStarted);
  const auto& f = fresh->plan(seed_query(), uav2_limits());
  EXPECT_TRUE(ptest::same_route(f.route, re.route));
  EXPECT_TRUE(same_work(f.work, re.work));
}

TEST(Plan, ReplanFromANewStartInFlight) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(12)), PlanStatus::kNotStarted);
  const auto first = p->plan(seed_query(), uav1_limits());
  ASSERT_EQ(first.status, PlanStatus::kOk);
  // The aircraft flew 800 m along the first segment: new start, its heading.
  const Vec3 a = first.route.points[0];
  const Vec3 b = first.route.points[1];
  const Vec3 dir = (b - a) / (b - a).norm();
  Query q = seed_query();
  q.start_m = a + dir * 800.0;
  q.has_start_heading = true;
  q.start_heading_rad = std::atan2(dir.y(), dir.x());
  const auto& r = p->plan(q, uav1_limits());
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(checked_route(w, r, uav1_limits(), q));
  // Flying on along the old route is possible, so the new one is no longer
  // than the rest of the old one (plus what refinement may leave, 1 %).
  EXPECT_LE(r.route.cost_m, (first.route.cost_m - 800.0) * 1.01);
}

TEST(Plan, WorldUpdate) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(13)), PlanStatus::kNotStarted);
  const auto first = p->plan(seed_query(), uav1_limits());
  ASSERT_EQ(first.status, PlanStatus::kOk);
  // A no-fly zone on the middle of the route's first segment.
  const Vec3 mid = (first.route.points[0] + first.route.points[1]) * 0.5;
  DefaultWorld w2 = w;
  ASSERT_EQ(w2.add_no_fly({mid.x(), mid.y(), 400, 2500}), WorldStatus::kOk);
  ASSERT_EQ(p->update_world(w2), PlanStatus::kOk);
  ASSERT_TRUE(plans_seed_mission(*p, w2));
  // The old route breaks the new zone; the new one does not (checked above).
  {
    planner::RouteCheck<kDefaultMaxWaypoints> chk{};
    EXPECT_FALSE(planner::check_route(w2, first.route, uav1_limits(), planner::CheckOptions{}, chk));
    EXPECT_NE(chk.violations & kViolationNoFly, 0U);
  }
  // Taking the zone away again restores the first result exactly.
  ASSERT_EQ(p->update_world(w), PlanStatus::kOk);
  const auto& back = p->plan(seed_query(), uav1_limits());
  EXPECT_TRUE(ptest::same_route(back.route, first.route));
  // Changed terrain.
  DefaultWorld w3 = w;
  ASSERT_EQ(w3.add_peak({7000, 2000, 500, 600}), WorldStatus::kOk);
  ASSERT_EQ(p->update_world(w3), PlanStatus::kOk);
  EXPECT_TRUE(plans_seed_mission(*p, w3));
}

TEST(Plan, FewAndManyLabels) {
  const auto w = seed_world();
  auto small = ptest::make_planner();
  PlannerConfig c = config(1);
  c.max_labels = 200;
  ASSERT_EQ(small->reset(w, c), PlanStatus::kNotStarted);
  const auto& rs = small->plan(seed_query(), uav1_limits());
  if (rs.status == PlanStatus::kOk) {
    EXPECT_TRUE(checked_route(w, rs, uav1_limits(), seed_query()));
  } else {
    EXPECT_TRUE(rs.status == PlanStatus::kNoRoute || rs.status == PlanStatus::kCapacityExhausted);
  }
  auto large = std::make_unique<LargePlanner>();
  ASSERT_EQ(large->reset(w, config(1)), PlanStatus::kNotStarted);
  EXPECT_TRUE(plans_seed_mission(*large, w));
}

TEST(Plan, RefinementVariantsKeepEveryLimit) {
  // Without refinement the route is the lattice's own; each refinement
  // setting only ever shortens it and every route passes the checker.
  const auto w = seed_world();
  auto p = ptest::make_planner();
  for (std::uint64_t seed : {3ULL, 8ULL}) {
    // Without improvement rounds: every variant refines the same searched
    // route (with them, a variant's refinement work changes how many rounds
    // fit in the budget, so routes are not comparable).
    PlannerConfig base = config(seed);
    base.improve_rounds = 0;
    PlannerConfig raw = base;
    raw.refine = false;
    ASSERT_EQ(p->reset(w, raw), PlanStatus::kNotStarted);
    const auto r0 = p->plan(seed_query(), uav1_limits());
    ASSERT_EQ(r0.status, PlanStatus::kOk);
    EXPECT_TRUE(checked_route(w, r0, uav1_limits(), seed_query()));
    EXPECT_EQ(r0.work.refine_candidates, 0U);
    ASSERT_EQ(p->reset(w, base), PlanStatus::kNotStarted);
    const auto ref = p->plan(seed_query(), uav1_limits());
    ASSERT_EQ(ref.status, PlanStatus::kOk);
    EXPECT_LT(ref.route.cost_m, r0.route.cost_m);
    for (std::uint8_t dirs : {std::uint8_t{0}, std::uint8_t{6}, std::uint8_t{14}, std::uint8_t{26}}) {
      for (std::uint8_t rounds : {std::uint8_t{0}, std::uint8_t{3}}) {
        PlannerConfig c = base;
        c.refine_directions = dirs;
        c.refine_insert_rounds = rounds;
        ASSERT_EQ(p->reset(w, c), PlanStatus::kNotStarted);
        const auto& r = p->plan(seed_query(), uav1_limits());
        ASSERT_EQ(r.status, PlanStatus::kOk);
        EXPECT_TRUE(checked_route(w, r, uav1_limits(), seed_query())) << int(dirs) << " " << int(rounds);
        EXPECT_LE(r.route.cost_m, r0.route.cost_m);
        if (dirs == 26 && rounds == 3) {
          // Perturbation rounds keep the best route: never worse than without.
          EXPECT_LE(r.route.cost_m, ref.route.cost_m);
        }
      }
    }
  }
}

TEST(Plan, RangeLimit) {
  const auto w = seed_world();
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(w, config(2)), PlanStatus::kNotStarted);
  // Shorter than the straight line start -> goal: impossible.
  Limits l = uav1_limits();
  l.range_m = 7800.0;
  EXPECT_EQ(p->plan(seed_query(), l).status, PlanStatus::kNoRoute);
  // Just above what the refined route needs: found, and within range.
  l.range_m = 9000.0;
  const auto& r = p->plan(seed_query(), l);
  ASSERT_EQ(r.status, PlanStatus::kOk);
  EXPECT_TRUE(checked_route(w, r, l, seed_query()));
  EXPECT_LE(r.route.cost_m, 9000.0);
}
