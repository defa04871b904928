#pragma once
// planner::det is detmath, the one deterministic math library of the flight
// code (detmath/include/detmath/detmath.hpp: exp, log, pow, asin, sin, cos,
// tan, atan2, finite, kPi, band_index). This name stays for the planner's
// own code and the glide planner, which call det::sin, det::exp, ...
#include "detmath/detmath.hpp"

namespace planner {
namespace det = ::detmath;
}  // namespace planner
