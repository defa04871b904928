// Native-profile path of TelemetryMonitor: the bus codec (hal::native::Codec)
// checks DLC and CRC-8 and scales every signal; here the counter rule,
// plausibility, the "not available" rule and the mapping into the state.
#include <cmath>

#include "detmath/detmath.hpp"
#include "engine_monitor/native_input.hpp"
#include "engine_monitor/telemetry_monitor.hpp"

namespace engine_monitor {

namespace {

using hal::native::MsgId;
using native_input::signal_bit;

using detmath::kDegToRad;

constexpr std::uint32_t kEfSpeed = signal_bit(MsgId::kEngFast, "EngineSpeed");
constexpr std::uint32_t kEfPower = signal_bit(MsgId::kEngFast, "ShaftPower");
constexpr std::uint32_t kEfThrottle = signal_bit(MsgId::kEngFast, "Throttle");
constexpr std::uint32_t kEfState = signal_bit(MsgId::kEngFast, "EngineState");
constexpr std::uint32_t kEfPowerSource = signal_bit(MsgId::kEngFast, "PowerSource");
constexpr std::uint32_t kEtCht = signal_bit(MsgId::kEngTemp, "CylHeadTempMax");
constexpr std::uint32_t kEtEgt = signal_bit(MsgId::kEngTemp, "ExhaustGasTempMax");
constexpr std::uint32_t kEtOil = signal_bit(MsgId::kEngTemp, "OilTemp");
constexpr std::uint32_t kEaPower = signal_bit(MsgId::kEngAux, "MaxAvailablePower");
constexpr std::uint32_t kEaFuelFlow = signal_bit(MsgId::kEngAux, "FuelFlow");
constexpr std::uint32_t kEaCoolant = signal_bit(MsgId::kEngAux, "CoolantTemp");
constexpr std::uint32_t kFsRemaining = signal_bit(MsgId::kFuelState, "FuelRemaining");
constexpr std::uint32_t kFsSource = signal_bit(MsgId::kFuelState, "FuelSource");
constexpr std::uint32_t kAdPressure = signal_bit(MsgId::kAirData, "StaticPressure");
constexpr std::uint32_t kAdOat = signal_bit(MsgId::kAirData, "OutsideAirTemp");
constexpr std::uint32_t kAdOatSource = signal_bit(MsgId::kAirData, "OatSource");
constexpr std::uint32_t kAsTas = signal_bit(MsgId::kAirSpeed, "TrueAirspeed");
constexpr std::uint32_t kAsIas = signal_bit(MsgId::kAirSpeed, "IndicatedAirspeed");
constexpr std::uint32_t kAsWindE = signal_bit(MsgId::kAirSpeed, "WindEast");
constexpr std::uint32_t kAsWindN = signal_bit(MsgId::kAirSpeed, "WindNorth");
constexpr std::uint32_t kNpEast = signal_bit(MsgId::kNavPos, "PositionEast");
constexpr std::uint32_t kNpNorth = signal_bit(MsgId::kNavPos, "PositionNorth");
constexpr std::uint32_t kNaUp = signal_bit(MsgId::kNavAlt, "PositionUp");
constexpr std::uint32_t kNaHeading = signal_bit(MsgId::kNavAlt, "Heading");
constexpr std::uint32_t kNaStatus = signal_bit(MsgId::kNavAlt, "NavStatus");
constexpr std::uint32_t kNvEast = signal_bit(MsgId::kNavVel, "VelocityEast");
constexpr std::uint32_t kNvNorth = signal_bit(MsgId::kNavVel, "VelocityNorth");
constexpr std::uint32_t kNvUp = signal_bit(MsgId::kNavVel, "VelocityUp");
constexpr std::uint32_t kGhEast = signal_bit(MsgId::kMsnGoalH, "GoalEast");
constexpr std::uint32_t kGhNorth = signal_bit(MsgId::kMsnGoalH, "GoalNorth");
constexpr std::uint32_t kGhId = signal_bit(MsgId::kMsnGoalH, "GoalId");
constexpr std::uint32_t kGvUp = signal_bit(MsgId::kMsnGoalV, "GoalUp");
constexpr std::uint32_t kGvId = signal_bit(MsgId::kMsnGoalV, "GoalId");

// A renamed signal in the bus table must break the build here, not silently
// disable a range check.
static_assert(kEfSpeed != 0U && kEfPower != 0U && kEfThrottle != 0U && kEfState != 0U && kEfPowerSource != 0U);
static_assert(kEtCht != 0U && kEtEgt != 0U && kEtOil != 0U && kEaPower != 0U && kEaFuelFlow != 0U &&
              kEaCoolant != 0U);
static_assert(kFsRemaining != 0U && kFsSource != 0U && kAdPressure != 0U && kAdOat != 0U && kAdOatSource != 0U);
static_assert(kAsWindE != 0U && kAsWindN != 0U);
static_assert(kAsTas != 0U && kAsIas != 0U && kNpEast != 0U && kNpNorth != 0U && kNaUp != 0U && kNaHeading != 0U &&
              kNaStatus != 0U);
static_assert(kNvEast != 0U && kNvNorth != 0U && kNvUp != 0U && kGhEast != 0U && kGhNorth != 0U && kGhId != 0U &&
              kGvUp != 0U && kGvId != 0U);

[[nodiscard]] constexpr std::uint64_t elapsed(std::uint64_t now_ns, std::uint64_t then_ns) noexcept {
  return now_ns > then_ns ? now_ns - then_ns : 0U;
}

}  // namespace

FrameStatus TelemetryMonitor::native_gate(TelemetryMessage m, hal::native::DecodeStatus st,
                                          const hal::native::DecodeInfo& info, std::uint64_t now_ns) noexcept {
  MessageCounters& c = messages_[to_index(m)].counters;
  switch (st) {
    case hal::native::DecodeStatus::kOk:
    case hal::native::DecodeStatus::kOutOfRange: break;
    case hal::native::DecodeStatus::kWrongDlc: ++c.dlc_errors; return FrameStatus::kBadDlc;
    case hal::native::DecodeStatus::kBadCrc: ++c.crc_errors; return FrameStatus::kBadCrc;
    default: ++c.decode_errors; return FrameStatus::kMalformed;
  }
  if (!info.has_counter) {
    ++c.decode_errors;  // every input is protected (static_assert in native_input.hpp)
    return FrameStatus::kMalformed;
  }
  if (check_counter(m, info.counter, now_ns) == CounterVerdict::kDuplicate) {
    return FrameStatus::kDuplicate;
  }
  note_accepted(m, now_ns);
  return FrameStatus::kAccepted;
}

bool TelemetryMonitor::in_range(TelemetryMessage m, const hal::native::DecodeInfo& info, std::uint32_t bit) noexcept {
  if ((info.out_of_range_mask & bit) != 0U) {
    ++messages_[to_index(m)].counters.range_rejected;
    return false;
  }
  return true;
}

void TelemetryMonitor::offer_position(std::uint64_t now_ns) noexcept {
  if (nav_.nav_invalid) {
    mark_not_available(Quantity::kPosition, TelemetryMessage::kNativeNavAlt, now_ns);
    return;
  }
  const MessageSlot& mp = messages_[to_index(TelemetryMessage::kNativeNavPos)];
  const MessageSlot& ma = messages_[to_index(TelemetryMessage::kNativeNavAlt)];
  if (!nav_.pos_valid || !nav_.alt_valid || elapsed(now_ns, nav_.pos_ns) > mp.stale_ns ||
      elapsed(now_ns, nav_.alt_ns) > ma.stale_ns) {
    return;  // wait for the other half
  }
  const bool pos_older = nav_.pos_ns <= nav_.alt_ns;
  const std::array<double, 3> v{nav_.east_m, nav_.north_m, nav_.up_m};
  (void)offer(Quantity::kPosition, pos_older ? TelemetryMessage::kNativeNavPos : TelemetryMessage::kNativeNavAlt,
              v.data(), v.size(), nav_.nav_degraded, pos_older ? nav_.pos_ns : nav_.alt_ns);
}

void TelemetryMonitor::offer_goal(std::uint64_t now_ns) noexcept {
  const MessageSlot& mh = messages_[to_index(TelemetryMessage::kNativeGoalH)];
  const MessageSlot& mv = messages_[to_index(TelemetryMessage::kNativeGoalV)];
  if (!goal_.h_valid || !goal_.v_valid || goal_.h_id != goal_.v_id || elapsed(now_ns, goal_.h_ns) > mh.stale_ns ||
      elapsed(now_ns, goal_.v_ns) > mv.stale_ns) {
    return;  // halves of different goals, or one missing: keep the last complete goal
  }
  const bool h_older = goal_.h_ns <= goal_.v_ns;
  const std::array<double, 4> v{goal_.east_m, goal_.north_m, goal_.up_m, static_cast<double>(goal_.h_id)};
  (void)offer(Quantity::kGoal, h_older ? TelemetryMessage::kNativeGoalH : TelemetryMessage::kNativeGoalV, v.data(),
              v.size(), false, h_older ? goal_.h_ns : goal_.v_ns);
}

void TelemetryMonitor::offer_in_range(Quantity q, TelemetryMessage m, const NativeInfo& info, std::uint32_t bit,
                                      double value, std::uint64_t now_ns) noexcept {
  if (in_range(m, info, bit)) {
    offer_or_na(q, m, value, false, now_ns);
  }
}

bool TelemetryMonitor::stage_half(bool in_range_ok, bool given, bool& valid, std::uint64_t& stamp_ns, Quantity q,
                                  TelemetryMessage m, std::uint64_t now_ns) noexcept {
  valid = in_range_ok && given;
  if (valid) {
    stamp_ns = now_ns;
  } else if (in_range_ok) {
    offer_not_available(q, m, now_ns);  // the sender said NA (out of range was counted by in_range())
  }
  return valid;
}

template <typename Msg>
FrameStatus TelemetryMonitor::decode_native(const hal::CanFrame& f, TelemetryMessage m, std::uint64_t now_ns) noexcept {
  Msg v;
  NativeInfo info;
  const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
  if (g == FrameStatus::kAccepted) {
    take_native(v, m, info, now_ns);
  }
  return g;
}

// ---- the mapping of each accepted input message into the state

void TelemetryMonitor::take_native(const hal::native::EngFast& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  offer_in_range(Quantity::kEngineSpeed, m, info, kEfSpeed, v.engine_speed_rpm, now_ns);
  if (in_range(m, info, kEfPower) && in_range(m, info, kEfPowerSource)) {
    if (v.power_source == hal::native::PowerSource::kNotAvailable) {
      offer_not_available(Quantity::kShaftPower, m, now_ns);
    } else {
      offer_or_na(Quantity::kShaftPower, m, v.shaft_power_w,
                  v.power_source != hal::native::PowerSource::kMeasured, now_ns);
    }
  }
  offer_in_range(Quantity::kThrottle, m, info, kEfThrottle, v.throttle_pct / 100.0, now_ns);
  if (in_range(m, info, kEfState)) {
    (void)offer(Quantity::kEngineState, m, static_cast<double>(v.engine_state), false, now_ns);
  }
  const unsigned faults = (v.general_error ? engine_fault::kGeneralError : 0U) |
                          (v.detonation ? engine_fault::kDetonation : 0U) |
                          (v.misfire ? engine_fault::kMisfire : 0U) | (v.overheat ? engine_fault::kOverheat : 0U);
  (void)offer(Quantity::kEngineFaults, m, static_cast<double>(faults), false, now_ns);
}

void TelemetryMonitor::take_native(const hal::native::EngTemp& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  offer_in_range(Quantity::kChtMax, m, info, kEtCht, v.cht_max_k, now_ns);
  offer_in_range(Quantity::kEgtMax, m, info, kEtEgt, v.egt_max_k, now_ns);
  offer_in_range(Quantity::kOilTemp, m, info, kEtOil, v.oil_temp_k, now_ns);
}

void TelemetryMonitor::take_native(const hal::native::EngAux& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  offer_in_range(Quantity::kAvailablePower, m, info, kEaPower, v.max_available_power_w, now_ns);
  offer_in_range(Quantity::kFuelFlow, m, info, kEaFuelFlow, v.fuel_flow_cm3pm, now_ns);
  offer_in_range(Quantity::kCoolantTemp, m, info, kEaCoolant, v.coolant_temp_k, now_ns);
  const unsigned warnings = (v.oil_pressure_low ? engine_warning::kOilPressureLow : 0U) |
                            (v.fuel_pressure_low ? engine_warning::kFuelPressureLow : 0U);
  (void)offer(Quantity::kEngineWarnings, m, static_cast<double>(warnings), false, now_ns);
}

void TelemetryMonitor::take_native(const hal::native::FuelState& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  if (in_range(m, info, kFsRemaining) && in_range(m, info, kFsSource)) {
    if (v.fuel_source == hal::native::FuelSource::kNotAvailable || std::isnan(v.fuel_remaining_kg)) {
      offer_not_available(Quantity::kFuelRemaining, m, now_ns);
    } else {
      const std::array<double, 2> fv{v.fuel_remaining_kg, v.fuel_low ? 1.0 : 0.0};
      (void)offer(Quantity::kFuelRemaining, m, fv.data(), fv.size(),
                  v.fuel_source != hal::native::FuelSource::kGauged, now_ns);
    }
  }
}

void TelemetryMonitor::take_native(const hal::native::AirData& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  offer_in_range(Quantity::kStaticPressure, m, info, kAdPressure, v.static_pressure_pa, now_ns);
  if (in_range(m, info, kAdOat) && in_range(m, info, kAdOatSource)) {
    switch (v.oat_source) {
      case hal::native::OatSource::kExternalProbe:
        offer_or_na(Quantity::kOat, m, v.oat_k, false, now_ns);
        break;
      case hal::native::OatSource::kSensorDie:  // measured, but biased by the sensor's own heat
        offer_or_na(Quantity::kOat, m, v.oat_k, true, now_ns);
        break;
      case hal::native::OatSource::kIsaAssumed:
        if (cfg_.native.accept_isa_assumed_oat) {
          offer_or_na(Quantity::kOat, m, v.oat_k, true, now_ns);
        } else {
          offer_not_available(Quantity::kOat, m, now_ns);
        }
        break;
      case hal::native::OatSource::kNotAvailable: offer_not_available(Quantity::kOat, m, now_ns); break;
    }
  }
}

void TelemetryMonitor::take_native(const hal::native::AirSpeed& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  offer_in_range(Quantity::kTas, m, info, kAsTas, v.tas_mps, now_ns);
  offer_in_range(Quantity::kIas, m, info, kAsIas, v.ias_mps, now_ns);
  // Wind: both components or none (a receiver from before the wind
  // signals sees reserved bits; NA from a sender without an estimate).
  if (in_range(m, info, kAsWindE) && in_range(m, info, kAsWindN)) {
    if (std::isnan(v.wind_east_mps) || std::isnan(v.wind_north_mps)) {
      offer_not_available(Quantity::kWind, m, now_ns);
    } else {
      const double w[2] = {v.wind_east_mps, v.wind_north_mps};
      (void)offer(Quantity::kWind, m, w, 2U, false, now_ns);
    }
  }
}

void TelemetryMonitor::take_native(const hal::native::NavPos& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  const bool ok = in_range(m, info, kNpEast) && in_range(m, info, kNpNorth);
  const bool given = !std::isnan(v.east_m) && !std::isnan(v.north_m);
  if (stage_half(ok, given, nav_.pos_valid, nav_.pos_ns, Quantity::kPosition, m, now_ns)) {
    nav_.east_m = v.east_m;
    nav_.north_m = v.north_m;
    offer_position(now_ns);
  }
}

void TelemetryMonitor::take_native(const hal::native::NavAlt& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  // An unknown status code counts as INVALID: never fly on a solution of unknown quality.
  const bool status_ok = in_range(m, info, kNaStatus);
  nav_.nav_invalid = !status_ok || v.nav_status == hal::native::NavStatus::kInvalid;
  nav_.nav_degraded = status_ok && v.nav_status == hal::native::NavStatus::kDegraded;
  if (nav_.nav_invalid) {
    offer_not_available(Quantity::kHeading, m, now_ns);
  } else if (in_range(m, info, kNaHeading)) {
    offer_or_na(Quantity::kHeading, m, v.heading_deg * kDegToRad, nav_.nav_degraded, now_ns);
  }
  if (stage_half(in_range(m, info, kNaUp), !std::isnan(v.up_m), nav_.alt_valid, nav_.alt_ns, Quantity::kPosition, m,
                 now_ns)) {
    nav_.up_m = v.up_m;
  }
  offer_position(now_ns);
}

void TelemetryMonitor::take_native(const hal::native::NavVel& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  const bool ok = in_range(m, info, kNvEast) && in_range(m, info, kNvNorth) && in_range(m, info, kNvUp);
  if (!ok) {
    return;
  }
  const MessageSlot& ma = messages_[to_index(TelemetryMessage::kNativeNavAlt)];
  const bool status_fresh = ma.ever && elapsed(now_ns, ma.last_accept_ns) <= ma.stale_ns;
  if (std::isnan(v.vel_east_mps) || std::isnan(v.vel_north_mps) || std::isnan(v.vel_up_mps) ||
      (status_fresh && nav_.nav_invalid)) {
    offer_not_available(Quantity::kVelocity, m, now_ns);
  } else {
    const std::array<double, 3> vel{v.vel_east_mps, v.vel_north_mps, v.vel_up_mps};
    (void)offer(Quantity::kVelocity, m, vel.data(), vel.size(), status_fresh && nav_.nav_degraded, now_ns);
  }
}

void TelemetryMonitor::take_native(const hal::native::MsnGoalH& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  const bool ok = in_range(m, info, kGhEast) && in_range(m, info, kGhNorth) && in_range(m, info, kGhId);
  const bool given = !std::isnan(v.east_m) && !std::isnan(v.north_m);
  if (stage_half(ok, given, goal_.h_valid, goal_.h_ns, Quantity::kGoal, m, now_ns)) {
    goal_.east_m = v.east_m;
    goal_.north_m = v.north_m;
    goal_.h_id = v.goal_id;
    offer_goal(now_ns);
  }
}

void TelemetryMonitor::take_native(const hal::native::MsnGoalV& v, TelemetryMessage m, const NativeInfo& info,
                                   std::uint64_t now_ns) noexcept {
  const bool ok = in_range(m, info, kGvUp) && in_range(m, info, kGvId);
  if (stage_half(ok, !std::isnan(v.up_m), goal_.v_valid, goal_.v_ns, Quantity::kGoal, m, now_ns)) {
    goal_.up_m = v.up_m;
    goal_.v_id = v.goal_id;
    offer_goal(now_ns);
  }
}

FrameStatus TelemetryMonitor::handle_native(const hal::CanFrame& f, std::uint64_t now_ns) noexcept {
  MsgId id = MsgId::kPlnLimitsA;
  if (codec_.identify(f, id) != hal::native::DecodeStatus::kOk) {
    return FrameStatus::kForeign;
  }
  TelemetryMessage m = TelemetryMessage::kCount;
  if (!native_input::to_telemetry(id, m)) {
    return FrameStatus::kForeign;  // planner outputs and route commands are not telemetry
  }
  switch (id) {
    case MsgId::kEngFast: return decode_native<hal::native::EngFast>(f, m, now_ns);
    case MsgId::kEngTemp: return decode_native<hal::native::EngTemp>(f, m, now_ns);
    case MsgId::kEngAux: return decode_native<hal::native::EngAux>(f, m, now_ns);
    case MsgId::kFuelState: return decode_native<hal::native::FuelState>(f, m, now_ns);
    case MsgId::kAirData: return decode_native<hal::native::AirData>(f, m, now_ns);
    case MsgId::kAirSpeed: return decode_native<hal::native::AirSpeed>(f, m, now_ns);
    case MsgId::kNavPos: return decode_native<hal::native::NavPos>(f, m, now_ns);
    case MsgId::kNavAlt: return decode_native<hal::native::NavAlt>(f, m, now_ns);
    case MsgId::kNavVel: return decode_native<hal::native::NavVel>(f, m, now_ns);
    case MsgId::kMsnGoalH: return decode_native<hal::native::MsnGoalH>(f, m, now_ns);
    case MsgId::kMsnGoalV: return decode_native<hal::native::MsnGoalV>(f, m, now_ns);
    default: return FrameStatus::kForeign;
  }
}

}  // namespace engine_monitor
