#pragma once
// FlightLimits: what the engine allows now (seed formulas (3)-(33) on the
// measured air) plus a fixed-capacity table per altitude band. A plain value:
// fixed size, no pointers, copyable into the planner's own limits type.
#include <array>
#include <cstdint>
#include <type_traits>

#include "perf_model/config.hpp"

namespace perf_model {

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
  double altitude_m = 0.0;     // pressure altitude of the band's lower edge
  double theta_max_rad = 0.0;  // (11) at the climb speed
  double beta_max_rad = 0.0;   // (25) at the policy's cruise speed, clamped
  double r_min_m = 0.0;        // (22); kNoTurnRadiusM without a sustained turn
  double climb_rate_max_mps = 0.0; // (14)
  bool sustained_turn = false;
};

// Work done by one compute_limits() call (for cost bounds in tests).
struct ModelWork {
  std::uint32_t point_evaluations = 0;
  std::uint32_t root_iterations = 0;
};

struct FlightLimits {
  LimitsStatus status{};
  InputFault input_fault{};
  bool is_fallback = false;    // values come from the [fallback] table, not the model

  // Condition actually used (NaN in a fallback value: not available).
  double pressure_altitude_m = 0.0;
  double static_pressure_pa = 0.0;
  double oat_k = 0.0;
  double isa_offset_k = 0.0;   // OAT - ISA(pressure altitude): the dT used for every band
  double density_kg_m3 = 0.0;
  double mass_kg = 0.0;
  double fuel_kg = 0.0;
  double turn_airspeed_mps = 0.0; // speed of (21)-(25) (0 with kFractionOfVmax when no level flight is possible)
  double cruise_speed_mps = 0.0; // the policy's cruise speed at this condition (cap on live TAS)
  double climb_speed_mps = 0.0; // speed of theta_max

  // Power.
  double model_power_w = 0.0;  // P_0 * lapse (8) at this condition
  double health_factor = 0.0;  // measured / model, 1 when no measurement
  bool health_clamped = false; // the ratio was below kMinHealthFactor
  double available_power_w = 0.0; // model_power_w * health_factor: used for every prediction

  // Climb (9)-(14).
  double theta_max_rad = 0.0;  // (11): (eta P / v - D(L = G)) / G at climb_speed_mps, >= 0
  double theta_max_exact_rad = 0.0; // same speed, induced drag with L = G cos(theta)
  double theta_best_rad = 0.0; // max over v >= v_stall of the excess thrust (level drag)
  double theta_best_speed_mps = 0.0;
  double climb_rate_max_mps = 0.0; // (14) at max(v_mp, v_stall), >= 0
  bool climb_possible = false;

  // Turn (15)-(25) at turn_airspeed_mps.
  double n_z_max = 0.0;        // min(thrust (21), C_L,max, structural); may be < 1
  TurnLimit n_z_limit{};
  double r_min_m = 0.0;        // (22); kNoTurnRadiusM when !sustained_turn
  double beta_max_rad = 0.0;   // (25) clamped to the profile's max turn; 0 when !sustained_turn
  bool sustained_turn = false;

  // Mission (26)-(33) from the current mass and fuel.
  double min_segment_m = 0.0;  // l_min
  double range_m = 0.0;        // (31) SI Breguet at L/D = E_max (0 if level flight at v_md is impossible)
  double endurance_s = 0.0;    // (32) range_m / v_mp
  double endurance_breguet_s = 0.0; // Breguet endurance at C_L* (0 if level flight at v_mp is impossible)

  // Characteristic speeds (true airspeed) at this condition and mass.
  double v_stall_mps = 0.0;
  double v_md_mps = 0.0;
  double v_mp_mps = 0.0;
  double v_max_mps = 0.0;      // full-throttle top speed; 0 when no level flight is possible
  bool level_flight = false;

  std::array<BandLimits, kMaxAltitudeBands> bands{};
  std::uint8_t band_count = 0;
  double band_base_m = 0.0;
  double band_step_m = 0.0;

  ModelWork work{};
};
// Every member has a zero default (issue 13), so a FlightLimits is never read
// uninitialised; it stays a plain aggregate that is copied as bytes, and an
// object with static storage stays constant-initialised to zero (.bss).
static_assert(std::is_aggregate_v<FlightLimits> && std::is_trivially_copyable_v<FlightLimits>);

[[nodiscard]] const char* to_string(LimitsStatus status) noexcept;
[[nodiscard]] const char* to_string(InputFault fault) noexcept;
[[nodiscard]] const char* to_string(TurnLimit limit) noexcept;

}  // namespace perf_model
