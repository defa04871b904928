// Piston-engine truth model: lapse laws against the published figures of
// docs/performance-model.md appendix A.2, fuel burn, events and the thermal behaviour.
#include <gtest/gtest.h>

#include <cmath>

#include "sim_bus/engine.hpp"

namespace {

using sim_bus::AirState;
using sim_bus::EngineParams;
using sim_bus::EngineState;
using sim_bus::EngineStatus;
using sim_bus::LapseLaw;
using sim_bus::PistonEngine;

// ISA pressure at h and temperature T_ISA + dT (docs/performance-model.md assumption A2: the hot day at
// the same pressure), built by hand from the ISA closed form.
AirState condition(double h_m, double dt_k) {
  const double t_isa = 288.15 - 0.0065 * h_m;
  const double p = 101325.0 * std::pow(1.0 - 0.0065 * h_m / 288.15, 5.25588);
  AirState s;
  s.temperature_k = t_isa + dt_k;
  s.pressure_pa = p;
  s.density_kgpm3 = p / (287.05287 * s.temperature_k);
  s.sigma = s.density_kgpm3 / (101325.0 / (287.05287 * 288.15));
  s.delta = p / 101325.0;
  s.theta = s.temperature_k / 288.15;
  return s;
}

TEST(EngineLapse, GaggFerrarMatchesThePublishedTable) {
  // docs/performance-model.md A.2, column "1.132 sigma - 0.132" (ISA) and "G-F, ISA+20".
  struct Row {
    double h, isa, hot;
  };
  for (const Row& r : {Row{0, 1.0000, 0.9265}, Row{1000, 0.8952, 0.8271}, Row{2000, 0.7981, 0.7351},
                       Row{3000, 0.7081, 0.6499}, Row{4000, 0.6249, 0.5713}, Row{6000, 0.4776, 0.4323}}) {
    EXPECT_NEAR(sim_bus::lapse_ratio(LapseLaw::kGaggFerrar, condition(r.h, 0.0)), r.isa, 5e-4) << r.h;
    EXPECT_NEAR(sim_bus::lapse_ratio(LapseLaw::kGaggFerrar, condition(r.h, 20.0)), r.hot, 5e-4) << r.h;
  }
}

TEST(EngineLapse, OtherLawsMatchTheirColumns) {
  struct Row {
    double h, corrected, sigma, corrected_hot, sigma_hot;
  };
  for (const Row& r : {Row{0, 1.0000, 1.0000, 0.9634, 0.9351}, Row{1000, 0.8859, 0.9075, 0.8523, 0.8473},
                       Row{3000, 0.6854, 0.7421, 0.6574, 0.6907}, Row{6000, 0.4458, 0.5385, 0.4248, 0.4985}}) {
    EXPECT_NEAR(sim_bus::lapse_ratio(LapseLaw::kSeedCorrected, condition(r.h, 0.0)), r.corrected, 5e-4);
    EXPECT_NEAR(sim_bus::lapse_ratio(LapseLaw::kDensityRatio, condition(r.h, 0.0)), r.sigma, 5e-4);
    EXPECT_NEAR(sim_bus::lapse_ratio(LapseLaw::kSeedCorrected, condition(r.h, 20.0)), r.corrected_hot, 5e-4);
    EXPECT_NEAR(sim_bus::lapse_ratio(LapseLaw::kDensityRatio, condition(r.h, 20.0)), r.sigma_hot, 5e-4);
  }
}

TEST(EngineLapse, TemperatureSensitivityAtSeaLevel) {
  // d ln P / d ln T at fixed pressure: Gagg-Ferrar -1.132, corrected (8) -0.555 (docs/performance-model.md A.2).
  auto slope = [](LapseLaw law) {
    const double e = 1e-4;
    AirState lo = condition(0.0, 0.0);
    AirState hi = condition(0.0, 288.15 * e);
    return std::log(sim_bus::lapse_ratio(law, hi) / sim_bus::lapse_ratio(law, lo)) / std::log(1.0 + e);
  };
  EXPECT_NEAR(slope(LapseLaw::kGaggFerrar), -1.132, 2e-3);
  EXPECT_NEAR(slope(LapseLaw::kSeedCorrected), -0.555, 2e-3);
  EXPECT_NEAR(slope(LapseLaw::kDensityRatio), -1.0, 1e-3);
}

EngineParams uav1_engine() {
  EngineParams p;
  p.rated_power_w = 22000.0;
  p.sfc_kg_per_j = 0.394 / 3.6e6;
  return p;
}

TEST(Engine, FullThrottlePowerFollowsTheLapseAndHealth) {
  PistonEngine e;
  const AirState air = condition(3000.0, 0.0);
  ASSERT_EQ(e.configure(uav1_engine(), air, 50.0, 1.0), EngineStatus::kOk);
  const double lapse = sim_bus::lapse_ratio(LapseLaw::kGaggFerrar, air);
  EXPECT_NEAR(e.full_throttle_power_w(air), 22000.0 * lapse, 1e-9);
  EXPECT_NEAR(e.outputs().max_available_power_w, 22000.0 * lapse, 1e-9);
  ASSERT_EQ(e.apply_power_loss(0.3), EngineStatus::kOk);
  EXPECT_NEAR(e.full_throttle_power_w(air), 0.7 * 22000.0 * lapse, 1e-9);
  for (int i = 0; i < 500; ++i) {
    (void)e.step(0.02, air, 50.0, 4.0);
  }
  EXPECT_NEAR(e.outputs().shaft_power_w, 0.7 * 22000.0 * lapse, 1e-3);  // the lag has settled
  EXPECT_EQ(e.outputs().state, EngineState::kRunning);
  e.restore_power();
  EXPECT_NEAR(e.full_throttle_power_w(air), 22000.0 * lapse, 1e-9);
  EXPECT_EQ(e.apply_power_loss(1.5), EngineStatus::kInvalidInput);
  EXPECT_EQ(e.set_throttle(NAN), EngineStatus::kInvalidInput);
}

TEST(Engine, FuelBurnIsTheIntegralOfSfcTimesPower) {
  PistonEngine e;
  const AirState air = condition(1000.0, 0.0);
  ASSERT_EQ(e.configure(uav1_engine(), air, 50.0, 0.6), EngineStatus::kOk);
  const double p = e.outputs().shaft_power_w;
  double burnt = 0.0;
  const double dt = 0.02;
  for (int i = 0; i < 180000; ++i) {  // one hour
    burnt += e.step(dt, air, 50.0, 100.0);
  }
  // 0.394 kg per kWh of shaft work.
  EXPECT_NEAR(burnt, 0.394 * p / 1000.0, 1e-6 * burnt);
  // cm3/min at 720 kg/m^3.
  EXPECT_NEAR(e.outputs().fuel_flow_cm3pmin, 0.394 * p / 1000.0 / 720.0 * 1e6 / 60.0, 1e-9);
  // An empty tank stops the engine.
  (void)e.step(dt, air, 50.0, 0.0);
  EXPECT_EQ(e.outputs().state, EngineState::kStopped);
  EXPECT_DOUBLE_EQ(e.outputs().shaft_power_w, 0.0);
  EXPECT_DOUBLE_EQ(e.full_throttle_power_w(air), 0.0);
}

TEST(Engine, FailureStopsPowerAndPropeller) {
  PistonEngine e;
  const AirState air = condition(500.0, 0.0);
  ASSERT_EQ(e.configure(uav1_engine(), air, 50.0, 0.8), EngineStatus::kOk);
  const double rpm0 = e.outputs().rpm;
  EXPECT_GT(rpm0, 3000.0);
  e.fail();
  for (int i = 0; i < 1000; ++i) {
    (void)e.step(0.02, air, 50.0, 4.0);
  }
  EXPECT_EQ(e.outputs().state, EngineState::kFault);
  EXPECT_TRUE(e.outputs().general_error);
  EXPECT_DOUBLE_EQ(e.outputs().shaft_power_w, 0.0);
  EXPECT_DOUBLE_EQ(e.outputs().max_available_power_w, 0.0);
  EXPECT_LT(e.outputs().rpm, 0.01 * rpm0);
  EXPECT_DOUBLE_EQ(e.outputs().fuel_flow_kgps, 0.0);
  e.restore_power();  // a failure is not undone
  EXPECT_DOUBLE_EQ(e.full_throttle_power_w(air), 0.0);
}

double settled_cht(double throttle, double airspeed_mps) {
  PistonEngine e;
  const AirState air = condition(1000.0, 0.0);
  EXPECT_EQ(e.configure(uav1_engine(), air, 40.0, 0.5), EngineStatus::kOk);
  EXPECT_EQ(e.set_throttle(throttle), EngineStatus::kOk);
  for (int i = 0; i < 100000; ++i) {  // 2000 s, many time constants
    (void)e.step(0.02, air, airspeed_mps, 50.0);
  }
  return e.outputs().cht_k;
}

TEST(Engine, CylinderHeadTemperatureRisesWithPowerAndFallsWithCoolingAir) {
  const double oat = condition(1000.0, 0.0).temperature_k;
  const double low = settled_cht(0.4, 45.0);
  const double high = settled_cht(0.8, 45.0);
  const double fast = settled_cht(0.8, 60.0);
  EXPECT_GT(high, low + 20.0);
  EXPECT_LT(fast, high - 5.0);
  // A steady first-order balance: the rise above OAT is proportional to power.
  EXPECT_NEAR((high - oat) / (low - oat), 2.0, 1e-3);
}

TEST(Engine, CoolingLossOverheatsAndTheEcuDerates) {
  PistonEngine e;
  const AirState air = condition(1000.0, 0.0);
  ASSERT_EQ(e.configure(uav1_engine(), air, 50.0, 0.9), EngineStatus::kOk);
  EXPECT_FALSE(e.outputs().overheat);
  const double p_before = e.full_throttle_power_w(air);
  ASSERT_EQ(e.set_cooling_loss(0.7), EngineStatus::kOk);
  double prev = e.outputs().cht_k;
  bool monotone = true;
  for (int i = 0; i < 30000; ++i) {
    (void)e.step(0.02, air, 50.0, 4.0);
    monotone = monotone && e.outputs().cht_k >= prev - 1e-9;
    prev = e.outputs().cht_k;
  }
  EXPECT_TRUE(monotone);
  EXPECT_TRUE(e.outputs().overheat);
  EXPECT_GT(e.outputs().cht_k, e.params().cht_limit_k);
  EXPECT_LT(e.full_throttle_power_w(air), p_before);
  EXPECT_GE(e.full_throttle_power_w(air), e.params().overheat_derate_floor * p_before - 1e-9);
  EXPECT_EQ(e.set_cooling_loss(0.99), EngineStatus::kInvalidInput);
}

TEST(Engine, RejectsBadParameters) {
  PistonEngine e;
  EngineParams p = uav1_engine();
  p.rated_power_w = -1.0;
  EXPECT_EQ(e.configure(p, condition(0, 0), 40.0, 0.5), EngineStatus::kInvalidConfig);
  p = uav1_engine();
  p.sfc_kg_per_j = NAN;
  EXPECT_EQ(e.configure(p, condition(0, 0), 40.0, 0.5), EngineStatus::kInvalidConfig);
  EXPECT_EQ(e.configure(uav1_engine(), condition(0, 0), 40.0, 1.2), EngineStatus::kInvalidConfig);
}

}  // namespace
