// The planner never touches the heap: not while building the roadmap and
// planning, not when replanning after a limits, start or world change, not
// when time-sliced, and neither does the route checker. Negative controls in
// the same binary prove that the probe counts.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "alloc_probe.hpp"
#include "test_support.hpp"

using namespace planner;

TEST(PlannerAlloc, NegativeControlVector) {
  alloc_probe::Scope scope;
  std::vector<int> v(100, 3);
  EXPECT_GE(scope.counts().news, 1U);
  EXPECT_EQ(v.size(), 100U);
}

// The probe claims to observe the malloc family (plain build: replaced libc
// entry points; ASan: the sanitizer's hooks); a direct malloc/free pair must
// show up as such, not only as some allocator activity.
TEST(PlannerAlloc, NegativeControlMalloc) {
  ASSERT_TRUE(alloc_probe::observes_malloc());
  alloc_probe::Scope scope;
  void* volatile p = std::malloc(64);
  std::free(p);
  const alloc_probe::Counts c = scope.counts();
  EXPECT_GE(c.mallocs, 1U);
  EXPECT_GE(c.frees, 1U);
  EXPECT_GE(c.bytes, 64U);
}

TEST(PlannerAlloc, PlanReplanAndCheckAllocateNothing) {
  auto p = ptest::make_planner();  // heap here is the test's, before the probe
  const auto w = ptest::seed_world();
  DefaultWorld w_zone = w;
  ASSERT_EQ(w_zone.add_no_fly({4000, 2000, 300, 2000}), WorldStatus::kOk);
  const Limits l1 = ptest::uav1_limits();
  const Limits l2 = ptest::uav2_limits();
  Query moved = ptest::seed_query();
  moved.start_m = Vec3(2500, 1300, 600);
  moved.has_start_heading = true;
  moved.start_heading_rad = 0.6;
  RouteCheck<kDefaultMaxWaypoints> chk{};
  double sink = 0.0;
  std::uint64_t plans_ok = 0;
  {
    alloc_probe::Scope scope;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      if (p->reset(w, ptest::config(seed)) != PlanStatus::kNotStarted) {
        break;
      }
      const auto& full = p->plan(ptest::seed_query(), l1);  // roadmap build + plan
      plans_ok += full.status == PlanStatus::kOk ? 1U : 0U;
      check_route(w, full.route, l1, CheckOptions{}, chk);
      sink += chk.total_m;
      const auto& re = p->plan(ptest::seed_query(), l2);  // limits change
      plans_ok += re.status == PlanStatus::kOk ? 1U : 0U;
      const auto& rs = p->plan(moved, l1);  // start change
      plans_ok += rs.status == PlanStatus::kOk ? 1U : 0U;
      (void)p->update_world(w_zone);  // world change
      const auto& rw = p->plan(ptest::seed_query(), l1);
      plans_ok += rw.status == PlanStatus::kOk ? 1U : 0U;
      (void)p->update_world(w);
      // Time-sliced.
      (void)p->begin(ptest::seed_query(), l2);
      for (int i = 0; i < 100000 && p->step(500) == StepStatus::kRunning; ++i) {
      }
      plans_ok += p->result().status == PlanStatus::kOk ? 1U : 0U;
      sink += p->result().route.cost_m;
    }
    EXPECT_EQ(scope.counts().total(), 0U) << "news " << scope.counts().news << " mallocs " << scope.counts().mallocs;
  }
  EXPECT_EQ(plans_ok, 15U);
  EXPECT_GT(sink, 0.0);
}
