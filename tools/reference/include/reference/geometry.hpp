#pragma once
// Local feasibility tests of the reference solver (its own implementation;
// the final word is always planner::check_route, see solver.hpp).
//
// Every test keeps a margin inside each limit so that a route accepted here is
// also accepted by the checker, which computes the angles with atan2 in
// degrees and proves clearance with its own bounds. The stages use nested
// margins (search >= refinement >= barrier polish >= final test), so that the
// route one stage hands on lies strictly inside the next stage's limits.
#include <cstdint>

#include "reference/problem.hpp"

namespace uavref {

struct Margins {
  double clearance_m = 0.05;  // above terrain + clearance; also around and above no-fly zones
  double angle_rad = 2e-7;    // inside theta (climb) and beta (turn)
  double length_m = 1e-5;     // above l_min (and below the range)
  double box_m = 0.0;         // inside the box (interior waypoints only)
};

// The final test every reported route passes (before planner::check_route).
inline constexpr Margins kFinalMargins{0.04, 2e-7, 1e-5, 0.0};

// Work counters of the local tests (deterministic).
struct GeoCounters {
  std::uint64_t terrain_evals = 0;
  std::uint64_t segment_tests = 0;
};

// Heading of the horizontal projection of b - a (atan2 convention).
[[nodiscard]] double heading_of(const Vec3d& a, const Vec3d& b);
// Angle wrapped to [-pi, pi].
[[nodiscard]] double wrap_pi(double a);

// Largest second derivative of the terrain along the horizontal line through a
// in the direction (ex, ey) (length horiz), per metre^2 along the line: along
// the line a peak is h e^{-d_perp^2/s^2} e^{-u^2/s^2}, whose second derivative
// in u is at least -2 h e^{-d_perp^2/s^2} / s^2.
[[nodiscard]] double terrain_curvature_along(const Problem& pb, const Vec3d& a, double ex, double ey, double horiz);

// Clearance of the straight segment a -> b: true when every point of it is at
// least clearance + margin above the terrain. Proven, not sampled: on each
// sub-interval either the largest possible terrain (each peak at its closest
// approach) stays below the segment's lowest altitude there, or the exact
// values at both ends and a bound on the second derivative of the terrain
// along the line prove the minimum; otherwise the interval is bisected (the
// midpoint is evaluated exactly, so a violation is found, not guessed).
// Intervals that cannot be proven after kMaxDepth bisections count as blocked.
[[nodiscard]] bool segment_clear(const Problem& pb, const Vec3d& a, const Vec3d& b, double margin_m,
                                 GeoCounters& work);

// Smallest height above terrain + clearance found by sampling the segment
// every `step_m` metres (a diagnostic, not a proof).
[[nodiscard]] double sampled_min_clearance(const Problem& pb, const Vec3d& a, const Vec3d& b, double step_m);

// True when the segment stays outside every no-fly cylinder inflated by margin_m
// (radius and top): the horizontal chord inside the circle is found exactly and
// the segment's altitude is linear, so its lowest point over the chord is at
// one of the chord's ends.
[[nodiscard]] bool segment_outside_no_fly(const Problem& pb, const Vec3d& a, const Vec3d& b, double margin_m);

// Climb, minimum length: the segment's own limits (no terrain).
[[nodiscard]] bool segment_shape_ok(const Problem& pb, const Vec3d& a, const Vec3d& b, const Margins& m);

// The point is inside the box, clear of the terrain and outside the no-fly zones.
[[nodiscard]] bool point_free(const Problem& pb, const Vec3d& p, double margin_m);
// Inside the box shrunk by margin_m.
[[nodiscard]] bool inside_box(const Problem& pb, const Vec3d& p, double margin_m);

// Everything about one segment: shape, box (both ends; interior waypoints with
// m.box_m), no-fly, clearance.
[[nodiscard]] bool segment_ok(const Problem& pb, const Vec3d& a, const Vec3d& b, const Margins& m,
                              GeoCounters& work);

// Turn at waypoint k of `route` (1 <= k < n-1) or, for k == 0, the turn from
// the start heading (always fine without one).
[[nodiscard]] bool turn_ok(const Problem& pb, const Polyline& route, std::size_t k, const Margins& m);

[[nodiscard]] double route_length(const Polyline& route);

// Every limit of the whole route by the local tests (endpoints must equal the
// problem's start and goal).
[[nodiscard]] bool route_ok(const Problem& pb, const Polyline& route, const Margins& m, GeoCounters& work);

}  // namespace uavref
