#pragma once
// The seed's UAV1 profile (docs/seed-scenario.md) as plain values, for the
// firmware unit tests that build an AppConfig by hand (no file, no loader).
#include "detmath/detmath.hpp"
#include "perf_model/profile.hpp"

namespace firmware_test {

inline void fill_seed_uav1_profile(perf_model::Profile& p) {
  constexpr double kDeg = detmath::kDegToRad;
  p.airframe = {86.0, 5.75, 0.033, 0.075, 1.4, 3.8};
  p.engine = {22000.0, 25.5, 0.394 / 3.6e6};
  p.propeller = {0.746971};
  p.fuel = {0.039926};
  p.cruise = {50.865853, perf_model::CruiseSpeedPolicy::kFractionOfVmax};
  p.climb = {perf_model::ClimbSpeedPolicy::kMinDrag, 0.0};
  p.design = {1000.0, 0.0};
  p.limits = {1200.0, 90.0 * kDeg};
  p.bands = {0.0, 250.0, 17};
  p.fallback = {5.0 * kDeg, 29.0 * kDeg, 2.5, 140000.0, 5400.0};
  p.model = {perf_model::LapseLaw::kCorrected, perf_model::LapseLaw::kCorrected};
}

}  // namespace firmware_test
