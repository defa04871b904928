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

FrameStatus TelemetryMonitor::handle_native(const hal::CanFrame& f, std::uint64_t now_ns) noexcept {
  MsgId id = MsgId::kPlnLimitsA;
  if (codec_.identify(f, id) != hal::native::DecodeStatus::kOk) {
    return FrameStatus::kForeign;
  }
  TelemetryMessage m = TelemetryMessage::kCount;
  if (!native_input::to_telemetry(id, m)) {
    return FrameStatus::kForeign;  // planner outputs and route commands are not telemetry
  }
  hal::native::DecodeInfo info;
  switch (id) {
    case MsgId::kEngFast: {
      hal::native::EngFast v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      if (in_range(m, info, kEfSpeed)) {
        offer_or_na(Quantity::kEngineSpeed, m, v.engine_speed_rpm, false, now_ns);
      }
      if (in_range(m, info, kEfPower) && in_range(m, info, kEfPowerSource)) {
        if (v.power_source == hal::native::PowerSource::kNotAvailable) {
          offer_not_available(Quantity::kShaftPower, m, now_ns);
        } else {
          offer_or_na(Quantity::kShaftPower, m, v.shaft_power_w,
                      v.power_source != hal::native::PowerSource::kMeasured, now_ns);
        }
      }
      if (in_range(m, info, kEfThrottle)) {
        offer_or_na(Quantity::kThrottle, m, v.throttle_pct / 100.0, false, now_ns);
      }
      if (in_range(m, info, kEfState)) {
        (void)offer(Quantity::kEngineState, m, static_cast<double>(v.engine_state), false, now_ns);
      }
      const unsigned faults = (v.general_error ? engine_fault::kGeneralError : 0U) |
                              (v.detonation ? engine_fault::kDetonation : 0U) |
                              (v.misfire ? engine_fault::kMisfire : 0U) | (v.overheat ? engine_fault::kOverheat : 0U);
      (void)offer(Quantity::kEngineFaults, m, static_cast<double>(faults), false, now_ns);
      return FrameStatus::kAccepted;
    }
    case MsgId::kEngTemp: {
      hal::native::EngTemp v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      if (in_range(m, info, kEtCht)) {
        offer_or_na(Quantity::kChtMax, m, v.cht_max_k, false, now_ns);
      }
      if (in_range(m, info, kEtEgt)) {
        offer_or_na(Quantity::kEgtMax, m, v.egt_max_k, false, now_ns);
      }
      if (in_range(m, info, kEtOil)) {
        offer_or_na(Quantity::kOilTemp, m, v.oil_temp_k, false, now_ns);
      }
      return FrameStatus::kAccepted;
    }
    case MsgId::kEngAux: {
      hal::native::EngAux v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      if (in_range(m, info, kEaPower)) {
        offer_or_na(Quantity::kAvailablePower, m, v.max_available_power_w, false, now_ns);
      }
      if (in_range(m, info, kEaFuelFlow)) {
        offer_or_na(Quantity::kFuelFlow, m, v.fuel_flow_cm3pm, false, now_ns);
      }
      if (in_range(m, info, kEaCoolant)) {
        offer_or_na(Quantity::kCoolantTemp, m, v.coolant_temp_k, false, now_ns);
      }
      const unsigned warnings = (v.oil_pressure_low ? engine_warning::kOilPressureLow : 0U) |
                                (v.fuel_pressure_low ? engine_warning::kFuelPressureLow : 0U);
      (void)offer(Quantity::kEngineWarnings, m, static_cast<double>(warnings), false, now_ns);
      return FrameStatus::kAccepted;
    }
    case MsgId::kFuelState: {
      hal::native::FuelState v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      if (in_range(m, info, kFsRemaining) && in_range(m, info, kFsSource)) {
        if (v.fuel_source == hal::native::FuelSource::kNotAvailable || std::isnan(v.fuel_remaining_kg)) {
          offer_not_available(Quantity::kFuelRemaining, m, now_ns);
        } else {
          const std::array<double, 2> fv{v.fuel_remaining_kg, v.fuel_low ? 1.0 : 0.0};
          (void)offer(Quantity::kFuelRemaining, m, fv.data(), fv.size(),
                      v.fuel_source != hal::native::FuelSource::kGauged, now_ns);
        }
      }
      return FrameStatus::kAccepted;
    }
    case MsgId::kAirData: {
      hal::native::AirData v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      if (in_range(m, info, kAdPressure)) {
        offer_or_na(Quantity::kStaticPressure, m, v.static_pressure_pa, false, now_ns);
      }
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
      return FrameStatus::kAccepted;
    }
    case MsgId::kAirSpeed: {
      hal::native::AirSpeed v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      if (in_range(m, info, kAsTas)) {
        offer_or_na(Quantity::kTas, m, v.tas_mps, false, now_ns);
      }
      if (in_range(m, info, kAsIas)) {
        offer_or_na(Quantity::kIas, m, v.ias_mps, false, now_ns);
      }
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
      return FrameStatus::kAccepted;
    }
    case MsgId::kNavPos: {
      hal::native::NavPos v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      const bool ok = in_range(m, info, kNpEast) && in_range(m, info, kNpNorth);
      if (ok && !std::isnan(v.east_m) && !std::isnan(v.north_m)) {
        nav_.pos_valid = true;
        nav_.east_m = v.east_m;
        nav_.north_m = v.north_m;
        nav_.pos_ns = now_ns;
        offer_position(now_ns);
      } else {
        nav_.pos_valid = false;
        if (ok) {
          offer_not_available(Quantity::kPosition, m, now_ns);
        }
      }
      return FrameStatus::kAccepted;
    }
    case MsgId::kNavAlt: {
      hal::native::NavAlt v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      // An unknown status code counts as INVALID: never fly on a solution of unknown quality.
      const bool status_ok = in_range(m, info, kNaStatus);
      nav_.nav_invalid = !status_ok || v.nav_status == hal::native::NavStatus::kInvalid;
      nav_.nav_degraded = status_ok && v.nav_status == hal::native::NavStatus::kDegraded;
      if (nav_.nav_invalid) {
        offer_not_available(Quantity::kHeading, m, now_ns);
      } else if (in_range(m, info, kNaHeading)) {
        offer_or_na(Quantity::kHeading, m, v.heading_deg * kDegToRad, nav_.nav_degraded, now_ns);
      }
      const bool up_ok = in_range(m, info, kNaUp);
      if (up_ok && !std::isnan(v.up_m)) {
        nav_.alt_valid = true;
        nav_.up_m = v.up_m;
        nav_.alt_ns = now_ns;
      } else {
        nav_.alt_valid = false;
        if (up_ok) {
          offer_not_available(Quantity::kPosition, m, now_ns);
        }
      }
      offer_position(now_ns);
      return FrameStatus::kAccepted;
    }
    case MsgId::kNavVel: {
      hal::native::NavVel v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      const bool ok = in_range(m, info, kNvEast) && in_range(m, info, kNvNorth) && in_range(m, info, kNvUp);
      if (!ok) {
        return FrameStatus::kAccepted;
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
      return FrameStatus::kAccepted;
    }
    case MsgId::kMsnGoalH: {
      hal::native::MsnGoalH v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      const bool ok = in_range(m, info, kGhEast) && in_range(m, info, kGhNorth) && in_range(m, info, kGhId);
      if (ok && !std::isnan(v.east_m) && !std::isnan(v.north_m)) {
        goal_.h_valid = true;
        goal_.east_m = v.east_m;
        goal_.north_m = v.north_m;
        goal_.h_id = v.goal_id;
        goal_.h_ns = now_ns;
        offer_goal(now_ns);
      } else {
        goal_.h_valid = false;
        if (ok) {
          offer_not_available(Quantity::kGoal, m, now_ns);
        }
      }
      return FrameStatus::kAccepted;
    }
    case MsgId::kMsnGoalV: {
      hal::native::MsnGoalV v;
      const FrameStatus g = native_gate(m, codec_.decode(f, v, info), info, now_ns);
      if (g != FrameStatus::kAccepted) {
        return g;
      }
      const bool ok = in_range(m, info, kGvUp) && in_range(m, info, kGvId);
      if (ok && !std::isnan(v.up_m)) {
        goal_.v_valid = true;
        goal_.up_m = v.up_m;
        goal_.v_id = v.goal_id;
        goal_.v_ns = now_ns;
        offer_goal(now_ns);
      } else {
        goal_.v_valid = false;
        if (ok) {
          offer_not_available(Quantity::kGoal, m, now_ns);
        }
      }
      return FrameStatus::kAccepted;
    }
    default: return FrameStatus::kForeign;
  }
}

}  // namespace engine_monitor
