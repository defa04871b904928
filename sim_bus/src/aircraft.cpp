#include "sim_bus/aircraft.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sim_bus {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMinSpeedMps = 1.0;
constexpr double kMaxGammaRad = 80.0 * kDegToRad;

bool finite_positive(double v) noexcept { return std::isfinite(v) && v > 0.0; }

double clampd(double v, double lo, double hi) noexcept { return std::min(hi, std::max(lo, v)); }

double safe_asin(double x) noexcept { return std::asin(clampd(x, -1.0, 1.0)); }

struct Deriv {
  double e, n, u, v, gamma, psi;
};
struct Kin {
  double e, n, u, v, gamma, psi;
};
}  // namespace

AircraftStatus Aircraft::configure(const AirframeParams& af, const ControlConfig& ctl,
                                   const AircraftState& initial) noexcept {
  const bool af_ok = finite_positive(af.mass_empty_kg) && std::isfinite(af.fuel_mass_kg) && af.fuel_mass_kg >= 0.0 &&
                     finite_positive(af.wing_area_m2) && finite_positive(af.cd0) && finite_positive(af.k_induced) &&
                     finite_positive(af.cl_max) && std::isfinite(af.n_struct_max) && af.n_struct_max > 1.0 &&
                     finite_positive(af.prop_efficiency) && af.prop_efficiency <= 1.0 &&
                     std::isfinite(af.thrust_speed_floor_mps) && af.thrust_speed_floor_mps >= 0.0;
  const bool ctl_ok = finite_positive(ctl.bank_time_constant_s) && finite_positive(ctl.max_roll_rate_dps) &&
                      std::isfinite(ctl.min_bank_limit_deg) && ctl.min_bank_limit_deg >= 0.0 &&
                      ctl.min_bank_limit_deg < 45.0 && finite_positive(ctl.gamma_time_constant_s) &&
                      finite_positive(ctl.speed_time_constant_s) && std::isfinite(ctl.max_energy_trade_mps2) &&
                      ctl.max_energy_trade_mps2 >= 0.0 && finite_positive(ctl.speed_ref_rate_mps2) &&
                      std::isfinite(ctl.protect_speed_factor) && ctl.protect_speed_factor >= 1.0 &&
                      finite_positive(ctl.max_path_angle_deg) && ctl.max_path_angle_deg < 80.0 &&
                      std::isfinite(ctl.climb_margin_deg) && ctl.climb_margin_deg >= 0.0;
  const AircraftState& i = initial;
  const bool st_ok = std::isfinite(i.e_m) && std::isfinite(i.n_m) && std::isfinite(i.u_m) &&
                     std::isfinite(i.heading_rad) && finite_positive(i.airspeed_mps) && std::isfinite(i.gamma_rad) &&
                     std::fabs(i.gamma_rad) < kMaxGammaRad && std::isfinite(i.bank_rad) &&
                     std::fabs(i.bank_rad) < std::numbers::pi / 2.0 && std::isfinite(i.throttle) &&
                     i.throttle >= 0.0 && i.throttle <= 1.0;
  if (!af_ok || !ctl_ok || !st_ok) {
    return AircraftStatus::kInvalidConfig;
  }
  af_ = af;
  ctl_ = ctl;
  s_ = initial;
  s_.track_rad = s_.heading_rad;
  s_.fuel_kg = af.fuel_mass_kg;
  s_.mass_kg = af.mass_empty_kg + af.fuel_mass_kg;
  s_.load_factor = std::cos(s_.gamma_rad) / std::cos(s_.bank_rad);
  v_floor_mps_ = af.thrust_speed_floor_mps > 0.0 ? af.thrust_speed_floor_mps
                                                 : 0.5 * stall_speed_mps(kIsaRho0, s_.mass_kg, 1.0);
  speed_ref_mps_ = s_.airspeed_mps;
  climb_speed_mode_ = false;
  perf_ = PerformanceNow{};
  return AircraftStatus::kOk;
}

double Aircraft::ground_east_mps() const noexcept {
  return s_.airspeed_mps * std::cos(s_.gamma_rad) * std::sin(s_.heading_rad) + wind_e_mps_;
}

double Aircraft::ground_north_mps() const noexcept {
  return s_.airspeed_mps * std::cos(s_.gamma_rad) * std::cos(s_.heading_rad) + wind_n_mps_;
}

double Aircraft::drag_n(double rho, double v_mps, double load_factor, double mass_kg) const noexcept {
  const double v = std::max(v_mps, kMinSpeedMps);
  const double q = 0.5 * rho * v * v;
  const double w = mass_kg * kG0;
  return q * af_.wing_area_m2 * af_.cd0 + load_factor * load_factor * af_.k_induced * w * w / (q * af_.wing_area_m2);
}

double Aircraft::thrust_n(double shaft_power_w, double v_mps) const noexcept {
  return af_.prop_efficiency * shaft_power_w / std::max(v_mps, v_floor_mps_);
}

double Aircraft::stall_speed_mps(double rho, double mass_kg, double load_factor) const noexcept {
  return std::sqrt(2.0 * load_factor * mass_kg * kG0 / (rho * af_.wing_area_m2 * af_.cl_max));
}

double Aircraft::min_drag_speed_mps(double rho, double mass_kg) const noexcept {
  return std::sqrt(2.0 * mass_kg * kG0 / (rho * af_.wing_area_m2)) * std::pow(af_.k_induced / af_.cd0, 0.25);
}

double Aircraft::max_level_speed_mps(double rho, double mass_kg, double p_full_w) const noexcept {
  const double v_md = min_drag_speed_mps(rho, mass_kg);
  auto excess = [&](double v) { return thrust_n(p_full_w, v) - drag_n(rho, v, 1.0, mass_kg); };
  if (!(excess(v_md) > 0.0)) {
    return 0.0;
  }
  double lo = v_md;
  double hi = 400.0;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (excess(mid) > 0.0) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

void Aircraft::step(double dt_s, const AircraftCommand& cmd, PistonEngine& engine,
                    const Atmosphere& atmosphere) noexcept {
  if (!finite_positive(dt_s)) {
    return;
  }
  const AirState air = atmosphere.at(s_.u_m);
  const double rho = air.density_kgpm3;
  const double v = std::max(s_.airspeed_mps, kMinSpeedMps);
  const double m = s_.mass_kg;
  const double w = m * kG0;
  const double q = 0.5 * rho * v * v;
  const double s_ref = af_.wing_area_m2;

  // Limits the engine and the wing allow now.
  const double p_full = engine.full_throttle_power_w(air);
  const double t_full = thrust_n(p_full, v);
  const double d0 = q * s_ref * af_.cd0;
  const double dt_ind = af_.k_induced * w * w / (q * s_ref);
  // A descent lends the turn its weight component; a climb does not take from
  // it (turn first, the climb gets what is left).
  const double descent_n = -w * std::sin(std::min(s_.gamma_rad, 0.0));
  const double n_thrust = t_full + descent_n > d0 ? std::sqrt((t_full + descent_n - d0) / dt_ind) : 0.0;
  const double n_cl = af_.cl_max * q * s_ref / w;
  const double n_lift_cap = std::min(n_cl, af_.n_struct_max);
  const double n_max = std::min(n_thrust, n_lift_cap);
  const double bank_floor = ctl_.min_bank_limit_deg * kDegToRad;
  double bank_limit = n_max > 1.0 / std::cos(bank_floor) ? std::acos(1.0 / n_max) : bank_floor;
  if (cmd.glide) {
    // Gliding turns take their energy from height (the glide steepens): the
    // autopilot's glide bank limit, within lift and structure.
    const double b_lift = n_lift_cap > 1.0 ? std::acos(1.0 / n_lift_cap) : bank_floor;
    bank_limit = std::min(std::max(cmd.glide_bank_limit_rad, bank_floor), b_lift);
  }

  // Bank: first order with a roll-rate limit.
  const double bank_cmd = std::isfinite(cmd.bank_rad) ? clampd(cmd.bank_rad, -bank_limit, bank_limit) : 0.0;
  double dphi = (bank_cmd - s_.bank_rad) * (1.0 - std::exp(-dt_s / ctl_.bank_time_constant_s));
  const double max_dphi = ctl_.max_roll_rate_dps * kDegToRad * dt_s;
  dphi = clampd(dphi, -max_dphi, max_dphi);
  s_.bank_rad += dphi;
  const double phi = s_.bank_rad;

  // Speed reference: cruise, or the climb speed when a climb is asked for
  // that the cruise speed cannot give.
  const double v_stall = stall_speed_mps(rho, m, 1.0);
  const double v_protect = ctl_.protect_speed_factor * v_stall;
  const double v_md = min_drag_speed_mps(rho, m);
  const double v_cruise = finite_positive(cmd.speed_mps) ? cmd.speed_mps : v;
  const double v_climb = std::max(v_md, v_protect);
  const double n_turn = std::cos(s_.gamma_rad) / std::cos(phi);
  const double max_path = ctl_.max_path_angle_deg * kDegToRad;
  const double gamma_cmd = std::isfinite(cmd.gamma_rad) ? clampd(cmd.gamma_rad, -max_path, max_path) : 0.0;
  const double gamma_ss_cruise = safe_asin((thrust_n(p_full, v_cruise) - drag_n(rho, v_cruise, n_turn, m)) / w);
  // Only a real climb demand counts: a cruise speed that cannot be held in
  // level flight makes the speed decay, not the aircraft slow to climb.
  // Above what the cruise speed gives, fly the fastest speed whose steady
  // climb angle covers the demand plus a margin (bisection: the steady climb
  // angle of a propeller aircraft falls with speed above v_climb).
  const double margin = ctl_.climb_margin_deg * kDegToRad;
  double v_target = v_cruise;
  const double demand =
      std::max(gamma_cmd, std::isfinite(cmd.climb_preview_rad) ? std::min(cmd.climb_preview_rad, max_path) : -1.0);
  if (demand > std::max(gamma_ss_cruise, 0.0) + margin && v_climb < v_cruise) {
    const double want = demand + margin;
    auto gamma_ss = [&](double vv) { return safe_asin((thrust_n(p_full, vv) - drag_n(rho, vv, n_turn, m)) / w); };
    double lo = v_climb;
    double hi = v_cruise;
    if (gamma_ss(lo) <= want) {
      hi = lo;
    } else {
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        (gamma_ss(mid) > want ? lo : hi) = mid;
      }
    }
    v_target = lo;
  }
  climb_speed_mode_ = v_target < v_cruise;
  const double max_dv = ctl_.speed_ref_rate_mps2 * dt_s;
  speed_ref_mps_ += clampd(v_target - speed_ref_mps_, -max_dv, max_dv);

  // Flight-path angle: climb limited by excess power after the turn's drag.
  const double d_turn = drag_n(rho, v, n_turn, m);
  const double trade = clampd((v - speed_ref_mps_) / ctl_.speed_time_constant_s, -ctl_.max_energy_trade_mps2,
                              ctl_.max_energy_trade_mps2);
  const double gamma_lim = safe_asin((t_full - d_turn) / w + trade / kG0);
  double gamma_eff = gamma_cmd <= 0.0 ? gamma_cmd : std::min(gamma_cmd, std::max(0.0, gamma_lim));
  const bool protection = v < v_protect;
  if (cmd.glide) {
    // Speed by pitch: dV/dt = (T - D)/m - g sin(gamma) = (v_cmd - V)/tau.
    const double v_want = finite_positive(cmd.speed_mps) ? cmd.speed_mps : v;
    const double t_now = thrust_n(engine.outputs().shaft_power_w, v);
    gamma_eff = safe_asin((t_now - d_turn) / w - (v_want - v) / (ctl_.speed_time_constant_s * kG0));
    gamma_eff = std::min(gamma_eff, 0.0);
  } else if (protection) {
    const double sin_p = (t_full - d_turn) / w - (v_protect - v) / (ctl_.speed_time_constant_s * kG0);
    gamma_eff = std::min(gamma_eff, safe_asin(sin_p));
  }
  gamma_eff = clampd(gamma_eff, -max_path, max_path);

  // Load factor that turns gamma towards its command, within CLmax and structure.
  const double n_cmd = (std::cos(s_.gamma_rad) + v * (gamma_eff - s_.gamma_rad) / (kG0 * ctl_.gamma_time_constant_s)) /
                       std::cos(phi);
  const double n = clampd(n_cmd, 0.0, n_lift_cap);

  // Throttle holds the speed reference.
  const double t_req = drag_n(rho, v, n, m) + w * std::sin(s_.gamma_rad) + m * (speed_ref_mps_ - v) / ctl_.speed_time_constant_s;
  const double throttle = cmd.glide ? 0.0 : (t_full > 0.0 ? clampd(t_req / t_full, 0.0, 1.0) : 0.0);
  (void)engine.set_throttle(throttle);
  const double burnt = engine.step(dt_s, air, v, s_.fuel_kg);
  const double p_shaft = engine.outputs().shaft_power_w;

  // RK4 over the kinematic state with n, phi, P_shaft and m held.
  const double cphi = std::cos(phi);
  const double sphi = std::sin(phi);
  auto f = [&](const Kin& x) {
    const double vv = std::max(x.v, kMinSpeedMps);
    const double cg = std::cos(x.gamma);
    Deriv d{};
    d.v = (thrust_n(p_shaft, vv) - drag_n(rho, vv, n, m)) / m - kG0 * std::sin(x.gamma);
    d.gamma = kG0 * (n * cphi - cg) / vv;
    d.psi = kG0 * n * sphi / (vv * cg);
    d.e = vv * cg * std::sin(x.psi) + wind_e_mps_;
    d.n = vv * cg * std::cos(x.psi) + wind_n_mps_;
    d.u = vv * std::sin(x.gamma);
    return d;
  };
  auto add = [](const Kin& x, const Deriv& d, double h) {
    return Kin{x.e + h * d.e, x.n + h * d.n, x.u + h * d.u, x.v + h * d.v, x.gamma + h * d.gamma, x.psi + h * d.psi};
  };
  const Kin x0{s_.e_m, s_.n_m, s_.u_m, v, s_.gamma_rad, s_.heading_rad};
  const Deriv k1 = f(x0);
  const Deriv k2 = f(add(x0, k1, 0.5 * dt_s));
  const Deriv k3 = f(add(x0, k2, 0.5 * dt_s));
  const Deriv k4 = f(add(x0, k3, dt_s));
  auto comb = [&](double a, double b, double c, double d) { return dt_s / 6.0 * (a + 2.0 * b + 2.0 * c + d); };
  s_.e_m += comb(k1.e, k2.e, k3.e, k4.e);
  s_.n_m += comb(k1.n, k2.n, k3.n, k4.n);
  s_.u_m += comb(k1.u, k2.u, k3.u, k4.u);
  s_.airspeed_mps = std::max(kMinSpeedMps, v + comb(k1.v, k2.v, k3.v, k4.v));
  s_.gamma_rad = clampd(s_.gamma_rad + comb(k1.gamma, k2.gamma, k3.gamma, k4.gamma), -kMaxGammaRad, kMaxGammaRad);
  double psi = s_.heading_rad + comb(k1.psi, k2.psi, k3.psi, k4.psi);
  psi = std::fmod(psi, 2.0 * std::numbers::pi);
  if (psi < 0.0) {
    psi += 2.0 * std::numbers::pi;
  }
  s_.heading_rad = psi;
  if (wind_e_mps_ == 0.0 && wind_n_mps_ == 0.0) {
    s_.track_rad = psi;
  } else {
    double trk = std::atan2(ground_east_mps(), ground_north_mps());
    if (trk < 0.0) {
      trk += 2.0 * std::numbers::pi;
    }
    s_.track_rad = trk;
  }
  s_.load_factor = n;
  s_.throttle = throttle;
  s_.fuel_kg = std::max(0.0, s_.fuel_kg - burnt);
  s_.mass_kg = af_.mass_empty_kg + s_.fuel_kg;

  perf_.full_thrust_n = t_full;
  perf_.n_thrust = n_thrust;
  perf_.n_cl = n_cl;
  perf_.n_max = n_max;
  perf_.bank_limit_rad = bank_limit;
  perf_.gamma_climb_limit_rad = gamma_lim;
  perf_.speed_ref_mps = speed_ref_mps_;
  perf_.stall_speed_mps = v_stall;
  perf_.min_drag_speed_mps = v_md;
  perf_.climb_speed_mode = climb_speed_mode_;
  perf_.speed_protection = protection;
}

}  // namespace sim_bus
