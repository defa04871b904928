#pragma once
// The plan picture (uav-plan plan --svg): a top view with filled terrain
// contours, peaks, no-fly zones, the route with numbered waypoints, the
// fly-by turn arcs of radius r_min at every interior waypoint (skipped and
// marked where they do not fit), start, goal, scale bar and legend; below
// it the altitude profile: route altitude against horizontal along-track
// distance, the terrain beneath the route and the clearance line.
//
// Structure a reader (or test) can rely on:
//   <g id="map" uav:x-min-m uav:y-max-m uav:px-per-m uav:left-px uav:top-px>
//     <g id="terrain">  rect.contour-base, path.contour-band[uav:level-m] (one per level),
//                       path.contour-line[uav:level-m]
//     <g id="roadmap">  (only with show_roadmap) path.roadmap-edges, path.roadmap-nodes
//     <g id="no-fly">   g.no-fly[uav:ceiling-m]
//     <g id="route">    polyline.route (one point per route point),
//                       path.turn-arc[uav:waypoint] for each fitting arc,
//                       g.turn-arc-skipped[uav:waypoint] where it does not fit,
//                       g.waypoint[uav:index]
//     g.start, g.goal, <g id="peaks">
//   <g id="profile" uav:...>  polygon.profile-terrain-area, polyline.profile-terrain,
//                   polyline.profile-clearance, polyline.profile-route, g.profile-nofly
//   <g id="legend">  terrain colour scale and one g.legend-entry per symbol
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "render/world.hpp"

namespace render {

// What the planner explored, drawn under the route (--show-roadmap): the
// segments of the search's expanded labels (each joins a label to its
// parent); indices into nodes.
struct Roadmap {
  std::vector<Point3> nodes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
};

struct PlanScene {
  WorldView world;
  std::string title;
  std::string subtitle;  // e.g. profile, limits, cost
  Point3 start;
  Point3 goal;
  uavexport::LocalRoute route;  // empty when no route was found: terrain, start and goal only
  double turn_radius_m = std::numeric_limits<double>::quiet_NaN();  // r_min; NaN = draw no arcs
  Roadmap roadmap;
};

struct PlanPictureOptions {
  double map_width_px = 640.0;  // map is scaled to fit map_width_px x map_max_height_px
  double map_max_height_px = 640.0;
  double profile_height_px = 220.0;
  double contour_interval_m = 0.0;  // 0 = automatic (about 10 bands)
  std::size_t grid_cells = 320;     // marching-squares cells along the longer side
  double profile_step_m = 10.0;     // terrain sampling step along the route
  bool show_roadmap = false;
};

// Throws std::invalid_argument (clear message) on a bad scene: empty box,
// non-finite route points, roadmap edge to a missing node, ...
[[nodiscard]] std::string render_plan_svg(const PlanScene& scene, const PlanPictureOptions& options = {});

}  // namespace render
