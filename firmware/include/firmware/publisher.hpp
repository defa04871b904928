#pragma once
// Publishing, one unit of the onboard application: PLN_LIMITS_A / _B at
// their table periods and at once on a new limits epoch, PLN_HEARTBEAT at
// 1 Hz with the "since the last heartbeat" window (TX trouble, RX drops,
// input faults, the worst controller state). Periodic frames are
// latest-value data: a kRetryLater is dropped and counted (tx_dropped).
// Cost: at most three frame encodes per step. No heap.
#include <cstdint>
#include <limits>

#include "firmware/app_types.hpp"
#include "firmware/bus_monitor.hpp"
#include "firmware/limits_tracker.hpp"
#include "firmware/logger.hpp"
#include "firmware/port_set.hpp"
#include "hal/protocol/native.hpp"

namespace firmware {

// What the heartbeat reports beyond the limits.
struct HeartbeatInputs {
  hal::native::PlannerState state = hal::native::PlannerState::kInit;
  hal::native::NodeHealth health = hal::native::NodeHealth::kOk;
  bool holding_last_route = false;
  std::uint32_t stale_mask = 0;     // TelemetryMonitor::stale_mask()
  std::uint64_t input_faults = 0;   // App::input_fault_count()
  std::uint64_t uptime_ns = 0;
  // Engine out: PLN_LIMITS_B.PlanningAirspeed is the best-glide speed (NaN: the limits').
  double planning_airspeed_override_mps = std::numeric_limits<double>::quiet_NaN();
};

class Publisher {
 public:
  // Also takes the ports' present counters as the first heartbeat window's base.
  void reset(const AppConfig& cfg, const PortSet& ports, BusMonitor& bus, AppCounters& counters, Logger& log) noexcept;
  // First step: everything is due now.
  void start(std::uint64_t now_ns) noexcept;
  void publish(const LimitsTracker& limits, const HeartbeatInputs& hb, std::uint64_t now_ns) noexcept;

  // input_faults() at the last heartbeat sent (a rise since makes Health WARNING).
  [[nodiscard]] std::uint64_t fault_base() const noexcept { return hb_fault_base_; }
  [[nodiscard]] const hal::native::PlnHeartbeat& last_heartbeat() const noexcept { return last_hb_; }
  [[nodiscard]] const hal::native::PlnLimitsA& last_limits_a() const noexcept { return last_a_; }
  [[nodiscard]] const hal::native::PlnLimitsB& last_limits_b() const noexcept { return last_b_; }

 private:
  void send_limits_a(const LimitsTracker& limits, std::uint64_t now_ns) noexcept;
  void send_limits_b(const LimitsTracker& limits, double airspeed_override_mps, std::uint64_t now_ns) noexcept;
  void send_heartbeat(const HeartbeatInputs& in, std::uint64_t now_ns) noexcept;
  hal::TxStatus send_periodic(const hal::CanFrame& f, hal::native::EncodeStatus es, std::uint64_t now_ns) noexcept;

  const PortSet* ports_ = nullptr;
  BusMonitor* bus_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  hal::native::Codec codec_{};
  hal::native::TxCounters tx_counters_{};
  std::uint64_t next_a_ns_ = 0;
  std::uint64_t next_b_ns_ = 0;
  std::uint64_t next_hb_ns_ = 0;
  hal::native::PlnLimitsA last_a_{};
  hal::native::PlnLimitsB last_b_{};
  hal::native::PlnHeartbeat last_hb_{};
  std::uint64_t hb_tx_trouble_base_ = 0;  // sum of tx_dropped + tx_retry at the last heartbeat
  std::uint64_t hb_rx_drop_base_ = 0;     // sum of rx_overflow at the last heartbeat
  std::uint64_t hb_fault_base_ = 0;       // input faults at the last heartbeat
};

}  // namespace firmware
