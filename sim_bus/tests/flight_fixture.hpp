#pragma once
// Shared set-up for the closed-loop flight tests: the seed's UAV1 (Fit B of
// docs/performance-model.md A.7) as truth airframe and engine, and an independent
// implementation of the drag polar / thrust relations to check against.
#include <cmath>

#include "sim_bus/aircraft.hpp"
#include "sim_bus/atmosphere.hpp"
#include "sim_bus/engine.hpp"

namespace flight_fixture {

inline constexpr double kG = 9.80665;

inline sim_bus::AirframeParams uav1_airframe() {
  sim_bus::AirframeParams a;
  const double dry = 86.0 + 25.5;
  const double f = 0.039926;
  a.mass_empty_kg = dry;
  a.fuel_mass_kg = dry / (1.0 - f) * f;
  a.wing_area_m2 = 5.75;
  a.cd0 = 0.033;
  a.k_induced = 0.075;
  a.cl_max = 1.4;
  a.n_struct_max = 3.8;
  a.prop_efficiency = 0.746971;
  return a;
}

inline sim_bus::EngineParams uav1_engine() {
  sim_bus::EngineParams e;
  e.rated_power_w = 22000.0;
  e.sfc_kg_per_j = 0.394 / 3.6e6;
  e.cooling_reference_speed_mps = 50.0;
  return e;
}

// Independent polar: drag at load factor n, the textbook way (CL first).
inline double polar_drag_n(double rho, double v, double n, double mass_kg) {
  const double q = 0.5 * rho * v * v;
  const double cl = n * mass_kg * kG / (q * 5.75);
  return q * 5.75 * (0.033 + 0.075 * cl * cl);
}

struct Rig {
  sim_bus::Atmosphere atmo;
  sim_bus::PistonEngine engine;
  sim_bus::Aircraft aircraft;

  Rig(double e, double n, double u, double heading_rad, double v_mps, double isa_offset_k = 0.0) {
    sim_bus::AtmosphereConfig ac;
    ac.isa_offset_k = isa_offset_k;
    (void)atmo.configure(ac);
    (void)engine.configure(uav1_engine(), atmo.at(u), v_mps, 0.6);
    sim_bus::AircraftState s;
    s.e_m = e;
    s.n_m = n;
    s.u_m = u;
    s.heading_rad = heading_rad;
    s.airspeed_mps = v_mps;
    (void)aircraft.configure(uav1_airframe(), sim_bus::ControlConfig{}, s);
  }
  void step(const sim_bus::AircraftCommand& c, double dt = 0.02) { aircraft.step(dt, c, engine, atmo); }
  [[nodiscard]] const sim_bus::AircraftState& s() const { return aircraft.state(); }
};

}  // namespace flight_fixture
