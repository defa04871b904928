// Cost of perf_model::compute_limits (the firmware calls it every cycle,
// 20-50 Hz). Run from the repository root (or set UAV_SOURCE_DIR):
//   build/bin/bench_engine_limits
// Figures go into docs/performance-model.md.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"

namespace {

using namespace perf_model;

Profile load(const char* name) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return uavcfg::load_profile(std::string(src != nullptr ? src : ".") + "/profiles/" + name);
}

FlightCondition cruise_condition() {
  FlightCondition c = FlightCondition::unknown();
  c.static_pressure_pa = 84556.0;  // ~1500 m
  c.oat_k = 285.0;
  c.tas_mps = 48.0;
  c.mass_kg = 114.0;
  c.measured_power_w = 15500.0;
  return c;
}

void run(benchmark::State& state, const Profile& p) {
  FlightCondition c = cruise_condition();
  FlightLimits out{};
  for (auto _ : state) {
    c.oat_k += 1e-9;  // defeat any caching of identical inputs
    benchmark::DoNotOptimize(compute_limits(p, c, out));
    benchmark::DoNotOptimize(out.bands[0].theta_max_rad);
  }
  state.counters["points"] = static_cast<double>(out.work.point_evaluations);
  state.counters["root_steps"] = static_cast<double>(out.work.root_iterations);
}

// Shipped profile: 17 bands, fraction_of_vmax (one fixed-step Newton v_max solve per band edge).
void BM_ComputeLimits_Uav1(benchmark::State& state) { run(state, load("uav1.toml")); }
BENCHMARK(BM_ComputeLimits_Uav1);

// Fixed cruise speed: no per-band v_max solve.
void BM_ComputeLimits_Uav1_FixedPolicy(benchmark::State& state) {
  Profile p = load("uav1.toml");
  p.cruise.policy = CruiseSpeedPolicy::kFixed;
  run(state, p);
}
BENCHMARK(BM_ComputeLimits_Uav1_FixedPolicy);

// Worst case: the full band capacity (32 bands), fraction_of_vmax.
void BM_ComputeLimits_MaxBands(benchmark::State& state) {
  Profile p = load("uav2.toml");
  p.bands.count = static_cast<std::uint8_t>(kMaxAltitudeBands);
  p.bands.step_m = 150.0;
  run(state, p);
}
BENCHMARK(BM_ComputeLimits_MaxBands);

void BM_FallbackLimits(benchmark::State& state) {
  const Profile p = load("uav1.toml");
  FlightLimits out{};
  for (auto _ : state) {
    make_fallback_limits(p, out);
    benchmark::DoNotOptimize(out.bands[0].theta_max_rad);
  }
}
BENCHMARK(BM_FallbackLimits);

}  // namespace

BENCHMARK_MAIN();
