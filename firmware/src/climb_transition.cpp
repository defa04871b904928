// Climb transition (climb_transition.hpp has the formulas).
#include "firmware/climb_transition.hpp"

#include <cmath>

#include "detmath/detmath.hpp"
#include "perf_model/atmosphere.hpp"
#include "planner/det_math.hpp"

namespace firmware {

using detmath::finite;

bool valid(const ClimbTransitionConfig& c) noexcept {
  return finite(c.speed_change_rate_mps2) && c.speed_change_rate_mps2 > 0.0 && finite(c.speed_settle_s) &&
         c.speed_settle_s >= 0.0 && c.speed_settle_s <= 120.0 && finite(c.min_speed_excess_mps) &&
         c.min_speed_excess_mps >= 0.0 && finite(c.tolerance_m) && c.tolerance_m >= 0.0;
}

const char* to_string(TransitionStatus s) noexcept {
  switch (s) {
    case TransitionStatus::kOk: return "ok";
    case TransitionStatus::kDisabled: return "disabled";
    case TransitionStatus::kNoAirspeed: return "no live true airspeed";
    case TransitionStatus::kNoModel: return "no model climb speed or power";
    case TransitionStatus::kAtClimbSpeed: return "at climb speed";
  }
  return "unknown";
}

ClimbTransition make_climb_transition(const perf_model::Profile& profile,
                                      const perf_model::FlightLimits& limits, double tas_mps,
                                      double min_segment_m, double climb_margin_rad,
                                      const ClimbTransitionConfig& cfg) noexcept {
  ClimbTransition t;
  t.speed_mps = tas_mps;
  t.climb_speed_mps = limits.climb_speed_mps;
  if (!cfg.enabled) {
    t.status = TransitionStatus::kDisabled;
    return t;
  }
  if (!finite(tas_mps) || !(tas_mps > 1.0)) {
    t.status = TransitionStatus::kNoAirspeed;
    return t;
  }
  const double v_climb = limits.climb_speed_mps;
  const double power_w = limits.available_power_w;
  const double rho = limits.density_kg_m3;
  const double mass_kg = limits.mass_kg;
  if (limits.is_fallback || !finite(v_climb) || !(v_climb > 0.0) || !finite(power_w) || !finite(rho) ||
      !(rho > 0.0) || !finite(mass_kg) || !(mass_kg > 0.0)) {
    t.status = TransitionStatus::kNoModel;
    return t;
  }
  if (tas_mps < v_climb + cfg.min_speed_excess_mps) {
    t.status = TransitionStatus::kAtClimbSpeed;
    return t;
  }
  // Steady climb gradient at the present speed, formula (10) with L = W.
  const perf_model::AirframeData& af = profile.airframe;
  const double w_n = mass_kg * perf_model::isa::kGravityMps2;
  const double rho_s = rho * af.wing_area_m2;
  const double v = tas_mps;
  const double drag_n = 0.5 * rho_s * af.cd0 * v * v + 2.0 * af.k_induced * w_n * w_n / (rho_s * v * v);
  double sin_g = (profile.propeller.efficiency * (power_w > 0.0 ? power_w : 0.0) / v - drag_n) / w_n;
  sin_g = sin_g < 0.0 ? 0.0 : (sin_g > 0.99 ? 0.99 : sin_g);
  const double tan_g = sin_g / std::sqrt(1.0 - sin_g * sin_g);
  const double tan_m = planner::det::tan(climb_margin_rad > 0.0 ? climb_margin_rad : 0.0);
  const double tan_lead = (tan_g - tan_m) / (1.0 + tan_g * tan_m);
  t.tan_lead_climb = tan_lead > 0.0 ? tan_lead : 0.0;
  const double t_lead_s = (v - v_climb) / cfg.speed_change_rate_mps2 + cfg.speed_settle_s;
  const double length_m = v * t_lead_s;
  // At least l_min (every segment's 3-D length), with room for rounding.
  const double l_min = min_segment_m * (1.0 + 1e-6) + 1e-3;
  t.length_m = length_m > l_min ? length_m : l_min;
  t.status = TransitionStatus::kOk;
  return t;
}

double rise_above_envelope_m(const AppRoute& route, double tan_climb, double length_m) noexcept {
  if (route.count < 2U) {
    return 0.0;
  }
  const planner::Vec3& p0 = route.points[0];
  double worst = -1e300;
  double d = 0.0;  // horizontal distance to points[i]
  for (std::size_t i = 1; i < route.count && i < AppRoute::kCapacity; ++i) {
    const planner::Vec3& a = route.points[i - 1];
    const planner::Vec3& b = route.points[i];
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    const double h = std::sqrt(dx * dx + dy * dy);
    if (d + h >= length_m) {
      // The envelope's end falls on this segment.
      const double f = h > 0.0 ? (length_m - d) / h : 1.0;
      const double z = a.z() + (b.z() - a.z()) * f;
      const double excess = z - (p0.z() + length_m * tan_climb);
      return excess > worst ? excess : worst;
    }
    d += h;
    const double excess = b.z() - (p0.z() + d * tan_climb);
    worst = excess > worst ? excess : worst;
  }
  return worst;
}

}  // namespace firmware
