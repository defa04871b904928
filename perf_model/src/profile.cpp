// Profile validation: every field against a physical range, then the design
// point against the model.
#include "perf_model/profile.hpp"

#include "perf_model/atmosphere.hpp"
#include "perf_model/config.hpp"
#include "model_core.hpp"
#include "detmath/detmath.hpp"

namespace perf_model {

namespace {

// True when lo <= x <= hi (false for NaN).
constexpr bool in(double x, double lo, double hi) noexcept { return x >= lo && x <= hi; }
// True when lo < x <= hi (false for NaN).
constexpr bool in_open_low(double x, double lo, double hi) noexcept { return x > lo && x <= hi; }

constexpr double kSfcPerKgPerKwh = 1.0 / 3.6e6;  // kg/(kW h) -> kg/J
static_assert(kMaxAltitudeBands == 32, "update the band-layout message in to_string(ProfileStatus)");

}  // namespace

namespace model_core {

ProfileStatus validate_fields(const Profile& p) noexcept {
  const AirframeData& af = p.airframe;
  if (!in(af.mass_kg, 1.0, 20000.0)) return ProfileStatus::kBadAirframeMass;
  if (!in(af.wing_area_m2, 0.05, 500.0)) return ProfileStatus::kBadWingArea;
  // Physically plausible for a fixed-wing piston aircraft: C_D0 from a clean
  // sailplane (~0.006) to a draggy airframe with stores; K = 1/(pi e AR) from
  // AR 40 at e 0.95 to AR 2 at e 0.5; C_L,max up to heavy high-lift flaps.
  if (!in(af.cd0, 0.005, 0.2)) return ProfileStatus::kBadCd0;
  if (!in(af.k_induced, 0.005, 0.5)) return ProfileStatus::kBadInducedDrag;
  if (!in(af.cl_max, 0.5, 3.5)) return ProfileStatus::kBadClMax;
  if (!in(af.n_z_structural, 1.5, 15.0)) return ProfileStatus::kBadStructuralLimit;
  // From a 100 W model engine to above the largest piston aero engines (~3 MW).
  if (!in(p.engine.power_sl_w, 100.0, 5.0e6)) return ProfileStatus::kBadEnginePower;
  if (!in(p.engine.mass_kg, 0.1, 5000.0)) return ProfileStatus::kBadEngineMass;
  if (!in(p.engine.sfc_kg_per_j, 0.05 * kSfcPerKgPerKwh, 2.0 * kSfcPerKgPerKwh)) return ProfileStatus::kBadSfc;
  // No real propeller reaches 0.95; below 0.3 it is a unit slip (percent?).
  if (!in(p.propeller.efficiency, 0.3, 0.95)) return ProfileStatus::kBadPropellerEfficiency;
  if (!in(p.fuel.fraction, 0.0, 0.9)) return ProfileStatus::kBadFuelFraction;
  if (!in_open_low(p.cruise.speed_mps, 0.0, kMaxTrueAirspeedMps)) return ProfileStatus::kBadCruiseSpeed;
  if (p.cruise.policy != CruiseSpeedPolicy::kFixed && p.cruise.policy != CruiseSpeedPolicy::kFractionOfVmax) {
    return ProfileStatus::kBadCruisePolicy;
  }
  if (p.climb.policy != ClimbSpeedPolicy::kMinDrag && p.climb.policy != ClimbSpeedPolicy::kMinPower &&
      p.climb.policy != ClimbSpeedPolicy::kFixed) {
    return ProfileStatus::kBadClimbPolicy;
  }
  if (p.climb.policy == ClimbSpeedPolicy::kFixed && !in_open_low(p.climb.speed_mps, 0.0, kMaxTrueAirspeedMps)) {
    return ProfileStatus::kBadClimbSpeed;
  }
  if (!in(p.design.altitude_m, isa::kMinAltitudeM, isa::kMaxAltitudeM)) return ProfileStatus::kBadDesignAltitude;
  if (!in(p.design.isa_offset_k, -kMaxAbsIsaOffsetK, kMaxAbsIsaOffsetK)) return ProfileStatus::kBadDesignIsaOffset;
  if (!in(p.limits.min_segment_m, kMinSegmentM, kMaxSegmentM)) return ProfileStatus::kBadMinSegment;
  if (!in_open_low(p.limits.max_turn_rad, 0.0, detmath::kPi)) return ProfileStatus::kBadMaxTurn;
  const BandLayout& b = p.bands;
  if (b.count < 1 || b.count > kMaxAltitudeBands || !in_open_low(b.step_m, 0.0, isa::kMaxAltitudeM) ||
      !in(b.base_m, isa::kMinAltitudeM, isa::kMaxAltitudeM) ||
      !in(b.base_m + static_cast<double>(b.count) * b.step_m, isa::kMinAltitudeM, isa::kMaxAltitudeM)) {
    return ProfileStatus::kBadBandLayout;
  }
  const FallbackData& fb = p.fallback;
  if (!in(fb.max_climb_rad, 0.0, 0.5 * detmath::kPi - 1.0e-6) || !in(fb.max_turn_rad, 0.0, p.limits.max_turn_rad) ||
      !in(fb.climb_rate_mps, 0.0, 100.0) || !in(fb.range_m, 0.0, 1.0e8) || !in(fb.endurance_s, 0.0, 1.0e7)) {
    return ProfileStatus::kBadFallback;
  }
  if ((p.model.lapse != LapseLaw::kCorrected && p.model.lapse != LapseLaw::kPrinted) ||
      (p.model.design_lapse != LapseLaw::kCorrected && p.model.design_lapse != LapseLaw::kPrinted)) {
    return ProfileStatus::kBadLapseLaw;
  }
  return ProfileStatus::kOk;
}

}  // namespace model_core

ProfileStatus validate_profile(const Profile& profile) noexcept {
  const ProfileStatus s = model_core::validate_fields(profile);
  if (s != ProfileStatus::kOk) {
    return s;
  }
  double fraction = 0.0;
  ModelWork work{0U, 0U};
  return model_core::design_cruise_fraction(profile, fraction, work);
}

const char* to_string(ProfileStatus status) noexcept {
  // Constraints in the units of the TOML file, so the loader can quote them.
  switch (status) {
    case ProfileStatus::kOk: return "ok";
    case ProfileStatus::kBadAirframeMass: return "airframe mass must be in [1, 20000] kg";
    case ProfileStatus::kBadWingArea: return "wing area must be in [0.05, 500] m^2";
    case ProfileStatus::kBadCd0:
      return "zero-lift drag coefficient must be in [0.005, 0.2] (a clean sailplane to a draggy airframe)";
    case ProfileStatus::kBadInducedDrag:
      return "induced-drag factor must be in [0.005, 0.5] (1/(pi e AR): aspect ratio 40 to 2)";
    case ProfileStatus::kBadClMax: return "maximum lift coefficient must be in [0.5, 3.5]";
    case ProfileStatus::kBadStructuralLimit: return "structural load-factor limit must be in [1.5, 15]";
    case ProfileStatus::kBadEnginePower: return "sea-level engine power must be in [0.1, 5000] kW";
    case ProfileStatus::kBadEngineMass: return "engine mass must be in [0.1, 5000] kg";
    case ProfileStatus::kBadSfc: return "specific fuel consumption must be in [0.05, 2] kg/(kW h)";
    case ProfileStatus::kBadPropellerEfficiency: return "propeller efficiency must be in [0.3, 0.95]";
    case ProfileStatus::kBadFuelFraction: return "fuel fraction (fuel / take-off mass) must be in [0, 0.9]";
    case ProfileStatus::kBadCruiseSpeed: return "cruise speed must be in (0, 200] m/s";
    case ProfileStatus::kBadCruisePolicy: return "unknown cruise-speed policy";
    case ProfileStatus::kBadClimbPolicy: return "unknown climb-speed policy";
    case ProfileStatus::kBadClimbSpeed: return "fixed climb speed must be in (0, 200] m/s";
    case ProfileStatus::kBadDesignAltitude: return "design altitude must be in [-1000, 20000] m";
    case ProfileStatus::kBadDesignIsaOffset: return "design ISA offset must be in [-60, 60] K";
    case ProfileStatus::kBadMinSegment:
      return "minimum segment length must be in [1, 1e5] m (the planner's supported range)";
    case ProfileStatus::kBadMaxTurn: return "maximum turn angle must be in (0, 180] deg";
    case ProfileStatus::kBadBandLayout:
      return "band layout: count in [1, 32], step in (0, 20000] m, every band inside [-1000, 20000] m";
    case ProfileStatus::kBadFallback:
      return "fallback: climb angle in [0, 90) deg, turn angle in [0, max turn], climb rate in [0, 100] m/s, "
             "range and endurance >= 0";
    case ProfileStatus::kBadLapseLaw: return "unknown lapse law";
    case ProfileStatus::kDesignNotFlyable:
      return "no steady level flight at the design point (take-off mass, full throttle)";
    case ProfileStatus::kCruiseAboveVmax:
      return "cruise speed must be below the full-throttle top speed at the design point (policy fraction_of_vmax)";
    case ProfileStatus::kDesignImplausible:
      return "the model's full-throttle top speed at the design point is at or above Mach 0.5: not a piston "
             "propeller aircraft (check drag, power and mass)";
  }
  return "unknown profile status";
}

const char* to_string(LapseLaw law) noexcept {
  switch (law) {
    case LapseLaw::kCorrected: return "corrected";
    case LapseLaw::kPrinted: return "printed";
  }
  return "unknown";
}

const char* to_string(CruiseSpeedPolicy policy) noexcept {
  switch (policy) {
    case CruiseSpeedPolicy::kFixed: return "fixed";
    case CruiseSpeedPolicy::kFractionOfVmax: return "fraction_of_vmax";
  }
  return "unknown";
}

const char* to_string(ClimbSpeedPolicy policy) noexcept {
  switch (policy) {
    case ClimbSpeedPolicy::kMinDrag: return "min_drag";
    case ClimbSpeedPolicy::kMinPower: return "min_power";
    case ClimbSpeedPolicy::kFixed: return "fixed";
  }
  return "unknown";
}

}  // namespace perf_model
