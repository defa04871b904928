#pragma once
// Helpers shared by the picture tests: reading points and path data back
// out of an SVG, and the world -> pixel map a picture declares on its map group.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "mini_xml.hpp"

namespace svgtest {

using Pt = std::pair<double, double>;

inline std::vector<Pt> parse_points(const std::string& s) {
  std::vector<Pt> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) {
    const auto c = tok.find(',');
    if (c == std::string::npos) {
      throw std::runtime_error("bad point '" + tok + "'");
    }
    out.emplace_back(std::stod(tok.substr(0, c)), std::stod(tok.substr(c + 1)));
  }
  return out;
}

struct Arc {
  Pt from;
  double rx, ry, rotation;
  int large, sweep;
  Pt to;
};

// Subpaths of M/L/Z path data (Z closes; no other commands allowed).
inline std::vector<std::vector<Pt>> parse_polygons(const std::string& d) {
  std::vector<std::vector<Pt>> out;
  std::istringstream in(d);
  std::string tok;
  while (in >> tok) {
    const char cmd = tok[0];
    if (cmd == 'Z') {
      continue;
    }
    if (cmd != 'M' && cmd != 'L') {
      throw std::runtime_error(std::string("unexpected path command ") + cmd);
    }
    const double x = std::stod(tok.substr(1));
    double y = 0.0;
    in >> y;
    if (cmd == 'M') {
      out.emplace_back();
    }
    if (out.empty()) {
      throw std::runtime_error("path does not start with M");
    }
    out.back().emplace_back(x, y);
  }
  return out;
}

// "M x y A rx ry rot large sweep x y"
inline Arc parse_arc(const std::string& d) {
  std::istringstream in(d);
  std::string m;
  std::string a;
  Arc arc{};
  in >> m;
  if (m.empty() || m[0] != 'M') {
    throw std::runtime_error("arc path must start with M");
  }
  arc.from.first = std::stod(m.substr(1));
  in >> arc.from.second >> a;
  if (a.empty() || a[0] != 'A') {
    throw std::runtime_error("arc path needs an A command");
  }
  arc.rx = std::stod(a.substr(1));
  in >> arc.ry >> arc.rotation >> arc.large >> arc.sweep >> arc.to.first >> arc.to.second;
  if (in.fail()) {
    throw std::runtime_error("short arc command");
  }
  return arc;
}

// World -> pixel transform declared by <g id="map" uav:...>.
struct MapTransform {
  double x_min_m, y_max_m, px_per_m, left_px, top_px;
  explicit MapTransform(const minixml::Element& map)
      : x_min_m(std::stod(map.attr("uav:x-min-m"))),
        y_max_m(std::stod(map.attr("uav:y-max-m"))),
        px_per_m(std::stod(map.attr("uav:px-per-m"))),
        left_px(std::stod(map.attr("uav:left-px"))),
        top_px(std::stod(map.attr("uav:top-px"))) {}
  [[nodiscard]] double px(double x) const { return left_px + (x - x_min_m) * px_per_m; }
  [[nodiscard]] double py(double y) const { return top_px + (y_max_m - y) * px_per_m; }
  [[nodiscard]] double wx(double px_) const { return x_min_m + (px_ - left_px) / px_per_m; }
  [[nodiscard]] double wy(double py_) const { return y_max_m - (py_ - top_px) / px_per_m; }
};

// The pixel box a chart panel declares (uav:left-px, uav:top-px, uav:width-px, uav:height-px).
struct PanelBox {
  double left_px, top_px, width_px, height_px;
  explicit PanelBox(const minixml::Element& panel)
      : left_px(std::stod(panel.attr("uav:left-px"))),
        top_px(std::stod(panel.attr("uav:top-px"))),
        width_px(std::stod(panel.attr("uav:width-px"))),
        height_px(std::stod(panel.attr("uav:height-px"))) {}
  // The value at pixel row py of an axis from lo (bottom) to hi (top), and at
  // pixel column px of an axis from lo (left) to hi (right).
  [[nodiscard]] double value_at_row(double py, double lo, double hi) const {
    return hi - (py - top_px) / height_px * (hi - lo);
  }
  [[nodiscard]] double value_at_column(double px, double lo, double hi) const {
    return lo + (px - left_px) / width_px * (hi - lo);
  }
};

// Elements and presentation attributes of SVG 1.1 (W3C REC 2011-08-16, chapters 5-17)
// that a picture may use; anything else must be in the uav: metadata namespace.
inline std::string non_svg11(const minixml::Element& e) {
  static const char* const kElements[] = {"svg",      "g",       "defs", "clipPath", "rect",    "path",
                                          "polyline", "polygon", "line", "circle",   "ellipse", "text",
                                          "tspan",    "title",   "desc", "style"};
  static const char* const kAttrs[] = {"id",
                                       "class",
                                       "x",
                                       "y",
                                       "width",
                                       "height",
                                       "viewBox",
                                       "version",
                                       "xmlns",
                                       "xmlns:uav",
                                       "d",
                                       "points",
                                       "x1",
                                       "y1",
                                       "x2",
                                       "y2",
                                       "cx",
                                       "cy",
                                       "r",
                                       "rx",
                                       "ry",
                                       "fill",
                                       "fill-opacity",
                                       "fill-rule",
                                       "stroke",
                                       "stroke-width",
                                       "stroke-opacity",
                                       "stroke-dasharray",
                                       "stroke-linecap",
                                       "stroke-linejoin",
                                       "clip-path",
                                       "font-family",
                                       "font-size",
                                       "font-weight",
                                       "text-anchor",
                                       "transform",
                                       "opacity",
                                       "type"};
  bool ok = false;
  for (const char* t : kElements) {
    ok = ok || e.tag == t;
  }
  if (!ok) {
    return "element <" + e.tag + ">";
  }
  for (const auto& [k, v] : e.attrs) {
    bool known = k.rfind("uav:", 0) == 0;
    for (const char* a : kAttrs) {
      known = known || k == a;
    }
    if (!known) {
      return "attribute " + k + " on <" + e.tag + ">";
    }
  }
  for (const auto& c : e.children) {
    const std::string bad = non_svg11(*c);
    if (!bad.empty()) {
      return bad;
    }
  }
  return "";
}

inline bool inside_evenodd(const std::vector<std::vector<Pt>>& loops, double x, double y) {
  bool in = false;
  for (const auto& l : loops) {
    for (std::size_t i = 0, j = l.size() - 1; i < l.size(); j = i++) {
      const auto [xi, yi] = l[i];
      const auto [xj, yj] = l[j];
      if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) {
        in = !in;
      }
    }
  }
  return in;
}

}  // namespace svgtest
