// ISA atmosphere against ISO 2533 (= US Standard Atmosphere 1976 below 20 km,
// geopotential altitude) and the lapse (8) against the independent reference
// table of docs/performance-model.md appendix A.2.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "perf_model/atmosphere.hpp"
#include "perf_model/performance_model.hpp"

using namespace perf_model;

namespace {

struct IsoRow {
  double h_m, t_k, p_pa, rho_kg_m3;
};
// ISO 2533 table values (geopotential altitude).
constexpr IsoRow kIso[] = {
    {0.0, 288.15, 101325.0, 1.22500},      {1000.0, 281.65, 89874.6, 1.11164},
    {2000.0, 275.15, 79495.2, 1.00649},    {3000.0, 268.65, 70108.5, 0.909122},
    {5000.0, 255.65, 54019.9, 0.736116},   {8000.0, 236.15, 35599.8, 0.525168},
    {11000.0, 216.65, 22632.1, 0.363918},  {15000.0, 216.65, 12044.6, 0.193674},
    {20000.0, 216.65, 5474.89, 0.0880349}, {-1000.0, 294.65, 113929.0, 1.34700},
};

}  // namespace

TEST(Isa, MatchesIso2533Table) {
  for (const IsoRow& r : kIso) {
    AirState a{};
    ASSERT_EQ(air_at_altitude(r.h_m, 0.0, a), AtmosphereStatus::kOk) << r.h_m;
    EXPECT_NEAR(a.temperature_k, r.t_k, 1e-9) << r.h_m;
    EXPECT_NEAR(a.static_pressure_pa / r.p_pa, 1.0, 2e-5) << r.h_m;  // table rounding + exponent 5.25588
    EXPECT_NEAR(a.density_kg_m3 / r.rho_kg_m3, 1.0, 3e-5) << r.h_m;
    EXPECT_DOUBLE_EQ(a.isa_offset_k, 0.0);
  }
}

TEST(Isa, IsothermalLayerAboveTropopause) {
  // Temperature constant and pressure exponential with scale height R T11 / g.
  const double h_scale = isa::kGasConstantJPerKgK * isa::kTropopauseTemperatureK / isa::kGravityMps2;
  EXPECT_NEAR(h_scale, 6341.6, 0.1);
  for (double h = 11000.0; h <= 20000.0; h += 500.0) {
    EXPECT_DOUBLE_EQ(isa_temperature_k(h), 216.65);
    EXPECT_NEAR(isa_pressure_pa(h) / (isa_pressure_pa(11000.0) * std::exp(-(h - 11000.0) / h_scale)), 1.0, 1e-14)
        << h;
  }
  // Continuous at the tropopause.
  EXPECT_NEAR(isa_pressure_pa(11000.0 - 1e-6) / isa_pressure_pa(11000.0 + 1e-6), 1.0, 1e-9);
  EXPECT_NEAR(isa_temperature_k(11000.0 - 1e-6), isa_temperature_k(11000.0 + 1e-6), 1e-7);
}

TEST(Isa, PressureAltitudeRoundTrip) {
  for (double h = -1000.0; h <= 20000.0; h += 137.0) {
    double back = 0.0;
    ASSERT_EQ(pressure_altitude_from_pressure(isa_pressure_pa(h), back), AtmosphereStatus::kOk) << h;
    EXPECT_NEAR(back, h, 1e-7) << h;
  }
}

TEST(Isa, OffStandardDayKeepsPressure) {
  AirState std_day{};
  AirState hot{};
  ASSERT_EQ(air_at_altitude(2000.0, 0.0, std_day), AtmosphereStatus::kOk);
  ASSERT_EQ(air_at_altitude(2000.0, 20.0, hot), AtmosphereStatus::kOk);
  EXPECT_DOUBLE_EQ(hot.static_pressure_pa, std_day.static_pressure_pa);
  EXPECT_DOUBLE_EQ(hot.temperature_k, std_day.temperature_k + 20.0);
  EXPECT_NEAR(hot.density_kg_m3, std_day.density_kg_m3 * 275.15 / 295.15, 1e-12);
  // From a measurement: the same point back, with dT = OAT - ISA.
  AirState m{};
  ASSERT_EQ(air_from_measurement(hot.static_pressure_pa, hot.temperature_k, m), AtmosphereStatus::kOk);
  EXPECT_NEAR(m.pressure_altitude_m, 2000.0, 1e-7);
  EXPECT_NEAR(m.isa_offset_k, 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(m.density_kg_m3, hot.density_kg_m3);
}

TEST(Isa, InvalidInputsHaveNamedStatus) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  AirState a{};
  double h = 0.0;
  EXPECT_EQ(air_at_altitude(nan, 0.0, a), AtmosphereStatus::kNotANumber);
  EXPECT_EQ(air_at_altitude(0.0, nan, a), AtmosphereStatus::kNotANumber);
  EXPECT_EQ(air_at_altitude(-1500.0, 0.0, a), AtmosphereStatus::kOutOfRange);
  EXPECT_EQ(air_at_altitude(25000.0, 0.0, a), AtmosphereStatus::kOutOfRange);
  EXPECT_EQ(air_at_altitude(0.0, -300.0, a), AtmosphereStatus::kBadTemperature);
  EXPECT_EQ(pressure_altitude_from_pressure(nan, h), AtmosphereStatus::kNotANumber);
  EXPECT_EQ(pressure_altitude_from_pressure(-5.0, h), AtmosphereStatus::kOutOfRange);
  EXPECT_EQ(pressure_altitude_from_pressure(200000.0, h), AtmosphereStatus::kOutOfRange);
  EXPECT_EQ(pressure_altitude_from_pressure(1000.0, h), AtmosphereStatus::kOutOfRange);
  EXPECT_EQ(air_from_measurement(90000.0, nan, a), AtmosphereStatus::kNotANumber);
  EXPECT_EQ(air_from_measurement(90000.0, -1.0, a), AtmosphereStatus::kBadTemperature);
  EXPECT_EQ(air_from_measurement(std::numeric_limits<double>::infinity(), 288.0, a), AtmosphereStatus::kOutOfRange);
}

namespace {

struct LapseRow {
  double h_m, printed, corrected, printed_hot, corrected_hot, sigma, sigma_hot;
};
// docs/performance-model.md A.2 (reference model, 4 decimals): P_H/P_0, ISA and ISA+20 K.
constexpr LapseRow kLapse[] = {
    {0.0, 1.0000, 1.0000, 1.0379, 0.9634, 1.0000, 0.9351},    {1000.0, 0.8634, 0.8859, 0.8974, 0.8523, 0.9075, 0.8473},
    {2000.0, 0.7410, 0.7812, 0.7714, 0.7505, 0.8216, 0.7659}, {3000.0, 0.6316, 0.6854, 0.6587, 0.6574, 0.7421, 0.6907},
    {4000.0, 0.5341, 0.5980, 0.5582, 0.5724, 0.6687, 0.6213}, {5000.0, 0.4474, 0.5183, 0.4688, 0.4950, 0.6009, 0.5573},
    {6000.0, 0.3706, 0.4458, 0.3895, 0.4248, 0.5385, 0.4985},
};

double lapse_at(LapseLaw law, double h, double dt) {
  AirState a{};
  EXPECT_EQ(air_at_altitude(h, dt, a), AtmosphereStatus::kOk);
  return power_lapse_ratio(law, a.static_pressure_pa, a.temperature_k);
}

}  // namespace

TEST(Lapse, MatchesFormulasTable) {
  constexpr double tol = 0.6e-4;  // table printed to 4 decimals
  for (const LapseRow& r : kLapse) {
    EXPECT_NEAR(lapse_at(LapseLaw::kPrinted, r.h_m, 0.0), r.printed, tol) << r.h_m;
    EXPECT_NEAR(lapse_at(LapseLaw::kCorrected, r.h_m, 0.0), r.corrected, tol) << r.h_m;
    EXPECT_NEAR(lapse_at(LapseLaw::kPrinted, r.h_m, 20.0), r.printed_hot, tol) << r.h_m;
    EXPECT_NEAR(lapse_at(LapseLaw::kCorrected, r.h_m, 20.0), r.corrected_hot, tol) << r.h_m;
    AirState a{};
    AirState hot{};
    ASSERT_EQ(air_at_altitude(r.h_m, 0.0, a), AtmosphereStatus::kOk);
    ASSERT_EQ(air_at_altitude(r.h_m, 20.0, hot), AtmosphereStatus::kOk);
    EXPECT_NEAR(a.density_kg_m3 / isa::kSeaLevelDensityKgM3, r.sigma, tol) << r.h_m;
    EXPECT_NEAR(hot.density_kg_m3 / isa::kSeaLevelDensityKgM3, r.sigma_hot, tol) << r.h_m;
  }
}

TEST(Lapse, TemperatureSensitivityAtSeaLevel) {
  // d ln P / d ln T at fixed pressure, 0 m: printed +0.555 (unphysical), corrected -0.555.
  const double p = isa::kSeaLevelPressurePa;
  const double t = isa::kSeaLevelTemperatureK;
  const double e = 1e-4;
  for (LapseLaw law : {LapseLaw::kPrinted, LapseLaw::kCorrected}) {
    const double d = (std::log(power_lapse_ratio(law, p, t * (1 + e))) - std::log(power_lapse_ratio(law, p, t * (1 - e)))) /
                     (std::log(1 + e) - std::log(1 - e));
    EXPECT_NEAR(d, law == LapseLaw::kPrinted ? 0.555 : -0.555, 0.001);
  }
}

TEST(Lapse, PrintedRisesOnAHotDayCorrectedFalls) {
  // Why the printed form is not the default: at fixed pressure it predicts
  // more power when the air is hotter (thinner), the opposite of every
  // engine-power correction standard.
  for (double h = 0.0; h <= 6000.0; h += 500.0) {
    double prev_printed = -1.0;
    double prev_corrected = 2.0;
    for (double dt = -30.0; dt <= 30.0; dt += 5.0) {
      const double pr = lapse_at(LapseLaw::kPrinted, h, dt);
      const double co = lapse_at(LapseLaw::kCorrected, h, dt);
      EXPECT_GT(pr, prev_printed) << h << " " << dt;
      EXPECT_LT(co, prev_corrected) << h << " " << dt;
      prev_printed = pr;
      prev_corrected = co;
    }
  }
}

TEST(Lapse, BothFallWithAltitudeOnAStandardDay) {
  for (LapseLaw law : {LapseLaw::kPrinted, LapseLaw::kCorrected}) {
    double prev = 2.0;
    for (double h = -1000.0; h <= 15000.0; h += 250.0) {
      const double r = lapse_at(law, h, 0.0);
      EXPECT_LT(r, prev) << h;
      prev = r;
    }
  }
}
