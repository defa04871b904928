#pragma once
// Aircraft profile: everything the performance model needs to know about one
// airframe + engine + propeller installation, as a plain aggregate in SI
// units. Filled at init (host tools and the Linux flight process read it from
// TOML with uavcfg::load_profile; an MCU image can hold it as a constant) and
// then only read. validate_profile() checks every field and the design point.
#include <cstdint>
#include <type_traits>

namespace perf_model {

// Altitude/temperature lapse of full-throttle piston power, seed formula (8).
//   kCorrected: P_H/P_0 = 1.11 (p/p0) sqrt(T0/T) - 0.11   (charge mass flow ~ p/sqrt(T); default)
//   kPrinted:   P_H/P_0 = 1.11 (p/p0) sqrt(T/T0) - 0.11   (as printed; power rises on a hot day)
enum class LapseLaw : std::uint8_t { kCorrected, kPrinted };

// Speed at which the turn limits (21)-(25) are evaluated when no live true
// airspeed is known, and the cap on a live airspeed.
//   kFixed:          the profile's cruise speed v_c at every condition (the seed's literal reading).
//   kFractionOfVmax: k * v_max(condition), k = v_c / v_max(design point), so the design
//                    point reproduces v_c exactly and the speed follows the available power.
enum class CruiseSpeedPolicy : std::uint8_t { kFixed, kFractionOfVmax };

// Speed at which theta_max (10)-(11) is evaluated.
//   kMinDrag:  v_md, where the seed says the excess thrust is largest (default).
//   kMinPower: v_mp.
//   kFixed:    ClimbData::speed_mps (raised to the stall speed if below it).
enum class ClimbSpeedPolicy : std::uint8_t { kMinDrag, kMinPower, kFixed };

struct AirframeData {
  double mass_kg = 0.0;     // m_af: airframe + payload + systems, without engine and fuel
  double wing_area_m2 = 0.0; // S
  double cd0 = 0.0;         // zero-lift drag coefficient C_D0
  double k_induced = 0.0;   // induced-drag factor K_D in C_D = C_D0 + K_D C_L^2
  double cl_max = 0.0;      // maximum lift coefficient (stall, turn load-factor cap)
  double n_z_structural = 0.0; // structural load-factor limit (turn cap)
};

struct EngineData {
  double power_sl_w = 0.0;  // P_0: full-throttle shaft power at sea level ISA
  double mass_kg = 0.0;     // installed engine mass
  double sfc_kg_per_j = 0.0; // specific fuel consumption c (kg per joule of shaft work)
};

struct PropellerData {
  double efficiency = 0.0;  // eta, constant with speed (seed formula (6))
};

struct FuelData {
  double fraction = 0.0;    // f = take-off fuel mass / take-off mass (all of it usable)
};

struct CruiseData {
  double speed_mps = 0.0;       // v_c at the design point
  CruiseSpeedPolicy policy{};
};

struct ClimbData {
  ClimbSpeedPolicy policy{};
  double speed_mps = 0.0;       // used only with ClimbSpeedPolicy::kFixed
};

struct DesignPoint {
  double altitude_m = 0.0;      // pressure altitude of the design point (the fit's 1000 m)
  double isa_offset_k = 0.0;    // temperature offset of the design day (0 = ISA)
};

struct PlanningData {
  double min_segment_m = 0.0;   // l_min of (23): shortest route segment
  double max_turn_rad = 0.0;    // clamp on beta_max (90 deg: beta <= 90 deg needs r >= l_min/pi)
};

// Band i covers [base_m + i step_m, base_m + (i + 1) step_m].
struct BandLayout {
  double base_m = 0.0;          // pressure altitude of band 0's lower edge
  double step_m = 0.0;          // spacing between bands
  std::uint8_t count = 0;       // 1..kMaxAltitudeBands
};

// Conservative limits used when telemetry is stale or invalid (make_fallback_limits).
struct FallbackData {
  double max_climb_rad = 0.0;
  double max_turn_rad = 0.0;    // r_min follows from (23)-(24): r = l_min / (2 beta)
  double climb_rate_mps = 0.0;
  double range_m = 0.0;
  double endurance_s = 0.0;
};

struct ModelOptions {
  LapseLaw lapse{};       // law used for every prediction
  // Law under which the design point (v_c, the fit) is defined: used only for
  // the design-point check and the kFractionOfVmax fraction, so switching
  // `lapse` for a comparison keeps the airframe's cruise fraction. The loader
  // sets both from [model] lapse.
  LapseLaw design_lapse{};
};

struct Profile {
  AirframeData airframe{};
  EngineData engine{};
  PropellerData propeller{};
  FuelData fuel{};
  CruiseData cruise{};
  ClimbData climb{};
  DesignPoint design{};
  PlanningData limits{};
  BandLayout bands{};
  FallbackData fallback{};
  ModelOptions model{};
};
// Every member has a zero default (issue 13); still a plain aggregate
// (designated initialisers, constexpr profiles such as the MCU workload's).
static_assert(std::is_aggregate_v<Profile> && std::is_trivially_copyable_v<Profile>);

// One named status per field that can be wrong (the loader maps each to its
// TOML key), plus the checks that need the model.
enum class ProfileStatus : std::uint8_t {
  kOk,
  kBadAirframeMass,
  kBadWingArea,
  kBadCd0,
  kBadInducedDrag,
  kBadClMax,
  kBadStructuralLimit,
  kBadEnginePower,
  kBadEngineMass,
  kBadSfc,
  kBadPropellerEfficiency,
  kBadFuelFraction,
  kBadCruiseSpeed,
  kBadCruisePolicy,
  kBadClimbPolicy,
  kBadClimbSpeed,
  kBadDesignAltitude,
  kBadDesignIsaOffset,
  kBadMinSegment,
  kBadMaxTurn,
  kBadBandLayout,        // step <= 0, count 0 or > kMaxAltitudeBands, a band reaches outside the ISA range
  kBadFallback,
  kBadLapseLaw,
  kDesignNotFlyable,     // no steady level flight at the design point at take-off mass
  kCruiseAboveVmax,      // kFractionOfVmax needs v_c < v_max(design point)
  kDesignImplausible,    // full-throttle top speed at the design point at or above Mach 0.5
};

[[nodiscard]] ProfileStatus validate_profile(const Profile& profile) noexcept;
[[nodiscard]] const char* to_string(ProfileStatus status) noexcept;
[[nodiscard]] const char* to_string(LapseLaw law) noexcept;
[[nodiscard]] const char* to_string(CruiseSpeedPolicy policy) noexcept;
[[nodiscard]] const char* to_string(ClimbSpeedPolicy policy) noexcept;

// Derived masses (the profile's mass model, docs/performance-model.md assumption A6).
[[nodiscard]] constexpr double dry_mass_kg(const Profile& p) noexcept {
  return p.airframe.mass_kg + p.engine.mass_kg;
}
[[nodiscard]] constexpr double takeoff_mass_kg(const Profile& p) noexcept {
  return dry_mass_kg(p) / (1.0 - p.fuel.fraction);
}
[[nodiscard]] constexpr double fuel_capacity_kg(const Profile& p) noexcept {
  return takeoff_mass_kg(p) * p.fuel.fraction;
}

}  // namespace perf_model
