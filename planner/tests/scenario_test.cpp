// Scenario loader (tools/config) and the engine-limits adapter
// (firmware/limits_adapter.hpp): shipped scenarios, every kind of bad input
// named by file and key, the profile path against the seed's Table 2.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "perf_model/performance_model.hpp"
#include "firmware/limits_adapter.hpp"
#include "test_support.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kValid = R"([world]
x_m = [0, 8000]
y_m = [0, 8000]
z_m = [0, 3000]
clearance_m = 100
[[world.peak]]
x_m = 3000
y_m = 4000
height_m = 3000
spread_m = 1500
[mission]
start_m = [2000, 1000, 500]
goal_m = [7000, 7000, 800]
[limits]
max_climb_deg = 26.87
max_turn_deg = 47.34
min_segment_m = 1200
range_m = 285000
[planner]
seed = 1
)";

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "planner_scenario_test";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// Loads `text` and returns the ConfigError message ("" when it loads).
std::string load_error(const std::string& name, const std::string& text) {
  const std::string path = write_temp(name, text);
  try {
    (void)uavcfg::load_scenario(path);
  } catch (const uavcfg::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(name), std::string::npos) << "the message must name the file: " << msg;
    return msg;
  }
  return "";
}

}  // namespace

TEST(Scenario, ShippedPaperScenarios) {
  const auto s1 = uavcfg::load_scenario(ptest::source_dir() + "/scenarios/paper-uav1.toml");
  EXPECT_EQ(s1.world.peaks().size(), 2U);
  EXPECT_EQ(s1.world.clearance_m(), 100.0);
  EXPECT_EQ(s1.world.box().x_max_m, 8000.0);
  EXPECT_EQ(s1.query.start_m, planner::Vec3(2000, 1000, 500));
  EXPECT_EQ(s1.query.goal_m, planner::Vec3(7000, 7000, 800));
  EXPECT_FALSE(s1.query.has_start_heading);
  EXPECT_NEAR(s1.limits.theta_max_rad, 26.87 * ptest::kDeg, 1e-15);
  EXPECT_NEAR(s1.limits.beta_max_rad, 47.34 * ptest::kDeg, 1e-15);
  EXPECT_EQ(s1.limits.min_segment_m, 1200.0);
  EXPECT_EQ(s1.limits.range_m, 285000.0);
  EXPECT_TRUE(s1.ignored_keys.empty());
  EXPECT_EQ(s1.config.seed, 1U);
  const auto s2 = uavcfg::load_scenario(ptest::source_dir() + "/scenarios/paper-uav2.toml");
  EXPECT_NEAR(s2.limits.theta_max_rad, 35.24 * ptest::kDeg, 1e-15);
  EXPECT_NEAR(s2.limits.beta_max_rad, 58.36 * ptest::kDeg, 1e-15);
  EXPECT_EQ(s2.limits.range_m, 356000.0);
  // The other shipped scenarios load too.
  for (const char* name : {"paper-nofly.toml", "goal-walled.toml", "paper-uav1-profile.toml"}) {
    EXPECT_NO_THROW((void)uavcfg::load_scenario(ptest::source_dir() + "/scenarios/" + name)) << name;
  }
}

TEST(Scenario, OptionalKeys) {
  std::string t = replace(kValid, "goal_m = [7000, 7000, 800]\n",
                          "goal_m = [7000, 7000, 800]\nstart_heading_deg = 30\nisa_offset_k = 10\n"
                          "origin_lat_deg = 47.1\norigin_lon_deg = 8.5\norigin_alt_m = 400\n");
  t = replace(t, "seed = 1\n", "seed = 7\nlabels = 1000\n");
  t += "[[world.no_fly]]\nx_m = 1\ny_m = 2\nradius_m = 300\ntop_m = 900\n";
  const auto s = uavcfg::load_scenario(write_temp("optional.toml", t));
  EXPECT_TRUE(s.query.has_start_heading);
  EXPECT_NEAR(s.query.start_heading_rad, 30 * ptest::kDeg, 1e-15);
  EXPECT_EQ(s.isa_offset_k.value_or(0.0), 10.0);
  ASSERT_TRUE(s.origin.has_value());
  EXPECT_EQ(s.origin->lat_deg, 47.1);
  EXPECT_EQ(s.origin->alt_amsl_m, 400.0);
  EXPECT_EQ(s.config.max_labels, 1000U);
  EXPECT_EQ(s.config.seed, 7U);
  ASSERT_EQ(s.world.no_fly().size(), 1U);
  EXPECT_EQ(s.world.no_fly()[0].top_m, 900.0);
}

TEST(Scenario, RoadmapPlannerKeysAreCheckedThenIgnored) {
  // Files written for the earlier roadmap planner carry its node count and
  // sampler; they still load, and the keys are listed as without effect.
  const auto s = uavcfg::load_scenario(
      write_temp("legacy.toml", replace(kValid, "seed = 1\n", "samples = 300\nseed = 1\nsampler = \"halton\"\n")));
  ASSERT_EQ(s.ignored_keys.size(), 2U);
  EXPECT_EQ(s.ignored_keys[0], "planner.samples");
  EXPECT_EQ(s.ignored_keys[1], "planner.sampler");
}

TEST(Scenario, BadInputIsNamedByFileAndKey) {
  struct Case {
    const char* name;
    std::string text;
    const char* key;
  };
  const Case cases[] = {
      {"unknown.toml", replace(kValid, "clearance_m = 100\n", "clearance_m = 100\nceiling_m = 5\n"), "world.ceiling_m"},
      {"unknown_table.toml", kValid + "[weather]\nwind = 3\n", "weather"},
      {"missing.toml", replace(kValid, "clearance_m = 100\n", ""), "world.clearance_m"},
      {"missing_limits.toml", replace(kValid, "range_m = 285000\n", ""), "limits.range_m"},
      {"box.toml", replace(kValid, "x_m = [0, 8000]", "x_m = [8000, 0]"), "world.x_m"},
      {"box_len.toml", replace(kValid, "z_m = [0, 3000]", "z_m = [0]"), "world.z_m"},
      {"peak.toml", replace(kValid, "height_m = 3000", "height_m = -3"), "world.peak[0].height_m"},
      {"peak_key.toml", replace(kValid, "spread_m = 1500", "spread_m = 1500\nslope = 2"), "world.peak[0].slope"},
      {"start.toml", replace(kValid, "start_m = [2000, 1000, 500]", "start_m = [2000, 1000, 3500]"),
       "mission.start_m"},
      {"goal.toml", replace(kValid, "goal_m = [7000, 7000, 800]", "goal_m = [7000, 8001, 800]"), "mission.goal_m"},
      {"climb.toml", replace(kValid, "max_climb_deg = 26.87", "max_climb_deg = 95"), "limits.max_climb_deg"},
      {"turn.toml", replace(kValid, "max_turn_deg = 47.34", "max_turn_deg = 0"), "limits.max_turn_deg"},
      {"segment.toml", replace(kValid, "min_segment_m = 1200", "min_segment_m = -1"), "limits.min_segment_m"},
      {"samples.toml", replace(kValid, "seed = 1\n", "seed = 1\nsamples = 0\n"), "planner.samples"},
      {"sampler.toml", replace(kValid, "seed = 1\n", "seed = 1\nsampler = \"sobol\"\n"), "planner.sampler"},
      {"labels.toml", replace(kValid, "seed = 1\n", "seed = 1\nlabels = 10\n"), "planner.labels"},
      {"heading.toml", replace(kValid, "goal_m = [7000, 7000, 800]", "goal_m = [7000, 7000, 800]\nstart_heading_deg = 400"),
       "mission.start_heading_deg"},
      {"origin.toml", replace(kValid, "goal_m = [7000, 7000, 800]", "goal_m = [7000, 7000, 800]\norigin_lat_deg = 47"),
       "mission.origin_lon_deg"},
      {"nofly.toml", kValid + "[[world.no_fly]]\nx_m = 1\ny_m = 2\nradius_m = 0\ntop_m = 900\n",
       "world.no_fly[0].radius_m"},
      {"both_limits.toml", replace(kValid, "max_climb_deg = 26.87", "profile = \"profiles/uav1.toml\"\nmax_climb_deg = 26.87"),
       "limits.max_climb_deg"},
      {"type.toml", replace(kValid, "seed = 1", "seed = \"one\""), "planner.seed"},
  };
  for (const Case& c : cases) {
    const std::string msg = load_error(c.name, c.text);
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.name << ": '" << msg << "' does not name " << c.key;
  }
  // Syntax errors are reported too.
  EXPECT_NE(load_error("syntax.toml", "[world\nx_m = 1"), "");
  // And a missing file.
  EXPECT_THROW((void)uavcfg::load_scenario("/nonexistent/dir/scenario.toml"), uavcfg::ConfigError);
}

TEST(Scenario, TooManyPeaksOrZones) {
  std::string t = kValid;
  for (int i = 0; i < 8; ++i) {
    t = replace(t, "[mission]", "[[world.peak]]\nx_m = 1\ny_m = 1\nheight_m = 10\nspread_m = 10\n[mission]");
  }
  EXPECT_NE(load_error("peaks.toml", t).find("world.peak"), std::string::npos);
}

// [[world.landing_site]] (issue 11): the shipped sites load; every bad site
// is an error that names the file and the key (uav-plan / uav-sim exit 2).
TEST(Scenario, LandingSites) {
  const auto s1 = uavcfg::load_scenario(ptest::source_dir() + "/scenarios/paper-uav1.toml");
  ASSERT_EQ(s1.world.sites().size(), 3U);
  EXPECT_STREQ(s1.world.sites()[0].name.data(), "start strip");
  EXPECT_TRUE(s1.world.sites()[0].has_heading);
  EXPECT_NEAR(s1.world.sites()[0].heading_rad, 70 * ptest::kDeg, 1e-15);
  EXPECT_FALSE(s1.world.sites()[2].has_heading);  // a field
  EXPECT_EQ(s1.world.sites()[2].length_m, 400.0);
  for (const planner::LandingSite& site : s1.world.sites()) {
    // On the ground: at or above the terrain, by less than 5 m.
    const double t = s1.world.terrain_m(site.x_m, site.y_m);
    EXPECT_GE(site.elevation_m, t);
    EXPECT_LT(site.elevation_m - t, 5.0) << site.name.data();
  }
  EXPECT_EQ(uavcfg::load_scenario(ptest::source_dir() + "/scenarios/paper-uav2.toml").world.sites().size(), 3U);

  const auto site = [](const char* name, const char* x, const char* y, const char* elev, const char* extra = "") {
    return std::string("[[world.landing_site]]\nname = \"") + name + "\"\nx_m = " + x + "\ny_m = " + y +
           "\nelevation_m = " + elev + "\nlength_m = 600\n" + extra;
  };
  const auto with = [&](const std::string& sites) { return replace(kValid, "[mission]", sites + "[mission]"); };
  const auto ok = uavcfg::load_scenario(write_temp("sites_ok.toml", with(site("a", "500", "500", "2", "heading_deg = 45\n"))));
  ASSERT_EQ(ok.world.sites().size(), 1U);
  EXPECT_TRUE(ok.world.sites()[0].has_heading);
  struct Case {
    const char* name;
    std::string text;
    const char* key;
    const char* words;
  };
  std::string nine;
  for (int i = 0; i < 9; ++i) {
    nine += site(("s" + std::to_string(i)).c_str(), "500", std::to_string(300 + 10 * i).c_str(), "2");
  }
  const Case cases[] = {
      {"site_x.toml", with(site("a", "8500", "500", "2")), "world.landing_site[0].x_m", "outside the world box"},
      {"site_y.toml", with(site("a", "500", "-1", "2")), "world.landing_site[0].y_m", "outside the world box"},
      {"site_below.toml", with(site("a", "3000", "4000", "100")), "world.landing_site[0].elevation_m",
       "below the terrain"},
      {"site_dup.toml", with(site("a", "500", "500", "2") + site("a", "600", "300", "2")),
       "world.landing_site[1].name", "duplicate"},
      {"site_cap.toml", with(nine), "world.landing_site", "at most 8"},
      {"site_heading.toml", with(site("a", "500", "500", "2", "heading_deg = 361\n")),
       "world.landing_site[0].heading_deg", ""},
      {"site_len.toml", replace(with(site("a", "500", "500", "2")), "length_m = 600", "length_m = 0"),
       "world.landing_site[0].length_m", ""},
      {"site_key.toml", with(site("a", "500", "500", "2", "runway = 1\n")), "world.landing_site[0].runway", ""},
      {"site_noname.toml", replace(with(site("a", "500", "500", "2")), "name = \"a\"\n", ""),
       "world.landing_site[0].name", ""},
  };
  for (const Case& c : cases) {
    const std::string msg = load_error(c.name, c.text);
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.name << ": '" << msg << "' does not name " << c.key;
    EXPECT_NE(msg.find(c.words), std::string::npos) << c.name << ": '" << msg << "'";
  }
}

// The world's own checks (flight code: a world built field by field).
TEST(Scenario, WorldRefusesBadSites) {
  planner::DefaultWorld w = ptest::seed_world();
  planner::LandingSite s;
  s.name[0] = 'a';
  s.x_m = 500;
  s.y_m = 500;
  s.elevation_m = 1;
  s.length_m = 500;
  EXPECT_EQ(w.add_site(s), planner::WorldStatus::kOk);
  EXPECT_EQ(w.add_site(s), planner::WorldStatus::kDuplicateSite);
  planner::LandingSite low = s;
  low.name[0] = 'b';
  low.x_m = 3000;
  low.y_m = 4000;
  EXPECT_EQ(w.add_site(low), planner::WorldStatus::kSiteBelowTerrain);
  planner::LandingSite out = s;
  out.name[0] = 'c';
  out.x_m = -1;
  EXPECT_EQ(w.add_site(out), planner::WorldStatus::kInvalidSite);
  planner::LandingSite unnamed = s;
  unnamed.name[0] = '\0';
  EXPECT_EQ(w.add_site(unnamed), planner::WorldStatus::kInvalidSite);
  for (std::size_t i = 1; i < planner::kMaxLandingSites; ++i) {
    planner::LandingSite more = s;
    more.name[0] = static_cast<char>('d' + i);
    EXPECT_EQ(w.add_site(more), planner::WorldStatus::kOk);
  }
  planner::LandingSite extra = s;
  extra.name[0] = 'z';
  EXPECT_EQ(w.add_site(extra), planner::WorldStatus::kCapacityExhausted);
  EXPECT_EQ(w.validate(), planner::WorldStatus::kOk);
  EXPECT_EQ(w.sites().size(), planner::kMaxLandingSites);
}

TEST(Scenario, ProfileLimitsReproduceTable2AtTheDesignPoint) {
  // Start at the profile's design point (1000 m, ISA): the engine model gives
  // the seed's Table 2 values (26.87 / 47.34 deg), published figures.
  std::string t = replace(kValid, "start_m = [2000, 1000, 500]", "start_m = [2000, 1000, 1000]");
  t = replace(t, "max_climb_deg = 26.87\nmax_turn_deg = 47.34\nmin_segment_m = 1200\nrange_m = 285000\n",
              "profile = \"" + ptest::source_dir() + "/profiles/uav1.toml\"\n");
  const auto s = uavcfg::load_scenario(write_temp("profile.toml", t));
  EXPECT_NEAR(s.limits.theta_max_rad / ptest::kDeg, 26.87, 0.01);
  EXPECT_NEAR(s.limits.beta_max_rad / ptest::kDeg, 47.34, 0.01);
  EXPECT_EQ(s.limits.min_segment_m, 1200.0);
  EXPECT_NEAR(s.limits.range_m, 285000.0, 1000.0);
  ASSERT_TRUE(s.engine_limits.has_value());
  EXPECT_EQ(s.limits.band_count, s.engine_limits->band_count);
  EXPECT_GT(s.limits.band_count, 1U);
  for (std::size_t i = 0; i < s.limits.band_count; ++i) {
    EXPECT_EQ(s.limits.bands[i].theta_max_rad, s.engine_limits->bands[i].theta_max_rad);
  }
  // Relative profile paths resolve from the scenario's directory upwards.
  const auto shipped = uavcfg::load_scenario(ptest::source_dir() + "/scenarios/paper-uav1-profile.toml");
  EXPECT_NE(shipped.profile_path.find("profiles/uav1.toml"), std::string::npos);
  // The planner accepts those limits and its route passes the checker.
  auto p = ptest::make_planner();
  ASSERT_EQ(p->reset(shipped.world, shipped.config), planner::PlanStatus::kNotStarted);
  const auto& r = p->plan(shipped.query, shipped.limits);
  ASSERT_EQ(r.status, planner::PlanStatus::kOk);
  EXPECT_TRUE(ptest::checked_route(shipped.world, r, shipped.limits, shipped.query));
}

TEST(LimitsAdapter, CopiesBandsAndHandlesDegradedAndInvalidLimits) {
  const perf_model::Profile prof = uavcfg::load_profile(ptest::source_dir() + "/profiles/uav1.toml");
  perf_model::FlightCondition c = perf_model::FlightCondition::unknown();
  c.altitude_m = 800.0;
  perf_model::FlightLimits fl{};
  ASSERT_EQ(perf_model::compute_limits(prof, c, fl), perf_model::LimitsStatus::kOk);
  planner::Limits out;
  ASSERT_EQ(firmware::to_planner_limits(fl, out, 25.0), firmware::LimitsAdaptStatus::kOk);
  EXPECT_EQ(out.theta_max_rad, fl.theta_max_rad);
  EXPECT_EQ(out.beta_max_rad, fl.beta_max_rad);
  EXPECT_EQ(out.min_segment_m, fl.min_segment_m);
  EXPECT_EQ(out.range_m, fl.range_m);
  EXPECT_EQ(out.band_count, fl.band_count);
  EXPECT_EQ(out.band_base_m, fl.band_base_m + 25.0);
  EXPECT_EQ(out.band_step_m, fl.band_step_m);
  // A band without a sustained turn allows no turn there.
  perf_model::FlightLimits no_turn = fl;
  no_turn.bands[3].sustained_turn = false;
  ASSERT_EQ(firmware::to_planner_limits(no_turn, out), firmware::LimitsAdaptStatus::kDegraded);
  EXPECT_EQ(out.bands[3].beta_max_rad, 0.0);
  // Fallback limits are usable and flagged.
  perf_model::FlightLimits fb{};
  perf_model::make_fallback_limits(prof, fb);
  EXPECT_EQ(firmware::to_planner_limits(fb, out), firmware::LimitsAdaptStatus::kFallback);
  // Invalid profile or garbage values: unusable, the last good limits stay.
  const planner::Limits before = out;
  perf_model::FlightLimits bad = fl;
  bad.status = perf_model::LimitsStatus::kInvalidProfile;
  EXPECT_EQ(firmware::to_planner_limits(bad, out), firmware::LimitsAdaptStatus::kUnusable);
  bad = fl;
  bad.min_segment_m = std::nan("");
  EXPECT_EQ(firmware::to_planner_limits(bad, out), firmware::LimitsAdaptStatus::kUnusable);
  EXPECT_TRUE(planner::same_limits(before, out));
}
