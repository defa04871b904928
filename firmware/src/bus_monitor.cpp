// Controller states of the ports.
#include "firmware/bus_monitor.hpp"

namespace firmware {

namespace {

bool worse(hal::BusState a, hal::BusState b) noexcept {
  return static_cast<std::uint8_t>(a) > static_cast<std::uint8_t>(b);
}

bool bus_dead(hal::BusState s) noexcept { return s == hal::BusState::kBusOff || s == hal::BusState::kLinkDown; }

}  // namespace

void BusMonitor::reset(const PortSet& ports, AppCounters& counters, Logger& log) noexcept {
  ports_ = &ports;
  counters_ = &counters;
  log_ = &log;
  for (std::size_t i = 0; i < kMaxPorts; ++i) {
    port_state_[i] = hal::BusState::kErrorActive;
  }
  worst_since_hb_ = hal::BusState::kErrorActive;
}

bool BusMonitor::update(std::uint64_t now_ns) noexcept {
  bool tx_recovered = false;
  for (std::size_t p = 0; p < ports_->count; ++p) {
    const hal::BusState s = ports_->at(p).bus_state();
    const hal::BusState prev = port_state_[p];
    if (worse(s, worst_since_hb_)) {
      worst_since_hb_ = s;
    }
    if (s == prev) {
      continue;
    }
    port_state_[p] = s;
    if (s == hal::BusState::kBusOff) {
      ++counters_->bus_off_entries;
    }
    if (s == hal::BusState::kLinkDown) {
      ++counters_->link_down_entries;
    }
    const bool recovered = bus_dead(prev) && !bus_dead(s);
    if (recovered) {
      ++counters_->bus_recoveries;
      tx_recovered = tx_recovered || p == ports_->tx;
    }
    const LogLevel level = bus_dead(s) ? LogLevel::kError : (recovered ? LogLevel::kInfo : LogLevel::kWarning);
    if (log_->begin(level, LogEvent::kBusState, now_ns)) {
      log_->text().str("port ").u64(p).str(": ").str(hal::to_string(prev)).str(" -> ").str(hal::to_string(s));
      log_->commit();
    }
  }
  return tx_recovered;
}

void BusMonitor::restart_window() noexcept {
  worst_since_hb_ = hal::BusState::kErrorActive;
  for (std::size_t i = 0; i < ports_->count; ++i) {
    const hal::BusState s = ports_->at(i).bus_state();
    if (worse(s, worst_since_hb_)) {
      worst_since_hb_ = s;
    }
  }
}

hal::BusState BusMonitor::worst_now() const noexcept {
  hal::BusState w = hal::BusState::kErrorActive;
  for (std::size_t i = 0; i < ports_->count; ++i) {
    const hal::BusState s = ports_->at(i).bus_state();
    w = worse(s, w) ? s : w;
  }
  return w;
}

}  // namespace firmware
