#include "render/campaign_picture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "draw_common.hpp"
#include "export/format.hpp"
#include "export/route_export.hpp"
#include "render/contours.hpp"
#include "render/png.hpp"
#include "render/scale.hpp"
#include "render/svg.hpp"

namespace render {
namespace {

using detail::ChartAxes;
using detail::MapTransform;

constexpr double kWidth = 1160.0;
constexpr double kLeft = 70.0;
constexpr double kRatesTop = 86.0;
constexpr double kRatesHeight = 230.0;
constexpr double kExampleMap = 300.0;    // map box (px)
constexpr double kExampleHeight = 390.0;  // one example row
constexpr double kClearanceTopM = 600.0;  // clearance axis upper end (values above are drawn at the top)

void validate(const CampaignScene& s) {
  const std::size_t n = s.series.size();
  if (n == 0 || s.colours.size() != n) {
    throw std::invalid_argument("campaign picture: give at least one series and one colour per series");
  }
  const auto check = [n](const CampaignOutcome& o) {
    if (o.series.size() != n) {
      throw std::invalid_argument("campaign picture: outcome '" + o.name + "' needs one rate per series");
    }
    for (const CampaignRate& r : o.series) {
      const double p = r.n > 0 ? static_cast<double>(r.count) / static_cast<double>(r.n) : 0.0;
      if (r.count > r.n || !(r.lo >= 0.0 && r.lo <= p + 1e-12 && r.hi >= p - 1e-12 && r.hi <= 1.0)) {
        throw std::invalid_argument("campaign picture: outcome '" + o.name +
                                    "': the interval must lie in [0, 1] around count / n");
      }
    }
  };
  check(s.goal);
  for (const CampaignOutcome& o : s.failures) {
    check(o);
  }
  for (const CampaignExample& e : s.examples) {
    e.world.validate();
    if (e.flights.size() != n) {
      throw std::invalid_argument("campaign picture: example '" + e.title + "' needs one flight per series");
    }
    for (const CampaignFlight& f : e.flights) {
      for (std::size_t i = 0; i < f.track.size(); ++i) {
        const TrackSample& t = f.track[i];
        if (!std::isfinite(t.time_s) || !std::isfinite(t.x_m) || !std::isfinite(t.y_m) || !std::isfinite(t.z_m)) {
          throw std::invalid_argument("campaign picture: example '" + e.title + "': a track sample is not finite");
        }
        if (i > 0 && t.time_s < f.track[i - 1].time_s) {
          throw std::invalid_argument("campaign picture: example '" + e.title + "': track times go backwards");
        }
      }
    }
  }
}

// One grouped bar chart: groups = outcomes, one bar per series, whiskers =
// the confidence interval, labels = the rate and the count.
void draw_rate_chart(SvgDocument& svg, const CampaignScene& s, const std::vector<const CampaignOutcome*>& outcomes,
                     const char* group, double left, double width, double y_max, const std::string& y_label) {
  ChartAxes a;
  a.left_px = left;
  a.top_px = kRatesTop;
  a.width_px = width;
  a.height_px = kRatesHeight;
  a.x_lo = 0.0;
  a.x_hi = 1.0;
  a.y_lo = 0.0;
  a.y_hi = 100.0 * y_max;
  svg.open("g", {{"class", "rate-chart"}, {"uav:outcome-group", group}});
  detail::draw_chart_axes(svg, a, 2.0, nice_step(a.y_hi, 5), "", y_label, 1.0, false);
  const double groups = static_cast<double>(outcomes.size());
  const double gw = width / groups;
  const double bars = static_cast<double>(s.series.size());
  const double bw = std::min(34.0, 0.8 * gw / bars);
  for (std::size_t g = 0; g < outcomes.size(); ++g) {
    const CampaignOutcome& o = *outcomes[g];
    const double gx = left + (static_cast<double>(g) + 0.5) * gw;
    svg.text_element("text",
                     {{"x", num(gx)}, {"y", num(a.top_px + a.height_px + 16.0)}, {"text-anchor", "middle"},
                      {"font-size", "11"}},
                     o.name);
    for (std::size_t k = 0; k < o.series.size(); ++k) {
      const CampaignRate& r = o.series[k];
      const double p = r.n > 0 ? static_cast<double>(r.count) / static_cast<double>(r.n) : 0.0;
      const double x = gx + (static_cast<double>(k) - 0.5 * (bars - 1.0)) * bw;
      const double y_p = a.py(100.0 * std::min(p, y_max));
      svg.open("g", {{"class", "rate-bar"},
                     {"uav:outcome", o.name},
                     {"uav:series", s.series[k]},
                     {"uav:count", std::to_string(r.count)},
                     {"uav:n", std::to_string(r.n)}});
      svg.leaf("rect", {{"class", "bar"},
                        {"x", num(x - 0.45 * bw)},
                        {"y", num(y_p)},
                        {"width", num(0.9 * bw)},
                        {"height", num(std::max(0.0, a.top_px + a.height_px - y_p))},
                        {"fill", s.colours[k]},
                        {"fill-opacity", "0.85"}});
      const double y_lo = a.py(100.0 * std::min(r.lo, y_max));
      const double y_hi = a.py(100.0 * std::min(r.hi, y_max));
      PathData ci;
      ci.move_to(x, y_lo).line_to(x, y_hi).move_to(x - 5.0, y_hi).line_to(x + 5.0, y_hi).move_to(x - 5.0, y_lo).line_to(
          x + 5.0, y_lo);
      svg.leaf("path", {{"class", "ci"}, {"d", ci.str()}, {"stroke", "#222222"}, {"stroke-width", "1.2"},
                        {"fill", "none"}});
      svg.text_element("text",
                       {{"x", num(x)}, {"y", num(y_hi - 5.0)}, {"text-anchor", "middle"}, {"font-size", "9"}},
                       std::to_string(r.count));
      svg.close("g");
    }
  }
  svg.close("g");
}

std::vector<std::pair<double, double>> map_points(const std::vector<TrackSample>& track, const MapTransform& t) {
  std::vector<std::pair<double, double>> pts;
  pts.reserve(track.size());
  for (const TrackSample& p : track) {
    pts.emplace_back(t.px(p.x_m), t.py(p.y_m));
  }
  return pts;
}

// Filled terrain bands of one example (own levels; the loops stay inside the
// box, so no clip is needed).
void draw_example_terrain(SvgDocument& svg, const WorldView& w, const MapTransform& t) {
  const double lx = w.x_max_m - w.x_min_m;
  const double ly = w.y_max_m - w.y_min_m;
  const double cell = std::max(lx, ly) / 120.0;
  const auto nx = static_cast<std::size_t>(std::ceil(lx / cell)) + 1;
  const auto ny = static_cast<std::size_t>(std::ceil(ly / cell)) + 1;
  const HeightGrid grid = sample_terrain(w, nx, ny);
  const double zmax = *std::max_element(grid.z_m.begin(), grid.z_m.end());
  const double step = nice_step(std::max(zmax, 1.0), 8);
  svg.leaf("rect", {{"x", num(t.left_px)}, {"y", num(t.top_px)}, {"width", num(t.width_px)},
                    {"height", num(t.height_px)}, {"fill", terrain_colour(0.0)}});
  const std::vector<double> levels = ticks(step, zmax, step);
  for (std::size_t k = 0; k < levels.size(); ++k) {
    PathData d;
    for (const Polyline2& loop : region_loops(grid, levels[k])) {
      const Polyline2 l = simplify(loop, 0.5 / t.px_per_m, true);
      for (std::size_t i = 0; i < l.size(); ++i) {
        if (i == 0) {
          d.move_to(t.px(l[i].first), t.py(l[i].second));
        } else {
          d.line_to(t.px(l[i].first), t.py(l[i].second));
        }
      }
      if (!l.empty()) {
        d.close();
      }
    }
    if (!d.empty()) {
      svg.leaf("path", {{"class", "contour-band"},
                        {"d", d.str()},
                        {"fill", terrain_colour(static_cast<double>(k + 1) / static_cast<double>(levels.size()))},
                        {"fill-rule", "evenodd"},
                        {"stroke", "#5b4a32"},
                        {"stroke-opacity", "0.35"},
                        {"stroke-width", "0.5"}});
    }
  }
}

void draw_example(SvgDocument& svg, const CampaignScene& s, const CampaignExample& e, std::size_t index, double top) {
  svg.open("g", {{"class", "example"}, {"uav:index", std::to_string(index)}});
  svg.text_element("text", {{"x", num(kLeft - 40.0)}, {"y", num(top)}, {"font-size", "13"}, {"font-weight", "bold"}},
                   e.title);
  if (!e.subtitle.empty()) {
    svg.text_element("text", {{"x", num(kLeft - 40.0)}, {"y", num(top + 16.0)}, {"font-size", "11"}}, e.subtitle);
  }
  // Map.
  const MapTransform t = detail::fit_map(e.world, kLeft, top + 30.0, kExampleMap, kExampleMap);
  const std::string clip = "example-clip-" + std::to_string(index);
  svg.open("clipPath", {{"id", clip}});
  svg.leaf("rect", {{"x", num(t.left_px)}, {"y", num(t.top_px)}, {"width", num(t.width_px)},
                    {"height", num(t.height_px)}});
  svg.close("clipPath");
  svg.open("g", {{"class", "example-map"}});
  draw_example_terrain(svg, e.world, t);
  svg.open("g", {{"clip-path", "url(#" + clip + ")"}});
  for (std::size_t k = 0; k < e.flights.size(); ++k) {
    for (const uavexport::LocalRoute& r : e.flights[k].routes) {
      std::vector<std::pair<double, double>> pts;
      for (const Point3& p : r) {
        pts.emplace_back(t.px(p.x_m), t.py(p.y_m));
      }
      svg.leaf("polyline", {{"class", "planned-route"}, {"uav:series", s.series[k]}, {"points", points_attr(pts)},
                            {"fill", "none"}, {"stroke", s.colours[k]}, {"stroke-width", "1"},
                            {"stroke-dasharray", "4 3"}, {"stroke-opacity", "0.8"}});
    }
  }
  for (std::size_t k = 0; k < e.flights.size(); ++k) {
    if (e.flights[k].track.size() >= 2) {
      svg.leaf("polyline", {{"class", "flown-track"}, {"uav:series", s.series[k]},
                            {"points", points_attr(map_points(e.flights[k].track, t))}, {"fill", "none"},
                            {"stroke", s.colours[k]}, {"stroke-width", "2"}});
    }
  }
  svg.close("g");
  svg.leaf("rect", {{"x", num(t.left_px)}, {"y", num(t.top_px)}, {"width", num(t.width_px)},
                    {"height", num(t.height_px)}, {"fill", "none"}, {"stroke", "#222222"}, {"stroke-width", "1"}});
  detail::draw_start_marker(svg, t.px(e.start.x_m), t.py(e.start.y_m), "start");
  detail::draw_goal_marker(svg, t.px(e.goal.x_m), t.py(e.goal.y_m), "goal");
  svg.text_element("text",
                   {{"x", num(t.left_px)}, {"y", num(t.top_px + t.height_px + 14.0)}, {"font-size", "10"}},
                   detail::km_label(e.world.x_max_m - e.world.x_min_m) + " x " +
                       detail::km_label(e.world.y_max_m - e.world.y_min_m) + " km");
  svg.close("g");

  // Height above the terrain over time.
  double t_end = 1.0;
  for (const CampaignFlight& f : e.flights) {
    if (!f.track.empty()) {
      t_end = std::max(t_end, f.track.back().time_s);
    }
  }
  ChartAxes a;
  a.left_px = kLeft + kExampleMap + 90.0;
  a.top_px = top + 30.0;
  a.width_px = kWidth - a.left_px - 30.0;
  a.height_px = kExampleMap - 90.0;
  a.x_lo = 0.0;
  a.x_hi = t_end;
  a.y_lo = 0.0;
  a.y_hi = kClearanceTopM;
  svg.open("g", {{"class", "example-clearance"}});
  detail::draw_chart_axes(svg, a, nice_step(t_end, 8), 100.0, "mission time (s)",
                          "height above terrain (m)", 1.0, true);
  if (e.world.clearance_m > 0.0 && e.world.clearance_m < a.y_hi) {
    svg.leaf("line", {{"class", "required-clearance"}, {"x1", num(a.left_px)}, {"y1", num(a.py(e.world.clearance_m))},
                      {"x2", num(a.left_px + a.width_px)}, {"y2", num(a.py(e.world.clearance_m))},
                      {"stroke", "#c92a2a"}, {"stroke-width", "1.2"}, {"stroke-dasharray", "6 3"}});
    svg.text_element("text", {{"x", num(a.left_px + a.width_px - 4.0)}, {"y", num(a.py(e.world.clearance_m) - 4.0)},
                              {"text-anchor", "end"}, {"font-size", "9"}, {"fill", "#c92a2a"}},
                     "required clearance " + detail::metres_label(e.world.clearance_m));
  }
  for (std::size_t k = 0; k < e.flights.size(); ++k) {
    const CampaignFlight& f = e.flights[k];
    if (f.track.size() < 2) {
      continue;
    }
    std::vector<std::pair<double, double>> pts;
    for (const TrackSample& p : f.track) {
      const double h = std::clamp(p.z_m - e.world.terrain_at(p.x_m, p.y_m), 0.0, a.y_hi);
      pts.emplace_back(a.px(p.time_s), a.py(h));
    }
    svg.leaf("polyline", {{"class", "clearance"}, {"uav:series", s.series[k]}, {"points", points_attr(pts)},
                          {"fill", "none"}, {"stroke", s.colours[k]}, {"stroke-width", "1.6"}});
  }
  double ny = a.top_px + a.height_px + 48.0;
  for (std::size_t k = 0; k < e.flights.size(); ++k) {
    svg.leaf("rect", {{"x", num(a.left_px)}, {"y", num(ny - 9.0)}, {"width", "12"}, {"height", "10"},
                      {"fill", s.colours[k]}});
    svg.text_element("text", {{"x", num(a.left_px + 18.0)}, {"y", num(ny)}, {"font-size", "11"}},
                     s.series[k] + ": " + e.flights[k].note);
    ny += 15.0;
  }
  svg.close("g");
  svg.close("g");
}

}  // namespace

std::string render_campaign_svg(const CampaignScene& s) {
  validate(s);
  const double height = kRatesTop + kRatesHeight + 80.0 + static_cast<double>(s.examples.size()) * kExampleHeight;
  SvgDocument svg(kWidth, height);
  svg.comment("uav-sim --campaign: outcome rates per policy (95 % Wilson intervals) and example flights");
  svg.leaf("rect", {{"x", "0"}, {"y", "0"}, {"width", num(kWidth)}, {"height", num(height)}, {"fill", "#ffffff"}});
  svg.open("g", {{"font-family", detail::kFont}, {"fill", "#222222"}});
  svg.text_element("text", {{"x", num(kLeft - 40.0)}, {"y", "28"}, {"font-size", "17"}, {"font-weight", "bold"}},
                   s.title);
  if (!s.subtitle.empty()) {
    svg.text_element("text", {{"x", num(kLeft - 40.0)}, {"y", "48"}, {"font-size", "12"}}, s.subtitle);
  }
  // Legend.
  svg.open("g", {{"id", "legend"}, {"font-size", "12"}});
  double lx = kLeft - 40.0;
  for (std::size_t k = 0; k < s.series.size(); ++k) {
    svg.leaf("rect", {{"x", num(lx)}, {"y", "59"}, {"width", "14"}, {"height", "11"}, {"fill", s.colours[k]}});
    svg.text_element("text", {{"x", num(lx + 20.0)}, {"y", "69"}}, s.series[k]);
    lx += 150.0;
  }
  svg.text_element("text", {{"x", num(lx)}, {"y", "69"}, {"font-size", "11"}},
                   "bars: share of missions; whiskers: 95 % Wilson interval; numbers: missions");
  svg.close("g");

  svg.open("g", {{"id", "rates"}});
  draw_rate_chart(svg, s, {&s.goal}, "goal", kLeft, 190.0, 1.0, "missions (%)");
  std::vector<const CampaignOutcome*> f;
  double top = 0.0;
  for (const CampaignOutcome& o : s.failures) {
    f.push_back(&o);
    for (const CampaignRate& r : o.series) {
      top = std::max(top, r.hi);
    }
  }
  if (!f.empty()) {
    const double want = std::max(top, 0.01) * 1.15;  // room for the labels above the whiskers
    const double step = nice_step(want, 4);
    const double y_max = std::min(1.0, std::ceil(want / step) * step);
    draw_rate_chart(svg, s, f, "failures", kLeft + 300.0, kWidth - kLeft - 330.0, y_max, "missions (%)");
  }
  svg.close("g");

  svg.open("g", {{"id", "examples"}});
  double y = kRatesTop + kRatesHeight + 70.0;
  for (std::size_t i = 0; i < s.examples.size(); ++i) {
    draw_example(svg, s, s.examples[i], i, y);
    y += kExampleHeight;
  }
  svg.close("g");
  svg.close("g");
  return svg.finish();
}

void write_campaign_picture(const CampaignScene& scene, const std::string& svg_path, const std::string& png_path) {
  write_svg_and_png(render_campaign_svg(scene), svg_path, png_path);
}

}  // namespace render
