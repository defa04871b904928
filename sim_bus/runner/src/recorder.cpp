#include "sim_runner/recorder.hpp"

#include <cmath>
#include <limits>
#include <new>

namespace sim_runner {

namespace hn = hal::native;

namespace {
constexpr double kRadToDeg = 57.29577951308232;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool same_header(const hn::PlnRouteHdr& a, const hn::PlnRouteHdr& b) noexcept {
  return a.route_id == b.route_id && a.num_waypoints == b.num_waypoints && a.limits_epoch == b.limits_epoch &&
         a.replan_reason == b.replan_reason && a.route_length_m == b.route_length_m &&
         a.coord_frame == b.coord_frame;
}
}  // namespace

bool same_route(const BusRoute& a, const BusRoute& b) noexcept {
  if (a.crc16 != b.crc16 || !same_header(a.header, b.header) || a.waypoints.size() != b.waypoints.size()) {
    return false;
  }
  for (std::size_t i = 0; i < a.waypoints.size(); ++i) {
    const hn::RouteWaypoint& p = a.waypoints[i];
    const hn::RouteWaypoint& q = b.waypoints[i];
    if (p.east_m != q.east_m || p.north_m != q.north_m || p.up_m != q.up_m) {
      return false;
    }
  }
  return true;
}

// ---- RouteCollector ------------------------------------------------------------------
static hn::Codec collector_codec(std::uint16_t base) {
  hn::Codec c;
  (void)c.set_id_base(base);  // an invalid base keeps the default (the caller's config was validated)
  return c;
}

RouteCollector::RouteCollector(std::uint16_t id_base) : codec_(collector_codec(id_base)), assembler_(codec_) {
  routes_.reserve(64);
}

void RouteCollector::on_frame(const hal::CanFrame& frame) noexcept {
  if (frame.is_error()) {
    return;
  }
  if (assembler_.on_frame(frame, frame.timestamp_ns) == hn::RouteRxEvent::kDecided) {
    on_decided();
  }
}

void RouteCollector::poll(std::uint64_t now_ns) noexcept {
  if (assembler_.poll(now_ns) == hn::RouteRxEvent::kDecided) {
    on_decided();
  }
}

void RouteCollector::on_decided() noexcept {
  const hn::RouteDecision& d = assembler_.decision();
  if (d.status != hn::RouteAckStatus::kAccepted) {
    ++failed_;
    return;
  }
  ++complete_;
  const hn::PlnRouteHdr& hdr = assembler_.route_header();
  const auto wps = assembler_.route_waypoints();
  for (BusRoute& r : routes_) {
    if (r.crc16 == assembler_.route_crc16() && same_header(r.header, hdr) && r.waypoints.size() == wps.size()) {
      bool same = true;
      for (std::size_t i = 0; i < wps.size() && same; ++i) {
        same = r.waypoints[i].east_m == wps[i].east_m && r.waypoints[i].north_m == wps[i].north_m &&
               r.waypoints[i].up_m == wps[i].up_m;
      }
      if (same) {
        ++r.transfers;
        return;
      }
    }
  }
  try {
    BusRoute r;
    r.first_seen_ns = d.decided_at_ns;
    r.header = hdr;
    r.crc16 = assembler_.route_crc16();
    r.waypoints.assign(wps.begin(), wps.end());
    r.transfers = 1;
    routes_.push_back(std::move(r));
  } catch (const std::bad_alloc&) {
    ++dropped_;
  }
}

// ---- TapPort -------------------------------------------------------------------------
bool TapPort::add_tap(sim_bus::BusTap& tap) noexcept {
  if (n_taps_ >= taps_.size()) {
    return false;
  }
  taps_[n_taps_++] = &tap;
  return true;
}

void TapPort::show(const hal::CanFrame& f) noexcept {
  for (std::size_t i = 0; i < n_taps_; ++i) {
    taps_[i]->on_frame(f);
  }
}

hal::TxStatus TapPort::send(const hal::CanFrame& frame) noexcept {
  const hal::TxStatus st = inner_->send(frame);
  if (st == hal::TxStatus::kOk) {
    hal::CanFrame f = frame;
    f.timestamp_ns = clock_->now_ns();
    show(f);
  }
  return st;
}

hal::RxStatus TapPort::receive(hal::CanFrame& out) noexcept {
  const hal::RxStatus st = inner_->receive(out);
  if (st == hal::RxStatus::kFrame) {
    show(out);
  }
  return st;
}

LimitsPoint limits_point(const sim_bus::LimitsSample& l, double t_s, double power_available_w) {
  LimitsPoint p;
  p.t_s = t_s;
  p.theta_max_deg = l.a.theta_max_deg;
  p.beta_max_deg = l.a.beta_max_deg;
  p.l_min_m = l.a.l_min_m;
  p.planning_airspeed_mps = l.has_b ? l.b.planning_airspeed_mps : kNaN;
  p.power_available_w = power_available_w;
  p.epoch = l.a.limits_epoch;
  p.valid = l.a.limits_valid;
  p.degraded = l.a.degraded;
  return p;
}

// ---- FlightRecorder ------------------------------------------------------------------
FlightRecorder::FlightRecorder(double period_s)
    : period_s_(period_s > 0.0 && std::isfinite(period_s) ? period_s : 1.0),
      period_ns_(static_cast<std::uint64_t>(std::llround(period_s_ * 1e9))) {
  track_.reserve(4096);
  limits_.reserve(4096);
}

void FlightRecorder::take(const sim_bus::Simulation& sim) {
  const std::uint64_t t_ns = sim.mission_time_ns();
  const double t_s = static_cast<double>(t_ns) * 1e-9;
  const sim_bus::AircraftState& a = sim.aircraft();
  const double power = sim.engine().outputs().max_available_power_w;
  TrackSample s;
  s.t_s = t_s;
  s.e_m = a.e_m;
  s.n_m = a.n_m;
  s.u_m = a.u_m;
  s.airspeed_mps = a.airspeed_mps;
  s.clearance_m = a.u_m - sim.world().terrain_height_m(a.e_m, a.n_m);
  s.cross_track_m = sim.follower().has_route() ? sim.follower().errors().cross_track_m : kNaN;
  s.vertical_m = sim.follower().has_route() ? sim.follower().errors().vertical_m : kNaN;
  s.bank_limit_deg = sim.performance().bank_limit_rad * kRadToDeg;
  s.climb_limit_deg = sim.performance().gamma_climb_limit_rad * kRadToDeg;
  s.gamma_deg = sim.aircraft().gamma_rad * kRadToDeg;
  s.power_available_w = power;
  track_.push_back(s);

  const auto& hist = sim.summary().limits;
  LimitsPoint l;
  if (hist.empty()) {
    l.t_s = t_s;
    l.power_available_w = power;
    l.theta_max_deg = kNaN;
    l.beta_max_deg = kNaN;
    l.l_min_m = kNaN;
    l.planning_airspeed_mps = kNaN;
  } else {
    l = limits_point(hist.back(), t_s, power);
  }
  limits_.push_back(l);
  last_sample_ns_ = t_ns;
  any_ = true;
}

void FlightRecorder::observe(const sim_bus::Simulation& sim) {
  const std::uint64_t t = sim.mission_time_ns();
  if (!any_ || t >= next_ns_) {
    take(sim);
    next_ns_ = (t / period_ns_ + 1U) * period_ns_;
  }
}

void FlightRecorder::finish(const sim_bus::Simulation& sim) {
  if (!any_ || sim.mission_time_ns() > last_sample_ns_) {
    take(sim);
  }
}

}  // namespace sim_runner
