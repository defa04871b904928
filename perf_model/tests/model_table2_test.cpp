// The seed's Table 2 and the reference figures of docs/performance-model.md (appendix A), through the
// shipped profile files (load_profile), so the files are what is tested.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"

using namespace perf_model;

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

std::string profile_path(const std::string& name) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/profiles/" + name;
}

Profile load(const std::string& name) { return uavcfg::load_profile(profile_path(name)); }

FlightLimits at(const Profile& p, double h_m, double dt_k = 0.0) {
  FlightCondition c = FlightCondition::unknown();
  c.altitude_m = h_m;
  c.isa_offset_k = dt_k;
  FlightLimits out{};
  compute_limits(p, c, out);
  return out;
}

struct Table2 {
  const char* fit_b;
  const char* fit_c;
  double beta_deg, theta_deg, range_km, endurance_h;
};
// Seed Table 2 (l_min = 1.2 km for both).
constexpr Table2 kTable2[] = {
    {"uav1.toml", "uav1-fitc.toml", 47.34, 26.87, 285.0, 2.5},
    {"uav2.toml", "uav2-fitc.toml", 58.36, 35.24, 356.0, 3.8},
};

}  // namespace

TEST(Table2, FitBAtDesignPoint) {
  for (const Table2& t : kTable2) {
    const FlightLimits L = at(load(t.fit_b), 1000.0);
    ASSERT_EQ(L.status, LimitsStatus::kOk) << t.fit_b;
    EXPECT_NEAR(L.beta_max_rad * kDeg, t.beta_deg, 0.01) << t.fit_b;
    EXPECT_NEAR(L.theta_max_rad * kDeg, t.theta_deg, 0.01) << t.fit_b;
    EXPECT_NEAR(L.range_m / 1000.0, t.range_km, 0.5) << t.fit_b;
    EXPECT_DOUBLE_EQ(L.min_segment_m, 1200.0);
    EXPECT_DOUBLE_EQ(L.mass_kg, takeoff_mass_kg(load(t.fit_b)));
    EXPECT_EQ(L.n_z_limit, TurnLimit::kThrust);  // the seed's thrust-only n_z: caps inactive here
  }
}

TEST(Table2, FitCReproducesAllEightEntries) {
  for (const Table2& t : kTable2) {
    const FlightLimits L = at(load(t.fit_c), 1000.0);
    ASSERT_EQ(L.status, LimitsStatus::kOk) << t.fit_c;
    EXPECT_NEAR(L.beta_max_rad * kDeg / t.beta_deg, 1.0, 0.005) << t.fit_c;
    EXPECT_NEAR(L.theta_max_rad * kDeg / t.theta_deg, 1.0, 0.005) << t.fit_c;
    EXPECT_NEAR(L.range_m / 1000.0 / t.range_km, 1.0, 0.005) << t.fit_c;
    EXPECT_NEAR(L.endurance_s / 3600.0 / t.endurance_h, 1.0, 0.005) << t.fit_c;
    // The shipped files carry our exact re-solve, so they are far inside 0.5 %.
    EXPECT_NEAR(L.beta_max_rad * kDeg, t.beta_deg, 1e-4) << t.fit_c;
    EXPECT_NEAR(L.theta_max_rad * kDeg, t.theta_deg, 1e-4) << t.fit_c;
    EXPECT_NEAR(L.endurance_s / 3600.0, t.endurance_h, 1e-5) << t.fit_c;
  }
}

TEST(Table2, FitBEnduranceDiffersFromTable2AsDocumented) {
  // (32) t_d = R / v_mp for Fit B: 4.495 h and 5.203 h (docs/performance-model.md A.7) against
  // Table 2's 2.5 h and 3.8 h: the one-airframe fit cannot match R / t_d.
  constexpr double kFormulasTd[] = {4.495, 5.203};
  for (int i = 0; i < 2; ++i) {
    const FlightLimits L = at(load(kTable2[i].fit_b), 1000.0);
    EXPECT_NEAR(L.endurance_s / 3600.0, kFormulasTd[i], 0.001);
    EXPECT_GT(L.endurance_s / 3600.0 - kTable2[i].endurance_h, 1.3);
    // Table 2 implies v_m = R / t_d = 31.7 and 26.0 m/s; Fit B's v_mp is 17.6 and 19.0 m/s.
    EXPECT_NEAR(kTable2[i].range_km * 1000.0 / (kTable2[i].endurance_h * 3600.0), i == 0 ? 31.67 : 26.02, 0.01);
  }
}

TEST(Table2, BreguetEnduranceIsAboutSeventhShorterThanFormula32) {
  // docs/performance-model.md A.5: t_Breguet / (R / v_mp) = 0.875 for the fitted airframes (-> sqrt(3)/2 for f -> 0).
  for (const Table2& t : kTable2) {
    for (const char* name : {t.fit_b, t.fit_c}) {
      const FlightLimits L = at(load(name), 1000.0);
      EXPECT_NEAR(L.endurance_breguet_s / L.endurance_s, 0.875, 0.002) << name;
      EXPECT_GT(L.endurance_breguet_s / L.endurance_s, std::sqrt(3.0) / 2.0) << name;
    }
  }
}

TEST(Formulas, FitBCharacteristicSpeedsAt1000m) {
  // docs/performance-model.md A.7: v_s, v_md, v_mp, v_max at 1000 m ISA, take-off mass.
  const double expected[2][4] = {{15.95, 23.18, 17.61, 50.96}, {17.22, 25.02, 19.01, 59.08}};
  for (int i = 0; i < 2; ++i) {
    const FlightLimits L = at(load(kTable2[i].fit_b), 1000.0);
    EXPECT_NEAR(L.v_stall_mps, expected[i][0], 0.006);
    EXPECT_NEAR(L.v_md_mps, expected[i][1], 0.006);
    EXPECT_NEAR(L.v_mp_mps, expected[i][2], 0.006);
    EXPECT_NEAR(L.v_max_mps, expected[i][3], 0.006);
    EXPECT_NEAR(L.climb_speed_mps, L.v_md_mps, 1e-12);  // seed: theta_max at v_md
    // Take-off masses 116.14 / 135.28 kg, fuel 4.637 / 6.578 kg.
    EXPECT_NEAR(L.mass_kg, i == 0 ? 116.14 : 135.28, 0.006);
    EXPECT_NEAR(L.fuel_kg, i == 0 ? 4.637 : 6.578, 0.0006);
  }
}

TEST(Formulas, ExactAndBestClimbAngles) {
  // docs/performance-model.md A.3 and (10): theta with L = G cos(theta) 27.56 / 36.48 deg; at
  // v_s (the propeller's best angle is at the stall speed) 42.27 / 58.68 deg.
  const double exact[2] = {27.56, 36.48};
  const double best[2] = {42.27, 58.68};
  for (int i = 0; i < 2; ++i) {
    const FlightLimits L = at(load(kTable2[i].fit_b), 1000.0);
    EXPECT_NEAR(L.theta_max_exact_rad * kDeg, exact[i], 0.006);
    EXPECT_NEAR(L.theta_best_rad * kDeg, best[i], 0.006);
    EXPECT_NEAR(L.theta_best_speed_mps, L.v_stall_mps, 1e-9);
    EXPECT_GT(L.theta_max_exact_rad, L.theta_max_rad);
  }
}

TEST(Formulas, LapseLawEffectOnThetaMax) {
  // docs/performance-model.md A.2: UAV1 theta_max at 3000 m ISA: corrected 16.64, printed 14.84 deg;
  // 500 m, ISA -> ISA+20: corrected 30.08 -> 27.36, printed 29.58 -> 29.74;
  // UAV2: corrected 39.60 -> 35.90, printed 38.91 -> 39.13.
  Profile p1 = load("uav1.toml");
  Profile p2 = load("uav2.toml");
  EXPECT_NEAR(at(p1, 3000.0).theta_max_rad * kDeg, 16.64, 0.006);
  EXPECT_NEAR(at(p1, 500.0).theta_max_rad * kDeg, 30.08, 0.006);
  EXPECT_NEAR(at(p1, 500.0, 20.0).theta_max_rad * kDeg, 27.36, 0.006);
  EXPECT_NEAR(at(p2, 500.0).theta_max_rad * kDeg, 39.60, 0.006);
  EXPECT_NEAR(at(p2, 500.0, 20.0).theta_max_rad * kDeg, 35.90, 0.006);
  p1.model.lapse = LapseLaw::kPrinted;  // design point stays on the fitted (corrected) law
  p2.model.lapse = LapseLaw::kPrinted;
  EXPECT_NEAR(at(p1, 3000.0).theta_max_rad * kDeg, 14.84, 0.006);
  EXPECT_NEAR(at(p1, 500.0).theta_max_rad * kDeg, 29.58, 0.006);
  EXPECT_NEAR(at(p1, 500.0, 20.0).theta_max_rad * kDeg, 29.74, 0.006);
  EXPECT_NEAR(at(p2, 500.0).theta_max_rad * kDeg, 38.91, 0.006);
  EXPECT_NEAR(at(p2, 500.0, 20.0).theta_max_rad * kDeg, 39.13, 0.006);
  // The same angles hold for Fit C (docs/performance-model.md A.2).
  EXPECT_NEAR(at(load("uav1-fitc.toml"), 3000.0).theta_max_rad * kDeg, 16.64, 0.006);
}

TEST(Formulas, FixedCruiseSpeedIsHypersensitive) {
  // docs/performance-model.md A.4 and the lead's check: at the fixed v_c, (25) gives 136 deg at
  // 0 m and 99.3 / 94.2 deg at 500 m (unclamped), 47.34 at 1000 m and no
  // sustained turn a little above 1000 m, at 3000 m and after a power loss.
  const double at500[2] = {99.3, 94.2};
  for (int i = 0; i < 2; ++i) {
    Profile p = load(kTable2[i].fit_b);
    p.cruise.policy = CruiseSpeedPolicy::kFixed;
    p.limits.max_turn_rad = 3.14159265358979323846;  // 180 deg: show the raw (25)
    p.fallback.max_turn_rad = 0.1;
    EXPECT_NEAR(at(p, 500.0).beta_max_rad * kDeg, at500[i], 0.06);
    EXPECT_NEAR(at(p, 1000.0).beta_max_rad * kDeg, kTable2[i].beta_deg, 0.01);
    const FlightLimits high = at(p, 3000.0);
    EXPECT_EQ(high.status, LimitsStatus::kNoSustainedTurn);
    EXPECT_EQ(high.beta_max_rad, 0.0);
    EXPECT_FALSE(high.sustained_turn);
    EXPECT_EQ(high.r_min_m, kNoTurnRadiusM);
    if (i == 0) {
      EXPECT_NEAR(at(p, 0.0).beta_max_rad * kDeg, 136.0, 0.5);
      // 100 m higher the turn angle has already lost about 40 %; at 1200 m it is gone.
      EXPECT_LT(at(p, 1100.0).beta_max_rad * kDeg, 0.7 * kTable2[i].beta_deg);
      EXPECT_EQ(at(p, 1200.0).status, LimitsStatus::kNoSustainedTurn);
      // At the same pressure a hot day lowers the density more than the
      // corrected (8) lowers the power, so the top speed (TAS) rises and the
      // fixed-speed turn widens; a cold day does the opposite and kills it.
      EXPECT_GT(at(p, 1000.0, 20.0).beta_max_rad * kDeg, 100.0);
      EXPECT_EQ(at(p, 1000.0, -20.0).status, LimitsStatus::kNoSustainedTurn);
      // A 30 % power loss at 1000 m: no sustained turn at the fixed v_c.
      FlightCondition c = FlightCondition::unknown();
      c.altitude_m = 1000.0;
      c.measured_power_w = 0.7 * at(p, 1000.0).model_power_w;
      FlightLimits loss{};
      EXPECT_EQ(compute_limits(p, c, loss), LimitsStatus::kNoSustainedTurn);
      EXPECT_NEAR(loss.theta_max_rad * kDeg, 16.65, 0.006);  // lead's check: 26.87 -> 16.65 deg
    }
  }
}
