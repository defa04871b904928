#pragma once
// Limits tracking, one unit of the onboard application: every cycle the
// flight limits from the live telemetry (compute_limits on the fresh inputs,
// the TAS low-pass filtered, the fuel and the engine health factor held
// while unmeasured) or the profile's fallback table when telemetry is
// degraded; their planner form; live/fallback; which inputs they rest on and
// since when; and the limits epoch (a change beyond the hysteresis).
//
//   tracker.reset(cfg, counters, log);        // init
//   tracker.start(now_ns);                    // first step: inputs counted as settled from here
//   tracker.update(telemetry, now_ns);        // stage 4, every step
//   tracker.update_epoch(now_ns);             // stage 5, every step
//
// Cost per update: one compute_limits (or make_fallback_limits), one
// to_planner_limits (O(bands)); update_epoch one limits_differ (O(bands)).
// No heap.
#include <cstdint>

#include "perf_model/flight_limits.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "firmware/replan_policy.hpp"
#include "planner/limits.hpp"

namespace firmware {

class LimitsTracker {
 public:
  void reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept;
  void start(std::uint64_t now_ns) noexcept { inputs_since_ns_ = now_ns; }

  void update(const engine_monitor::TelemetryMonitor& telemetry, std::uint64_t now_ns) noexcept;
  void update_epoch(std::uint64_t now_ns) noexcept;

  [[nodiscard]] const perf_model::FlightLimits& flight_limits() const noexcept { return limits_; }
  [[nodiscard]] const planner::Limits& planner_limits() const noexcept { return plimits_; }
  [[nodiscard]] bool usable() const noexcept { return limits_usable_; }
  [[nodiscard]] LimitsMode mode() const noexcept { return mode_; }
  [[nodiscard]] std::uint8_t epoch() const noexcept { return epoch_; }
  // A new epoch began this step (LIMITS_A/B go out at once).
  [[nodiscard]] bool epoch_changed() const noexcept { return epoch_changed_; }
  // Since when the set of inputs behind the limits has been unchanged.
  [[nodiscard]] std::uint64_t inputs_since_ns() const noexcept { return inputs_since_ns_; }
  [[nodiscard]] double filtered_tas_mps() const noexcept;
  // The last fresh FUEL_STATE value (NaN before one).
  [[nodiscard]] double held_fuel_kg() const noexcept { return have_fuel_ ? fuel_kg_ : engine_monitor::TelemetryState::kNaN; }

 private:
  const AppConfig* cfg_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;

  LowPassFilter tas_filter_{};
  bool have_fuel_ = false;
  double fuel_kg_ = 0.0;  // last fresh FUEL_STATE value
  bool have_health_ = false;
  double held_health_ = 1.0;  // last measured engine health factor (held while unmeasured)
  perf_model::FlightLimits limits_{};
  planner::Limits plimits_{};
  bool limits_usable_ = false;
  LimitsMode mode_ = LimitsMode::kFallback;
  std::uint8_t inputs_mask_ = 0;  // mode + fresh limit inputs, see AppConfig::inputs_settle_ns
  std::uint64_t inputs_since_ns_ = 0;
  bool degraded_ = true;
  // epoch
  bool epoch_started_ = false;
  std::uint8_t epoch_ = 0;
  planner::Limits epoch_limits_{};
  LimitsMode epoch_mode_ = LimitsMode::kFallback;
  bool epoch_usable_ = false;
  bool epoch_changed_ = false;
};

}  // namespace firmware
