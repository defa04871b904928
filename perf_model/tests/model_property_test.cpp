// Physical properties, input validation, the band table and the fallback,
// plus a second, independent implementation of the formulas (std:: libm,
// Newton instead of bisection) compared over a grid of conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "perf_model/performance_model.hpp"
#include "uavcfg/profile_loader.hpp"

using namespace perf_model;

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kProfiles[] = {"uav1.toml", "uav2.toml", "uav1-fitc.toml", "uav2-fitc.toml"};

std::string profile_path(const std::string& name) {
  const char* src = std::getenv("UAV_SOURCE_DIR");
  return std::string(src != nullptr ? src : ".") + "/profiles/" + name;
}
Profile load(const std::string& name) { return uavcfg::load_profile(profile_path(name)); }

FlightCondition cond(double h_m, double dt_k = 0.0) {
  FlightCondition c = FlightCondition::unknown();
  c.altitude_m = h_m;
  c.isa_offset_k = dt_k;
  return c;
}

FlightLimits run(const Profile& p, const FlightCondition& c) {
  FlightLimits out{};
  compute_limits(p, c, out);
  return out;
}


bool all_limits_finite(const FlightLimits& L) {
  bool ok = std::isfinite(L.theta_max_rad) && std::isfinite(L.theta_max_exact_rad) && std::isfinite(L.theta_best_rad) &&
            std::isfinite(L.climb_rate_max_mps) && std::isfinite(L.n_z_max) && std::isfinite(L.r_min_m) &&
            std::isfinite(L.beta_max_rad) && std::isfinite(L.min_segment_m) && std::isfinite(L.range_m) &&
            std::isfinite(L.endurance_s) && std::isfinite(L.endurance_breguet_s) && std::isfinite(L.turn_airspeed_mps);
  for (std::uint8_t i = 0; i < L.band_count; ++i) {
    const BandLimits& b = L.bands[i];
    ok = ok && std::isfinite(b.altitude_m) && std::isfinite(b.theta_max_rad) && std::isfinite(b.beta_max_rad) &&
         std::isfinite(b.r_min_m) && std::isfinite(b.climb_rate_max_mps);
  }
  return ok;
}

// ---------------------------------------------------------------------------
// Second implementation: the formulas written out directly from
// docs/performance-model.md (section 3 and appendix A) with libm and a
// different root finder.
struct Ref {
  double theta, rate, beta, r, n, v_turn, v_max, range, td;
  bool level, sustained;
};

struct RefAir {
  double p, t, rho;
};
RefAir ref_air(double h, double dt) {
  const double g = 9.80665, R = 287.05287;
  double p = 0.0;
  double t = 0.0;
  if (h <= 11000.0) {
    t = 288.15 - 0.0065 * h;
    p = 101325.0 * std::pow(t / 288.15, 5.25588);
  } else {
    t = 216.65;
    p = 101325.0 * std::pow(216.65 / 288.15, 5.25588) * std::exp(-g * (h - 11000.0) / (R * 216.65));
  }
  return {p, t + dt, p / (R * (t + dt))};
}

// Full-throttle power the corrected lapse (8) gives at ISA altitude h and
// offset dt, written out from the profile's sea-level power and the ISA
// above, not through the model: P = P0 max(0, 1.11 (p/p0) sqrt(T0/T) - 0.11).
double ref_lapse_power_w(const Profile& p, double h, double dt) {
  const RefAir air = ref_air(h, dt);
  const double x = air.p / 101325.0 * std::sqrt(288.15 / air.t);
  return p.engine.power_sl_w * std::max(0.0, 1.11 * x - 0.11);
}

// Measured power that gives health factor `health` at condition c (an ISA
// altitude and offset, as cond() builds it): health times the independent
// lapse power, so the model's health factor (measured / its own lapse power)
// is checked against a power it did not compute.
FlightCondition with_health(const Profile& p, FlightCondition c, double health) {
  c.measured_power_w = health * ref_lapse_power_w(p, c.altitude_m, c.isa_offset_k);
  return c;
}

// The same health factor to the last bit at another condition, for
// comparisons of band values with single points (band semantics, not the
// health factor, is what those check; the health factor itself is checked
// with with_health above): scaled from the model's own lapse power.
FlightCondition with_exact_health(const Profile& p, FlightCondition c, double health_factor) {
  FlightLimits nominal{};
  compute_limits(p, c, nominal);
  c.measured_power_w = health_factor * nominal.model_power_w;
  return c;
}

// Larger root of a v^4 - E v + b = 0 by Newton from the right (convex: monotone).
double ref_vmax(double a, double b, double E) {
  double v = std::cbrt(E / a);
  for (int i = 0; i < 200; ++i) {
    v -= (a * v * v * v * v - E * v + b) / (4.0 * a * v * v * v - E);
  }
  return v;
}

Ref reference(const Profile& p, double h, double dt, double mass, double fuel, double health, double tas) {
  const double g = 9.80665;
  const auto& af = p.airframe;
  const auto lapse = [&](const RefAir& air) {
    const double x = air.p / 101325.0 * std::sqrt(288.15 / air.t);
    return std::max(0.0, 1.11 * x - 0.11);
  };
  const auto eval = [&](const RefAir& air, double m, double hf, double& vmax, bool& level, double& a, double& b,
                        double& E) {
    const double W = m * g;
    a = 0.5 * air.rho * af.wing_area_m2 * af.cd0;
    b = 2.0 * af.k_induced * W * W / (air.rho * af.wing_area_m2);
    E = p.propeller.efficiency * p.engine.power_sl_w * lapse(air) * hf;
    const double vs = std::sqrt(2.0 * W / (air.rho * af.wing_area_m2 * af.cl_max));
    const double vmp = std::sqrt(2.0 * W / (air.rho * af.wing_area_m2 * std::sqrt(3.0 * af.cd0 / af.k_induced)));
    const double vf = std::max(vs, vmp);
    level = E > a * vf * vf * vf + b / vf;
    vmax = level ? ref_vmax(a, b, E) : 0.0;
  };
  const double m0 = (af.mass_kg + p.engine.mass_kg) / (1.0 - p.fuel.fraction);
  double vmax_d = 0.0, a = 0.0, b = 0.0, E = 0.0;
  bool level_d = false;
  eval(ref_air(p.design.altitude_m, p.design.isa_offset_k), m0, 1.0, vmax_d, level_d, a, b, E);
  const double k = p.cruise.speed_mps / vmax_d;

  Ref out{};
  const RefAir air = ref_air(h, dt);
  double vmax = 0.0;
  eval(air, mass, health, vmax, out.level, a, b, E);
  const double W = mass * g;
  out.v_max = vmax;
  const double vmd = std::sqrt(2.0 * W / (air.rho * af.wing_area_m2)) * std::pow(af.k_induced / af.cd0, 0.25);
  const double vs = std::sqrt(2.0 * W / (air.rho * af.wing_area_m2 * af.cl_max));
  const double vmp = std::sqrt(2.0 * W / (air.rho * af.wing_area_m2 * std::sqrt(3.0 * af.cd0 / af.k_induced)));
  const double vc = std::max(vmd, vs);
  const double dT = E / vc - (a * vc * vc + b / (vc * vc));
  out.theta = dT > 0 ? std::asin(std::min(1.0, dT / W)) : 0.0;
  const double vy = std::max(vmp, vs);
  out.rate = std::max(0.0, (E - (a * vy * vy * vy + b / vy)) / W);
  const double cruise = p.cruise.policy == CruiseSpeedPolicy::kFixed ? p.cruise.speed_mps : (out.level ? k * vmax : 0.0);
  out.v_turn = std::isnan(tas) ? cruise : std::min(tas, cruise);
  out.sustained = false;
  out.beta = 0.0;
  out.r = kNoTurnRadiusM;
  out.n = 0.0;
  if (out.level && out.v_turn > 0.0) {
    const double v = out.v_turn;
    const double q = 0.5 * air.rho * v * v;
    const double D0 = q * af.wing_area_m2 * af.cd0;
    const double Dt = af.k_induced * W * W / (q * af.wing_area_m2);
    const double n_thrust = std::sqrt(std::max(0.0, (E / v - D0) / Dt));
    const double n = std::min({n_thrust, q * af.wing_area_m2 * af.cl_max / W, af.n_z_structural});
    out.n = n;
    if (n > 1.0 + 1e-9) {
      out.sustained = true;
      out.r = v * v / (g * std::sqrt(n * n - 1.0));
      out.beta = std::min(p.limits.min_segment_m / (2.0 * out.r), p.limits.max_turn_rad);
    }
  }
  const double emax = 1.0 / (2.0 * std::sqrt(af.cd0 * af.k_induced));
  const bool md_ok = vmd >= vs && E >= a * vmd * vmd * vmd + b / vmd;
  const double c = p.engine.sfc_kg_per_j;
  out.range = md_ok && fuel > 0 ? p.propeller.efficiency / (g * c) * emax * std::log(mass / (mass - fuel)) : 0.0;
  out.td = out.range / vmp;
  return out;
}

}  // namespace

TEST(SecondImplementation, AgreesOverAGridOfConditions) {
  int compared = 0;
  for (const char* name : kProfiles) {
    for (CruiseSpeedPolicy policy : {CruiseSpeedPolicy::kFractionOfVmax, CruiseSpeedPolicy::kFixed}) {
      Profile p = load(name);
      p.cruise.policy = policy;
      const double m0 = takeoff_mass_kg(p);
      for (double h : {-500.0, 0.0, 600.0, 1000.0, 2300.0, 4000.0, 6000.0, 12500.0}) {
        for (double dt : {-25.0, 0.0, 30.0}) {
          for (double health : {1.0, 0.75, 0.4}) {
            for (double tas : {kNaN, 25.0, 40.0, 70.0}) {
              for (double mass : {m0, 0.95 * m0}) {
                FlightCondition c = with_health(p, cond(h, dt), health);
                c.tas_mps = tas;
                c.mass_kg = mass;
                const FlightLimits L = run(p, c);
                const Ref R = reference(p, h, dt, mass, L.fuel_kg, health, tas);
                ASSERT_NE(L.status, LimitsStatus::kInvalidInput) << name << " " << h;
                const std::string where = std::string(name) + " h=" + std::to_string(h) + " dT=" + std::to_string(dt) +
                                          " health=" + std::to_string(health) + " tas=" + std::to_string(tas);
                EXPECT_NEAR(L.health_factor, health, 1e-12) << where;
                EXPECT_NEAR(L.theta_max_rad, R.theta, 1e-9) << where;
                EXPECT_NEAR(L.climb_rate_max_mps, R.rate, 1e-9 * (1.0 + R.rate)) << where;
                EXPECT_EQ(L.level_flight, R.level) << where;
                EXPECT_NEAR(L.v_max_mps, R.v_max, 1e-9 * (1.0 + R.v_max)) << where;
                EXPECT_NEAR(L.turn_airspeed_mps, R.v_turn, 1e-9 * (1.0 + R.v_turn)) << where;
                EXPECT_EQ(L.sustained_turn, R.sustained) << where;
                EXPECT_NEAR(L.beta_max_rad, R.beta, 1e-7) << where;
                EXPECT_NEAR(L.r_min_m / R.r, 1.0, 1e-7) << where;
                EXPECT_NEAR(L.n_z_max, R.n, 1e-8) << where;
                EXPECT_NEAR(L.range_m, R.range, 1e-6 * (1.0 + R.range)) << where;
                EXPECT_NEAR(L.endurance_s, R.td, 1e-6 * (1.0 + R.td)) << where;
                ++compared;
              }
            }
          }
        }
      }
    }
  }
  EXPECT_EQ(compared, 4 * 2 * 8 * 3 * 3 * 4 * 2);
}

TEST(Properties, PowerFallsWithAltitudeAndOnAHotDay) {
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    double prev = kInf;
    for (double h = -1000.0; h <= 12000.0; h += 250.0) {
      const FlightLimits L = run(p, cond(h));
      EXPECT_LT(L.available_power_w, prev) << name << " " << h;
      prev = L.available_power_w;
      // Hotter at the same pressure: less power, and less climb.
      const FlightLimits hot = run(p, cond(h, 20.0));
      EXPECT_LT(hot.available_power_w, L.available_power_w) << name << " " << h;
      EXPECT_LT(hot.theta_max_rad, L.theta_max_rad + 1e-15) << name << " " << h;
      EXPECT_LE(hot.climb_rate_max_mps, L.climb_rate_max_mps) << name << " " << h;
    }
  }
}

TEST(Properties, PrintedLawRaisesClimbOnAHotDay) {
  // The printed (8) predicts more power in hotter (thinner) air at 0 m: the
  // reason it is not the default.
  Profile p = load("uav1.toml");
  p.model.lapse = LapseLaw::kPrinted;
  const FlightLimits std_day = run(p, cond(0.0));
  const FlightLimits hot = run(p, cond(0.0, 20.0));
  EXPECT_GT(hot.available_power_w, std_day.available_power_w);
  EXPECT_NEAR(hot.available_power_w / std_day.available_power_w, 1.0379, 1e-4);  // docs/performance-model.md A.2: +3.8 %
  EXPECT_GT(hot.theta_max_rad, std_day.theta_max_rad);
}

TEST(Properties, HeavierMeansSmallerClimbAngleAndRate) {
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    const double dry = dry_mass_kg(p);
    double prev_theta = kInf;
    double prev_rate = kInf;
    // From the dry mass up (lighter than that the model climbs vertically:
    // T_a = eta P / v has no static-thrust limit, docs/performance-model.md assumption A4).
    for (double m = dry; m <= 1.4 * takeoff_mass_kg(p); m += 0.02 * dry) {
      FlightCondition c = cond(1000.0);
      c.mass_kg = m;
      const FlightLimits L = run(p, c);
      ASSERT_NE(L.status, LimitsStatus::kInvalidInput) << m;
      EXPECT_LT(L.theta_max_rad, prev_theta) << name << " " << m;
      EXPECT_LT(L.climb_rate_max_mps, prev_rate) << name << " " << m;
      prev_theta = L.theta_max_rad;
      prev_rate = L.climb_rate_max_mps;
    }
  }
}

TEST(Properties, HealthFactorScalesPowerAndEveryBand) {
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    const FlightLimits nominal = run(p, cond(1500.0, 10.0));
    EXPECT_DOUBLE_EQ(nominal.health_factor, 1.0);
    for (double health : {1.2, 0.9, 0.7, 0.3}) {
      const FlightCondition c = with_health(p, cond(1500.0, 10.0), health);
      const FlightLimits L = run(p, c);
      EXPECT_NEAR(L.health_factor, health, 1e-12);
      EXPECT_DOUBLE_EQ(L.model_power_w, nominal.model_power_w);
      EXPECT_NEAR(L.available_power_w, health * nominal.model_power_w, 1e-9 * nominal.model_power_w);
      ASSERT_EQ(L.band_count, nominal.band_count);
      for (std::uint8_t i = 0; i < L.band_count; ++i) {
        // Weaker engine, lower limits in every band (and stronger, higher).
        if (health < 1.0) {
          EXPECT_LT(L.bands[i].theta_max_rad, nominal.bands[i].theta_max_rad) << name << " band " << int(i);
          EXPECT_LT(L.bands[i].climb_rate_max_mps, nominal.bands[i].climb_rate_max_mps + 1e-15);
        } else {
          EXPECT_GT(L.bands[i].theta_max_rad, nominal.bands[i].theta_max_rad);
        }
        // Each band equals the worse of its edges computed as single points with
        // the same dT and health (band semantics, independent of the band code).
        const double lo_h = L.bands[i].altitude_m;
        const double hi_h = lo_h + L.band_step_m;
        const FlightLimits lo = run(p, with_exact_health(p, cond(lo_h, 10.0), L.health_factor));
        const FlightLimits hi = run(p, with_exact_health(p, cond(hi_h, 10.0), L.health_factor));
        EXPECT_DOUBLE_EQ(L.bands[i].theta_max_rad, std::min(lo.theta_max_rad, hi.theta_max_rad));
        EXPECT_DOUBLE_EQ(L.bands[i].climb_rate_max_mps, std::min(lo.climb_rate_max_mps, hi.climb_rate_max_mps));
        EXPECT_NEAR(L.bands[i].beta_max_rad, std::min(lo.beta_max_rad, hi.beta_max_rad), 1e-12);
        EXPECT_EQ(L.bands[i].sustained_turn, lo.sustained_turn && hi.sustained_turn);
      }
    }
  }
}

TEST(Properties, BandValueHoldsOverTheWholeBand) {
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    for (double dt : {-20.0, 0.0, 20.0}) {
      for (double health : {1.0, 0.7}) {
        const FlightLimits L = run(p, with_health(p, cond(800.0, dt), health));
        for (std::uint8_t i = 0; i < L.band_count; ++i) {
          for (int s = 0; s <= 10; ++s) {
            const double h = L.bands[i].altitude_m + L.band_step_m * s / 10.0;
            const FlightLimits at = run(p, with_exact_health(p, cond(h, dt), L.health_factor));
            EXPECT_LE(L.bands[i].theta_max_rad, at.theta_max_rad + 1e-15) << name << " " << h;
            EXPECT_LE(L.bands[i].beta_max_rad, at.beta_max_rad + 1e-12) << name << " " << h;
            EXPECT_LE(L.bands[i].climb_rate_max_mps, at.climb_rate_max_mps + 1e-15) << name << " " << h;
            EXPECT_GE(L.bands[i].r_min_m, at.r_min_m - 1e-9) << name << " " << h;
          }
        }
      }
    }
  }
}

TEST(Properties, BandLayoutFollowsTheProfile) {
  const Profile p = load("uav1.toml");
  const FlightLimits L = run(p, cond(1000.0));
  ASSERT_EQ(L.band_count, 17);
  EXPECT_DOUBLE_EQ(L.band_base_m, 0.0);
  EXPECT_DOUBLE_EQ(L.band_step_m, 250.0);
  for (std::uint8_t i = 0; i < L.band_count; ++i) {
    EXPECT_DOUBLE_EQ(L.bands[i].altitude_m, 250.0 * i);
  }
  // Limits fall monotonically with altitude in the shipped profiles.
  for (std::uint8_t i = 1; i < L.band_count; ++i) {
    EXPECT_LT(L.bands[i].theta_max_rad, L.bands[i - 1].theta_max_rad);
    EXPECT_LT(L.bands[i].beta_max_rad, L.bands[i - 1].beta_max_rad);
    EXPECT_GT(L.bands[i].r_min_m, L.bands[i - 1].r_min_m);
  }
  // Unused capacity is zeroed, not stale.
  for (std::size_t i = L.band_count; i < kMaxAltitudeBands; ++i) {
    EXPECT_EQ(L.bands[i].theta_max_rad, 0.0);
    EXPECT_FALSE(L.bands[i].sustained_turn);
  }
}

TEST(Properties, FractionOfVmaxPolicyIsSmooth) {
  // The default policy: beta_max varies smoothly, never "no turn" with a working engine.
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    const FlightLimits design = run(p, cond(p.design.altitude_m));
    double prev = kInf;
    for (double h = 0.0; h <= 4000.0; h += 100.0) {
      const FlightLimits L = run(p, cond(h));
      ASSERT_EQ(L.status, LimitsStatus::kOk) << name << " " << h;
      EXPECT_LT(L.beta_max_rad, prev) << name << " " << h;
      EXPECT_LT(L.turn_airspeed_mps, L.v_max_mps);
      prev = L.beta_max_rad;
    }
    for (double dt : {-30.0, 30.0}) {
      const FlightLimits L = run(p, cond(1000.0, dt));
      EXPECT_EQ(L.status, LimitsStatus::kOk);
      EXPECT_NEAR(L.beta_max_rad * kDeg, design.beta_max_rad * kDeg, 8.0) << name << " dT " << dt;
    }
    const FlightLimits loss = run(p, with_health(p, cond(1000.0), 0.7));
    EXPECT_EQ(loss.status, LimitsStatus::kOk);
    EXPECT_NEAR(loss.beta_max_rad * kDeg, design.beta_max_rad * kDeg, 1.0) << name;
    EXPECT_LT(loss.theta_max_rad, 0.7 * design.theta_max_rad);
  }
}

TEST(Properties, LiveAirspeedIsCappedAtThePolicyCruiseSpeed) {
  const Profile p = load("uav1.toml");
  const FlightLimits none = run(p, cond(1000.0));
  FlightCondition c = cond(1000.0);
  c.tas_mps = none.v_max_mps + 5.0;  // transient above top speed: still a sustained turn
  const FlightLimits fast = run(p, c);
  EXPECT_EQ(fast.status, LimitsStatus::kOk);
  EXPECT_DOUBLE_EQ(fast.turn_airspeed_mps, none.cruise_speed_mps);
  EXPECT_DOUBLE_EQ(fast.beta_max_rad, none.beta_max_rad);
  c.tas_mps = 35.0;  // slower than cruise: evaluated at the live speed, tighter turn
  const FlightLimits slow = run(p, c);
  EXPECT_DOUBLE_EQ(slow.turn_airspeed_mps, 35.0);
  EXPECT_GT(slow.beta_max_rad, none.beta_max_rad);
  EXPECT_LT(slow.r_min_m, none.r_min_m);
  // The live airspeed does not change the bands (they use the policy speed).
  for (std::uint8_t i = 0; i < none.band_count; ++i) {
    EXPECT_DOUBLE_EQ(slow.bands[i].beta_max_rad, none.bands[i].beta_max_rad);
  }
}

TEST(Properties, LoadFactorCapsLiftAndStructure) {
  Profile p = load("uav1.toml");
  for (double v = 16.5; v <= 50.0; v += 0.5) {
    FlightCondition c = cond(1000.0);
    c.tas_mps = v;
    const FlightLimits L = run(p, c);
    const double n_lift = 0.5 * L.density_kg_m3 * v * v * p.airframe.wing_area_m2 * p.airframe.cl_max /
                          (L.mass_kg * isa::kGravityMps2);
    EXPECT_LE(L.n_z_max, n_lift * (1 + 1e-12)) << v;
    EXPECT_LE(L.n_z_max, p.airframe.n_z_structural) << v;
    if (L.n_z_limit == TurnLimit::kLift) {
      EXPECT_NEAR(L.n_z_max, n_lift, 1e-9);
    }
  }
  // Just above stall the lift cap binds; with a low structural limit the structure does.
  FlightCondition c = cond(1000.0);
  c.tas_mps = 17.0;
  EXPECT_EQ(run(p, c).n_z_limit, TurnLimit::kLift);
  p.airframe.n_z_structural = 1.5;
  c.tas_mps = 30.0;
  const FlightLimits s = run(p, c);
  EXPECT_EQ(s.n_z_limit, TurnLimit::kStructure);
  EXPECT_DOUBLE_EQ(s.n_z_max, 1.5);
  EXPECT_NEAR(s.r_min_m, 30.0 * 30.0 / (isa::kGravityMps2 * std::sqrt(1.5 * 1.5 - 1.0)), 1e-9);
  // Below the stall speed no load factor above 1: no sustained turn, not NaN.
  c.tas_mps = 10.0;
  const FlightLimits stall = run(p, c);
  EXPECT_EQ(stall.status, LimitsStatus::kNoSustainedTurn);
  EXPECT_TRUE(all_limits_finite(stall));
}

TEST(Properties, NoSustainedTurnIsAStatusNotNaN) {
  Profile p = load("uav2.toml");
  p.cruise.policy = CruiseSpeedPolicy::kFixed;
  const FlightLimits L = run(p, cond(3000.0));
  EXPECT_EQ(L.status, LimitsStatus::kNoSustainedTurn);
  EXPECT_FALSE(L.sustained_turn);
  EXPECT_EQ(L.beta_max_rad, 0.0);
  EXPECT_EQ(L.r_min_m, kNoTurnRadiusM);
  EXPECT_EQ(L.n_z_limit, TurnLimit::kNone);
  EXPECT_TRUE(L.climb_possible);
  EXPECT_TRUE(all_limits_finite(L));
}

TEST(Properties, DeadEngineGivesNoClimbAndNoTurn) {
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    FlightCondition c = cond(2000.0);
    c.measured_power_w = 0.0;
    const FlightLimits L = run(p, c);
    EXPECT_EQ(L.status, LimitsStatus::kNoClimb) << name;
    EXPECT_TRUE(L.health_clamped);
    EXPECT_DOUBLE_EQ(L.health_factor, kMinHealthFactor);
    EXPECT_FALSE(L.level_flight);
    EXPECT_FALSE(L.climb_possible);
    EXPECT_FALSE(L.sustained_turn);
    EXPECT_EQ(L.theta_max_rad, 0.0);
    EXPECT_EQ(L.climb_rate_max_mps, 0.0);
    EXPECT_EQ(L.beta_max_rad, 0.0);
    EXPECT_EQ(L.range_m, 0.0);
    EXPECT_EQ(L.v_max_mps, 0.0);
    EXPECT_TRUE(all_limits_finite(L)) << name;
    for (std::uint8_t i = 0; i < L.band_count; ++i) {
      EXPECT_FALSE(L.bands[i].sustained_turn);
      EXPECT_EQ(L.bands[i].theta_max_rad, 0.0);
    }
  }
}

TEST(Properties, PressureAndAltitudeInputsAgree) {
  const Profile p = load("uav1.toml");
  for (double h : {-800.0, 0.0, 1234.5, 4000.0, 11500.0}) {
    FlightCondition by_p = FlightCondition::unknown();
    by_p.static_pressure_pa = isa_pressure_pa(h);
    by_p.oat_k = isa_temperature_k(h) + 7.0;
    const FlightLimits a = run(p, by_p);
    const FlightLimits b = run(p, cond(h, 7.0));
    EXPECT_NEAR(a.pressure_altitude_m, h, 1e-6);
    EXPECT_NEAR(a.isa_offset_k, 7.0, 1e-9);
    EXPECT_NEAR(a.theta_max_rad, b.theta_max_rad, 1e-12);
    EXPECT_NEAR(a.beta_max_rad, b.beta_max_rad, 1e-9);
  }
}

TEST(Properties, RemainingRangeFromMassAndFuel) {
  const Profile p = load("uav1.toml");
  const double dry = dry_mass_kg(p);
  double prev = kInf;
  for (double fuel = fuel_capacity_kg(p); fuel >= 0.0; fuel -= 0.25) {
    FlightCondition c = cond(1000.0);
    c.fuel_kg = fuel;
    const FlightLimits L = run(p, c);
    EXPECT_NEAR(L.mass_kg, dry + fuel, 1e-12);
    // Breguet: R = eta / (g c) E_max ln(m / (m - fuel)).
    const double emax = 1.0 / (2.0 * std::sqrt(p.airframe.cd0 * p.airframe.k_induced));
    EXPECT_NEAR(L.range_m, p.propeller.efficiency / (isa::kGravityMps2 * p.engine.sfc_kg_per_j) * emax *
                               std::log((dry + fuel) / dry),
                1e-6);
    EXPECT_LT(L.range_m, prev);
    prev = L.range_m;
  }
  FlightCondition empty = cond(1000.0);
  empty.fuel_kg = 0.0;
  EXPECT_EQ(run(p, empty).range_m, 0.0);
  EXPECT_EQ(run(p, empty).endurance_breguet_s, 0.0);
  // Mass only: the fuel is what the mass holds above the dry mass (capped at the tank).
  FlightCondition m = cond(1000.0);
  m.mass_kg = dry + 2.0;
  EXPECT_NEAR(run(p, m).fuel_kg, 2.0, 1e-12);
  m.mass_kg = takeoff_mass_kg(p) + 10.0;  // extra payload
  EXPECT_NEAR(run(p, m).fuel_kg, fuel_capacity_kg(p), 1e-12);
  // Nothing known: full tank at take-off mass.
  const FlightLimits full = run(p, cond(1000.0));
  EXPECT_DOUBLE_EQ(full.mass_kg, takeoff_mass_kg(p));
  EXPECT_DOUBLE_EQ(full.fuel_kg, fuel_capacity_kg(p));
}

namespace {
// One bad-value case: what it is, how it spoils a good T, the status it must give.
template <typename T, typename Status>
struct BadCase {
  const char* what;
  std::function<void(T&)> set;
  Status want;
};
using BadInput = BadCase<FlightCondition, InputFault>;
using BadProfile = BadCase<Profile, ProfileStatus>;
}  // namespace

TEST(Validation, EveryBadInputHasANamedStatus) {
  const Profile p = load("uav1.toml");
  const double model_w = run(p, cond(1000.0)).model_power_w;
  const std::vector<BadInput> cases = {
      {"no altitude source", [](FlightCondition& c) { c.altitude_m = kNaN; }, InputFault::kNoAltitudeSource},
      {"pressure negative", [](FlightCondition& c) { c.static_pressure_pa = -1.0; }, InputFault::kStaticPressure},
      {"pressure zero", [](FlightCondition& c) { c.static_pressure_pa = 0.0; }, InputFault::kStaticPressure},
      {"pressure inf", [](FlightCondition& c) { c.static_pressure_pa = kInf; }, InputFault::kStaticPressure},
      {"pressure too high", [](FlightCondition& c) { c.static_pressure_pa = 2e5; }, InputFault::kStaticPressure},
      {"altitude too low", [](FlightCondition& c) { c.altitude_m = -5000.0; }, InputFault::kAltitude},
      {"altitude too high", [](FlightCondition& c) { c.altitude_m = 30000.0; }, InputFault::kAltitude},
      {"altitude -inf", [](FlightCondition& c) { c.altitude_m = -kInf; }, InputFault::kAltitude},
      {"oat negative", [](FlightCondition& c) { c.oat_k = -5.0; }, InputFault::kOat},
      {"oat in Celsius by mistake", [](FlightCondition& c) { c.oat_k = 15.0; }, InputFault::kOat},
      {"oat too hot", [](FlightCondition& c) { c.oat_k = 400.0; }, InputFault::kOat},
      {"oat 70 K off ISA", [](FlightCondition& c) { c.oat_k = 281.65 - 70.0; }, InputFault::kOat},
      {"oat inf", [](FlightCondition& c) { c.oat_k = kInf; }, InputFault::kOat},
      {"isa offset too large", [](FlightCondition& c) { c.isa_offset_k = 100.0; }, InputFault::kIsaOffset},
      {"isa offset -inf", [](FlightCondition& c) { c.isa_offset_k = -kInf; }, InputFault::kIsaOffset},
      {"tas negative", [](FlightCondition& c) { c.tas_mps = -1.0; }, InputFault::kAirspeed},
      {"tas too high", [](FlightCondition& c) { c.tas_mps = 500.0; }, InputFault::kAirspeed},
      {"tas inf", [](FlightCondition& c) { c.tas_mps = kInf; }, InputFault::kAirspeed},
      {"mass negative", [](FlightCondition& c) { c.mass_kg = -1.0; }, InputFault::kMass},
      {"mass zero", [](FlightCondition& c) { c.mass_kg = 0.0; }, InputFault::kMass},
      {"mass huge", [](FlightCondition& c) { c.mass_kg = 1e6; }, InputFault::kMass},
      {"mass inf", [](FlightCondition& c) { c.mass_kg = kInf; }, InputFault::kMass},
      {"fuel negative", [](FlightCondition& c) { c.fuel_kg = -0.1; }, InputFault::kFuel},
      {"fuel huge", [](FlightCondition& c) { c.fuel_kg = 1000.0; }, InputFault::kFuel},
      {"fuel inf", [](FlightCondition& c) { c.fuel_kg = kInf; }, InputFault::kFuel},
      {"fuel is most of the mass",
       [](FlightCondition& c) {
         c.mass_kg = 60.0;
         c.fuel_kg = 5.0;
       },
       InputFault::kFuel},
      {"power negative", [](FlightCondition& c) { c.measured_power_w = -1.0; }, InputFault::kMeasuredPower},
      {"power inf", [](FlightCondition& c) { c.measured_power_w = kInf; }, InputFault::kMeasuredPower},
      {"power 1.5x model", [model_w](FlightCondition& c) { c.measured_power_w = 1.5 * model_w; },
       InputFault::kMeasuredPower},
  };
  for (const BadInput& b : cases) {
    FlightCondition c = cond(1000.0);
    b.set(c);
    FlightLimits L{};
    EXPECT_EQ(compute_limits(p, c, L), LimitsStatus::kInvalidInput) << b.what;
    EXPECT_EQ(L.status, LimitsStatus::kInvalidInput) << b.what;
    EXPECT_EQ(L.input_fault, b.want) << b.what << ": " << to_string(L.input_fault);
    // Safe content: the conservative fallback values, all finite.
    EXPECT_TRUE(L.is_fallback) << b.what;
    EXPECT_DOUBLE_EQ(L.theta_max_rad, p.fallback.max_climb_rad) << b.what;
    EXPECT_DOUBLE_EQ(L.beta_max_rad, p.fallback.max_turn_rad) << b.what;
    EXPECT_EQ(L.band_count, p.bands.count);
    EXPECT_TRUE(all_limits_finite(L)) << b.what;
  }
}

TEST(Validation, UnusedAlternativesAreIgnored) {
  const Profile p = load("uav1.toml");
  FlightCondition c = FlightCondition::unknown();
  c.static_pressure_pa = isa_pressure_pa(1000.0);
  c.altitude_m = -1e9;     // ignored: pressure preferred
  c.oat_k = 281.65;
  c.isa_offset_k = kInf;   // ignored: OAT preferred
  const FlightLimits L = run(p, c);
  EXPECT_EQ(L.status, LimitsStatus::kOk);
  EXPECT_NEAR(L.pressure_altitude_m, 1000.0, 1e-6);
  // Boundaries are inclusive.
  for (const FlightCondition& e : {cond(kMaxPressureAltitudeM, -35.0), cond(kMinPressureAltitudeM, 45.0),
                                   cond(5000.0, kMaxAbsIsaOffsetK), cond(5000.0, -kMaxAbsIsaOffsetK)}) {
    EXPECT_NE(run(p, e).status, LimitsStatus::kInvalidInput) << e.altitude_m << " " << e.isa_offset_k;
  }
}

TEST(Validation, EveryBadProfileFieldHasANamedStatus) {
  const std::vector<BadProfile> cases = {
      {"airframe mass", [](Profile& p) { p.airframe.mass_kg = 0.0; }, ProfileStatus::kBadAirframeMass},
      {"wing area NaN", [](Profile& p) { p.airframe.wing_area_m2 = kNaN; }, ProfileStatus::kBadWingArea},
      {"cd0", [](Profile& p) { p.airframe.cd0 = 0.0; }, ProfileStatus::kBadCd0},
      {"k", [](Profile& p) { p.airframe.k_induced = -0.1; }, ProfileStatus::kBadInducedDrag},
      {"cl_max", [](Profile& p) { p.airframe.cl_max = 9.0; }, ProfileStatus::kBadClMax},
      {"n_z", [](Profile& p) { p.airframe.n_z_structural = 1.0; }, ProfileStatus::kBadStructuralLimit},
      {"power", [](Profile& p) { p.engine.power_sl_w = kInf; }, ProfileStatus::kBadEnginePower},
      {"engine mass", [](Profile& p) { p.engine.mass_kg = -3.0; }, ProfileStatus::kBadEngineMass},
      {"sfc", [](Profile& p) { p.engine.sfc_kg_per_j = 0.394; }, ProfileStatus::kBadSfc},  // unit slip: not per J
      {"eta", [](Profile& p) { p.propeller.efficiency = 1.2; }, ProfileStatus::kBadPropellerEfficiency},
      {"fuel", [](Profile& p) { p.fuel.fraction = 1.0; }, ProfileStatus::kBadFuelFraction},
      {"cruise speed", [](Profile& p) { p.cruise.speed_mps = 0.0; }, ProfileStatus::kBadCruiseSpeed},
      {"cruise policy", [](Profile& p) { p.cruise.policy = static_cast<CruiseSpeedPolicy>(7); },
       ProfileStatus::kBadCruisePolicy},
      {"climb policy", [](Profile& p) { p.climb.policy = static_cast<ClimbSpeedPolicy>(9); },
       ProfileStatus::kBadClimbPolicy},
      {"climb speed",
       [](Profile& p) {
         p.climb.policy = ClimbSpeedPolicy::kFixed;
         p.climb.speed_mps = -1.0;
       },
       ProfileStatus::kBadClimbSpeed},
      {"design altitude", [](Profile& p) { p.design.altitude_m = 50000.0; }, ProfileStatus::kBadDesignAltitude},
      {"design offset", [](Profile& p) { p.design.isa_offset_k = 90.0; }, ProfileStatus::kBadDesignIsaOffset},
      {"l_min", [](Profile& p) { p.limits.min_segment_m = 0.0; }, ProfileStatus::kBadMinSegment},
      {"max turn", [](Profile& p) { p.limits.max_turn_rad = 4.0; }, ProfileStatus::kBadMaxTurn},
      {"band count 0", [](Profile& p) { p.bands.count = 0; }, ProfileStatus::kBadBandLayout},
      {"band count 33", [](Profile& p) { p.bands.count = 33; }, ProfileStatus::kBadBandLayout},
      {"band step", [](Profile& p) { p.bands.step_m = 0.0; }, ProfileStatus::kBadBandLayout},
      {"band top", [](Profile& p) { p.bands.step_m = 1500.0; }, ProfileStatus::kBadBandLayout},
      {"fallback turn above max",
       [](Profile& p) { p.fallback.max_turn_rad = p.limits.max_turn_rad + 0.1; }, ProfileStatus::kBadFallback},
      {"fallback climb NaN", [](Profile& p) { p.fallback.max_climb_rad = kNaN; }, ProfileStatus::kBadFallback},
      {"lapse", [](Profile& p) { p.model.lapse = static_cast<LapseLaw>(5); }, ProfileStatus::kBadLapseLaw},
      {"no level flight", [](Profile& p) { p.engine.power_sl_w = 1000.0; }, ProfileStatus::kDesignNotFlyable},
      {"cruise above v_max", [](Profile& p) { p.cruise.speed_mps = 60.0; }, ProfileStatus::kCruiseAboveVmax},
  };
  for (const BadProfile& b : cases) {
    Profile p = load("uav1.toml");
    b.set(p);
    EXPECT_EQ(validate_profile(p), b.want) << b.what;
    FlightLimits L{};
    EXPECT_EQ(compute_limits(p, cond(1000.0), L), LimitsStatus::kInvalidProfile) << b.what;
    EXPECT_EQ(L.theta_max_rad, 0.0);
    EXPECT_EQ(L.beta_max_rad, 0.0);
    EXPECT_EQ(L.range_m, 0.0);
    EXPECT_EQ(L.band_count, 0);
    EXPECT_TRUE(all_limits_finite(L)) << b.what;
  }
  // The fixed policy may cruise above v_max at the design point (the seed's reading).
  Profile fixed = load("uav1.toml");
  fixed.cruise.policy = CruiseSpeedPolicy::kFixed;
  fixed.cruise.speed_mps = 60.0;
  EXPECT_EQ(validate_profile(fixed), ProfileStatus::kOk);
  EXPECT_EQ(run(fixed, cond(1000.0)).status, LimitsStatus::kNoSustainedTurn);
}

TEST(Fallback, ConservativeTableFromTheProfile) {
  for (const char* name : kProfiles) {
    const Profile p = load(name);
    FlightLimits L{};
    make_fallback_limits(p, L);
    EXPECT_EQ(L.status, LimitsStatus::kFallback);
    EXPECT_TRUE(L.is_fallback);
    EXPECT_DOUBLE_EQ(L.theta_max_rad, p.fallback.max_climb_rad);
    EXPECT_DOUBLE_EQ(L.beta_max_rad, p.fallback.max_turn_rad);
    EXPECT_DOUBLE_EQ(L.r_min_m, p.limits.min_segment_m / (2.0 * p.fallback.max_turn_rad));  // (23)-(24)
    EXPECT_DOUBLE_EQ(L.climb_rate_max_mps, p.fallback.climb_rate_mps);
    EXPECT_DOUBLE_EQ(L.range_m, p.fallback.range_m);
    EXPECT_DOUBLE_EQ(L.min_segment_m, p.limits.min_segment_m);
    EXPECT_TRUE(all_limits_finite(L));
    EXPECT_TRUE(std::isnan(L.pressure_altitude_m));  // not available
    ASSERT_EQ(L.band_count, p.bands.count);
    // Conservative: no more than the model allows anywhere in the band table
    // at 70 % power on an ISA+30 day.
    const FlightLimits worst = run(p, with_health(p, cond(1000.0, 30.0), 0.7));
    for (std::uint8_t i = 0; i < L.band_count; ++i) {
      EXPECT_DOUBLE_EQ(L.bands[i].theta_max_rad, p.fallback.max_climb_rad);
      EXPECT_LE(L.bands[i].theta_max_rad, worst.bands[i].theta_max_rad) << name << " band " << int(i);
      EXPECT_LE(L.bands[i].beta_max_rad, worst.bands[i].beta_max_rad) << name << " band " << int(i);
      EXPECT_LE(L.bands[i].climb_rate_max_mps, worst.bands[i].climb_rate_max_mps) << name << " band " << int(i);
    }
    EXPECT_LE(L.range_m, worst.range_m);
    EXPECT_LE(L.endurance_s, worst.endurance_breguet_s);
  }
  Profile bad = load("uav1.toml");
  bad.airframe.cd0 = kNaN;
  FlightLimits L{};
  make_fallback_limits(bad, L);
  EXPECT_EQ(L.status, LimitsStatus::kInvalidProfile);
  EXPECT_TRUE(all_limits_finite(L));
}

TEST(Cost, WorkIsBoundedByTheDocumentedConstants) {
  Profile p = load("uav1.toml");
  const FlightLimits L = run(p, cond(1000.0));
  EXPECT_EQ(L.work.point_evaluations, 3U + p.bands.count);
  EXPECT_LE(L.work.root_iterations, (3U + p.bands.count + 1U) * kRootBisectionIterations);
  // The largest table the capacity allows.
  p.bands.count = static_cast<std::uint8_t>(kMaxAltitudeBands);
  p.bands.step_m = 150.0;
  ASSERT_EQ(validate_profile(p), ProfileStatus::kOk);
  FlightCondition worst = cond(0.0);
  worst.tas_mps = 20.0;
  const FlightLimits W = run(p, worst);
  EXPECT_EQ(W.band_count, kMaxAltitudeBands);
  EXPECT_EQ(W.work.point_evaluations, kMaxPointEvaluations);
  EXPECT_LE(W.work.root_iterations, kMaxRootIterations);
  // Fixed policy: no v_max bisection per band.
  p.cruise.policy = CruiseSpeedPolicy::kFixed;
  EXPECT_LE(run(p, worst).work.root_iterations, 3U * kRootBisectionIterations);
}

TEST(Determinism, EveryFieldIsWrittenWhateverOutHeldBefore) {
  // compute_limits must not depend on (or leave) stale content in `out`: a
  // garbage-filled output gives bit-identical results to a zeroed one, for a
  // normal, an invalid-input and an invalid-profile call.
  const Profile p = load("uav2.toml");
  Profile bad = p;
  bad.airframe.cl_max = 0.0;
  FlightCondition ok = cond(1777.0, 12.5);
  ok.tas_mps = 41.0;
  ok.measured_power_w = 20000.0;
  FlightCondition invalid = ok;
  invalid.oat_k = -3.0;
  const auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  for (int k = 0; k < 3; ++k) {
    const Profile& prof = k == 2 ? bad : p;
    const FlightCondition& c = k == 1 ? invalid : ok;
    FlightLimits clean{};
    FlightLimits dirty;
    std::memset(static_cast<void*>(&dirty), 0xA5, sizeof dirty);
    compute_limits(prof, c, clean);
    compute_limits(prof, c, dirty);
    EXPECT_EQ(clean.status, dirty.status);
    EXPECT_EQ(clean.input_fault, dirty.input_fault);
    EXPECT_EQ(clean.is_fallback, dirty.is_fallback);
    const double* fc = &clean.pressure_altitude_m;
    const double* fd = &dirty.pressure_altitude_m;
    for (const auto& [a, b] : {std::pair{clean.theta_max_rad, dirty.theta_max_rad},
                               std::pair{clean.theta_best_rad, dirty.theta_best_rad},
                               std::pair{clean.beta_max_rad, dirty.beta_max_rad},
                               std::pair{clean.r_min_m, dirty.r_min_m},
                               std::pair{clean.n_z_max, dirty.n_z_max},
                               std::pair{clean.range_m, dirty.range_m},
                               std::pair{clean.endurance_breguet_s, dirty.endurance_breguet_s},
                               std::pair{clean.v_max_mps, dirty.v_max_mps},
                               std::pair{clean.available_power_w, dirty.available_power_w},
                               std::pair{clean.band_step_m, dirty.band_step_m}}) {
      EXPECT_TRUE(same(a, b)) << k << ": " << a << " vs " << b;
    }
    EXPECT_TRUE(same(*fc, *fd) || (std::isnan(*fc) && std::isnan(*fd))) << k;
    EXPECT_EQ(clean.band_count, dirty.band_count);
    EXPECT_EQ(clean.sustained_turn, dirty.sustained_turn);
    EXPECT_EQ(clean.work.point_evaluations, dirty.work.point_evaluations);
    for (std::size_t i = 0; i < kMaxAltitudeBands; ++i) {
      EXPECT_TRUE(same(clean.bands[i].theta_max_rad, dirty.bands[i].theta_max_rad)) << k << " band " << i;
      EXPECT_TRUE(same(clean.bands[i].beta_max_rad, dirty.bands[i].beta_max_rad)) << k << " band " << i;
      EXPECT_TRUE(same(clean.bands[i].r_min_m, dirty.bands[i].r_min_m)) << k << " band " << i;
      EXPECT_EQ(clean.bands[i].sustained_turn, dirty.bands[i].sustained_turn) << k << " band " << i;
    }
  }
}
