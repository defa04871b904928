// Planner benchmarks (docs/performance.md has the figures and how to rerun):
//   <build>/bin/bench_planner --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// Every case runs on the seed scenario (docs/seed-scenario.md):
//   FullPlan/300, /1000     reset + plan: sampling, grid, connection, start/goal
//                           connection, edge-state A*, refinement
//   FullPlanSeeds/300       the same, cycling seeds 1..100 (cost spread over roadmaps)
//   ReplanLimits/300        roadmap kept; every plan follows a limits change
//                           (UAV1 <-> UAV2 alternately): start/goal reconnection, A*
//                           with the clearance cache, refinement
//   ReplanStart/300         roadmap kept; a new start (in flight: position + heading)
//   RouteCheck              the independent checker on a refined route
//   Family/fNNN/S           one plan of family scenario fNNN (scenarios/family) with
//                           seed S, for S = 1..10 (--family-seeds N changes it); after
//                           the run, the median, p95, p99 and max over all family
//                           cases are printed ("family plan time"). Registered only when
//                           the scenario directory is found (UAV_SOURCE_DIR or the
//                           working directory).
// Counters: ops (work units), cost_m, bytes = sizeof(planner) (static memory).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "planner/config.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace {

using namespace planner;

constexpr double kDeg = det::kPi / 180.0;

DefaultWorld seed_world() {
  DefaultWorld w;
  (void)w.set_box({0, 8000, 0, 8000, 0, 3000});
  (void)w.set_clearance(100.0);
  (void)w.add_peak({3000, 4000, 3000, 1500});
  (void)w.add_peak({5000, 4500, 3000, 1200});
  return w;
}

Limits uav(int which) {
  Limits l;
  l.theta_max_rad = (which == 1 ? 26.87 : 35.24) * kDeg;
  l.beta_max_rad = (which == 1 ? 47.34 : 58.36) * kDeg;
  l.min_segment_m = 1200.0;
  l.range_m = which == 1 ? 285000.0 : 356000.0;
  return l;
}

Query seed_query() {
  Query q;
  q.start_m = Vec3(2000, 1000, 500);
  q.goal_m = Vec3(7000, 7000, 800);
  return q;
}

DefaultPlanner g_planner;  // static storage, as on the flight computer
LargePlanner g_large;

// One plan_once() per iteration (it returns the planner's result); records
// the last route's cost and work, and stops with `failure` on a failed plan.
template <class PlanOnce>
void run_plans(benchmark::State& state, const char* failure, PlanOnce plan_once) {
  double cost = 0.0;
  std::uint64_t ops = 0;
  for (auto _ : state) {
    const auto& r = plan_once();
    if (r.status != PlanStatus::kOk) {
      state.SkipWithError(failure);
      break;
    }
    cost = r.route.cost_m;
    ops = r.work.ops;
    benchmark::ClobberMemory();  // not DoNotOptimize(double): miscompiled with libbenchmark 1.7.1 + GCC 12 here
  }
  state.counters["cost_m"] = cost;
  state.counters["ops"] = static_cast<double>(ops);
}

template <class P>
void full_plan(benchmark::State& state, P& p, bool cycle_seeds) {
  const DefaultWorld w = seed_world();
  const Limits l = uav(1);
  const Query q = seed_query();
  PlannerConfig c;
  c.max_labels = static_cast<std::uint16_t>(state.range(0));
  std::uint64_t seed = 1;
  run_plans(state, "planning failed", [&]() -> const typename P::ResultType& {
    c.seed = seed;
    if (cycle_seeds) {
      seed = seed % 100 + 1;
    }
    (void)p.reset(w, c);
    return p.plan(q, l);
  });
  state.counters["bytes"] = static_cast<double>(sizeof(P));
}

void BM_FullPlan(benchmark::State& state) {
  if (state.range(0) <= static_cast<std::int64_t>(DefaultPlanner::kMaxLabels)) {
    full_plan(state, g_planner, false);
  } else {
    full_plan(state, g_large, false);
  }
}
BENCHMARK(BM_FullPlan)->Arg(kDefaultLabels)->Arg(12000)->Unit(benchmark::kMicrosecond);

void BM_FullPlanSeeds(benchmark::State& state) { full_plan(state, g_planner, true); }
BENCHMARK(BM_FullPlanSeeds)->Arg(kDefaultLabels)->Unit(benchmark::kMicrosecond);

// Resets the planner on the seed world with range(0) samples and plans once
// (query q, limits l); nullptr, with the benchmark marked failed, if that fails.
const DefaultPlanner::ResultType* first_plan(benchmark::State& state, const Query& q, const Limits& l) {
  PlannerConfig c;
  c.max_labels = static_cast<std::uint16_t>(state.range(0));
  (void)g_planner.reset(seed_world(), c);
  const auto& r = g_planner.plan(q, l);
  if (r.status != PlanStatus::kOk) {
    state.SkipWithError("first plan failed");
    return nullptr;
  }
  return &r;
}

// Replans on the kept roadmap, alternating between (q[0], l[0]) and (q[1], l[1]).
void replan_alternately(benchmark::State& state, const std::array<Query, 2>& q, const std::array<Limits, 2>& l) {
  std::size_t which = 0;
  run_plans(state, "replanning failed", [&]() -> const DefaultPlanner::ResultType& {
    const std::size_t i = which;
    which ^= 1U;
    return g_planner.plan(q[i], l[i]);
  });
}

void BM_ReplanLimits(benchmark::State& state) {
  const Query q = seed_query();
  if (first_plan(state, q, uav(1)) == nullptr) {
    return;
  }
  replan_alternately(state, {q, q}, {uav(2), uav(1)});  // UAV1 <-> UAV2: every plan follows a change
}
BENCHMARK(BM_ReplanLimits)->Arg(kDefaultLabels)->Unit(benchmark::kMicrosecond);

void BM_ReplanStart(benchmark::State& state) {
  const Limits l = uav(1);
  const DefaultPlanner::ResultType* first = first_plan(state, seed_query(), l);
  if (first == nullptr) {
    return;
  }
  // Two positions along the first segment, with its heading, alternately.
  const Vec3 a = first->route.points[0];
  const Vec3 b = first->route.points[1];
  const Vec3 dir = (b - a) / (b - a).norm();
  std::array<Query, 2> q = {seed_query(), seed_query()};
  for (std::size_t i = 0; i < q.size(); ++i) {
    q[i].start_m = a + dir * (400.0 + 400.0 * static_cast<double>(i));
    q[i].has_start_heading = true;
    q[i].start_heading_rad = std::atan2(dir.y(), dir.x());
  }
  replan_alternately(state, q, {l, l});
}
BENCHMARK(BM_ReplanStart)->Arg(kDefaultLabels)->Unit(benchmark::kMicrosecond);

void BM_RouteCheck(benchmark::State& state) {
  const DefaultWorld w = seed_world();
  (void)g_planner.reset(w, PlannerConfig{});
  const Limits l = uav(1);
  const DefaultRoute route = g_planner.plan(seed_query(), l).route;
  RouteCheck<kDefaultMaxWaypoints> chk{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(check_route(w, route, l, CheckOptions{}, chk));
  }
  state.counters["terrain_evals"] = static_cast<double>(chk.terrain_evals);
}
BENCHMARK(BM_RouteCheck)->Unit(benchmark::kMicrosecond);

// ---- the family ----------------------------------------------------------------
std::vector<std::unique_ptr<uavcfg::Scenario>> g_family;

void family_case(benchmark::State& state, const uavcfg::Scenario* s, std::uint64_t seed) {
  PlannerConfig c = s->config;
  c.seed = seed;
  std::uint64_t ops = 0;
  int status = 0;
  for (auto _ : state) {
    (void)g_planner.reset(s->world, c);
    const auto& r = g_planner.plan(s->query, s->limits);
    ops = r.work.ops;
    status = static_cast<int>(r.status);
    benchmark::ClobberMemory();
  }
  state.counters["ops"] = static_cast<double>(ops);
  state.counters["status"] = status;
}

std::string family_dir() {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  for (const std::string& base : {std::string(src != nullptr ? src : ""), std::string(".")}) {
    if (!base.empty() && std::filesystem::is_directory(base + "/scenarios/family")) {
      return base + "/scenarios/family";
    }
  }
  return "";
}

void register_family(int seeds) {
  const std::string dir = family_dir();
  if (dir.empty()) {
    return;
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".toml") {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    g_family.push_back(std::make_unique<uavcfg::Scenario>(uavcfg::load_scenario(f)));
    const uavcfg::Scenario* s = g_family.back().get();
    const std::string name = std::filesystem::path(f).stem().string();
    for (int seed = 1; seed <= seeds; ++seed) {
      benchmark::RegisterBenchmark(("Family/" + name + "/" + std::to_string(seed)).c_str(), family_case, s,
                                   static_cast<std::uint64_t>(seed))
          ->Iterations(3)
          ->Unit(benchmark::kMicrosecond);
    }
  }
}

// Console output as usual, plus the distribution over the family cases.
class FamilyReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_name.str().rfind("Family/", 0) == 0 && r.iterations > 0 && !r.error_occurred) {
        times_us_.push_back(r.GetAdjustedRealTime());
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    if (times_us_.empty()) {
      return;
    }
    std::sort(times_us_.begin(), times_us_.end());
    auto q = [&](double p) {
      const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(times_us_.size())));
      return times_us_[std::min(times_us_.size() - 1, k == 0 ? 0 : k - 1)];
    };
    std::printf("family plan time over %zu runs [us]: median %.1f  p95 %.1f  p99 %.1f  max %.1f\n", times_us_.size(),
                q(0.5), q(0.95), q(0.99), q(1.0));
  }

 private:
  std::vector<double> times_us_;
};

}  // namespace

int main(int argc, char** argv) {
  int seeds = 10;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--family-seeds=", 15) == 0) {
      seeds = std::atoi(argv[i] + 15);
    } else {
      rest.push_back(argv[i]);
    }
  }
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  register_family(seeds);
  FamilyReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
