// detmath against glibc libm (an independent implementation) over each
// function's domain: a few ulp (or a stated absolute bound where the result
// is tiny or the argument large), exact special values, the exp cutoffs of a
// correctly rounded exp, monotone exp (the clearance bounds rely on it), and
// finite(), the constants and band_index() against <cmath> and <numbers>.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <utility>

#include "detmath/detmath.hpp"

namespace dm = detmath;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kNaN = std::nan("");

// Error of `got` in units of the last place of `want` (finite, nonzero want).
double ulp_error(double got, double want) {
  if (got == want) {
    return 0.0;
  }
  const double ulp = std::nextafter(std::fabs(want), kInf) - std::fabs(want);
  return std::fabs(got - want) / ulp;
}

// Distance in representable doubles between two finite doubles of equal sign.
std::int64_t ulp_distance(double a, double b) {
  std::int64_t ia = 0;
  std::int64_t ib = 0;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}

// Deterministic sweep of n + 1 points over [lo, hi].
template <typename F>
void sweep(double lo, double hi, int n, F&& check) {
  for (int i = 0; i <= n; ++i) {
    check(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n));
  }
}

// Largest error(draw) over n calls, where draw() is the next of a fixed
// sequence of uniform doubles from [lo, hi] (seeded: the same every run).
template <typename E>
double worst_over_random(std::uint64_t seed, double lo, double hi, int n, E&& error) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  const auto draw = [&] { return u(rng); };
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    worst = std::fmax(worst, error(draw));
  }
  return worst;
}

}  // namespace

TEST(DetMath, ConstantsMatchNumbers) {
  EXPECT_EQ(dm::kPi, std::numbers::pi);
  EXPECT_EQ(dm::kRadToDeg, 180.0 / std::numbers::pi);
  EXPECT_EQ(dm::kDegToRad, std::numbers::pi / 180.0);
}

TEST(DetMath, FiniteMatchesIsfinite) {
  for (const double v : {0.0, -0.0, 1.0, -1e308, std::numeric_limits<double>::max(),
                         std::numeric_limits<double>::denorm_min(), kInf, -kInf, kNaN, -kNaN}) {
    EXPECT_EQ(dm::finite(v), std::isfinite(v)) << v;
  }
  static_assert(dm::finite(1.0) && dm::finite(-1e308));
}

TEST(DetMath, ExpWithinTwoUlpOfLibmOverTheNormalRange) {
  const double worst = worst_over_random(42, -708.3, 709.78, 200000, [](auto& draw) {
    const double x = draw();
    return ulp_error(dm::exp(x), std::exp(x));
  });
  EXPECT_LE(worst, 2.0);
  sweep(-700.0, 700.0, 20011, [](double x) { EXPECT_LE(ulp_distance(dm::exp(x), std::exp(x)), 2) << x; });
  // The ranges the terrain ([-50, 0]) and the atmosphere use.
  sweep(-50.0, 1.0, 100000, [](double x) { ASSERT_LE(ulp_error(dm::exp(x), std::exp(x)), 2.0) << x; });
}

TEST(DetMath, ExpSubnormalRangeAndCutoffs) {
  // Subnormal results: relative accuracy degrades with the format, the
  // absolute error stays below one subnormal step.
  sweep(-745.0, -708.4, 2003, [](double x) {
    EXPECT_NEAR(dm::exp(x), std::exp(x), 5e-324) << x;
    EXPECT_GT(dm::exp(x), 0.0) << x;
  });
  EXPECT_NEAR(dm::exp(-740.0) / std::exp(-740.0), 1.0, 1e-6);
  // The last x whose e^x rounds to the smallest subnormal, and the next
  // double, which rounds to 0: the same as libm on both sides.
  const double last = -745.1332191019411;
  EXPECT_EQ(dm::exp(last), std::exp(last));
  EXPECT_GT(dm::exp(last), 0.0);
  const double below = std::nextafter(-745.133219101941108420, -kInf);
  EXPECT_EQ(dm::exp(below), std::exp(below));
  EXPECT_EQ(dm::exp(-745.2), 0.0);
  EXPECT_EQ(dm::exp(-800.0), 0.0);
  // Overflow: ln(DBL_MAX) is finite, the next double is +inf, as in libm.
  const double top = 709.782712893383973096;
  EXPECT_EQ(dm::exp(top), std::exp(top));
  EXPECT_EQ(dm::exp(std::nextafter(top, kInf)), kInf);
  EXPECT_EQ(dm::exp(710.0), kInf);
}

TEST(DetMath, ExpSpecialValues) {
  EXPECT_EQ(dm::exp(0.0), 1.0);
  EXPECT_EQ(dm::exp(-0.0), 1.0);
  EXPECT_TRUE(std::isnan(dm::exp(kNaN)));
  EXPECT_EQ(dm::exp(kInf), kInf);
  EXPECT_EQ(dm::exp(-kInf), 0.0);
  EXPECT_NEAR(dm::exp(1.0), std::numbers::e, 4.5e-16);
}

TEST(DetMath, ExpIsMonotone) {
  double prev = dm::exp(-60.0);
  for (int i = 1; i <= 600000; ++i) {
    const double x = -60.0 + 60.0 * i / 600000.0;
    const double v = dm::exp(x);
    ASSERT_GE(v, prev) << x;
    prev = v;
  }
}

TEST(DetMath, LogWithinTwoUlpOfLibm) {
  sweep(1e-3, 10.0, 20011, [](double x) { EXPECT_LE(ulp_distance(dm::log(x), std::log(x)), 2) << x; });
  sweep(0.5, 2.0, 20011, [](double x) {
    // Near 1 the result is tiny: compare absolutely at the scale of x - 1.
    EXPECT_NEAR(dm::log(x), std::log(x), 4e-16 * std::fabs(x - 1.0) + 1e-300) << x;
  });
  sweep(1e10, 1e300, 2003, [](double x) { EXPECT_LE(ulp_distance(dm::log(x), std::log(x)), 2) << x; });
  sweep(1e-300, 1e-10, 2003, [](double x) { EXPECT_LE(ulp_distance(dm::log(x), std::log(x)), 2) << x; });
  EXPECT_NEAR(dm::log(5e-320), std::log(5e-320), 1e-12);  // subnormal input
}

TEST(DetMath, LogSpecialValues) {
  EXPECT_EQ(dm::log(1.0), 0.0);
  EXPECT_TRUE(std::isinf(dm::log(0.0)) && dm::log(0.0) < 0.0);
  EXPECT_TRUE(std::isnan(dm::log(-1.0)));
  EXPECT_TRUE(std::isnan(dm::log(kNaN)));
  EXPECT_EQ(dm::log(kInf), kInf);
  EXPECT_DOUBLE_EQ(dm::log(2.0), std::numbers::ln2);
}

TEST(DetMath, PowOverTheIsaRanges) {
  // ISA pressure ratio (1 - L h / T0)^5.25588 and its inverse, -1 km .. 11 km.
  sweep(0.75, 1.03, 5003, [](double x) {
    EXPECT_LE(ulp_distance(dm::pow(x, 5.25588), std::pow(x, 5.25588)), 4) << x;
    EXPECT_LE(ulp_distance(dm::pow(x, 1.0 / 5.25588), std::pow(x, 1.0 / 5.25588)), 4) << x;
  });
  // Cube roots of the climb solution (performance_model.cpp). exp(y log x)
  // carries the rounding of y log x into the result: |y log x| <= 2.3 here.
  sweep(1e-3, 1e3, 5003, [](double x) {
    EXPECT_LE(ulp_distance(dm::pow(x, 1.0 / 3.0), std::pow(x, 1.0 / 3.0)), 4) << x;
  });
  EXPECT_EQ(dm::pow(3.0, 0.0), 1.0);
  EXPECT_EQ(dm::pow(1.0, 7.5), 1.0);
  EXPECT_TRUE(std::isnan(dm::pow(-2.0, 0.5)));
  EXPECT_TRUE(std::isnan(dm::pow(0.0, 0.5)));
  EXPECT_DOUBLE_EQ(dm::pow(2.0, 10.0), 1024.0);
}

TEST(DetMath, AsinWithinFourUlpOfLibm) {
  sweep(-1.0, 1.0, 40001, [](double x) {
    const double ref = std::asin(x);
    if (ref == 0.0) {
      EXPECT_EQ(dm::asin(x), 0.0);
    } else {
      EXPECT_LE(ulp_distance(dm::asin(x), ref), 4) << x;
    }
  });
  EXPECT_DOUBLE_EQ(dm::asin(1.0), std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(dm::asin(0.5), std::numbers::pi / 6.0);
  EXPECT_TRUE(std::isnan(dm::asin(1.0000001)));
  EXPECT_TRUE(std::isnan(dm::asin(kNaN)));
}

TEST(DetMath, TrigMatchesLibm) {
  const double worst_abs = worst_over_random(7, -20.0, 20.0, 200000, [](auto& draw) {
    const double x = draw();
    return std::fmax(std::fabs(dm::sin(x) - std::sin(x)), std::fabs(dm::cos(x) - std::cos(x)));
  });
  EXPECT_LE(worst_abs, 4e-16);
  // Angles the limits use (0..180 deg): cos absolutely, tan in ulp.
  for (int i = 1; i < 1800; ++i) {
    const double a = std::numbers::pi * i / 1800.0;
    EXPECT_NEAR(dm::cos(a), std::cos(a), 3e-16) << a;
    if (i < 900) {
      EXPECT_LE(ulp_error(dm::tan(a / 2.0), std::tan(a / 2.0)), 4.0) << a;
      EXPECT_LE(ulp_error(dm::tan(a), std::tan(a)), 4.0) << a;
    }
  }
  EXPECT_EQ(dm::sin(0.0), 0.0);
  EXPECT_EQ(dm::cos(0.0), 1.0);
  EXPECT_TRUE(std::isnan(dm::sin(kInf)));
  EXPECT_TRUE(std::isnan(dm::cos(kNaN)));
  EXPECT_TRUE(std::isnan(dm::tan(-kInf)));
  // Large arguments stay accurate enough (range reduction in three parts).
  EXPECT_NEAR(dm::sin(1000.0), std::sin(1000.0), 1e-12);
  EXPECT_NEAR(dm::cos(123456.0), std::cos(123456.0), 1e-10);
}

TEST(DetMath, Atan2MatchesLibm) {
  const double worst_ulp = worst_over_random(13, -1e3, 1e3, 200000, [](auto& draw) {
    const double y = draw();
    const double x = draw();
    return ulp_error(dm::atan2(y, x), std::atan2(y, x));
  });
  EXPECT_LE(worst_ulp, 4.0);
  // Quadrants, axes and special values as libm defines them.
  for (const auto& [y, x] : {std::pair{0.0, 1.0}, std::pair{1.0, 0.0}, std::pair{0.0, -1.0}, std::pair{-1.0, 0.0},
                             std::pair{1.0, 1.0}, std::pair{-1.0, -1.0}, std::pair{1e-300, 1.0},
                             std::pair{1.0, 1e-300}}) {
    EXPECT_NEAR(dm::atan2(y, x), std::atan2(y, x), 1e-15) << y << " " << x;
  }
  EXPECT_EQ(dm::atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(dm::atan2(kInf, 1.0), std::numbers::pi / 2.0, 1e-15);
  EXPECT_NEAR(dm::atan2(1.0, -kInf), std::numbers::pi, 1e-15);
  EXPECT_NEAR(dm::atan2(-kInf, -kInf), std::atan2(-kInf, -kInf), 1e-15);
  EXPECT_TRUE(std::isnan(dm::atan2(kNaN, 1.0)));
}

TEST(DetMath, BandIndexIsTheClampedFloor) {
  // Against floor and clamp written with <cmath>, over every position of a
  // 17-band table and beyond it.
  constexpr std::size_t kCount = 17;
  sweep(-5.0, 25.0, 30001, [](double rel) {
    const double f = std::floor(rel);
    const double want = std::fmin(std::fmax(f, 0.0), static_cast<double>(kCount - 1));
    EXPECT_EQ(dm::band_index(rel, kCount), static_cast<std::size_t>(want)) << rel;
  });
  EXPECT_EQ(dm::band_index(3.0, kCount), 3U);  // a band's lower edge belongs to it
  EXPECT_EQ(dm::band_index(std::nextafter(3.0, 0.0), kCount), 2U);
  EXPECT_EQ(dm::band_index(kNaN, kCount), 0U);
  EXPECT_EQ(dm::band_index(kInf, kCount), kCount - 1);
  EXPECT_EQ(dm::band_index(-kInf, kCount), 0U);
  EXPECT_EQ(dm::band_index(5.5, 1), 0U);
  EXPECT_EQ(dm::band_index(5.5, 0), 0U);
  static_assert(dm::band_index(2.5, 4) == 2);
}
