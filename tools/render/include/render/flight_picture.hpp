#pragma once
// The flight picture (uav-sim --svg): the flown track against every planned
// route (each replan in its own colour and dash pattern, drawn over the
// track, labelled with its bus id and time), over the terrain; then, on one
// time axis with the fault events as labelled vertical lines, the altitude
// along the track (flown, planned by the route in force, terrain under the
// aircraft, clearance line) and the limits (theta_max, beta_max, available
// power).
//
// Structure a reader (or test) can rely on:
//   <g id="map" uav:...>  <g id="terrain">, <g id="no-fly">,
//                     polyline.flown-track, then on top
//                     polyline.planned-route[uav:route-index (1-based)][uav:route-id][uav:time-s] (one per route),
//                     g#glide (engine out only: polygon.glide-footprint, g.landing-site[uav:name],
//                     polyline.glide-route[uav:which = first | last], g.glide-gate),
//                     g.event-marker[uav:event-index], then on top g.replan-marker
//   <g id="altitude" uav:top-px uav:height-px uav:left-px uav:width-px uav:value-min uav:value-max>
//                     text.panel-title, polygon.terrain-area, polyline.terrain-under-track,
//                     polyline.clearance-under-track, polyline.planned-altitude (one per route
//                     in force), polyline.flown-altitude
//   <g id="limits" uav:time-min-s uav:time-max-s>
//                     g.limits-panel[uav:quantity = theta_max | beta_max | power_available]
//                     each with text.panel-title, polyline.limits-series (one per run of
//                     available samples), line.fault-event[uav:time-s] (one per event and
//                     panel), line.replan-tick[uav:time-s]
//   <g id="legend">
#include <string>
#include <vector>

#include "render/world.hpp"

namespace render {

struct TrackSample {
  double time_s = 0.0;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
};

struct PlannedRoute {
  double time_s = 0.0;  // when the route was adopted
  std::string label;    // e.g. "LIMITS_CHANGED"; optional
  uavexport::LocalRoute waypoints;
  int id = -1;          // the route id on the bus (as the summary and JSON give it); < 0: its index
};

// NaN in a field = not available at that time (drawn as a gap).
struct LimitsSample {
  double time_s = 0.0;
  double theta_max_rad = 0.0;
  double beta_max_rad = 0.0;
  double power_available_w = 0.0;
};

struct FlightEvent {
  double time_s = 0.0;
  std::string label;  // e.g. "power loss 30 %"
};

// An engine-out glide: the landing sites, the footprint at detection, the
// first and the last glide route, the gate and how it ended.
struct GlideSite {
  std::string name;
  double x_m = 0.0;
  double y_m = 0.0;
  bool has_heading = false;
  double heading_rad = 0.0;  // clockwise from north
  double length_m = 0.0;
};
struct GlideView {
  bool present = false;
  std::vector<GlideSite> sites;
  std::vector<std::pair<double, double>> footprint;  // polygon (x, y), may be empty
  uavexport::LocalRoute first_route;
  uavexport::LocalRoute last_route;
  Point3 gate{};
  bool has_gate = false;
  std::string outcome;  // e.g. "gate reached (start strip): height error +17 m"
};

struct FlightScene {
  WorldView world;
  GlideView glide;
  std::string title;
  std::string subtitle;
  Point3 start;
  Point3 goal;
  std::vector<TrackSample> track;    // in time order
  std::vector<PlannedRoute> routes;  // in time order
  std::vector<LimitsSample> limits;  // in time order
  std::vector<FlightEvent> events;
};

struct FlightPictureOptions {
  double map_width_px = 560.0;
  double map_max_height_px = 560.0;
  double chart_width_px = 900.0;
  double panel_height_px = 110.0;
  double contour_interval_m = 0.0;  // 0 = automatic
  std::size_t grid_cells = 240;
};

// Throws std::invalid_argument (clear message) on bad input: non-finite
// positions, times out of order, a route with fewer than 2 points, ...
[[nodiscard]] std::string render_flight_svg(const FlightScene& scene, const FlightPictureOptions& options = {});

// Writes the picture to svg_path (and, if png_path is not empty, a PNG via
// rsvg-convert; an empty svg_path: the PNG only). Throws std::runtime_error
// naming the file on failure.
void write_flight_picture(const FlightScene& scene, const std::string& svg_path, const std::string& png_path = "",
                          const FlightPictureOptions& options = {});

}  // namespace render
