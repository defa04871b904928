// Seed formulas (3)-(33) in SI (docs/performance-model.md section 3), corrected lapse (8),
// health calibration, band table. Every loop is bounded by a constant from
// config.hpp; nothing allocates.
#include "perf_model/performance_model.hpp"
#include "perf_model/glide_performance.hpp"

#include <cmath>
#include <limits>

#include "model_core.hpp"
#include "detmath/detmath.hpp"

namespace perf_model {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kG = isa::kGravityMps2;

constexpr bool is_nan(double x) noexcept { return x != x; }
constexpr bool in(double x, double lo, double hi) noexcept { return x >= lo && x <= hi; }
constexpr double min2(double a, double b) noexcept { return a < b ? a : b; }
constexpr double max2(double a, double b) noexcept { return a > b ? a : b; }

// asin of an excess-thrust ratio: 0 for no excess, 90 deg at most.
double climb_angle(double ratio) noexcept { return ratio <= 0.0 ? 0.0 : detmath::asin(min2(ratio, 1.0)); }

// Speed at lift coefficient cl in level flight: sqrt(2 W / (rho S C_L)).
double speed_at_cl(const model_core::Aircraft& ac, const model_core::Point& pt, double cl) noexcept {
  return std::sqrt(2.0 * pt.weight_n / (pt.density_kg_m3 * ac.wing_area_m2 * cl));
}

// Power required in level flight, D(v) v (formula (7) with eta on the other side).
double power_required(const model_core::Polar& pol, double v) noexcept { return pol.a * v * v * v + pol.b / v; }

model_core::Point make_point(const model_core::Aircraft& ac, double density, double mass_kg, double shaft_power_w) noexcept {
  return model_core::Point{density, mass_kg * kG, ac.eta * shaft_power_w};
}

double shaft_power(const Profile& p, LapseLaw law, const AirState& air) noexcept {
  return p.engine.power_sl_w * max2(0.0, power_lapse_ratio(law, air.static_pressure_pa, air.temperature_k));
}

double model_shaft_power(const Profile& p, const AirState& air) noexcept { return shaft_power(p, p.model.lapse, air); }

void set_empty_bands(FlightLimits& out) noexcept {
  for (BandLimits& b : out.bands) {
    b = BandLimits{0.0, 0.0, 0.0, kNoTurnRadiusM, 0.0, false};
  }
}

// Most restrictive value: no climb, no turn, no range. Used for an invalid profile.
// Starts from FlightLimits{} (every member zero or false, work counters 0)
// and sets only what differs from it, so a member added later is reset too.
void make_grounded(FlightLimits& out) noexcept {
  out = FlightLimits{};
  out.status = LimitsStatus::kInvalidProfile;
  // The condition is unknown, not zero.
  out.pressure_altitude_m = kNaN;
  out.static_pressure_pa = kNaN;
  out.oat_k = kNaN;
  out.isa_offset_k = kNaN;
  out.density_kg_m3 = kNaN;
  out.mass_kg = kNaN;
  out.fuel_kg = kNaN;
  out.health_factor = 1.0;  // no measurement: the model's power
  out.r_min_m = kNoTurnRadiusM;
  set_empty_bands(out);
}

// Fallback values; the profile must have passed validate_fields().
void fill_fallback(const Profile& p, FlightLimits& out) noexcept {
  make_grounded(out);
  out.status = LimitsStatus::kFallback;
  out.is_fallback = true;
  const FallbackData& fb = p.fallback;
  const double l_min = p.limits.min_segment_m;
  const bool turn = fb.max_turn_rad > 0.0;
  // (23)-(24): beta = l_min / (2 r)  =>  r = l_min / (2 beta).
  const double r = turn ? min2(l_min / (2.0 * fb.max_turn_rad), kNoTurnRadiusM) : kNoTurnRadiusM;
  out.turn_airspeed_mps = p.cruise.speed_mps;
  out.cruise_speed_mps = p.cruise.speed_mps;
  out.climb_speed_mps = kNaN;
  out.model_power_w = kNaN;
  out.health_factor = kNaN;
  out.available_power_w = kNaN;
  out.theta_max_rad = fb.max_climb_rad;
  out.theta_max_exact_rad = fb.max_climb_rad;
  out.theta_best_rad = fb.max_climb_rad;
  out.theta_best_speed_mps = kNaN;
  out.climb_rate_max_mps = fb.climb_rate_mps;
  out.climb_possible = fb.max_climb_rad > 0.0 && fb.climb_rate_mps > 0.0;
  // Load factor of that radius at the cruise speed (16): n = sqrt(1 + (v^2 / (g r))^2).
  const double v2_gr = turn ? p.cruise.speed_mps * p.cruise.speed_mps / (kG * r) : 0.0;
  out.n_z_max = std::sqrt(1.0 + v2_gr * v2_gr);
  out.n_z_limit = TurnLimit::kTable;
  out.r_min_m = r;
  out.beta_max_rad = fb.max_turn_rad;
  out.sustained_turn = turn;
  out.min_segment_m = l_min;
  out.range_m = fb.range_m;
  out.endurance_s = fb.endurance_s;
  out.endurance_breguet_s = fb.endurance_s;
  out.v_stall_mps = kNaN;
  out.v_md_mps = kNaN;
  out.v_mp_mps = kNaN;
  out.v_max_mps = kNaN;
  out.level_flight = true;
  out.band_count = p.bands.count;
  out.band_base_m = p.bands.base_m;
  out.band_step_m = p.bands.step_m;
  for (std::uint8_t i = 0; i < p.bands.count; ++i) {
    out.bands[i] = BandLimits{p.bands.base_m + static_cast<double>(i) * p.bands.step_m, fb.max_climb_rad,
                              fb.max_turn_rad, r, fb.climb_rate_mps, turn};
  }
}

LimitsStatus invalid_input(const Profile& p, InputFault fault, FlightLimits& out) noexcept {
  fill_fallback(p, out);
  out.status = LimitsStatus::kInvalidInput;
  out.input_fault = fault;
  return out.status;
}

}  // namespace

double power_lapse_ratio(LapseLaw law, double static_pressure_pa, double temperature_k) noexcept {
  const double delta = static_pressure_pa / isa::kSeaLevelPressurePa;
  const double temp_ratio = law == LapseLaw::kPrinted ? temperature_k / isa::kSeaLevelTemperatureK
                                                      : isa::kSeaLevelTemperatureK / temperature_k;
  return 1.11 * delta * std::sqrt(temp_ratio) - 0.11;
}

namespace model_core {

Aircraft make_aircraft(const Profile& p) noexcept {
  const AirframeData& af = p.airframe;
  return Aircraft{af.wing_area_m2,
                  af.cd0,
                  af.k_induced,
                  af.cl_max,
                  af.n_z_structural,
                  p.propeller.efficiency,
                  std::sqrt(af.cd0 / af.k_induced),
                  std::sqrt(3.0 * af.cd0 / af.k_induced),
                  1.0 / (2.0 * std::sqrt(af.cd0 * af.k_induced))};
}

Polar make_polar(const Aircraft& ac, const Point& pt) noexcept {
  const double rho_s = pt.density_kg_m3 * ac.wing_area_m2;
  return Polar{0.5 * rho_s * ac.cd0, 2.0 * ac.k_induced * pt.weight_n * pt.weight_n / rho_s};
}

Speeds characteristic_speeds(const Aircraft& ac, const Point& pt, bool solve_v_max, ModelWork& work) noexcept {
  Speeds sp{};
  sp.v_stall_mps = speed_at_cl(ac, pt, ac.cl_max);
  sp.v_md_mps = speed_at_cl(ac, pt, ac.cl_md);
  sp.v_mp_mps = speed_at_cl(ac, pt, ac.cl_star);
  sp.v_floor_mps = max2(sp.v_mp_mps, sp.v_stall_mps);
  const Polar pol = make_polar(ac, pt);
  sp.level_flight = pt.thrust_power_w > power_required(pol, sp.v_floor_mps);
  sp.v_max_mps = 0.0;
  if (sp.level_flight && solve_v_max) {
    // v_max is the larger root of a v^4 - eta P v + b = 0 (power required =
    // power available). In units of the minimum-drag speed v_md = (b/a)^(1/4)
    // it is the larger root x* of g(x) = x^4 - tau x + 1, tau = eta P / (a v_md^3).
    // g is convex with its minimum at x_m = (tau/4)^(1/3), and level flight
    // (P(v_floor) < eta P) means g(x_m) < 0. With x = x_m + y,
    //   g = y^4 + 4 x_m y^3 + 6 x_m^2 y^2 + c1 y + g_m,   c1 = 4 x_m^3 - tau
    // (exact for the x_m actually computed; c1 is zero up to rounding). For
    // y >= 0 every term but g_m is >= 0, so y0 = sqrt(-g_m / (6 x_m^2)) is not
    // below the root, and Newton's method descends from it monotonically (g is
    // convex and increasing there). y0 is within 20 % of the root for every
    // tau, so 5 steps reach it to 2 ulp; kVmaxNewtonIterations (8) are always
    // run: a constant cost, no data-dependent exit (config.hpp).
    const double v_md = std::sqrt(std::sqrt(pol.b / pol.a));
    const double tau = pt.thrust_power_w / (pol.a * v_md * v_md * v_md);
    const double xm = detmath::pow(0.25 * tau, 1.0 / 3.0);
    const double xm2 = xm * xm;
    const double gm = xm2 * xm2 - tau * xm + 1.0;
    const double c1 = 4.0 * xm2 * xm - tau;
    double y = gm < 0.0 ? std::sqrt(-gm / (6.0 * xm2)) : 0.0;
    for (std::uint32_t i = 0; i < kVmaxNewtonIterations; ++i) {
      const double g = ((y + 4.0 * xm) * y + 6.0 * xm2) * y * y + c1 * y + gm;
      const double dg = ((4.0 * y + 12.0 * xm) * y + 12.0 * xm2) * y + c1;
      // dg > 0 for y > 0; the select only keeps y = 0 with c1 <= 0 from a
      // division by zero. Selects, not branches: the same instructions every step.
      const double next = y - g / (dg > 0.0 ? dg : 1.0);
      y = dg > 0.0 ? max2(0.0, next) : y;
    }
    work.root_iterations += kVmaxNewtonIterations;
    // Never below v_floor (P(v_floor) < eta P puts the root above it; this
    // only guards rounding).
    sp.v_max_mps = max2(v_md * (xm + y), sp.v_floor_mps);
  }
  return sp;
}

Climb climb_at(const Aircraft& ac, const Point& pt, const Speeds& sp, double climb_speed_mps) noexcept {
  const double v = climb_speed_mps;  // the formulas' v
  const Polar pol = make_polar(ac, pt);
  const double d0 = pol.a * v * v;          // zero-lift drag
  const double di = pol.b / (v * v);        // induced drag at L = G
  const double excess = pt.thrust_power_w / v - d0 - di;  // (10): T_a - T_lr
  Climb c{};
  c.theta_rad = climb_angle(excess / pt.weight_n);
  // L = G cos(theta): D_i = di cos^2(theta), so with s = sin(theta)
  // di s^2 - G s + excess = 0; the small root, written without cancellation.
  if (excess > 0.0) {
    const double disc = pt.weight_n * pt.weight_n - 4.0 * di * excess;
    c.theta_exact_rad = disc <= 0.0 ? 0.5 * detmath::kPi
                                    : climb_angle(2.0 * excess / (pt.weight_n + std::sqrt(disc)));
  } else {
    c.theta_exact_rad = 0.0;
  }
  // (14): best rate of climb at the minimum-power speed (not below stall).
  const double vy = sp.v_floor_mps;
  const double rate = (pt.thrust_power_w - power_required(pol, vy)) / pt.weight_n;
  c.rate_mps = rate > 0.0 ? rate : 0.0;
  c.possible = c.theta_rad > 0.0 && c.rate_mps > 0.0;
  return c;
}

void best_angle(const Aircraft& ac, const Point& pt, const Speeds& sp, double& theta_rad, double& speed_mps,
                ModelWork& work) noexcept {
  // d(T_a - D)/dv = 0  <=>  q(v) = 2 a v^4 + eta P v - 2 b = 0 (docs/performance-model.md A.3);
  // q rises with v, so the maximum over v >= v_stall is at max(root, v_stall).
  const Polar pol = make_polar(ac, pt);
  const auto q = [&](double v) { return 2.0 * pol.a * v * v * v * v + pt.thrust_power_w * v - 2.0 * pol.b; };
  double v = sp.v_stall_mps;
  if (q(v) < 0.0) {
    double lo = v;
    double hi = std::sqrt(std::sqrt(pol.b / pol.a));  // q(hi) = eta P hi > 0
    for (std::uint32_t i = 0; i < kRootBisectionIterations; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (q(mid) >= 0.0) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    work.root_iterations += kRootBisectionIterations;
    v = lo;
  }
  const double excess = pt.thrust_power_w / v - pol.a * v * v - pol.b / (v * v);
  theta_rad = climb_angle(excess / pt.weight_n);
  speed_mps = v;
}

Turn turn_at(const Aircraft& ac, const Point& pt, double speed_mps, double min_segment_m,
             double max_turn_rad) noexcept {
  const double v = speed_mps;  // the formulas' v
  Turn t{0.0, TurnLimit::kNone, kNoTurnRadiusM, 0.0, false};
  if (!(v > 0.0)) {
    return t;
  }
  const Polar pol = make_polar(ac, pt);
  const double d0 = pol.a * v * v;       // (20) D_0
  const double dt = pol.b / (v * v);     // (20) D_t: induced drag at n_z = 1
  const double ta = pt.thrust_power_w / v;
  // (21): n^2 = (T_a - D_0) / D_t; n^2 - 1 directly, for precision near n = 1.
  const double thrust_excess = (ta - d0 - dt) / dt;
  const double n_thrust = std::sqrt(max2(0.0, (ta - d0) / dt));
  const double n_lift = 0.5 * pt.density_kg_m3 * v * v * ac.wing_area_m2 * ac.cl_max / pt.weight_n;
  double n = n_thrust;
  double n2_minus_1 = thrust_excess;
  t.limit = TurnLimit::kThrust;
  if (n_lift < n) {
    n = n_lift;
    n2_minus_1 = (n - 1.0) * (n + 1.0);
    t.limit = TurnLimit::kLift;
  }
  if (ac.n_z_structural < n) {
    n = ac.n_z_structural;
    n2_minus_1 = (n - 1.0) * (n + 1.0);
    t.limit = TurnLimit::kStructure;
  }
  t.n_z_max = n;
  if (!(n > 1.0 + kMinTurnLoadFactorExcess) || !(n2_minus_1 > 0.0)) {
    t.limit = TurnLimit::kNone;
    return t;
  }
  // (22): r = v^2 / (g sqrt(n^2 - 1)); (23)-(25): beta = l_min / (2 r).
  t.r_min_m = min2(v * v / (kG * std::sqrt(n2_minus_1)), kNoTurnRadiusM);
  t.beta_max_rad = min2(min_segment_m / (2.0 * t.r_min_m), max_turn_rad);
  t.sustained = true;
  return t;
}

double climb_speed(const Profile& p, const Speeds& sp) noexcept {
  double v = sp.v_md_mps;
  if (p.climb.policy == ClimbSpeedPolicy::kMinPower) {
    v = sp.v_mp_mps;
  } else if (p.climb.policy == ClimbSpeedPolicy::kFixed) {
    v = p.climb.speed_mps;
  }
  return max2(v, sp.v_stall_mps);
}

double cruise_speed(const Profile& p, const Speeds& sp, double fraction) noexcept {
  if (p.cruise.policy == CruiseSpeedPolicy::kFixed) {
    return p.cruise.speed_mps;
  }
  return sp.level_flight ? fraction * sp.v_max_mps : 0.0;
}

bool plausible_top_speed(double v_max_mps, double temperature_k) noexcept {
  const double a_mps = std::sqrt(kRatioOfSpecificHeats * isa::kGasConstantJPerKgK * temperature_k);
  return v_max_mps < kMaxPlausibleMach * a_mps;  // false for NaN
}

ProfileStatus design_cruise_fraction(const Profile& p, double& fraction, ModelWork& work) noexcept {
  fraction = 1.0;
  AirState air{};
  if (air_at_altitude(p.design.altitude_m, p.design.isa_offset_k, air) != AtmosphereStatus::kOk) {
    return ProfileStatus::kBadDesignAltitude;
  }
  const Aircraft ac = make_aircraft(p);
  const Point pt = make_point(ac, air.density_kg_m3, takeoff_mass_kg(p), shaft_power(p, p.model.design_lapse, air));
  ++work.point_evaluations;
  const Speeds sp = characteristic_speeds(ac, pt, true, work);
  if (!sp.level_flight) {
    return ProfileStatus::kDesignNotFlyable;
  }
  if (!plausible_top_speed(sp.v_max_mps, air.temperature_k)) {
    return ProfileStatus::kDesignImplausible;
  }
  if (p.cruise.policy == CruiseSpeedPolicy::kFractionOfVmax) {
    if (!(p.cruise.speed_mps < sp.v_max_mps)) {
      return ProfileStatus::kCruiseAboveVmax;
    }
    fraction = p.cruise.speed_mps / sp.v_max_mps;
  }
  return ProfileStatus::kOk;
}

}  // namespace model_core

namespace {

// Resolves the air of the condition (pressure preferred, then altitude; OAT
// preferred, then ISA + offset). Returns the fault, or kNone.
InputFault resolve_air(const FlightCondition& c, AirState& air) noexcept {
  double h = 0.0;
  double p = 0.0;
  if (!is_nan(c.static_pressure_pa)) {
    if (pressure_altitude_from_pressure(c.static_pressure_pa, h) != AtmosphereStatus::kOk) {
      return InputFault::kStaticPressure;
    }
    p = c.static_pressure_pa;
  } else if (!is_nan(c.altitude_m)) {
    if (!in(c.altitude_m, kMinPressureAltitudeM, kMaxPressureAltitudeM)) {
      return InputFault::kAltitude;
    }
    h = c.altitude_m;
    p = isa_pressure_pa(h);
  } else {
    return InputFault::kNoAltitudeSource;
  }
  if (!in(h, kMinPressureAltitudeM, kMaxPressureAltitudeM)) {
    return InputFault::kStaticPressure;
  }
  const double t_isa = isa_temperature_k(h);
  double t = 0.0;
  if (!is_nan(c.oat_k)) {
    if (!in(c.oat_k, kMinOatK, kMaxOatK) || !in(c.oat_k - t_isa, -kMaxAbsIsaOffsetK, kMaxAbsIsaOffsetK)) {
      return InputFault::kOat;
    }
    t = c.oat_k;
  } else {
    const double dt = is_nan(c.isa_offset_k) ? 0.0 : c.isa_offset_k;
    if (!in(dt, -kMaxAbsIsaOffsetK, kMaxAbsIsaOffsetK) || !in(t_isa + dt, kMinOatK, kMaxOatK)) {
      return InputFault::kIsaOffset;
    }
    t = t_isa + dt;
  }
  air = AirState{h, p, t, t - t_isa, p / (isa::kGasConstantJPerKgK * t)};
  return InputFault::kNone;
}

InputFault resolve_mass(const Profile& prof, const FlightCondition& c, double& mass_kg, double& fuel_kg) noexcept {
  const double dry = dry_mass_kg(prof);
  const double m0 = takeoff_mass_kg(prof);
  const double cap = fuel_capacity_kg(prof);
  const bool has_mass = !is_nan(c.mass_kg);
  const bool has_fuel = !is_nan(c.fuel_kg);
  if (has_mass && !in(c.mass_kg, kMinMassOfDryMass * dry, kMaxMassOfTakeoffMass * m0)) {
    return InputFault::kMass;
  }
  if (has_fuel && !in(c.fuel_kg, 0.0, kMaxFuelOfCapacity * cap)) {
    return InputFault::kFuel;
  }
  if (has_mass && has_fuel) {
    if (!(c.mass_kg - c.fuel_kg >= kMinMassOfDryMass * dry)) {
      return InputFault::kFuel;
    }
    mass_kg = c.mass_kg;
    fuel_kg = c.fuel_kg;
  } else if (has_mass) {
    mass_kg = c.mass_kg;
    fuel_kg = min2(max2(c.mass_kg - dry, 0.0), cap);  // payload changes make this conservative
  } else if (has_fuel) {
    mass_kg = dry + c.fuel_kg;
    fuel_kg = c.fuel_kg;
  } else {
    mass_kg = m0;
    fuel_kg = cap;
  }
  return InputFault::kNone;
}

}  // namespace

LimitsStatus compute_limits(const Profile& profile, const FlightCondition& c, FlightLimits& out) noexcept {
  using namespace model_core;
  ModelWork work{0U, 0U};
  double fraction = 1.0;
  if (validate_fields(profile) != ProfileStatus::kOk ||
      design_cruise_fraction(profile, fraction, work) != ProfileStatus::kOk) {
    make_grounded(out);
    out.work = work;
    return out.status;
  }

  AirState air{};
  InputFault fault = resolve_air(c, air);
  double mass_kg = 0.0;
  double fuel_kg = 0.0;
  if (fault == InputFault::kNone) {
    fault = resolve_mass(profile, c, mass_kg, fuel_kg);
  }
  if (fault == InputFault::kNone && !is_nan(c.tas_mps) && !in(c.tas_mps, 0.0, kMaxTrueAirspeedMps)) {
    fault = InputFault::kAirspeed;
  }
  const double model_power = fault == InputFault::kNone ? model_shaft_power(profile, air) : 0.0;
  double health = 1.0;
  bool clamped = false;
  if (fault == InputFault::kNone && !is_nan(c.measured_power_w)) {
    if (!in(c.measured_power_w, 0.0, kMaxHealthFactor * profile.engine.power_sl_w)) {
      fault = InputFault::kMeasuredPower;
    } else if (model_power >= kMinModelPowerForHealthOfSeaLevel * profile.engine.power_sl_w) {
      health = c.measured_power_w / model_power;
      if (health > kMaxHealthFactor) {
        fault = InputFault::kMeasuredPower;
      } else if (health < kMinHealthFactor) {
        health = kMinHealthFactor;
        clamped = true;
      }
    }
  }
  if (fault != InputFault::kNone) {
    invalid_input(profile, fault, out);
    out.work = work;
    return out.status;
  }

  const Aircraft ac = make_aircraft(profile);
  const double available = model_power * health;
  const Point pt = make_point(ac, air.density_kg_m3, mass_kg, available);
  ++work.point_evaluations;
  const Speeds sp = characteristic_speeds(ac, pt, true, work);
  if (sp.level_flight && !plausible_top_speed(sp.v_max_mps, air.temperature_k)) {
    make_grounded(out);
    out.status = LimitsStatus::kImplausible;
    out.pressure_altitude_m = air.pressure_altitude_m;
    out.static_pressure_pa = air.static_pressure_pa;
    out.oat_k = air.temperature_k;
    out.isa_offset_k = air.isa_offset_k;
    out.density_kg_m3 = air.density_kg_m3;
    out.v_max_mps = sp.v_max_mps;  // what was implausible
    out.work = work;
    return out.status;
  }

  out.input_fault = InputFault::kNone;
  out.is_fallback = false;
  out.pressure_altitude_m = air.pressure_altitude_m;
  out.static_pressure_pa = air.static_pressure_pa;
  out.oat_k = air.temperature_k;
  out.isa_offset_k = air.isa_offset_k;
  out.density_kg_m3 = air.density_kg_m3;
  out.mass_kg = mass_kg;
  out.fuel_kg = fuel_kg;
  out.model_power_w = model_power;
  out.health_factor = health;
  out.health_clamped = clamped;
  out.available_power_w = available;
  out.v_stall_mps = sp.v_stall_mps;
  out.v_md_mps = sp.v_md_mps;
  out.v_mp_mps = sp.v_mp_mps;
  out.v_max_mps = sp.v_max_mps;
  out.level_flight = sp.level_flight;

  // Climb (9)-(14).
  out.climb_speed_mps = climb_speed(profile, sp);
  const Climb cl = climb_at(ac, pt, sp, out.climb_speed_mps);
  out.theta_max_rad = cl.theta_rad;
  out.theta_max_exact_rad = cl.theta_exact_rad;
  out.climb_rate_max_mps = cl.rate_mps;
  out.climb_possible = cl.possible;
  best_angle(ac, pt, sp, out.theta_best_rad, out.theta_best_speed_mps, work);

  // Turn (15)-(25): live TAS capped at the policy's cruise speed.
  out.cruise_speed_mps = cruise_speed(profile, sp, fraction);
  out.turn_airspeed_mps = is_nan(c.tas_mps) ? out.cruise_speed_mps : min2(c.tas_mps, out.cruise_speed_mps);
  const Turn tn = sp.level_flight ? turn_at(ac, pt, out.turn_airspeed_mps, profile.limits.min_segment_m,
                                            profile.limits.max_turn_rad)
                                  : Turn{0.0, TurnLimit::kNone, kNoTurnRadiusM, 0.0, false};
  if (!sp.level_flight && profile.cruise.policy == CruiseSpeedPolicy::kFractionOfVmax) {
    out.turn_airspeed_mps = 0.0;
  }
  out.n_z_max = tn.n_z_max;
  out.n_z_limit = tn.limit;
  out.r_min_m = tn.r_min_m;
  out.beta_max_rad = tn.beta_max_rad;
  out.sustained_turn = tn.sustained;

  // Mission (26)-(33): SI Breguet from the current mass and fuel.
  out.min_segment_m = profile.limits.min_segment_m;
  const Polar pol = make_polar(ac, pt);
  const double g_c = kG * profile.engine.sfc_kg_per_j;  // 1/m
  const double w0 = pt.weight_n;
  const double w1 = (mass_kg - fuel_kg) * kG;
  const bool cruise_md = sp.v_md_mps >= sp.v_stall_mps && pt.thrust_power_w >= power_required(pol, sp.v_md_mps);
  const bool cruise_mp = sp.v_mp_mps >= sp.v_stall_mps && pt.thrust_power_w >= power_required(pol, sp.v_mp_mps);
  out.range_m = cruise_md && fuel_kg > 0.0 ? ac.eta / g_c * ac.e_max * detmath::log(w0 / w1) : 0.0;
  out.endurance_s = out.range_m / sp.v_mp_mps;
  if (cruise_mp && fuel_kg > 0.0) {
    const double cd_star = ac.cd0 + ac.k_induced * ac.cl_star * ac.cl_star;
    out.endurance_breguet_s = ac.eta / g_c * (ac.cl_star * std::sqrt(ac.cl_star) / cd_star) *
                              std::sqrt(2.0 * air.density_kg_m3 * ac.wing_area_m2) *
                              (1.0 / std::sqrt(w1) - 1.0 / std::sqrt(w0));
  } else {
    out.endurance_breguet_s = 0.0;
  }

  // Band table: same policy, live dT, health factor and mass. Band i covers
  // [base + i step, base + (i + 1) step] and holds the most restrictive value
  // of its two edges (each edge evaluated once, shared by adjacent bands).
  const bool need_vmax = profile.cruise.policy == CruiseSpeedPolicy::kFractionOfVmax;
  set_empty_bands(out);
  out.band_count = profile.bands.count;
  out.band_base_m = profile.bands.base_m;
  out.band_step_m = profile.bands.step_m;
  BandLimits lower{};
  for (std::uint32_t e = 0; e <= profile.bands.count; ++e) {
    const double h = profile.bands.base_m + static_cast<double>(e) * profile.bands.step_m;
    BandLimits edge{h, 0.0, 0.0, kNoTurnRadiusM, 0.0, false};
    AirState band_air{};
    // Always ok for a validated layout and |dT| <= kMaxAbsIsaOffsetK; otherwise the edge stays "grounded".
    if (air_at_altitude(h, air.isa_offset_k, band_air) == AtmosphereStatus::kOk) {
      const Point bpt = make_point(ac, band_air.density_kg_m3, mass_kg, model_shaft_power(profile, band_air) * health);
      ++work.point_evaluations;
      const Speeds bsp = characteristic_speeds(ac, bpt, need_vmax, work);
      const Climb bcl = climb_at(ac, bpt, bsp, climb_speed(profile, bsp));
      const Turn btn = bsp.level_flight ? turn_at(ac, bpt, cruise_speed(profile, bsp, fraction),
                                                  profile.limits.min_segment_m, profile.limits.max_turn_rad)
                                        : Turn{0.0, TurnLimit::kNone, kNoTurnRadiusM, 0.0, false};
      edge = BandLimits{h, bcl.theta_rad, btn.beta_max_rad, btn.r_min_m, bcl.rate_mps, btn.sustained};
    }
    if (e > 0) {
      out.bands[e - 1] = BandLimits{lower.altitude_m,
                                    min2(lower.theta_max_rad, edge.theta_max_rad),
                                    min2(lower.beta_max_rad, edge.beta_max_rad),
                                    max2(lower.r_min_m, edge.r_min_m),
                                    min2(lower.climb_rate_max_mps, edge.climb_rate_max_mps),
                                    lower.sustained_turn && edge.sustained_turn};
    }
    lower = edge;
  }

  if (!out.climb_possible) {
    out.status = LimitsStatus::kNoClimb;
  } else if (!out.sustained_turn) {
    out.status = LimitsStatus::kNoSustainedTurn;
  } else {
    out.status = LimitsStatus::kOk;
  }
  out.work = work;
  return out.status;
}

void make_fallback_limits(const Profile& profile, FlightLimits& out) noexcept {
  if (model_core::validate_fields(profile) != ProfileStatus::kOk) {
    make_grounded(out);
    return;
  }
  fill_fallback(profile, out);
}

const char* to_string(LimitsStatus status) noexcept {
  switch (status) {
    case LimitsStatus::kOk: return "ok";
    case LimitsStatus::kNoSustainedTurn: return "no_sustained_turn";
    case LimitsStatus::kNoClimb: return "no_climb";
    case LimitsStatus::kFallback: return "fallback";
    case LimitsStatus::kInvalidInput: return "invalid_input";
    case LimitsStatus::kInvalidProfile: return "invalid_profile";
    case LimitsStatus::kImplausible: return "implausible";
  }
  return "unknown";
}

const char* to_string(InputFault fault) noexcept {
  switch (fault) {
    case InputFault::kNone: return "none";
    case InputFault::kNoAltitudeSource: return "no_altitude_source";
    case InputFault::kStaticPressure: return "static_pressure";
    case InputFault::kAltitude: return "altitude";
    case InputFault::kOat: return "oat";
    case InputFault::kIsaOffset: return "isa_offset";
    case InputFault::kAirspeed: return "airspeed";
    case InputFault::kMass: return "mass";
    case InputFault::kFuel: return "fuel";
    case InputFault::kMeasuredPower: return "measured_power";
  }
  return "unknown";
}

const char* to_string(TurnLimit limit) noexcept {
  switch (limit) {
    case TurnLimit::kNone: return "none";
    case TurnLimit::kThrust: return "thrust";
    case TurnLimit::kLift: return "lift";
    case TurnLimit::kStructure: return "structure";
    case TurnLimit::kTable: return "table";
  }
  return "unknown";
}

}  // namespace perf_model

// ---------------------------------------------------------------- glide

namespace perf_model {

namespace {

// cos on [0, pi/2] by its Taylor series (to x^20: below 2 ulp there), IEEE
// operations only: the same bits on every target.
double det_cos(double x) noexcept {
  const double x2 = x * x;
  double term = 1.0;
  double sum = 1.0;
  for (int k = 1; k <= 10; ++k) {  // fixed count
    term *= -x2 / static_cast<double>((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}

}  // namespace

const char* to_string(GlideStatus s) noexcept {
  switch (s) {
    case GlideStatus::kOk: return "ok";
    case GlideStatus::kInvalidProfile: return "invalid_profile";
    case GlideStatus::kInvalidInput: return "invalid_input";
    case GlideStatus::kInvalidBank: return "invalid_bank";
  }
  return "unknown";
}

GlideStatus glide_performance(const Profile& profile, const FlightCondition& c, double bank_limit_rad,
                              GlidePerformance& out) noexcept {
  using namespace model_core;
  out = GlidePerformance{};
  if (validate_fields(profile) != ProfileStatus::kOk) {
    out.status = GlideStatus::kInvalidProfile;
    return out.status;
  }
  if (!(bank_limit_rad > 0.0 && bank_limit_rad <= 75.0 * detmath::kDegToRad)) {
    out.status = GlideStatus::kInvalidBank;
    return out.status;
  }
  AirState air{};
  InputFault fault = resolve_air(c, air);
  double mass_kg = 0.0;
  if (fault == InputFault::kNone) {
    double fuel_kg = 0.0;  // (the glide needs the mass only)
    fault = resolve_mass(profile, c, mass_kg, fuel_kg);
  }
  if (fault != InputFault::kNone) {
    out.status = GlideStatus::kInvalidInput;
    out.input_fault = fault;
    return out.status;
  }
  const Aircraft ac = make_aircraft(profile);
  const double rho = air.density_kg_m3;
  const double w = mass_kg * kG;
  const double e = ac.e_max;
  const double hyp = std::sqrt(1.0 + e * e);
  const double sin_g = 1.0 / hyp;  // tan(gamma) = 1 / E
  const double cos_g = e / hyp;
  const double v = std::sqrt(2.0 * w * cos_g / (rho * ac.wing_area_m2 * ac.cl_md));
  const double q = 0.5 * rho * v * v;
  // The bank: the policy's, capped where lift (C_L,max at v_bg) or the
  // structure cannot give its load factor.
  double cos_b = det_cos(bank_limit_rad);
  const double n_lift = q * ac.wing_area_m2 * ac.cl_max / w;
  const double n_cap = min2(n_lift, ac.n_z_structural);
  if (1.0 / cos_b > n_cap && n_cap > 1.0) {
    cos_b = 1.0 / n_cap;
  }
  const double sin_b = std::sqrt(max2(0.0, 1.0 - cos_b * cos_b));
  const double n = 1.0 / cos_b;
  const double vh = v * cos_g;
  const double d0 = q * ac.wing_area_m2 * ac.cd0;
  const double dt = ac.k_induced * w * w / (q * ac.wing_area_m2);
  const double turn_sink = (d0 + n * n * dt) * v / w;
  const double radius = vh * vh * cos_b / (kG * sin_b);
  out.status = GlideStatus::kOk;
  out.mass_kg = mass_kg;
  out.density_kg_m3 = rho;
  out.glide_ratio = e;
  out.glide_path_angle_rad = detmath::asin(sin_g);
  out.best_glide_speed_mps = v;
  out.horizontal_speed_mps = vh;
  out.sink_rate_mps = v * sin_g;
  out.stall_speed_mps = std::sqrt(2.0 * w / (rho * ac.wing_area_m2 * ac.cl_max));
  out.bank_limit_rad = detmath::asin(sin_b);
  out.turn_load_factor = n;
  out.turn_radius_m = radius;
  out.turn_sink_rate_mps = turn_sink;
  out.height_per_rad_m = turn_sink * radius / vh;
  out.height_per_deg_m = out.height_per_rad_m * detmath::kDegToRad;
  return out.status;
}

}  // namespace perf_model
