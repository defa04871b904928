#pragma once
// Controller state of every port: bus-off and link-down entries and
// recoveries (counted, logged), and the worst state since the last
// heartbeat that was sent (the heartbeat's CanErrorState). O(ports), no heap.
#include <array>
#include <cstdint>

#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "firmware/port_set.hpp"

namespace firmware {

class BusMonitor {
 public:
  void reset(const PortSet& ports, AppCounters& counters, Logger& log) noexcept;
  // Watches every port; returns true when the TX port came back from
  // bus-off or link-down in this call.
  [[nodiscard]] bool update(std::uint64_t now_ns) noexcept;
  // A heartbeat went out: the window restarts from the ports' present state.
  void restart_window() noexcept;

  [[nodiscard]] hal::BusState worst_since_heartbeat() const noexcept { return worst_since_hb_; }
  // Worst state of any port now.
  [[nodiscard]] hal::BusState worst_now() const noexcept;

 private:
  const PortSet* ports_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  std::array<hal::BusState, kMaxPorts> port_state_{};
  hal::BusState worst_since_hb_ = hal::BusState::kErrorActive;
};

}  // namespace firmware
