#pragma once
// Continuous local refinement of a valid route (the reference solver's own).
//
// A descent on the waypoints with shrinking steps: every move is accepted
// only when the route gets strictly shorter and every limit still holds by the
// local tests of geometry.hpp (segments either side, turns at the waypoints
// involved including the start heading, box, no-fly, proven clearance,
// range). Moves:
//   * removal of a waypoint (and of runs of waypoints: shortcuts);
//   * block moves: a run of 1..max_block consecutive waypoints shifted by the
//     same displacement (for a run of 2 or more this slides segments that sit at
//     l_min, or at the climb limit, along the route without changing them);
//     directions: the negative length gradient of the run, its horizontal and
//     vertical parts, the axes and seeded random unit vectors; a successful
//     direction is repeated with a doubled step;
//   * perturbation rounds (iterated local search): a waypoint inserted in the
//     middle of a long segment, or a corner split into two, then the descent
//     again; kept only if the result is shorter.
// Deterministic: the random directions come from a seeded generator.
#include <cstddef>
#include <cstdint>

#include "reference/geometry.hpp"
#include "reference/problem.hpp"

namespace uavref {

struct RefineParams {
  double initial_step_factor = 0.5;  // first step = this * l_min
  double min_step_m = 0.02;
  double step_shrink = 0.5;
  int random_directions = 8;
  int max_block = 3;
  std::size_t max_moves = 100000;  // candidate moves evaluated (the budget)
  int perturb_rounds = 2;          // rounds of insertion / corner splits after convergence
  bool remove = true;              // waypoint removal moves (off: keep inserted waypoints)
  std::uint64_t seed = 1;
  Margins margins{0.1, 4e-7, 2e-5, 1e-3};
};

struct RefineStats {
  std::uint64_t moves = 0;     // candidate moves evaluated
  std::uint64_t checked = 0;   // of those, shorter and so checked for validity
  std::uint64_t accepted = 0;
  std::uint64_t removed = 0;   // waypoints removed
  std::uint64_t perturbations = 0;
  std::uint64_t perturbations_kept = 0;
};

// `route` must be valid by route_ok(); the result is valid and no longer.
[[nodiscard]] Polyline refine_route(const Problem& pb, Polyline route, const RefineParams& rp, RefineStats& stats,
                                    GeoCounters& work);

}  // namespace uavref
