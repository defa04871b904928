// Periodic publication: limits and heartbeat.
#include "firmware/publisher.hpp"

#include "detmath/detmath.hpp"
#include "engine_monitor/native_input.hpp"

namespace firmware {

namespace {

using detmath::kRadToDeg;

// Next due time of a periodic message: one period after the last due time,
// or one period from now when the loop fell behind (no catch-up bursts).
std::uint64_t next_due(std::uint64_t due_ns, std::uint64_t period_ns, std::uint64_t now_ns) noexcept {
  const std::uint64_t n = due_ns + period_ns;
  return n > now_ns ? n : now_ns + period_ns;
}

}  // namespace

void Publisher::reset(const AppConfig& cfg, const PortSet& ports, BusMonitor& bus, AppCounters& counters,
                      Logger& log) noexcept {
  ports_ = &ports;
  bus_ = &bus;
  counters_ = &counters;
  log_ = &log;
  (void)codec_.set_id_base(cfg.telemetry.native.base_id);  // checked by init()
  tx_counters_ = hal::native::TxCounters{};
  next_a_ns_ = 0;
  next_b_ns_ = 0;
  next_hb_ns_ = 0;
  last_a_ = hal::native::PlnLimitsA{};
  last_b_ = hal::native::PlnLimitsB{};
  last_hb_ = hal::native::PlnHeartbeat{};
  hb_tx_trouble_base_ = 0;
  hb_rx_drop_base_ = 0;
  hb_fault_base_ = 0;
  for (std::size_t i = 0; i < ports.count; ++i) {
    const hal::PortCounters& pc = ports.at(i).counters();
    hb_tx_trouble_base_ += pc.tx_dropped + pc.tx_retry;
    hb_rx_drop_base_ += pc.rx_overflow;
  }
}

void Publisher::start(std::uint64_t now_ns) noexcept {
  next_a_ns_ = now_ns;
  next_b_ns_ = now_ns;
  next_hb_ns_ = now_ns;
}

hal::TxStatus Publisher::send_periodic(const hal::CanFrame& f, hal::native::EncodeStatus es,
                                       std::uint64_t now_ns) noexcept {
  if (es != hal::native::EncodeStatus::kOk && es != hal::native::EncodeStatus::kSaturated) {
    ++counters_->tx_encode_errors;
    if (log_->begin(LogLevel::kError, LogEvent::kTx, now_ns)) {
      log_->text().str("periodic frame not encoded: ").str(hal::native::to_string(es));
      log_->commit();
    }
    return hal::TxStatus::kFailed;
  }
  // Latest-value data: a frame that cannot go now is dropped and counted;
  // the next period carries fresh values.
  const hal::TxStatus s = hal::native::send_latest_value(ports_->tx_port(), f);
  if (s == hal::TxStatus::kRetryLater) {
    ++counters_->tx_dropped;
  } else if (s == hal::TxStatus::kFailed) {
    ++counters_->tx_failed;
  }
  if (s != hal::TxStatus::kOk && log_->begin(LogLevel::kWarning, LogEvent::kTx, now_ns)) {
    log_->text()
        .str("periodic frame 0x")
        .hex(f.raw_id(), 3)
        .str(s == hal::TxStatus::kRetryLater ? " dropped (retry later)" : " failed")
        .str("; dropped so far ")
        .u64(counters_->tx_dropped)
        .str(", failed ")
        .u64(counters_->tx_failed);
    log_->commit();
  }
  return s;
}

void Publisher::send_limits_a(const LimitsTracker& limits, std::uint64_t now_ns) noexcept {
  const perf_model::FlightLimits& l = limits.flight_limits();
  hal::native::PlnLimitsA a;
  a.theta_max_deg = l.theta_max_rad * kRadToDeg;
  a.beta_max_deg = l.sustained_turn ? l.beta_max_rad * kRadToDeg : 0.0;
  a.l_min_m = l.min_segment_m;
  a.limits_epoch = limits.epoch();
  a.limits_valid = limits.usable();
  a.degraded = limits.mode() == LimitsMode::kFallback;
  a.limits_source = limits.mode() == LimitsMode::kFallback ? hal::native::LimitsSource::kFallbackTable
                                                           : hal::native::LimitsSource::kLive;
  hal::CanFrame f;
  const hal::native::EncodeStatus es = codec_.encode(a, tx_counters_.next(hal::native::MsgId::kPlnLimitsA), f);
  last_a_ = a;
  if (send_periodic(f, es, now_ns) == hal::TxStatus::kOk) {
    ++counters_->limits_a_sent;
  }
}

void Publisher::send_limits_b(const LimitsTracker& limits, double airspeed_override_mps, std::uint64_t now_ns) noexcept {
  const perf_model::FlightLimits& l = limits.flight_limits();
  hal::native::PlnLimitsB b;
  b.range_m = l.range_m;
  b.endurance_s = l.endurance_s;
  b.max_climb_rate_mps = l.climb_rate_max_mps;
  // NaN in a fallback set (no model evaluation): sent as "not available".
  b.planning_airspeed_mps = airspeed_override_mps == airspeed_override_mps ? airspeed_override_mps : l.cruise_speed_mps;
  b.limits_epoch = limits.epoch();
  hal::CanFrame f;
  const hal::native::EncodeStatus es = codec_.encode(b, tx_counters_.next(hal::native::MsgId::kPlnLimitsB), f);
  last_b_ = b;
  if (send_periodic(f, es, now_ns) == hal::TxStatus::kOk) {
    ++counters_->limits_b_sent;
  }
}

void Publisher::send_heartbeat(const HeartbeatInputs& in, std::uint64_t now_ns) noexcept {
  hal::native::PlnHeartbeat hb;
  // Whole seconds on purpose: the signal's resolution is 1 s (native_table.hpp, Uptime).
  // NOLINTNEXTLINE(bugprone-integer-division)
  hb.uptime_s = static_cast<double>(in.uptime_ns / kS);
  hb.planner_state = in.state;
  hb.health = in.health;
  hb.can_error_state = static_cast<hal::native::CanErrorState>(bus_->worst_since_heartbeat());
  std::uint64_t tx_trouble = 0;
  std::uint64_t rx_drop = 0;
  for (std::size_t i = 0; i < ports_->count; ++i) {
    const hal::PortCounters& pc = ports_->at(i).counters();
    tx_trouble += pc.tx_dropped + pc.tx_retry;
    rx_drop += pc.rx_overflow;
  }
  hb.tx_overflow_seen = tx_trouble > hb_tx_trouble_base_;
  hb.rx_drop_seen = rx_drop > hb_rx_drop_base_;
  hb.holding_last_route = in.holding_last_route;
  engine_monitor::native_input::fill_heartbeat_stale_bits(in.stale_mask, hb);
  hal::CanFrame f;
  const hal::native::EncodeStatus es = codec_.encode(hb, tx_counters_.next(hal::native::MsgId::kPlnHeartbeat), f);
  last_hb_ = hb;
  if (send_periodic(f, es, now_ns) == hal::TxStatus::kOk) {
    ++counters_->heartbeats_sent;
    // The "since the last heartbeat" window restarts only when a heartbeat
    // actually went out: a bus-off is reported by the first one after it.
    hb_tx_trouble_base_ = tx_trouble;
    hb_rx_drop_base_ = rx_drop;
    hb_fault_base_ = in.input_faults;
    bus_->restart_window();
  }
}

void Publisher::publish(const LimitsTracker& limits, const HeartbeatInputs& hb, std::uint64_t now_ns) noexcept {
  using hal::native::MsgId;
  const bool a_due = now_ns >= next_a_ns_;
  if (a_due || limits.epoch_changed()) {
    send_limits_a(limits, now_ns);
    if (a_due) {
      next_a_ns_ = next_due(next_a_ns_, hal::native::period_ns(MsgId::kPlnLimitsA), now_ns);
    }
  }
  const bool b_due = now_ns >= next_b_ns_;
  if (b_due || limits.epoch_changed()) {
    send_limits_b(limits, hb.planning_airspeed_override_mps, now_ns);
    if (b_due) {
      next_b_ns_ = next_due(next_b_ns_, hal::native::period_ns(MsgId::kPlnLimitsB), now_ns);
    }
  }
  if (now_ns >= next_hb_ns_) {
    send_heartbeat(hb, now_ns);
    next_hb_ns_ = next_due(next_hb_ns_, hal::native::period_ns(MsgId::kPlnHeartbeat), now_ns);
  }
}

}  // namespace firmware
