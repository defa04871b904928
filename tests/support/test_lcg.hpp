#pragma once
// The tests' one seeded pseudo-random generator (Knuth's MMIX LCG): the same
// sequence on every machine and library, which std::random's distributions do
// not promise. Each test picks its seed; the default is the golden ratio's.
#include <cstdint>

namespace uavtest {

struct Lcg {
  std::uint64_t s = 0x9E3779B97F4A7C15ULL;

  // The next state; its high bits are the good ones.
  std::uint64_t next_bits() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return s;
  }
  // Uniform in [0, 1): the top 53 bits.
  double uniform() { return static_cast<double>(next_bits() >> 11U) / 9007199254740992.0; }
};

}  // namespace uavtest
