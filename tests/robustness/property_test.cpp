// Issue 12, "D1 is gone as a class": random scenarios and profiles across
// the full validated ranges (planner/supported_ranges.hpp and the profile
// validation), extremes included, go through the real loaders and are
// planned. Whatever the loaders accept must plan without a crash (this test
// also runs in the ASan + UBSan build), end in a named status, and every
// route the planner reports as ok must pass the independent route checker.
// Profiles accepted by the loader are also evaluated at random conditions:
// every status is named, every limit finite, and an "ok" result plausible
// (top speed below Mach 0.5, from the speed of sound computed here).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>

#include "perf_model/performance_model.hpp"
#include "planner/config.hpp"
#include "planner/supported_ranges.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcfg/splitmix64.hpp"
#include "temp_dir.hpp"

namespace {

namespace sr = planner::supported;

// A deterministic generator (splitmix64) with the draws the inputs need.
class Rng : public uavcfg::SplitMix64 {
 public:
  using SplitMix64::SplitMix64;
  // Log-uniform in [lo, hi] (lo > 0); the ends themselves with probability
  // 1/8 each, so the extremes are always exercised.
  double log_uniform(double lo, double hi) {
    const double u = uniform();
    if (u < 0.125) {
      return lo;
    }
    if (u > 0.875) {
      return hi;
    }
    return lo * std::pow(hi / lo, uniform());
  }
  double edge_uniform(double lo, double hi) {
    const double u = uniform();
    return u < 0.125 ? lo : (u > 0.875 ? hi : uniform(lo, hi));
  }
  bool chance(double p) { return uniform() < p; }
  std::uint64_t below(std::uint64_t n) { return next() % n; }
};

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  std::string s = os.str();
  if (s.find_first_of(".eE") == std::string::npos && s.find("inf") == std::string::npos) {
    s += ".0";
  }
  return s;
}

// A profile inside the validated field ranges (perf_model/src/profile.cpp).
// Scaled around UAV1 so that a useful share passes the design-point checks;
// the fields themselves span their whole ranges.
std::string random_profile(Rng& r) {
  std::ostringstream p;
  // Wing and power loading of real aircraft (5..300 kg/m^2, 2..60 kg/kW), so
  // that many draws can fly; each field still reaches both ends of its range.
  const double mass = r.log_uniform(1.0, 20000.0);
  const double wing = std::fmin(500.0, std::fmax(0.05, mass / r.log_uniform(5.0, 300.0)));
  p << "[airframe]\nmass_kg = " << num(mass) << "\nwing_area_m2 = " << num(wing)
    << "\ncd0 = " << num(r.log_uniform(0.005, 0.2)) << "\nk_induced = " << num(r.log_uniform(0.005, 0.5))
    << "\ncl_max = " << num(r.edge_uniform(0.5, 3.5)) << "\nn_z_structural = " << num(r.edge_uniform(1.5, 15.0))
    << "\n";
  // Power loading around a piston aircraft's (5..50 kg/kW), clamped to the range.
  double power_kw = mass / r.log_uniform(2.0, 60.0);
  power_kw = std::fmin(5000.0, std::fmax(0.1, power_kw));
  const double engine_kg = std::fmin(5000.0, std::fmax(0.1, power_kw * r.log_uniform(0.3, 3.0)));
  p << "[engine]\npower_sl_kw = " << num(power_kw) << "\nmass_kg = " << num(engine_kg)
    << "\nsfc_kg_per_kwh = " << num(r.edge_uniform(0.05, 2.0)) << "\n";
  p << "[propeller]\nefficiency = " << num(r.edge_uniform(0.3, 0.95)) << "\n";
  p << "[fuel]\nfraction = " << num(r.chance(0.9) ? r.uniform(0.0, 0.4) : r.edge_uniform(0.0, 0.9)) << "\n";
  const bool fixed = r.chance(0.5);
  p << "[cruise]\nspeed_mps = " << num(r.log_uniform(5.0, 200.0)) << "\npolicy = \""
    << (fixed ? "fixed" : "fraction_of_vmax") << "\"\n";
  const std::uint64_t climb = r.below(3);
  p << "[climb]\npolicy = \"" << (climb == 0 ? "min_drag" : (climb == 1 ? "min_power" : "fixed")) << "\"\n";
  if (climb == 2) {
    p << "speed_mps = " << num(r.log_uniform(1.0, 200.0)) << "\n";
  }
  p << "[design]\naltitude_m = " << num(r.edge_uniform(-1000.0, 8000.0))
    << "\nisa_offset_k = " << num(r.edge_uniform(-60.0, 60.0)) << "\n";
  const double max_turn = r.edge_uniform(1.0, 180.0);
  p << "[limits]\nmin_segment_m = " << num(r.log_uniform(sr::kMinSegmentM, sr::kMaxSegmentM))
    << "\nmax_turn_deg = " << num(max_turn) << "\n";
  const std::uint64_t count = 1 + r.below(32);
  const double base = r.edge_uniform(-1000.0, 2000.0);
  const double step = r.log_uniform(1.0, (20000.0 - base) / static_cast<double>(count));
  p << "[bands]\nbase_m = " << num(base) << "\nstep_m = " << num(step) << "\ncount = " << count << "\n";
  p << "[fallback]\nmax_climb_deg = " << num(r.edge_uniform(0.0, 60.0))
    << "\nmax_turn_deg = " << num(r.edge_uniform(0.0, max_turn)) << "\nclimb_rate_mps = " << num(r.edge_uniform(0.0, 100.0))
    << "\nrange_km = " << num(r.edge_uniform(0.0, 1000.0)) << "\nendurance_h = " << num(r.edge_uniform(0.0, 20.0))
    << "\n";
  p << "[model]\nlapse = \"" << (r.chance(0.8) ? "corrected" : "printed") << "\"\n";
  return p.str();
}

// A scenario inside planner/supported_ranges.hpp; `profile` is a path or empty
// for fixed limits. `typical`: sizes in proportion to each other (segment a
// few percent of the box, peaks lower than the box), so that many draws have
// a route and the ok path is exercised as much as the rejections; otherwise
// every value is drawn over its whole supported range.
std::string random_scenario(Rng& r, const std::string& profile, bool typical) {
  std::ostringstream s;
  const double h = sr::kMaxAbsHorizontalM;
  const auto axis = [&r](double lo_limit, double hi_limit, double min_extent, double max_extent) {
    const double extent = r.log_uniform(min_extent, max_extent);
    const double lo = r.edge_uniform(lo_limit, hi_limit - extent);
    return std::pair<double, double>{lo, std::fmin(hi_limit, lo + extent)};
  };
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0, z0 = 0.0, z1 = 0.0;
  if (typical) {
    const double e = r.log_uniform(1000.0, 1e5);
    std::tie(x0, x1) = axis(-h, h, e, e);
    std::tie(y0, y1) = axis(-h, h, e * r.uniform(0.3, 1.0), e);
    const double ez = std::fmax(300.0, std::fmin(5000.0, e * r.uniform(0.05, 0.3)));
    std::tie(z0, z1) = axis(sr::kMinAltitudeM, sr::kMaxAltitudeM, ez, ez);
  } else {
    std::tie(x0, x1) = axis(-h, h, sr::kMinBoxExtentM, 2.0 * h);
    std::tie(y0, y1) = axis(-h, h, sr::kMinBoxExtentM, 2.0 * h);
    std::tie(z0, z1) = axis(sr::kMinAltitudeM, sr::kMaxAltitudeM, sr::kMinBoxExtentM, sr::kMaxAltitudeM - sr::kMinAltitudeM);
  }
  const double size = std::fmin(x1 - x0, y1 - y0);
  // A notional point count (the earlier roadmap planner's node count): it
  // only sets the scale of the segment lengths drawn below.
  const std::uint64_t samples = typical ? 200 + r.below(101) : 1 + r.below(300);
  // Mean spacing of that many points in the free upper part of the box.
  const double spacing = std::cbrt((x1 - x0) * (y1 - y0) * 0.4 * (z1 - z0) / static_cast<double>(samples));
  const double clearance = typical ? r.uniform(0.0, 0.1 * (z1 - z0))
                           : r.chance(0.2) ? r.edge_uniform(0.0, z1 - z0)
                                           : r.edge_uniform(0.0, 0.2 * (z1 - z0));
  s << "[world]\nx_m = [" << num(x0) << ", " << num(x1) << "]\ny_m = [" << num(y0) << ", " << num(y1)
    << "]\nz_m = [" << num(z0) << ", " << num(z1) << "]\nclearance_m = " << num(clearance) << "\n";
  // Features mostly near the box, sometimes anywhere in the coordinate span.
  const auto near = [&r, h](double lo, double hi) {
    const double span = hi - lo;
    return r.chance(0.8) ? std::fmax(-h, std::fmin(h, r.uniform(lo - 0.2 * span, hi + 0.2 * span)))
                         : r.edge_uniform(-h, h);
  };
  for (std::uint64_t i = 0, n = r.below(planner::kDefaultMaxPeaks + 1); i < n; ++i) {
    const double height = typical ? r.uniform(1.0, 0.5 * (z1 - z0)) : r.log_uniform(1e-3, sr::kMaxPeakHeightM);
    const double spread = typical ? r.uniform(0.03, 0.2) * size : r.log_uniform(sr::kMinPeakSpreadM, sr::kMaxPeakSpreadM);
    s << "[[world.peak]]\nx_m = " << num(near(x0, x1)) << "\ny_m = " << num(near(y0, y1))
      << "\nheight_m = " << num(std::fmin(sr::kMaxPeakHeightM, height))
      << "\nspread_m = " << num(std::fmax(sr::kMinPeakSpreadM, spread)) << "\n";
  }
  for (std::uint64_t i = 0, n = r.chance(0.5) ? r.below(planner::kDefaultMaxNoFly + 1) : 0; i < n; ++i) {
    const double radius = typical ? r.uniform(0.01, 0.08) * size
                                  : r.log_uniform(sr::kMinNoFlyRadiusM, std::fmin(sr::kMaxNoFlyRadiusM, x1 - x0));
    s << "[[world.no_fly]]\nx_m = " << num(near(x0, x1)) << "\ny_m = " << num(near(y0, y1))
      << "\nradius_m = " << num(std::fmax(sr::kMinNoFlyRadiusM, radius))
      << "\ntop_m = " << num(r.log_uniform(1e-3, sr::kMaxNoFlyTopM)) << "\n";
  }
  // (ostringstream, not string +: GCC 12 warns falsely about that here, -Wrestrict)
  const auto point = [&]() {
    std::ostringstream pt;
    pt << "[" << num(r.edge_uniform(x0, x1)) << ", " << num(r.edge_uniform(y0, y1)) << ", "
       << num(typical ? r.uniform(z0 + 0.6 * (z1 - z0), z1) : r.edge_uniform(z0, z1)) << "]";
    return pt.str();
  };
  s << "[mission]\nstart_m = " << point() << "\ngoal_m = " << point() << "\n";
  if (r.chance(typical ? 0.2 : 0.5)) {
    s << "start_heading_deg = " << num(r.edge_uniform(-360.0, 360.0)) << "\n";
  }
  if (!profile.empty()) {
    s << "isa_offset_k = " << num(r.edge_uniform(-60.0, 60.0)) << "\n";
    s << "[limits]\nprofile = \"" << profile << "\"\n";
  } else {
    const double seg = typical ? std::fmax(sr::kMinSegmentM, r.uniform(0.8, 1.6) * spacing)
                               : r.log_uniform(sr::kMinSegmentM, sr::kMaxSegmentM);
    s << "[limits]\nmax_climb_deg = " << num(typical ? r.uniform(10.0, 45.0) : r.edge_uniform(1e-3, 89.999))
      << "\nmax_turn_deg = " << num(typical ? r.uniform(30.0, 120.0) : r.edge_uniform(1e-3, 180.0))
      << "\nmin_segment_m = " << num(seg) << "\nrange_m = " << num(typical ? 1e8 : r.log_uniform(1.0, 1e8)) << "\n";
  }
  s << "[planner]\nseed = " << r.below(1000000) << "\n";
  if (r.chance(0.5)) {
    s << "labels = " << 64 + r.below(planner::DefaultPlanner::kMaxLabels - 63) << "\n";
  }
  if (r.chance(0.2)) {  // the earlier planner's keys: accepted, reported as ignored
    s << "samples = " << samples << "\nsampler = \"" << (r.chance(0.5) ? "random" : "halton") << "\"\n";
  }
  return s.str();
}

// (ostringstream, not "p" + to_string(i): GCC 12 -Wrestrict false positive)
std::string file_name(const char* prefix, int i) {
  std::ostringstream os;
  os << prefix << i << ".toml";
  return os.str();
}

bool named(const char* s) { return std::strstr(s, "unknown") == nullptr; }

using PropertyTest = uavtest::TempDirTest;

TEST_F(PropertyTest, RandomValidatedScenariosAndProfilesPlanWithNamedStatuses) {
  constexpr int kCases = 400;
  Rng rng(20260412);
  auto planner_ptr = std::make_unique<planner::DefaultPlanner>();
  planner::DefaultPlanner& p = *planner_ptr;
  std::map<std::string, int> statuses;
  std::map<std::string, int> rejections;
  int loaded = 0;
  int with_profile = 0;
  int routes = 0;
  int rejected = 0;
  for (int i = 0; i < kCases; ++i) {
    std::string profile_path;
    if (rng.chance(0.4)) {
      profile_path = write(file_name("p", i), random_profile(rng));
    }
    const std::string text = random_scenario(rng, profile_path, i % 2 == 0);
    const std::string path = write(file_name("s", i), text);
    uavcfg::Scenario s;
    try {
      s = uavcfg::load_scenario(path);
    } catch (const uavcfg::ConfigError& e) {
      // Combinations the loaders refuse (a design point that cannot fly, a
      // start or goal below the clearance is NOT among them: that is a
      // planning outcome). The message must name the file.
      const std::string what = e.what();
      EXPECT_TRUE(what.find(path) != std::string::npos ||
                  (!profile_path.empty() && what.find(profile_path) != std::string::npos))
          << what;
      ++rejected;
      const auto k0 = what.find("key '");
      ++rejections[k0 == std::string::npos ? what.substr(0, 40) : what.substr(k0, what.find('\'', k0 + 5) - k0 + 1)];
      continue;
    }
    ++loaded;
    with_profile += profile_path.empty() ? 0 : 1;
    const planner::PlanStatus rs = p.reset(s.world, s.config);
    ASSERT_TRUE(rs == planner::PlanStatus::kNotStarted) << planner::to_string(rs) << "\n" << text;
    const auto& res = p.plan(s.query, s.limits);
    ASSERT_TRUE(named(planner::to_string(res.status))) << static_cast<int>(res.status) << "\n" << text;
    ++statuses[std::string(i % 2 == 0 ? "typical:" : "full:") + planner::to_string(res.status)];
    if (res.status == planner::PlanStatus::kOk) {
      ++routes;
      planner::RouteCheck<planner::kDefaultMaxWaypoints> chk{};
      const planner::CheckOptions co = uavcfg::route_check_options(s);
      EXPECT_TRUE(planner::check_route(s.world, res.route, s.limits, co, chk))
          << "violations 0x" << std::hex << chk.violations << std::dec << "\n" << text;
      EXPECT_TRUE(std::isfinite(res.route.cost_m));
    }
    if (s.limits_unusable) {
      EXPECT_EQ(res.status, planner::PlanStatus::kInvalidLimits) << *s.limits_unusable;
    }
  }
  // Not vacuous: most cases load, some with profiles, and real routes are found.
  EXPECT_GT(loaded, kCases / 2) << "rejected " << rejected;
  EXPECT_GT(with_profile, 20);
  EXPECT_GT(routes, 20);
  std::string summary;
  for (const auto& [k, n] : statuses) {
    summary += " " + k + " " + std::to_string(n);
  }
  std::string why;
  for (const auto& [k, n] : rejections) {
    why += " " + k + " " + std::to_string(n);
  }
  std::cout << "property: " << loaded << " of " << kCases << " loaded (" << with_profile << " with a profile), "
            << rejected << " rejected (" << why << " );" << summary << "\n";
}

// The extremes of the box with the extremes of the segment, planned directly
// (the corners a random draw could miss).
TEST_F(PropertyTest, CornersOfTheSupportedRangesPlanWithNamedStatuses) {
  auto planner_ptr = std::make_unique<planner::DefaultPlanner>();
  planner::DefaultPlanner& p = *planner_ptr;
  const double h = sr::kMaxAbsHorizontalM;
  const planner::Box boxes[] = {
      {-h, h, -h, h, sr::kMinAltitudeM, sr::kMaxAltitudeM},
      {0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM},
      {-h, h, 0, sr::kMinBoxExtentM, 0, sr::kMinBoxExtentM},
      {h - sr::kMinBoxExtentM, h, -h, h, sr::kMaxAltitudeM - sr::kMinBoxExtentM, sr::kMaxAltitudeM},
  };
  for (const planner::Box& b : boxes) {
    for (const double seg : {sr::kMinSegmentM, 10.0, 1200.0, sr::kMaxSegmentM}) {
      for (const double spread : {sr::kMinPeakSpreadM, 1000.0, sr::kMaxPeakSpreadM}) {
        planner::DefaultWorld w;
        ASSERT_EQ(w.set_box(b), planner::WorldStatus::kOk);
        ASSERT_EQ(w.set_clearance(0.0), planner::WorldStatus::kOk);
        const double cx = 0.5 * (b.x_min_m + b.x_max_m);
        const double cy = 0.5 * (b.y_min_m + b.y_max_m);
        ASSERT_EQ(w.add_peak({cx, cy, sr::kMaxPeakHeightM, spread}), planner::WorldStatus::kOk);
        ASSERT_EQ(w.add_no_fly({cx, cy, sr::kMinNoFlyRadiusM, sr::kMaxNoFlyTopM}), planner::WorldStatus::kOk);
        planner::Limits l;
        l.theta_max_rad = 0.5;
        l.beta_max_rad = 1.0;
        l.min_segment_m = seg;
        l.range_m = 1e8;
        planner::Query q;
        q.start_m = planner::Vec3(b.x_min_m, b.y_min_m, b.z_max_m);
        q.goal_m = planner::Vec3(b.x_max_m, b.y_max_m, b.z_max_m);
        planner::PlannerConfig c;
        ASSERT_EQ(p.reset(w, c), planner::PlanStatus::kNotStarted);
        const auto& res = p.plan(q, l);
        EXPECT_TRUE(named(planner::to_string(res.status)));
        EXPECT_TRUE(std::isfinite(w.terrain_m(cx, cy)));
      }
    }
  }
}

// Every profile the loader accepts, at random conditions inside the model's
// input ranges: a named status, finite limits, and "ok" only when plausible.
TEST_F(PropertyTest, AcceptedProfilesGivePlausibleOrNamedResults) {
  Rng rng(77);
  int accepted = 0;
  std::map<std::string, int> statuses;
  for (int i = 0; i < 600; ++i) {
    const std::string path = write("q.toml", random_profile(rng));
    perf_model::Profile prof{};
    try {
      prof = uavcfg::load_profile(path);
    } catch (const uavcfg::ConfigError&) {
      continue;
    }
    ++accepted;
    for (int k = 0; k < 5; ++k) {
      perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
      c.altitude_m = rng.edge_uniform(-1000.0, 20000.0);
      c.isa_offset_k = rng.edge_uniform(-60.0, 60.0);
      if (rng.chance(0.3)) {
        c.measured_power_w = rng.edge_uniform(0.0, 1.25 * prof.engine.power_sl_w);
      }
      perf_model::FlightLimits L{};
      const perf_model::LimitsStatus st = perf_model::compute_limits(prof, c, L);
      ASSERT_TRUE(named(perf_model::to_string(st))) << static_cast<int>(st);
      ++statuses[perf_model::to_string(st)];
      EXPECT_TRUE(std::isfinite(L.theta_max_rad) && std::isfinite(L.beta_max_rad) && std::isfinite(L.range_m) &&
                  std::isfinite(L.min_segment_m));
      if (st == perf_model::LimitsStatus::kOk) {
        const double a = std::sqrt(1.4 * 287.05287 * L.oat_k);
        EXPECT_LT(L.v_max_mps, 0.5 * a) << "ok result above Mach 0.5";
        EXPECT_GE(L.min_segment_m, sr::kMinSegmentM);
      }
    }
  }
  EXPECT_GT(accepted, 60);
  std::string summary;
  for (const auto& [k, n] : statuses) {
    summary += " " + k + " " + std::to_string(n);
  }
  std::cout << "profiles: " << accepted << " of 600 accepted;" << summary << "\n";
}

}  // namespace
