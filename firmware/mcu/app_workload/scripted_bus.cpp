#include "scripted_bus.hpp"

#include <cmath>
#include <memory>

#include "perf_model/atmosphere.hpp"
#include "perf_model/performance_model.hpp"

namespace uavw {

// ---- ScriptedPort -------------------------------------------------------------

hal::TxStatus ScriptedPort::send(const hal::CanFrame& frame) noexcept {
  if (tx_count_ >= kTxCapacity) {
    ++counters_.tx_retry;  // as a full socket buffer would answer
    return hal::TxStatus::kRetryLater;
  }
  tx_[tx_count_++] = frame;
  ++counters_.tx_frames;
  return hal::TxStatus::kOk;
}

hal::RxStatus ScriptedPort::receive(hal::CanFrame& out) noexcept {
  if (rx_count_ == 0U) {
    return hal::RxStatus::kEmpty;
  }
  out = rx_[rx_head_];
  rx_head_ = (rx_head_ + 1U) % kRxCapacity;
  --rx_count_;
  ++counters_.rx_frames;
  return hal::RxStatus::kFrame;
}

bool ScriptedPort::push_rx(const hal::CanFrame& f) noexcept {
  if (rx_count_ >= kRxCapacity) {
    ++counters_.rx_overflow;
    return false;
  }
  rx_[(rx_head_ + rx_count_) % kRxCapacity] = f;
  ++rx_count_;
  return true;
}

void ScriptedPort::reset() noexcept {
  rx_head_ = 0;
  rx_count_ = 0;
  tx_count_ = 0;
  counters_ = hal::PortCounters{};
}

// ---- ScriptedPeer -------------------------------------------------------------

void ScriptedPeer::queue(hal::native::EncodeStatus st, const hal::CanFrame& f) noexcept {
  if (st != hal::native::EncodeStatus::kOk) {
    ++counters_.encode_errors;  // sent anyway: the application must cope
  }
  if (port_.push_rx(f)) {
    ++counters_.frames_sent;
  } else {
    ++counters_.queue_full;
  }
}

void ScriptedPeer::reset() noexcept {
  tx_counters_ = hal::native::TxCounters{};
  last_decision_ = hal::native::RouteDecision{};
  counters_ = PeerCounters{};
  // The assembler has no reset of its own: rebuild it in place (no heap).
  std::destroy_at(&assembler_);
  std::construct_at(&assembler_, codec_);
}

void ScriptedPeer::publish() noexcept {
  using namespace hal::native;
  const PeerTruth& t = truth;
  // Air at the aircraft's altitude on an ISA day; the engine gives the model's
  // corrected-lapse power, so the health factor the application derives is 1.
  const double p_pa = perf_model::isa_pressure_pa(t.up_m);
  const double temp_k = perf_model::isa_temperature_k(t.up_m);
  const double full_w =
      t.health * t.power_sl_w * perf_model::power_lapse_ratio(perf_model::LapseLaw::kCorrected, p_pa, temp_k);
  hal::CanFrame f;

  EngFast ef;
  ef.engine_speed_rpm = t.engine_speed_rpm;
  ef.shaft_power_w = t.throttle_pct / 100.0 * full_w;
  ef.throttle_pct = t.throttle_pct;
  ef.engine_state = t.engine_state;
  ef.power_source = PowerSource::kMeasured;
  queue(codec_.encode(ef, tx_counters_.next(MsgId::kEngFast), f), f);

  EngTemp et;
  et.cht_max_k = t.cht_k;
  et.egt_max_k = t.egt_k;
  et.oil_temp_k = t.oil_k;
  queue(codec_.encode(et, tx_counters_.next(MsgId::kEngTemp), f), f);

  EngAux ea;
  ea.max_available_power_w = full_w;
  ea.fuel_flow_cm3pm = t.fuel_flow_cm3pm;
  ea.coolant_temp_k = 360.0;
  queue(codec_.encode(ea, tx_counters_.next(MsgId::kEngAux), f), f);

  FuelState fs;
  fs.fuel_remaining_kg = t.fuel_kg;
  fs.fuel_source = FuelSource::kGauged;
  queue(codec_.encode(fs, tx_counters_.next(MsgId::kFuelState), f), f);

  AirData ad;
  ad.static_pressure_pa = p_pa;
  ad.oat_k = temp_k;
  ad.oat_source = OatSource::kExternalProbe;
  queue(codec_.encode(ad, tx_counters_.next(MsgId::kAirData), f), f);

  AirSpeed as;
  as.tas_mps = t.tas_mps;
  as.ias_mps = t.tas_mps * std::sqrt(p_pa * perf_model::isa::kSeaLevelTemperatureK /
                                     (perf_model::isa::kSeaLevelPressurePa * temp_k));
  as.wind_east_mps = t.wind_east_mps;
  as.wind_north_mps = t.wind_north_mps;
  queue(codec_.encode(as, tx_counters_.next(MsgId::kAirSpeed), f), f);

  if (send_nav) {
    NavPos np;
    np.east_m = t.east_m;
    np.north_m = t.north_m;
    queue(codec_.encode(np, tx_counters_.next(MsgId::kNavPos), f), f);
    NavAlt na;
    na.up_m = t.up_m;
    na.heading_deg = t.heading_deg;
    na.nav_status = NavStatus::kValid;
    queue(codec_.encode(na, tx_counters_.next(MsgId::kNavAlt), f), f);
    NavVel nv;
    nv.vel_east_mps = t.vel_east_mps;
    nv.vel_north_mps = t.vel_north_mps;
    nv.vel_up_mps = 0.0;
    queue(codec_.encode(nv, tx_counters_.next(MsgId::kNavVel), f), f);
  }

  MsnGoalH gh;
  gh.east_m = t.goal_east_m;
  gh.north_m = t.goal_north_m;
  gh.goal_id = t.goal_id;
  queue(codec_.encode(gh, tx_counters_.next(MsgId::kMsnGoalH), f), f);
  MsnGoalV gv;
  gv.up_m = t.goal_up_m;
  gv.goal_id = t.goal_id;
  queue(codec_.encode(gv, tx_counters_.next(MsgId::kMsnGoalV), f), f);
}

void ScriptedPeer::receive(std::uint64_t now_ns) noexcept {
  using hal::native::MsgId;
  using hal::native::RouteRxEvent;
  for (std::size_t i = 0; i < port_.tx_count(); ++i) {
    const hal::CanFrame& f = port_.tx(i);
    MsgId id = MsgId::kPlnLimitsA;
    if (codec_.identify(f, id) == hal::native::DecodeStatus::kOk) {
      switch (id) {
        case MsgId::kPlnLimitsA: ++counters_.limits_a; break;
        case MsgId::kPlnLimitsB: ++counters_.limits_b; break;
        case MsgId::kPlnHeartbeat: ++counters_.heartbeats; break;
        case MsgId::kPlnRouteHdr:
        case MsgId::kPlnRouteOrigin:
        case MsgId::kPlnRouteWp:
        case MsgId::kPlnRouteEnd: ++counters_.route_frames; break;
        default: ++counters_.other_frames; break;
      }
    } else {
      ++counters_.other_frames;
    }
    if (assembler_.on_frame(f, now_ns) == RouteRxEvent::kDecided) {
      last_decision_ = assembler_.decision();
      ++counters_.transfers_decided;
      if (last_decision_.status == hal::native::RouteAckStatus::kAccepted) {
        ++counters_.transfers_accepted;
      }
      hal::CanFrame ack;
      queue(codec_.encode(hal::native::to_ack(last_decision_), tx_counters_.next(MsgId::kPlnRouteAck), ack), ack);
      ++counters_.acks_sent;
    }
  }
  port_.clear_tx();
}

}  // namespace uavw
