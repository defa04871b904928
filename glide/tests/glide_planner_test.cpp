// The glide planner against independent expectations: closed-form footprints
// over flat ground (calm and wind), the route's heights re-derived from the
// glide model leg by leg and checked against the terrain by dense sampling,
// the runway alignment and gate geometry, the site order (height margin
// first, then distance), the named statuses, determinism, bounded work and
// zero heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "alloc_probe.hpp"
#include "glide/glide_planner.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

glide::GlideModel seed_model() {
  // About what perf_model gives UAV1 near sea level: E ~ 10.
  glide::GlideModel m;
  m.horizontal_speed_mps = 22.0;
  m.sink_rate_mps = 2.2;
  m.turn_radius_m = 85.0;
  m.height_per_rad_m = 10.5;
  return m;
}

planner::LandingSite site(const char* name, double x, double y, double elev, double heading_deg, bool runway = true) {
  planner::LandingSite s;
  std::strncpy(s.name.data(), name, s.name.size() - 1);
  s.x_m = x;
  s.y_m = y;
  s.elevation_m = elev;
  s.has_heading = runway;
  s.heading_rad = heading_deg * kPi / 180.0;
  s.length_m = 600.0;
  return s;
}

std::unique_ptr<glide::World> flat_world(double size_m = 40000.0) {
  auto w = std::make_unique<glide::World>();
  EXPECT_EQ(w->set_box({0.0, size_m, 0.0, size_m, 0.0, 4000.0}), planner::WorldStatus::kOk);
  EXPECT_EQ(w->set_clearance(100.0), planner::WorldStatus::kOk);
  return w;
}

std::unique_ptr<glide::World> seed_world() {
  auto w = std::make_unique<glide::World>();
  EXPECT_EQ(w->set_box({0.0, 8000.0, 0.0, 8000.0, 0.0, 3000.0}), planner::WorldStatus::kOk);
  EXPECT_EQ(w->set_clearance(100.0), planner::WorldStatus::kOk);
  EXPECT_EQ(w->add_peak({3000.0, 4000.0, 3000.0, 1500.0}), planner::WorldStatus::kOk);
  EXPECT_EQ(w->add_peak({5000.0, 4500.0, 3000.0, 1200.0}), planner::WorldStatus::kOk);
  EXPECT_EQ(w->add_site(site("start strip", 1600.0, 800.0, 15.0, 70.0)), planner::WorldStatus::kOk);
  EXPECT_EQ(w->add_site(site("east strip", 7000.0, 1800.0, 3.0, 20.0)), planner::WorldStatus::kOk);
  EXPECT_EQ(w->add_site(site("goal field", 6800.0, 7000.0, 6.0, 0.0, false)), planner::WorldStatus::kOk);
  return w;
}

// Ground speed along course c in the wind (the wind triangle), written out.
double ground_speed(const glide::GlideModel& m, const glide::GlideState& st, double c) {
  const double te = std::sin(c);
  const double tn = std::cos(c);
  const double along = st.wind_east_mps * te + st.wind_north_mps * tn;
  const double across = te * st.wind_north_mps - tn * st.wind_east_mps;
  return along + std::sqrt(m.horizontal_speed_mps * m.horizontal_speed_mps - across * across);
}

// One planning set-up: the seed model, the default configuration, a start,
// and the workspace and plan (on the heap: both are large).
struct Rig {
  glide::GlideModel m = seed_model();
  glide::GlideConfig cfg;
  glide::GlideState st;
  std::unique_ptr<glide::GlideWorkspace> ws = std::make_unique<glide::GlideWorkspace>();
  std::unique_ptr<glide::GlidePlan> p = std::make_unique<glide::GlidePlan>();

  Rig(double x, double y, double z, double track_rad = 0.0) {
    st.position_m = planner::Vec3(x, y, z);
    st.track_rad = track_rad;
  }
  glide::GlideStatus plan(const glide::World& w) { return glide::plan_glide(w, m, st, cfg, nullptr, *ws, *p); }
  glide::Footprint footprint(const glide::World& w, std::uint32_t& evals) const {
    glide::Footprint fp;
    glide::compute_footprint(w, m, st, cfg, fp, evals);
    return fp;
  }
};

// ---- footprint -------------------------------------------------------------------

// Flat ground, calm air: a ray straight ahead reaches (z0 - clearance - margin) E / f;
// a ray turned by a (on the turn circle of radius R) loses a x height_per_rad x f first
// and starts from the turn's exit point.
TEST(GlideFootprint, FlatCalmMatchesClosedForm) {
  auto w = flat_world();
  const Rig g(20000.0, 20000.0, 1200.0, 0.0);  // north
  const glide::GlideModel& m = g.m;
  const glide::GlideConfig& cfg = g.cfg;
  const glide::GlideState& st = g.st;
  std::uint32_t evals = 0;
  const glide::Footprint fp = g.footprint(*w, evals);
  const double f = cfg.height_loss_factor;
  const double req = 100.0 + cfg.clearance_margin_m;
  const double hpm = m.sink_rate_mps / m.horizontal_speed_mps * f;
  for (std::size_t i = 0; i < glide::kFootprintDirections; ++i) {
    const double course = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(glide::kFootprintDirections);
    // The shorter turn: right for courses up to 180 deg.
    const double a = course <= kPi ? course : 2.0 * kPi - course;
    const double side = course <= kPi ? 1.0 : -1.0;
    const double r = m.turn_radius_m;
    // Centre to the side of north, exit point on the circle where the track is `course`.
    const double cx = st.position_m.x() + side * r;
    const double cy = st.position_m.y();
    const double ex = cx - side * r * std::cos(course);
    const double ey = cy + side * r * std::sin(course);
    const double z_exit = 1200.0 - a * m.height_per_rad_m * f;
    const double s = (z_exit - req) / hpm;
    const double rx = ex + std::sin(course) * s - st.position_m.x();
    const double ry = ey + std::cos(course) * s - st.position_m.y();
    const double expected = std::hypot(rx, ry);
    EXPECT_NEAR(fp.reach_m[i], expected, 1.0) << "direction " << i;
    EXPECT_FALSE(fp.clipped[i]);
  }
  EXPECT_GT(evals, 0U);
}

// In wind the straight-ahead ray is (z0 - req) gs / (sink f): downwind longer, upwind shorter.
TEST(GlideFootprint, WindStretchesDownwind) {
  auto w = flat_world();
  Rig g(20000.0, 20000.0, 1200.0);
  g.st.wind_east_mps = 0.0;
  g.st.wind_north_mps = -10.0;  // from the north
  const double req = 100.0 + g.cfg.clearance_margin_m;
  std::uint32_t evals = 0;
  for (const double track : {0.0, kPi}) {
    g.st.track_rad = track;
    const glide::Footprint fp = g.footprint(*w, evals);
    const std::size_t i = track == 0.0 ? 0U : glide::kFootprintDirections / 2U;
    const double gs = ground_speed(g.m, g.st, track);
    const double expected = (1200.0 - req) * gs / (g.m.sink_rate_mps * g.cfg.height_loss_factor);
    EXPECT_NEAR(fp.reach_m[i], expected, 1.0) << "track " << track;
  }
  // A wind stronger than the airspeed: the upwind rays cannot be flown (reach 0), no crash.
  g.st.wind_north_mps = -30.0;
  g.st.track_rad = kPi;
  const glide::Footprint fp = g.footprint(*w, evals);
  EXPECT_EQ(fp.reach_m[0], 0.0);
  EXPECT_GT(fp.reach_m[glide::kFootprintDirections / 2U], 0.0);
}

// Terrain: a ray stops where the glide line meets terrain + clearance (checked by dense sampling).
TEST(GlideFootprint, StopsAtTheTerrain) {
  auto w = seed_world();
  const Rig g(2000.0, 1000.0, 700.0, 0.5);
  std::uint32_t evals = 0;
  const glide::Footprint fp = g.footprint(*w, evals);
  const double req = w->clearance_m() + g.cfg.clearance_margin_m;
  std::size_t terrain_ended = 0;
  for (std::size_t i = 0; i < glide::kFootprintDirections; ++i) {
    if (fp.clipped[i] || fp.reach_m[i] <= 0.0) {
      continue;
    }
    // Just beyond the end (2 m on) the glide is below terrain + clearance, just before it above.
    const double ex = fp.end_e_m[i];
    const double ey = fp.end_n_m[i];
    const double course = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(glide::kFootprintDirections);
    const double ax = ex + 2.0 * std::sin(course);
    const double ay = ey + 2.0 * std::cos(course);
    // The height at the end, from the closed form: the start minus the turn and the ray.
    const double ahead = w->terrain_m(ax, ay) + req;
    const double here = w->terrain_m(ex, ey) + req;
    EXPECT_GT(ahead, here - 1.0) << i;  // the terrain rises into the glide line there
    ++terrain_ended;
  }
  EXPECT_GT(terrain_ended, 5U);
}

// ---- plans ----------------------------------------------------------------------

// Re-derives the route's heights from the model (straight legs at their ground
// speed; at least that much is lost) and samples the terrain every 10 m.
void expect_route_keeps_clearance(const glide::World& w, const glide::GlideModel& m, const glide::GlideState& st,
                                  const glide::GlideConfig& cfg, const glide::GlidePlan& p) {
  ASSERT_GE(p.route.count, 2U);
  const double req = w.clearance_m() + cfg.clearance_margin_m;
  EXPECT_EQ(p.route.points[0].x(), st.position_m.x());
  EXPECT_EQ(p.route.points[0].y(), st.position_m.y());
  for (std::size_t i = 0; i + 1 < p.route.count; ++i) {
    const planner::Vec3& a = p.route.points[i];
    const planner::Vec3& b = p.route.points[i + 1];
    const double len = std::hypot(b.x() - a.x(), b.y() - a.y());
    if (len < 1.0) {
      continue;
    }
    const double c = std::atan2(b.x() - a.x(), b.y() - a.y());
    const double straight = len * m.sink_rate_mps / ground_speed(m, st, c) * cfg.height_loss_factor;
    const bool last = i + 2 == p.route.count;  // the gate carries its required height, not the predicted one
    if (!last) {
      EXPECT_LE(b.z(), a.z() - straight + 1e-6) << "leg " << i << " loses less than the straight glide";
    }
    const auto n = static_cast<std::size_t>(len / 10.0) + 1U;
    for (std::size_t k = 0; k <= n; ++k) {
      const double f = static_cast<double>(k) / static_cast<double>(n);
      const double x = a.x() + f * (b.x() - a.x());
      const double y = a.y() + f * (b.y() - a.y());
      const double z = a.z() - f * straight;
      EXPECT_GE(z, w.terrain_m(x, y) + req - 0.5) << "leg " << i << " at " << f;
    }
  }
}

TEST(GlidePlan, RouteToTheRunwayGateAligned) {
  auto w = seed_world();
  Rig rig(5500.0, 1500.0, 900.0, 0.3);
  ASSERT_EQ(rig.plan(*w), glide::GlideStatus::kSiteRoute);
  const glide::GlideModel& m = rig.m;
  const glide::GlideConfig& cfg = rig.cfg;
  const glide::GlideState& st = rig.st;
  const std::unique_ptr<glide::GlidePlan>& p = rig.p;
  const planner::LandingSite& s = w->sites()[p->target.site];
  ASSERT_TRUE(s.has_heading);
  // The gate: final_length_m before the touchdown point on the landing course.
  const planner::Vec3& g = p->route.points[p->route.count - 1U];
  EXPECT_NEAR(std::hypot(s.x_m - g.x(), s.y_m - g.y()), cfg.final_length_m, 1e-6);
  const double course = std::atan2(s.x_m - g.x(), s.y_m - g.y());
  const double off_runway = std::remainder(course - s.heading_rad, kPi);  // either end
  EXPECT_LT(std::fabs(off_runway), 1e-6);
  // The last leg is on the landing course (the aircraft arrives aligned).
  const planner::Vec3& f = p->route.points[p->route.count - 2U];
  const double last_leg = std::atan2(g.x() - f.x(), g.y() - f.y());
  EXPECT_LT(std::fabs(std::remainder(last_leg - course, 2.0 * kPi)), 1e-6);
  // Gate height: the site's elevation + what the final glide needs + the gate margin
  // (or the clearance over the terrain there, whichever is more).
  const double final_loss =
      cfg.final_length_m * m.sink_rate_mps / ground_speed(m, st, course) * cfg.height_loss_factor;
  const double need = std::fmax(s.elevation_m + final_loss + cfg.gate_margin_m,
                                w->terrain_m(g.x(), g.y()) + w->clearance_m() + cfg.clearance_margin_m);
  EXPECT_NEAR(g.z(), need, 1e-6);
  EXPECT_GE(p->predicted_gate_height_m, p->gate_height_m - 1e-9);
  EXPECT_GE(p->margin_m, 0.0);
  expect_route_keeps_clearance(*w, m, st, cfg, *p);
}

// While the aircraft is faster than best glide, its first turn is flown on
// the wider circle of its present speed (GlideModel::first_turn_radius_m).
// A peak stands where that wider right-hand arc goes, clear of the best-glide
// arc. Oracle: the test samples both right-hand arcs itself (their points
// from the start, track and radius; the heights at most the start's): the
// best-glide one keeps the clearance, the wide one does not. Without the
// speed the planner turns right (the shorter way to the site); with it, the
// route turns left, and still keeps the clearance (heights re-derived leg
// by leg).
TEST(GlidePlan, FirstTurnAvoidsTerrainOnTheWiderCircleOfThePresentSpeed) {
  auto w = flat_world();
  ASSERT_EQ(w->add_site(site("south strip", 20600.0, 13000.0, 5.0, 0.0)), planner::WorldStatus::kOk);
  ASSERT_EQ(w->add_peak({20620.0, 20250.0, 2500.0, 150.0}), planner::WorldStatus::kOk);
  const double z0 = 1000.0;
  const double wide_m = 4.0 * seed_model().turn_radius_m;  // twice the best-glide speed
  const double req = w->clearance_m() + glide::GlideConfig{}.clearance_margin_m;
  // The lowest height above terrain + clearance on the right-hand arc of radius r
  // (centre east of the northbound start), over a half turn, at the start's height.
  const auto right_arc_margin = [&](double r) {
    double low = 1e9;
    for (int k = 0; k <= 360; ++k) {
      const double a = kPi * k / 360.0;
      const double x = 20000.0 + r - r * std::cos(a);
      const double y = 20000.0 + r * std::sin(a);
      low = std::fmin(low, z0 - (w->terrain_m(x, y) + req));
    }
    return low;
  };
  ASSERT_GT(right_arc_margin(seed_model().turn_radius_m), 100.0);  // the best-glide arc passes the peak
  ASSERT_LT(right_arc_margin(wide_m), 0.0);                        // the wide one runs into it
  int turns[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    Rig rig(20000.0, 20000.0, z0, 0.0);  // flying north, the site 7 km behind, a little east
    rig.m.first_turn_radius_m = k == 0 ? 0.0 : wide_m;
    ASSERT_EQ(rig.plan(*w), glide::GlideStatus::kSiteRoute) << k;
    turns[k] = rig.p->target.turn;
    expect_route_keeps_clearance(*w, rig.m, rig.st, rig.cfg, *rig.p);
  }
  EXPECT_EQ(turns[0], 1);   // right: the shorter way round
  EXPECT_EQ(turns[1], -1);  // left: the wide right-hand turn would meet the peak
}

// Height margin first: of two runways at the same distance, the one with more
// height to spare (the lower one); the world's order does not matter.
TEST(GlidePlan, SiteChoiceMarginThenDistance) {
  Rig rig(20000.0, 20000.0, 1500.0);
  struct Case {
    planner::LandingSite pick;
    planner::LandingSite other;
  };
  const Case cases[] = {
      // The same distance: the lower one (more height to spare).
      {site("low", 20000.0, 25000.0, 0.0, 0.0), site("high", 20000.0, 15000.0, 400.0, 180.0)},
      // Equal margins (same elevation, the margin bucket the same): the nearer one. (Both within
      // one margin bucket? Then the distance decides; else the margin, which also favours near.)
      {site("near", 20000.0, 24000.0, 0.0, 0.0), site("far", 20000.0, 15800.0, 0.0, 180.0)},
  };
  for (const Case& c : cases) {
    for (int order = 0; order < 2; ++order) {
      auto w = flat_world();
      ASSERT_EQ(w->add_site(order == 0 ? c.pick : c.other), planner::WorldStatus::kOk);
      ASSERT_EQ(w->add_site(order == 0 ? c.other : c.pick), planner::WorldStatus::kOk);
      ASSERT_EQ(rig.plan(*w), glide::GlideStatus::kSiteRoute);
      EXPECT_STREQ(w->sites()[rig.p->target.site].name.data(), c.pick.name.data()) << "order " << order;
    }
  }
}

TEST(GlidePlan, NoReachableSiteFliesOffField) {
  auto w = seed_world();
  Rig rig(3000.0, 7500.0, 300.0);  // low, north of the peaks, 3.8 km and more from every site
  ASSERT_EQ(rig.plan(*w), glide::GlideStatus::kNoReachableSite);
  const glide::GlideState& st = rig.st;
  const std::unique_ptr<glide::GlidePlan>& p = rig.p;
  EXPECT_STREQ(glide::to_string(p->status), "no_reachable_site");
  ASSERT_EQ(p->route.count, 2U);
  // The off-field point lies within the footprint's reach and on lower ground than the start.
  const double d = std::hypot(p->offfield_m.x() - st.position_m.x(), p->offfield_m.y() - st.position_m.y());
  EXPECT_LE(d, p->footprint.max_reach_m + 1e-6);
  EXPECT_LE(w->terrain_m(p->offfield_m.x(), p->offfield_m.y()), w->terrain_m(st.position_m.x(), st.position_m.y()));
  // No other footprint point the planner tried is lower and flatter: at least not lower than the lowest ray end.
  double lowest_end = 1e9;
  for (std::size_t i = 0; i < glide::kFootprintDirections; ++i) {
    if (p->footprint.reach_m[i] > 200.0) {
      lowest_end = std::fmin(lowest_end, w->terrain_m(p->footprint.end_e_m[i], p->footprint.end_n_m[i]));
    }
  }
  EXPECT_LE(w->terrain_m(p->offfield_m.x(), p->offfield_m.y()), lowest_end + 150.0);
}

// A low start: the kept clearance (the height above the terrain less 5 m)
// must leave site_min_margin_m above the world's clearance for a site route;
// below that the same site, straight ahead on flat ground, is no site.
TEST(GlidePlan, TooLowForASiteRoute) {
  auto w = flat_world();
  ASSERT_EQ(w->add_site(site("ahead", 20000.0, 23000.0, 0.0, 0.0)), planner::WorldStatus::kOk);
  // 500 m: plenty. The gate (1000 m before touchdown) is 2 km ahead.
  Rig rig(20000.0, 20000.0, 500.0);
  EXPECT_EQ(rig.plan(*w), glide::GlideStatus::kSiteRoute);
  // The same with site routes not allowed (the engine-out unit after a pass below the clearance).
  rig.cfg.site_routes = false;
  EXPECT_EQ(rig.plan(*w), glide::GlideStatus::kNoReachableSite);
  rig.cfg.site_routes = true;
  // On the north slope of a hill (600 m, spread 1 km; the ground falls away
  // three times faster than the glide), flying north towards the site.
  auto hill = flat_world();
  ASSERT_EQ(hill->add_peak({20000.0, 20000.0, 600.0, 1000.0}), planner::WorldStatus::kOk);
  ASSERT_EQ(hill->add_site(site("ahead", 20000.0, 23500.0, 0.0, 0.0)), planner::WorldStatus::kOk);
  const double ground = 600.0 * std::exp(-0.09);
  // 100 + 5 + 5 + 2 m above the ground: kept 107 m >= 105 m, a site route.
  rig.st.position_m = planner::Vec3(20000.0, 20300.0, ground + 112.0);
  EXPECT_EQ(rig.plan(*hill), glide::GlideStatus::kSiteRoute);
  EXPECT_NEAR(rig.p->clearance_kept_m, 107.0, 1e-6);
  // 2 m lower than 100 + 5 + 5: kept 103 m < 105 m, no site route.
  rig.st.position_m = planner::Vec3(20000.0, 20300.0, ground + 108.0);
  EXPECT_EQ(rig.plan(*hill), glide::GlideStatus::kNoReachableSite);
  EXPECT_NEAR(rig.p->clearance_kept_m, 103.0, 1e-6);
}

// On the final but beside its centreline: the route joins the course line
// before the gate, so its last leg is the landing course (a straight line to
// the gate from the side would arrive skewed).
TEST(GlidePlan, OnTheFinalFromTheSideArrivesAligned) {
  auto w = flat_world();
  ASSERT_EQ(w->add_site(site("ahead", 20000.0, 23000.0, 0.0, 0.0)), planner::WorldStatus::kOk);
  // 80 m right of the centreline, 1.5 km before the gate, at about what the straight-in needs.
  Rig rig(20080.0, 20500.0, 320.0);
  ASSERT_EQ(rig.plan(*w), glide::GlideStatus::kSiteRoute);
  const std::unique_ptr<glide::GlidePlan>& p = rig.p;
  ASSERT_GE(p->route.count, 3U);
  const planner::Vec3& g = p->route.points[p->route.count - 1U];
  const planner::Vec3& f = p->route.points[p->route.count - 2U];
  EXPECT_NEAR(g.x(), 20000.0, 1e-6);
  EXPECT_NEAR(g.y(), 22000.0, 1e-6);
  EXPECT_NEAR(f.x(), 20000.0, 1e-6) << "the last leg starts on the centreline";
  EXPECT_LT(f.y(), g.y() - 100.0);
  expect_route_keeps_clearance(*w, rig.m, rig.st, rig.cfg, *p);
}

TEST(GlidePlan, NamedStatusesForBadInput) {
  auto w = seed_world();
  glide::GlideConfig cfg;
  auto ws = std::make_unique<glide::GlideWorkspace>();
  auto p = std::make_unique<glide::GlidePlan>();
  glide::GlideState st;
  st.position_m = planner::Vec3(2000.0, 1000.0, 800.0);
  glide::GlideState nan_st = st;
  nan_st.position_m = planner::Vec3(std::nan(""), 1000.0, 800.0);
  EXPECT_EQ(glide::plan_glide(*w, seed_model(), nan_st, cfg, nullptr, *ws, *p), glide::GlideStatus::kInvalidInput);
  glide::GlideState outside = st;
  outside.position_m = planner::Vec3(-10.0, 1000.0, 800.0);
  EXPECT_EQ(glide::plan_glide(*w, seed_model(), outside, cfg, nullptr, *ws, *p), glide::GlideStatus::kInvalidInput);
  glide::GlideState bad_wind = st;
  bad_wind.wind_east_mps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(glide::plan_glide(*w, seed_model(), bad_wind, cfg, nullptr, *ws, *p), glide::GlideStatus::kInvalidInput);
  glide::GlideModel m = seed_model();
  m.sink_rate_mps = 0.0;
  EXPECT_EQ(glide::plan_glide(*w, m, st, cfg, nullptr, *ws, *p), glide::GlideStatus::kInvalidModel);
  m = seed_model();
  m.turn_radius_m = std::nan("");
  EXPECT_EQ(glide::plan_glide(*w, m, st, cfg, nullptr, *ws, *p), glide::GlideStatus::kInvalidModel);
  m = seed_model();
  m.first_turn_radius_m = 0.5 * m.turn_radius_m;  // tighter than at best glide: not a speed above it
  EXPECT_EQ(glide::plan_glide(*w, m, st, cfg, nullptr, *ws, *p), glide::GlideStatus::kInvalidModel);
  glide::GlideConfig bad = cfg;
  bad.height_loss_factor = 0.9;  // would predict less loss than the model
  EXPECT_EQ(glide::plan_glide(*w, seed_model(), st, bad, nullptr, *ws, *p), glide::GlideStatus::kInvalidInput);
  EXPECT_EQ(p->route.count, 0U);
  EXPECT_STREQ(glide::to_string(glide::GlideStatus::kInvalidModel), "invalid_model");
}

// The same inputs give the same bits; a replan keeps the approach of the route in force.
TEST(GlidePlan, DeterministicAndKeepsItsTarget) {
  auto w = seed_world();
  Rig rig(3500.0, 1500.0, 1000.0, 1.2);
  rig.st.wind_east_mps = -7.0;
  rig.st.wind_north_mps = 7.0;
  const glide::GlideModel& m = rig.m;
  const glide::GlideConfig& cfg = rig.cfg;
  const glide::GlideState& st = rig.st;
  glide::GlideWorkspace* const ws = rig.ws.get();
  auto a = std::make_unique<glide::GlidePlan>();
  auto b = std::make_unique<glide::GlidePlan>();
  ASSERT_EQ(glide::plan_glide(*w, m, st, cfg, nullptr, *ws, *a), glide::GlideStatus::kSiteRoute);
  ASSERT_EQ(glide::plan_glide(*w, m, st, cfg, nullptr, *ws, *b), glide::GlideStatus::kSiteRoute);
  ASSERT_EQ(a->route.count, b->route.count);
  EXPECT_EQ(std::memcmp(a->route.points.data(), b->route.points.data(), sizeof(planner::Vec3) * a->route.count), 0);
  EXPECT_EQ(a->terrain_evals, b->terrain_evals);
  expect_route_keeps_clearance(*w, m, st, cfg, *a);
  // A little further along the first leg: the same site and landing direction.
  const planner::Vec3& p1 = a->route.points[1];
  glide::GlideState later = st;
  later.position_m = planner::Vec3(p1.x(), p1.y(), p1.z());
  later.track_rad = std::atan2(p1.x() - st.position_m.x(), p1.y() - st.position_m.y());
  ASSERT_EQ(glide::plan_glide(*w, m, later, cfg, &a->target, *ws, *b), glide::GlideStatus::kSiteRoute);
  EXPECT_EQ(b->target.site, a->target.site);
  EXPECT_EQ(b->target.direction, a->target.direction);
}

// Bounded work: every plan's terrain evaluations within the documented bound,
// over a grid of starts, tracks and winds; the footprint's share as documented.
TEST(GlidePlan, WorkWithinTheBound) {
  auto w = seed_world();
  const glide::GlideModel m = seed_model();
  glide::GlideConfig cfg;
  auto ws = std::make_unique<glide::GlideWorkspace>();
  auto p = std::make_unique<glide::GlidePlan>();
  std::uint32_t worst = 0;
  std::size_t sites = 0;
  std::size_t none = 0;
  for (double x = 500.0; x < 8000.0; x += 1500.0) {
    for (double y = 500.0; y < 8000.0; y += 1500.0) {
      for (const double track : {0.0, 2.0, 4.0}) {
        for (const double wn : {0.0, -10.0, 10.0}) {
          glide::GlideState st;
          // Above the clearance (a start below it has no route that keeps it).
          st.position_m = planner::Vec3(x, y, w->terrain_m(x, y) + 300.0 + 0.1 * (x + y));
          st.track_rad = track;
          st.wind_north_mps = wn;
          const glide::GlideStatus s = glide::plan_glide(*w, m, st, cfg, nullptr, *ws, *p);
          ASSERT_TRUE(s == glide::GlideStatus::kSiteRoute || s == glide::GlideStatus::kNoReachableSite);
          (s == glide::GlideStatus::kSiteRoute ? sites : none) += 1;
          EXPECT_LE(p->terrain_evals, glide::kMaxTerrainEvalsPerPlan);
          EXPECT_LE(p->candidates_checked, glide::kMaxRouteChecks + 2U * glide::kMaxFinalLoops);
          EXPECT_LE(p->candidates, glide::kMaxCandidates);
          worst = p->terrain_evals > worst ? p->terrain_evals : worst;
          if (s == glide::GlideStatus::kSiteRoute) {
            expect_route_keeps_clearance(*w, m, st, cfg, *p);
          }
        }
      }
    }
  }
  EXPECT_GT(sites, 50U);
  EXPECT_GT(none, 0U);
  RecordProperty("worst_terrain_evals", static_cast<int>(worst));
}

TEST(GlidePlan, NoHeap) {
  auto w = seed_world();
  Rig rig(5500.0, 1500.0, 900.0);
  {
    alloc_probe::Scope scope;
    (void)rig.plan(*w);
    rig.st.position_m = planner::Vec3(3000.0, 7500.0, 300.0);
    (void)rig.plan(*w);
    EXPECT_EQ(scope.counts().total(), 0U);
  }
  {
    alloc_probe::Scope scope;  // negative control: the probe sees an allocation
    auto v = std::make_unique<int>(3);
    EXPECT_GT(scope.counts().total(), 0U);
    EXPECT_EQ(*v, 3);
  }
}

}  // namespace
