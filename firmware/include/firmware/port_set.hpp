#pragma once
// The CAN ports the application reads, and the one it transmits on.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"
#include "hal/can_port.hpp"

namespace firmware {

struct PortSet {
  std::array<hal::CanPort*, kMaxPorts> ports{};
  std::size_t count = 0;
  std::uint8_t tx = 0;  // index of the TX port (AppConfig::tx_port)

  [[nodiscard]] hal::CanPort& at(std::size_t i) const noexcept { return *ports[i]; }
  [[nodiscard]] hal::CanPort& tx_port() const noexcept { return *ports[tx]; }
  // Frames can go out: the TX port is neither bus-off nor link-down.
  [[nodiscard]] bool tx_usable() const noexcept {
    const hal::BusState s = ports[tx]->bus_state();
    return s != hal::BusState::kBusOff && s != hal::BusState::kLinkDown;
  }
};

}  // namespace firmware
