// The plan picture of the seed scenario, read back as XML and checked against
// the scenario itself: contours against the terrain function, the route and
// its fly-by arcs against geometry computed here, the profile against the
// terrain under the route.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "render/plan_picture.hpp"
#include "render/route_shapes.hpp"
#include "seed_scenario.hpp"
#include "svg_test_util.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Rendered {
  std::string text;
  std::unique_ptr<minixml::Element> root;
};

Rendered render_scene(const render::PlanScene& s, const render::PlanPictureOptions& o) {
  Rendered r;
  r.text = render::render_plan_svg(s, o);
  r.root = minixml::parse(r.text);  // throws unless well formed
  return r;
}

render::PlanPictureOptions seed_options() {
  render::PlanPictureOptions o;
  o.contour_interval_m = 500.0;
  return o;
}

double heading_change(const render::Point3& a, const render::Point3& b, const render::Point3& c) {
  double d = std::atan2(c.y_m - b.y_m, c.x_m - b.x_m) - std::atan2(b.y_m - a.y_m, b.x_m - a.x_m);
  if (d > kPi) {
    d -= 2.0 * kPi;
  }
  if (d < -kPi) {
    d += 2.0 * kPi;
  }
  return d;
}

TEST(PlanPicture, IsSvg11WithViewBox) {
  const Rendered r = render_scene(seed::uav1_scene(), seed_options());
  EXPECT_EQ(r.root->tag, "svg");
  EXPECT_EQ(r.root->attr("xmlns"), "http://www.w3.org/2000/svg");
  EXPECT_EQ(r.root->attr("version"), "1.1");
  EXPECT_EQ(r.root->attr("xmlns:uav"), "urn:x-uav-route-planner:svg-metadata");
  EXPECT_EQ(svgtest::non_svg11(*r.root), "");  // only SVG 1.1 elements and attributes (+ uav: metadata)
  std::istringstream vb(r.root->attr("viewBox"));
  double x = -1, y = -1, w = 0, h = 0;
  vb >> x >> y >> w >> h;
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(y, 0.0);
  EXPECT_EQ(w, std::stod(r.root->attr("width")));
  EXPECT_EQ(h, std::stod(r.root->attr("height")));
  EXPECT_EQ(r.text.rfind("<?xml version=\"1.0\"", 0), 0U);
}

TEST(PlanPicture, FilledContoursMatchTheTerrain) {
  const render::PlanScene scene = seed::uav1_scene();
  const Rendered r = render_scene(scene, seed_options());
  const minixml::Element* terrain = r.root->by_id("terrain");
  ASSERT_NE(terrain, nullptr);
  // Expected levels: multiples of 500 m strictly inside the terrain's range (searched here on a 10 m grid).
  double zmin = 1e9;
  double zmax = -1e9;
  for (double x = 0.0; x <= 8000.0; x += 10.0) {
    for (double y = 0.0; y <= 8000.0; y += 10.0) {
      const double z = scene.world.terrain_at(x, y);
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
  }
  std::vector<double> expected;
  for (double l = 500.0; l < zmax; l += 500.0) {
    if (l > zmin) {
      expected.push_back(l);
    }
  }
  ASSERT_EQ(expected.size(), 7U);  // 500 .. 3500 m (the two peaks overlap to ~3570 m)
  std::vector<const minixml::Element*> bands;
  for (const minixml::Element* e : terrain->all("path", "contour-band")) {
    bands.push_back(e);
  }
  ASSERT_EQ(bands.size(), expected.size());
  std::set<std::string> fills;
  for (std::size_t i = 0; i < bands.size(); ++i) {
    EXPECT_DOUBLE_EQ(std::stod(bands[i]->attr("uav:level-m")), expected[i]);
    EXPECT_EQ(bands[i]->attr("fill-rule"), "evenodd");
    fills.insert(bands[i]->attr("fill"));
  }
  EXPECT_EQ(fills.size(), bands.size());  // one colour per band
  EXPECT_EQ(terrain->all("", "contour-line").size(), expected.size());
  EXPECT_EQ(terrain->all("rect", "contour-base").size(), 1U);

  // The 1500 m band, read back from the picture, covers exactly the ground above 1500 m.
  const svgtest::MapTransform t(*r.root->by_id("map"));
  const auto loops = svgtest::parse_polygons(bands[2]->attr("d"));
  ASSERT_DOUBLE_EQ(std::stod(bands[2]->attr("uav:level-m")), 1500.0);
  int checked = 0;
  for (double x = 25.0; x < 8000.0; x += 97.0) {
    for (double y = 25.0; y < 8000.0; y += 103.0) {
      const double z = scene.world.terrain_at(x, y);
      if (std::fabs(z - 1500.0) < 120.0) {  // within ~2 grid cells of the line at the steepest slope
        continue;
      }
      ASSERT_EQ(svgtest::inside_evenodd(loops, t.px(x), t.py(y)), z >= 1500.0) << x << "," << y << " z=" << z;
      ++checked;
    }
  }
  EXPECT_GT(checked, 5000);
}

TEST(PlanPicture, RoutePolylineAndOneFlyByArcPerInteriorWaypoint) {
  const render::PlanScene scene = seed::uav1_scene();
  const Rendered r = render_scene(scene, seed_options());
  const svgtest::MapTransform t(*r.root->by_id("map"));
  const minixml::Element* route = r.root->by_id("route");
  ASSERT_NE(route, nullptr);
  const auto polylines = route->all("polyline", "route");
  ASSERT_EQ(polylines.size(), 1U);
  const auto pts = svgtest::parse_points(polylines[0]->attr("points"));
  ASSERT_EQ(pts.size(), scene.route.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(pts[i].first, t.px(scene.route[i].x_m), 0.01);
    EXPECT_NEAR(pts[i].second, t.py(scene.route[i].y_m), 0.01);
  }
  EXPECT_EQ(route->all("g", "waypoint").size(), scene.route.size() - 2);

  const auto arcs = route->all("path", "turn-arc");
  EXPECT_EQ(route->all("", "turn-arc-skipped").size(), 0U);
  ASSERT_EQ(arcs.size(), scene.route.size() - 2);  // every seed turn fits r_min = 726.2 m
  for (const minixml::Element* e : arcs) {
    const std::size_t k = std::stoul(e->attr("uav:waypoint"));
    ASSERT_GE(k, 1U);
    ASSERT_LE(k, scene.route.size() - 2);
    const auto& a = scene.route[k - 1];
    const auto& p = scene.route[k];
    const auto& b = scene.route[k + 1];
    const double turn = heading_change(a, p, b);
    const double d = seed::kUav1TurnRadius_m * std::tan(std::fabs(turn) / 2.0);
    const double lin = std::hypot(p.x_m - a.x_m, p.y_m - a.y_m);
    const double lout = std::hypot(b.x_m - p.x_m, b.y_m - p.y_m);
    const double sx = p.x_m - d * (p.x_m - a.x_m) / lin;
    const double sy = p.y_m - d * (p.y_m - a.y_m) / lin;
    const double ex = p.x_m + d * (b.x_m - p.x_m) / lout;
    const double ey = p.y_m + d * (b.y_m - p.y_m) / lout;
    const svgtest::Arc arc = svgtest::parse_arc(e->attr("d"));
    EXPECT_NEAR(arc.from.first, t.px(sx), 0.01) << "waypoint " << k;
    EXPECT_NEAR(arc.from.second, t.py(sy), 0.01);
    EXPECT_NEAR(arc.to.first, t.px(ex), 0.01);
    EXPECT_NEAR(arc.to.second, t.py(ey), 0.01);
    EXPECT_NEAR(arc.rx, seed::kUav1TurnRadius_m * t.px_per_m, 0.01);
    EXPECT_EQ(arc.large, 0);
    // A left turn runs counter-clockwise on the map = SVG's negative sweep (y down).
    EXPECT_EQ(arc.sweep, turn > 0.0 ? 0 : 1) << "waypoint " << k << " turn " << turn;
    EXPECT_NEAR(std::stod(e->attr("uav:turn-deg")), turn * 180.0 / kPi, 0.006);
  }
}

TEST(PlanPicture, ArcsThatDoNotFitAreSkippedAndMarked) {
  render::PlanScene s = seed::uav1_scene();
  // A zigzag with 600 m legs and 90 deg turns: an arc of r = 726 m needs 726 m on each leg.
  s.route = {{1000, 1000, 800}, {1600, 1000, 800}, {1600, 1600, 800}, {2200, 1600, 800}, {2200, 6000, 800}};
  const Rendered r = render_scene(s, seed_options());
  const minixml::Element* route = r.root->by_id("route");
  const auto fitted = route->all("path", "turn-arc");
  const auto skipped = route->all("g", "turn-arc-skipped");
  EXPECT_EQ(fitted.size() + skipped.size(), 3U);
  EXPECT_EQ(skipped.size(), 3U);
  // With r = 100 m the tangents are 100 m and every leg has room for two.
  s.turn_radius_m = 100.0;
  const Rendered r2 = render_scene(s, seed_options());
  EXPECT_EQ(r2.root->by_id("route")->all("path", "turn-arc").size(), 3U);
  // The geometry helper: tangent distance of a 90 deg turn is exactly r.
  const auto arcs = render::fly_by_arcs(s.route, 100.0);
  ASSERT_EQ(arcs.size(), 3U);
  EXPECT_NEAR(arcs[0].tangent_distance_m, 100.0, 1e-9);
  EXPECT_NEAR(std::hypot(arcs[0].centre_x_m - 1500.0, arcs[0].centre_y_m - 1100.0), 0.0,
              1e-9);  // left turn: centre north
}

// Position along the route at horizontal distance d (test's own walk).
render::Point3 along(const uavexport::LocalRoute& r, double d) {
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    const double len = std::hypot(r[i + 1].x_m - r[i].x_m, r[i + 1].y_m - r[i].y_m);
    if (d <= len || i + 2 == r.size()) {
      const double f = len > 0.0 ? std::min(1.0, d / len) : 0.0;
      return {r[i].x_m + f * (r[i + 1].x_m - r[i].x_m), r[i].y_m + f * (r[i + 1].y_m - r[i].y_m),
              r[i].z_m + f * (r[i + 1].z_m - r[i].z_m)};
    }
    d -= len;
  }
  return r.back();
}

TEST(PlanPicture, ProfileShowsRouteTerrainAndClearanceLine) {
  const render::PlanScene scene = seed::uav1_scene();
  const Rendered r = render_scene(scene, seed_options());
  const minixml::Element* prof = r.root->by_id("profile");
  ASSERT_NE(prof, nullptr);
  const svgtest::PanelBox box(*prof);
  const double dmax = std::stod(prof->attr("uav:distance-max-m"));
  const double zlo = std::stod(prof->attr("uav:altitude-min-m"));
  const double zhi = std::stod(prof->attr("uav:altitude-max-m"));
  auto to_d = [&](double px) { return (px - box.left_px) / box.width_px * dmax; };
  auto to_z = [&](double py) { return box.value_at_row(py, zlo, zhi); };

  double total = 0.0;
  for (std::size_t i = 1; i < scene.route.size(); ++i) {
    total += std::hypot(scene.route[i].x_m - scene.route[i - 1].x_m, scene.route[i].y_m - scene.route[i - 1].y_m);
  }
  EXPECT_NEAR(dmax, total, 0.01);

  const auto terrain = prof->all("polyline", "profile-terrain");
  const auto clearance = prof->all("polyline", "profile-clearance");
  const auto route = prof->all("polyline", "profile-route");
  ASSERT_EQ(terrain.size(), 1U);
  ASSERT_EQ(clearance.size(), 1U);
  ASSERT_EQ(route.size(), 1U);
  EXPECT_EQ(prof->all("polygon", "profile-terrain-area").size(), 1U);

  const auto tp = svgtest::parse_points(terrain[0]->attr("points"));
  const auto cp = svgtest::parse_points(clearance[0]->attr("points"));
  ASSERT_EQ(tp.size(), cp.size());
  EXPECT_GE(tp.size(), static_cast<std::size_t>(total / 10.0));  // sampled at least every 10 m
  for (std::size_t i = 0; i < tp.size(); i += 7) {
    const double d = to_d(tp[i].first);
    const render::Point3 p = along(scene.route, d);
    const double zt = scene.world.terrain_at(p.x_m, p.y_m);
    EXPECT_NEAR(to_z(tp[i].second), zt, 0.3) << "at " << d << " m";
    EXPECT_NEAR(to_z(cp[i].second), zt + 100.0, 0.3) << "at " << d << " m";
  }
  const auto rp = svgtest::parse_points(route[0]->attr("points"));
  ASSERT_EQ(rp.size(), scene.route.size());
  double d = 0.0;
  for (std::size_t i = 0; i < rp.size(); ++i) {
    if (i > 0) {
      d += std::hypot(scene.route[i].x_m - scene.route[i - 1].x_m, scene.route[i].y_m - scene.route[i - 1].y_m);
    }
    EXPECT_NEAR(to_d(rp[i].first), d, 0.1);
    EXPECT_NEAR(to_z(rp[i].second), scene.route[i].z_m, 0.1);
  }
  // Closest approach to the clearance line, searched here every metre.
  double best = 1e9;
  for (double s = 0.0; s <= total; s += 1.0) {
    const render::Point3 p = along(scene.route, s);
    best = std::min(best, p.z_m - scene.world.terrain_at(p.x_m, p.y_m) - 100.0);
  }
  const auto mm = prof->all("g", "profile-min-margin");
  ASSERT_EQ(mm.size(), 1U);
  EXPECT_FALSE(mm[0]->has_class("violated"));
  EXPECT_NEAR(std::stod(mm[0]->attr("uav:min-margin-m")), best, 1.0);
  EXPECT_GT(best, 0.0);  // the seed's route keeps the clearance
}

TEST(PlanPicture, LegendListsEverySymbol) {
  render::PlanScene s = seed::uav1_scene();
  s.world.no_fly.push_back({4200.0, 1700.0, 500.0, 1800.0});  // x, y, radius, top
  s.title = "seed <A&B>";                                      // text is escaped
  const Rendered r = render_scene(s, seed_options());
  const minixml::Element* legend = r.root->by_id("legend");
  ASSERT_NE(legend, nullptr);
  ASSERT_NE(legend->by_id("terrain-scale"), nullptr);
  std::string all;
  for (const minixml::Element* e : legend->all("g", "legend-entry")) {
    all += e->all_text() + "|";
  }
  for (const char* want :
       {"route, 4 legs", "turn arc, r_min = 726 m", "waypoint", "start", "goal", "peak", "no-fly zone",
        "route altitude", "terrain under the route", "clearance line (terrain + 100 m)"}) {
    EXPECT_NE(all.find(want), std::string::npos) << want << " missing in " << all;
  }
  // The zone: drawn with its label and top altitude, and the route flies through it.
  const auto zones = r.root->by_id("no-fly")->all("g", "no-fly");
  ASSERT_EQ(zones.size(), 1U);
  EXPECT_EQ(zones[0]->attr("uav:ceiling-m"), "1800");
  EXPECT_NE(zones[0]->all_text().find("NFZ 1: radius 500 m, up to 1800 m"), std::string::npos) << zones[0]->all_text();
  EXPECT_NE(r.text.find("seed &lt;A&amp;B&gt;"), std::string::npos);
  const auto pz = r.root->by_id("profile")->all("g", "profile-nofly");
  ASSERT_EQ(pz.size(), 1U);
  EXPECT_TRUE(pz[0]->has_class("violated"));
}

TEST(PlanPicture, RoadmapOverlayOnlyWhenAsked) {
  render::PlanScene s = seed::uav1_scene();
  s.roadmap.nodes = {{1000, 1000, 900}, {2000, 1500, 900}, {3000, 1200, 900}};
  s.roadmap.edges = {{0, 1}, {1, 2}};
  render::PlanPictureOptions o = seed_options();
  EXPECT_EQ(render_scene(s, o).root->by_id("roadmap"), nullptr);
  o.show_roadmap = true;
  const Rendered r = render_scene(s, o);
  EXPECT_EQ(svgtest::non_svg11(*r.root), "");
  const minixml::Element* rm = r.root->by_id("roadmap");
  ASSERT_NE(rm, nullptr);
  EXPECT_EQ(rm->all("path", "roadmap-edges")[0]->attr("uav:count"), "2");
  EXPECT_EQ(rm->all("path", "roadmap-nodes")[0]->attr("uav:count"), "3");
  s.roadmap.edges.push_back({1, 7});
  EXPECT_THROW((void)render::render_plan_svg(s, o), std::invalid_argument);
}

TEST(PlanPicture, NoRouteStillDrawsTheScenario) {
  render::PlanScene s = seed::uav1_scene();
  s.route.clear();
  const Rendered r = render_scene(s, seed_options());
  EXPECT_EQ(r.root->by_id("route"), nullptr);
  ASSERT_NE(r.root->by_id("profile"), nullptr);
  EXPECT_EQ(r.root->by_id("profile")->attr("uav:empty"), "true");
  EXPECT_EQ(r.root->all("g", "start").size(), 1U);
  EXPECT_EQ(r.root->all("g", "goal").size(), 1U);
}

TEST(PlanPicture, DeterministicAndEscaped) {
  render::PlanScene s = seed::uav1_scene();
  s.title = "A <b> & 'c' \"d\"";
  const std::string a = render::render_plan_svg(s, seed_options());
  const std::string b = render::render_plan_svg(s, seed_options());
  EXPECT_EQ(a, b);
  const auto root = minixml::parse(a);
  const auto titles = root->all("text", "title");
  ASSERT_EQ(titles.size(), 1U);
  EXPECT_EQ(titles[0]->text, "A <b> & 'c' \"d\"");
}

TEST(PlanPicture, RejectsBadScenes) {
  render::PlanScene s = seed::uav1_scene();
  s.route[2].x_m = std::nan("");
  EXPECT_THROW((void)render::render_plan_svg(s), std::invalid_argument);
  s = seed::uav1_scene();
  s.world.x_max_m = s.world.x_min_m;
  EXPECT_THROW((void)render::render_plan_svg(s), std::invalid_argument);
  s = seed::uav1_scene();
  s.turn_radius_m = -5.0;
  EXPECT_THROW((void)render::render_plan_svg(s), std::invalid_argument);
  s = seed::uav1_scene();
  render::PlanPictureOptions o;
  o.profile_step_m = 0.0;
  EXPECT_THROW((void)render::render_plan_svg(s, o), std::invalid_argument);
}

}  // namespace
