#include "planner/limits.hpp"

#include "planner/det_math.hpp"
#include "planner/supported_ranges.hpp"
#include "planner/world.hpp"

namespace planner {

const char* to_string(LimitsStatus s) noexcept {
  switch (s) {
    case LimitsStatus::kOk: return "ok";
    case LimitsStatus::kInvalidClimb: return "invalid climb limit (theta_max must be in [0, 90) deg)";
    case LimitsStatus::kInvalidTurn: return "invalid turn limit (beta_max must be in [0, 180] deg)";
    case LimitsStatus::kInvalidSegment: return "invalid minimum segment length (must be in [1, 1e5] m)";
    case LimitsStatus::kInvalidRange: return "invalid range (must be > 0)";
    case LimitsStatus::kInvalidBands: return "invalid altitude band table";
  }
  return "unknown";
}

namespace {
bool valid_theta(double t) noexcept { return det::finite(t) && t >= 0.0 && t < det::kPi / 2.0; }
bool valid_beta(double b) noexcept { return det::finite(b) && b >= 0.0 && b <= det::kPi; }

double tan_with_margin(double theta) noexcept {
  const double t = theta - PreparedLimits::kAngleMarginRad;
  return t > 0.0 ? det::tan(t) : 0.0;
}
double beta_with_margin(double beta) noexcept {
  const double b = beta - PreparedLimits::kAngleMarginRad;
  return b > 0.0 ? b : 0.0;
}
double cos_with_margin(double beta) noexcept { return det::cos(beta_with_margin(beta)); }
}  // namespace

LimitsStatus PreparedLimits::prepare(const Limits& limits) noexcept {
  if (!valid_theta(limits.theta_max_rad)) {
    return LimitsStatus::kInvalidClimb;
  }
  if (!valid_beta(limits.beta_max_rad)) {
    return LimitsStatus::kInvalidTurn;
  }
  if (!supported::in_range(limits.min_segment_m, supported::kMinSegmentM, supported::kMaxSegmentM)) {
    return LimitsStatus::kInvalidSegment;
  }
  if (!det::finite(limits.range_m) || limits.range_m <= 0.0) {
    return LimitsStatus::kInvalidRange;
  }
  if (limits.band_count > kMaxLimitBands) {
    return LimitsStatus::kInvalidBands;
  }
  if (limits.band_count > 0) {
    if (!det::finite(limits.band_base_m) || !det::finite(limits.band_step_m) || limits.band_step_m <= 0.0) {
      return LimitsStatus::kInvalidBands;
    }
    for (std::size_t i = 0; i < limits.band_count; ++i) {
      if (!valid_theta(limits.bands[i].theta_max_rad) || !valid_beta(limits.bands[i].beta_max_rad)) {
        return LimitsStatus::kInvalidBands;
      }
    }
  }
  if (limits.band_count == 0) {
    band_count_ = 1;
    tan_theta_[0] = tan_with_margin(limits.theta_max_rad);
    cos_beta_[0] = cos_with_margin(limits.beta_max_rad);
    beta_rad_[0] = beta_with_margin(limits.beta_max_rad);
    base_m_ = 0.0;
    inv_step_ = 0.0;
  } else {
    band_count_ = limits.band_count;
    for (std::size_t i = 0; i < band_count_; ++i) {
      tan_theta_[i] = tan_with_margin(limits.bands[i].theta_max_rad);
      cos_beta_[i] = cos_with_margin(limits.bands[i].beta_max_rad);
      beta_rad_[i] = beta_with_margin(limits.bands[i].beta_max_rad);
    }
    base_m_ = limits.band_base_m;
    inv_step_ = 1.0 / limits.band_step_m;
  }
  tan_max_ = 0.0;
  beta_max_ = 0.0;
  for (std::size_t i = 0; i < band_count_; ++i) {
    tan_max_ = tan_theta_[i] > tan_max_ ? tan_theta_[i] : tan_max_;
    beta_max_ = beta_rad_[i] > beta_max_ ? beta_rad_[i] : beta_max_;
  }
  min_segment_m_ = limits.min_segment_m + kLengthMarginM;
  range_m_ = limits.range_m;
  source_ = limits;
  return LimitsStatus::kOk;
}

bool same_limits(const Limits& a, const Limits& b) noexcept {
  if (!(a.theta_max_rad == b.theta_max_rad && a.beta_max_rad == b.beta_max_rad &&
        a.min_segment_m == b.min_segment_m && a.range_m == b.range_m && a.band_count == b.band_count)) {
    return false;
  }
  if (a.band_count > 0) {
    if (!(a.band_base_m == b.band_base_m && a.band_step_m == b.band_step_m)) {
      return false;
    }
    for (std::size_t i = 0; i < a.band_count && i < kMaxLimitBands; ++i) {
      if (!(a.bands[i].theta_max_rad == b.bands[i].theta_max_rad && a.bands[i].beta_max_rad == b.bands[i].beta_max_rad)) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace planner
