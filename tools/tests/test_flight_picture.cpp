// The flight picture: track vs planned routes, limits over time, fault events.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "render/flight_picture.hpp"
#include "seed_scenario.hpp"
#include "svg_test_util.hpp"

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

render::FlightScene scene() {
  render::FlightScene s;
  s.world = seed::world();
  s.start = seed::start();
  s.goal = seed::goal();
  s.title = "Flight <test>";
  s.routes.push_back({0.0, "START_OF_FLIGHT", seed::uav1_route()});
  auto r2 = seed::uav2_route();
  r2.front() = {4000.0, 2000.0, 900.0};
  s.routes.push_back({120.0, "LIMITS_CHANGED", r2});
  for (int i = 0; i <= 300; i += 2) {
    const double t = i;
    const double f = t / 300.0;
    s.track.push_back({t, 2000.0 + 5000.0 * f, 1000.0 + 6000.0 * f * f, 500.0 + 300.0 * f});
    // Available power drops at the fault; the AUX frame is stale for 10 s (NaN = n/a).
    const double p = (t > 200.0 && t < 212.0) ? std::nan("") : (t < 100.0 ? 22000.0 : 15400.0);
    s.limits.push_back({t, (t < 100.0 ? 26.87 : 18.2) * kDeg, 47.34 * kDeg, p});
  }
  s.events.push_back({100.0, "engine power loss 30 %"});
  s.events.push_back({200.0, "ENG_AUX stale"});
  return s;
}

TEST(FlightPicture, StructureTrackRoutesLimitsEvents) {
  const render::FlightScene s = scene();
  const std::string text = render::render_flight_svg(s);
  const auto root = minixml::parse(text);
  EXPECT_EQ(root->attr("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(svgtest::non_svg11(*root), "");
  const minixml::Element* map = root->by_id("map");
  ASSERT_NE(map, nullptr);
  const svgtest::MapTransform t(*map);

  const auto routes = map->all("polyline", "planned-route");
  ASSERT_EQ(routes.size(), 2U);
  EXPECT_EQ(routes[1]->attr("uav:route-index"), "2");
  EXPECT_DOUBLE_EQ(std::stod(routes[1]->attr("uav:time-s")), 120.0);
  EXPECT_NE(routes[0]->attr("stroke"), routes[1]->attr("stroke"));  // each replan its own colour
  const auto r2 = svgtest::parse_points(routes[1]->attr("points"));
  ASSERT_EQ(r2.size(), s.routes[1].waypoints.size());
  EXPECT_NEAR(r2[0].first, t.px(4000.0), 0.01);
  EXPECT_NEAR(r2[0].second, t.py(2000.0), 0.01);

  const auto track = map->all("polyline", "flown-track");
  ASSERT_EQ(track.size(), 1U);
  const auto tp = svgtest::parse_points(track[0]->attr("points"));
  ASSERT_EQ(tp.size(), s.track.size());
  EXPECT_NEAR(tp.back().first, t.px(s.track.back().x_m), 0.01);
  EXPECT_EQ(map->all("g", "replan-marker").size(), 2U);
  EXPECT_EQ(map->all("g", "event-marker").size(), 2U);

  const minixml::Element* limits = root->by_id("limits");
  ASSERT_NE(limits, nullptr);
  const auto panels = limits->all("g", "limits-panel");
  ASSERT_EQ(panels.size(), 3U);
  EXPECT_EQ(panels[0]->attr("uav:quantity"), "theta_max");
  EXPECT_EQ(panels[1]->attr("uav:quantity"), "beta_max");
  EXPECT_EQ(panels[2]->attr("uav:quantity"), "power_available");
  for (const minixml::Element* p : panels) {
    const auto ev = p->all("line", "fault-event");
    ASSERT_EQ(ev.size(), 2U);
    EXPECT_DOUBLE_EQ(std::stod(ev[0]->attr("uav:time-s")), 100.0);
    EXPECT_DOUBLE_EQ(std::stod(ev[1]->attr("uav:time-s")), 200.0);
    EXPECT_EQ(p->all("line", "replan-tick").size(), 2U);
  }
  // Power is not available for 10 s: the series has a gap, not a drop to zero.
  EXPECT_EQ(panels[2]->all("polyline", "limits-series").size(), 2U);
  EXPECT_EQ(panels[0]->all("polyline", "limits-series").size(), 1U);

  // theta_max read back in degrees through the panel's declared axis.
  const double top = std::stod(panels[0]->attr("uav:top-px"));
  const double h = std::stod(panels[0]->attr("uav:height-px"));
  const double vmin = std::stod(panels[0]->attr("uav:value-min"));
  const double vmax = std::stod(panels[0]->attr("uav:value-max"));
  const auto series = svgtest::parse_points(panels[0]->all("polyline", "limits-series")[0]->attr("points"));
  ASSERT_EQ(series.size(), s.limits.size());
  EXPECT_NEAR(vmax - (series.front().second - top) / h * (vmax - vmin), 26.87, 0.02);
  EXPECT_NEAR(vmax - (series.back().second - top) / h * (vmax - vmin), 18.2, 0.02);

  const minixml::Element* legend = root->by_id("legend");
  ASSERT_NE(legend, nullptr);
  const std::string lt = legend->all_text();
  // Route ids as the summary and the JSON give them (issue 12: the legend said 1/2 for ids 0/1).
  EXPECT_NE(lt.find("route 1, t = 120.0 s (LIMITS_CHANGED)"), std::string::npos) << lt;
  EXPECT_NE(lt.find("route 0, t = 0.0 s (START_OF_FLIGHT)"), std::string::npos) << lt;
  EXPECT_NE(lt.find("E1  t = 100.0 s  engine power loss 30 %"), std::string::npos);
  EXPECT_EQ(root->all("text", "title")[0]->text, "Flight <test>");
  EXPECT_EQ(text, render::render_flight_svg(s));  // deterministic
}

// Index of an element in document order (drawing order: later is on top).
std::size_t order_of(const minixml::Element& root, const minixml::Element* e) {
  const auto all = root.all("");
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i] == e) {
      return i;
    }
  }
  return all.size();
}

// issue 12: the planned routes lay exactly under the flown track, and the
// replan marker under the event marker at the same place.
TEST(FlightPicture, RoutesAndReplanMarkersAreDrawnOnTop) {
  const render::FlightScene s = scene();
  const auto root = minixml::parse(render::render_flight_svg(s));
  const minixml::Element* map = root->by_id("map");
  ASSERT_NE(map, nullptr);
  const auto track = map->all("polyline", "flown-track");
  ASSERT_EQ(track.size(), 1U);
  for (const minixml::Element* r : map->all("polyline", "planned-route")) {
    EXPECT_GT(order_of(*root, r), order_of(*root, track[0]));
  }
  const auto events = map->all("g", "event-marker");
  ASSERT_FALSE(events.empty());
  for (const minixml::Element* m : map->all("g", "replan-marker")) {
    EXPECT_GT(order_of(*root, m), order_of(*root, events.back()));
  }
}

// issue 12: colours repeated after four routes. Ten routes: ten different
// looks (stroke colour and dash pattern), and the legend names each by id.
TEST(FlightPicture, EveryRouteOfALongFlightLooksDifferent) {
  render::FlightScene s = scene();
  s.routes.clear();
  for (int i = 0; i < 10; ++i) {
    auto r = seed::uav1_route();
    r.front().x_m += 100.0 * i;
    render::PlannedRoute pr{10.0 * i, "LIMITS_CHANGED", r};
    pr.id = 20 + i;
    s.routes.push_back(pr);
  }
  const auto root = minixml::parse(render::render_flight_svg(s));
  const auto routes = root->by_id("map")->all("polyline", "planned-route");
  ASSERT_EQ(routes.size(), 10U);
  std::set<std::string> looks;
  std::set<std::string> colours;
  for (const minixml::Element* r : routes) {
    looks.insert(r->attr("stroke") + " " + r->attr("stroke-dasharray"));
    colours.insert(r->attr("stroke"));
  }
  EXPECT_EQ(looks.size(), 10U);
  EXPECT_GE(colours.size(), 8U);
  EXPECT_EQ(routes[3]->attr("uav:route-id"), "23");
  EXPECT_NE(root->by_id("legend")->all_text().find("route 29, t = 90.0 s"), std::string::npos);
}

// issue 12: the panel titles sat on the data lines. Each title is above its
// panel's plot area.
TEST(FlightPicture, PanelTitlesAreOutsideThePlots) {
  const auto root = minixml::parse(render::render_flight_svg(scene()));
  std::vector<const minixml::Element*> panels = root->by_id("limits")->all("g", "limits-panel");
  panels.push_back(root->by_id("altitude"));
  for (const minixml::Element* p : panels) {
    ASSERT_NE(p, nullptr);
    const double top = std::stod(p->attr("uav:top-px"));
    const auto titles = p->all("text", "panel-title");
    ASSERT_EQ(titles.size(), 1U);
    EXPECT_LT(std::stod(titles[0]->attr("y")), top) << titles[0]->text;
  }
}

// issue 12: an altitude panel along the track: flown altitude, the planned
// altitude of the route in force, the terrain under the aircraft and the
// clearance line, on the limits' time axis. Read back through the panel's
// declared axes and compared with values computed here.
TEST(FlightPicture, AltitudePanelShowsFlownPlannedTerrainAndClearance) {
  render::FlightScene s = scene();
  // One straight route from (2000, 1000, 500) to (7000, 1000, 900) and a
  // track along it 50 m higher than planned.
  s.routes.clear();
  s.routes.push_back({0.0, "START_OF_FLIGHT", {{2000.0, 1000.0, 500.0}, {7000.0, 1000.0, 900.0}}});
  s.track.clear();
  for (int i = 0; i <= 100; ++i) {
    const double f = i / 100.0;
    s.track.push_back({2.0 * i, 2000.0 + 5000.0 * f, 1000.0, 550.0 + 400.0 * f});
  }
  const auto root = minixml::parse(render::render_flight_svg(s));
  const minixml::Element* alt = root->by_id("altitude");
  ASSERT_NE(alt, nullptr);
  const svgtest::PanelBox box(*alt);
  const double zmin = std::stod(alt->attr("uav:value-min"));
  const double zmax = std::stod(alt->attr("uav:value-max"));
  const double t0 = std::stod(root->by_id("limits")->attr("uav:time-min-s"));
  const double t1 = std::stod(root->by_id("limits")->attr("uav:time-max-s"));
  const auto z_of = [&](double py) { return box.value_at_row(py, zmin, zmax); };
  const auto t_of = [&](double px) { return box.value_at_column(px, t0, t1); };

  const auto flown = alt->all("polyline", "flown-altitude");
  ASSERT_EQ(flown.size(), 1U);
  const auto fp = svgtest::parse_points(flown[0]->attr("points"));
  ASSERT_EQ(fp.size(), s.track.size());
  EXPECT_NEAR(z_of(fp[50].second), 750.0, 1.0);
  EXPECT_NEAR(t_of(fp[50].first), 100.0, 0.1);

  const auto planned = alt->all("polyline", "planned-altitude");
  ASSERT_EQ(planned.size(), 1U);
  const auto pp = svgtest::parse_points(planned[0]->attr("points"));
  ASSERT_FALSE(pp.empty());
  for (const auto& [px, py] : pp) {
    const double f = std::clamp(t_of(px) / 200.0, 0.0, 1.0);  // the track's x runs linearly with time
    EXPECT_NEAR(z_of(py), 500.0 + 400.0 * f, 2.0) << t_of(px);
  }

  const auto terrain = alt->all("polyline", "terrain-under-track");
  const auto clearance = alt->all("polyline", "clearance-under-track");
  ASSERT_EQ(terrain.size(), 1U);
  ASSERT_EQ(clearance.size(), 1U);
  const auto tp = svgtest::parse_points(terrain[0]->attr("points"));
  const auto cp = svgtest::parse_points(clearance[0]->attr("points"));
  ASSERT_EQ(tp.size(), s.track.size());
  ASSERT_EQ(cp.size(), s.track.size());
  for (std::size_t i = 0; i < tp.size(); i += 10) {
    const double want = render::gaussian_terrain_m(s.world.peaks, s.track[i].x_m, s.track[i].y_m);
    EXPECT_NEAR(z_of(tp[i].second), want, 1.0) << i;
    EXPECT_NEAR(z_of(cp[i].second), want + s.world.clearance_m, 1.0) << i;
  }
  EXPECT_FALSE(alt->all("polygon", "terrain-area").empty());
}

TEST(FlightPicture, RejectsBadInput) {
  render::FlightScene s = scene();
  s.track[3].time_s = -1.0;  // goes backwards
  EXPECT_THROW((void)render::render_flight_svg(s), std::invalid_argument);
  s = scene();
  s.routes[0].waypoints.resize(1);
  EXPECT_THROW((void)render::render_flight_svg(s), std::invalid_argument);
  s = scene();
  s.track[0].x_m = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)render::render_flight_svg(s), std::invalid_argument);
}

TEST(FlightPicture, EmptyFlightIsStillAPicture) {
  render::FlightScene s;
  s.world = seed::world();
  s.start = seed::start();
  s.goal = seed::goal();
  const auto root = minixml::parse(render::render_flight_svg(s));
  EXPECT_EQ(root->by_id("limits")->all("g", "limits-panel").size(), 3U);
  EXPECT_TRUE(root->all("polyline", "flown-track").empty());
}

}  // namespace
