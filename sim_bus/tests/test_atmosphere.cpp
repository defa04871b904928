// Truth atmosphere against the ICAO standard atmosphere table, the
// hydrostatic equation (checked numerically, independently of the code's
// closed form), hot days, inversions and OAT steps.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_bus/atmosphere.hpp"

namespace {

using sim_bus::Atmosphere;
using sim_bus::AtmosphereConfig;
using sim_bus::AtmosphereStatus;

struct IsaRow {
  double h_m, t_k, p_pa, rho;
};
// ICAO Doc 7488 / ISO 2533 (geopotential altitude).
constexpr IsaRow kIsa[] = {
    {-500.0, 291.40, 107477.0, 1.2849}, {0.0, 288.15, 101325.0, 1.2250},  {1000.0, 281.65, 89874.6, 1.1117},
    {2000.0, 275.15, 79495.2, 1.00649},  {3000.0, 268.65, 70108.5, 0.90912}, {5000.0, 255.65, 54019.9, 0.73612},
    {8000.0, 236.15, 35599.8, 0.52517}, {11000.0, 216.65, 22632.1, 0.36392}, {15000.0, 216.65, 12044.6, 0.19367},
};

TEST(Atmosphere, MatchesTheStandardAtmosphereTable) {
  Atmosphere a;
  for (const IsaRow& r : kIsa) {
    const auto s = a.at(r.h_m);
    EXPECT_NEAR(s.temperature_k, r.t_k, 0.006) << r.h_m;
    EXPECT_NEAR(s.pressure_pa / r.p_pa, 1.0, 2e-5) << r.h_m;
    EXPECT_NEAR(s.density_kgpm3 / r.rho, 1.0, 1e-4) << r.h_m;
  }
  // Density ratios quoted in docs/performance-model.md appendix A.2.
  EXPECT_NEAR(a.at(1000.0).sigma, 0.9075, 5e-5);
  EXPECT_NEAR(a.at(3000.0).sigma, 0.7421, 5e-5);
  EXPECT_NEAR(a.at(0.0).speed_of_sound_mps, 340.294, 1e-3);
}

// Integrates d(ln p)/dh = -g / (R T(h)) with Simpson's rule on the model's
// own temperature profile: an independent check of the closed-form pressure.
double integrated_pressure(const Atmosphere& a, double h_m) {
  const int n = 20000;
  const double dh = h_m / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += w / a.temperature_k(i * dh);
  }
  const double integral = sum * dh / 3.0;
  return a.config().sea_level_pressure_pa * std::exp(-sim_bus::kG0 / sim_bus::kRAir * integral);
}

void expect_hydrostatic(const Atmosphere& a) {
  for (double h : {150.0, 800.0, 1350.0, 2600.0, 4100.0, 9000.0, 12000.0}) {
    EXPECT_NEAR(a.pressure_pa(h) / integrated_pressure(a, h), 1.0, 1e-7) << h;
    // Local form dp/dh = -rho g by central differences.
    const double d = 0.5;
    const double dpdh = (a.pressure_pa(h + d) - a.pressure_pa(h - d)) / (2.0 * d);
    EXPECT_NEAR(dpdh / (-a.density_kgpm3(h) * sim_bus::kG0), 1.0, 1e-6) << h;
  }
}

TEST(Atmosphere, PressureIsTheHydrostaticIntegralOfTheTemperatureProfile) {
  Atmosphere isa;
  expect_hydrostatic(isa);
  Atmosphere hot;
  AtmosphereConfig c;
  c.isa_offset_k = 20.0;
  ASSERT_EQ(hot.configure(c), AtmosphereStatus::kOk);
  expect_hydrostatic(hot);
  Atmosphere inv;
  c.isa_offset_k = -5.0;
  c.sea_level_pressure_pa = 100500.0;
  c.inversion = {true, 1200.0, 1500.0, 8.0};
  ASSERT_EQ(inv.configure(c), AtmosphereStatus::kOk);
  expect_hydrostatic(inv);
}

TEST(Atmosphere, HotDayIsWarmerAndThinnerAtEveryHeight) {
  Atmosphere isa;
  Atmosphere hot;
  AtmosphereConfig c;
  c.isa_offset_k = 20.0;
  ASSERT_EQ(hot.configure(c), AtmosphereStatus::kOk);
  EXPECT_DOUBLE_EQ(hot.pressure_pa(0.0), sim_bus::kIsaP0Pa);
  for (double h : {0.0, 500.0, 1000.0, 3000.0}) {
    EXPECT_NEAR(hot.temperature_k(h) - isa.temperature_k(h), 20.0, 1e-9);
    EXPECT_LT(hot.density_kgpm3(h), isa.density_kgpm3(h));
  }
  // Sea level, same pressure: rho ratio = T_ISA / T_hot (docs/performance-model.md assumption A2 sigma = 0.9351).
  EXPECT_NEAR(hot.at(0.0).sigma, 288.15 / 308.15, 1e-12);
  EXPECT_NEAR(hot.at(0.0).sigma, 0.9351, 5e-5);
  // Above sea level the warm column holds more air above: higher pressure than ISA.
  EXPECT_GT(hot.pressure_pa(3000.0), isa.pressure_pa(3000.0));
}

TEST(Atmosphere, InversionRaisesTemperatureThroughTheLayerAndKeepsItAbove) {
  Atmosphere a;
  AtmosphereConfig c;
  c.inversion = {true, 1000.0, 1400.0, 6.0};
  ASSERT_EQ(a.configure(c), AtmosphereStatus::kOk);
  const double isa_base = sim_bus::isa_temperature_k(1000.0);
  EXPECT_NEAR(a.temperature_k(1000.0), isa_base, 1e-9);
  EXPECT_NEAR(a.temperature_k(1200.0), sim_bus::isa_temperature_k(1200.0) + 3.0, 1e-9);
  EXPECT_NEAR(a.temperature_k(1400.0), sim_bus::isa_temperature_k(1400.0) + 6.0, 1e-9);
  EXPECT_NEAR(a.temperature_k(2500.0), sim_bus::isa_temperature_k(2500.0) + 6.0, 1e-9);
  // Temperature actually rises with height inside the layer (6 K over 400 m beats the 2.6 K lapse).
  EXPECT_GT(a.temperature_k(1400.0), a.temperature_k(1000.0));
  // Pressure is continuous at the layer boundaries.
  for (double h : {1000.0, 1400.0}) {
    EXPECT_NEAR(a.pressure_pa(h - 1e-6) / a.pressure_pa(h + 1e-6), 1.0, 1e-9);
  }
}

TEST(Atmosphere, OatStepShiftsTheWholeAirMass) {
  Atmosphere a;
  const double t3000 = a.temperature_k(3000.0);
  ASSERT_EQ(a.step_temperature_k(7.5), AtmosphereStatus::kOk);
  EXPECT_NEAR(a.temperature_k(3000.0), t3000 + 7.5, 1e-9);
  ASSERT_EQ(a.step_temperature_k(-2.5), AtmosphereStatus::kOk);
  EXPECT_NEAR(a.config().isa_offset_k, 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(a.pressure_pa(0.0), sim_bus::kIsaP0Pa);
}

TEST(Atmosphere, RejectsImpossibleConfigurationsAndClampsAltitude) {
  Atmosphere a;
  AtmosphereConfig c;
  c.isa_offset_k = NAN;
  EXPECT_EQ(a.configure(c), AtmosphereStatus::kInvalidConfig);
  c.isa_offset_k = 90.0;
  EXPECT_EQ(a.configure(c), AtmosphereStatus::kInvalidConfig);
  c = AtmosphereConfig{};
  c.inversion = {true, 1500.0, 1500.0, 3.0};
  EXPECT_EQ(a.configure(c), AtmosphereStatus::kInvalidConfig);
  c.inversion = {true, 1000.0, 1200.0, 55.0};
  EXPECT_EQ(a.configure(c), AtmosphereStatus::kInvalidConfig);
  c = AtmosphereConfig{};
  c.sea_level_pressure_pa = 50000.0;
  EXPECT_EQ(a.configure(c), AtmosphereStatus::kInvalidConfig);
  // A rejected configuration leaves the previous one in force.
  EXPECT_NEAR(a.temperature_k(0.0), 288.15, 1e-12);
  EXPECT_EQ(a.clamped_queries(), 0U);
  EXPECT_NEAR(a.temperature_k(30000.0), a.temperature_k(sim_bus::kMaxAltitudeM), 1e-12);
  EXPECT_TRUE(std::isfinite(a.pressure_pa(NAN)));
  EXPECT_EQ(a.clamped_queries(), 2U);
}

}  // namespace
