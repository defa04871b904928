#pragma once
// FlightLimits: what the engine allows now (seed formulas (3)-(33) on the
// measured air) plus a fixed-capacity table per altitude band. A plain value:
// fixed size, no pointers, copyable into the planner's own limits type.
#include <array>
#include <cstdint>

#include "engine_monitor/config.hpp"

namespace engine_monitor {

// Most severe condition first wins: kInvalidProfile > kInvalidInput >
// kImplausible > kNoClimb > kNoSustainedTurn > kFallback > kOk.
enum class LimitsStatus : std::uint8_t {
  kOk,
  kNoSustainedTurn,  // at the turn airspeed no load factor > 1 can be sustained: beta 0, r_min sentinel
  kNoClimb,          // no positive excess thrust at the climb speed or no excess power at v_y
  kFallback,         // conservative [fallback] table (make_fallback_limits), not a model result
  kInvalidInput,     // a FlightCondition field is NaN where required, negative or out of range
  kInvalidProfile,   // validate_profile() failed; every limit is the most restrictive value
  // The model's result at this condition is physically implausible (top speed
  // at or above kMaxPlausibleMach): every limit is the most restrictive value,
  // v_max_mps and the condition say why. Not usable by the planner.
  kImplausible,
};

// Which input made compute_limits() return kInvalidInput.
enum class InputFault : std::uint8_t {
  kNone,
  kNoAltitudeSource,  // static_pressure_pa and altitude_m both NaN
  kStaticPressure,
  kAltitude,
  kOat,               // OAT out of range, or |OAT - ISA| > kMaxAbsIsaOffsetK
  kIsaOffset,
  kAirspeed,
  kMass,
  kFuel,
  kMeasuredPower,     // negative, infinite, or health factor above kMaxHealthFactor
};

// What capped n_z,max in (21).
enum class TurnLimit : std::uint8_t {
  kNone,        // no sustained turn
  kThrust,      // (21): available thrust
  kLift,        // C_L,max: q S C_L,max / W
  kStructure,   // structural n_z limit
  kTable,       // fallback table value (no model evaluation)
};

// Band i covers pressure altitudes [altitude_m, altitude_m + band_step_m]
// (altitude_m = band_base_m + i * band_step_m) and holds the most restrictive
// value of its two edges, so it is valid over the whole band (the limits are
// monotone in altitude at a constant dT; tests check the interior).
struct BandLimits {
  double altitude_m;           // pressure altitude of the band's lower edge
  double theta_max_rad;        // (11) at the climb speed
  double beta_max_rad;         // (25) at the policy's cruise speed, clamped
  double r_min_m;              // (22); kNoTurnRadiusM without a sustained turn
  double climb_rate_max_mps;   // (14)
  bool sustained_turn;
};

// Work done by one compute_limits() call (for cost bounds in tests).
struct ModelWork {
  std::uint32_t point_evaluations;
  std::uint32_t root_iterations;
};

struct FlightLimits {
  LimitsStatus status;
  InputFault input_fault;
  bool is_fallback;            // values come from the [fallback] table, not the model

  // Condition actually used (NaN in a fallback value: not available).
  double pressure_altitude_m;
  double static_pressure_pa;
  double oat_k;
  double isa_offset_k;         // OAT - ISA(pressure altitude): the dT used for every band
  double density_kg_m3;
  double mass_kg;
  double fuel_kg;
  double turn_airspeed_mps;    // speed of (21)-(25) (0 with kFractionOfVmax when no level flight is possible)
  double cruise_speed_mps;     // the policy's cruise speed at this condition (cap on live TAS)
  double climb_speed_mps;      // speed of theta_max

  // Power.
  double model_power_w;        // P_0 * lapse (8) at this condition
  double health_factor;        // measured / model, 1 when no measurement
  bool health_clamped;         // the ratio was below kMinHealthFactor
  double available_power_w;    // model_power_w * health_factor: used for every prediction

  // Climb (9)-(14).
  double theta_max_rad;        // (11): (eta P / v - D(L = G)) / G at climb_speed_mps, >= 0
  double theta_max_exact_rad;  // same speed, induced drag with L = G cos(theta)
  double theta_best_rad;       // max over v >= v_stall of the excess thrust (level drag)
  double theta_best_speed_mps;
  double climb_rate_max_mps;   // (14) at max(v_mp, v_stall), >= 0
  bool climb_possible;

  // Turn (15)-(25) at turn_airspeed_mps.
  double n_z_max;              // min(thrust (21), C_L,max, structural); may be < 1
  TurnLimit n_z_limit;
  double r_min_m;              // (22); kNoTurnRadiusM when !sustained_turn
  double beta_max_rad;         // (25) clamped to the profile's max turn; 0 when !sustained_turn
  bool sustained_turn;

  // Mission (26)-(33) from the current mass and fuel.
  double min_segment_m;        // l_min
  double range_m;              // (31) SI Breguet at L/D = E_max (0 if level flight at v_md is impossible)
  double endurance_s;          // (32) range_m / v_mp
  double endurance_breguet_s;  // Breguet endurance at C_L* (0 if level flight at v_mp is impossible)

  // Characteristic speeds (true airspeed) at this condition and mass.
  double v_stall_mps;
  double v_md_mps;
  double v_mp_mps;
  double v_max_mps;            // full-throttle top speed; 0 when no level flight is possible
  bool level_flight;

  std::array<BandLimits, kMaxAltitudeBands> bands;
  std::uint8_t band_count;
  double band_base_m;
  double band_step_m;

  ModelWork work;
};

[[nodiscard]] const char* to_string(LimitsStatus status) noexcept;
[[nodiscard]] const char* to_string(InputFault fault) noexcept;
[[nodiscard]] const char* to_string(TurnLimit limit) noexcept;

}  // namespace engine_monitor
