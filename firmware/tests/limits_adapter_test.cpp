// firmware::to_planner_limits (the App's FlightLimits -> planner::Limits
// adapter) against the mapping written out a second time in the tests'
// expectations (support/expect.hpp, expected_planner_limits), over model
// results of the shipped profiles (climb- and turn-limited, no sustained
// turn high up, weak engine, the fallback table) and hand-made edge cases.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "perf_model/performance_model.hpp"
#include "expect.hpp"
#include "firmware/limits_adapter.hpp"
#include "uavcfg/profile_loader.hpp"

namespace {

std::string profile_path(const std::string& name) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/profiles/" + name;
}

void expect_same(const planner::Limits& a, const planner::Limits& b, const std::string& where) {
  EXPECT_EQ(a.theta_max_rad, b.theta_max_rad) << where;
  EXPECT_EQ(a.beta_max_rad, b.beta_max_rad) << where;
  EXPECT_EQ(a.min_segment_m, b.min_segment_m) << where;
  EXPECT_EQ(a.range_m, b.range_m) << where;
  EXPECT_EQ(a.band_count, b.band_count) << where;
  EXPECT_EQ(a.band_base_m, b.band_base_m) << where;
  EXPECT_EQ(a.band_step_m, b.band_step_m) << where;
  for (std::size_t i = 0; i < a.bands.size(); ++i) {
    EXPECT_EQ(a.bands[i].theta_max_rad, b.bands[i].theta_max_rad) << where << " band " << i;
    EXPECT_EQ(a.bands[i].beta_max_rad, b.bands[i].beta_max_rad) << where << " band " << i;
  }
}

planner::Limits app_adapter(const perf_model::FlightLimits& fl, double shift_m) {
  planner::Limits l{};
  (void)firmware::to_planner_limits(fl, l, shift_m);
  return l;
}

}  // namespace

TEST(LimitsAdapter, AppAdapterMatchesTheDocumentedMappingOnModelResults) {
  int compared = 0;
  int without_turn_band = 0;
  for (const char* name : {"uav1.toml", "uav2.toml", "uav1-fitc.toml"}) {
    const perf_model::Profile p = uavcfg::load_profile(profile_path(name));
    for (double h : {0.0, 1000.0, 3000.0}) {
      for (double dt : {0.0, 20.0}) {
        for (double health : {1.0, 0.7, 0.35, 0.08}) {
          perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
          c.altitude_m = h;
          c.isa_offset_k = dt;
          perf_model::FlightLimits nominal{};
          (void)perf_model::compute_limits(p, c, nominal);
          c.measured_power_w = health * nominal.model_power_w;
          perf_model::FlightLimits fl{};
          (void)perf_model::compute_limits(p, c, fl);
          for (std::uint8_t i = 0; i < fl.band_count; ++i) {
            without_turn_band += fl.bands[i].sustained_turn ? 0 : 1;
          }
          for (double shift : {0.0, 250.0}) {
            const std::string where = std::string(name) + " h=" + std::to_string(h) + " dt=" + std::to_string(dt) +
                                      " health=" + std::to_string(health) + " shift=" + std::to_string(shift);
            expect_same(app_adapter(fl, shift), fwtest::expected_planner_limits(fl, shift), where);
            ++compared;
          }
        }
      }
    }
    perf_model::FlightLimits fb{};
    perf_model::make_fallback_limits(p, fb);
    expect_same(app_adapter(fb, 0.0), fwtest::expected_planner_limits(fb, 0.0), std::string(name) + " fallback");
  }
  EXPECT_EQ(compared, 3 * 3 * 2 * 4 * 2);
  EXPECT_GT(without_turn_band, 0) << "the grid must reach bands without a sustained turn";
}

TEST(LimitsAdapter, NoSustainedTurnMeansStraightFlightAndUnusableLeavesNothing) {
  const perf_model::Profile p = uavcfg::load_profile(profile_path("uav1.toml"));
  perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
  c.altitude_m = 1000.0;
  perf_model::FlightLimits fl{};
  ASSERT_EQ(perf_model::compute_limits(p, c, fl), perf_model::LimitsStatus::kOk);
  ASSERT_GE(fl.band_count, 2U);
  fl.sustained_turn = false;
  fl.bands[1].sustained_turn = false;
  const planner::Limits want = fwtest::expected_planner_limits(fl, 0.0);
  EXPECT_EQ(want.beta_max_rad, 0.0);
  EXPECT_EQ(want.bands[1].beta_max_rad, 0.0);
  EXPECT_GT(want.bands[0].beta_max_rad, 0.0);
  expect_same(app_adapter(fl, 0.0), want, "no sustained turn");

  fl.status = perf_model::LimitsStatus::kImplausible;
  expect_same(app_adapter(fl, 0.0), planner::Limits{}, "implausible, App");
  expect_same(fwtest::expected_planner_limits(fl, 0.0), planner::Limits{}, "implausible, expectation");
}
