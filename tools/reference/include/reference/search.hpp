#pragma once
// Global search of the reference solver: a hybrid A* over continuous states
// (position, heading of the last segment, altitude) with motion primitives
// (heading change, horizontal length, climb), duplicate detection on a grid of
// bins (x, y, z, heading), a direct connection to the goal tried at every
// expansion, and the admissible, consistent heuristic
//   h(p) = max(|goal - p|, vertical_cost(z, z_goal))
// (3-D distance; altitude change at the loosest climb limit of each band).
//
// Every state in the open list has been validated (segment shape, box,
// no-fly, clearance with SearchParams::margins), so every
// candidate route keeps every limit by the local tests of geometry.hpp.
// Work is bounded by max_expansions and max_nodes (deterministic budgets).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "reference/geometry.hpp"
#include "reference/problem.hpp"

namespace uavref {

struct SearchParams {
  double xy_bin_factor = 0.25;  // bin size in x and y as a fraction of l_min
  double heading_bin_deg = 5.0;
  double z_bin_m = 25.0;
  int turn_steps = 3;  // heading changes k/turn_steps * beta, k = -turn_steps..turn_steps
  std::vector<double> length_factors{1.0, 1.25, 1.6, 2.0, 3.0};  // horizontal length / l_min
  std::vector<double> climb_fractions{-1.0, -0.5, 0.0, 0.5, 1.0};  // dz / (tan(theta) length)
  bool aim_goal_altitude = true;  // also the climb that heads for the goal's altitude
  int free_start_headings = 72;   // first-segment headings without a start heading
  std::size_t max_expansions = 50000;
  double heuristic_weight = 1.0;  // > 1: weighted A* (finds routes faster, no longer admissible)
  std::size_t max_nodes = 3000000;
  double grid_offset = 0.0;         // shifts the bin grid by this fraction of a bin
  double keep_slack = 0.15;         // goal connections within (1 + slack) of the best are kept
  double upper_bound_m = std::numeric_limits<double>::infinity();  // best cost known before this search
  std::size_t max_candidates = 300;
  Margins margins{0.5, 1e-6, 1e-3, 1e-3};  // kept by every search segment
};

struct Candidate {
  Polyline route;
  double cost_m = 0.0;
};

struct SearchResult {
  std::vector<Candidate> candidates;  // sorted by cost, best first
  std::uint64_t expansions = 0;
  std::uint64_t pushes = 0;
  std::uint64_t goal_tests = 0;
  std::uint64_t nodes = 0;
  bool exhausted = false;  // the open list ran empty: every reachable bin was expanded
  bool converged = false;  // stopped because no open state could beat the best by the slack
};

[[nodiscard]] SearchResult hybrid_astar(const Problem& pb, const SearchParams& sp, GeoCounters& work);

// The admissible heuristic above.
[[nodiscard]] double cost_to_go_bound(const Problem& pb, const Vec3d& p);

}  // namespace uavref
