#include "render/flight_picture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "draw_common.hpp"
#include "export/format.hpp"
#include "export/geodetic.hpp"
#include "export/route_export.hpp"
#include "render/png.hpp"
#include "render/scale.hpp"
#include "render/svg.hpp"

namespace render {
namespace {

using detail::ChartAxes;
using detail::MapTransform;
using detail::Symbol;
using uavexport::fixed;

constexpr double kMarginLeft = 78.0;
constexpr double kMapTop = 70.0;
constexpr double kLegendWidth = 330.0;
constexpr const char* kTrackColour = "#111111";
constexpr const char* kEventColour = "#c92a2a";
constexpr double kPanelGap = 30.0;  // between panels: room for the next panel's title

bool finite3(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

void validate(const FlightScene& s, const FlightPictureOptions& o) {
  s.world.validate();
  if (!finite3(s.start.x_m, s.start.y_m, s.start.z_m) || !finite3(s.goal.x_m, s.goal.y_m, s.goal.z_m)) {
    throw std::invalid_argument("flight picture: start or goal is not finite");
  }
  for (std::size_t i = 0; i < s.track.size(); ++i) {
    const TrackSample& t = s.track[i];
    if (!std::isfinite(t.time_s) || !finite3(t.x_m, t.y_m, t.z_m)) {
      throw std::invalid_argument(std::string("flight picture: track sample ") + std::to_string(i) + " is not finite");
    }
    if (i > 0 && t.time_s < s.track[i - 1].time_s) {
      throw std::invalid_argument(std::string("flight picture: track times go backwards at sample ") +
                                  std::to_string(i));
    }
  }
  for (std::size_t i = 0; i < s.routes.size(); ++i) {
    const PlannedRoute& r = s.routes[i];
    if (!std::isfinite(r.time_s) || r.waypoints.size() < 2) {
      throw std::invalid_argument(std::string("flight picture: planned route ") + std::to_string(i + 1) +
                                  " needs a finite time and at least 2 points");
    }
    for (const Point3& p : r.waypoints) {
      if (!finite3(p.x_m, p.y_m, p.z_m)) {
        throw std::invalid_argument(std::string("flight picture: planned route ") + std::to_string(i + 1) +
                                    " has a non-finite point");
      }
    }
  }
  for (std::size_t i = 0; i < s.limits.size(); ++i) {
    if (!std::isfinite(s.limits[i].time_s) || (i > 0 && s.limits[i].time_s < s.limits[i - 1].time_s)) {
      throw std::invalid_argument(std::string("flight picture: limits sample ") + std::to_string(i) +
                                  " has a non-finite or decreasing time");
    }
  }
  for (std::size_t i = 0; i < s.events.size(); ++i) {
    if (!std::isfinite(s.events[i].time_s)) {
      throw std::invalid_argument(std::string("flight picture: event ") + std::to_string(i + 1) +
                                  " has a non-finite time");
    }
  }
  if (!(o.map_width_px >= 200.0 && o.map_width_px <= 8000.0 && o.map_max_height_px >= 200.0 &&
        o.map_max_height_px <= 8000.0 && o.chart_width_px >= 200.0 && o.chart_width_px <= 8000.0 &&
        o.panel_height_px >= 40.0 && o.panel_height_px <= 2000.0)) {
    throw std::invalid_argument("flight picture: sizes out of range");
  }
}

// Track position at time t (linear between samples, clamped to the ends).
bool position_at(const std::vector<TrackSample>& tr, double t, double& x, double& y) {
  if (tr.empty()) {
    return false;
  }
  if (t <= tr.front().time_s) {
    x = tr.front().x_m;
    y = tr.front().y_m;
    return true;
  }
  if (t >= tr.back().time_s) {
    x = tr.back().x_m;
    y = tr.back().y_m;
    return true;
  }
  const auto it =
      std::lower_bound(tr.begin(), tr.end(), t, [](const TrackSample& s, double v) { return s.time_s < v; });
  const TrackSample& b = *it;
  const TrackSample& a = *(it - 1);
  const double span = b.time_s - a.time_s;
  const double f = span > 0.0 ? (t - a.time_s) / span : 0.0;
  x = a.x_m + f * (b.x_m - a.x_m);
  y = a.y_m + f * (b.y_m - a.y_m);
  return true;
}

std::string time_label(double t_s) {
  return std::string("t = ") + fixed(t_s, 1) + " s";
}

// Each route its own look: ten well-separated colours (none the events' red
// or the track's black), then the next dash pattern, so a long flight's
// routes stay apart (30 before anything repeats).
constexpr const char* kRouteColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b",
                                         "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#1a237e"};
constexpr const char* kRouteDashes[] = {"8 4", "2 3", "10 3 2 3"};
constexpr std::size_t kRouteColourCount = std::size(kRouteColours);

std::string route_colour(std::size_t r) { return kRouteColours[r % kRouteColourCount]; }
std::string route_dash(std::size_t r) {
  return kRouteDashes[(r / kRouteColourCount) % std::size(kRouteDashes)];
}
// The name a reader sees: the bus route id (as in the summary and the JSON).
std::string route_name(const FlightScene& s, std::size_t r) {
  const int id = s.routes[r].id;
  return std::string("route ") + std::to_string(id >= 0 ? static_cast<std::size_t>(id) : r);
}

// Panel title above the plot area (never on the data).
void panel_title(SvgDocument& svg, double left, double top, const char* colour, const std::string& text) {
  svg.text_element("text",
                   {{"class", "panel-title"},
                    {"x", num(left)},
                    {"y", num(top - 5.0)},
                    {"font-size", "11"},
                    {"font-weight", "bold"},
                    {"fill", colour}},
                   text);
}

// Altitude of a route under the horizontal position (x, y): the closest
// point of its horizontal polyline, the altitude interpolated along that
// segment (the altitude the route asks for there).
double route_altitude_at(const uavexport::LocalRoute& w, double x, double y) {
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_z = w.front().z_m;
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    const double dx = w[i + 1].x_m - w[i].x_m;
    const double dy = w[i + 1].y_m - w[i].y_m;
    const double l2 = dx * dx + dy * dy;
    double f = l2 > 0.0 ? ((x - w[i].x_m) * dx + (y - w[i].y_m) * dy) / l2 : 0.0;
    f = std::clamp(f, 0.0, 1.0);
    const double ex = w[i].x_m + f * dx - x;
    const double ey = w[i].y_m + f * dy - y;
    const double d2 = ex * ex + ey * ey;
    if (d2 < best_d2) {
      best_d2 = d2;
      best_z = w[i].z_m + f * (w[i + 1].z_m - w[i].z_m);
    }
  }
  return best_z;
}

constexpr const char* kTerrainColour = "#8c6d46";
constexpr const char* kClearanceColour = "#c92a2a";

void draw_event_lines(SvgDocument& svg, const FlightScene& s, const ChartAxes& a, double ptop, double ph,
                      bool labels);

// The altitude panel: flown altitude, the planned altitude of the route in
// force at each track sample, the terrain under the aircraft and the
// clearance line (terrain + the required clearance). Returns its height.
double draw_altitude(SvgDocument& svg, const FlightScene& s, double left, double top, double width, double ph,
                     double t_lo, double t_hi) {
  std::vector<double> terrain(s.track.size());
  std::vector<double> planned(s.track.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<std::size_t> planned_by(s.track.size(), 0);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  auto widen = [&](double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  };
  for (std::size_t i = 0; i < s.track.size(); ++i) {
    const TrackSample& t = s.track[i];
    terrain[i] = s.world.terrain_at(t.x_m, t.y_m);
    widen(terrain[i]);
    widen(terrain[i] + s.world.clearance_m);
    widen(t.z_m);
    // The route in force: the last one adopted at or before this sample.
    for (std::size_t r = s.routes.size(); r-- > 0;) {
      if (s.routes[r].time_s <= t.time_s) {
        planned[i] = route_altitude_at(s.routes[r].waypoints, t.x_m, t.y_m);
        planned_by[i] = r;
        widen(planned[i]);
        break;
      }
    }
  }
  if (!std::isfinite(lo)) {
    lo = s.world.z_min_m;
    hi = s.world.z_max_m;
  }
  lo = std::min(lo, 0.0);
  hi = hi > lo ? hi + 0.08 * (hi - lo) : lo + 1.0;
  const double ystep = round_out(lo, hi, 4);
  const ChartAxes a{left, top, width, ph, t_lo, t_hi, lo, hi};
  svg.open("g", {{"id", "altitude"},
                 {"uav:value-min", num(lo, 6)},
                 {"uav:value-max", num(hi, 6)},
                 {"uav:top-px", num(top, 4)},
                 {"uav:height-px", num(ph, 4)},
                 {"uav:left-px", num(left, 4)},
                 {"uav:width-px", num(width, 4)}});
  detail::draw_chart_axes(svg, a, nice_step(t_hi - t_lo, 10), ystep, "", "m", 1.0, false);
  panel_title(svg, left, top, "#222222",
              "altitude along the track: flown, planned (route in force), terrain under the aircraft, "
              "clearance line (+" + fixed(s.world.clearance_m, 0) + " m)");
  if (!s.track.empty()) {
    std::vector<std::pair<double, double>> area;
    std::vector<std::pair<double, double>> ground;
    std::vector<std::pair<double, double>> clear;
    std::vector<std::pair<double, double>> flown;
    area.emplace_back(a.px(s.track.front().time_s), a.py(lo));
    for (std::size_t i = 0; i < s.track.size(); ++i) {
      const double x = a.px(s.track[i].time_s);
      ground.emplace_back(x, a.py(terrain[i]));
      clear.emplace_back(x, a.py(terrain[i] + s.world.clearance_m));
      flown.emplace_back(x, a.py(s.track[i].z_m));
    }
    area.insert(area.end(), ground.begin(), ground.end());
    area.emplace_back(a.px(s.track.back().time_s), a.py(lo));
    svg.leaf("polygon", {{"class", "terrain-area"}, {"points", points_attr(area)}, {"fill", kTerrainColour},
                         {"fill-opacity", "0.35"}, {"stroke", "none"}});
    svg.leaf("polyline", {{"class", "terrain-under-track"}, {"points", points_attr(ground)}, {"fill", "none"},
                          {"stroke", kTerrainColour}, {"stroke-width", "1.2"}});
    svg.leaf("polyline", {{"class", "clearance-under-track"}, {"points", points_attr(clear)}, {"fill", "none"},
                          {"stroke", kClearanceColour}, {"stroke-width", "1.2"}, {"stroke-dasharray", "5 3"}});
    // Flown altitude wide and light, the planned altitude over it (as on the map).
    svg.leaf("polyline", {{"class", "flown-altitude"}, {"points", points_attr(flown)}, {"fill", "none"},
                          {"stroke", kTrackColour}, {"stroke-width", "4"}, {"stroke-opacity", "0.35"},
                          {"stroke-linejoin", "round"}});
    // One run per route in force, in that route's colour and dashes.
    std::vector<std::pair<double, double>> run;
    std::size_t run_route = 0;
    auto flush = [&]() {
      if (run.size() > 1) {
        svg.leaf("polyline", {{"class", "planned-altitude"},
                              {"uav:route-index", std::to_string(run_route + 1)},
                              {"points", points_attr(run)},
                              {"fill", "none"},
                              {"stroke", route_colour(run_route)},
                              {"stroke-width", "2"},
                              {"stroke-dasharray", route_dash(run_route)}});
      }
      run.clear();
    };
    for (std::size_t i = 0; i < s.track.size(); ++i) {
      if (!std::isfinite(planned[i]) || (!run.empty() && planned_by[i] != run_route)) {
        flush();
      }
      if (std::isfinite(planned[i])) {
        run_route = planned_by[i];
        run.emplace_back(a.px(s.track[i].time_s), a.py(planned[i]));
      }
    }
    flush();
  }
  draw_event_lines(svg, s, a, top, ph, true);
  svg.close("g");
  return ph;
}

struct Quantity {
  const char* key;
  const char* title;
  const char* unit;
  const char* colour;
  double (*get)(const LimitsSample&);
};

constexpr Quantity kQuantities[] = {
    {"theta_max", "theta_max (climb limit)", "deg", "#1f4e9c",
     [](const LimitsSample& s) { return uavexport::rad_to_deg(s.theta_max_rad); }},
    {"beta_max", "beta_max (turn limit)", "deg", "#2b8a3e",
     [](const LimitsSample& s) { return uavexport::rad_to_deg(s.beta_max_rad); }},
    {"power_available", "available power", "kW", "#d9480f",
     [](const LimitsSample& s) { return s.power_available_w / 1000.0; }},
};

void draw_limits(SvgDocument& svg, const FlightScene& s, const FlightPictureOptions& o, double left, double top,
                 double t_lo, double t_hi) {
  const double width = o.chart_width_px;
  const double ph = o.panel_height_px;
  const double gap = kPanelGap;
  svg.open("g", {{"id", "limits"}, {"uav:time-min-s", num(t_lo, 4)}, {"uav:time-max-s", num(t_hi, 4)}});
  const std::size_t nq = std::size(kQuantities);
  for (std::size_t q = 0; q < nq; ++q) {
    const Quantity& Q = kQuantities[q];
    const double ptop = top + static_cast<double>(q) * (ph + gap);
    double lo = std::numeric_limits<double>::infinity();
    double hi = -std::numeric_limits<double>::infinity();
    for (const LimitsSample& ls : s.limits) {
      const double v = Q.get(ls);
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    if (!std::isfinite(lo)) {
      lo = 0.0;
      hi = 1.0;
    }
    lo = std::min(lo, 0.0);
    hi = hi > lo ? hi + 0.1 * (hi - lo) : lo + 1.0;
    const double ystep = round_out(lo, hi, 3);
    const ChartAxes a{left, ptop, width, ph, t_lo, t_hi, lo, hi};
    svg.open("g", {{"class", "limits-panel"},
                   {"uav:quantity", Q.key},
                   {"uav:value-min", num(lo, 6)},
                   {"uav:value-max", num(hi, 6)},
                   {"uav:top-px", num(ptop, 4)},
                   {"uav:height-px", num(ph, 4)}});
    const bool last = q + 1 == nq;
    detail::draw_chart_axes(svg, a, nice_step(t_hi - t_lo, 10), ystep, last ? "time (s)" : "", std::string(Q.unit), 1.0,
                            last);
    panel_title(svg, left, ptop, Q.colour, Q.title);
    // One polyline per run of available samples: a NaN is a gap, not a zero.
    std::vector<std::pair<double, double>> run;
    auto flush = [&]() {
      if (run.size() == 1) {
        svg.leaf("circle", {{"class", "limits-series"},
                            {"cx", num(run[0].first)},
                            {"cy", num(run[0].second)},
                            {"r", "2"},
                            {"fill", Q.colour}});
      } else if (run.size() > 1) {
        detail::draw_polyline(svg, "limits-series", run, Q.colour, "1.8");
      }
      run.clear();
    };
    for (const LimitsSample& ls : s.limits) {
      const double v = Q.get(ls);
      if (std::isfinite(v)) {
        run.emplace_back(a.px(ls.time_s), a.py(v));
      } else {
        flush();
      }
    }
    flush();
    draw_event_lines(svg, s, a, ptop, ph, false);
    svg.close("g");
  }
  svg.close("g");
}

void draw_event_lines(SvgDocument& svg, const FlightScene& s, const ChartAxes& a, double ptop, double ph,
                      bool labels) {
  for (std::size_t r = 0; r < s.routes.size(); ++r) {
    const double x = a.px(s.routes[r].time_s);
    svg.leaf("line", {{"class", "replan-tick"},
                      {"uav:time-s", num(s.routes[r].time_s, 3)},
                      {"x1", num(x)},
                      {"y1", num(ptop + ph - 7.0)},
                      {"x2", num(x)},
                      {"y2", num(ptop + ph)},
                      {"stroke", route_colour(r)},
                      {"stroke-width", "3"}});
  }
  for (std::size_t e = 0; e < s.events.size(); ++e) {
    const double x = a.px(s.events[e].time_s);
    svg.open("line", {{"class", "fault-event"},
                      {"uav:time-s", num(s.events[e].time_s, 3)},
                      {"uav:event-index", std::to_string(e + 1)},
                      {"x1", num(x)},
                      {"y1", num(ptop)},
                      {"x2", num(x)},
                      {"y2", num(ptop + ph)},
                      {"stroke", kEventColour},
                      {"stroke-width", "1.3"},
                      {"stroke-dasharray", "5 3"}});
    svg.text_element(
        "title", {},
        std::string("E") + std::to_string(e + 1) + " " + time_label(s.events[e].time_s) + ": " + s.events[e].label);
    svg.close("line");
    if (labels) {
      // Event labels above the top panel's title row, staggered in two rows.
      const double ly = ptop - 20.0 - (e % 2 == 1 ? 11.0 : 0.0);
      svg.text_element("text",
                       {{"class", "fault-event-label"},
                        {"x", num(x)},
                        {"y", num(ly)},
                        {"text-anchor", "middle"},
                        {"font-size", "10"},
                        {"font-weight", "bold"},
                        {"fill", kEventColour}},
                       std::string("E") + std::to_string(e + 1));
    }
  }
}

}  // namespace

std::string render_flight_svg(const FlightScene& s, const FlightPictureOptions& o) {
  validate(s, o);
  const MapTransform t = detail::fit_map(s.world, kMarginLeft, kMapTop, o.map_width_px, o.map_max_height_px);
  const double legend_x = t.left_px + t.width_px + 34.0;
  const double width = std::max(legend_x + kLegendWidth, kMarginLeft + o.chart_width_px + 24.0);
  // Heading, event labels and the first title above the altitude panel; the
  // altitude panel is taller than a limits panel (it carries four series).
  const double chart_top = kMapTop + t.height_px + 110.0;
  const double alt_h = 1.6 * o.panel_height_px;
  const double chart_h = alt_h + kPanelGap + 3.0 * o.panel_height_px + 2.0 * kPanelGap;
  const double height = chart_top + chart_h + 50.0;

  // Shared time axis over everything that has a time.
  double t_lo = std::numeric_limits<double>::infinity();
  double t_hi = -std::numeric_limits<double>::infinity();
  auto widen = [&](double v) {
    t_lo = std::min(t_lo, v);
    t_hi = std::max(t_hi, v);
  };
  for (const TrackSample& x : s.track) {
    widen(x.time_s);
  }
  for (const LimitsSample& x : s.limits) {
    widen(x.time_s);
  }
  for (const PlannedRoute& x : s.routes) {
    widen(x.time_s);
  }
  for (const FlightEvent& x : s.events) {
    widen(x.time_s);
  }
  if (!std::isfinite(t_lo)) {
    t_lo = 0.0;
    t_hi = 1.0;
  }
  if (!(t_hi > t_lo)) {
    t_hi = t_lo + 1.0;
  }

  SvgDocument svg(width, height);
  detail::open_map_page(svg,
                        {"uav-sim flight picture; generated, deterministic", width, height, kMarginLeft,
                         s.title.empty() ? "Flight" : s.title, s.subtitle},
                        s.world, t);
  const detail::TerrainLegend tl = detail::draw_terrain(svg, s.world, t, o.contour_interval_m, o.grid_cells);
  detail::draw_no_fly(svg, s.world, t);
  svg.open("g", {{"id", "routes"}, {"clip-path", "url(#map-clip)"}});
  // The flown track first, wide and light, so that the planned routes drawn
  // over it stay visible where the aircraft flew them exactly.
  if (!s.track.empty()) {
    std::vector<std::pair<double, double>> pts;
    pts.reserve(s.track.size());
    for (const TrackSample& x : s.track) {
      pts.emplace_back(t.px(x.x_m), t.py(x.y_m));
    }
    svg.leaf("polyline", {{"class", "flown-track"},
                          {"uav:samples", std::to_string(s.track.size())},
                          {"points", points_attr(pts)},
                          {"fill", "none"},
                          {"stroke", kTrackColour},
                          {"stroke-width", "4"},
                          {"stroke-opacity", "0.35"},
                          {"stroke-linejoin", "round"}});
  }
  for (std::size_t r = 0; r < s.routes.size(); ++r) {
    std::vector<std::pair<double, double>> pts;
    for (const Point3& p : s.routes[r].waypoints) {
      pts.emplace_back(t.px(p.x_m), t.py(p.y_m));
    }
    svg.open("polyline", {{"class", "planned-route"},
                          {"uav:route-index", std::to_string(r + 1)},
                          {"uav:route-id", std::to_string(s.routes[r].id >= 0 ? s.routes[r].id : static_cast<int>(r))},
                          {"uav:time-s", num(s.routes[r].time_s, 3)},
                          {"points", points_attr(pts)},
                          {"fill", "none"},
                          {"stroke", route_colour(r)},
                          {"stroke-width", "2"},
                          {"stroke-dasharray", route_dash(r)},
                          {"stroke-opacity", "0.95"}});
    svg.text_element("title", {},
                     route_name(s, r) + ", " + time_label(s.routes[r].time_s) +
                         (s.routes[r].label.empty() ? "" : std::string(" (") + s.routes[r].label + ")"));
    svg.close("polyline");
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      svg.leaf("circle", {{"cx", num(pts[i].first)},
                          {"cy", num(pts[i].second)},
                          {"r", "3"},
                          {"fill", "#ffffff"},
                          {"stroke", route_colour(r)},
                          {"stroke-width", "1.3"}});
    }
  }
  if (s.glide.present) {
    svg.open("g", {{"id", "glide"}});
    if (s.glide.footprint.size() >= 3) {
      std::vector<std::pair<double, double>> fp;
      for (const auto& q : s.glide.footprint) {
        fp.emplace_back(t.px(q.first), t.py(q.second));
      }
      svg.open("polygon", {{"class", "glide-footprint"},
                           {"points", points_attr(fp)},
                           {"fill", "#2e7d32"},
                           {"fill-opacity", "0.10"},
                           {"stroke", "#2e7d32"},
                           {"stroke-width", "1.2"},
                           {"stroke-dasharray", "3 3"}});
      svg.text_element("title", {}, "glide footprint at the detection (the clearance kept)");
      svg.close("polygon");
    }
    for (const GlideSite& site : s.glide.sites) {
      const double cx = t.px(site.x_m);
      const double cy = t.py(site.y_m);
      svg.open("g", {{"class", "landing-site"}, {"uav:name", site.name}});
      if (site.has_heading) {
        // The runway as a thick line along its heading (clockwise from north).
        const double hx = 0.5 * site.length_m * std::sin(site.heading_rad);
        const double hy = 0.5 * site.length_m * std::cos(site.heading_rad);
        svg.leaf("line", {{"x1", num(t.px(site.x_m - hx))},
                          {"y1", num(t.py(site.y_m - hy))},
                          {"x2", num(t.px(site.x_m + hx))},
                          {"y2", num(t.py(site.y_m + hy))},
                          {"stroke", "#212121"},
                          {"stroke-width", "4"}});
      } else {
        svg.leaf("circle", {{"cx", num(cx)}, {"cy", num(cy)}, {"r", "5"}, {"fill", "none"}, {"stroke", "#212121"},
                            {"stroke-width", "2"}});
      }
      svg.text_element("text", {{"x", num(cx + 7.0)}, {"y", num(cy - 6.0)}, {"font-size", "10"}}, site.name);
      svg.close("g");
    }
    const auto route_line = [&](const uavexport::LocalRoute& r, const char* which, const char* colour,
                                const char* dash) {
      if (r.size() < 2) {
        return;
      }
      std::vector<std::pair<double, double>> rp;
      for (const Point3& p : r) {
        rp.emplace_back(t.px(p.x_m), t.py(p.y_m));
      }
      svg.leaf("polyline", {{"class", "glide-route"},
                            {"uav:which", which},
                            {"points", points_attr(rp)},
                            {"fill", "none"},
                            {"stroke", colour},
                            {"stroke-width", "2.4"},
                            {"stroke-dasharray", dash}});
    };
    route_line(s.glide.first_route, "first", "#c62828", "6 3");
    route_line(s.glide.last_route, "last", "#6a1b9a", "2 2");
    if (s.glide.has_gate) {
      const double gx = t.px(s.glide.gate.x_m);
      const double gy = t.py(s.glide.gate.y_m);
      svg.open("g", {{"class", "glide-gate"}});
      svg.leaf("rect", {{"x", num(gx - 5.0)}, {"y", num(gy - 5.0)}, {"width", "10"}, {"height", "10"},
                        {"fill", "#ffeb3b"}, {"stroke", "#212121"}, {"stroke-width", "1.5"}});
      svg.text_element("text", {{"x", num(gx + 8.0)}, {"y", num(gy + 14.0)}, {"font-size", "10"}}, "gate: " + s.glide.outcome);
      svg.close("g");
    }
    svg.close("g");
  }
  for (std::size_t e = 0; e < s.events.size(); ++e) {
    double x = 0.0;
    double y = 0.0;
    if (!position_at(s.track, s.events[e].time_s, x, y)) {
      continue;
    }
    const double px = t.px(x);
    const double py = t.py(y);
    svg.open("g", {{"class", "event-marker"}, {"uav:event-index", std::to_string(e + 1)}});
    svg.text_element(
        "title", {},
        std::string("E") + std::to_string(e + 1) + " " + time_label(s.events[e].time_s) + ": " + s.events[e].label);
    svg.leaf("circle", {{"cx", num(px)},
                        {"cy", num(py)},
                        {"r", "9"},
                        {"fill", "none"},
                        {"stroke", kEventColour},
                        {"stroke-width", "2"}});
    detail::halo_text(svg,
                      {{"x", num(px - 12.0)},
                       {"y", num(py + 16.0)},
                       {"text-anchor", "end"},
                       {"font-size", "10"},
                       {"font-weight", "bold"},
                       {"fill", kEventColour}},
                      std::string("E") + std::to_string(e + 1));
    svg.close("g");
  }
  // Where the aircraft was at each replan: drawn after the event markers, as
  // a replan often follows an event at once (same place).
  for (std::size_t r = 0; r < s.routes.size(); ++r) {
    double x = 0.0;
    double y = 0.0;
    if (!position_at(s.track, s.routes[r].time_s, x, y)) {
      x = s.routes[r].waypoints.front().x_m;
      y = s.routes[r].waypoints.front().y_m;
    }
    const double px = t.px(x);
    const double py = t.py(y);
    svg.open("g", {{"class", "replan-marker"}, {"uav:route-index", std::to_string(r + 1)}});
    svg.text_element("title", {},
                     route_name(s, r) + " adopted at " + time_label(s.routes[r].time_s));
    PathData d;
    d.move_to(px, py - 7.0).line_to(px + 7.0, py).line_to(px, py + 7.0).line_to(px - 7.0, py).close();
    svg.leaf("path", {{"d", d.str()}, {"fill", route_colour(r)}, {"stroke", "#ffffff"}, {"stroke-width", "1.2"}});
    svg.close("g");
  }
  svg.close("g");
  detail::close_map(svg, s.world, t, s.start, "start", s.goal, "goal");

  svg.open("g", {{"id", "legend"}});
  const double bar_h = std::min(150.0, std::max(100.0, t.height_px - 380.0));
  double y = detail::draw_terrain_colour_bar(svg, tl, legend_x, kMapTop + 4.0, bar_h);
  y += 6.0;
  y = detail::legend_entry(svg, legend_x, y, Symbol::kLine, "#a0a0a0",  // the track is drawn light, under the routes
                           std::string("flown track (") + std::to_string(s.track.size()) + " samples)");
  for (std::size_t r = 0; r < s.routes.size(); ++r) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kDashedLine, route_colour(r),
                             route_name(s, r) + ", " + time_label(s.routes[r].time_s) +
                                 (s.routes[r].label.empty() ? "" : std::string(" (") + s.routes[r].label + ")"));
  }
  if (!s.routes.empty()) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kDiamond, route_colour(0),
                             "where a route was adopted (its colour)");
  }
  if (!s.events.empty()) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kRing, kEventColour, "where an event happened (E1 ...)");
  }
  y = detail::legend_entry(svg, legend_x, y, Symbol::kStart, "", "start");
  y = detail::legend_entry(svg, legend_x, y, Symbol::kGoal, "", "goal");
  if (!s.world.no_fly.empty()) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kNoFly, "", "no-fly zone (altitudes)");
  }
  if (!s.events.empty()) {
    y += 6.0;
    detail::legend_heading(svg, legend_x, y, "Events");
    y += 17.0;
    for (std::size_t e = 0; e < s.events.size(); ++e) {
      svg.text_element(
          "text",
          {{"class", "event-legend"}, {"x", num(legend_x)}, {"y", num(y)}, {"font-size", "11"}, {"fill", kEventColour}},
          std::string("E") + std::to_string(e + 1) + "  " + time_label(s.events[e].time_s) + "  " + s.events[e].label);
      y += 16.0;
    }
  }
  svg.close("g");

  svg.text_element("text",
                   {{"x", num(kMarginLeft)},
                    {"y", num(chart_top - 48.0)},
                    {"font-size", "13"},
                    {"font-weight", "bold"},
                    {"fill", "#222222"}},
                   "Along the flight: altitude and limits over time");
  draw_altitude(svg, s, kMarginLeft, chart_top, o.chart_width_px, alt_h, t_lo, t_hi);
  draw_limits(svg, s, o, kMarginLeft, chart_top + alt_h + kPanelGap, t_lo, t_hi);
  svg.close("g");
  return svg.finish();
}

void write_flight_picture(const FlightScene& scene, const std::string& svg_path, const std::string& png_path,
                          const FlightPictureOptions& options) {
  write_svg_and_png(render_flight_svg(scene, options), svg_path, png_path);
}

}  // namespace render
