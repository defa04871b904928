// Profile loader: the shipped files load; every missing, mistyped,
// out-of-range or unknown key is a ConfigError naming the file and the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <unistd.h>

#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"

using namespace perf_model;

namespace {

std::string source_dir() {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return src != nullptr ? src : ".";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A scratch file per test (removed in the destructor).
class TempProfile {
 public:
  explicit TempProfile(const std::string& text) {
    path_ = (std::filesystem::temp_directory_path() /
             ("model_loader_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".toml"))
                .string();
    std::ofstream(path_) << text;
  }
  ~TempProfile() { std::filesystem::remove(path_); }
  TempProfile(const TempProfile&) = delete;
  TempProfile& operator=(const TempProfile&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::string path_;
};

const std::string kBase = read_file(source_dir() + "/profiles/uav1.toml");

// Replaces the first line whose key is `key` ("key = ...", leading spaces
// allowed) by `replacement`. Plain string scanning: std::regex trips a GCC 12
// false -Wmaybe-uninitialized under the sanitizers.
std::string with_line(const std::string& key, const std::string& replacement) {
  std::size_t line = 0;
  while (line < kBase.size()) {
    const std::size_t end = std::min(kBase.find('\n', line), kBase.size());
    const std::size_t first = kBase.find_first_not_of(" \t", line);
    if (first < end && kBase.compare(first, key.size(), key) == 0) {
      const std::size_t after = kBase.find_first_not_of(" \t", first + key.size());
      if (after < end && kBase[after] == '=') {
        return kBase.substr(0, line) + replacement + kBase.substr(end);
      }
    }
    line = end + 1;
  }
  ADD_FAILURE() << "no key " << key;
  return kBase;
}

// kBase with the first occurrence of `old_text` replaced.
std::string replaced(const std::string& old_text, const std::string& new_text) {
  std::string out = kBase;
  const std::size_t at = out.find(old_text);
  EXPECT_NE(at, std::string::npos) << old_text;
  if (at != std::string::npos) {
    out.replace(at, old_text.size(), new_text);
  }
  return out;
}

// Loads `text` and returns the ConfigError message ("" if it loaded).
std::string error_of(const std::string& text) {
  const TempProfile f(text);
  try {
    (void)uavcfg::load_profile(f.path());
  } catch (const uavcfg::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(f.path()), std::string::npos) << "message does not name the file: " << msg;
    return msg;
  }
  return "";
}

// Loads `text`: the ConfigError message must contain every one of `parts`.
void expect_error_names(const std::string& text, std::initializer_list<const char*> parts) {
  const std::string msg = error_of(text);
  for (const char* part : parts) {
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

}  // namespace

TEST(ProfileLoader, ShippedProfilesLoadAndValidate) {
  for (const char* name : {"uav1.toml", "uav2.toml", "uav1-fitc.toml", "uav2-fitc.toml"}) {
    const Profile p = uavcfg::load_profile(source_dir() + "/profiles/" + name);
    EXPECT_EQ(validate_profile(p), ProfileStatus::kOk) << name;
    EXPECT_EQ(p.model.lapse, LapseLaw::kCorrected) << name;
    EXPECT_EQ(p.cruise.policy, CruiseSpeedPolicy::kFractionOfVmax) << name;
    EXPECT_EQ(p.climb.policy, ClimbSpeedPolicy::kMinDrag) << name;
    EXPECT_EQ(p.bands.count, 17) << name;
    EXPECT_DOUBLE_EQ(p.limits.min_segment_m, 1200.0) << name;
    EXPECT_NEAR(p.limits.max_turn_rad, 3.14159265358979323846 / 2.0, 1e-15) << name;
    EXPECT_DOUBLE_EQ(p.airframe.cl_max, 1.4) << name;
  }
  // Units converted to SI: seed Table 1.
  const Profile p1 = uavcfg::load_profile(source_dir() + "/profiles/uav1.toml");
  EXPECT_DOUBLE_EQ(p1.engine.power_sl_w, 22000.0);
  EXPECT_DOUBLE_EQ(p1.engine.mass_kg, 25.5);
  EXPECT_DOUBLE_EQ(p1.engine.sfc_kg_per_j, 0.394 / 3.6e6);
  const Profile p2 = uavcfg::load_profile(source_dir() + "/profiles/uav2.toml");
  EXPECT_DOUBLE_EQ(p2.engine.power_sl_w, 37300.0);
  EXPECT_DOUBLE_EQ(p2.engine.mass_kg, 42.7);
  EXPECT_DOUBLE_EQ(p2.engine.sfc_kg_per_j, 0.351 / 3.6e6);
  EXPECT_NEAR(p2.fallback.max_turn_rad, 36.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(p2.fallback.range_m, 175000.0);
  EXPECT_DOUBLE_EQ(p2.fallback.endurance_s, 1.8 * 3600.0);
}

TEST(ProfileLoader, MissingKeyIsNamed) {
  for (const char* key : {"wing_area_m2", "cd0", "k_induced", "cl_max", "n_z_structural", "power_sl_kw",
                          "sfc_kg_per_kwh", "efficiency", "fraction", "speed_mps", "altitude_m", "min_segment_m",
                          "max_climb_deg", "range_km", "endurance_h"}) {
    const std::string msg = error_of(with_line(key, "# removed"));
    EXPECT_NE(msg.find(std::string(".") + key + "'"), std::string::npos) << key << ": " << msg;
    EXPECT_NE(msg.find("missing"), std::string::npos) << msg;
  }
}

TEST(ProfileLoader, MissingTableIsNamed) {
  const std::string text = replaced("[engine]", "[engine_typo]");
  expect_error_names(text, {"'engine'"});
}

TEST(ProfileLoader, UnknownKeyIsNamed) {
  expect_error_names(with_line("cd0", "cd0 = 0.033\ncd_0 = 0.02"), {"airframe.cd_0", "unknown"});
  expect_error_names(kBase + "\n[extra]\nx = 1\n", {"'extra'"});
  expect_error_names(with_line("lapse", "lapse = \"corrected\"\ncolour = \"red\""), {"model.colour"});
}

TEST(ProfileLoader, WrongTypeIsNamed) {
  expect_error_names(with_line("mass_kg", "mass_kg = \"86\""), {"airframe.mass_kg", "expected a number"});
  expect_error_names(with_line("count", "count = 17.5"), {"bands.count"});
  expect_error_names(replaced("policy = \"fraction_of_vmax\"", "policy = 3"), {"cruise.policy"});
  expect_error_names(with_line("cd0", "cd0 = nan"), {"airframe.cd0", "finite"});
}

TEST(ProfileLoader, OutOfRangeValueIsNamedWithItsConstraint) {
  struct Case {
    const char* key;
    const char* line;
    const char* dotted;
  };
  const Case cases[] = {
      {"mass_kg", "mass_kg = -86.0", "airframe.mass_kg"},
      {"wing_area_m2", "wing_area_m2 = 0", "airframe.wing_area_m2"},
      {"cd0", "cd0 = 0.0", "airframe.cd0"},
      {"k_induced", "k_induced = 2", "airframe.k_induced"},
      {"cl_max", "cl_max = 0.1", "airframe.cl_max"},
      {"n_z_structural", "n_z_structural = 1.0", "airframe.n_z_structural"},
      {"power_sl_kw", "power_sl_kw = -22", "engine.power_sl_kw"},
      {"sfc_kg_per_kwh", "sfc_kg_per_kwh = 394", "engine.sfc_kg_per_kwh"},  // g/kWh by mistake
      {"efficiency", "efficiency = 1.5", "propeller.efficiency"},
      {"fraction", "fraction = 1.2", "fuel.fraction"},
      {"speed_mps", "speed_mps = 70.0", "cruise.speed_mps"},  // above v_max at the design point
      {"altitude_m", "altitude_m = 30000", "design.altitude_m"},
      {"isa_offset_k", "isa_offset_k = 80", "design.isa_offset_k"},
      {"min_segment_m", "min_segment_m = 0", "limits.min_segment_m"},
      {"max_turn_deg", "max_turn_deg = 200", "limits.max_turn_deg"},
      {"step_m", "step_m = 2000", "bands"},
      {"max_climb_deg", "max_climb_deg = 95", "fallback"},
  };
  for (const Case& c : cases) {
    const std::string msg = error_of(with_line(c.key, c.line));
    EXPECT_NE(msg.find(std::string("'") + c.dotted + "'"), std::string::npos) << c.key << ": " << msg;
    EXPECT_NE(msg.find("invalid profile"), std::string::npos) << msg;
  }
  expect_error_names(with_line("count", "count = 40"), {"bands.count", "outside the allowed range"});
}

TEST(ProfileLoader, BadEnumStringsAreNamed) {
  expect_error_names(with_line("lapse", "lapse = \"inverted\""), {"model.lapse", "\"corrected\""});
  expect_error_names(replaced("policy = \"fraction_of_vmax\"", "policy = \"fastest\""), {"cruise.policy"});
  expect_error_names(replaced("policy = \"min_drag\"", "policy = \"steep\""), {"climb.policy"});
  // A climb speed only with the fixed policy, and then required.
  expect_error_names(replaced("policy = \"min_drag\"", "policy = \"min_drag\"\nspeed_mps = 25"), {"climb.speed_mps"});
  expect_error_names(replaced("policy = \"min_drag\"", "policy = \"fixed\""), {"climb.speed_mps"});
  EXPECT_EQ(error_of(replaced("policy = \"min_drag\"", "policy = \"fixed\"\nspeed_mps = 25")), "");
}

TEST(ProfileLoader, OptionalTablesTakeDefaults) {
  // Drop [bands], [climb], [model] and limits.max_turn_deg entirely.
  std::string text = kBase;
  for (const char* table : {"[bands]", "[climb]", "[model]"}) {
    const std::size_t at = text.find(table);
    ASSERT_NE(at, std::string::npos) << table;
    const std::size_t next = text.find("\n[", at + 1);
    text.erase(at, (next == std::string::npos ? text.size() : next + 1) - at);
  }
  const std::size_t turn = text.find("max_turn_deg = 90.0");
  ASSERT_NE(turn, std::string::npos);
  text.erase(turn, text.find('\n', turn) + 1 - turn);
  const TempProfile f(text);
  const Profile p = uavcfg::load_profile(f.path());
  EXPECT_EQ(p.bands.count, 17);
  EXPECT_DOUBLE_EQ(p.bands.step_m, 250.0);
  EXPECT_EQ(p.climb.policy, ClimbSpeedPolicy::kMinDrag);
  EXPECT_EQ(p.model.lapse, LapseLaw::kCorrected);
  EXPECT_NEAR(p.limits.max_turn_rad, 3.14159265358979323846 / 2.0, 1e-15);
}

TEST(ProfileLoader, SyntaxErrorAndMissingFile) {
  expect_error_names(kBase + "\n[airframe\n", {"syntax"});
  try {
    (void)uavcfg::load_profile("/nonexistent/profile.toml");
    FAIL() << "no error";
  } catch (const uavcfg::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/profile.toml"), std::string::npos);
  }
}

TEST(ProfileLoader, LapseLawParser) {
  EXPECT_EQ(uavcfg::parse_lapse_law("printed", "x"), LapseLaw::kPrinted);
  EXPECT_EQ(uavcfg::parse_lapse_law("corrected", "x"), LapseLaw::kCorrected);
  EXPECT_THROW((void)uavcfg::parse_lapse_law("Corrected", "x"), uavcfg::ConfigError);
}
