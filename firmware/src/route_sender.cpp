// The route transfer: encoding, (re)sends, ACK handling, re-broadcast, pacing.
#include "firmware/route_sender.hpp"

namespace firmware {

void RouteSender::reset(const AppConfig& cfg, const PortSet& ports, AppCounters& counters, Logger& log) noexcept {
  cfg_ = &cfg;
  ports_ = &ports;
  counters_ = &counters;
  log_ = &log;
  (void)codec_.set_id_base(cfg.telemetry.native.base_id);  // checked by init()
  loaded_ = false;
  route_id_ = 0;
  route_frames_.count = 0;
  route_tx_ = hal::native::RouteTransmitter(cfg.route_tx);
  last_transfer_ns_ = 0;
  transfer_pending_ = false;
  route_acked_ = false;
  ack_resends_ = 0;
  route_given_up_ = false;
}

bool RouteSender::load(const ActiveRoute& act) noexcept {
  loaded_ = false;
  if (!act.valid) {
    route_frames_.count = 0;
    return false;
  }
  for (std::size_t i = 0; i < act.route.count; ++i) {
    wp_buf_[i] = hal::native::RouteWaypoint{act.route.points[i].x(), act.route.points[i].y(), act.route.points[i].z()};
  }
  hal::native::RouteDescription desc;
  desc.route_id = act.route_id;
  desc.limits_epoch = act.limits_epoch;
  desc.replan_reason = act.bus_reason;
  desc.route_length_m = act.cost_m;
  desc.plan_time_s = act.plan_time_s > hal::native::kRoutePlanTimeMaxS ? hal::native::kRoutePlanTimeMaxS : act.plan_time_s;
  desc.coord_frame = cfg_->coord_frame;
  desc.origin = cfg_->origin;
  desc.emergency = act.emergency;
  const hal::native::RouteEncodeStatus es = hal::native::encode_route(
      codec_, desc, std::span<const hal::native::RouteWaypoint>(wp_buf_.data(), act.route.count), route_frames_);
  loaded_ = es == hal::native::RouteEncodeStatus::kOk;
  route_id_ = act.route_id;
  return loaded_;
}

void RouteSender::on_new_route() noexcept {
  route_acked_ = false;
  ack_resends_ = 0;
  route_given_up_ = false;
}

void RouteSender::start(std::uint64_t now_ns) noexcept {
  if (!loaded_ || route_frames_.count == 0U) {
    return;
  }
  if (!ports_->tx_usable()) {
    transfer_pending_ = true;
    return;
  }
  route_tx_.start(route_frames_);
  ++counters_->route_transfers;
  last_transfer_ns_ = now_ns;
  transfer_pending_ = false;
}

void RouteSender::on_resend_request(const hal::native::PlnRouteReq& req, std::uint64_t now_ns) noexcept {
  if (!loaded_) {
    ++counters_->route_requests_no_route;
    if (log_->begin(LogLevel::kInfo, LogEvent::kRouteRequest, now_ns)) {
      log_->text().str("route requested, none planned yet");
      log_->commit();
    }
    return;
  }
  if (req.requested_route_id != hal::native::kRouteIdLatest && req.requested_route_id != route_id_) {
    ++counters_->route_requests_unknown_id;  // only the route in force is kept: send that one
  }
  ++counters_->resends_on_request;
  if (log_->begin(LogLevel::kInfo, LogEvent::kRouteRequest, now_ns)) {
    log_->text().str("route ").u64(req.requested_route_id).str(" requested: sending route ").u64(route_id_);
    log_->commit();
  }
  start(now_ns);
}

void RouteSender::on_ack(const hal::native::PlnRouteAck& ack, std::uint64_t now_ns) noexcept {
  ++counters_->acks;
  if (!loaded_ || ack.route_id != route_id_) {
    ++counters_->acks_stale;
    return;
  }
  if (ack.ack_status == hal::native::RouteAckStatus::kAccepted) {
    ++counters_->acks_accepted;
    if (!route_acked_ && log_->begin(LogLevel::kInfo, LogEvent::kRouteAck, now_ns)) {
      log_->text().str("route ").u64(route_id_).str(" accepted by the autopilot");
      log_->commit();
    }
    route_acked_ = true;
    route_given_up_ = false;
    return;
  }
  ++counters_->acks_rejected;
  route_acked_ = false;
  if (ack_resends_ < cfg_->max_ack_resends) {
    ++ack_resends_;
    ++counters_->resends_on_bad_ack;
    if (log_->begin(LogLevel::kWarning, LogEvent::kRouteReject, now_ns)) {
      log_->text()
          .str("route ")
          .u64(route_id_)
          .str(" rejected (ack status ")
          .u64(static_cast<std::uint64_t>(ack.ack_status))
          .str(", ")
          .u64(ack.waypoints_received)
          .str(" wp): resend ")
          .u64(ack_resends_)
          .str("/")
          .u64(cfg_->max_ack_resends);
      log_->commit();
    }
    start(now_ns);
    return;
  }
  if (!route_given_up_) {
    route_given_up_ = true;
    ++counters_->routes_given_up;
    if (log_->begin(LogLevel::kError, LogEvent::kRouteReject, now_ns)) {
      log_->text()
          .str("route ")
          .u64(route_id_)
          .str(" still rejected after ")
          .u64(cfg_->max_ack_resends)
          .str(" resends (ack status ")
          .u64(static_cast<std::uint64_t>(ack.ack_status))
          .str("): reported in the heartbeat");
      log_->commit();
    }
  }
}

void RouteSender::service(std::uint64_t now_ns) noexcept {
  // Pending (re)sends, the periodic re-broadcast, then the paced transmitter.
  if (loaded_ && transfer_pending_ && ports_->tx_usable()) {
    start(now_ns);
  }
  if (loaded_ && !transfer_pending_ && !route_tx_.busy() && now_ns - last_transfer_ns_ >= cfg_->route_rebroadcast_ns) {
    ++counters_->route_rebroadcasts;
    start(now_ns);
  }
  if (route_tx_.busy()) {
    const std::uint64_t failed_before = route_tx_.counters().transfers_failed;
    (void)route_tx_.pump(ports_->tx_port(), now_ns);
    if (route_tx_.counters().transfers_failed != failed_before &&
        log_->begin(LogLevel::kWarning, LogEvent::kRouteTransfer, now_ns)) {
      log_->text()
          .str("route ")
          .u64(route_id_)
          .str(" transfer abandoned after retries (port ")
          .str(hal::to_string(ports_->tx_port().bus_state()))
          .str("); next re-broadcast in ")
          .u64(cfg_->route_rebroadcast_ns / kMs)
          .str(" ms");
      log_->commit();
    }
  }
}

}  // namespace firmware
