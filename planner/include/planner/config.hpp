#pragma once
// The project's default planner instantiation and its capacities. Every
// capacity of the planner is a template parameter; this header fixes the
// values flight code uses and checks the memory they cost.
#include <cstddef>

#include "planner/planner.hpp"
#include "planner/route_checker.hpp"

namespace planner {

inline constexpr std::size_t kDefaultLabels = 2600;   // search labels (lattice_search.hpp)
inline constexpr std::size_t kDefaultMaxWaypoints = 64;
inline constexpr std::size_t kDefaultMaxPeaks = 8;
inline constexpr std::size_t kDefaultMaxNoFly = 8;

using DefaultWorld = World<kDefaultMaxPeaks, kDefaultMaxNoFly>;
using DefaultRoute = Route<kDefaultMaxWaypoints>;
using DefaultPlanner = Planner<kDefaultLabels, kDefaultMaxWaypoints, kDefaultMaxPeaks, kDefaultMaxNoFly>;
// More labels, for benchmarks and offline use.
using LargePlanner = Planner<12000, kDefaultMaxWaypoints, kDefaultMaxPeaks, kDefaultMaxNoFly>;

// Static memory of the default planner: 120 352 bytes (117.5 KiB) on x86-64,
// 120 280 bytes on the Cortex-M7 (32-bit size_t); the budget is 128 KiB.
// Roughly 49 B per node + 13 B per node and edge slot + 10 KB fixed
// (docs/planner.md has the breakdown).
static_assert(sizeof(DefaultPlanner) <= std::size_t{128} * 1024U, "default planner exceeds its 128 KiB budget");

// Instantiated once in src/default_instances.cpp.
extern template class Planner<kDefaultLabels, kDefaultMaxWaypoints, kDefaultMaxPeaks, kDefaultMaxNoFly>;
extern template class Planner<12000, kDefaultMaxWaypoints, kDefaultMaxPeaks, kDefaultMaxNoFly>;

}  // namespace planner
