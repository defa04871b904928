#pragma once
// Pieces of the replanning decision that do not need the application state:
// the limits hysteresis, the reason bits and their mapping onto the bus's
// ReplanReason, and the first-order airspeed filter. Flight code, no heap;
// every function is O(bands) at most.
#include <cstddef>
#include <cstdint>

#include "detmath/detmath.hpp"
#include "hal/protocol/native.hpp"
#include "planner/limits.hpp"

namespace firmware {

// How far the planning limits may move before it is worth a new route (and a
// new limits epoch). Compared against the limits the active route was planned
// with (for the replan) or the limits of the current epoch (for the epoch).
struct LimitsHysteresis {
  double theta_rad = 0.5 * detmath::kPi / 180.0;  // climb limit, any band in use
  double beta_rad = 1.0 * detmath::kPi / 180.0;   // turn limit, any band in use
  double min_segment_m = 10.0;                              // l_min
  double range_fraction = 0.05;                             // |R - R_ref| > 5 % of R_ref
};
[[nodiscard]] bool valid(const LimitsHysteresis& h) noexcept;

// Altitude band of `z_m` in a planner band table, exactly as documented in
// planner/limits.hpp (below the first band: band 0; above the last: the last).
[[nodiscard]] std::size_t band_index(const planner::Limits& l, double z_m) noexcept;

// True when `now` differs from `ref` beyond `h` anywhere the route can fly:
// the band layout changed, a climb or turn limit of a band that intersects
// [z_lo_m, z_hi_m] (the flight box) moved more than theta_rad / beta_rad (the
// scalar limits when there are no bands), l_min more than min_segment_m, the
// range more than range_fraction of ref's. A NaN anywhere counts as a change.
[[nodiscard]] bool limits_differ(const planner::Limits& now, const planner::Limits& ref, const LimitsHysteresis& h,
                                 double z_lo_m, double z_hi_m) noexcept;

// How far inside the live limits a plan is made. A route refined onto its
// limits would break them at the next drift smaller than the hysteresis, and
// the violation check would replan for nothing (measured: four replans in
// 130 s from a 3000 m start). With margins equal to the hysteresis (the
// defaults) the route in force can only break the current limits once they
// moved beyond the hysteresis, which is a limits change anyway.
struct PlanningMargin {
  double theta_rad = 0.5 * detmath::kPi / 180.0;
  double beta_rad = 1.0 * detmath::kPi / 180.0;
};
[[nodiscard]] bool valid(const PlanningMargin& m) noexcept;

// `now` with every climb and turn limit (scalar and per band) reduced by the
// margin, by at most half of the limit; l_min and range unchanged. O(bands).
[[nodiscard]] planner::Limits with_planning_margin(const planner::Limits& now, const PlanningMargin& m) noexcept;

// Why a replan was started (bit mask; several can hold at once).
namespace replan_reason {
inline constexpr std::uint16_t kStartOfFlight = 1U << 0U;    // nav and goal known, no route yet
inline constexpr std::uint16_t kNewGoal = 1U << 1U;          // goal id or position changed
inline constexpr std::uint16_t kLimitsChanged = 1U << 2U;    // beyond the hysteresis
inline constexpr std::uint16_t kRouteViolates = 1U << 3U;    // the remaining route breaks the current limits
inline constexpr std::uint16_t kFallbackEntered = 1U << 4U;  // live -> fallback limits
inline constexpr std::uint16_t kFallbackLeft = 1U << 5U;     // fallback -> live limits
inline constexpr std::uint16_t kOperatorRequest = 1U << 6U;  // PLN_ROUTE_REQ REPLAN_NOW
inline constexpr std::uint16_t kRetry = 1U << 7U;            // periodic retry while no route fits
inline constexpr std::uint16_t kEngineRestored = 1U << 8U;   // the engine runs again after an engine out
inline constexpr std::size_t kCount = 9;
}  // namespace replan_reason

[[nodiscard]] const char* replan_reason_name(std::size_t bit_index) noexcept;

// The one ReplanReason the route header carries for a reason mask: start of
// flight > new goal > route violates > fallback entered > limits changed
// (also fallback left and retry) > operator request.
[[nodiscard]] hal::native::ReplanReason to_bus_reason(std::uint16_t mask) noexcept;

// First-order low-pass on irregular samples: y += a (x - y), a = dt / (tau + dt)
// (the backward-Euler step of dy/dt = (x - y) / tau: unconditionally stable,
// no exp, identical on every target). A gap longer than reset_after_ns or a
// time that goes backwards restarts the filter at the sample; the same time
// again is the same sample (ignored); a non-finite sample empties the filter.
class LowPassFilter {
 public:
  void configure(double tau_s, std::uint64_t reset_after_ns) noexcept {
    tau_s_ = tau_s;
    reset_after_ns_ = reset_after_ns;
    reset();
  }
  void reset() noexcept {
    has_ = false;
    y_ = 0.0;
    last_ns_ = 0;
  }
  // Feeds a sample observed at `t_ns`; returns the filtered value.
  double update(double x, std::uint64_t t_ns) noexcept;
  [[nodiscard]] bool has_value() const noexcept { return has_; }
  [[nodiscard]] double value() const noexcept { return y_; }
  [[nodiscard]] std::uint64_t last_sample_ns() const noexcept { return last_ns_; }

 private:
  double tau_s_ = 3.0;
  std::uint64_t reset_after_ns_ = 1'000'000'000ULL;
  bool has_ = false;
  double y_ = 0.0;
  std::uint64_t last_ns_ = 0;
};

}  // namespace firmware
