#pragma once
// Lower bounds on the cost (3-D length) of every valid route.
//
// 1. Climb bound: max(|goal - start|, vertical_cost(z_start, z_goal)), i.e.
//    max(|d|, |dz| / sin(theta)) for scalar limits: each segment's length is at
//    least |dz_k| / sin(theta), and the |dz_k| add up to at least |dz|.
// 2. Relaxation bound (docs/reference-solver.md has the argument): drop the
//    turn and minimum-segment limits; classify every route by the highest
//    "floor" m(p) = terrain + clearance (or a no-fly top) it passes over. A route
//    of class k (highest floor in (M_{k-1}, M_k]) stays horizontally inside the
//    region where the floor is at most M_k and below the climb cones from the
//    start and the goal, so its horizontal length is at least H_k, the shortest
//    path around disks certified to lie outside that region; and it climbs to
//    above M_{k-1} and back, so its vertical travel is at least V_k. Its length
//    is then at least max(sqrt(H_k^2 + V_k^2), vertical cost of V_k). The bound
//    is the minimum over the classes. When no class has a horizontal path, no
//    route exists (proven).
// 3. Turn bound (with a start heading): cut every corner of the route's
//    horizontal polygon by a circular arc of radius R = L / (2 tan(beta / 2)),
//    L = l_min cos(theta) the shortest horizontal leg; each arc uses at most L/2
//    of either leg, so the arcs fit, the curve is no longer than the polygon and
//    its curvature is at most 1/R. At the start, a virtual leg of L/2 behind the
//    start along the heading takes the start turn's arc. So the horizontal length
//    is at least the shortest curvature-bounded path from that virtual point,
//    heading as given, to the goal (free final heading; Dubins: type CS or CC)
//    minus L/2.
// 4. Start-heading trap: every first segment the heading allows leaves the box
//    (no route exists).
#include <cstddef>
#include <string>

#include "reference/problem.hpp"

namespace uavref {

struct LowerBoundParams {
  bool relaxation = true;
  double level_step_m = 50.0;         // initial spacing of the floor levels M_k
  double min_level_width_m = 0.5;     // classes are split down to this width
  std::size_t max_level_evals = 80;   // horizontal shortest paths computed at most
  double disk_grid_m = 100.0;         // spacing of candidate disk centres
  std::size_t max_disks = 160;        // per level
};

struct LowerBound {
  double value_m = 0.0;      // the bound (infinity when no route can exist)
  double climb_m = 0.0;      // bound 1
  double relaxed_m = 0.0;    // bound 2 (0 when not computed)
  double turn_m = 0.0;       // bound 3
  bool infeasible = false;   // proven: no route exists
  std::string method;        // "climb" | "turn" | "relaxation" | "infeasible: ..."
  std::size_t levels = 0;    // horizontal shortest paths computed
  std::size_t disks = 0;     // largest disk set used
};

[[nodiscard]] LowerBound lower_bound(const Problem& pb, const LowerBoundParams& lp);

// Bound 3's horizontal length (the straight distance without a start heading).
[[nodiscard]] double turn_bound_horizontal(const Problem& pb);

}  // namespace uavref
