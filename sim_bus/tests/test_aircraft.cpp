// Point-mass aircraft against independent flight-mechanics expectations:
// level trim on the drag polar, turn radius at the bank limit, climb rate =
// excess power / weight, speed decay after a power loss.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flight_fixture.hpp"

namespace {

using flight_fixture::kG;
using flight_fixture::polar_drag_n;
using flight_fixture::Rig;
using sim_bus::AircraftCommand;

// Altitude hold used by the tests (what guidance would command).
AircraftCommand hold(const Rig& r, double z_ref, double v_cmd, double bank = 0.0) {
  AircraftCommand c;
  c.speed_mps = v_cmd;
  c.bank_rad = bank;
  c.gamma_rad = std::atan((z_ref - r.s().u_m) / (r.s().airspeed_mps * 6.0));
  return c;
}

TEST(Aircraft, SteadyLevelFlightTrimsOnTheDragPolar) {
  Rig r(0, 0, 1000.0, 0.3, 38.0);
  for (int i = 0; i < 6000; ++i) {  // 120 s
    r.step(hold(r, 1000.0, 40.0));
  }
  const double rho = r.atmo.density_kgpm3(r.s().u_m);
  const double v = r.s().airspeed_mps;
  EXPECT_NEAR(v, 40.0, 0.02);
  EXPECT_NEAR(r.s().u_m, 1000.0, 0.5);
  EXPECT_NEAR(r.s().heading_rad, 0.3, 1e-6);
  // Shaft power = drag x speed / propeller efficiency.
  const double p_req = polar_drag_n(rho, v, 1.0, r.s().mass_kg) * v / 0.746971;
  EXPECT_NEAR(r.engine.outputs().shaft_power_w / p_req, 1.0, 2e-3);
  EXPECT_LT(r.s().throttle, 1.0);
  // Fuel is being burnt and the mass follows it.
  EXPECT_LT(r.s().fuel_kg, flight_fixture::uav1_airframe().fuel_mass_kg);
  EXPECT_NEAR(r.s().mass_kg, flight_fixture::uav1_airframe().mass_empty_kg + r.s().fuel_kg, 1e-9);
}

// Independent bank limit: load factor from formula (21), capped by CLmax and structure.
double expected_bank_limit(const Rig& r) {
  const double rho = r.atmo.density_kgpm3(r.s().u_m);
  const double v = r.s().airspeed_mps;
  const double w = r.s().mass_kg * kG;
  const double q = 0.5 * rho * v * v;
  const double t_avail = 0.746971 * r.engine.full_throttle_power_w(r.atmo.at(r.s().u_m)) / v;
  const double d0 = q * 5.75 * 0.033;
  const double dt = 0.075 * w * w / (q * 5.75);
  const double n = std::min({std::sqrt((t_avail - d0) / dt), 1.4 * q * 5.75 / w, 3.8});
  return std::acos(1.0 / n);
}

TEST(Aircraft, TurnAtTheBankLimitHasRadiusVSquaredOverGTanPhi) {
  Rig r(0, 0, 1000.0, 0.0, 44.0);
  for (int i = 0; i < 3000; ++i) {  // settle in the turn, 60 s
    r.step(hold(r, 1000.0, 44.0, 1.5));
  }
  const double v = r.s().airspeed_mps;
  const double phi = r.s().bank_rad;
  EXPECT_NEAR(phi, expected_bank_limit(r), 2e-3);
  EXPECT_GT(phi, 0.2);
  // Fly exactly one revolution (by time) and fit the circle by the centroid.
  const double r_expect = v * v / (kG * std::tan(phi));
  const double period_s = 2.0 * std::numbers::pi * r_expect / v;
  const int steps = static_cast<int>(std::lround(period_s / 0.02));
  double se = 0, sn = 0;
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i < steps; ++i) {
    r.step(hold(r, 1000.0, 44.0, 1.5));
    pts.emplace_back(r.s().e_m, r.s().n_m);
    se += r.s().e_m;
    sn += r.s().n_m;
  }
  se /= steps;
  sn /= steps;
  double radius = 0.0;
  for (const auto& p : pts) {
    radius += std::hypot(p.first - se, p.second - sn);
  }
  radius /= steps;
  EXPECT_NEAR(radius / r_expect, 1.0, 5e-3) << "r = " << radius << " expected " << r_expect;
  EXPECT_NEAR(r.s().u_m, 1000.0, 2.0);  // a sustained turn: altitude held
}

TEST(Aircraft, ClimbRateIsExcessPowerOverWeight) {
  Rig r(0, 0, 500.0, 1.0, 22.0);
  AircraftCommand c;
  c.speed_mps = 22.0;
  c.gamma_rad = 0.55;  // more than the engine can give: the limit decides
  for (int i = 0; i < 1500; ++i) {
    r.step(c);
  }
  const double u0 = r.s().u_m;
  const double m0 = r.s().mass_kg;
  for (int i = 0; i < 1000; ++i) {  // 20 s of steady climb
    r.step(c);
  }
  const double climb_rate = (r.s().u_m - u0) / 20.0;
  // Expected: (eta P_full - D V) / W with L = W cos(gamma), iterated.
  const double h = 0.5 * (u0 + r.s().u_m);
  const double rho = r.atmo.density_kgpm3(h);
  const double v = r.s().airspeed_mps;
  const double m = 0.5 * (m0 + r.s().mass_kg);
  const double p_full = r.engine.full_throttle_power_w(r.atmo.at(h));
  double gamma = 0.0;
  for (int i = 0; i < 50; ++i) {
    gamma = std::asin((0.746971 * p_full / v - polar_drag_n(rho, v, std::cos(gamma), m)) / (m * kG));
  }
  EXPECT_NEAR(v, 22.0, 0.05);
  EXPECT_NEAR(climb_rate / (v * std::sin(gamma)), 1.0, 1e-2) << climb_rate;
  EXPECT_GT(climb_rate, 5.0);
  EXPECT_NEAR(r.s().throttle, 1.0, 1e-9);
}

// Steady climb rate at bank phi: sin(gamma) = (T - D(V, n))/W with the turn's
// load factor n = cos(gamma)/cos(phi), iterated (independent of the code).
double expected_climb_rate(const Rig& r, double h, double v, double m, double phi) {
  const double rho = r.atmo.density_kgpm3(h);
  const double p_full = r.engine.full_throttle_power_w(r.atmo.at(h));
  double gamma = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double n = std::cos(gamma) / std::cos(phi);
    gamma = std::asin((0.746971 * p_full / v - polar_drag_n(rho, v, n, m)) / (m * kG));
  }
  return v * std::sin(gamma);
}

TEST(Aircraft, TurningLeavesLessPowerForClimbing) {
  Rig straight(0, 0, 500.0, 0.0, 22.0);
  Rig turning(0, 0, 500.0, 0.0, 22.0);
  AircraftCommand c;
  c.speed_mps = 22.0;
  c.gamma_rad = 0.55;
  AircraftCommand ct = c;
  ct.bank_rad = 0.9;  // 51.6 deg: a large share of the excess power goes into the turn
  for (int i = 0; i < 1500; ++i) {
    straight.step(c);
    turning.step(ct);
  }
  const double us = straight.s().u_m;
  const double ut = turning.s().u_m;
  for (int i = 0; i < 500; ++i) {
    straight.step(c);
    turning.step(ct);
  }
  const double rate_s = (straight.s().u_m - us) / 10.0;
  const double rate_t = (turning.s().u_m - ut) / 10.0;
  ASSERT_NEAR(turning.s().bank_rad, 0.9, 1e-6);
  const double exp_s = expected_climb_rate(straight, 0.5 * (us + straight.s().u_m), straight.s().airspeed_mps,
                                           straight.s().mass_kg, 0.0);
  const double exp_t = expected_climb_rate(turning, 0.5 * (ut + turning.s().u_m), turning.s().airspeed_mps,
                                           turning.s().mass_kg, 0.9);
  EXPECT_NEAR(rate_s / exp_s, 1.0, 1e-2);
  EXPECT_NEAR(rate_t / exp_t, 1.0, 1e-2);
  EXPECT_LT(rate_t, rate_s - 0.5);
}

TEST(Aircraft, AskingForASteepClimbAtCruiseSlowsToTheFastestSpeedThatGivesIt) {
  Rig r(0, 0, 1000.0, 0.0, 48.0);
  AircraftCommand c;
  c.speed_mps = 48.0;
  c.gamma_rad = 0.20;  // 11.5 deg: far more than the 48 m/s cruise gives
  for (int i = 0; i < 4000; ++i) {
    r.step(c);
  }
  const auto& p = r.aircraft.performance();
  EXPECT_TRUE(p.climb_speed_mode);
  EXPECT_NEAR(r.s().gamma_rad, 0.20, 2e-3);  // the demand is flown
  // Independent: the speed whose steady climb angle is the demand + 1 deg margin.
  const double h = r.s().u_m;
  const double rho = r.atmo.density_kgpm3(h);
  const double p_full = r.engine.full_throttle_power_w(r.atmo.at(h));
  const double m = r.s().mass_kg;
  const double want = 0.20 + 1.0 * std::numbers::pi / 180.0;
  double lo = 25.0, hi = 48.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double g = std::asin((0.746971 * p_full / mid - polar_drag_n(rho, mid, std::cos(0.2), m)) / (m * kG));
    (g > want ? lo : hi) = mid;
  }
  EXPECT_NEAR(r.s().airspeed_mps, lo, 0.3);
  EXPECT_LT(r.s().throttle, 1.0);  // the margin leaves power in hand
  // Level again: back to the cruise speed.
  for (int i = 0; i < 6000; ++i) {
    r.step(hold(r, r.s().u_m, 48.0));
  }
  EXPECT_FALSE(r.aircraft.performance().climb_speed_mode);
  EXPECT_NEAR(r.s().airspeed_mps, 48.0, 0.1);
}

TEST(Aircraft, AnImpossibleClimbSlowsToTheClimbSpeedFloor) {
  Rig r(0, 0, 1000.0, 0.0, 48.0);
  AircraftCommand c;
  c.speed_mps = 48.0;
  c.gamma_rad = 0.6;
  for (int i = 0; i < 4000; ++i) {
    r.step(c);
  }
  const auto& p = r.aircraft.performance();
  EXPECT_NEAR(r.s().airspeed_mps, std::max(p.min_drag_speed_mps, 1.2 * p.stall_speed_mps), 0.3);
  EXPECT_NEAR(r.s().gamma_rad, p.gamma_climb_limit_rad, 5e-3);  // all the excess power
}

TEST(Aircraft, AfterAPowerLossLevelFlightDecaysToTheNewTopSpeed) {
  Rig r(0, 0, 1000.0, 0.0, 50.0);
  for (int i = 0; i < 3000; ++i) {
    r.step(hold(r, 1000.0, 50.0));
  }
  ASSERT_NEAR(r.s().airspeed_mps, 50.0, 0.05);
  ASSERT_EQ(r.engine.apply_power_loss(0.3), sim_bus::EngineStatus::kOk);
  for (int i = 0; i < 15000; ++i) {  // 300 s
    r.step(hold(r, 1000.0, 50.0));
  }
  // Independent top speed with 70 % power: bisection on eta P / v = D(v).
  const double rho = r.atmo.density_kgpm3(1000.0);
  const double p = r.engine.full_throttle_power_w(r.atmo.at(1000.0));
  double lo = 25.0, hi = 60.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.746971 * p / mid > polar_drag_n(rho, mid, 1.0, r.s().mass_kg) ? lo : hi) = mid;
  }
  EXPECT_NEAR(r.s().airspeed_mps, lo, 0.1);
  EXPECT_NEAR(r.s().u_m, 1000.0, 1.0);  // altitude kept, speed given up
  EXPECT_NEAR(r.s().throttle, 1.0, 1e-9);
  EXPECT_NEAR(r.aircraft.max_level_speed_mps(rho, r.s().mass_kg, p), lo, 1e-3);
}

TEST(Aircraft, EngineFailureGlidesWithSpeedProtection) {
  Rig r(0, 0, 1500.0, 0.0, 40.0);
  r.engine.fail();
  for (int i = 0; i < 6000; ++i) {
    r.step(hold(r, 1500.0, 40.0));
  }
  const auto& p = r.aircraft.performance();
  EXPECT_LT(r.s().u_m, 1400.0);  // it must descend
  EXPECT_GT(r.s().airspeed_mps, 1.1 * p.stall_speed_mps);
  EXPECT_LT(r.s().gamma_rad, 0.0);
}

// A steady wind moves the aircraft with the air mass: the ground velocity is
// the air velocity plus the wind, and the track is its direction.
TEST(Aircraft, WindAddsToTheGroundVelocityAndSetsTheTrack) {
  Rig r(0, 0, 1000.0, 0.0, 40.0);  // heading north
  r.aircraft.set_wind(10.0, -5.0);
  for (int i = 0; i < 3000; ++i) {  // 60 s
    r.step(hold(r, 1000.0, 40.0));
  }
  EXPECT_NEAR(r.s().heading_rad, 0.0, 1e-6);
  EXPECT_NEAR(r.s().e_m, 10.0 * 60.0, 1.0);
  EXPECT_NEAR(r.s().n_m, (40.0 - 5.0) * 60.0, 3.0);
  EXPECT_NEAR(r.s().track_rad, std::atan2(10.0, 35.0), 2e-3);
  EXPECT_NEAR(r.aircraft.ground_east_mps(), 10.0, 1e-6);
}

// Gliding (no thrust, speed held by pitch) at the minimum-drag speed: the
// glide angle is the polar's best, 1 / E_max = 2 sqrt(CD0 K); a gliding turn
// at the glide bank limit sinks by D v / W with D = D0 + n^2 Dt.
TEST(Aircraft, GlideAtMinimumDragSpeedHasThePolarsBestGlideRatio) {
  Rig r(0, 0, 2500.0, 0.0, 30.0);
  r.engine.fail();
  const double m = r.s().mass_kg;
  const auto v_md = [&](double u) {
    const double rho = r.atmo.density_kgpm3(u);
    return std::sqrt(2.0 * m * kG / (rho * 5.75)) * std::pow(0.075 / 0.033, 0.25);
  };
  sim_bus::AircraftCommand c;
  c.glide = true;
  for (int i = 0; i < 1500; ++i) {  // 30 s to settle
    c.speed_mps = v_md(r.s().u_m);
    r.step(c);
  }
  const double u0 = r.s().u_m;
  const double n0 = r.s().n_m;
  for (int i = 0; i < 3000; ++i) {  // 60 s
    c.speed_mps = v_md(r.s().u_m);
    r.step(c);
  }
  EXPECT_EQ(r.s().throttle, 0.0);
  EXPECT_NEAR(r.s().airspeed_mps / v_md(r.s().u_m), 1.0, 0.01);
  const double e_max = 1.0 / (2.0 * std::sqrt(0.033 * 0.075));
  EXPECT_NEAR(e_max, 10.05, 0.01);
  EXPECT_NEAR((r.s().n_m - n0) / (u0 - r.s().u_m), e_max, 0.05 * e_max);
  // A gliding turn at 30 deg of bank.
  c.bank_rad = 1.0;
  c.glide_bank_limit_rad = 30.0 * std::numbers::pi / 180.0;
  for (int i = 0; i < 1000; ++i) {
    c.speed_mps = v_md(r.s().u_m);
    r.step(c);
  }
  EXPECT_NEAR(r.s().bank_rad, c.glide_bank_limit_rad, 1e-3);
  const double u1 = r.s().u_m;
  for (int i = 0; i < 500; ++i) {  // 10 s
    c.speed_mps = v_md(r.s().u_m);
    r.step(c);
  }
  const double v = r.s().airspeed_mps;
  const double rho = r.atmo.density_kgpm3(r.s().u_m);
  const double n = 1.0 / std::cos(c.glide_bank_limit_rad);
  const double sink = polar_drag_n(rho, v, n, m) * v / (m * kG);
  EXPECT_NEAR((u1 - r.s().u_m) / 10.0, sink, 0.05 * sink);
}

TEST(Aircraft, ADescentLendsTheTurnItsWeightComponent) {
  Rig level(0, 0, 1500.0, 0.0, 50.9);
  Rig descending(0, 0, 1500.0, 0.0, 50.9);
  AircraftCommand c;
  c.speed_mps = 50.9;
  AircraftCommand d = c;
  d.gamma_rad = -0.15;
  for (int i = 0; i < 1500; ++i) {
    level.step(hold(level, 1500.0, 50.9));
    descending.step(d);
  }
  // Independent: (21) with T + W sin|gamma| as the force available.
  const Rig& r = descending;
  const double rho = r.atmo.density_kgpm3(r.s().u_m);
  const double v = r.s().airspeed_mps;
  const double w = r.s().mass_kg * kG;
  const double q = 0.5 * rho * v * v;
  const double t = 0.746971 * r.engine.full_throttle_power_w(r.atmo.at(r.s().u_m)) / v;
  const double n = std::sqrt((t + w * std::sin(-r.s().gamma_rad) - q * 5.75 * 0.033) / (0.075 * w * w / (q * 5.75)));
  EXPECT_NEAR(r.aircraft.performance().n_thrust / n, 1.0, 1e-4);  // limits are from the start of the last step
  EXPECT_GT(descending.aircraft.performance().bank_limit_rad, level.aircraft.performance().bank_limit_rad + 0.2);
}

TEST(Aircraft, RejectsBadConfiguration) {
  sim_bus::Aircraft a;
  auto af = flight_fixture::uav1_airframe();
  af.wing_area_m2 = 0.0;
  EXPECT_EQ(a.configure(af, {}, {}), sim_bus::AircraftStatus::kInvalidConfig);
  af = flight_fixture::uav1_airframe();
  sim_bus::AircraftState s;
  s.airspeed_mps = NAN;
  EXPECT_EQ(a.configure(af, {}, s), sim_bus::AircraftStatus::kInvalidConfig);
  sim_bus::ControlConfig c;
  c.protect_speed_factor = 0.5;
  EXPECT_EQ(a.configure(af, c, {}), sim_bus::AircraftStatus::kInvalidConfig);
}

}  // namespace
