#pragma once
// Drawing pieces shared by the plan and flight pictures (internal header).
#include <string>
#include <utility>
#include <vector>

#include "render/svg.hpp"
#include "render/world.hpp"

namespace render::detail {

inline constexpr const char* kFont = "DejaVu Sans, Arial, Helvetica, sans-serif";

// World (x east, y north) -> picture pixels; equal scale on both axes.
struct MapTransform {
  double x_min_m = 0.0;
  double y_max_m = 0.0;
  double px_per_m = 1.0;
  double left_px = 0.0;
  double top_px = 0.0;
  double width_px = 0.0;
  double height_px = 0.0;

  [[nodiscard]] double px(double x_m) const { return left_px + (x_m - x_min_m) * px_per_m; }
  [[nodiscard]] double py(double y_m) const { return top_px + (y_max_m - y_m) * px_per_m; }
};

// Fits the world box into at most max_w x max_h pixels at (left, top).
[[nodiscard]] MapTransform fit_map(const WorldView& w, double left_px, double top_px, double max_w_px, double max_h_px);

// The page head both pictures share.
struct PageHead {
  const char* comment = "";   // first thing in the document
  double width_px = 0.0;      // page size (the SvgDocument's)
  double height_px = 0.0;
  double text_left_px = 0.0;  // x of the title and subtitle
  std::string title;
  std::string subtitle;       // omitted when empty
};

// Writes the comment, a white page, the page group (font), title and
// subtitle, the map's clip path (#map-clip) and opens <g id="map"> with the
// map transform in uav:* attributes (read back by the tests). Leaves the page
// group and the map group open: the caller draws into the map and closes both.
void open_map_page(SvgDocument& svg, const PageHead& head, const WorldView& w, const MapTransform& t);

// Linear chart axes (profile, limits over time).
struct ChartAxes {
  double left_px = 0.0, top_px = 0.0, width_px = 0.0, height_px = 0.0;
  double x_lo = 0.0, x_hi = 1.0, y_lo = 0.0, y_hi = 1.0;
  [[nodiscard]] double px(double x) const { return left_px + (x - x_lo) / (x_hi - x_lo) * width_px; }
  [[nodiscard]] double py(double y) const { return top_px + (y_hi - y) / (y_hi - y_lo) * height_px; }
};

struct TerrainLegend {
  std::vector<double> levels_m;  // band lower edges, first = lowest drawn level
  double z_top_m = 0.0;          // highest terrain value on the grid
};

// Filled bands + contour lines, clipped to the map. Returns what the legend needs.
TerrainLegend draw_terrain(SvgDocument& svg, const WorldView& w, const MapTransform& t, double interval_m,
                           std::size_t grid_cells);
void draw_no_fly(SvgDocument& svg, const WorldView& w, const MapTransform& t);
void draw_peaks(SvgDocument& svg, const WorldView& w, const MapTransform& t);
// Frame, km ticks on both axes, axis titles, scale bar and north arrow.
void draw_map_frame(SvgDocument& svg, const WorldView& w, const MapTransform& t);
// The map's top layers, over whatever the picture drew on the terrain: peaks,
// the start and goal markers with their tooltips, the frame; then closes the
// map group that open_map_page() opened.
void close_map(SvgDocument& svg, const WorldView& w, const MapTransform& t, const Point3& start,
               const std::string& start_tooltip, const Point3& goal, const std::string& goal_tooltip);
// Vertical colour bar with level labels; returns the y just below it.
double draw_terrain_colour_bar(SvgDocument& svg, const TerrainLegend& legend, double x_px, double y_px,
                               double height_px);
// Axes with ticks, grid lines and labels; x_label below, y_label rotated at the left.
void draw_chart_axes(SvgDocument& svg, const ChartAxes& a, double x_step, double y_step, const std::string& x_label,
                     const std::string& y_label, double x_label_scale, bool draw_x_labels);

// Legend line: a symbol drawn by `kind` and a text. Returns the next y.
enum class Symbol { kLine, kDashedLine, kArc, kDot, kStart, kGoal, kPeak, kNoFly, kCross, kSwatch, kFaint, kDiamond, kRing };
double legend_entry(SvgDocument& svg, double x_px, double y_px, Symbol kind, const std::string& colour,
                    const std::string& text);
// The bold heading of a legend section ("Map", "Profile", "Events") at y_px.
void legend_heading(SvgDocument& svg, double x_px, double y_px, const std::string& text);

// Text with a light halo the SVG 1.1 way (no paint-order): a stroked copy in
// the halo colour underneath, then the text itself.
void halo_text(SvgDocument& svg, const Attrs& attrs, const std::string& text, const char* halo = "#ffffff");

// Bold text centred on x_px (a marker's letter, a waypoint's number).
void centred_label(SvgDocument& svg, double x_px, double baseline_px, const char* font_size, const std::string& fill,
                   const std::string& text);

// An open line through `pts` of class `cls`: stroke `colour`, `width` px, round joins.
void draw_polyline(SvgDocument& svg, const char* cls, const std::vector<std::pair<double, double>>& pts,
                   const std::string& colour, const char* width);

void draw_start_marker(SvgDocument& svg, double x_px, double y_px, const std::string& tooltip);
void draw_goal_marker(SvgDocument& svg, double x_px, double y_px, const std::string& tooltip);

[[nodiscard]] std::string km_label(double metres);
[[nodiscard]] std::string metres_label(double metres);

}  // namespace render::detail
