#pragma once
// detmath: the one deterministic math library of the flight code (planner,
// engine_monitor, glide, firmware). docs/ARCHITECTURE.md: it sits at the
// bottom of the component DAG and depends on nothing.
//
// glibc and newlib implement exp/log/pow/sin/asin differently in the last bit,
// so a route or a limit computed with libm on the host could differ from the
// one computed on the Cortex-M7. These functions use only IEEE-754 +, -, *, /
// and sqrt (correctly rounded on both targets) with fixed polynomial orders
// and integer bit manipulation; compiled with -ffp-contract=off (the project
// default) they give bit-identical results on every target. No tables built
// at run time, no state, no heap, no exceptions.
//
// Accuracy, against glibc libm (detmath/tests/detmath_test.cpp):
//   exp   <= 2 ulp for normal results, exact special values and cutoffs;
//   log   <= 2 ulp; pow <= 4 ulp over the ISA exponent ranges;
//   asin  <= 4 ulp on [-1, 1];
//   sin, cos <= 4e-16 absolute for |x| <= 20 (accurate for |x| < 1e6), tan <= 4 ulp on [0, pi/2);
//   atan2 <= 4 ulp.
// Cost: exp ~20 flops, log ~30, pow = log + exp, asin ~60, sin/cos/tan ~30, atan2 ~40.
#include <cstddef>

namespace detmath {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kDegToRad = kPi / 180.0;

// True for a finite double (false for NaN and +-inf), without <cmath>:
// NaN fails v == v, an infinity gives v - v = NaN.
[[nodiscard]] constexpr bool finite(double v) noexcept { return v == v && v - v == 0.0; }

// e^x. exp(NaN) = NaN, exp(x > 709.78) = +inf, exp(x < -745.133) = 0
// (the cutoffs of a correctly rounded exp: the first x whose e^x rounds to 0).
[[nodiscard]] double exp(double x) noexcept;
// Natural logarithm; -inf for 0, NaN for negative or NaN, +inf for +inf.
[[nodiscard]] double log(double x) noexcept;
// x^y for x > 0 (NaN for x <= 0 unless y == 0, which gives 1).
[[nodiscard]] double pow(double x, double y) noexcept;
// Arcsine in [-pi/2, pi/2]; NaN outside [-1, 1].
[[nodiscard]] double asin(double x) noexcept;
// Trigonometry of an angle in radians; accurate for |x| < 1e6.
[[nodiscard]] double sin(double x) noexcept;
[[nodiscard]] double cos(double x) noexcept;
[[nodiscard]] double tan(double x) noexcept;
// Angle of (x, y) in (-pi, pi]; atan2(0, 0) = 0.
[[nodiscard]] double atan2(double y, double x) noexcept;

// Capacity of every altitude-band table of the flight code: the performance
// model's FlightLimits::bands (perf_model::kMaxAltitudeBands) and the
// planner's Limits::bands (planner::kMaxLimitBands) are this one number, so a
// table computed by one always fits the other. band_count fields are uint8_t.
inline constexpr std::size_t kMaxAltitudeBands = 32;
static_assert(kMaxAltitudeBands >= 1 && kMaxAltitudeBands <= 255, "band_count is a uint8_t");

// The altitude-band lookup of a band table (planner::Limits, FlightLimits):
// `rel` is the position in band steps above the first band's base,
// (z - base) / step, computed by the caller (the planner multiplies by a
// stored 1/step). Band i covers rel in [i, i + 1); below the first band (and
// NaN) is band 0, above the last is band count - 1; count 0 or 1 is band 0.
[[nodiscard]] constexpr std::size_t band_index(double rel, std::size_t count) noexcept {
  if (count <= 1) {
    return 0;
  }
  if (!(rel > 0.0)) {
    return 0;
  }
  const std::size_t last = count - 1;
  if (rel >= static_cast<double>(last)) {
    return last;
  }
  return static_cast<std::size_t>(rel);  // truncation = floor for rel > 0
}

}  // namespace detmath
