#pragma once
// Route commands from the autopilot (PLN_ROUTE_REQ, PLN_ROUTE_ACK on the TX
// port): decoded, checked (DLC, CRC, ranges: command_invalid) and
// de-duplicated by their rolling counters (command_duplicates). What a
// valid command means is decided by the caller. O(signals), no heap.
#include <cstdint>

#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "hal/can_frame.hpp"
#include "hal/protocol/native.hpp"

namespace firmware {

struct RouteCommand {
  enum class Kind : std::uint8_t { kNone, kRequest, kAck };
  Kind kind = Kind::kNone;
  hal::native::PlnRouteReq request{};
  hal::native::PlnRouteAck ack{};
};

class RouteCommands {
 public:
  void reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept;
  // A standard data frame from the TX port: kNone unless it is a valid, new
  // PLN_ROUTE_REQ or PLN_ROUTE_ACK.
  [[nodiscard]] RouteCommand on_frame(const hal::CanFrame& f, std::uint64_t now_ns) noexcept;

 private:
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  hal::native::Codec codec_{};
  bool have_req_counter_ = false;
  std::uint8_t last_req_counter_ = 0;
  bool have_ack_counter_ = false;
  std::uint8_t last_ack_counter_ = 0;
};

}  // namespace firmware
