// Limits tracking: live limits from telemetry or the fallback table, the
// inputs they rest on, the limits epoch.
#include "firmware/limits_tracker.hpp"

#include "detmath/detmath.hpp"
#include "perf_model/performance_model.hpp"
#include "engine_monitor/telemetry_limits.hpp"
#include "firmware/limits_adapter.hpp"

namespace firmware {

namespace {

using detmath::kRadToDeg;

bool is_nan(double v) noexcept { return v != v; }

}  // namespace

void LimitsTracker::reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept {
  cfg_ = &cfg;
  counters_ = &counters;
  log_ = &log;
  // A TAS gap of more than three AIR_SPEED periods restarts the filter.
  tas_filter_.configure(cfg.tas_filter_tau_s, hal::native::stale_timeout_ns(hal::native::MsgId::kAirSpeed));
  have_fuel_ = false;
  fuel_kg_ = 0.0;
  have_health_ = false;
  held_health_ = 1.0;
  perf_model::make_fallback_limits(cfg.profile, limits_);
  plimits_ = planner::Limits{};
  limits_usable_ = false;
  mode_ = LimitsMode::kFallback;
  inputs_mask_ = 0;
  inputs_since_ns_ = 0;
  degraded_ = true;
  epoch_started_ = false;
  epoch_ = 0;
  epoch_limits_ = planner::Limits{};
  epoch_mode_ = LimitsMode::kFallback;
  epoch_usable_ = false;
  epoch_changed_ = false;
}

double LimitsTracker::filtered_tas_mps() const noexcept {
  return tas_filter_.has_value() ? tas_filter_.value() : engine_monitor::TelemetryState::kNaN;
}

void LimitsTracker::update(const engine_monitor::TelemetryMonitor& telemetry, std::uint64_t now_ns) noexcept {
  using engine_monitor::Quantity;
  const AppConfig& cfg = *cfg_;
  AppCounters& counters = *counters_;
  Logger& log = *log_;
  const engine_monitor::TelemetryState& s = telemetry.state();
  ++counters.limits_computations;
  // Turn airspeed: the live TAS, low-pass filtered (docs/firmware.md: the
  // turn limit near top speed moves ~240 deg per m/s of TAS).
  if (s.fresh(Quantity::kTas)) {
    (void)tas_filter_.update(s.tas_mps, s.info(Quantity::kTas).updated_ns);
  } else {
    tas_filter_.reset();
  }
  // Mass: take-off mass minus the fuel burnt, i.e. dry mass + fuel on board
  // (the model's "fuel only" rule). A stale FUEL_STATE keeps its last value.
  if (s.fresh(Quantity::kFuelRemaining)) {
    have_fuel_ = true;
    fuel_kg_ = s.fuel_remaining_kg;
  }
  degraded_ = telemetry.degraded();
  std::uint8_t inputs = 0;
  if (degraded_) {
    perf_model::make_fallback_limits(cfg.profile, limits_);
  } else {
    perf_model::FlightCondition c =
        engine_monitor::make_flight_condition(s, telemetry.config().full_throttle_fraction);
    c.tas_mps = filtered_tas_mps();
    if (is_nan(c.fuel_kg) && have_fuel_) {
      c.fuel_kg = fuel_kg_;
    }
    // Engine health calibration. Without a full-throttle power measurement
    // this cycle (part throttle, ENG_AUX stale) the last measured health factor
    // is held, capped at 1, so a tired engine never silently returns to the
    // optimistic model power. It is replaced by the next measurement.
    bool health_held = false;
    if (is_nan(c.measured_power_w) && have_health_ && !is_nan(c.static_pressure_pa) && !is_nan(c.oat_k)) {
      const double ratio = perf_model::power_lapse_ratio(cfg.profile.model.lapse, c.static_pressure_pa, c.oat_k);
      const double held = held_health_ < 1.0 ? held_health_ : 1.0;
      if (ratio > 0.0) {
        c.measured_power_w = held * cfg.profile.engine.power_sl_w * ratio;
        health_held = true;
        ++counters.health_held_cycles;
      }
    }
    // Which inputs the limits rest on (TAS only moves the scalar turn limit,
    // which the planner does not use when there is a band table).
    inputs = static_cast<std::uint8_t>((is_nan(c.static_pressure_pa) ? 0U : 1U) | (is_nan(c.oat_k) ? 0U : 2U) |
                                       (is_nan(c.fuel_kg) ? 0U : 4U) | (is_nan(c.measured_power_w) ? 0U : 8U));
    (void)perf_model::compute_limits(cfg.profile, c, limits_);
    if (!health_held && !is_nan(c.measured_power_w) && limits_.status != perf_model::LimitsStatus::kInvalidInput &&
        !limits_.is_fallback) {
      have_health_ = true;
      held_health_ = limits_.health_factor;
    }
  }
  const bool fallback = degraded_ || limits_.is_fallback || limits_.status == perf_model::LimitsStatus::kFallback ||
                        limits_.status == perf_model::LimitsStatus::kInvalidInput;
  const LimitsMode m = fallback ? LimitsMode::kFallback : LimitsMode::kLive;
  if (m == LimitsMode::kFallback) {
    ++counters.fallback_cycles;
  }
  if (m != mode_ && counters.limits_computations > 1U) {
    if (m == LimitsMode::kFallback) {
      ++counters.fallback_entries;
    }
    if (log.begin(m == LimitsMode::kFallback ? LogLevel::kWarning : LogLevel::kInfo, LogEvent::kTelemetry, now_ns)) {
      if (m == LimitsMode::kFallback) {
        log.text()
            .str("fallback limits: ")
            .str(degraded_ ? "telemetry degraded (reasons 0x" : "model input rejected (")
            .hex(degraded_ ? telemetry.degraded_reasons() : static_cast<std::uint64_t>(limits_.input_fault))
            .str(degraded_ ? ", stale mask 0x" : ", status ")
            .hex(degraded_ ? telemetry.stale_mask() : static_cast<std::uint64_t>(limits_.status))
            .str(")");
      } else {
        log.text().str("live limits again");
      }
      log.commit();
    }
  }
  inputs = static_cast<std::uint8_t>(inputs | (m == LimitsMode::kFallback ? 0x80U : 0U));
  if (inputs != inputs_mask_) {
    inputs_mask_ = inputs;
    inputs_since_ns_ = now_ns;
  }
  mode_ = m;
  const LimitsAdaptStatus a = to_planner_limits(limits_, plimits_, cfg.z_minus_pressure_altitude_m);
  const bool now_usable = a != LimitsAdaptStatus::kUnusable;
  if (!now_usable) {
    ++counters.unusable_limits_cycles;
    if (log.begin(LogLevel::kError, LogEvent::kLimitsUnusable, now_ns)) {
      log.text()
          .str("limits not usable by the planner (model status ")
          .str(perf_model::to_string(limits_.status))
          .str(", range ")
          .fixed(limits_.range_m, 0)
          .str(" m): no replanning");
      log.commit();
    }
  }
  limits_usable_ = now_usable;
}

void LimitsTracker::update_epoch(std::uint64_t now_ns) noexcept {
  epoch_changed_ = false;
  const planner::Box& box = cfg_->world.box();
  if (!epoch_started_) {
    epoch_started_ = true;
    epoch_limits_ = plimits_;
    epoch_mode_ = mode_;
    epoch_usable_ = limits_usable_;
    return;
  }
  const bool changed =
      mode_ != epoch_mode_ || limits_usable_ != epoch_usable_ ||
      (limits_usable_ && limits_differ(plimits_, epoch_limits_, cfg_->hysteresis, box.z_min_m, box.z_max_m));
  if (!changed) {
    return;
  }
  epoch_ = static_cast<std::uint8_t>((epoch_ + 1U) & 0x0FU);
  epoch_limits_ = plimits_;
  epoch_mode_ = mode_;
  epoch_usable_ = limits_usable_;
  epoch_changed_ = true;
  ++counters_->limits_epochs;
  if (log_->begin(LogLevel::kInfo, LogEvent::kLimits, now_ns)) {
    log_->text()
        .str("limits epoch ")
        .u64(epoch_)
        .str(" (")
        .str(to_string(mode_))
        .str("): theta ")
        .fixed(limits_.theta_max_rad * kRadToDeg, 2)
        .str(" deg, beta ")
        .fixed(limits_.beta_max_rad * kRadToDeg, 2)
        .str(" deg, l_min ")
        .fixed(limits_.min_segment_m, 0)
        .str(" m, range ")
        .fixed(limits_.range_m * 1e-3, 1)
        .str(" km, health ")
        .fixed(limits_.health_factor, 3);
    log_->commit();
  }
}

}  // namespace firmware
