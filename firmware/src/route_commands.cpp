// Route commands: decode, validity, duplicates.
#include "firmware/route_commands.hpp"

namespace firmware {

void RouteCommands::reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept {
  counters_ = &counters;
  log_ = &log;
  (void)codec_.set_id_base(cfg.telemetry.native.base_id);  // checked by init()
  have_req_counter_ = false;
  last_req_counter_ = 0;
  have_ack_counter_ = false;
  last_ack_counter_ = 0;
}

RouteCommand RouteCommands::on_frame(const hal::CanFrame& f, std::uint64_t now_ns) noexcept {
  using hal::native::DecodeStatus;
  using hal::native::MsgId;
  RouteCommand cmd;
  MsgId id = MsgId::kPlnLimitsA;
  if (codec_.identify(f, id) != DecodeStatus::kOk || (id != MsgId::kPlnRouteReq && id != MsgId::kPlnRouteAck)) {
    return cmd;
  }
  hal::native::DecodeInfo info;
  std::uint8_t lost = 0;
  if (id == MsgId::kPlnRouteReq) {
    const DecodeStatus st = codec_.decode(f, cmd.request, info);
    if (st != DecodeStatus::kOk) {  // kOutOfRange here is an unknown RequestType: not a command we know
      ++counters_->command_invalid;
      if (log_->begin(LogLevel::kWarning, LogEvent::kRouteRequest, now_ns)) {
        log_->text().str("PLN_ROUTE_REQ rejected: ").str(hal::native::to_string(st));
        log_->commit();
      }
      return cmd;
    }
    if (have_req_counter_ &&
        hal::native::check_counter(last_req_counter_, info.counter, lost) == hal::native::CounterCheck::kDuplicate) {
      ++counters_->command_duplicates;
      return cmd;
    }
    have_req_counter_ = true;
    last_req_counter_ = info.counter;
    cmd.kind = RouteCommand::Kind::kRequest;
    return cmd;
  }
  const DecodeStatus st = codec_.decode(f, cmd.ack, info);
  if (st != DecodeStatus::kOk) {
    ++counters_->command_invalid;
    if (log_->begin(LogLevel::kWarning, LogEvent::kRouteReject, now_ns)) {
      log_->text().str("PLN_ROUTE_ACK rejected: ").str(hal::native::to_string(st));
      log_->commit();
    }
    return cmd;
  }
  if (have_ack_counter_ &&
      hal::native::check_counter(last_ack_counter_, info.counter, lost) == hal::native::CounterCheck::kDuplicate) {
    ++counters_->command_duplicates;
    return cmd;
  }
  have_ack_counter_ = true;
  last_ack_counter_ = info.counter;
  cmd.kind = RouteCommand::Kind::kAck;
  return cmd;
}

}  // namespace firmware
