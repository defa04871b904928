// Adversarial workloads (app_workload.hpp, "adversarial workloads"): the
// application in a world at full capacity, and one route-check step on the
// costliest route the default capacities allow. All state in function-local
// statics (no static constructors), no heap.
#include <array>

#include "app_run.hpp"
#include "app_workload.hpp"
#include "planner/route_checker.hpp"
#include "workload.hpp"

namespace {

using uavw::detail::AppRun;

constexpr std::uint64_t kCrowdedPlanStepNs = uavw::kPlanStepNs;  // 2nd cycle of the first plan

// The step of the adversarial check that is measured: the costliest of its
// ~120 steps (found by measuring every one with callgrind: the step that
// proves the clearance where the route grazes the highest terrain; the
// measure_check_steps mode of tests/timing/timing_probe.cpp repeats it).
constexpr std::uint64_t kWorstCheckStep = 0;

// The seed scenario's box and two peaks plus six smaller peaks and eight
// no-fly zones: the default capacities full, a route still there (8.9 km,
// 6 waypoints with Table 2's limits).
planner::DefaultWorld make_crowded_world() noexcept {
  planner::DefaultWorld w;
  (void)w.set_box({0.0, 8000.0, 0.0, 8000.0, 0.0, 3000.0});
  (void)w.set_clearance(100.0);
  constexpr std::array<planner::Peak, 8> peaks{{{3000.0, 4000.0, 3000.0, 1500.0},
                                                {5000.0, 4500.0, 3000.0, 1200.0},
                                                {1500.0, 3000.0, 700.0, 600.0},
                                                {6500.0, 2000.0, 800.0, 700.0},
                                                {3500.0, 1500.0, 500.0, 500.0},
                                                {6000.0, 6000.0, 600.0, 500.0},
                                                {1200.0, 6500.0, 900.0, 800.0},
                                                {7200.0, 4200.0, 500.0, 400.0}}};
  constexpr std::array<planner::NoFlyZone, 8> zones{{{2600.0, 2200.0, 300.0, 2000.0},
                                                     {4200.0, 1800.0, 250.0, 1500.0},
                                                     {5600.0, 3000.0, 300.0, 2500.0},
                                                     {6600.0, 5200.0, 250.0, 2000.0},
                                                     {4300.0, 6500.0, 350.0, 2500.0},
                                                     {2500.0, 5600.0, 300.0, 2500.0},
                                                     {7400.0, 6100.0, 200.0, 1500.0},
                                                     {1000.0, 1800.0, 250.0, 1500.0}}};
  for (const planner::Peak& p : peaks) {
    (void)w.add_peak(p);
  }
  for (const planner::NoFlyZone& z : zones) {
    (void)w.add_no_fly(z);
  }
  return w;
}

// The route check's world: 8 peaks (1.2-2.1 km high) and 8 no-fly zones in
// a 40 x 40 km box (the route transfer's range is +-50 km), for a route of
// the longest legs.
planner::DefaultWorld make_check_world() noexcept {
  planner::DefaultWorld w;
  (void)w.set_box({0.0, 40000.0, 0.0, 40000.0, 0.0, 4000.0});
  (void)w.set_clearance(100.0);
  constexpr std::array<planner::Peak, 8> peaks{{{8000.0, 9000.0, 1800.0, 3000.0},
                                                {15000.0, 16000.0, 2100.0, 2500.0},
                                                {22000.0, 12000.0, 1500.0, 3500.0},
                                                {27000.0, 25000.0, 2000.0, 3000.0},
                                                {12000.0, 28000.0, 1700.0, 2800.0},
                                                {33000.0, 33000.0, 1600.0, 2600.0},
                                                {20000.0, 21000.0, 1200.0, 4000.0},
                                                {30000.0, 8000.0, 1900.0, 3200.0}}};
  constexpr std::array<planner::NoFlyZone, 8> zones{{{6000.0, 16000.0, 1500.0, 3000.0},
                                                     {18000.0, 6000.0, 1200.0, 2500.0},
                                                     {25000.0, 18000.0, 1600.0, 3000.0},
                                                     {14000.0, 22000.0, 1000.0, 3500.0},
                                                     {32000.0, 20000.0, 1400.0, 2800.0},
                                                     {10000.0, 34000.0, 1300.0, 3000.0},
                                                     {24000.0, 32000.0, 1100.0, 2600.0},
                                                     {36000.0, 14000.0, 1500.0, 3200.0}}};
  for (const planner::Peak& p : peaks) {
    (void)w.add_peak(p);
  }
  for (const planner::NoFlyZone& z : zones) {
    (void)w.add_no_fly(z);
  }
  return w;
}

struct CrowdedRun {
  uavw::StepRecord plan{};
  uavw::StepRecord finish{};
  std::uint64_t finish_step_ns = 0;
};

CrowdedRun& crowded() noexcept {
  static CrowdedRun c;
  return c;
}

// The crowded scenario on the bus: start, heading towards the goal, goal.
void set_crowded_truth(AppRun& r) noexcept {
  r.peer.truth = uavw::PeerTruth{};
  r.peer.truth.goal_id = 2;  // the seed's start, heading and goal
}

int init_crowded(AppRun& r) noexcept {
  r.port.reset();
  r.peer.reset();
  set_crowded_truth(r);
  r.clock.set_ns(uavw::kAppStartNs);
  r.staged = false;
  r.recording = nullptr;
  std::array<hal::CanPort*, 1> ports{&r.port};
  return r.app.init(uavw::crowded_config(), ports, &r.log) == firmware::InitStatus::kOk ? 0 : 1;
}

// ---- the adversarial route check --------------------------------------------
using Checker = planner::RouteCheckSession<firmware::AppWorld, firmware::kMaxRouteWaypoints>;

struct CheckRun {
  firmware::AppRoute route{};
  planner::RouteCheck<firmware::kMaxRouteWaypoints> out{};
  Checker session{};
  planner::Limits limits{};
  uavw::CheckStepRecord record{};
};

CheckRun& check_run() noexcept {
  static CheckRun c;
  return c;
}

// 64 waypoints, 63 legs zig-zagging across the box (38 km each, the longest
// the box allows at this count), level at the highest terrain under the
// route (sampled every 50 m) + the clearance + 0.3 m: the clearance proof
// subdivides where the route grazes the terrain.
void build_check_route(CheckRun& c, const firmware::AppWorld& w) noexcept {
  firmware::AppRoute& r = c.route;
  r.count = firmware::kMaxRouteWaypoints;
  for (std::size_t i = 0; i < r.count; ++i) {
    const double x = (i % 2U == 0U) ? 1000.0 : 39000.0;
    const double y = 1000.0 + 600.0 * static_cast<double>(i);
    r.points[i] = planner::Vec3(x, y, 0.0);
  }
  double top = 0.0;
  for (std::size_t i = 0; i + 1 < r.count; ++i) {
    const planner::Vec3 a = r.points[i];
    const planner::Vec3 d = r.points[i + 1] - a;
    constexpr std::size_t kSamples = 770;  // 38 km / 50 m
    for (std::size_t k = 0; k <= kSamples; ++k) {
      const double t = static_cast<double>(k) / static_cast<double>(kSamples);
      const double h = w.terrain_m(a.x() + t * d.x(), a.y() + t * d.y());
      top = h > top ? h : top;
    }
  }
  for (std::size_t i = 0; i < r.count; ++i) {
    r.points[i].z() = top + w.clearance_m() + 0.3;
  }
  c.limits = planner::Limits{};
  c.limits.theta_max_rad = 0.4;
  c.limits.beta_max_rad = 1.5;  // turns are checked last: they do not shorten the clearance work
  c.limits.min_segment_m = 500.0;
  c.limits.range_m = 1e7;
}

}  // namespace

namespace uavw {

const firmware::AppConfig& crowded_config() noexcept {
  static const firmware::AppConfig cfg = [] {
    firmware::AppConfig c = app_config();
    c.world = make_crowded_world();
    c.has_default_goal = false;  // the goal comes from the bus
    return c;
  }();
  return cfg;
}

const StepRecord& crowded_plan_step() noexcept { return crowded().plan; }
const StepRecord& crowded_finish_step() noexcept { return crowded().finish; }
const CheckStepRecord& check_step() noexcept { return check_run().record; }

}  // namespace uavw

extern "C" int uavw_crowded_prepare(void) {
  AppRun& r = uavw::detail::run();
  CrowdedRun& c = crowded();
  c = CrowdedRun{};
  // A dry run finds the step that finishes the first plan (its last planner
  // slice, the whole check of its route, the activation, the transfer's first
  // frames); the run is a function of the code, so the measured run repeats
  // it exactly.
  if (init_crowded(r) != 0) {
    return 1;
  }
  constexpr std::uint64_t kMaxCycles = 400;  // 20 s of flight
  std::uint64_t plan_done_ns = 0;
  for (std::uint64_t i = 0; i < kMaxCycles && plan_done_ns == 0U; ++i) {
    const std::uint64_t now = r.clock.now_ns();
    uavw::detail::stage(r, nullptr);
    (void)r.app.step(now);
    uavw::detail::finish(r);
    if (r.app.counters().routes_activated > 0U) {
      plan_done_ns = now;
    }
  }
  if (plan_done_ns == 0U) {
    return 1;
  }
  c.finish_step_ns = plan_done_ns;
  if (init_crowded(r) != 0 || !uavw::detail::run_until(r, kCrowdedPlanStepNs)) {
    return 1;
  }
  uavw::detail::stage(r, &c.plan);
  return r.app.planning() ? 0 : 1;
}

extern "C" __attribute__((noinline)) void uavw_firmware_step_plan_crowded(void) {
  AppRun& r = uavw::detail::run();
  crowded().plan.result = r.app.step(r.clock.now_ns());
}

extern "C" int uavw_crowded_stage_finish(void) {
  AppRun& r = uavw::detail::run();
  CrowdedRun& c = crowded();
  if (r.staged) {
    uavw::detail::finish(r);
  }
  if (!uavw::detail::run_until(r, c.finish_step_ns)) {
    return 1;
  }
  uavw::detail::stage(r, &c.finish);
  return r.app.planning() ? 0 : 1;
}

extern "C" __attribute__((noinline)) void uavw_firmware_step_finish_crowded(void) {
  AppRun& r = uavw::detail::run();
  crowded().finish.result = r.app.step(r.clock.now_ns());
}

extern "C" int uavw_check_step_prepare_at(std::uint64_t step_index) {
  CheckRun& c = check_run();
  static const firmware::AppWorld w = make_check_world();
  build_check_route(c, w);
  c.record = uavw::CheckStepRecord{};
  c.record.waypoints = c.route.count;
  c.record.step_index = step_index;
  c.record.budget = firmware::AppConfig{}.check_evals_per_step;
  if (c.session.begin(w, c.route, c.limits, planner::CheckOptions{}, c.out)) {
    return 1;
  }
  for (std::uint64_t i = 0; i < step_index; ++i) {
    if (c.session.step(c.record.budget)) {
      return 1;  // the check ended before the step to measure
    }
  }
  c.record.work_before = c.session.work();
  return 0;
}

extern "C" int uavw_check_step_prepare(void) { return uavw_check_step_prepare_at(kWorstCheckStep); }

extern "C" __attribute__((noinline)) void uavw_check_step_worst(void) {
  CheckRun& c = check_run();
  c.record.done_after = c.session.step(c.record.budget);
}

extern "C" int uavw_check_step_finish(void) {
  CheckRun& c = check_run();
  c.record.work_after = c.session.work();
  // The check's total work is bounded (route_checker.hpp); so is this loop.
  for (std::uint32_t i = 0; i < 1'000'000U && !c.session.step(c.record.budget); ++i) {
  }
  c.record.total_work = c.session.work();
  c.record.verdict_ok = c.out.ok;
  c.record.violations = c.out.violations;
  return 0;
}
