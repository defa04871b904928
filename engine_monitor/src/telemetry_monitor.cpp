// TelemetryMonitor: frame dispatch, error frames, DroneCAN and J1939
// mapping, candidate bookkeeping, staleness, priority resolution and the
// degraded flag. The native path is in telemetry_native.cpp.
#include "engine_monitor/telemetry_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "engine_monitor/native_input.hpp"

namespace engine_monitor {

namespace {

constexpr double kNaN = TelemetryState::kNaN;
constexpr double kTwoPi = 6.283185307179586;

[[nodiscard]] constexpr std::uint64_t elapsed(std::uint64_t now_ns, std::uint64_t then_ns) noexcept {
  return now_ns > then_ns ? now_ns - then_ns : 0U;
}

[[nodiscard]] constexpr std::size_t src_index(TelemetrySource s) noexcept {
  return static_cast<std::size_t>(s) - 1U;
}

[[nodiscard]] constexpr TelemetrySource src_of_index(std::size_t i) noexcept {
  return static_cast<TelemetrySource>(i + 1U);
}

[[nodiscard]] constexpr int severity(hal::BusState s) noexcept { return static_cast<int>(s); }

}  // namespace

TelemetryMonitor::TelemetryMonitor() noexcept = default;

// ------------------------------------------------------------------- init

ConfigStatus TelemetryMonitor::init(const TelemetryConfig& cfg) noexcept {
  configured_ = false;
  cfg_ = cfg;
  state_ = TelemetryState{};
  cand_ = {};
  messages_ = {};
  ports_ = {};
  for (auto& r : reassembly_) {
    r = dronecan::Reassembler{};
  }
  nav_ = NavStage{};
  goal_ = GoalStage{};
  last_now_ns_ = 0;
  clock_regressions_ = 0;
  degraded_entries_ = 0;
  work_units_ = 0;
  bad_port_frames_ = 0;
  fresh_mask_ = 0;
  stale_mask_ = 0;
  degraded_reasons_ = degraded_reason::kNotConfigured;

  const ConfigStatus st = validate(cfg);
  if (st != ConfigStatus::kOk) {
    return st;
  }
  if (codec_.set_id_base(cfg.native.base_id) != hal::native::BaseStatus::kOk) {
    return ConfigStatus::kBadNativeBase;  // validate() checked it already; kept as a guard
  }
  for (std::size_t r = 0; r < kTelemetrySourceCount; ++r) {
    order_[r] = static_cast<std::uint8_t>(src_index(cfg.source_priority[r]));
  }
  const auto [native, dronecan, j1939] = decoders_in_use(cfg);
  const auto set = [this](TelemetryMessage m, bool enabled, std::uint64_t period_ns, std::uint64_t stale_ns) {
    MessageSlot& s = messages_[to_index(m)];
    s.enabled = enabled;
    s.period_ns = period_ns;
    s.stale_ns = stale_ns;
  };
  for (const native_input::Route& r : native_input::kInputs) {
    set(r.message, native, hal::native::period_ns(r.id), hal::native::stale_timeout_ns(r.id));
  }
  const auto periodic = [&set](TelemetryMessage m, bool enabled, std::uint64_t period_ns) {
    set(m, enabled, period_ns, kStalePeriods * period_ns);
  };
  periodic(TelemetryMessage::kDroneCanIceStatus, dronecan, cfg.dronecan.ice_status_period_ns);
  periodic(TelemetryMessage::kDroneCanStaticPressure, dronecan, cfg.dronecan.static_pressure_period_ns);
  periodic(TelemetryMessage::kDroneCanStaticTemperature, dronecan, cfg.dronecan.static_temperature_period_ns);
  periodic(TelemetryMessage::kJ1939Eec1, j1939, cfg.j1939.eec1_period_ns);
  periodic(TelemetryMessage::kJ1939Et1, j1939, cfg.j1939.et1_period_ns);
  periodic(TelemetryMessage::kJ1939Amb, j1939, cfg.j1939.amb_period_ns);
  periodic(TelemetryMessage::kJ1939Lfe, j1939 && cfg.j1939.lfe_enabled, cfg.j1939.lfe_period_ns);

  degraded_reasons_ = cfg.required;  // nothing received yet
  configured_ = true;
  return ConfigStatus::kOk;
}

// --------------------------------------------------------------- dispatch

std::uint64_t TelemetryMonitor::clamp_time(std::uint64_t now_ns) noexcept {
  if (now_ns < last_now_ns_) {
    ++clock_regressions_;
    return last_now_ns_;
  }
  last_now_ns_ = now_ns;
  return now_ns;
}

FrameStatus TelemetryMonitor::on_frame(const hal::CanFrame& frame, std::uint64_t now_ns) noexcept {
  return on_frame(0U, frame, now_ns);
}

FrameStatus TelemetryMonitor::on_frame(std::uint8_t port, const hal::CanFrame& frame, std::uint64_t now_ns) noexcept {
  ++work_units_;
  if (!configured_) {
    return FrameStatus::kNotConfigured;
  }
  if (port >= cfg_.port_count) {
    ++bad_port_frames_;
    return FrameStatus::kBadPort;
  }
  const std::uint64_t now = clamp_time(now_ns);
  PortCounters& pc = ports_[port];
  ++pc.frames;
  if (frame.is_error()) {
    return handle_error_frame(pc, frame);
  }
  if (frame.is_remote()) {
    ++pc.remote_frames;
    return FrameStatus::kForeign;
  }
  if (frame.len > hal::kCanMaxDlc) {
    ++pc.invalid_frames;
    return FrameStatus::kBadDlc;
  }
  if (pc.bus_state == hal::BusState::kBusOff) {
    // A data frame can only arrive after the controller left bus-off (the
    // RESTARTED error frame may have been filtered or lost).
    pc.bus_state = hal::BusState::kErrorActive;
    ++pc.recovered_implicitly;
  }
  // The port's decoders in turn (native for 11-bit ids; DroneCAN, then J1939
  // for 29-bit ids): the first that claims the frame decides its status.
  const PortDecoders& d = cfg_.ports[port];
  FrameStatus st = FrameStatus::kForeign;
  if (!frame.is_extended()) {
    if (d.native) {
      st = handle_native(frame, now);
    }
    if (st == FrameStatus::kForeign) {
      ++pc.foreign_standard;
    }
    return st;
  }
  if (d.dronecan) {
    st = handle_dronecan(port, frame, now);
  }
  if (st == FrameStatus::kForeign && d.j1939) {
    st = handle_j1939(frame, now);
  }
  if (st == FrameStatus::kForeign) {
    ++pc.foreign_extended;
  }
  return st;
}

FrameStatus TelemetryMonitor::handle_error_frame(PortCounters& pc, const hal::CanFrame& f) noexcept {
  ++pc.error_frames;
  const std::uint32_t cls = f.id & hal::kCanEffMask;
  const auto byte = [&f](std::size_t i) -> std::uint8_t { return i < f.len ? f.data[i] : std::uint8_t{0}; };
  const bool bus_off = pc.bus_state == hal::BusState::kBusOff;
  if ((cls & hal::kCanErrTxTimeout) != 0U) {
    ++pc.tx_timeouts;
  }
  if ((cls & hal::kCanErrLostArb) != 0U) {
    ++pc.lost_arbitration;
  }
  if ((cls & hal::kCanErrCrtl) != 0U) {
    const std::uint8_t c = byte(1);
    if ((c & (hal::kCanErrCrtlRxOverflow | hal::kCanErrCrtlTxOverflow)) != 0U) {
      ++pc.controller_overflows;
    }
    if ((c & (hal::kCanErrCrtlRxPassive | hal::kCanErrCrtlTxPassive)) != 0U) {
      ++pc.error_passive_events;
      if (!bus_off) {
        pc.bus_state = hal::BusState::kErrorPassive;
      }
    } else if ((c & (hal::kCanErrCrtlRxWarning | hal::kCanErrCrtlTxWarning)) != 0U) {
      ++pc.error_warning_events;
      if (!bus_off) {
        pc.bus_state = hal::BusState::kErrorWarning;
      }
    }
    if ((c & hal::kCanErrCrtlActive) != 0U && !bus_off) {
      pc.bus_state = hal::BusState::kErrorActive;
    }
  }
  if ((cls & hal::kCanErrProt) != 0U) {
    ++pc.protocol_errors;
  }
  if ((cls & hal::kCanErrTrx) != 0U) {
    ++pc.transceiver_errors;
  }
  if ((cls & hal::kCanErrAck) != 0U) {
    ++pc.ack_errors;
  }
  if ((cls & hal::kCanErrBusError) != 0U) {
    ++pc.bus_errors;
  }
  if ((cls & hal::kCanErrCnt) != 0U) {
    pc.tx_error_count = byte(6);
    pc.rx_error_count = byte(7);
  }
  if ((cls & hal::kCanErrBusOff) != 0U) {
    ++pc.bus_off_events;
    pc.bus_state = hal::BusState::kBusOff;
  }
  if ((cls & hal::kCanErrRestarted) != 0U) {
    ++pc.restarted_events;
    pc.bus_state = hal::BusState::kErrorActive;
  }
  return FrameStatus::kErrorFrame;
}

// ------------------------------------------------------------- candidates

std::size_t TelemetryMonitor::checked_components(Quantity q) const noexcept {
  switch (q) {
    case Quantity::kPosition:
    case Quantity::kVelocity:
    case Quantity::kGoal: return 3U;  // the goal's 4th component is its id
    case Quantity::kWind: return 2U;
    default: return 1U;               // fuel remaining: [1] is the low-fuel flag
  }
}

bool TelemetryMonitor::offer(Quantity q, TelemetryMessage m, const double* values, std::size_t count,
                             bool estimated, std::uint64_t stamp_ns, Grade grade) noexcept {
  ++work_units_;
  MessageSlot& ms = messages_[to_index(m)];
  const QuantityRange& r = cfg_.ranges[to_index(q)];
  const std::size_t n = std::min<std::size_t>(count, 4U);
  const std::size_t checked = std::min(checked_components(q), n);
  for (std::size_t i = 0; i < checked; ++i) {
    if (!(values[i] >= r.min && values[i] <= r.max)) {  // NaN and inf fail too
      ++ms.counters.range_rejected;
      return false;
    }
  }
  Candidate& c = cand_[to_index(q)][src_index(source_of(m))][static_cast<std::size_t>(grade)];
  c.v = {kNaN, kNaN, kNaN, kNaN};
  for (std::size_t i = 0; i < n; ++i) {
    c.v[i] = values[i];
  }
  c.valid_ns = stamp_ns;
  c.report_ns = stamp_ns;
  c.stale_ns = ms.stale_ns;
  c.has_value = true;
  c.reported = true;
  c.last_na = false;
  c.estimated = estimated;
  return true;
}

void TelemetryMonitor::offer_not_available(Quantity q, TelemetryMessage m, std::uint64_t now_ns,
                                           Grade grade) noexcept {
  ++messages_[to_index(m)].counters.not_available;
  mark_not_available(q, m, now_ns, grade);
}

void TelemetryMonitor::mark_not_available(Quantity q, TelemetryMessage m, std::uint64_t now_ns,
                                          Grade grade) noexcept {
  ++work_units_;
  Candidate& c = cand_[to_index(q)][src_index(source_of(m))][static_cast<std::size_t>(grade)];
  c.report_ns = now_ns;
  c.stale_ns = messages_[to_index(m)].stale_ns;
  c.reported = true;
  c.last_na = true;
}

void TelemetryMonitor::offer_or_na(Quantity q, TelemetryMessage m, double value, bool estimated,
                                   std::uint64_t now_ns, Grade grade) noexcept {
  if (std::isnan(value)) {
    offer_not_available(q, m, now_ns, grade);
  } else {
    (void)offer(q, m, value, estimated, now_ns, grade);
  }
}

// ----------------------------------------------------------- message state

TelemetryMonitor::CounterVerdict TelemetryMonitor::check_counter(TelemetryMessage m, std::uint8_t counter,
                                                                 std::uint64_t now_ns) noexcept {
  MessageSlot& ms = messages_[to_index(m)];
  const auto c = static_cast<std::uint8_t>(counter & 0x0FU);
  if (!ms.have_counter) {
    ms.have_counter = true;
    ms.last_counter = c;
    return CounterVerdict::kAccept;
  }
  const auto d = static_cast<unsigned>((c - ms.last_counter) & 0x0FU);
  if (d == 0U) {
    // Repeated frame, or a sender whose task is stuck: drop. The message goes
    // stale 3 periods after its last accepted frame; update() calls that frozen.
    ++ms.counters.duplicates;
    ms.dup_seen = true;
    ms.last_dup_ns = now_ns;
    return CounterVerdict::kDuplicate;
  }
  const bool stale = !ms.ever || elapsed(now_ns, ms.last_accept_ns) > ms.stale_ns;
  if (!stale) {
    ms.counters.lost += d - 1U;  // after a stale gap the number of lost frames is unknown
  }
  ms.last_counter = c;
  return CounterVerdict::kAccept;
}

void TelemetryMonitor::note_accepted(TelemetryMessage m, std::uint64_t now_ns) noexcept {
  MessageSlot& ms = messages_[to_index(m)];
  ms.ever = true;
  ms.last_accept_ns = now_ns;
  ms.dup_seen = false;
  ++ms.counters.accepted;
}

// ---------------------------------------------------------------- DroneCAN

FrameStatus TelemetryMonitor::handle_dronecan(std::uint8_t port, const hal::CanFrame& f,
                                              std::uint64_t now_ns) noexcept {
  dronecan::MessageId id;
  if (dronecan::parse_message_id(f.id, id) != dronecan::IdStatus::kOk) {
    return FrameStatus::kForeign;
  }
  TelemetryMessage m = TelemetryMessage::kCount;
  std::uint64_t signature = 0;
  std::uint8_t node = DroneCanConfig::kAnyNode;
  switch (id.type_id) {
    case dronecan::kIceStatusTypeId:
      m = TelemetryMessage::kDroneCanIceStatus;
      signature = dronecan::kIceStatusSignature;
      node = cfg_.dronecan.engine_node_id;
      break;
    case dronecan::kStaticPressureTypeId:
      m = TelemetryMessage::kDroneCanStaticPressure;
      signature = dronecan::kStaticPressureSignature;
      node = cfg_.dronecan.air_data_node_id;
      break;
    case dronecan::kStaticTemperatureTypeId:
      m = TelemetryMessage::kDroneCanStaticTemperature;
      signature = dronecan::kStaticTemperatureSignature;
      node = cfg_.dronecan.air_data_node_id;
      break;
    default: return FrameStatus::kForeign;
  }
  if (node != DroneCanConfig::kAnyNode && id.source_node != node) {
    return FrameStatus::kForeign;
  }
  work_units_ += kDroneCanRxSlots;  // upper bound of the slot search
  MessageSlot& ms = messages_[to_index(m)];
  dronecan::Transfer t;
  const dronecan::RxStatus rs =
      reassembly_[port].accept(id, std::span<const std::uint8_t>(f.data.data(), f.len), signature, now_ns, t);
  switch (rs) {
    case dronecan::RxStatus::kTransferComplete: break;
    case dronecan::RxStatus::kInProgress: return FrameStatus::kPartial;
    case dronecan::RxStatus::kDuplicateTransfer:
      ++ms.counters.duplicates;
      ms.dup_seen = true;
      ms.last_dup_ns = now_ns;
      return FrameStatus::kDuplicate;
    case dronecan::RxStatus::kDiscarded: return FrameStatus::kDiscarded;
    case dronecan::RxStatus::kMissedStart:
    case dronecan::RxStatus::kWrongTransferId:
    case dronecan::RxStatus::kToggleError:
    case dronecan::RxStatus::kShortFrame:
    case dronecan::RxStatus::kBadCrc:
    case dronecan::RxStatus::kOverflow:
    case dronecan::RxStatus::kSlotsExhausted:
      ++ms.counters.transfer_errors;
      return FrameStatus::kTransferError;
  }

  switch (m) {
    case TelemetryMessage::kDroneCanIceStatus: {
      dronecan::IceStatus s;
      const dronecan::PayloadStatus ps = dronecan::decode_ice_status(t.payload, s);
      if (ps == dronecan::PayloadStatus::kOk && cfg_.dronecan.ecu_index != DroneCanConfig::kAnyEcu &&
          s.ecu_index != cfg_.dronecan.ecu_index) {
        return FrameStatus::kForeign;  // another engine's ECU
      }
      if (!accept_dronecan(ps, m, t, now_ns)) {
        return FrameStatus::kMalformed;
      }
      map_ice_status(s, now_ns);
      return FrameStatus::kAccepted;
    }
    case TelemetryMessage::kDroneCanStaticPressure: {
      dronecan::StaticPressure s;
      const dronecan::PayloadStatus ps = dronecan::decode_static_pressure(t.payload, s);
      return offer_dronecan(ps, m, t, Quantity::kStaticPressure, s.static_pressure_pa, now_ns);
    }
    default: {
      dronecan::StaticTemperature s;
      const dronecan::PayloadStatus ps = dronecan::decode_static_temperature(t.payload, s);
      return offer_dronecan(ps, m, t, Quantity::kOat, s.static_temperature_k, now_ns);
    }
  }
}

bool TelemetryMonitor::accept_dronecan(dronecan::PayloadStatus ps, TelemetryMessage m, const dronecan::Transfer& t,
                                       std::uint64_t now_ns) noexcept {
  MessageSlot& ms = messages_[to_index(m)];
  if (ps != dronecan::PayloadStatus::kOk) {
    ++ms.counters.decode_errors;
    return false;
  }
  ms.counters.lost += t.skipped_transfer_ids;
  note_accepted(m, now_ns);
  return true;
}

FrameStatus TelemetryMonitor::offer_dronecan(dronecan::PayloadStatus ps, TelemetryMessage m,
                                             const dronecan::Transfer& t, Quantity q, float value,
                                             std::uint64_t now_ns) noexcept {
  if (!accept_dronecan(ps, m, t, now_ns)) {
    return FrameStatus::kMalformed;
  }
  offer_or_na(q, m, static_cast<double>(value), false, now_ns);
  return FrameStatus::kAccepted;
}

void TelemetryMonitor::map_ice_status(const dronecan::IceStatus& s, std::uint64_t now_ns) noexcept {
  namespace fl = dronecan::ice_flag;
  constexpr TelemetryMessage m = TelemetryMessage::kDroneCanIceStatus;
  const std::uint32_t f = s.flags;
  const auto both = [f](std::uint32_t supported, std::uint32_t flag) {
    return (f & supported) != 0U && (f & flag) != 0U;
  };
  (void)offer(Quantity::kEngineState, m, static_cast<double>(s.state), false, now_ns);

  auto faults = static_cast<std::uint16_t>((f & fl::kGeneralError) != 0U ? engine_fault::kGeneralError : 0U);
  faults = static_cast<std::uint16_t>(
      faults | (both(fl::kDetonationSupported, fl::kDetonationObserved) ? engine_fault::kDetonation : 0U));
  faults = static_cast<std::uint16_t>(faults |
                                      (both(fl::kMisfireSupported, fl::kMisfireObserved) ? engine_fault::kMisfire : 0U));
  faults = static_cast<std::uint16_t>(
      faults | (both(fl::kTemperatureSupported, fl::kTemperatureOverheating) ? engine_fault::kOverheat : 0U));
  faults = static_cast<std::uint16_t>(
      faults | (both(fl::kCrankshaftSensorErrorSupported, fl::kCrankshaftSensorError) ? engine_fault::kCrankshaftSensor
                                                                                         : 0U));
  (void)offer(Quantity::kEngineFaults, m, static_cast<double>(faults), false, now_ns);
  auto warnings = static_cast<std::uint16_t>(
      both(fl::kOilPressureSupported, fl::kOilPressureBelowNominal) ? engine_warning::kOilPressureLow : 0U);
  warnings = static_cast<std::uint16_t>(
      warnings |
      (both(fl::kFuelPressureSupported, fl::kFuelPressureBelowNominal) ? engine_warning::kFuelPressureLow : 0U));
  (void)offer(Quantity::kEngineWarnings, m, static_cast<double>(warnings), false, now_ns);

  (void)offer(Quantity::kEngineSpeed, m, static_cast<double>(s.engine_speed_rpm), false, now_ns);
  (void)offer(Quantity::kThrottle, m, static_cast<double>(s.throttle_position_percent) / 100.0, false, now_ns);
  // DroneCAN has no power field: load x rated power, marked estimated.
  if (std::isfinite(cfg_.dronecan.rated_power_w)) {
    (void)offer(Quantity::kShaftPower, m,
                static_cast<double>(s.engine_load_percent) / 100.0 * cfg_.dronecan.rated_power_w, true, now_ns);
  }
  offer_or_na(Quantity::kCoolantTemp, m, static_cast<double>(s.coolant_temperature_k), false, now_ns);
  offer_or_na(Quantity::kOilTemp, m, static_cast<double>(s.oil_temperature_k), false, now_ns);
  offer_or_na(Quantity::kFuelFlow, m, static_cast<double>(s.fuel_consumption_rate_cm3pm), false, now_ns);
  // The ECU's barometer is a fallback for static pressure only (docs/can-notes.md 5.4).
  offer_or_na(Quantity::kStaticPressure, m, static_cast<double>(s.atmospheric_pressure_kpa) * 1000.0, false, now_ns,
              Grade::kFallback);
  // The maxima over the cylinders. Each cylinder is range-checked on its own:
  // an implausible one (a broken sensor, 65504 K) is counted and left out, so
  // it cannot void the valid cylinders' maximum. NaN is "not available".
  const QuantityRange& cht_range = cfg_.ranges[to_index(Quantity::kChtMax)];
  const QuantityRange& egt_range = cfg_.ranges[to_index(Quantity::kEgtMax)];
  MessageCounters& mc = messages_[to_index(m)].counters;
  double cht = kNaN;
  double egt = kNaN;
  bool cht_rejected = false;
  bool egt_rejected = false;
  const auto fold = [&mc](double v, const QuantityRange& r, double& max, bool& rejected) {
    if (std::isnan(v)) {
      return;
    }
    if (!(v >= r.min && v <= r.max)) {
      ++mc.range_rejected;
      rejected = true;
      return;
    }
    if (std::isnan(max) || v > max) {
      max = v;
    }
  };
  for (std::size_t i = 0; i < s.cylinder_count && i < s.cylinders.size(); ++i) {
    fold(static_cast<double>(s.cylinders[i].cylinder_head_temperature_k), cht_range, cht, cht_rejected);
    fold(static_cast<double>(s.cylinders[i].exhaust_gas_temperature_k), egt_range, egt, egt_rejected);
  }
  // No valid cylinder but a rejected one: nothing is offered (already
  // counted), the last valid value ages as after any rejected value.
  if (!std::isnan(cht) || !cht_rejected) {
    offer_or_na(Quantity::kChtMax, m, cht, false, now_ns);
  }
  if (!std::isnan(egt) || !egt_rejected) {
    offer_or_na(Quantity::kEgtMax, m, egt, false, now_ns);
  }
}

// ------------------------------------------------------------------ J1939

void TelemetryMonitor::offer_j1939(Quantity q, TelemetryMessage m, const j1939::Param& p, bool estimated,
                                   std::uint64_t now_ns, Grade grade) noexcept {
  switch (p.cls) {
    case j1939::RawClass::kValid: (void)offer(q, m, p.value, estimated, now_ns, grade); break;
    case j1939::RawClass::kNotAvailable: offer_not_available(q, m, now_ns, grade); break;
    case j1939::RawClass::kError:
      ++messages_[to_index(m)].counters.sensor_errors;
      mark_not_available(q, m, now_ns, grade);
      break;
    case j1939::RawClass::kReserved: ++messages_[to_index(m)].counters.range_rejected; break;
  }
}

template <typename Msg>
FrameStatus TelemetryMonitor::decode_j1939(j1939::DecodeStatus (*decode)(const hal::CanFrame&, Msg&),
                                           const hal::CanFrame& f, TelemetryMessage m, std::uint64_t now_ns) noexcept {
  Msg v;
  if (decode(f, v) != j1939::DecodeStatus::kOk) {
    ++mutable_counters(m).decode_errors;
    return FrameStatus::kMalformed;
  }
  note_accepted(m, now_ns);
  take_j1939(v, m, now_ns);
  return FrameStatus::kAccepted;
}

FrameStatus TelemetryMonitor::handle_j1939(const hal::CanFrame& f, std::uint64_t now_ns) noexcept {
  j1939::Id id;
  if (j1939::parse_id(f.id, id) != j1939::IdStatus::kOk) {
    return FrameStatus::kForeign;
  }
  if (cfg_.j1939.engine_source_address != J1939Config::kAnySource &&
      id.source_address != cfg_.j1939.engine_source_address) {
    return FrameStatus::kForeign;
  }
  TelemetryMessage m = TelemetryMessage::kCount;
  switch (id.pgn) {
    case j1939::kPgnEec1: m = TelemetryMessage::kJ1939Eec1; break;
    case j1939::kPgnEt1: m = TelemetryMessage::kJ1939Et1; break;
    case j1939::kPgnAmb: m = TelemetryMessage::kJ1939Amb; break;
    case j1939::kPgnLfe:
      if (!cfg_.j1939.lfe_enabled) {
        return FrameStatus::kForeign;
      }
      m = TelemetryMessage::kJ1939Lfe;
      break;
    default: return FrameStatus::kForeign;
  }
  if (f.len != j1939::kPayloadBytes) {
    ++mutable_counters(m).dlc_errors;
    return FrameStatus::kBadDlc;
  }
  switch (m) {
    case TelemetryMessage::kJ1939Eec1: return decode_j1939(j1939::decode_eec1, f, m, now_ns);
    case TelemetryMessage::kJ1939Et1: return decode_j1939(j1939::decode_et1, f, m, now_ns);
    case TelemetryMessage::kJ1939Amb: return decode_j1939(j1939::decode_amb, f, m, now_ns);
    default: return decode_j1939(j1939::decode_lfe, f, m, now_ns);
  }
}

void TelemetryMonitor::take_j1939(const j1939::Eec1& e, TelemetryMessage m, std::uint64_t now_ns) noexcept {
  offer_j1939(Quantity::kEngineSpeed, m, e.engine_speed_rpm, false, now_ns);
  // J1939 has no engine state: derive it from the speed (estimated).
  if (e.engine_speed_rpm.valid()) {
    const EngineState st =
        e.engine_speed_rpm.value >= cfg_.j1939.running_speed_rpm ? EngineState::kRunning : EngineState::kStopped;
    (void)offer(Quantity::kEngineState, m, static_cast<double>(st), true, now_ns);
  } else {
    mark_not_available(Quantity::kEngineState, m, now_ns);
  }
  if (std::isfinite(cfg_.j1939.reference_torque_nm)) {
    if (e.engine_speed_rpm.valid() && e.actual_torque_percent.valid()) {
      double net_percent = e.actual_torque_percent.value - cfg_.j1939.friction_torque_percent;
      net_percent = net_percent > 0.0 ? net_percent : 0.0;
      const double omega_rad_s = e.engine_speed_rpm.value * kTwoPi / 60.0;
      (void)offer(Quantity::kShaftPower, m, net_percent / 100.0 * cfg_.j1939.reference_torque_nm * omega_rad_s,
                  true, now_ns);
    } else {
      if (e.actual_torque_percent.cls == j1939::RawClass::kError) {
        ++mutable_counters(m).sensor_errors;
      }
      mark_not_available(Quantity::kShaftPower, m, now_ns);
    }
  }
}

void TelemetryMonitor::take_j1939(const j1939::Et1& e, TelemetryMessage m, std::uint64_t now_ns) noexcept {
  offer_j1939(Quantity::kCoolantTemp, m, e.coolant_temp_k, false, now_ns);
  offer_j1939(Quantity::kOilTemp, m, e.oil_temp_k, false, now_ns);
}

void TelemetryMonitor::take_j1939(const j1939::Amb& a, TelemetryMessage m, std::uint64_t now_ns) noexcept {
  // 0.5 kPa steps (~40 m): static pressure of last resort only.
  offer_j1939(Quantity::kStaticPressure, m, a.barometric_pressure_pa, false, now_ns, Grade::kFallback);
  offer_j1939(Quantity::kOat, m, a.ambient_air_temp_k, false, now_ns);
}

void TelemetryMonitor::take_j1939(const j1939::Lfe& l, TelemetryMessage m, std::uint64_t now_ns) noexcept {
  offer_j1939(Quantity::kFuelFlow, m, l.fuel_rate_cm3_per_min, false, now_ns);
  offer_j1939(Quantity::kThrottle, m, l.throttle_fraction, false, now_ns);
}

// ------------------------------------------------------------------ update

void TelemetryMonitor::write_state(Quantity q, const Candidate* c) noexcept {
  TelemetryState& s = state_;
  const double v0 = c != nullptr ? c->v[0] : kNaN;
  switch (q) {
    case Quantity::kEngineSpeed: s.engine_speed_rpm = v0; break;
    case Quantity::kShaftPower: s.shaft_power_w = v0; break;
    case Quantity::kAvailablePower: s.available_power_w = v0; break;
    case Quantity::kThrottle: s.throttle_fraction = v0; break;
    case Quantity::kEngineState:
      s.engine_state = c != nullptr ? static_cast<EngineState>(static_cast<std::uint8_t>(v0)) : EngineState::kUnknown;
      break;
    case Quantity::kEngineFaults:
      s.engine_fault_flags = c != nullptr ? static_cast<std::uint16_t>(v0) : std::uint16_t{0};
      break;
    case Quantity::kEngineWarnings:
      s.engine_warning_flags = c != nullptr ? static_cast<std::uint16_t>(v0) : std::uint16_t{0};
      break;
    case Quantity::kChtMax: s.cht_max_k = v0; break;
    case Quantity::kEgtMax: s.egt_max_k = v0; break;
    case Quantity::kOilTemp: s.oil_temp_k = v0; break;
    case Quantity::kCoolantTemp: s.coolant_temp_k = v0; break;
    case Quantity::kFuelFlow: s.fuel_flow_cm3_per_min = v0; break;
    case Quantity::kFuelRemaining:
      s.fuel_remaining_kg = v0;
      s.fuel_low = c != nullptr && c->v[1] != 0.0 && !std::isnan(c->v[1]);
      break;
    case Quantity::kStaticPressure: s.static_pressure_pa = v0; break;
    case Quantity::kOat: s.oat_k = v0; break;
    case Quantity::kTas: s.tas_mps = v0; break;
    case Quantity::kIas: s.ias_mps = v0; break;
    case Quantity::kPosition:
      s.position_enu_m = c != nullptr ? std::array<double, 3>{c->v[0], c->v[1], c->v[2]}
                                      : std::array<double, 3>{kNaN, kNaN, kNaN};
      break;
    case Quantity::kVelocity:
      s.velocity_enu_mps = c != nullptr ? std::array<double, 3>{c->v[0], c->v[1], c->v[2]}
                                        : std::array<double, 3>{kNaN, kNaN, kNaN};
      break;
    case Quantity::kHeading: s.heading_rad = v0; break;
    case Quantity::kGoal:
      s.goal_enu_m = c != nullptr ? std::array<double, 3>{c->v[0], c->v[1], c->v[2]}
                                  : std::array<double, 3>{kNaN, kNaN, kNaN};
      s.goal_id = c != nullptr ? static_cast<std::uint32_t>(c->v[3]) : 0U;
      break;
    case Quantity::kWind:
      s.wind_en_mps = c != nullptr ? std::array<double, 2>{c->v[0], c->v[1]} : std::array<double, 2>{kNaN, kNaN};
      break;
    case Quantity::kCount: break;
  }
}

void TelemetryMonitor::resolve(Quantity q, std::uint64_t now_ns) noexcept {
  const auto& per_source = cand_[to_index(q)];
  QuantityMeta& meta = state_.meta[to_index(q)];
  // First fresh candidate in priority order; normal grade before fallback grade.
  for (std::size_t g = 0; g < 2U; ++g) {
    for (std::size_t r = 0; r < kTelemetrySourceCount; ++r) {
      ++work_units_;
      const Candidate& c = per_source[order_[r]][g];
      if (c.has_value && !c.last_na && elapsed(now_ns, c.valid_ns) <= c.stale_ns) {
        write_state(q, &c);
        meta.updated_ns = c.valid_ns;
        meta.has_value = true;
        meta.source = src_of_index(order_[r]);
        meta.validity = QuantityValidity::kFresh;
        meta.estimated = c.estimated;
        meta.coarse = g == 1U;
        return;
      }
    }
  }
  // Nothing usable: NaN, but keep the age and origin of the newest valid value.
  write_state(q, nullptr);
  bool any_value = false;
  bool any_report = false;
  bool na_now = false;
  std::uint64_t newest_ns = 0;
  std::size_t newest_src = 0;
  std::size_t newest_grade = 0;
  for (std::size_t src = 0; src < kTelemetrySourceCount; ++src) {
    for (std::size_t g = 0; g < 2U; ++g) {
      const Candidate& c = per_source[src][g];
      any_report = any_report || c.reported;
      na_now = na_now || (c.reported && c.last_na && elapsed(now_ns, c.report_ns) <= c.stale_ns);
      if (c.has_value && (!any_value || c.valid_ns > newest_ns)) {
        any_value = true;
        newest_ns = c.valid_ns;
        newest_src = src;
        newest_grade = g;
      }
    }
  }
  meta.has_value = any_value;
  meta.updated_ns = any_value ? newest_ns : 0U;
  meta.source = any_value ? src_of_index(newest_src) : TelemetrySource::kNone;
  meta.estimated = any_value && per_source[newest_src][newest_grade].estimated;
  meta.coarse = any_value && newest_grade == 1U;
  meta.validity = na_now ? QuantityValidity::kNotAvailable
                         : (any_report ? QuantityValidity::kStale : QuantityValidity::kMissing);
}

void TelemetryMonitor::update(std::uint64_t now_ns) noexcept {
  ++work_units_;
  if (!configured_) {
    degraded_reasons_ = degraded_reason::kNotConfigured;
    return;
  }
  const std::uint64_t now = clamp_time(now_ns);
  for (std::size_t p = 0; p < cfg_.port_count; ++p) {
    if (cfg_.ports[p].dronecan) {
      reassembly_[p].expire(now);
      work_units_ += kDroneCanRxSlots;
    }
  }
  std::uint32_t fresh = 0;
  std::uint32_t stale = 0;
  for (std::size_t i = 0; i < kTelemetryMessageCount; ++i) {
    MessageSlot& ms = messages_[i];
    if (!ms.enabled) {
      continue;
    }
    const bool is_fresh = ms.ever && elapsed(now, ms.last_accept_ns) <= ms.stale_ns;
    const bool is_frozen = !is_fresh && ms.dup_seen && elapsed(now, ms.last_dup_ns) <= ms.stale_ns;
    if (!is_fresh && !ms.stale) {
      ++ms.counters.stale_events;
    }
    if (is_frozen && !ms.frozen) {
      ++ms.counters.frozen_events;
    }
    ms.stale = !is_fresh;
    ms.frozen = is_frozen;
    const std::uint32_t b = 1U << i;
    fresh |= is_fresh ? b : 0U;
    stale |= is_fresh ? 0U : b;
  }
  fresh_mask_ = fresh;
  stale_mask_ = stale;
  for (std::size_t q = 0; q < kQuantityCount; ++q) {
    resolve(static_cast<Quantity>(q), now);
  }
  state_.evaluated_ns = now;

  std::uint16_t reasons = 0;
  const std::uint16_t req = cfg_.required;
  const auto need = [&](std::uint16_t reason, bool ok) {
    if ((req & reason) != 0U && !ok) {
      reasons = static_cast<std::uint16_t>(reasons | reason);
    }
  };
  need(degraded_reason::kEnginePower,
       state_.fresh(Quantity::kShaftPower) || state_.fresh(Quantity::kAvailablePower));
  need(degraded_reason::kEngineState, state_.fresh(Quantity::kEngineState));
  need(degraded_reason::kStaticPressure, state_.fresh(Quantity::kStaticPressure));
  need(degraded_reason::kOat, state_.fresh(Quantity::kOat));
  for (std::size_t p = 0; p < cfg_.port_count; ++p) {
    const PortDecoders& d = cfg_.ports[p];
    if ((d.native || d.dronecan || d.j1939) && ports_[p].bus_state == hal::BusState::kBusOff) {
      reasons = static_cast<std::uint16_t>(reasons | degraded_reason::kBusOff);
    }
  }
  if (reasons != 0U && degraded_reasons_ == 0U) {
    ++degraded_entries_;
  }
  degraded_reasons_ = reasons;
}

TelemetryFaultSummary TelemetryMonitor::fault_summary() const noexcept {
  TelemetryFaultSummary s;
  for (const MessageSlot& ms : messages_) {
    const MessageCounters& c = ms.counters;
    s.accepted += c.accepted;
    s.dlc_errors += c.dlc_errors;
    s.crc_errors += c.crc_errors;
    s.lost += c.lost;
    s.duplicates += c.duplicates;
    s.transfer_errors += c.transfer_errors;
    s.decode_errors += c.decode_errors;
    s.range_rejected += c.range_rejected;
    s.not_available += c.not_available;
    s.sensor_errors += c.sensor_errors;
    s.stale_events += c.stale_events;
    s.frozen_events += c.frozen_events;
  }
  for (std::size_t i = 0; i < kTelemetryMessageCount; ++i) {
    s.frozen_mask |= messages_[i].frozen ? (1U << i) : 0U;
  }
  s.frames = bad_port_frames_;
  s.invalid_frames = bad_port_frames_;
  for (std::size_t p = 0; p < kTelemetryMaxPorts; ++p) {
    const PortCounters& pc = ports_[p];
    s.frames += pc.frames;
    s.foreign += pc.foreign_standard + pc.foreign_extended + pc.remote_frames;
    s.invalid_frames += pc.invalid_frames;
    s.error_frames += pc.error_frames;
    s.bus_off_events += pc.bus_off_events;
    s.error_passive_events += pc.error_passive_events;
    s.error_warning_events += pc.error_warning_events;
    s.restarted_events += pc.restarted_events;
    s.controller_overflows += pc.controller_overflows;
    if (p < cfg_.port_count && severity(pc.bus_state) > severity(s.worst_bus_state)) {
      s.worst_bus_state = pc.bus_state;
    }
    const dronecan::RxCounters& rc = reassembly_[p].counters();
    s.dronecan_transfers += rc.transfers;
    s.dronecan_malformed += rc.malformed();
    s.dronecan_slots_exhausted += rc.slots_exhausted;
  }
  s.clock_regressions = clock_regressions_;
  s.degraded_entries = degraded_entries_;
  s.fresh_mask = fresh_mask_;
  s.stale_mask = stale_mask_;
  s.degraded_reasons = degraded_reasons_;
  return s;
}

}  // namespace engine_monitor
