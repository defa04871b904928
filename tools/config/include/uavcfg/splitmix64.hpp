#pragma once
// splitmix64 (Steele, Lea, Flood 2014): the host tools' seeded generator (the
// scenario family, the reference solver's perturbations, the property tests'
// inputs). Small and fully specified, so a seed gives the same stream on every
// platform and standard library (std:: distributions do not). Header only.
#include <cstdint>

namespace uavcfg {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) noexcept : s_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

 private:
  std::uint64_t s_;
};

}  // namespace uavcfg
