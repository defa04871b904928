#pragma once
// The campaign picture (uav-sim --campaign --svg): the outcome rates of each
// policy with their 95 % confidence intervals, and a few example flights
// where the policies differ: each a map (terrain, start, goal, the planned
// routes and flown tracks of every policy) and the height above the terrain
// over time (the required clearance and the ground marked).
//
// Structure a reader (or test) can rely on:
//   <g id="rates">     g.rate-chart[uav:outcome-group = goal | failures]
//                        g.rate-bar[uav:outcome][uav:series][uav:count][uav:n]
//                          rect.bar, line.ci (the interval's whisker)
//   <g id="examples">  g.example[uav:index] with g.example-map and g.example-clearance,
//                        polyline.flown-track[uav:series] and polyline.clearance[uav:series]
//   <g id="legend">
#include <cstddef>
#include <string>
#include <vector>

#include "render/flight_picture.hpp"
#include "render/world.hpp"

namespace render {

// A proportion and its confidence interval (fractions 0..1).
struct CampaignRate {
  std::size_t count = 0;
  std::size_t n = 0;
  double lo = 0.0;
  double hi = 0.0;
};

struct CampaignOutcome {
  std::string name;                  // e.g. "ground contact"
  std::vector<CampaignRate> series;  // one per series (policy), in series order
};

struct CampaignFlight {
  std::vector<TrackSample> track;              // in time order; may be empty (not flown)
  std::vector<uavexport::LocalRoute> routes;   // planned routes, in the order flown
  std::string note;                            // e.g. "ground contact at 143 s"
};

struct CampaignExample {
  std::string title;
  std::string subtitle;
  WorldView world;
  Point3 start;
  Point3 goal;
  std::vector<CampaignFlight> flights;  // one per series
};

struct CampaignScene {
  std::string title;
  std::string subtitle;
  std::vector<std::string> series;   // e.g. "engine-aware", "design-point", "generic"
  std::vector<std::string> colours;  // "#rrggbb", one per series
  CampaignOutcome goal;              // drawn on a 0-100 % axis
  std::vector<CampaignOutcome> failures;  // drawn on a shared axis scaled to the largest interval
  std::vector<CampaignExample> examples;
};

// Throws std::invalid_argument (clear message) on bad input: no series, a
// colour or rate list of the wrong length, an interval outside [0, 1] or not
// around its count / n, a non-finite track sample, times out of order.
[[nodiscard]] std::string render_campaign_svg(const CampaignScene& scene);

// Writes the picture to svg_path (empty: no SVG) and, if png_path is not
// empty, a PNG via rsvg-convert (render::write_svg_and_png). Throws
// std::runtime_error naming the file on failure.
void write_campaign_picture(const CampaignScene& scene, const std::string& svg_path, const std::string& png_path = "");

}  // namespace render
