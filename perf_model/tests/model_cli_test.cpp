// uav-plan limits end to end: spawns <build>/bin/uav-plan, checks the JSON
// fields against the seed's Table 2, the band table, exit codes and errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cli_runner.hpp"

namespace {

using uavtest::CliResult;

CliResult run(const std::string& args) { return uavtest::run_cli(uavtest::bin_path("uav-plan"), "limits " + args); }

std::string profile(const char* name) {
  return "--profile " + uavtest::shell_quote(uavtest::source_dir() + "/profiles/" + name);
}

// Top-level members only: the band table repeats some of the keys.
double field(const std::string& json, const char* key) {
  return uavtest::json_number(json, key, uavtest::KeyAt::kTopLevel);
}
std::string text_field(const std::string& json, const char* key) {
  return uavtest::json_text(json, key, uavtest::KeyAt::kTopLevel);
}
using uavtest::count_of;

}  // namespace

TEST(LimitsCli, JsonAtTheDesignPointMatchesTable2) {
  struct Case {
    const char* file;
    double beta, theta, range_km;
  };
  for (const Case& c : {Case{"uav1.toml", 47.34, 26.87, 285.0}, Case{"uav2.toml", 58.36, 35.24, 356.0}}) {
    const CliResult r = run(profile(c.file) + " --altitude-m 1000 --isa-offset-k 0 --json");
    ASSERT_EQ(r.status, 0) << r.out;
    EXPECT_EQ(text_field(r.out, "status"), "ok");
    EXPECT_NEAR(field(r.out, "beta_max_deg"), c.beta, 0.01) << r.out;
    EXPECT_NEAR(field(r.out, "theta_max_deg"), c.theta, 0.01);
    EXPECT_NEAR(field(r.out, "range_km"), c.range_km, 0.5);
    for (const char* key : {"r_min_m", "n_z_max", "climb_rate_max_mps", "endurance_h", "available_power_kw"}) {
      const double v = field(r.out, key);
      EXPECT_TRUE(std::isfinite(v) && v > 0.0) << key << " = " << v;
    }
    // (23)-(25): beta = l_min / (2 r) in the same output.
    EXPECT_NEAR(field(r.out, "beta_max_deg") * 3.14159265358979323846 / 180.0,
                1200.0 / (2.0 * field(r.out, "r_min_m")), 1e-9);
    EXPECT_EQ(count_of(r.out, "{\"altitude_m\": "), 17U);
    EXPECT_NE(r.out.find("{\"altitude_m\": 4000, "), std::string::npos);
  }
}

TEST(LimitsCli, MeasuredConditionAndHealth) {
  // 1000 m ISA given as pressure and OAT, with 70 % of the model power measured.
  const CliResult ref = run(profile("uav1.toml") + " --altitude-m 1000 --json");
  const double model_kw = field(ref.out, "model_power_kw");
  const CliResult r = run(profile("uav1.toml") + " --pressure-pa 89874.6 --oat-k 281.65 --power-kw " +
                    std::to_string(0.7 * model_kw) + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NEAR(field(r.out, "pressure_altitude_m"), 1000.0, 0.1);
  EXPECT_NEAR(field(r.out, "health_factor"), 0.7, 1e-4);
  EXPECT_NEAR(field(r.out, "available_power_kw"), 0.7 * model_kw, 1e-4);
  EXPECT_NEAR(field(r.out, "theta_max_deg"), 16.65, 0.01);  // the lead's power-loss check
}

TEST(LimitsCli, TextOutputAndHelp) {
  CliResult r = run(profile("uav2-fitc.toml") + " --altitude-m 1000");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("theta_max 35.240 deg"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("bands"), std::string::npos);
  r = run("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--pressure-pa"), std::string::npos);
  r = run(profile("uav1.toml") + " --fallback --json");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(text_field(r.out, "status"), "fallback");
  EXPECT_NE(r.out.find("\"pressure_altitude_m\": null"), std::string::npos);  // NaN never printed
}

TEST(LimitsCli, DegradedResultExitsOne) {
  const CliResult r = run(profile("uav1.toml") + " --altitude-m 2000 --power-kw 0 --json");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(text_field(r.out, "status"), "no_climb");
  EXPECT_EQ(field(r.out, "beta_max_deg"), 0.0);
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
  EXPECT_EQ(r.out.find("inf"), std::string::npos);
}

TEST(LimitsCli, BadUsageExitsTwoWithAClearMessage) {
  struct Case {
    std::string args;
    const char* needle;
  };
  const Case cases[] = {
      {"--altitude-m 1000", "--profile"},
      {profile("uav1.toml") + " --altitude-m 1000 --pressure-pa 90000", "cannot be used together"},
      {profile("uav1.toml") + " --oat-k 1000", "--oat-k"},
      {profile("uav1.toml") + " --altitude-m abc", "--altitude-m"},
      {profile("uav1.toml") + " --altitude-m 90000", "--altitude-m"},
      {profile("uav1.toml") + " --mass-kg -3", "--mass-kg"},
      {profile("uav1.toml") + " --power-kw 100", "--power-kw"},
      {profile("uav1.toml") + " --lapse upside-down", "--lapse"},
      {profile("uav1.toml") + " --wind 3", "unknown option"},
      {"--profile /nonexistent.toml", "/nonexistent.toml"},
  };
  for (const Case& c : cases) {
    const CliResult r = run(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << c.args << "\n" << r.out;
  }
}

TEST(LimitsCli, PrintedLapseOverride) {
  const CliResult r = run(profile("uav1.toml") + " --altitude-m 3000 --lapse printed --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(text_field(r.out, "lapse"), "printed");
  EXPECT_NEAR(field(r.out, "theta_max_deg"), 14.84, 0.006);  // docs/performance-model.md A.2
}
