// TelemetryConfig validation: every field an init-time mistake could break.
#include <cmath>

#include "engine_monitor/telemetry_config.hpp"
#include "hal/protocol/native.hpp"

namespace engine_monitor {

namespace {

constexpr std::uint64_t kMaxPeriodNs = 60ULL * 1'000'000'000ULL;

[[nodiscard]] bool period_ok(std::uint64_t p) noexcept { return p >= 1U && p <= kMaxPeriodNs; }

// NaN = "not used"; otherwise a finite positive constant.
[[nodiscard]] bool optional_positive(double x) noexcept { return std::isnan(x) || (std::isfinite(x) && x > 0.0); }

}  // namespace

DecodersInUse decoders_in_use(const TelemetryConfig& cfg) noexcept {
  DecodersInUse d{};
  for (std::size_t p = 0; p < cfg.port_count && p < kTelemetryMaxPorts; ++p) {
    d.native = d.native || cfg.ports[p].native;
    d.dronecan = d.dronecan || cfg.ports[p].dronecan;
    d.j1939 = d.j1939 || cfg.ports[p].j1939;
  }
  return d;
}

ConfigStatus validate(const TelemetryConfig& cfg) noexcept {
  if (cfg.port_count == 0U || cfg.port_count > kTelemetryMaxPorts) {
    return ConfigStatus::kBadPortCount;
  }
  const auto [native, dronecan, j1939] = decoders_in_use(cfg);
  if (!native && !dronecan && !j1939) {
    return ConfigStatus::kNoDecoder;
  }
  // Indexed by the TelemetrySource value (kNone = 0 unused). The size is named:
  // cppcheck 2.10 misreads "N + 1" as an array size.
  constexpr std::size_t kSlots = kTelemetrySourceCount + 1U;
  std::array<unsigned, kSlots> seen{};
  for (TelemetrySource s : cfg.source_priority) {
    const auto i = static_cast<std::size_t>(s);
    if (s == TelemetrySource::kNone || i > kTelemetrySourceCount) {
      return ConfigStatus::kBadPriority;
    }
    ++seen[i];
  }
  for (std::size_t i = 1; i <= kTelemetrySourceCount; ++i) {
    if (seen[i] != 1U) {
      return ConfigStatus::kBadPriority;
    }
  }
  if (dronecan && (!period_ok(cfg.dronecan.ice_status_period_ns) ||
                   !period_ok(cfg.dronecan.static_pressure_period_ns) ||
                   !period_ok(cfg.dronecan.static_temperature_period_ns))) {
    return ConfigStatus::kBadPeriod;
  }
  if (j1939 && (!period_ok(cfg.j1939.eec1_period_ns) || !period_ok(cfg.j1939.et1_period_ns) ||
                !period_ok(cfg.j1939.amb_period_ns) || (cfg.j1939.lfe_enabled && !period_ok(cfg.j1939.lfe_period_ns)))) {
    return ConfigStatus::kBadPeriod;
  }
  for (const QuantityRange& r : cfg.ranges) {
    if (!std::isfinite(r.min) || !std::isfinite(r.max) || r.min > r.max) {
      return ConfigStatus::kBadRange;
    }
  }
  if (!optional_positive(cfg.dronecan.rated_power_w) || !optional_positive(cfg.j1939.reference_torque_nm) ||
      !std::isfinite(cfg.j1939.friction_torque_percent) || cfg.j1939.friction_torque_percent < 0.0 ||
      cfg.j1939.friction_torque_percent > 100.0) {
    return ConfigStatus::kBadRatedPower;
  }
  if (cfg.dronecan.engine_node_id > 127U || cfg.dronecan.air_data_node_id > 127U) {
    return ConfigStatus::kBadNodeId;
  }
  if (!(cfg.full_throttle_fraction > 0.0 && cfg.full_throttle_fraction <= 1.0) ||
      !(std::isfinite(cfg.j1939.running_speed_rpm) && cfg.j1939.running_speed_rpm >= 0.0)) {
    return ConfigStatus::kBadThreshold;
  }
  if ((cfg.required & static_cast<std::uint16_t>(~degraded_reason::kInputs)) != 0U) {
    return ConfigStatus::kBadRequiredMask;
  }
  hal::native::Codec codec;
  if (codec.set_id_base(cfg.native.base_id) != hal::native::BaseStatus::kOk) {
    return ConfigStatus::kBadNativeBase;
  }
  return ConfigStatus::kOk;
}

}  // namespace engine_monitor
