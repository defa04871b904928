#pragma once
// The route transfer, one unit of the onboard application: the route in
// force encoded as frames (HDR [ORIGIN] WP.. END), the paced transmitter,
// (re)sends on request, on a non-ACCEPTED ACK (up to max_ack_resends per
// route, then reported), on TX port recovery and every route_rebroadcast_ns.
//
//   sender.reset(cfg, ports, counters, log);
//   sender.load(active_route)            // a new route: encode; false = cannot be sent
//   sender.start(now_ns)                 // begin a transfer (or mark it pending while the port is down)
//   sender.on_resend_request(req, now)   // PLN_ROUTE_REQ RESEND
//   sender.on_ack(ack, now)              // PLN_ROUTE_ACK
//   sender.service(now_ns)               // every step: pending sends, re-broadcast, pump
// Cost: load() encodes every waypoint once (O(waypoints)); service() pumps
// at most route_tx.frames_per_pump frames. No heap.
#include <array>
#include <cstdint>

#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "firmware/port_set.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"

namespace firmware {

class RouteSender {
 public:
  void reset(const AppConfig& cfg, const PortSet& ports, AppCounters& counters, Logger& log) noexcept;

  // Encodes `act` (act.valid = false: nothing to send) as the route to
  // send from now on. Returns false when it cannot be encoded (nothing is
  // loaded then).
  [[nodiscard]] bool load(const ActiveRoute& act) noexcept;
  // The loaded route is a new one: no ACK yet, no resends used.
  void on_new_route() noexcept;
  // Starts a transfer of the loaded route now, or marks it pending while the
  // TX port is down.
  void start(std::uint64_t now_ns) noexcept;
  // Whatever was sent during an outage is lost: send again when the port is back.
  void mark_pending() noexcept { transfer_pending_ = true; }
  void on_resend_request(const hal::native::PlnRouteReq& req, std::uint64_t now_ns) noexcept;
  void on_ack(const hal::native::PlnRouteAck& ack, std::uint64_t now_ns) noexcept;
  void service(std::uint64_t now_ns) noexcept;

  [[nodiscard]] bool acknowledged() const noexcept { return route_acked_; }
  [[nodiscard]] bool given_up() const noexcept { return route_given_up_; }
  [[nodiscard]] const hal::native::RouteTxCounters& tx_counters() const noexcept { return route_tx_.counters(); }

 private:
  const AppConfig* cfg_ = nullptr;
  const PortSet* ports_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  hal::native::Codec codec_{};

  bool loaded_ = false;  // a valid route is encoded in route_frames_
  std::uint8_t route_id_ = 0;
  std::array<hal::native::RouteWaypoint, kMaxRouteWaypoints> wp_buf_{};
  hal::native::RouteFrames route_frames_{};
  hal::native::RouteTransmitter route_tx_{};
  std::uint64_t last_transfer_ns_ = 0;
  bool transfer_pending_ = false;  // a transfer waits for the TX port to recover
  bool route_acked_ = false;
  std::uint8_t ack_resends_ = 0;
  bool route_given_up_ = false;
};

}  // namespace firmware
