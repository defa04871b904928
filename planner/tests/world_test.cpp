// World model and limits preparation: terrain against the formula evaluated
// with libm, point classification, capacity and validation statuses, band
// lookup semantics.
#include <gtest/gtest.h>

#include <cmath>

#include "planner/limits.hpp"
#include "planner/world.hpp"
#include "test_support.hpp"

using namespace planner;

TEST(World, TerrainIsTheSumOfGaussianPeaks) {
  const auto w = ptest::seed_world();
  auto formula = [](double x, double y) {
    const double a = std::exp(-std::pow((x - 3000) / 1500, 2) - std::pow((y - 4000) / 1500, 2));
    const double b = std::exp(-std::pow((x - 5000) / 1200, 2) - std::pow((y - 4500) / 1200, 2));
    return 3000 * a + 3000 * b;
  };
  for (double x = 0; x <= 8000; x += 250) {
    for (double y = 0; y <= 8000; y += 250) {
      ASSERT_NEAR(w.terrain_m(x, y), formula(x, y), 1e-9) << x << "," << y;
    }
  }
  // At the first peak's centre its full height plus the second peak's tail.
  EXPECT_NEAR(w.terrain_m(3000, 4000), 3000.0 + 3000.0 * std::exp(-(4e6 + 2.5e5) / 1.44e6), 1e-9);
}

TEST(World, ClassifiesPoints) {
  auto w = ptest::seed_world();
  ASSERT_EQ(w.add_no_fly({1000, 7000, 500, 1500}), WorldStatus::kOk);
  EXPECT_EQ(w.classify(Vec3(2000, 1000, 500), 0.0), PointFault::kNone);
  EXPECT_EQ(w.classify(Vec3(-1, 1000, 500), 0.0), PointFault::kOutsideBox);
  EXPECT_EQ(w.classify(Vec3(2000, 1000, 3000.5), 0.0), PointFault::kOutsideBox);
  EXPECT_EQ(w.classify(Vec3(3000, 4000, 2500), 0.0), PointFault::kBelowClearance);  // inside the mountain
  const double t = w.terrain_m(2000, 1000);
  EXPECT_EQ(w.classify(Vec3(2000, 1000, t + 99.0), 0.0), PointFault::kBelowClearance);
  EXPECT_EQ(w.classify(Vec3(2000, 1000, t + 100.0), 0.0), PointFault::kNone);
  EXPECT_EQ(w.classify(Vec3(2000, 1000, t + 100.0), 0.5), PointFault::kBelowClearance);  // margin
  EXPECT_EQ(w.classify(Vec3(1000, 7000, 1400), 0.0), PointFault::kInNoFly);
  EXPECT_EQ(w.classify(Vec3(1000, 7000, 1600), 0.0), PointFault::kNone);  // above the zone's top
  EXPECT_EQ(w.classify(Vec3(1400, 7300, 1000), 0.0), PointFault::kInNoFly);  // exactly on the edge: inside
  EXPECT_EQ(w.classify(Vec3(1450, 7300, 1000), 0.0), PointFault::kNone);     // 540 m from the centre
  EXPECT_EQ(w.classify(Vec3(std::nan(""), 1, 1), 0.0), PointFault::kNotFinite);
}

TEST(World, CapacityAndValidation) {
  World<2, 1> w;
  EXPECT_EQ(w.set_box({0, 0, 0, 10, 0, 10}), WorldStatus::kInvalidBox);
  EXPECT_EQ(w.set_box({0, 10, 0, 10, 0, std::nan("")}), WorldStatus::kInvalidBox);
  EXPECT_EQ(w.set_box({0, 10, 0, 10, 0, 10}), WorldStatus::kOk);  // the smallest supported box
  EXPECT_EQ(w.set_clearance(-1.0), WorldStatus::kInvalidClearance);
  EXPECT_EQ(w.add_peak({0, 0, 0, 10}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({0, 0, 10, -1}), WorldStatus::kInvalidPeak);
  EXPECT_EQ(w.add_peak({0, 0, 10, 10}), WorldStatus::kOk);
  EXPECT_EQ(w.add_peak({1, 0, 10, 10}), WorldStatus::kOk);
  EXPECT_EQ(w.add_peak({2, 0, 10, 10}), WorldStatus::kCapacityExhausted);
  EXPECT_EQ(w.peaks().size(), 2U);
  EXPECT_EQ(w.add_no_fly({0, 0, 0, 10}), WorldStatus::kInvalidNoFly);
  EXPECT_EQ(w.add_no_fly({0, 0, 5, 10}), WorldStatus::kOk);
  EXPECT_EQ(w.add_no_fly({1, 0, 5, 10}), WorldStatus::kCapacityExhausted);
  EXPECT_TRUE(w.remove_no_fly(0));
  EXPECT_FALSE(w.remove_no_fly(0));
  EXPECT_EQ(w.validate(), WorldStatus::kOk);
}

TEST(Limits, ValidationStatuses) {
  PreparedLimits p;
  Limits l = ptest::uav1_limits();
  EXPECT_EQ(p.prepare(l), LimitsStatus::kOk);
  Limits bad = l;
  bad.theta_max_rad = det::kPi / 2.0;
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidClimb);
  bad = l;
  bad.theta_max_rad = -0.1;
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidClimb);
  bad = l;
  bad.beta_max_rad = 3.2;
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidTurn);
  bad = l;
  bad.min_segment_m = 0.0;
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidSegment);
  bad = l;
  bad.range_m = std::nan("");
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidRange);
  bad = l;
  bad.band_count = 2;
  bad.band_step_m = 0.0;
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidBands);
  bad.band_step_m = 500.0;
  bad.bands[0] = {0.3, 0.5};
  bad.bands[1] = {0.3, std::nan("")};
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidBands);
  bad.band_count = static_cast<std::uint8_t>(kMaxLimitBands + 1);
  EXPECT_EQ(p.prepare(bad), LimitsStatus::kInvalidBands);
}

TEST(Limits, BandsCoverHalfOpenIntervalsAndClampAtTheEnds) {
  Limits l = ptest::uav1_limits();
  l.band_count = 3;
  l.band_base_m = 0.0;
  l.band_step_m = 1000.0;
  l.bands[0] = {30 * ptest::kDeg, 60 * ptest::kDeg};
  l.bands[1] = {20 * ptest::kDeg, 45 * ptest::kDeg};
  l.bands[2] = {10 * ptest::kDeg, 30 * ptest::kDeg};
  PreparedLimits p;
  ASSERT_EQ(p.prepare(l), LimitsStatus::kOk);
  EXPECT_EQ(p.band_of(-50.0), 0U);
  EXPECT_EQ(p.band_of(999.9), 0U);
  EXPECT_EQ(p.band_of(1000.0), 1U);
  EXPECT_EQ(p.band_of(2000.0), 2U);
  EXPECT_EQ(p.band_of(9000.0), 2U);
  // Climb: the smallest theta over the bands a segment spans.
  EXPECT_NEAR(p.tan_climb(100.0, 200.0), std::tan(30 * ptest::kDeg), 1e-6);
  EXPECT_NEAR(p.tan_climb(100.0, 1500.0), std::tan(20 * ptest::kDeg), 1e-6);
  EXPECT_NEAR(p.tan_climb(2500.0, 100.0), std::tan(10 * ptest::kDeg), 1e-6);
  EXPECT_NEAR(p.cos_turn(1500.0), std::cos(45 * ptest::kDeg), 1e-6);
  // The safety margin makes the planner (slightly) stricter, never looser.
  EXPECT_LT(p.tan_climb(100.0, 200.0), std::tan(30 * ptest::kDeg));
  EXPECT_GT(p.cos_turn(100.0), std::cos(60 * ptest::kDeg));
  EXPECT_GT(p.min_segment_m(), 1200.0);
  EXPECT_LT(p.min_segment_m(), 1200.0 + 1e-3);
}
