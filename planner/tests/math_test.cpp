// det:: functions against libm (an independent implementation): the
// planner's own exp/sin/cos/tan must be accurate to a few ulp, handle the
// special values, and be monotone where the function is (the clearance
// bounds rely on exp being monotone).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "planner/det_math.hpp"
#include "planner/sampler.hpp"

namespace det = planner::det;

namespace {
double ulp_error(double got, double want) {
  if (got == want) {
    return 0.0;
  }
  const double ulp = std::nextafter(std::fabs(want), INFINITY) - std::fabs(want);
  return std::fabs(got - want) / ulp;
}
}  // namespace

TEST(DetMath, ExpMatchesLibmWithinFourUlp) {
  planner::Xoshiro128pp rng(42);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = -745.0 + 1454.0 * rng.uniform();
    const double want = std::exp(x);
    if (want < std::numeric_limits<double>::min()) {
      continue;  // subnormal results are checked separately
    }
    worst = std::fmax(worst, ulp_error(det::exp(x), want));
  }
  EXPECT_LE(worst, 4.0);
  // The range the terrain uses: exponents in [-50, 0].
  for (int i = 0; i <= 100000; ++i) {
    const double x = -50.0 * i / 100000.0;
    ASSERT_LE(ulp_error(det::exp(x), std::exp(x)), 4.0) << x;
  }
}

TEST(DetMath, ExpSpecialValues) {
  EXPECT_EQ(det::exp(0.0), 1.0);
  EXPECT_EQ(det::exp(-0.0), 1.0);
  EXPECT_TRUE(std::isnan(det::exp(std::nan(""))));
  EXPECT_EQ(det::exp(710.0), INFINITY);
  EXPECT_EQ(det::exp(INFINITY), INFINITY);
  EXPECT_EQ(det::exp(-INFINITY), 0.0);
  EXPECT_EQ(det::exp(-800.0), 0.0);
  // Subnormal range: relative accuracy degrades with the format, absolute is tiny.
  for (double x = -744.0; x < -708.0; x += 0.37) {
    EXPECT_NEAR(det::exp(x), std::exp(x), 1e-320) << x;
    EXPECT_GT(det::exp(x), 0.0) << x;
  }
  EXPECT_NEAR(det::exp(1.0), 2.718281828459045, 1e-15);
}

TEST(DetMath, ExpIsMonotone) {
  double prev = det::exp(-60.0);
  for (int i = 1; i <= 600000; ++i) {
    const double x = -60.0 + 60.0 * i / 600000.0;
    const double v = det::exp(x);
    ASSERT_GE(v, prev) << x;
    prev = v;
  }
}

TEST(DetMath, TrigMatchesLibm) {
  planner::Xoshiro128pp rng(7);
  double worst_abs = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = -20.0 + 40.0 * rng.uniform();
    worst_abs = std::fmax(worst_abs, std::fabs(det::sin(x) - std::sin(x)));
    worst_abs = std::fmax(worst_abs, std::fabs(det::cos(x) - std::cos(x)));
  }
  EXPECT_LE(worst_abs, 4e-16);
  // Angles the limits use (0..180 deg): relative accuracy of cos and tan.
  for (int i = 1; i < 1800; ++i) {
    const double a = det::kPi * i / 1800.0;
    EXPECT_NEAR(det::cos(a), std::cos(a), 3e-16) << a;
    if (i < 900) {
      EXPECT_LE(ulp_error(det::tan(a / 2.0), std::tan(a / 2.0)), 4.0) << a;
    }
  }
  EXPECT_EQ(det::sin(0.0), 0.0);
  EXPECT_EQ(det::cos(0.0), 1.0);
  EXPECT_TRUE(std::isnan(det::sin(INFINITY)));
  EXPECT_TRUE(std::isnan(det::cos(std::nan(""))));
  // Large arguments stay accurate enough (range reduction in three parts).
  EXPECT_NEAR(det::sin(1000.0), std::sin(1000.0), 1e-12);
  EXPECT_NEAR(det::cos(123456.0), std::cos(123456.0), 1e-10);
}

TEST(DetMath, Atan2MatchesLibm) {
  planner::Xoshiro128pp rng(13);
  double worst_ulp = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double y = -1e3 + 2e3 * rng.uniform();
    const double x = -1e3 + 2e3 * rng.uniform();
    worst_ulp = std::fmax(worst_ulp, ulp_error(det::atan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst_ulp, 4.0);
  // Quadrants, axes and special values as libm defines them.
  for (const auto& [y, x] : {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}, std::pair{0.0, -1.0}, std::pair{-1.0, 0.0},
                             std::pair{1.0, 1.0}, std::pair{-1.0, -1.0}, std::pair{1e-300, 1.0},
                             std::pair{1.0, 1e-300}}) {
    EXPECT_NEAR(det::atan2(y, x), std::atan2(y, x), 1e-15) << y << " " << x;
  }
  EXPECT_EQ(det::atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(det::atan2(INFINITY, 1.0), det::kPi / 2.0, 1e-15);
  EXPECT_NEAR(det::atan2(1.0, -INFINITY), det::kPi, 1e-15);
  EXPECT_TRUE(std::isnan(det::atan2(std::nan(""), 1.0)));
}
