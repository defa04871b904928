#pragma once
// Deterministic elementary functions for everything that decides a route.
//
// glibc and newlib implement exp/sin/cos differently in the last bit, so a
// route computed with libm on the host could differ from the one computed on
// the Cortex-M7. These functions use only +, -, *, / and integer bit
// manipulation on IEEE-754 doubles; compiled with -ffp-contract=off (the
// project default) they give bit-identical results on every target.
// std::sqrt is allowed elsewhere: IEEE-754 requires it to be correctly rounded.
//
// Accuracy: a few ulp over the whole double range (tests compare with libm).
// Cost: exp ~20 flops; sin/cos/tan ~30 flops. No tables, no state.
#include <cstdint>

namespace planner::det {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegPerRad = 180.0 / kPi;

// e^x. exp(NaN) = NaN, exp(x > 709.78) = +inf, exp(x < -745.2) = 0.
[[nodiscard]] double exp(double x) noexcept;
// Trigonometry of an angle in radians; accurate for |x| < 1e6.
[[nodiscard]] double sin(double x) noexcept;
[[nodiscard]] double cos(double x) noexcept;
[[nodiscard]] double tan(double x) noexcept;
// Angle of (x, y) in (-pi, pi]; atan2(0, 0) = 0. Uses IEEE sqrt.
[[nodiscard]] double atan2(double y, double x) noexcept;

}  // namespace planner::det
