// detmath (detmath/include/detmath/detmath.hpp): exp, sin, cos, tan and atan2
// (formerly planner::det) and log, pow and asin (formerly
// engine_monitor::model_math) in one place. The two former exp were the same
// reduction and the same degree-13 polynomial with the same coefficients; they
// differed only in the underflow cutoff (-745.2 and -745.1332), and both gave
// 0 between the two, so the one kept here returns the bits both returned.
#include "detmath/detmath.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

namespace detmath {
namespace {

// Rounds to the nearest integer (ties away from zero) without libm.
double round_to_int(double v) noexcept {
  const double shifted = v >= 0.0 ? v + 0.5 : v - 0.5;
  return static_cast<double>(static_cast<std::int64_t>(shifted));
}

// 2^k for k in [-1074, 1023], exact.
double pow2(int k) noexcept {
  if (k >= -1022) {
    const auto bits = static_cast<std::uint64_t>(k + 1023) << 52U;
    return std::bit_cast<double>(bits);
  }
  // Subnormal: scale in two exact steps.
  const auto bits = static_cast<std::uint64_t>(k + 1023 + 64) << 52U;
  return std::bit_cast<double>(bits) * 5.421010862427522170037e-20;  // 2^-64
}

// Horner's scheme: p = c[0], then p = p * x + c[i] for i = 1 .. N-1. The fold
// writes the steps out (no loop, nothing computed at run time but the steps),
// so each kernel below does the IEEE operations, in the order, of the chain
// it replaced (a - b and a + (-b) are the same operation).
template <std::size_t N, std::size_t... I>
constexpr double horner_steps(double x, const std::array<double, N>& c, std::index_sequence<I...>) noexcept {
  double p = c[0];
  ((p = p * x + c[I + 1U]), ...);
  return p;
}
template <std::size_t N>
constexpr double horner(double x, const std::array<double, N>& c) noexcept {
  static_assert(N >= 2, "a polynomial step needs two coefficients");
  return horner_steps(x, c, std::make_index_sequence<N - 1U>{});
}

}  // namespace

double exp(double x) noexcept {
  if (x != x) {
    return x;
  }
  if (x > 709.782712893383973096) {  // ln(DBL_MAX)
    return std::bit_cast<double>(0x7FF0000000000000ULL);
  }
  if (x < -745.133219101941108420) {  // e^x rounds to 0 below
    return 0.0;
  }
  // x = k ln2 + r with |r| <= ln2/2; ln2 split so that k*kLn2Hi is exact.
  constexpr double kInvLn2 = 1.44269504088896338700;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double k = round_to_int(x * kInvLn2);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  // Taylor series to degree 13: truncation < 4e-18 relative on |r| <= 0.347.
  static constexpr std::array<double, 14> kExp{
      1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0, 1.0 / 362880.0,
      1.0 / 40320.0,      1.0 / 5040.0,      1.0 / 720.0,      1.0 / 120.0,     1.0 / 24.0,
      1.0 / 6.0,          0.5,               1.0,              1.0};
  const double p = horner(r, kExp);
  const int ki = static_cast<int>(k);
  if (ki > 1023) {
    return (p * pow2(ki - 1)) * 2.0;
  }
  if (ki < -1022) {
    // Keep precision: scale the polynomial first, then the rest.
    return (p * pow2(-1022)) * pow2(ki + 1022);
  }
  return p * pow2(ki);
}

namespace {

// sin and cos on |r| <= pi/4 (Taylor; truncation < 1e-17). `inline` and the
// static coefficient tables keep GCC's inlining of the kernels into sin, cos
// and atan2 as it was with the hand-written chains (the Cortex-M7 code is the
// same instructions; without them the kernels were calls there).
inline double sin_kernel(double r) noexcept {
  static constexpr std::array<double, 7> kSin{-1.0 / 1307674368000.0, 1.0 / 6227020800.0, -1.0 / 39916800.0,
                                              1.0 / 362880.0,         -1.0 / 5040.0,      1.0 / 120.0,
                                              -1.0 / 6.0};
  const double r2 = r * r;
  return r + r * r2 * horner(r2, kSin);
}

inline double cos_kernel(double r) noexcept {
  static constexpr std::array<double, 8> kCos{1.0 / 20922789888000.0, -1.0 / 87178291200.0, 1.0 / 479001600.0,
                                              -1.0 / 3628800.0,       1.0 / 40320.0,        -1.0 / 720.0,
                                              1.0 / 24.0,             -0.5};
  const double r2 = r * r;
  return 1.0 + r2 * horner(r2, kCos);
}

// x = q pi/2 + r, |r| <= pi/4; three-part pi/2 (Cody-Waite) keeps r exact
// enough for |x| < 1e6.
struct Reduced {
  double r;
  int quadrant;  // q mod 4
};

Reduced reduce(double x) noexcept {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kPio2A = 1.57079632673412561417e+00;
  constexpr double kPio2B = 6.07710050650619224932e-11;
  constexpr double kPio2C = 2.02226624879595063154e-21;
  const double q = round_to_int(x * kTwoOverPi);
  const double r = ((x - q * kPio2A) - q * kPio2B) - q * kPio2C;
  const auto qi = static_cast<std::int64_t>(q);
  return {r, static_cast<int>(qi & 3)};
}

}  // namespace

double sin(double x) noexcept {
  if (x != x || x - x != 0.0) {
    return x - x;  // NaN for NaN and +-inf
  }
  const Reduced red = reduce(x);
  switch (red.quadrant) {
    case 0: return sin_kernel(red.r);
    case 1: return cos_kernel(red.r);
    case 2: return -sin_kernel(red.r);
    default: return -cos_kernel(red.r);
  }
}

double cos(double x) noexcept {
  if (x != x || x - x != 0.0) {
    return x - x;
  }
  const Reduced red = reduce(x);
  switch (red.quadrant) {
    case 0: return cos_kernel(red.r);
    case 1: return -sin_kernel(red.r);
    case 2: return -cos_kernel(red.r);
    default: return sin_kernel(red.r);
  }
}

double tan(double x) noexcept { return sin(x) / cos(x); }

namespace {

// atan on |t| <= tan(pi/8)/(1 + sqrt(1 + tan^2(pi/8))) ~ 0.199 after one
// half-angle step (below): Taylor to degree 23, truncation < 2e-18.
inline double atan_kernel(double t) noexcept {
  static constexpr std::array<double, 11> kAtan{-1.0 / 23.0, 1.0 / 21.0, -1.0 / 19.0, 1.0 / 17.0,
                                                -1.0 / 15.0, 1.0 / 13.0, -1.0 / 11.0, 1.0 / 9.0,
                                                -1.0 / 7.0,  1.0 / 5.0,  -1.0 / 3.0};
  const double t2 = t * t;
  return t + t * t2 * horner(t2, kAtan);
}

// atan(a) for 0 <= a <= 1.
double atan_unit(double a) noexcept {
  constexpr double kTanPi8 = 0.41421356237309504880;
  double base = 0.0;
  if (a > kTanPi8) {
    base = kPi / 4.0;
    a = (a - 1.0) / (a + 1.0);  // |a| <= tan(pi/8)
  }
  // Half-angle: atan(a) = 2 atan(a / (1 + sqrt(1 + a^2))).
  const double h = a / (1.0 + std::sqrt(1.0 + a * a));
  return base + 2.0 * atan_kernel(h);
}

}  // namespace

double atan2(double y, double x) noexcept {
  if (y != y || x != x) {
    return y + x;
  }
  const double ax = x < 0.0 ? -x : x;
  const double ay = y < 0.0 ? -y : y;
  if (ax == 0.0 && ay == 0.0) {
    return 0.0;
  }
  if (ax - ax != 0.0 || ay - ay != 0.0) {
    // An infinite argument: the limit directions.
    const double r = (ay - ay != 0.0) ? ((ax - ax != 0.0) ? kPi / 4.0 : kPi / 2.0) : 0.0;
    const double q = x < 0.0 ? kPi - r : r;
    return y < 0.0 ? -q : q;
  }
  double r = ay <= ax ? atan_unit(ay / ax) : kPi / 2.0 - atan_unit(ax / ay);
  if (x < 0.0) {
    r = kPi - r;
  }
  return y < 0.0 ? -r : r;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ln 2 split as in exp (k * kLn2Hi exact for |k| < 2^20).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kSqrt2 = 1.41421356237309514547e+00;
constexpr double kPiOver2Hi = 1.57079632679489655800e+00;  // nearest double to pi/2
constexpr double kPiOver2Lo = 6.12323399573676603587e-17;  // pi/2 - kPiOver2Hi

// 2 atanh(s) = log((1+s)/(1-s)) = 2 (s + s^3/3 + s^5/5 + ...), |s| <= 0.1716:
// the s^25 term is below 1e-19.
constexpr int kLogTerms = 12;  // s^1 .. s^23

// asin(x) = sum c_n x^(2n+1), c_n = (2n)! / (4^n (n!)^2 (2n+1)), |x| <= 0.5:
// the n = 28 term is below 1e-19 relative.
constexpr int kAsinTerms = 28;
constexpr std::array<double, kAsinTerms> make_asin_coefficients() {
  std::array<double, kAsinTerms> c{};
  double a = 1.0;  // (2n)! / (4^n (n!)^2)
  for (int n = 0; n < kAsinTerms; ++n) {
    if (n > 0) {
      a *= static_cast<double>(2 * n - 1) / static_cast<double>(2 * n);
    }
    c[static_cast<std::size_t>(n)] = a / static_cast<double>(2 * n + 1);
  }
  return c;
}
constexpr auto kAsinCoeff = make_asin_coefficients();

// asin for |x| <= 0.5 by the series (Horner in x^2).
double asin_series(double x) noexcept {
  const double t = x * x;
  double p = kAsinCoeff[kAsinTerms - 1];
  for (int n = kAsinTerms - 2; n >= 1; --n) {
    p = p * t + kAsinCoeff[static_cast<std::size_t>(n)];
  }
  return x + x * (t * p);
}

}  // namespace

double log(double x) noexcept {
  if (x != x || x < 0.0) {
    return kNaN;
  }
  if (x == 0.0) {
    return -kInf;
  }
  if (x == kInf) {
    return kInf;
  }
  int e = 0;
  if (x < std::numeric_limits<double>::min()) {  // subnormal: bring into the normal range
    x *= pow2(54);
    e = -54;
  }
  const auto bits = std::bit_cast<std::uint64_t>(x);
  e += static_cast<int>((bits >> 52U) & 0x7ffU) - 1023;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  if (m > kSqrt2) {
    m *= 0.5;  // exact; m in (sqrt2/2, sqrt2]
    e += 1;
  }
  const double f = m - 1.0;  // exact (Sterbenz)
  const double s = f / (2.0 + f);
  const double t = s * s;
  double p = 1.0 / static_cast<double>(2 * kLogTerms - 1);
  for (int n = kLogTerms - 2; n >= 1; --n) {
    p = p * t + 1.0 / static_cast<double>(2 * n + 1);
  }
  const double log_m = 2.0 * s + 2.0 * s * (t * p);
  const double ef = static_cast<double>(e);
  return ef * kLn2Hi + (log_m + ef * kLn2Lo);
}

double pow(double x, double y) noexcept {
  if (y == 0.0) {
    return 1.0;
  }
  if (!(x > 0.0)) {
    return kNaN;
  }
  if (x == 1.0) {
    return 1.0;
  }
  return detmath::exp(y * detmath::log(x));
}

double asin(double x) noexcept {
  if (!(x >= -1.0 && x <= 1.0)) {
    return kNaN;
  }
  const double ax = x < 0.0 ? -x : x;
  double r = 0.0;
  if (ax <= 0.5) {
    r = asin_series(ax);
  } else {
    // asin(a) = pi/2 - 2 asin(sqrt((1 - a) / 2)); 1 - a is exact for a >= 0.5.
    const double z = std::sqrt((1.0 - ax) * 0.5);
    r = (kPiOver2Hi - 2.0 * asin_series(z)) + kPiOver2Lo;
  }
  return x < 0.0 ? -r : r;
}

}  // namespace detmath
