#pragma once
// Point-mass aircraft in coordinated flight, with the autopilot's inner
// loops (bank, flight-path angle, airspeed by throttle) and the limits the
// engine allows at this moment. Host code, allocation-free per step.
//
// State (ENU, metres): position e/n/u, heading psi (from north, clockwise),
// true airspeed V, flight-path angle gamma, bank phi, mass m. A steady,
// uniform wind (the air mass's velocity over the ground, set_wind()) adds
// to the ground velocity; the track is the ground velocity's direction.
//   dV/dt     = (T - D)/m - g sin(gamma)
//   dgamma/dt = g (n cos(phi) - cos(gamma)) / V
//   dpsi/dt   = g n sin(phi) / (V cos(gamma))
//   de/dt = V cos(gamma) sin(psi) + w_e, dn/dt = V cos(gamma) cos(psi) + w_n, du/dt = V sin(gamma)
//   T = eta P_shaft / max(V, v_floor)   (constant propeller efficiency)
//   D = q S (CD0 + K CL^2), CL = n W / (q S): D = D0 + n^2 Dt,
//   D0 = q S CD0, Dt = K W^2 / (q S)
// Fixed step, classic RK4 over (e, n, u, V, gamma, psi) with the controls
// (n, phi, P_shaft) held over the step; engine, bank and mass are advanced
// by their own exact first-order updates before the step.
//
// Limits, recomputed every step from the truth models:
//   n_thrust = sqrt((T_full + W sin(-min(gamma, 0)) - D0) / Dt)  (seed (21)
//              with the full-throttle thrust at the current speed, altitude
//              and power; a descent adds its weight component, a climb takes
//              nothing: the turn comes first),
//   n_cl = CLmax q S / W,  n_max = min(n_thrust, n_cl, n_struct),
//   bank limit = acos(1 / n_max), at least min_bank_limit_deg (steering
//              authority when the engine cannot sustain any level turn);
//   climb limit sin(gamma_max) = (T_full - D(V, n_turn)) / W + trade, with
//              n_turn = cos(gamma)/cos(phi) (the turn's induced drag first)
//              and trade = clamp((V - V_ref)/tau_v, +-max_energy_trade)/g,
//              so a faster-than-wanted aircraft may convert speed to height.
// Commands below the climb limit are flown as asked (level flight keeps its
// altitude and the speed decays when power is short) except under speed
// protection: below protect_speed_factor * v_stall the flight-path angle is
// limited so the speed recovers (the aircraft descends instead).
// Speed: throttle = (D + W sin(gamma) + m (V_ref - V)/tau_v) / T_full;
// V_ref follows (at speed_ref_rate_mps2) the commanded speed, or, while a
// climb is asked for that the commanded speed cannot give, the fastest speed
// >= v_climb = max(v_md, v_protect) whose steady climb angle covers the
// demand (the larger of gamma_cmd and the guidance's climb preview) plus
// climb_margin_deg (TECS-like: height before speed).
#include <cmath>
#include <cstdint>

#include "sim_bus/atmosphere.hpp"
#include "sim_bus/engine.hpp"

namespace sim_bus {

struct AirframeParams {
  double mass_empty_kg = 111.5;  // everything but fuel (airframe, payload, systems, engine)
  double fuel_mass_kg = 4.6;
  double wing_area_m2 = 5.75;
  double cd0 = 0.033;
  double k_induced = 0.075;
  double cl_max = 1.4;
  double n_struct_max = 3.8;
  double prop_efficiency = 0.75;
  double thrust_speed_floor_mps = 0.0;  // 0: half the sea-level stall speed at take-off mass
};

struct ControlConfig {
  double bank_time_constant_s = 0.5;
  double max_roll_rate_dps = 45.0;
  double min_bank_limit_deg = 5.0;
  double gamma_time_constant_s = 1.5;
  double speed_time_constant_s = 5.0;
  double max_energy_trade_mps2 = 1.0;
  double speed_ref_rate_mps2 = 1.0;
  double protect_speed_factor = 1.2;
  double max_path_angle_deg = 35.0;
  double climb_margin_deg = 1.0;  // margin of the climb-speed choice over the demanded angle
};

struct AircraftState {
  double e_m = 0.0;
  double n_m = 0.0;
  double u_m = 0.0;
  double heading_rad = 0.0;
  // Ground track, clockwise from north (= heading in still air); NaN: take
  // the heading (a state built by hand, without wind).
  double track_rad = NAN;
  double airspeed_mps = 40.0;
  double gamma_rad = 0.0;
  double bank_rad = 0.0;
  double load_factor = 1.0;
  double mass_kg = 116.1;
  double fuel_kg = 4.6;
  double throttle = 0.5;
};

struct AircraftCommand {
  double bank_rad = 0.0;   // wanted bank (right positive), limited here
  double gamma_rad = 0.0;  // wanted flight-path angle
  double speed_mps = 0.0;  // wanted cruise true airspeed
  // Steepest climb coming up soon (guidance preview): the speed is chosen for
  // max(gamma_rad, climb_preview_rad) so a steep leg does not start too fast.
  double climb_preview_rad = -1.0;
  // Engine out: no thrust asked; the speed is held by the flight-path angle
  // (gamma follows the speed error: the aircraft glides at speed_mps) and the
  // bank is limited to glide_bank_limit_rad (and lift and structure).
  bool glide = false;
  double glide_bank_limit_rad = 0.5235987755982988;  // 30 deg
};

struct PerformanceNow {
  double full_thrust_n = 0.0;
  double n_thrust = 0.0;
  double n_cl = 0.0;
  double n_max = 0.0;
  double bank_limit_rad = 0.0;
  double gamma_climb_limit_rad = 0.0;
  double speed_ref_mps = 0.0;
  double stall_speed_mps = 0.0;  // 1 g
  double min_drag_speed_mps = 0.0;
  bool climb_speed_mode = false;
  bool speed_protection = false;
};

enum class AircraftStatus : std::uint8_t { kOk, kInvalidConfig };

class Aircraft {
 public:
  // The engine must already be configured; mass = empty + fuel is taken from
  // the params (state.mass_kg and state.fuel_kg are overwritten).
  AircraftStatus configure(const AirframeParams& airframe, const ControlConfig& control,
                           const AircraftState& initial) noexcept;
  void step(double dt_s, const AircraftCommand& cmd, PistonEngine& engine, const Atmosphere& atmosphere) noexcept;
  // Steady wind: the air mass's velocity over the ground, east and north.
  void set_wind(double east_mps, double north_mps) noexcept {
    wind_e_mps_ = east_mps;
    wind_n_mps_ = north_mps;
  }
  [[nodiscard]] double wind_east_mps() const noexcept { return wind_e_mps_; }
  [[nodiscard]] double wind_north_mps() const noexcept { return wind_n_mps_; }
  // Ground velocity (east, north) of the present state.
  [[nodiscard]] double ground_east_mps() const noexcept;
  [[nodiscard]] double ground_north_mps() const noexcept;

  [[nodiscard]] const AircraftState& state() const noexcept { return s_; }
  [[nodiscard]] const PerformanceNow& performance() const noexcept { return perf_; }
  [[nodiscard]] const AirframeParams& airframe() const noexcept { return af_; }
  [[nodiscard]] const ControlConfig& control() const noexcept { return ctl_; }

  // Truth-model performance helpers (used by the cruise policy and tests).
  [[nodiscard]] double drag_n(double rho, double v_mps, double load_factor, double mass_kg) const noexcept;
  [[nodiscard]] double thrust_n(double shaft_power_w, double v_mps) const noexcept;
  [[nodiscard]] double stall_speed_mps(double rho, double mass_kg, double load_factor) const noexcept;
  [[nodiscard]] double min_drag_speed_mps(double rho, double mass_kg) const noexcept;
  // Level-flight top speed with full throttle power `p_full_w` (bisection,
  // 80 iterations); 0 when level flight is impossible at any speed.
  [[nodiscard]] double max_level_speed_mps(double rho, double mass_kg, double p_full_w) const noexcept;

 private:
  AirframeParams af_{};
  ControlConfig ctl_{};
  AircraftState s_{};
  PerformanceNow perf_{};
  double v_floor_mps_ = 5.0;
  double speed_ref_mps_ = 0.0;
  bool climb_speed_mode_ = false;
  double wind_e_mps_ = 0.0;
  double wind_n_mps_ = 0.0;
};

}  // namespace sim_bus
