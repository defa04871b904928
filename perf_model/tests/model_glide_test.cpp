// Engine-out glide performance (glide_performance.hpp) through the shipped
// profile, against closed forms written here from the drag polar and the
// ICAO standard atmosphere table, and physical properties.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "perf_model/glide_performance.hpp"
#include "uavcfg/profile_loader.hpp"

using namespace perf_model;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.80665;

Profile uav1() {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return uavcfg::load_profile(std::string(src != nullptr ? src : ".") + "/profiles/uav1.toml");
}

GlidePerformance at(const Profile& p, double h_m, double dt_k, double mass_kg, double bank_deg = 30.0) {
  FlightCondition c = FlightCondition::unknown();
  c.altitude_m = h_m;
  c.isa_offset_k = dt_k;
  c.mass_kg = mass_kg;
  GlidePerformance g;
  EXPECT_EQ(glide_performance(p, c, bank_deg * kPi / 180.0, g), GlideStatus::kOk);
  return g;
}

}  // namespace

TEST(Glide, BestGlideFromThePolarAtTheIcaoDensity) {
  const Profile p = uav1();
  const double m = 116.14;  // take-off mass (docs/performance-model.md)
  const GlidePerformance g = at(p, 1000.0, 0.0, m);
  // E_max = 1 / (2 sqrt(C_D0 K_D)) = 1 / (2 sqrt(0.033 * 0.075)): "about 10".
  EXPECT_NEAR(g.glide_ratio, 10.0504, 1e-4);
  EXPECT_NEAR(std::tan(g.glide_path_angle_rad), 1.0 / 10.0504, 1e-6);
  // ICAO table: rho(1000 m) = 1.1117 kg/m^3.
  EXPECT_NEAR(g.density_kg_m3, 1.1117, 1e-4);
  const double gamma = std::atan(2.0 * std::sqrt(0.033 * 0.075));
  const double v_md = std::sqrt(2.0 * m * kG / (1.1117 * 5.75)) * std::pow(0.075 / 0.033, 0.25);
  EXPECT_NEAR(g.best_glide_speed_mps, v_md * std::sqrt(std::cos(gamma)), 2e-3);
  EXPECT_NEAR(g.sink_rate_mps, g.best_glide_speed_mps * std::sin(gamma), 1e-6);
  EXPECT_NEAR(g.horizontal_speed_mps / g.sink_rate_mps, 10.0504, 1e-3);
  // Stall at C_L,max 1.4.
  EXPECT_NEAR(g.stall_speed_mps, std::sqrt(2.0 * m * kG / (1.1117 * 5.75 * 1.4)), 2e-3);
  EXPECT_GT(g.best_glide_speed_mps, 1.3 * g.stall_speed_mps);
}

TEST(Glide, TurnAtTheBankLimit) {
  const GlidePerformance g = at(uav1(), 1000.0, 0.0, 116.14, 30.0);
  const double phi = 30.0 * kPi / 180.0;
  EXPECT_NEAR(g.bank_limit_rad, phi, 1e-12);
  EXPECT_NEAR(g.turn_load_factor, 1.0 / std::cos(phi), 1e-12);
  const double vh = g.horizontal_speed_mps;
  EXPECT_NEAR(g.turn_radius_m, vh * vh / (kG * std::tan(phi)), 1e-6);
  // At C_L,md induced and parasite drag are equal (each W / (2 E)); in the
  // turn the induced part grows with n^2.
  const double w = 116.14 * kG;
  const double v = g.best_glide_speed_mps;
  const double q = 0.5 * g.density_kg_m3 * v * v;
  const double d = q * 5.75 * 0.033 + g.turn_load_factor * g.turn_load_factor * 0.075 * w * w / (q * 5.75);
  EXPECT_NEAR(g.turn_sink_rate_mps, d * v / w, 1e-9);
  EXPECT_GT(g.turn_sink_rate_mps, g.sink_rate_mps * 1.1);
  // Height per degree = sink rate x the time one degree takes (r / v_h per radian).
  EXPECT_NEAR(g.height_per_deg_m, g.turn_sink_rate_mps * (g.turn_radius_m / vh) * kPi / 180.0, 1e-9);
  // A 360 deg turn at ~30 m/s and 30 deg costs of the order of 100 m.
  EXPECT_GT(360.0 * g.height_per_deg_m, 60.0);
  EXPECT_LT(360.0 * g.height_per_deg_m, 200.0);
}

TEST(Glide, HotDayAndMassMoveTheSpeedNotTheRatio) {
  const Profile p = uav1();
  const GlidePerformance isa = at(p, 1000.0, 0.0, 116.14);
  const GlidePerformance hot = at(p, 1000.0, 20.0, 116.14);
  const GlidePerformance light = at(p, 1000.0, 0.0, 100.0);
  // Same pressure, hotter: thinner air, faster TAS, the same angle.
  EXPECT_LT(hot.density_kg_m3, isa.density_kg_m3);
  EXPECT_NEAR(hot.best_glide_speed_mps / isa.best_glide_speed_mps,
              std::sqrt(isa.density_kg_m3 / hot.density_kg_m3), 1e-12);
  EXPECT_EQ(hot.glide_ratio, isa.glide_ratio);
  // v ~ sqrt(m); the turn radius ~ v^2.
  EXPECT_NEAR(light.best_glide_speed_mps / isa.best_glide_speed_mps, std::sqrt(100.0 / 116.14), 1e-12);
  EXPECT_NEAR(light.turn_radius_m / isa.turn_radius_m, 100.0 / 116.14, 1e-9);
}

TEST(Glide, BankIsCappedByLiftAndBadInputIsNamed) {
  const Profile p = uav1();
  // 75 deg asks n = 3.86, but at best-glide speed C_L,max 1.4 gives only
  // 1.4 / C_L,md (C_L,md = sqrt(0.033 / 0.075)) -> capped there.
  const GlidePerformance steep = at(p, 1000.0, 0.0, 116.14, 75.0);
  const double q = 0.5 * steep.density_kg_m3 * steep.best_glide_speed_mps * steep.best_glide_speed_mps;
  EXPECT_NEAR(steep.turn_load_factor, q * 5.75 * 1.4 / (116.14 * kG), 1e-9);
  EXPECT_NEAR(steep.turn_load_factor, 1.4 / std::sqrt(0.033 / 0.075) * std::cos(steep.glide_path_angle_rad), 1e-9);
  EXPECT_LT(steep.bank_limit_rad, 75.0 * kPi / 180.0);
  GlidePerformance g;
  FlightCondition c = FlightCondition::unknown();
  c.altitude_m = 1000.0;
  EXPECT_EQ(glide_performance(p, c, 0.0, g), GlideStatus::kInvalidBank);
  EXPECT_EQ(glide_performance(p, c, 1.4, g), GlideStatus::kInvalidBank);
  c.oat_k = 400.0;
  EXPECT_EQ(glide_performance(p, c, 0.5, g), GlideStatus::kInvalidInput);
  EXPECT_NE(g.input_fault, InputFault::kNone);
  Profile bad = p;
  bad.airframe.cd0 = -1.0;
  EXPECT_EQ(glide_performance(bad, FlightCondition::unknown(), 0.5, g), GlideStatus::kInvalidProfile);
}
