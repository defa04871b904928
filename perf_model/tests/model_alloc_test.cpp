// compute_limits and make_fallback_limits never touch the heap (first call
// and steady state, normal, degraded and invalid paths), with negative
// controls in the same binary so a probe that stopped counting fails here.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "alloc_probe.hpp"
#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"

using namespace perf_model;

namespace {
Profile load(const char* name) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return uavcfg::load_profile(std::string(src != nullptr ? src : ".") + "/profiles/" + name);
}
}  // namespace

TEST(ModelAlloc, NegativeControlVectorIsCounted) {
  alloc_probe::Scope scope;
  std::vector<double> v(64, 1.0);
  EXPECT_GE(scope.counts().total(), 1U);
  EXPECT_EQ(v.size(), 64U);
}

TEST(ModelAlloc, NegativeControlMallocIsCounted) {
  alloc_probe::Scope scope;
  void* volatile p = std::malloc(32);
  std::free(p);
  EXPECT_GE(scope.counts().total(), 2U);
}

TEST(ModelAlloc, ComputeLimitsDoesNotAllocate) {
  const Profile profiles[] = {load("uav1.toml"), load("uav2-fitc.toml")};  // loaded before the probe is armed
  Profile bad = profiles[0];
  bad.airframe.cd0 = -1.0;
  FlightLimits out{};
  double sink = 0.0;
  alloc_probe::Scope scope;
  for (const Profile& p : profiles) {
    for (int cycle = 0; cycle < 50; ++cycle) {  // first call and steady state
      FlightCondition c = FlightCondition::unknown();
      c.static_pressure_pa = 90000.0 - 500.0 * cycle;
      c.oat_k = 280.0 + 0.2 * cycle;
      c.tas_mps = 30.0 + cycle;
      c.measured_power_w = 15000.0;
      compute_limits(p, c, out);
      sink += out.theta_max_rad + out.bands[3].beta_max_rad;
    }
    FlightCondition dead = FlightCondition::unknown();
    dead.altitude_m = 3000.0;
    dead.measured_power_w = 0.0;
    compute_limits(p, dead, out);  // no climb
    FlightCondition invalid = FlightCondition::unknown();
    compute_limits(p, invalid, out);  // no altitude source -> fallback content
    make_fallback_limits(p, out);
    sink += out.theta_max_rad;
  }
  compute_limits(bad, FlightCondition::unknown(), out);  // invalid profile
  make_fallback_limits(bad, out);
  (void)validate_profile(profiles[1]);
  (void)to_string(out.status);
  const alloc_probe::Counts counts = scope.counts();
  EXPECT_EQ(counts.total(), 0U) << "news " << counts.news << " mallocs " << counts.mallocs;
  EXPECT_GT(sink, 0.0);
}
