#pragma once
// Engine-out glide performance from the seed's drag polar, at the live mass,
// pressure and temperature (issue 11). Flight code, no heap.
//
// With the engine out the aircraft glides at the minimum-drag lift
// coefficient C_L,md = sqrt(C_D0 / K_D), where L/D is the polar's best,
//   E_max = 1 / (2 sqrt(C_D0 K_D))          (about 10 for the seed airframe),
// the glide path angle is gamma = atan(1 / E_max) below the horizon, and in
// the steady glide L = W cos(gamma), so the best-glide speed (TAS) is
//   v_bg = sqrt(2 W cos(gamma) / (rho S C_L,md))   (v_md sqrt(cos gamma)),
// with the sink rate v_bg sin(gamma) and the ground speed in still air
// v_bg cos(gamma). A gliding turn at bank phi (the autopilot's glide bank
// limit, capped by C_L,max and the structural load factor at v_bg) has
// n = 1 / cos(phi), radius r = v_h^2 / (g tan(phi)) and sinks at D v / W with
// D = D0 + n^2 Dt (D0 = Dt = W / (2 E_max) at C_L,md), so it loses
//   h_turn = (D v / W) (r / v_h)   per radian of heading change,
// the whole height cost of the turn (not added to a straight leg's).
// Density and mass as compute_limits (performance_model.hpp): the pressure
// from static_pressure_pa (else altitude_m), the temperature from oat_k (else
// ISA + isa_offset_k), the mass from mass_kg / fuel_kg. The airspeed, the
// measured power and the health factor play no part.
//
// Cost: a few sqrt and divisions, one deterministic sine/cosine polynomial;
// bit-identical on every target (no libm). No loops.
#include <cstdint>

#include "perf_model/performance_model.hpp"
#include "perf_model/profile.hpp"

namespace perf_model {

enum class GlideStatus : std::uint8_t {
  kOk = 0,
  kInvalidProfile,  // validate_profile failed
  kInvalidInput,    // a condition field out of range (input_fault names it)
  kInvalidBank,     // bank limit not in (0, 75] deg
};
[[nodiscard]] const char* to_string(GlideStatus s) noexcept;

struct GlidePerformance {
  GlideStatus status = GlideStatus::kInvalidInput;
  InputFault input_fault = InputFault::kNone;
  double mass_kg = 0.0;
  double density_kg_m3 = 0.0;
  double glide_ratio = 0.0;           // E_max: horizontal distance per height lost, still air
  double glide_path_angle_rad = 0.0;  // gamma > 0: below the horizon
  double best_glide_speed_mps = 0.0;  // v_bg, true airspeed
  double horizontal_speed_mps = 0.0;  // v_bg cos(gamma)
  double sink_rate_mps = 0.0;         // v_bg sin(gamma) > 0
  double stall_speed_mps = 0.0;       // 1 g
  double bank_limit_rad = 0.0;        // the glide bank limit after the lift and structure caps
  double turn_load_factor = 1.0;      // 1 / cos(bank)
  double turn_radius_m = 0.0;         // at best-glide speed and the bank limit
  double turn_sink_rate_mps = 0.0;
  double height_per_rad_m = 0.0;      // height lost per radian of heading change in the turn
  double height_per_deg_m = 0.0;
};

// Glide performance at `condition` with the autopilot's glide bank limit
// `bank_limit_rad`. Writes every field of `out`; returns out.status.
GlideStatus glide_performance(const Profile& profile, const FlightCondition& condition, double bank_limit_rad,
                              GlidePerformance& out) noexcept;

}  // namespace perf_model
