#include "uavcfg/scenario_loader.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <sstream>

#include "detmath/detmath.hpp"
#include "perf_model/performance_model.hpp"
#include "export/origin_config.hpp"
#include "firmware/limits_adapter.hpp"
#include "planner/supported_ranges.hpp"
#include "uavcfg/profile_loader.hpp"

namespace uavcfg {

namespace {

using detmath::kDegToRad;

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

namespace sr = planner::supported;

// The ranges are the planner's (planner/supported_ranges.hpp, where each one's
// reason is written); the message repeats the reason so the user sees why.
void check_range(const TableReader& t, std::string_view key, double v, double lo, double hi, const char* why) {
  if (!sr::in_range(v, lo, hi)) {
    t.fail(key, "must be in [" + fmt(lo) + ", " + fmt(hi) + "] (" + why + "), found " + fmt(v));
  }
}

// [lo, hi] with lo + kMinBoxExtentM <= hi, both in [min, max].
void read_interval(TableReader& t, const char* key, double min, double max, const char* why, double& lo,
                   double& hi) {
  const std::vector<double> v = t.number_array(key, 2);
  if (!(v[0] < v[1])) {
    t.fail(key, "must be [lo, hi] with lo < hi, found [" + fmt(v[0]) + ", " + fmt(v[1]) + "]");
  }
  check_range(t, key, v[0], min, max, why);
  check_range(t, key, v[1], min, max, why);
  if (!(v[1] - v[0] >= sr::kMinBoxExtentM)) {
    t.fail(key, "must span at least " + fmt(sr::kMinBoxExtentM) + " m (room for a climb or a turn), found [" +
                    fmt(v[0]) + ", " + fmt(v[1]) + "]");
  }
  lo = v[0];
  hi = v[1];
}

constexpr const char* kWhyHorizontal = "the planner's coordinate span: nodes are stored as float";
constexpr const char* kWhyAltitude = "the span of the ISA model behind the engine limits";

// [[key]] tables, at most `max` of them.
std::vector<TableReader> bounded_tables(TableReader& w, const char* key, std::size_t max, const char* what) {
  std::vector<TableReader> out = w.array_of_tables(key);
  if (out.size() > max) {
    w.fail(key, "at most " + std::to_string(max) + " " + what + " are supported, found " + std::to_string(out.size()));
  }
  return out;
}

// A peak or a no-fly zone: its centre (x_m, y_m) and its two sizes `a` and `b`,
// all four read first; then the centre is checked against the planner's span.
void read_feature(TableReader& t, double& x, double& y, const char* a, double& va, const char* b, double& vb) {
  x = t.number("x_m");
  y = t.number("y_m");
  va = t.number(a);
  vb = t.number(b);
  const double h = sr::kMaxAbsHorizontalM;
  check_range(t, "x_m", x, -h, h, kWhyHorizontal);
  check_range(t, "y_m", y, -h, h, kWhyHorizontal);
}

// A height: > 0 and at most `max`.
void check_height(const TableReader& t, const char* key, double v, double max, const char* why) {
  if (!(v > 0.0)) {
    t.fail(key, "must be > 0");
  }
  check_range(t, key, v, 0.0, max, why);
}

planner::Vec3 read_point(TableReader& t, const char* key) {
  const std::vector<double> v = t.number_array(key, 3);
  return {v[0], v[1], v[2]};
}

void check_inside(TableReader& t, const char* key, const planner::Vec3& p, const planner::Box& b) {
  if (!(p.x() >= b.x_min_m && p.x() <= b.x_max_m && p.y() >= b.y_min_m && p.y() <= b.y_max_m &&
        p.z() >= b.z_min_m && p.z() <= b.z_max_m)) {
    t.fail(key, "point [" + fmt(p.x()) + ", " + fmt(p.y()) + ", " + fmt(p.z()) + "] is outside the world box");
  }
}

// [[world.landing_site]]: name, x_m, y_m, elevation_m, heading_deg (runway
// direction; omitted for a field with no direction), length_m. After the
// peaks: the elevation is checked against the terrain.
void read_sites(TableReader& w, Scenario& s) {
  std::vector<TableReader> sites = bounded_tables(w, "landing_site", planner::kMaxLandingSites, "landing sites");
  const planner::Box& box = s.world.box();
  for (TableReader& t : sites) {
    planner::LandingSite site;
    const std::string name = t.string("name");
    if (name.empty() || name.size() >= planner::kLandingSiteNameCapacity) {
      t.fail("name", "must have 1.." + std::to_string(planner::kLandingSiteNameCapacity - 1U) +
                         " characters, found " + std::to_string(name.size()));
    }
    for (std::size_t i = 0; i < name.size(); ++i) {
      site.name[i] = name[i];
    }
    site.x_m = t.number("x_m");
    if (!(site.x_m >= box.x_min_m && site.x_m <= box.x_max_m)) {
      t.fail("x_m", "landing site \"" + name + "\" at x " + fmt(site.x_m) + " m is outside the world box [" +
                        fmt(box.x_min_m) + ", " + fmt(box.x_max_m) + "]");
    }
    site.y_m = t.number("y_m");
    if (!(site.y_m >= box.y_min_m && site.y_m <= box.y_max_m)) {
      t.fail("y_m", "landing site \"" + name + "\" at y " + fmt(site.y_m) + " m is outside the world box [" +
                        fmt(box.y_min_m) + ", " + fmt(box.y_max_m) + "]");
    }
    site.elevation_m = t.number("elevation_m");
    if (!(site.elevation_m >= box.z_min_m && site.elevation_m <= box.z_max_m)) {
      t.fail("elevation_m", "landing site \"" + name + "\" elevation " + fmt(site.elevation_m) +
                                " m is outside the world box [" + fmt(box.z_min_m) + ", " + fmt(box.z_max_m) + "]");
    }
    const double terrain = s.world.terrain_m(site.x_m, site.y_m);
    if (site.elevation_m < terrain - planner::kSiteTerrainToleranceM) {
      t.fail("elevation_m", "landing site \"" + name + "\" elevation " + fmt(site.elevation_m) +
                                " m is below the terrain there (" + fmt(terrain) + " m)");
    }
    if (const auto h = t.optional_number_in("heading_deg", 0.0, 360.0)) {
      site.has_heading = true;
      site.heading_rad = *h * kDegToRad;
    }
    site.length_m = t.number_in("length_m", 1.0, 20000.0);
    t.finish();
    for (const planner::LandingSite& other : s.world.sites()) {
      if (std::string(other.name.data()) == name) {
        t.fail("name", "duplicate landing site name \"" + name + "\"");
      }
    }
    const planner::WorldStatus st = s.world.add_site(site);
    if (st != planner::WorldStatus::kOk) {
      t.fail("name", std::string("landing site \"") + name + "\" rejected: " + planner::to_string(st));
    }
  }
}

void read_world(TableReader& w, Scenario& s) {
  planner::Box box;
  const double h = sr::kMaxAbsHorizontalM;
  read_interval(w, "x_m", -h, h, kWhyHorizontal, box.x_min_m, box.x_max_m);
  read_interval(w, "y_m", -h, h, kWhyHorizontal, box.y_min_m, box.y_max_m);
  read_interval(w, "z_m", sr::kMinAltitudeM, sr::kMaxAltitudeM, kWhyAltitude, box.z_min_m, box.z_max_m);
  if (s.world.set_box(box) != planner::WorldStatus::kOk) {
    w.fail("x_m", "invalid box");  // unreachable after the checks above; kept as a guard
  }
  const double clearance = w.number_in("clearance_m", 0.0, box.z_max_m - box.z_min_m);
  if (s.world.set_clearance(clearance) != planner::WorldStatus::kOk) {
    w.fail("clearance_m", "not supported by the planner");
  }
  for (TableReader& p : bounded_tables(w, "peak", planner::kDefaultMaxPeaks, "peaks")) {
    planner::Peak pk;
    read_feature(p, pk.x_m, pk.y_m, "height_m", pk.height_m, "spread_m", pk.spread_m);
    check_height(p, "height_m", pk.height_m, sr::kMaxPeakHeightM, "higher than any mountain on Earth");
    check_range(p, "spread_m", pk.spread_m, sr::kMinPeakSpreadM, sr::kMaxPeakSpreadM,
                "narrower is an obstacle, not terrain: use a no-fly zone; wider is a plateau");
    p.finish();
    if (s.world.add_peak(pk) != planner::WorldStatus::kOk) {
      p.fail("x_m", "peak not supported by the planner");  // guard: the checks above are the world's
    }
  }
  for (TableReader& z : bounded_tables(w, "no_fly", planner::kDefaultMaxNoFly, "no-fly zones")) {
    planner::NoFlyZone nf;
    read_feature(z, nf.x_m, nf.y_m, "radius_m", nf.radius_m, "top_m", nf.top_m);
    check_range(z, "radius_m", nf.radius_m, sr::kMinNoFlyRadiusM, sr::kMaxNoFlyRadiusM,
                "smaller is below the route checker's tolerance");
    check_height(z, "top_m", nf.top_m, sr::kMaxNoFlyTopM, kWhyAltitude);
    z.finish();
    if (s.world.add_no_fly(nf) != planner::WorldStatus::kOk) {
      z.fail("x_m", "no-fly zone not supported by the planner");  // guard
    }
  }
  read_sites(w, s);
  w.finish();
}

void read_mission(TableReader& m, Scenario& s) {
  const planner::Box& box = s.world.box();
  s.query.start_m = read_point(m, "start_m");
  check_inside(m, "start_m", s.query.start_m, box);
  s.query.goal_m = read_point(m, "goal_m");
  check_inside(m, "goal_m", s.query.goal_m, box);
  if (s.query.goal_m == s.query.start_m) {
    m.fail("goal_m", "equals start_m: there is no route to plan");
  }
  s.start_heading_deg = m.optional_number_in("start_heading_deg", -360.0, 360.0);
  if (s.start_heading_deg) {
    s.query.has_start_heading = true;
    s.query.start_heading_rad = *s.start_heading_deg * kDegToRad;
  }
  s.isa_offset_k = m.optional_number_in("isa_offset_k", -60.0, 60.0);
  s.origin = uavexport::read_geodetic_origin(m);
  m.finish();
}

// A profile path is tried relative to the scenario's directory and then each
// parent directory (so "profiles/uav1.toml" works from scenarios/ inside the
// repository), then as given (absolute, or relative to the working directory).
std::string resolve_profile(const std::string& scenario_file, const std::string& rel) {
  namespace fs = std::filesystem;
  const fs::path r(rel);
  if (r.is_absolute()) {
    return rel;
  }
  fs::path dir = fs::absolute(fs::path(scenario_file)).parent_path();
  for (int level = 0; level < 16 && !dir.empty(); ++level) {
    const fs::path candidate = dir / r;
    if (fs::exists(candidate)) {
      return candidate.lexically_normal().string();
    }
    if (dir == dir.parent_path()) {
      break;
    }
    dir = dir.parent_path();
  }
  return resolve_relative(scenario_file, rel);
}

void read_limits(TableReader& l, Scenario& s, const std::string& file, const ProfileLoader& load_profile_file) {
  if (l.has("profile")) {
    const std::string rel = l.string("profile");
    for (const char* k : {"max_climb_deg", "max_turn_deg", "min_segment_m", "range_m"}) {
      if (l.has(k)) {
        l.fail(k, "give either fixed limits or a profile, not both");
      }
    }
    l.finish();
    s.profile_path = resolve_profile(file, rel);
    const perf_model::Profile profile = load_profile_file(s.profile_path);
    perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
    c.altitude_m = s.query.start_m.z();
    c.isa_offset_k = s.isa_offset_k.value_or(0.0);
    perf_model::FlightLimits fl{};
    (void)perf_model::compute_limits(profile, c, fl);
    if (fl.status == perf_model::LimitsStatus::kInvalidInput ||
        fl.status == perf_model::LimitsStatus::kInvalidProfile) {
      l.fail("profile", std::string("the engine model cannot evaluate the start condition: ") +
                            perf_model::to_string(fl.status) + " (" + perf_model::to_string(fl.input_fault) + ")");
    }
    // No climb, no level flight or an implausible result at the start is what
    // the aircraft can do there, not a file error: the planning outcome says so.
    if (firmware::to_planner_limits(fl, s.limits) == firmware::LimitsAdaptStatus::kUnusable) {
      std::string why = std::string("the engine model gives ") + perf_model::to_string(fl.status) + " at " +
                        fmt(c.altitude_m) + " m, ISA" + (c.isa_offset_k < 0.0 ? "" : "+") + fmt(c.isa_offset_k) +
                        " K";
      if (!(fl.range_m > 0.0)) {
        why += " (no level flight at the cruise speed: range 0)";
      }
      s.limits_unusable = why;
    }
    s.engine_limits = fl;
    return;
  }
  const double climb = l.number("max_climb_deg");
  if (!(climb > 0.0 && climb < 90.0)) {
    l.fail("max_climb_deg", "must be in (0, 90) degrees, found " + fmt(climb));
  }
  const double turn = l.number("max_turn_deg");
  if (!(turn > 0.0 && turn <= 180.0)) {
    l.fail("max_turn_deg", "must be in (0, 180] degrees, found " + fmt(turn));
  }
  const double seg = l.number("min_segment_m");
  check_range(l, "min_segment_m", seg, sr::kMinSegmentM, sr::kMaxSegmentM,
              "shorter is not resolved by the planner's float nodes across a large box");
  const double range = l.number("range_m");
  if (!(range > 0.0)) {
    l.fail("range_m", "must be > 0, found " + fmt(range));
  }
  l.finish();
  s.limits.theta_max_rad = climb * kDegToRad;
  s.limits.beta_max_rad = turn * kDegToRad;
  s.limits.min_segment_m = seg;
  s.limits.range_m = range;
}

void read_planner(TableReader& p, Scenario& s) {
  // Scenario files written for the earlier roadmap planner name its node
  // count and sampler. The lattice planner samples no roadmap: the keys are
  // still checked, and reported as ignored (Scenario::ignored_keys).
  if (p.optional_integer_in("samples", 1, 65535)) {
    s.ignored_keys.emplace_back("planner.samples");
  }
  if (auto sampler = p.optional_string("sampler")) {
    if (*sampler != "random" && *sampler != "halton") {
      p.fail("sampler", "must be \"random\" or \"halton\", found \"" + *sampler + "\"");
    }
    s.ignored_keys.emplace_back("planner.sampler");
  }
  s.config.seed = static_cast<std::uint64_t>(p.integer_in("seed", 0, std::numeric_limits<std::int64_t>::max()));
  if (auto n = p.optional_integer_in("labels", 64, static_cast<std::int64_t>(planner::DefaultPlanner::kMaxLabels))) {
    s.config.max_labels = static_cast<std::uint16_t>(*n);
  }
  p.finish();
}

}  // namespace

Scenario load_scenario(const std::string& path) {
  const Document doc(path);
  return parse_scenario(doc, [](const std::string& p) { return load_profile(p); });
}

Scenario parse_scenario(const Document& doc, const ProfileLoader& load_profile_file) {
  const std::string& path = doc.path();
  TableReader root = doc.root();
  Scenario s;
  s.path = path;
  TableReader world = root.table("world");
  read_world(world, s);
  TableReader mission = root.table("mission");
  read_mission(mission, s);
  TableReader limits = root.table("limits");
  read_limits(limits, s, path, load_profile_file);
  TableReader pl = root.table("planner");
  read_planner(pl, s);
  root.finish();
  // A start or goal inside terrain or a no-fly zone is a planning outcome
  // (status start_invalid / goal_invalid), not a file error.
  return s;
}

planner::CheckOptions route_check_options(const Scenario& s) {
  planner::CheckOptions co;
  co.has_start_heading = s.query.has_start_heading;
  co.start_heading_rad = s.query.start_heading_rad;
  co.check_endpoints = true;
  co.start_m = s.query.start_m;
  co.goal_m = s.query.goal_m;
  return co;
}

}  // namespace uavcfg
