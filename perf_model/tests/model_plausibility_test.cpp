// Issue 12, D6: implausible values are rejected, implausible model results
// are a named status, never "ok". The oracle for the top speed is the speed of
// sound a = sqrt(gamma R T) written out here, not the model's.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "perf_model/config.hpp"
#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"

namespace {

using perf_model::compute_limits;
using perf_model::CruiseSpeedPolicy;
using perf_model::FlightCondition;
using perf_model::FlightLimits;
using perf_model::LimitsStatus;
using perf_model::Profile;
using perf_model::ProfileStatus;
using perf_model::validate_profile;

Profile uav1() {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return uavcfg::load_profile(std::string(src != nullptr ? src : ".") + "/profiles/uav1.toml");
}

FlightCondition at(double h_m) {
  FlightCondition c = FlightCondition::unknown();
  c.altitude_m = h_m;
  c.isa_offset_k = 0.0;
  return c;
}

double half_mach_mps(double temperature_k) { return 0.5 * std::sqrt(1.4 * 287.05287 * temperature_k); }

// issue 12: cd0 = 1e-12 passed validation (range (0, 0.5]) and gave a top
// speed of 165 765 m/s with status ok.
TEST(Plausibility, DragAndOtherFieldsOutsidePhysicalRangesAreRejected) {
  struct Case {
    const char* what;
    void (*set)(Profile&);
    ProfileStatus want;
  };
  const Case cases[] = {
      {"cd0 1e-12", [](Profile& p) { p.airframe.cd0 = 1e-12; }, ProfileStatus::kBadCd0},
      {"cd0 0.004", [](Profile& p) { p.airframe.cd0 = 0.004; }, ProfileStatus::kBadCd0},
      {"cd0 0.3", [](Profile& p) { p.airframe.cd0 = 0.3; }, ProfileStatus::kBadCd0},
      {"k 1e-6", [](Profile& p) { p.airframe.k_induced = 1e-6; }, ProfileStatus::kBadInducedDrag},
      {"cl_max 0.4", [](Profile& p) { p.airframe.cl_max = 0.4; }, ProfileStatus::kBadClMax},
      {"power 1 W", [](Profile& p) { p.engine.power_sl_w = 1.0; }, ProfileStatus::kBadEnginePower},
      {"eta 0.99", [](Profile& p) { p.propeller.efficiency = 0.99; }, ProfileStatus::kBadPropellerEfficiency},
      {"eta 0.1", [](Profile& p) { p.propeller.efficiency = 0.1; }, ProfileStatus::kBadPropellerEfficiency},
      {"l_min 1e-4", [](Profile& p) { p.limits.min_segment_m = 1e-4; }, ProfileStatus::kBadMinSegment},
      {"l_min 2e5", [](Profile& p) { p.limits.min_segment_m = 2e5; }, ProfileStatus::kBadMinSegment},
  };
  for (const Case& c : cases) {
    Profile p = uav1();
    c.set(p);
    EXPECT_EQ(validate_profile(p), c.want) << c.what;
    FlightLimits L{};
    EXPECT_EQ(compute_limits(p, at(1000.0), L), LimitsStatus::kInvalidProfile) << c.what;
  }
  // The ends of the ranges are accepted (as far as the design point allows).
  Profile p = uav1();
  p.limits.min_segment_m = perf_model::kMinSegmentM;
  EXPECT_EQ(validate_profile(p), ProfileStatus::kOk);
  p.limits.min_segment_m = perf_model::kMaxSegmentM;
  EXPECT_EQ(validate_profile(p), ProfileStatus::kOk);
}

// Plausible fields, implausible aircraft: 4 MW on UAV1's 116 kg airframe.
TEST(Plausibility, DesignPointAboveHalfMachIsNamed) {
  Profile p = uav1();
  p.engine.power_sl_w = 4.0e6;
  p.cruise.policy = CruiseSpeedPolicy::kFixed;
  EXPECT_EQ(validate_profile(p), ProfileStatus::kDesignImplausible);
  FlightLimits L{};
  EXPECT_EQ(compute_limits(p, at(1000.0), L), LimitsStatus::kInvalidProfile);
  EXPECT_STRNE(perf_model::to_string(ProfileStatus::kDesignImplausible), "unknown profile status");
}

// A profile whose design point is just below Mach 0.5, flown with an engine
// measuring 25 % above the model (the largest health factor accepted): the
// top speed at that condition crosses Mach 0.5, and the result is
// kImplausible with most restrictive limits, not "ok".
TEST(Plausibility, ModelResultAboveHalfMachIsANamedStatusNotOk) {
  Profile p = uav1();
  p.cruise.policy = CruiseSpeedPolicy::kFixed;
  // Power so that v_max at the design point (1000 m ISA) is 0.48 Mach: the
  // model's own v_max, bisected over the engine power.
  const double a_half = half_mach_mps(288.15 - 0.0065 * 1000.0);
  double lo = 22e3;
  double hi = 2e6;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    p.engine.power_sl_w = mid;
    FlightLimits L{};
    (void)compute_limits(p, at(1000.0), L);
    if (validate_profile(p) == ProfileStatus::kOk && L.status != LimitsStatus::kImplausible &&
        L.v_max_mps < 0.96 * a_half) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  p.engine.power_sl_w = lo;
  ASSERT_EQ(validate_profile(p), ProfileStatus::kOk);
  FlightLimits nominal{};
  (void)compute_limits(p, at(1000.0), nominal);
  ASSERT_NE(nominal.status, LimitsStatus::kImplausible);
  EXPECT_NEAR(nominal.v_max_mps, 0.96 * a_half, 0.01 * a_half);

  FlightCondition strong = at(1000.0);
  strong.measured_power_w = 1.25 * nominal.model_power_w;
  FlightLimits L{};
  EXPECT_EQ(compute_limits(p, strong, L), LimitsStatus::kImplausible);
  EXPECT_GE(L.v_max_mps, a_half);  // why: the top speed it would have claimed
  EXPECT_EQ(L.theta_max_rad, 0.0);
  EXPECT_EQ(L.beta_max_rad, 0.0);
  EXPECT_EQ(L.range_m, 0.0);
  EXPECT_STREQ(perf_model::to_string(LimitsStatus::kImplausible), "implausible");
}

}  // namespace
