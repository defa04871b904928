#include "peer.hpp"

#include <cmath>

#include "engine_monitor/native_input.hpp"
#include "hal/bits.hpp"

namespace fwtest {

using hal::native::MsgId;

double isa_temperature_k(double altitude_m) { return 288.15 - 0.0065 * altitude_m; }

double isa_pressure_pa(double altitude_m) {
  return 101325.0 * std::pow(isa_temperature_k(altitude_m) / 288.15, 9.80665 / (287.05287 * 0.0065));
}

double lapse_power_w(double power_sl_w, double pressure_pa, double temperature_k) {
  return power_sl_w * (1.11 * (pressure_pa / 101325.0) * std::sqrt(288.15 / temperature_k) - 0.11);
}

Peer::Peer(sim_bus::VirtualPort& port, std::uint16_t id_base) : port_(port), assembler_(codec_) {
  (void)codec_.set_id_base(id_base);
  for (const auto& r : engine_monitor::native_input::kInputs) {
    enabled_[static_cast<std::size_t>(r.id)] = true;
  }
}

void Peer::reserve(std::size_t n) {
  routes_.reserve(n);
  heartbeats_.reserve(n);
  heartbeat_ns_.reserve(n);
  limits_a_.reserve(n);
  limits_a_ns_.reserve(n);
  limits_b_.reserve(n);
  path_.reserve(hal::native::kMaxWireRouteWaypoints + 1U);
}

void Peer::enable(MsgId m, bool on) { enabled_[static_cast<std::size_t>(m)] = on; }

void Peer::enable_all(bool on) {
  for (const auto& r : engine_monitor::native_input::kInputs) {
    enabled_[static_cast<std::size_t>(r.id)] = on;
  }
}

void Peer::inject(MsgId m, Fault f, int frames) {
  faults_[static_cast<std::size_t>(m)] = Pending{true, f, frames};
}

void Peer::send_raw(const hal::CanFrame& f) { (void)port_.send(f); }

hal::CanFrame Peer::encode(MsgId m, std::uint8_t counter) const {
  using namespace hal::native;
  const Truth& t = truth;
  const double p = isa_pressure_pa(t.up_m);
  const double temp = isa_temperature_k(t.up_m) + t.isa_offset_k;
  const double heading_rad = t.heading_deg * kPi / 180.0;
  hal::CanFrame f;
  // Each message from the truth (designated fields; the rest keep their defaults).
  const auto put = [&](const auto& v) { (void)codec_.encode(v, counter, f); };
  switch (m) {
    case MsgId::kEngFast:
      put(EngFast{.engine_speed_rpm = t.engine_speed_rpm,
                  .shaft_power_w = t.throttle_pct / 100.0 * t.health * lapse_power_w(t.power_sl_w, p, temp),
                  .throttle_pct = t.throttle_pct,
                  .engine_state = t.engine_state,
                  .power_source = t.power_source});
      break;
    case MsgId::kEngTemp: put(EngTemp{.cht_max_k = t.cht_k, .egt_max_k = t.egt_k, .oil_temp_k = t.oil_k}); break;
    case MsgId::kEngAux:
      put(EngAux{.max_available_power_w = t.health * lapse_power_w(t.power_sl_w, p, temp),
                 .fuel_flow_cm3pm = t.fuel_flow_cm3pm,
                 .coolant_temp_k = std::nan("")});
      break;
    case MsgId::kFuelState: put(FuelState{.fuel_remaining_kg = t.fuel_kg, .fuel_source = t.fuel_source}); break;
    case MsgId::kAirData:
      put(AirData{.static_pressure_pa = p, .oat_k = temp, .oat_source = OatSource::kExternalProbe});
      break;
    case MsgId::kAirSpeed:
      // IAS ~ TAS sqrt(rho / rho0) (incompressible; only informational here).
      put(AirSpeed{.tas_mps = t.tas_mps,
                   .ias_mps = t.tas_mps * std::sqrt((p / (287.05287 * temp)) / 1.225),
                   .wind_east_mps = t.wind_east_mps,
                   .wind_north_mps = t.wind_north_mps});
      break;
    case MsgId::kNavPos: put(NavPos{.east_m = t.east_m, .north_m = t.north_m}); break;
    case MsgId::kNavAlt: put(NavAlt{.up_m = t.up_m, .heading_deg = t.heading_deg, .nav_status = t.nav_status}); break;
    case MsgId::kNavVel:
      put(NavVel{.vel_east_mps = t.tas_mps * std::sin(heading_rad),
                 .vel_north_mps = t.tas_mps * std::cos(heading_rad),
                 .vel_up_mps = 0.0});
      break;
    case MsgId::kMsnGoalH:
      put(MsnGoalH{.east_m = t.goal_east_m, .north_m = t.goal_north_m, .goal_id = t.goal_id});
      break;
    case MsgId::kMsnGoalV: put(MsnGoalV{.up_m = t.goal_up_m, .goal_id = t.goal_id}); break;
    default: break;
  }
  return f;
}

void Peer::advance_kinematics(std::uint64_t now_ns) {
  if (!kin_started_) {
    kin_started_ = true;
    last_kin_ns_ = now_ns;
    return;
  }
  const double dt = static_cast<double>(now_ns - last_kin_ns_) * 1e-9;
  last_kin_ns_ = now_ns;
  if (!follow_route || !have_path_) {
    return;
  }
  if (fly_planning_airspeed && planning_airspeed_mps_ > 0.0) {
    truth.tas_mps = planning_airspeed_mps_;
  }
  double dist = truth.tas_mps * dt;
  for (int guard = 0; guard < 300 && dist > 0.0 && path_next_ < path_.size(); ++guard) {
    const hal::native::RouteWaypoint& w = path_[path_next_];
    const double dx = w.east_m - truth.east_m;
    const double dy = w.north_m - truth.north_m;
    const double dz = w.up_m - truth.up_m;
    const double rem = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (std::hypot(dx, dy) > 1e-6) {
      double h = std::atan2(dx, dy) * 180.0 / kPi;
      truth.heading_deg = h < 0.0 ? h + 360.0 : h;
    }
    if (rem <= dist) {
      truth.east_m = w.east_m;
      truth.north_m = w.north_m;
      truth.up_m = w.up_m;
      dist -= rem;
      ++path_next_;
    } else {
      truth.east_m += dx / rem * dist;
      truth.north_m += dy / rem * dist;
      truth.up_m += dz / rem * dist;
      dist = 0.0;
    }
  }
}

void Peer::publish(std::uint64_t now_ns) {
  advance_kinematics(now_ns);
  for (const auto& r : engine_monitor::native_input::kInputs) {
    const auto i = static_cast<std::size_t>(r.id);
    const std::uint64_t period = hal::native::period_ns(r.id);
    if (!started_[i]) {
      started_[i] = true;
      next_ns_[i] = now_ns;
    }
    if (now_ns < next_ns_[i]) {
      continue;
    }
    next_ns_[i] = next_ns_[i] + period > now_ns ? next_ns_[i] + period : now_ns + period;
    const bool goal_msg = r.id == MsgId::kMsnGoalH || r.id == MsgId::kMsnGoalV;
    if (!enabled_[i] || (goal_msg && !truth.send_goal)) {
      continue;
    }
    Pending& pf = faults_[i];
    const bool faulty = pf.active && pf.frames > 0;
    const Fault fault = pf.fault;
    if (faulty && --pf.frames == 0) {
      pf.active = false;
    }
    hal::CanFrame f;
    if (faulty && fault == Fault::kFreezeCounter && sent_[i] > 0U) {
      f = last_frame_[i];  // the stuck sender repeats itself
    } else {
      if (faulty && fault == Fault::kCounterGap) {
        for (int k = 0; k < 3; ++k) {
          (void)counters_.next(r.id);
        }
      }
      f = encode(r.id, counters_.next(r.id));
      last_frame_[i] = f;
    }
    if (faulty) {
      switch (fault) {
        case Fault::kBadCrc: f.data[7] = static_cast<std::uint8_t>(f.data[7] ^ 0xA5U); break;
        case Fault::kWrongDlc: f.len = static_cast<std::uint8_t>(f.len - 1U); break;
        case Fault::kNotAvailable: {
          for (const hal::proto::SignalDef& s : hal::native::message_signals(r.id)) {
            if (s.kind == hal::proto::SignalKind::kValue) {
              hal::set_bits(f.data, s.start_bit, s.length, hal::proto::na_pattern(s));
            }
          }
          f.data[7] = hal::native::frame_crc8(f.id, f.data);
          last_frame_[i] = f;
          break;
        }
        default: break;
      }
    }
    (void)port_.send(f);
    ++sent_[i];
    last_sent_ns_[i] = now_ns;
    if (faulty && fault == Fault::kDuplicate) {
      (void)port_.send(f);
      ++sent_[i];
    }
  }
}

void Peer::send_route_request(hal::native::RouteRequestType type, std::uint8_t route_id) {
  hal::native::PlnRouteReq req;
  req.requested_route_id = route_id;
  req.request_type = type;
  hal::CanFrame f;
  (void)codec_.encode(req, cmd_counters_.next(MsgId::kPlnRouteReq), f);
  (void)port_.send(f);
}

void Peer::on_route_accepted(std::uint64_t now_ns) {
  RouteSeen r;
  r.header = assembler_.route_header();
  const auto wps = assembler_.route_waypoints();
  r.waypoints.assign(wps.begin(), wps.end());
  r.crc16 = assembler_.route_crc16();
  r.at_ns = now_ns;
  // A re-broadcast of the route being flown changes nothing.
  const bool same = !routes_.empty() && routes_.back().header.route_id == r.header.route_id &&
                    routes_.back().crc16 == r.crc16;
  routes_.push_back(std::move(r));
  if (same && have_path_) {
    return;
  }
  path_.clear();
  path_.push_back(hal::native::RouteWaypoint{truth.east_m, truth.north_m, truth.up_m});
  for (std::size_t i = 1; i < wps.size(); ++i) {
    path_.push_back(wps[i]);
  }
  path_next_ = 1;
  have_path_ = true;
}

void Peer::receive(std::uint64_t now_ns) {
  using namespace hal::native;
  const auto decide = [&]() {
    ++decided_;
    const RouteDecision& d = assembler_.decision();
    RouteAckStatus status = d.status;
    if (reject_next_transfers > 0) {
      --reject_next_transfers;
      status = RouteAckStatus::kRejectedOther;
    } else if (status == RouteAckStatus::kAccepted) {
      ++accepted_;
      on_route_accepted(now_ns);
    }
    if (send_acks) {
      PlnRouteAck ack{d.route_id, status, d.waypoints_received, d.received_crc16};
      hal::CanFrame f;
      (void)codec_.encode(ack, cmd_counters_.next(MsgId::kPlnRouteAck), f);
      (void)port_.send(f);
    }
  };
  for (int guard = 0; guard < 100000; ++guard) {
    hal::CanFrame f;
    if (port_.receive(f) != hal::RxStatus::kFrame) {
      break;
    }
    if (f.is_error()) {
      continue;
    }
    if (assembler_.on_frame(f, now_ns) == RouteRxEvent::kDecided) {
      decide();
    }
    MsgId id = MsgId::kPlnLimitsA;
    if (codec_.identify(f, id) != DecodeStatus::kOk) {
      continue;
    }
    DecodeInfo info;
    if (id == MsgId::kPlnLimitsA) {
      PlnLimitsA a;
      if (is_authentic(codec_.decode(f, a, info))) {
        std::uint8_t lost = 0;
        if (have_a_counter_ && check_counter(last_a_counter_, info.counter, lost) == CounterCheck::kGap) {
          limits_a_lost_ += lost;
        }
        have_a_counter_ = true;
        last_a_counter_ = info.counter;
        limits_a_.push_back(a);
        limits_a_ns_.push_back(now_ns);
      } else {
        ++bad_frames_;
      }
    } else if (id == MsgId::kPlnLimitsB) {
      PlnLimitsB b;
      if (is_authentic(codec_.decode(f, b, info))) {
        limits_b_.push_back(b);
        if (b.planning_airspeed_mps == b.planning_airspeed_mps && b.planning_airspeed_mps > 0.0) {
          planning_airspeed_mps_ = b.planning_airspeed_mps;
        }
      } else {
        ++bad_frames_;
      }
    } else if (id == MsgId::kPlnHeartbeat) {
      PlnHeartbeat hb;
      if (is_authentic(codec_.decode(f, hb, info))) {
        heartbeats_.push_back(hb);
        heartbeat_ns_.push_back(now_ns);
      } else {
        ++bad_frames_;
      }
    }
  }
  if (assembler_.poll(now_ns) == RouteRxEvent::kDecided) {
    decide();
  }
}

}  // namespace fwtest
