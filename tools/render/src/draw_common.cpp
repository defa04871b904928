#include "draw_common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "export/format.hpp"
#include "render/contours.hpp"
#include "render/scale.hpp"

namespace render::detail {
namespace {

std::string path_of_loops(const std::vector<Polyline2>& loops, const MapTransform& t, bool closed) {
  PathData d;
  for (const Polyline2& l : loops) {
    if (l.size() < 2) {
      continue;
    }
    d.move_to(t.px(l[0].first), t.py(l[0].second));
    for (std::size_t i = 1; i < l.size(); ++i) {
      d.line_to(t.px(l[i].first), t.py(l[i].second));
    }
    if (closed) {
      d.close();
    }
  }
  return d.str();
}

// The thin dark outline of a box (the map, a chart's axes), after `lead`.
void frame_rect(SvgDocument& svg, Attrs lead, double left, double top, double width, double height) {
  lead.insert(lead.end(), {{"x", num(left)},
                           {"y", num(top)},
                           {"width", num(width)},
                           {"height", num(height)},
                           {"fill", "none"},
                           {"stroke", "#222222"},
                           {"stroke-width", "1"}});
  svg.leaf("rect", lead);
}

}  // namespace

std::string km_label(double metres) {
  return uavexport::fixed_trim(metres / 1000.0, 2);
}
std::string metres_label(double metres) {
  return uavexport::fixed(metres, 0) + " m";
}

MapTransform fit_map(const WorldView& w, double left_px, double top_px, double max_w_px, double max_h_px) {
  const double lx = w.x_max_m - w.x_min_m;
  const double ly = w.y_max_m - w.y_min_m;
  MapTransform t;
  t.px_per_m = std::min(max_w_px / lx, max_h_px / ly);
  t.x_min_m = w.x_min_m;
  t.y_max_m = w.y_max_m;
  t.left_px = left_px;
  t.top_px = top_px;
  t.width_px = lx * t.px_per_m;
  t.height_px = ly * t.px_per_m;
  return t;
}

void open_map_page(SvgDocument& svg, const PageHead& head, const WorldView& w, const MapTransform& t) {
  svg.comment(head.comment);
  svg.leaf("rect",
           {{"x", "0"}, {"y", "0"}, {"width", num(head.width_px)}, {"height", num(head.height_px)}, {"fill", "#ffffff"}});
  svg.open("g", {{"font-family", kFont}});
  svg.text_element("text",
                   {{"class", "title"},
                    {"x", num(head.text_left_px)},
                    {"y", "28"},
                    {"font-size", "17"},
                    {"font-weight", "bold"},
                    {"fill", "#111111"}},
                   head.title);
  if (!head.subtitle.empty()) {
    svg.text_element("text",
                     {{"class", "subtitle"},
                      {"x", num(head.text_left_px)},
                      {"y", "48"},
                      {"font-size", "12"},
                      {"fill", "#444444"}},
                     head.subtitle);
  }
  svg.open("defs");
  svg.open("clipPath", {{"id", "map-clip"}});
  svg.leaf("rect",
           {{"x", num(t.left_px)}, {"y", num(t.top_px)}, {"width", num(t.width_px)}, {"height", num(t.height_px)}});
  svg.close("clipPath");
  svg.close("defs");

  svg.open("g", {{"id", "map"},
                 {"uav:x-min-m", num(w.x_min_m, 4)},
                 {"uav:y-max-m", num(w.y_max_m, 4)},
                 {"uav:px-per-m", num(t.px_per_m, 9)},
                 {"uav:left-px", num(t.left_px, 4)},
                 {"uav:top-px", num(t.top_px, 4)}});
}

TerrainLegend draw_terrain(SvgDocument& svg, const WorldView& w, const MapTransform& t, double interval_m,
                           std::size_t grid_cells) {
  if (grid_cells < 4 || grid_cells > 4000) {
    throw std::invalid_argument("picture: terrain grid must have 4..4000 cells along the longer side");
  }
  const double lx = w.x_max_m - w.x_min_m;
  const double ly = w.y_max_m - w.y_min_m;
  const double cell_m = std::max(lx, ly) / static_cast<double>(grid_cells);
  const auto nx = static_cast<std::size_t>(std::ceil(lx / cell_m)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil(ly / cell_m)) + 1;
  const HeightGrid grid = sample_terrain(w, nx, ny);
  const auto [zmin_it, zmax_it] = std::minmax_element(grid.z_m.begin(), grid.z_m.end());
  const double zmin = *zmin_it;
  const double zmax = *zmax_it;

  TerrainLegend legend;
  legend.z_top_m = zmax;
  double step = interval_m;
  if (!(step > 0.0)) {
    step = nice_step(std::max(zmax - zmin, 1.0), 10);
  }
  if ((zmax - zmin) / step > 200.0) {
    throw std::invalid_argument("picture: contour interval gives more than 200 levels");
  }
  const double base = std::floor(zmin / step) * step;
  std::vector<double> levels;  // band boundaries strictly inside the terrain's range
  for (double v : ticks(base + step, zmax, step)) {
    if (v > zmin) {
      levels.push_back(v);
    }
  }
  legend.levels_m.push_back(base);
  legend.levels_m.insert(legend.levels_m.end(), levels.begin(), levels.end());
  const double bands = static_cast<double>(std::max<std::size_t>(levels.size(), 1));

  const double tol_m = 0.3 / t.px_per_m;  // simplify to a third of a pixel
  svg.open("g", {{"id", "terrain"}, {"clip-path", "url(#map-clip)"}});
  svg.leaf("rect", {{"class", "contour-band contour-base"},
                    {"uav:level-m", uavexport::fixed_trim(base, 3)},
                    {"x", num(t.left_px)},
                    {"y", num(t.top_px)},
                    {"width", num(t.width_px)},
                    {"height", num(t.height_px)},
                    {"fill", terrain_colour(0.0)}});
  for (std::size_t k = 0; k < levels.size(); ++k) {
    std::vector<Polyline2> loops = region_loops(grid, levels[k]);
    for (Polyline2& l : loops) {
      l = simplify(l, tol_m, true);
    }
    const std::string d = path_of_loops(loops, t, true);
    if (d.empty()) {
      continue;
    }
    svg.leaf("path", {{"class", "contour-band"},
                      {"uav:level-m", uavexport::fixed_trim(levels[k], 3)},
                      {"fill", terrain_colour(static_cast<double>(k + 1) / bands)},
                      {"fill-rule", "evenodd"},
                      {"stroke", "none"},
                      {"d", d}});
  }
  for (double level : levels) {
    std::vector<Polyline2> lines = isolines(grid, level);
    for (Polyline2& l : lines) {
      const bool closed = l.size() > 2 && l.front() == l.back();
      l = simplify(l, tol_m, closed);
    }
    const std::string d = path_of_loops(lines, t, false);
    if (d.empty()) {
      continue;
    }
    const bool index_line = std::fabs(std::remainder(level, 5.0 * step)) < 1e-6 * step;
    svg.leaf("path", {{"class", index_line ? "contour-line contour-index" : "contour-line"},
                      {"uav:level-m", uavexport::fixed_trim(level, 3)},
                      {"fill", "none"},
                      {"stroke", "#5b4a32"},
                      {"stroke-opacity", index_line ? "0.7" : "0.4"},
                      {"stroke-width", index_line ? "1" : "0.5"},
                      {"d", d}});
  }
  svg.close("g");
  return legend;
}

void draw_no_fly(SvgDocument& svg, const WorldView& w, const MapTransform& t) {
  if (w.no_fly.empty()) {
    return;
  }
  svg.open("g", {{"id", "no-fly"}, {"clip-path", "url(#map-clip)"}});
  for (std::size_t i = 0; i < w.no_fly.size(); ++i) {
    const NoFlyZone& z = w.no_fly[i];
    const std::string name = std::string("NFZ ") + std::to_string(i + 1);
    const std::string alt = std::string("up to ") + metres_label(z.top_m);  // from the ground up
    svg.open("g", {{"class", "no-fly"}, {"uav:ceiling-m", uavexport::fixed_trim(z.top_m, 3)}});
    svg.text_element("title", {}, name + ": radius " + metres_label(z.radius_m) + ", " + alt);
    svg.leaf("circle", {{"cx", num(t.px(z.x_m))},
                        {"cy", num(t.py(z.y_m))},
                        {"r", num(z.radius_m * t.px_per_m)},
                        {"fill", "#e03131"},
                        {"fill-opacity", "0.18"},
                        {"stroke", "#c92a2a"},
                        {"stroke-width", "1.5"},
                        {"stroke-dasharray", "6 3"}});
    svg.text_element("text",
                     {{"class", "no-fly-label"},
                      {"x", num(t.px(z.x_m))},
                      {"y", num(t.py(z.y_m) - 2.0)},
                      {"text-anchor", "middle"},
                      {"font-size", "11"},
                      {"fill", "#a61e4d"}},
                     name);
    svg.text_element("text",
                     {{"class", "no-fly-label"},
                      {"x", num(t.px(z.x_m))},
                      {"y", num(t.py(z.y_m) + 11.0)},
                      {"text-anchor", "middle"},
                      {"font-size", "10"},
                      {"fill", "#a61e4d"}},
                     alt);
    svg.close("g");
  }
  svg.close("g");
}

void draw_peaks(SvgDocument& svg, const WorldView& w, const MapTransform& t) {
  if (w.peaks.empty()) {
    return;
  }
  svg.open("g", {{"id", "peaks"}});
  for (std::size_t i = 0; i < w.peaks.size(); ++i) {
    const Peak& p = w.peaks[i];
    if (p.x_m < w.x_min_m || p.x_m > w.x_max_m || p.y_m < w.y_min_m || p.y_m > w.y_max_m) {
      continue;
    }
    const double x = t.px(p.x_m);
    const double y = t.py(p.y_m);
    const double top = w.terrain_at(p.x_m, p.y_m);
    svg.open("g", {{"class", "peak"}, {"uav:height-m", uavexport::fixed_trim(top, 1)}});
    svg.text_element("title", {},
                     std::string("peak ") + std::to_string(i + 1) + ": h " + metres_label(p.height_m) + ", spread " +
                         metres_label(p.spread_m) + ", terrain top " + metres_label(top));
    PathData tri;
    tri.move_to(x, y - 7.0).line_to(x + 6.0, y + 4.0).line_to(x - 6.0, y + 4.0).close();
    svg.leaf("path", {{"d", tri.str()}, {"fill", "#3b2f20"}, {"stroke", "#ffffff"}, {"stroke-width", "1"}});
    halo_text(svg, {{"x", num(x + 9.0)}, {"y", num(y + 4.0)}, {"font-size", "11"}, {"fill", "#2b2118"}},
              std::string("P") + std::to_string(i + 1) + " " + metres_label(top));
    svg.close("g");
  }
  svg.close("g");
}

void draw_map_frame(SvgDocument& svg, const WorldView& w, const MapTransform& t) {
  svg.open("g", {{"id", "map-frame"}, {"font-size", "11"}, {"fill", "#222222"}});
  frame_rect(svg, {{"class", "map-frame"}}, t.left_px, t.top_px, t.width_px, t.height_px);
  const double bottom = t.top_px + t.height_px;
  const double sx = nice_step(w.x_max_m - w.x_min_m, 8);
  PathData tick_d;
  for (double x : ticks(w.x_min_m, w.x_max_m, sx)) {
    tick_d.move_to(t.px(x), bottom).line_to(t.px(x), bottom + 5.0);
    svg.text_element("text", {{"x", num(t.px(x))}, {"y", num(bottom + 17.0)}, {"text-anchor", "middle"}}, km_label(x));
  }
  const double sy = nice_step(w.y_max_m - w.y_min_m, 8);
  for (double y : ticks(w.y_min_m, w.y_max_m, sy)) {
    tick_d.move_to(t.left_px, t.py(y)).line_to(t.left_px - 5.0, t.py(y));
    svg.text_element("text", {{"x", num(t.left_px - 8.0)}, {"y", num(t.py(y) + 4.0)}, {"text-anchor", "end"}},
                     km_label(y));
  }
  svg.leaf("path", {{"d", tick_d.str()}, {"stroke", "#222222"}, {"stroke-width", "1"}});
  svg.text_element("text",
                   {{"x", num(t.left_px + 0.5 * t.width_px)}, {"y", num(bottom + 34.0)}, {"text-anchor", "middle"}},
                   "x east (km)");
  const double ymid = t.top_px + 0.5 * t.height_px;
  svg.text_element("text",
                   {{"x", num(t.left_px - 40.0)},
                    {"y", num(ymid)},
                    {"text-anchor", "middle"},
                    {"transform", std::string("rotate(-90 ") + num(t.left_px - 40.0) + " " + num(ymid) + ")"}},
                   "y north (km)");

  // Scale bar: a nice length near a fifth of the map width, two halves.
  const double bar_m = nice_step((w.x_max_m - w.x_min_m) / 5.0, 1);
  const double bar_px = bar_m * t.px_per_m;
  const double bx = t.left_px + 14.0;
  const double by = bottom - 18.0;
  svg.open("g", {{"class", "scale-bar"}});
  svg.leaf("rect", {{"x", num(bx - 8.0)},
                    {"y", num(by - 16.0)},
                    {"width", num(bar_px + 40.0)},
                    {"height", "28"},
                    {"fill", "#ffffff"},
                    {"fill-opacity", "0.75"}});
  svg.leaf("rect",
           {{"x", num(bx)}, {"y", num(by)}, {"width", num(bar_px / 2.0)}, {"height", "5"}, {"fill", "#222222"}});
  svg.leaf("rect", {{"x", num(bx + bar_px / 2.0)},
                    {"y", num(by)},
                    {"width", num(bar_px / 2.0)},
                    {"height", "5"},
                    {"fill", "#ffffff"},
                    {"stroke", "#222222"},
                    {"stroke-width", "0.8"}});
  svg.text_element("text", {{"x", num(bx)}, {"y", num(by - 4.0)}, {"text-anchor", "middle"}}, "0");
  svg.text_element("text", {{"x", num(bx + bar_px)}, {"y", num(by - 4.0)}, {"text-anchor", "middle"}},
                   km_label(bar_m) + " km");
  svg.close("g");

  // North arrow (y is north).
  const double nx = t.left_px + t.width_px - 22.0;
  const double ny = t.top_px + 14.0;
  svg.open("g", {{"class", "north-arrow"}});
  PathData arrow;
  arrow.move_to(nx, ny).line_to(nx + 7.0, ny + 20.0).line_to(nx, ny + 15.0).line_to(nx - 7.0, ny + 20.0).close();
  svg.leaf("path", {{"d", arrow.str()}, {"fill", "#222222"}, {"stroke", "#ffffff"}, {"stroke-width", "1"}});
  halo_text(svg, {{"x", num(nx)}, {"y", num(ny + 33.0)}, {"text-anchor", "middle"}, {"font-weight", "bold"}}, "N");
  svg.close("g");
  svg.close("g");
}

void close_map(SvgDocument& svg, const WorldView& w, const MapTransform& t, const Point3& start,
               const std::string& start_tooltip, const Point3& goal, const std::string& goal_tooltip) {
  draw_peaks(svg, w, t);
  draw_start_marker(svg, t.px(start.x_m), t.py(start.y_m), start_tooltip);
  draw_goal_marker(svg, t.px(goal.x_m), t.py(goal.y_m), goal_tooltip);
  draw_map_frame(svg, w, t);
  svg.close("g");
}

double draw_terrain_colour_bar(SvgDocument& svg, const TerrainLegend& legend, double x_px, double y_px,
                               double height_px) {
  const std::size_t bands = legend.levels_m.size();  // band k spans levels[k] .. levels[k+1] (or top)
  svg.open("g", {{"id", "terrain-scale"}, {"class", "legend-terrain"}, {"font-size", "10"}, {"fill", "#222222"}});
  svg.text_element("text", {{"x", num(x_px)}, {"y", num(y_px)}, {"font-size", "12"}, {"font-weight", "bold"}},
                   "Terrain height");
  const double top = y_px + 10.0;
  const double h = height_px / static_cast<double>(std::max<std::size_t>(bands, 1));
  const double denom = static_cast<double>(std::max<std::size_t>(bands - 1, 1));
  const std::size_t label_every = bands > 14 ? 2 : 1;
  for (std::size_t k = 0; k < bands; ++k) {
    const double y = top + height_px - static_cast<double>(k + 1) * h;
    svg.leaf("rect", {{"x", num(x_px)},
                      {"y", num(y)},
                      {"width", "18"},
                      {"height", num(h)},
                      {"fill", terrain_colour(static_cast<double>(k) / denom)},
                      {"stroke", "#555555"},
                      {"stroke-width", "0.5"}});
    if (k % label_every == 0) {
      svg.text_element("text", {{"x", num(x_px + 24.0)}, {"y", num(y + h + 3.5)}}, metres_label(legend.levels_m[k]));
    }
  }
  svg.text_element("text", {{"x", num(x_px + 24.0)}, {"y", num(top + 3.5)}},
                   std::string("top ") + metres_label(legend.z_top_m));
  svg.close("g");
  return top + height_px + 18.0;
}

void draw_chart_axes(SvgDocument& svg, const ChartAxes& a, double x_step, double y_step, const std::string& x_label,
                     const std::string& y_label, double x_label_scale, bool draw_x_labels) {
  svg.open("g", {{"class", "chart-axes"}, {"font-size", "10"}, {"fill", "#222222"}});
  PathData grid;
  for (double x : ticks(a.x_lo, a.x_hi, x_step)) {
    grid.move_to(a.px(x), a.top_px).line_to(a.px(x), a.top_px + a.height_px);
    if (draw_x_labels) {
      svg.text_element("text",
                       {{"x", num(a.px(x))}, {"y", num(a.top_px + a.height_px + 14.0)}, {"text-anchor", "middle"}},
                       uavexport::fixed_trim(x * x_label_scale, 2));
    }
  }
  for (double y : ticks(a.y_lo, a.y_hi, y_step)) {
    grid.move_to(a.left_px, a.py(y)).line_to(a.left_px + a.width_px, a.py(y));
    svg.text_element("text", {{"x", num(a.left_px - 6.0)}, {"y", num(a.py(y) + 3.5)}, {"text-anchor", "end"}},
                     uavexport::fixed_trim(y, 2));
  }
  if (!grid.empty()) {
    svg.leaf("path", {{"d", grid.str()}, {"stroke", "#000000"}, {"stroke-opacity", "0.1"}, {"stroke-width", "1"}});
  }
  frame_rect(svg, {}, a.left_px, a.top_px, a.width_px, a.height_px);
  if (draw_x_labels && !x_label.empty()) {
    svg.text_element("text",
                     {{"x", num(a.left_px + 0.5 * a.width_px)},
                      {"y", num(a.top_px + a.height_px + 30.0)},
                      {"text-anchor", "middle"},
                      {"font-size", "11"}},
                     x_label);
  }
  if (!y_label.empty()) {
    const double ym = a.top_px + 0.5 * a.height_px;
    const double xl = a.left_px - 46.0;
    svg.text_element("text",
                     {{"x", num(xl)},
                      {"y", num(ym)},
                      {"text-anchor", "middle"},
                      {"font-size", "11"},
                      {"transform", std::string("rotate(-90 ") + num(xl) + " " + num(ym) + ")"}},
                     y_label);
  }
  svg.close("g");
}

void halo_text(SvgDocument& svg, const Attrs& attrs, const std::string& text, const char* halo) {
  Attrs under;
  for (const auto& kv : attrs) {
    if (kv.first != "fill") {
      under.push_back(kv);
    }
  }
  under.emplace_back("class", "halo");
  under.emplace_back("fill", halo);
  under.emplace_back("stroke", halo);
  under.emplace_back("stroke-width", "3");
  under.emplace_back("stroke-linejoin", "round");
  svg.text_element("text", under, text);
  svg.text_element("text", attrs, text);
}

namespace {

// The white letter on a start or goal marker.
void marker_letter(SvgDocument& svg, double x_px, double y_px, const char* letter) {
  centred_label(svg, x_px, y_px + 4.0, "11", "#ffffff", letter);
}

// A legend's line sample from x0 to x1 at height cy, plus the style in `extra`.
void legend_line(SvgDocument& svg, double x0, double x1, double cy, const std::string& colour, Attrs extra) {
  Attrs a{{"x1", num(x0)}, {"y1", num(cy)}, {"x2", num(x1)}, {"y2", num(cy)}, {"stroke", colour}};
  a.insert(a.end(), extra.begin(), extra.end());
  svg.leaf("line", a);
}

// A legend symbol's circle of radius r at the middle of the symbol box, then its `paint`.
void legend_circle(SvgDocument& svg, double x0, double cy, const char* r, Attrs paint) {
  Attrs a{{"cx", num(x0 + 13.0)}, {"cy", num(cy)}, {"r", r}};
  a.insert(a.end(), paint.begin(), paint.end());
  svg.leaf("circle", a);
}

// The start or goal marker: a group of class `cls` with its tooltip, the
// `shape` and the marker's letter on it.
void draw_marker(SvgDocument& svg, const char* cls, const std::string& tooltip, std::string_view shape,
                 const Attrs& shape_attrs, double x_px, double y_px, const char* letter) {
  svg.open("g", {{"class", cls}});
  svg.text_element("title", {}, tooltip);
  svg.leaf(shape, shape_attrs);
  marker_letter(svg, x_px, y_px, letter);
  svg.close("g");
}

}  // namespace

void centred_label(SvgDocument& svg, double x_px, double baseline_px, const char* font_size, const std::string& fill,
                   const std::string& text) {
  svg.text_element("text",
                   {{"x", num(x_px)},
                    {"y", num(baseline_px)},
                    {"text-anchor", "middle"},
                    {"font-size", font_size},
                    {"font-weight", "bold"},
                    {"fill", fill}},
                   text);
}

void draw_polyline(SvgDocument& svg, const char* cls, const std::vector<std::pair<double, double>>& pts,
                   const std::string& colour, const char* width) {
  svg.leaf("polyline", {{"class", cls},
                        {"points", points_attr(pts)},
                        {"fill", "none"},
                        {"stroke", colour},
                        {"stroke-width", width},
                        {"stroke-linejoin", "round"}});
}

void draw_start_marker(SvgDocument& svg, double x_px, double y_px, const std::string& tooltip) {
  draw_marker(svg, "start", tooltip, "circle",
              {{"cx", num(x_px)},
               {"cy", num(y_px)},
               {"r", "8"},
               {"fill", "#2b8a3e"},
               {"stroke", "#ffffff"},
               {"stroke-width", "1.5"}},
              x_px, y_px, "S");
}

void draw_goal_marker(SvgDocument& svg, double x_px, double y_px, const std::string& tooltip) {
  draw_marker(svg, "goal", tooltip, "rect",
              {{"x", num(x_px - 8.0)},
               {"y", num(y_px - 8.0)},
               {"width", "16"},
               {"height", "16"},
               {"fill", "#c92a2a"},
               {"stroke", "#ffffff"},
               {"stroke-width", "1.5"}},
              x_px, y_px, "G");
}

void legend_heading(SvgDocument& svg, double x_px, double y_px, const std::string& text) {
  svg.text_element(
      "text",
      {{"x", num(x_px)}, {"y", num(y_px)}, {"font-size", "12"}, {"font-weight", "bold"}, {"fill", "#222222"}}, text);
}

double legend_entry(SvgDocument& svg, double x_px, double y_px, Symbol kind, const std::string& colour,
                    const std::string& text) {
  const double cy = y_px - 4.0;
  const double x0 = x_px;
  const double x1 = x_px + 26.0;
  svg.open("g", {{"class", "legend-entry"}});
  switch (kind) {
    case Symbol::kLine: legend_line(svg, x0, x1, cy, colour, {{"stroke-width", "2.5"}}); break;
    case Symbol::kDashedLine:
      legend_line(svg, x0, x1, cy, colour, {{"stroke-width", "1.8"}, {"stroke-dasharray", "5 3"}});
      break;
    case Symbol::kFaint:
      legend_line(svg, x0, x1, cy, colour, {{"stroke-width", "1"}, {"stroke-opacity", "0.5"}});
      legend_circle(svg, x0, cy, "1.8", {{"fill", colour}});
      break;
    case Symbol::kArc: {
      PathData d;
      d.move_to(x0, cy + 5.0).arc_to(14.0, false, true, x1, cy + 5.0);
      svg.leaf("path", {{"d", d.str()}, {"fill", "none"}, {"stroke", colour}, {"stroke-width", "3"}});
      break;
    }
    case Symbol::kDot:
      legend_circle(svg, x0, cy, "6", {{"fill", "#ffffff"}, {"stroke", colour}, {"stroke-width", "1.5"}});
      break;
    case Symbol::kStart:
      legend_circle(svg, x0, cy, "6", {{"fill", "#2b8a3e"}});
      break;
    case Symbol::kDiamond: {
      PathData d;
      d.move_to(x0 + 13.0, cy - 6.0).line_to(x0 + 19.0, cy).line_to(x0 + 13.0, cy + 6.0).line_to(x0 + 7.0, cy).close();
      svg.leaf("path", {{"d", d.str()}, {"fill", colour}, {"stroke", "#ffffff"}, {"stroke-width", "1"}});
      break;
    }
    case Symbol::kRing:
      legend_circle(svg, x0, cy, "6", {{"fill", "none"}, {"stroke", colour}, {"stroke-width", "2"}});
      break;
    case Symbol::kGoal:
      svg.leaf("rect",
               {{"x", num(x0 + 7.0)}, {"y", num(cy - 6.0)}, {"width", "12"}, {"height", "12"}, {"fill", "#c92a2a"}});
      break;
    case Symbol::kPeak: {
      PathData tri;
      tri.move_to(x0 + 13.0, cy - 7.0).line_to(x0 + 19.0, cy + 4.0).line_to(x0 + 7.0, cy + 4.0).close();
      svg.leaf("path", {{"d", tri.str()}, {"fill", "#3b2f20"}});
      break;
    }
    case Symbol::kNoFly:
      legend_circle(svg, x0, cy, "7",
                    {{"fill", "#e03131"}, {"fill-opacity", "0.18"}, {"stroke", "#c92a2a"}, {"stroke-dasharray", "3 2"}});
      break;
    case Symbol::kCross: {
      PathData d;
      d.move_to(x0 + 8.0, cy - 5.0)
          .line_to(x0 + 18.0, cy + 5.0)
          .move_to(x0 + 18.0, cy - 5.0)
          .line_to(x0 + 8.0, cy + 5.0);
      svg.leaf("path", {{"d", d.str()}, {"stroke", colour}, {"stroke-width", "2.5"}});
      break;
    }
    case Symbol::kSwatch:
      svg.leaf("rect", {{"x", num(x0 + 3.0)},
                        {"y", num(cy - 6.0)},
                        {"width", "20"},
                        {"height", "12"},
                        {"fill", colour},
                        {"fill-opacity", "0.6"}});
      break;
  }
  svg.text_element("text", {{"x", num(x_px + 34.0)}, {"y", num(y_px)}, {"font-size", "11"}, {"fill", "#222222"}}, text);
  svg.close("g");
  return y_px + 19.0;
}

}  // namespace render::detail
