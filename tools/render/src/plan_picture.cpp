#include "render/plan_picture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "draw_common.hpp"
#include "export/format.hpp"
#include "export/geodetic.hpp"
#include "export/route_geometry.hpp"
#include "render/route_shapes.hpp"
#include "render/scale.hpp"
#include "render/svg.hpp"

namespace render {
namespace {

using detail::ChartAxes;
using detail::MapTransform;
using detail::Symbol;
using uavexport::fixed;
using uavexport::fixed_trim;
using uavexport::rad_to_deg;

constexpr const char* kRouteColour = "#1f4e9c";
constexpr const char* kArcColour = "#f08c00";
constexpr const char* kSkipColour = "#c92a2a";
constexpr const char* kClearanceColour = "#e03131";
constexpr const char* kRoadmapColour = "#495057";
constexpr double kMarginLeft = 78.0;
constexpr double kMapTop = 70.0;
constexpr double kLegendWidth = 250.0;

bool finite_point(const Point3& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.z_m);
}

void validate(const PlanScene& s, const PlanPictureOptions& o) {
  s.world.validate();
  if (!finite_point(s.start) || !finite_point(s.goal)) {
    throw std::invalid_argument("plan picture: start or goal is not finite");
  }
  for (std::size_t i = 0; i < s.route.size(); ++i) {
    if (!finite_point(s.route[i])) {
      throw std::invalid_argument(std::string("plan picture: route point ") + std::to_string(i) + " is not finite");
    }
  }
  if (s.route.size() == 1) {
    throw std::invalid_argument("plan picture: a route needs at least a start and a goal");
  }
  if (!std::isnan(s.turn_radius_m) && !(std::isfinite(s.turn_radius_m) && s.turn_radius_m > 0.0)) {
    throw std::invalid_argument("plan picture: turn radius must be > 0 (or NaN for none)");
  }
  for (std::size_t i = 0; i < s.roadmap.nodes.size(); ++i) {
    if (!finite_point(s.roadmap.nodes[i])) {
      throw std::invalid_argument(std::string("plan picture: roadmap node ") + std::to_string(i) + " is not finite");
    }
  }
  for (const auto& [a, b] : s.roadmap.edges) {
    if (a >= s.roadmap.nodes.size() || b >= s.roadmap.nodes.size()) {
      throw std::invalid_argument(std::string("plan picture: roadmap edge ") + std::to_string(a) + "-" +
                                  std::to_string(b) + " refers to a missing node");
    }
  }
  if (!(o.map_width_px >= 200.0 && o.map_width_px <= 8000.0) ||
      !(o.map_max_height_px >= 200.0 && o.map_max_height_px <= 8000.0) ||
      !(o.profile_height_px >= 80.0 && o.profile_height_px <= 4000.0)) {
    throw std::invalid_argument("plan picture: map 200..8000 px, profile 80..4000 px");
  }
  if (!(o.profile_step_m > 0.0) || !std::isfinite(o.profile_step_m) || std::isnan(o.contour_interval_m) ||
      o.contour_interval_m < 0.0) {
    throw std::invalid_argument("plan picture: profile step must be > 0 and contour interval >= 0");
  }
}

std::string point_tooltip(const std::string& name, const Point3& p) {
  return name + ": x " + fixed(p.x_m, 1) + " m, y " + fixed(p.y_m, 1) + " m, z " + fixed(p.z_m, 1) + " m";
}

void draw_roadmap(SvgDocument& svg, const Roadmap& r, const MapTransform& t) {
  svg.open("g", {{"id", "roadmap"}, {"clip-path", "url(#map-clip)"}});
  PathData edges;
  for (const auto& [a, b] : r.edges) {
    edges.move_to(t.px(r.nodes[a].x_m), t.py(r.nodes[a].y_m)).line_to(t.px(r.nodes[b].x_m), t.py(r.nodes[b].y_m));
  }
  if (!edges.empty()) {
    svg.leaf("path", {{"class", "roadmap-edges"},
                      {"uav:count", std::to_string(r.edges.size())},
                      {"d", edges.str()},
                      {"fill", "none"},
                      {"stroke", kRoadmapColour},
                      {"stroke-opacity", "0.12"},
                      {"stroke-width", "0.5"}});
  }
  // Nodes as tiny squares in one path (a circle per node would bloat the file).
  PathData nodes;
  for (const Point3& n : r.nodes) {
    const double x = t.px(n.x_m);
    const double y = t.py(n.y_m);
    nodes.move_to(x - 1.2, y - 1.2)
        .line_to(x + 1.2, y - 1.2)
        .line_to(x + 1.2, y + 1.2)
        .line_to(x - 1.2, y + 1.2)
        .close();
  }
  if (!nodes.empty()) {
    svg.leaf("path", {{"class", "roadmap-nodes"},
                      {"uav:count", std::to_string(r.nodes.size())},
                      {"d", nodes.str()},
                      {"fill", kRoadmapColour},
                      {"fill-opacity", "0.55"}});
  }
  svg.close("g");
}

struct RouteStats {
  double length_3d_m = 0.0;
  double max_climb_deg = 0.0;
  double max_turn_deg = 0.0;
  std::size_t arcs_skipped = 0;
};

RouteStats draw_route(SvgDocument& svg, const PlanScene& s, const MapTransform& t) {
  RouteStats st;
  const auto& r = s.route;
  st.length_3d_m = uavexport::route_length_3d_m(r);
  for (std::size_t i = 1; i < r.size(); ++i) {
    st.max_climb_deg = std::max(st.max_climb_deg, std::fabs(rad_to_deg(uavexport::climb_angle_rad(r[i - 1], r[i]))));
  }
  for (std::size_t i = 1; i + 1 < r.size(); ++i) {
    st.max_turn_deg =
        std::max(st.max_turn_deg, std::fabs(rad_to_deg(uavexport::turn_angle_rad(r[i - 1], r[i], r[i + 1]))));
  }
  svg.open("g", {{"id", "route"}});
  std::vector<std::pair<double, double>> pts;
  pts.reserve(r.size());
  for (const Point3& p : r) {
    pts.emplace_back(t.px(p.x_m), t.py(p.y_m));
  }
  detail::draw_polyline(svg, "route", pts, kRouteColour, "2");
  if (std::isfinite(s.turn_radius_m)) {
    const double rpx = s.turn_radius_m * t.px_per_m;
    for (const TurnArc& a : fly_by_arcs(r, s.turn_radius_m)) {
      const std::string turn_deg = fixed(rad_to_deg(a.turn_rad), 2);
      if (a.fits) {
        PathData d;
        // A left turn (counter-clockwise on the map) is the negative-angle sweep in SVG's y-down space.
        d.move_to(t.px(a.start_x_m), t.py(a.start_y_m))
            .arc_to(rpx, false, a.turn_rad < 0.0, t.px(a.end_x_m), t.py(a.end_y_m));
        svg.open("path", {{"class", "turn-arc"},
                          {"uav:waypoint", std::to_string(a.waypoint)},
                          {"uav:turn-deg", turn_deg},
                          {"d", d.str()},
                          {"fill", "none"},
                          {"stroke", kArcColour},
                          {"stroke-width", "3.5"},
                          {"stroke-linecap", "round"}});
        svg.text_element("title", {},
                         std::string("waypoint ") + std::to_string(a.waypoint) + ": turn " + turn_deg + " deg, arc r " +
                             fixed(s.turn_radius_m, 0) + " m, tangent " + fixed(a.tangent_distance_m, 0) +
                             " m before and after");
        svg.close("path");
      } else {
        ++st.arcs_skipped;
        const double x = t.px(r[a.waypoint].x_m);
        const double y = t.py(r[a.waypoint].y_m);
        svg.open(
            "g",
            {{"class", "turn-arc-skipped"}, {"uav:waypoint", std::to_string(a.waypoint)}, {"uav:turn-deg", turn_deg}});
        const std::string need =
            std::isfinite(a.tangent_distance_m) ? fixed(a.tangent_distance_m, 0) + " m" : "infinite";
        svg.text_element("title", {},
                         std::string("waypoint ") + std::to_string(a.waypoint) + ": turn " + turn_deg +
                             " deg, an arc of r " + fixed(s.turn_radius_m, 0) + " m needs " + need +
                             " on each leg and does not fit");
        PathData cross;
        cross.move_to(x - 11.0, y - 11.0)
            .line_to(x + 11.0, y + 11.0)
            .move_to(x + 11.0, y - 11.0)
            .line_to(x - 11.0, y + 11.0);
        svg.leaf("path", {{"d", cross.str()}, {"stroke", kSkipColour}, {"stroke-width", "2.5"}});
        svg.close("g");
      }
    }
  }
  for (std::size_t i = 1; i + 1 < r.size(); ++i) {
    const double x = t.px(r[i].x_m);
    const double y = t.py(r[i].y_m);
    std::string tip = point_tooltip(std::string("waypoint ") + std::to_string(i), r[i]);
    tip += std::string(", climb into it ") + fixed(rad_to_deg(uavexport::climb_angle_rad(r[i - 1], r[i])), 2) +
           " deg, turn " + fixed(rad_to_deg(uavexport::turn_angle_rad(r[i - 1], r[i], r[i + 1])), 2) + " deg";
    svg.open("g", {{"class", "waypoint"}, {"uav:index", std::to_string(i)}});
    svg.text_element("title", {}, tip);
    svg.leaf("circle", {{"cx", num(x)},
                        {"cy", num(y)},
                        {"r", "8"},
                        {"fill", "#ffffff"},
                        {"stroke", kRouteColour},
                        {"stroke-width", "1.5"}});
    detail::centred_label(svg, x, y + 3.8, "10", kRouteColour, std::to_string(i));
    svg.close("g");
  }
  svg.close("g");
  return st;
}

void draw_profile(SvgDocument& svg, const PlanScene& s, const PlanPictureOptions& o, double left, double top,
                  double width) {
  const double height = o.profile_height_px;
  svg.text_element(
      "text",
      {{"x", num(left)}, {"y", num(top - 12.0)}, {"font-size", "13"}, {"font-weight", "bold"}, {"fill", "#222222"}},
      "Altitude profile along the route");
  if (s.route.size() < 2) {
    svg.open("g", {{"id", "profile"}, {"uav:empty", "true"}});
    ChartAxes a{left, top, width, height, 0.0, 1.0, 0.0, 1.0};
    svg.leaf("rect", {{"x", num(a.left_px)},
                      {"y", num(a.top_px)},
                      {"width", num(width)},
                      {"height", num(height)},
                      {"fill", "#f8f9fa"},
                      {"stroke", "#222222"}});
    svg.text_element("text",
                     {{"x", num(left + width / 2.0)},
                      {"y", num(top + height / 2.0)},
                      {"text-anchor", "middle"},
                      {"font-size", "13"},
                      {"fill", "#c92a2a"}},
                     "no route");
    svg.close("g");
    return;
  }
  const std::vector<ProfileSample> smp = sample_profile(s.route, s.world, o.profile_step_m);
  const double total = smp.back().distance_m;
  const double clearance = s.world.clearance_m;
  double lo = 0.0;
  double hi = 0.0;
  for (const ProfileSample& p : smp) {
    lo = std::min(lo, p.terrain_z_m);
    hi = std::max({hi, p.route_z_m, p.terrain_z_m + clearance});
  }
  // No-fly intervals along the track (ground track inside the circle).
  struct Interval {
    double d0, d1;
    std::size_t zone;
  };
  std::vector<Interval> nfz;
  for (std::size_t zi = 0; zi < s.world.no_fly.size(); ++zi) {
    const NoFlyZone& z = s.world.no_fly[zi];
    bool inside = false;
    double d0 = 0.0;
    for (const ProfileSample& p : smp) {
      const bool in = std::hypot(p.x_m - z.x_m, p.y_m - z.y_m) <= z.radius_m;
      if (in && !inside) {
        d0 = p.distance_m;
      } else if (!in && inside) {
        nfz.push_back({d0, p.distance_m, zi});
      }
      inside = in;
    }
    if (inside) {
      nfz.push_back({d0, total, zi});
    }
    if (!nfz.empty() && nfz.back().zone == zi) {
      hi = std::max(hi, z.top_m);
    }
  }
  hi = lo + (hi - lo) * 1.08;
  const double y_step = round_out(lo, hi, 6);
  const double x_hi = total > 0.0 ? total : 1.0;
  const ChartAxes a{left, top, width, height, 0.0, x_hi, lo, hi};

  svg.open("g", {{"id", "profile"},
                 {"uav:left-px", num(left, 4)},
                 {"uav:top-px", num(top, 4)},
                 {"uav:width-px", num(width, 4)},
                 {"uav:height-px", num(height, 4)},
                 {"uav:distance-max-m", num(x_hi, 4)},
                 {"uav:altitude-min-m", num(lo, 4)},
                 {"uav:altitude-max-m", num(hi, 4)}});
  svg.open("defs");
  svg.open("clipPath", {{"id", "profile-clip"}});
  // A little wider than the axes so the start/goal markers on the frame stay whole.
  svg.leaf(
      "rect",
      {{"x", num(left - 10.0)}, {"y", num(top - 14.0)}, {"width", num(width + 20.0)}, {"height", num(height + 14.0)}});
  svg.close("clipPath");
  svg.close("defs");
  svg.leaf("rect",
           {{"x", num(left)}, {"y", num(top)}, {"width", num(width)}, {"height", num(height)}, {"fill", "#f4f8fb"}});
  detail::draw_chart_axes(svg, a, nice_step(x_hi, 10), y_step, "horizontal distance along the route (km)",
                          "altitude (m)", 1e-3, true);
  svg.open("g", {{"clip-path", "url(#profile-clip)"}});
  for (const Interval& iv : nfz) {
    const NoFlyZone& z = s.world.no_fly[iv.zone];
    const double top_m = std::min(z.top_m, hi);
    const double bottom_m = lo;  // a zone reaches down to the ground
    const std::string name = std::string("NFZ ") + std::to_string(iv.zone + 1);
    // Does the route itself fly through the zone (not just over or under it)?
    bool entered = false;
    for (const ProfileSample& p : smp) {
      if (p.distance_m >= iv.d0 && p.distance_m <= iv.d1 && std::hypot(p.x_m - z.x_m, p.y_m - z.y_m) <= z.radius_m &&
          p.route_z_m <= z.top_m) {
        entered = true;
        break;
      }
    }
    svg.open("g", {{"class", entered ? "profile-nofly violated" : "profile-nofly"}});
    svg.text_element("title", {},
                     name + " under the route from " + detail::km_label(iv.d0) + " to " + detail::km_label(iv.d1) +
                         " km" + (entered ? "; the route flies through it" : ""));
    svg.leaf("rect", {{"x", num(a.px(iv.d0))},
                      {"y", num(a.py(top_m))},
                      {"width", num(a.px(iv.d1) - a.px(iv.d0))},
                      {"height", num(a.py(bottom_m) - a.py(top_m))},
                      {"fill", "#e03131"},
                      {"fill-opacity", "0.14"},
                      {"stroke", "#c92a2a"},
                      {"stroke-dasharray", "4 3"}});
    svg.text_element("text",
                     {{"x", num(a.px(0.5 * (iv.d0 + iv.d1)))},
                      {"y", num(a.py(top_m) + 12.0)},
                      {"text-anchor", "middle"},
                      {"font-size", "10"},
                      {"fill", "#a61e4d"}},
                     entered ? name + ": ROUTE INSIDE" : name);
    svg.close("g");
  }
  std::vector<std::pair<double, double>> area;
  std::vector<std::pair<double, double>> terrain;
  std::vector<std::pair<double, double>> clear;
  area.emplace_back(a.px(0.0), a.py(lo));
  double min_margin = std::numeric_limits<double>::infinity();
  double min_margin_d = 0.0;
  for (const ProfileSample& p : smp) {
    area.emplace_back(a.px(p.distance_m), a.py(p.terrain_z_m));
    terrain.emplace_back(a.px(p.distance_m), a.py(p.terrain_z_m));
    clear.emplace_back(a.px(p.distance_m), a.py(p.terrain_z_m + clearance));
    const double m = p.route_z_m - (p.terrain_z_m + clearance);
    if (m < min_margin) {
      min_margin = m;
      min_margin_d = p.distance_m;
    }
  }
  area.emplace_back(a.px(total), a.py(lo));
  svg.leaf("polygon", {{"class", "profile-terrain-area"},
                       {"points", points_attr(area)},
                       {"fill", "#b08860"},
                       {"fill-opacity", "0.55"},
                       {"stroke", "none"}});
  svg.leaf("polyline", {{"class", "profile-terrain"},
                        {"uav:samples", std::to_string(terrain.size())},
                        {"points", points_attr(terrain)},
                        {"fill", "none"},
                        {"stroke", "#6b4f2e"},
                        {"stroke-width", "1.5"}});
  svg.leaf("polyline", {{"class", "profile-clearance"},
                        {"uav:clearance-m", fixed_trim(clearance, 3)},
                        {"points", points_attr(clear)},
                        {"fill", "none"},
                        {"stroke", kClearanceColour},
                        {"stroke-width", "1.3"},
                        {"stroke-dasharray", "6 4"}});
  std::vector<std::pair<double, double>> route_pts;
  double d = 0.0;
  for (std::size_t i = 0; i < s.route.size(); ++i) {
    if (i > 0) {
      d += uavexport::horizontal_length_m(s.route[i - 1], s.route[i]);
    }
    route_pts.emplace_back(a.px(d), a.py(s.route[i].z_m));
  }
  detail::draw_polyline(svg, "profile-route", route_pts, kRouteColour, "2.2");
  for (std::size_t i = 0; i < route_pts.size(); ++i) {
    const bool end = i == 0 || i + 1 == route_pts.size();
    const std::string label = i == 0 ? "S" : (i + 1 == route_pts.size() ? "G" : std::to_string(i));
    svg.open("g", {{"class", "profile-waypoint"}, {"uav:index", std::to_string(i)}});
    svg.text_element(
        "title", {},
        point_tooltip(i == 0 ? "start" : (end ? "goal" : std::string("waypoint ") + std::to_string(i)), s.route[i]));
    svg.leaf("circle", {{"cx", num(route_pts[i].first)},
                        {"cy", num(route_pts[i].second)},
                        {"r", "3.5"},
                        {"fill", end ? (i == 0 ? "#2b8a3e" : "#c92a2a") : "#ffffff"},
                        {"stroke", kRouteColour},
                        {"stroke-width", "1.3"}});
    svg.text_element("text",
                     {{"x", num(route_pts[i].first)},
                      {"y", num(route_pts[i].second - 7.0)},
                      {"text-anchor", "middle"},
                      {"font-size", "10"},
                      {"fill", kRouteColour}},
                     label);
    svg.close("g");
  }
  svg.close("g");
  // Where the route comes closest to the clearance line.
  const bool violated = min_margin < 0.0;
  const std::string text = violated ? std::string("CLEARANCE VIOLATED: ") + fixed(-min_margin, 1) +
                                          " m below the clearance line at " + detail::km_label(min_margin_d) + " km"
                                    : std::string("closest approach to the clearance line: ") + fixed(min_margin, 1) +
                                          " m at " + detail::km_label(min_margin_d) + " km";
  svg.open("g", {{"class", violated ? "profile-min-margin violated" : "profile-min-margin"},
                 {"uav:min-margin-m", fixed(min_margin, 3)}});
  svg.leaf("line", {{"x1", num(a.px(min_margin_d))},
                    {"y1", num(a.top_px)},
                    {"x2", num(a.px(min_margin_d))},
                    {"y2", num(a.top_px + a.height_px)},
                    {"stroke", violated ? "#c92a2a" : "#868e96"},
                    {"stroke-dasharray", "2 3"},
                    {"stroke-width", "1"}});
  svg.text_element("text",
                   {{"x", num(left + 8.0)},
                    {"y", num(top + 16.0)},
                    {"font-size", "11"},
                    {"fill", violated ? "#c92a2a" : "#343a40"},
                    {"font-weight", violated ? "bold" : "normal"}},
                   text);
  svg.close("g");
  svg.close("g");
}

}  // namespace

std::string render_plan_svg(const PlanScene& s, const PlanPictureOptions& o) {
  validate(s, o);
  const MapTransform t = detail::fit_map(s.world, kMarginLeft, kMapTop, o.map_width_px, o.map_max_height_px);
  const double legend_x = t.left_px + t.width_px + 34.0;
  const double width = legend_x + kLegendWidth;
  const double profile_top = kMapTop + t.height_px + 78.0;
  const double profile_width = width - kMarginLeft - 24.0;
  const double height = profile_top + o.profile_height_px + 52.0;

  SvgDocument svg(width, height);
  detail::open_map_page(svg,
                        {"uav-plan plan picture; generated, deterministic", width, height, kMarginLeft,
                         s.title.empty() ? "Planned route" : s.title, s.subtitle},
                        s.world, t);
  const detail::TerrainLegend tl = detail::draw_terrain(svg, s.world, t, o.contour_interval_m, o.grid_cells);
  const bool roadmap = o.show_roadmap && !s.roadmap.nodes.empty();
  if (roadmap) {
    draw_roadmap(svg, s.roadmap, t);
  }
  detail::draw_no_fly(svg, s.world, t);
  RouteStats rs;
  if (s.route.size() >= 2) {
    rs = draw_route(svg, s, t);
  }
  detail::close_map(svg, s.world, t, s.start, point_tooltip("start", s.start), s.goal, point_tooltip("goal", s.goal));

  // Legend column.
  svg.open("g", {{"id", "legend"}});
  const double bar_h = std::min(220.0, std::max(120.0, t.height_px - 330.0));
  double y = detail::draw_terrain_colour_bar(svg, tl, legend_x, kMapTop + 4.0, bar_h);
  y += 6.0;
  detail::legend_heading(svg, legend_x, y, "Map");
  y += 18.0;
  if (s.route.size() >= 2) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kLine, kRouteColour,
                             std::string("route, ") + std::to_string(s.route.size() - 1) + " legs, " +
                                 detail::km_label(rs.length_3d_m) + " km (3-D)");
    if (std::isfinite(s.turn_radius_m)) {
      y = detail::legend_entry(svg, legend_x, y, Symbol::kArc, kArcColour,
                               std::string("turn arc, r_min = ") + fixed(s.turn_radius_m, 0) + " m");
      if (rs.arcs_skipped > 0) {
        y = detail::legend_entry(svg, legend_x, y, Symbol::kCross, kSkipColour,
                                 std::string("arc does not fit (") + std::to_string(rs.arcs_skipped) + ")");
      }
    }
    y = detail::legend_entry(svg, legend_x, y, Symbol::kDot, kRouteColour, "waypoint (number)");
  }
  y = detail::legend_entry(svg, legend_x, y, Symbol::kStart, "", "start");
  y = detail::legend_entry(svg, legend_x, y, Symbol::kGoal, "", "goal");
  if (!s.world.peaks.empty()) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kPeak, "", "peak (terrain top)");
  }
  if (!s.world.no_fly.empty()) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kNoFly, "", "no-fly zone (altitudes)");
  }
  if (roadmap) {
    y = detail::legend_entry(svg, legend_x, y, Symbol::kFaint, kRoadmapColour,
                             std::string("explored by the search (") + std::to_string(s.roadmap.edges.size()) +
                                 " segments)");
  }
  if (s.route.size() >= 2) {
    y += 8.0;
    detail::legend_heading(svg, legend_x, y, "Profile");
    y += 18.0;
    y = detail::legend_entry(svg, legend_x, y, Symbol::kLine, kRouteColour, "route altitude");
    y = detail::legend_entry(svg, legend_x, y, Symbol::kSwatch, "#b08860", "terrain under the route");
    y = detail::legend_entry(svg, legend_x, y, Symbol::kDashedLine, kClearanceColour,
                             std::string("clearance line (terrain + ") + fixed(s.world.clearance_m, 0) + " m)");
    y += 8.0;
    svg.text_element(
        "text",
        {{"class", "route-stats"}, {"x", num(legend_x)}, {"y", num(y)}, {"font-size", "11"}, {"fill", "#222222"}},
        std::string("largest climb/dive angle ") + fixed(rs.max_climb_deg, 2) + " deg");
    svg.text_element("text",
                     {{"class", "route-stats"},
                      {"x", num(legend_x)},
                      {"y", num(y + 16.0)},
                      {"font-size", "11"},
                      {"fill", "#222222"}},
                     std::string("largest turn ") + fixed(rs.max_turn_deg, 2) + " deg");
  }
  svg.close("g");

  draw_profile(svg, s, o, kMarginLeft, profile_top, profile_width);
  svg.close("g");
  return svg.finish();
}

}  // namespace render
