// Limits hysteresis, replan reasons, airspeed filter.
#include "firmware/replan_policy.hpp"

#include "detmath/detmath.hpp"

namespace firmware {

namespace {

using detmath::finite;

// |a - b| > tol, with any NaN counting as "beyond".
bool beyond(double a, double b, double tol) noexcept {
  const double d = a - b;
  if (d != d) {
    return true;
  }
  return (d < 0.0 ? -d : d) > tol;
}

}  // namespace

bool valid(const LimitsHysteresis& h) noexcept {
  return finite(h.theta_rad) && h.theta_rad >= 0.0 && finite(h.beta_rad) && h.beta_rad >= 0.0 &&
         finite(h.min_segment_m) && h.min_segment_m >= 0.0 && finite(h.range_fraction) && h.range_fraction >= 0.0 &&
         h.range_fraction < 1.0;
}

std::size_t band_index(const planner::Limits& l, double z_m) noexcept {
  if (l.band_count <= 1U) {
    return 0;  // also no division by a step of 0 (scalar limits)
  }
  return detmath::band_index((z_m - l.band_base_m) / l.band_step_m, l.band_count);
}

bool limits_differ(const planner::Limits& now, const planner::Limits& ref, const LimitsHysteresis& h, double z_lo_m,
                   double z_hi_m) noexcept {
  if (now.band_count != ref.band_count || now.band_count > planner::kMaxLimitBands) {
    return true;
  }
  if (now.band_count == 0U) {
    if (beyond(now.theta_max_rad, ref.theta_max_rad, h.theta_rad) ||
        beyond(now.beta_max_rad, ref.beta_max_rad, h.beta_rad)) {
      return true;
    }
  } else {
    // A different layout maps altitudes to other bands: compare nothing, it changed.
    if (now.band_base_m != ref.band_base_m || now.band_step_m != ref.band_step_m) {
      return true;
    }
    const std::size_t lo = band_index(now, z_lo_m);
    const std::size_t hi = band_index(now, z_hi_m);
    for (std::size_t b = lo; b <= hi && b < now.band_count; ++b) {
      if (beyond(now.bands[b].theta_max_rad, ref.bands[b].theta_max_rad, h.theta_rad) ||
          beyond(now.bands[b].beta_max_rad, ref.bands[b].beta_max_rad, h.beta_rad)) {
        return true;
      }
    }
  }
  if (beyond(now.min_segment_m, ref.min_segment_m, h.min_segment_m)) {
    return true;
  }
  const double range_tol = h.range_fraction * ref.range_m;
  return beyond(now.range_m, ref.range_m, range_tol < 0.0 ? 0.0 : range_tol);
}

const char* replan_reason_name(std::size_t bit_index) noexcept {
  switch (bit_index) {
    case 0: return "start_of_flight";
    case 1: return "new_goal";
    case 2: return "limits_changed";
    case 3: return "route_violates_limits";
    case 4: return "fallback_entered";
    case 5: return "fallback_left";
    case 6: return "operator_request";
    case 7: return "retry";
    case 8: return "engine_restored";
    default: break;
  }
  return "unknown";
}

hal::native::ReplanReason to_bus_reason(std::uint16_t mask) noexcept {
  using hal::native::ReplanReason;
  namespace r = replan_reason;
  if ((mask & r::kStartOfFlight) != 0U) {
    return ReplanReason::kStartOfFlight;
  }
  if ((mask & r::kNewGoal) != 0U) {
    return ReplanReason::kNewGoal;
  }
  if ((mask & r::kRouteViolates) != 0U) {
    return ReplanReason::kRouteViolatesLimits;
  }
  if ((mask & r::kFallbackEntered) != 0U) {
    return ReplanReason::kFallbackEntered;
  }
  if ((mask & (r::kLimitsChanged | r::kFallbackLeft | r::kRetry | r::kEngineRestored)) != 0U) {
    return ReplanReason::kLimitsChanged;
  }
  if ((mask & r::kOperatorRequest) != 0U) {
    return ReplanReason::kOperatorRequest;
  }
  return ReplanReason::kLimitsChanged;
}

double LowPassFilter::update(double x, std::uint64_t t_ns) noexcept {
  if (!finite(x)) {
    reset();
    return y_;
  }
  if (has_ && t_ns == last_ns_) {
    return y_;  // the same sample again
  }
  if (!has_ || t_ns < last_ns_ || t_ns - last_ns_ > reset_after_ns_ || !(tau_s_ > 0.0)) {
    has_ = true;
    y_ = x;
    last_ns_ = t_ns;
    return y_;
  }
  const double dt_s = static_cast<double>(t_ns - last_ns_) * 1e-9;
  const double a = dt_s / (tau_s_ + dt_s);
  y_ += a * (x - y_);
  last_ns_ = t_ns;
  return y_;
}

namespace {
double shrink(double limit_rad, double by_rad) noexcept {
  const double half = 0.5 * limit_rad;
  return by_rad < half ? limit_rad - by_rad : half;
}
}  // namespace

bool valid(const PlanningMargin& m) noexcept {
  // Written so that NaN fails.
  return m.theta_rad >= 0.0 && m.theta_rad < 0.5 && m.beta_rad >= 0.0 && m.beta_rad < 1.0;
}

planner::Limits with_planning_margin(const planner::Limits& now, const PlanningMargin& m) noexcept {
  planner::Limits out = now;
  out.theta_max_rad = shrink(now.theta_max_rad, m.theta_rad);
  out.beta_max_rad = shrink(now.beta_max_rad, m.beta_rad);
  const std::size_t n = now.band_count <= planner::kMaxLimitBands ? now.band_count : planner::kMaxLimitBands;
  for (std::size_t i = 0; i < n; ++i) {
    out.bands[i].theta_max_rad = shrink(now.bands[i].theta_max_rad, m.theta_rad);
    out.bands[i].beta_max_rad = shrink(now.bands[i].beta_max_rad, m.beta_rad);
  }
  return out;
}

}  // namespace firmware
