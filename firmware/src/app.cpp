// App: configuration checks, initialisation, the step sequence, the
// receive stage and its commands, state and health. The stages' work lives
// in the units (limits_tracker, mission_inputs, replan_decision,
// route_session, route_sender, route_commands, bus_monitor, publisher).
#include "firmware/app.hpp"

#include "detmath/detmath.hpp"
#include "engine_monitor/telemetry_limits.hpp"
#include "perf_model/performance_model.hpp"
#include "perf_model/profile.hpp"

namespace firmware {

namespace {

using detmath::finite;

}  // namespace

// The waypoint signal ranges of PLN_ROUTE_WP (hal/protocol/native_table.hpp):
// a box outside them could produce a route that cannot be sent.
bool box_fits_route_transfer(const planner::Box& b) noexcept {
  using hal::native::MsgId;
  const hal::proto::SignalDef* e = hal::native::find_signal(MsgId::kPlnRouteWp, "WpEast");
  const hal::proto::SignalDef* n = hal::native::find_signal(MsgId::kPlnRouteWp, "WpNorth");
  const hal::proto::SignalDef* u = hal::native::find_signal(MsgId::kPlnRouteWp, "WpUp");
  if (e == nullptr || n == nullptr || u == nullptr) {
    return false;
  }
  return b.x_min_m >= e->min && b.x_max_m <= e->max && b.y_min_m >= n->min && b.y_max_m <= n->max &&
         b.z_min_m >= u->min && b.z_max_m <= u->max;
}

const char* to_string(InitStatus s) noexcept {
  switch (s) {
    case InitStatus::kOk: return "ok";
    case InitStatus::kNoPorts: return "no CAN port given";
    case InitStatus::kTooManyPorts: return "more CAN ports than kMaxPorts";
    case InitStatus::kNullPort: return "a CAN port is null";
    case InitStatus::kPortCountMismatch: return "number of ports differs from telemetry.port_count";
    case InitStatus::kBadTxPort: return "tx_port out of range or without the native decoder";
    case InitStatus::kBadProfile: return "aircraft profile failed validation";
    case InitStatus::kBadTelemetryConfig: return "telemetry configuration rejected";
    case InitStatus::kBadWorld: return "world invalid or outside the route transfer's coordinate range";
    case InitStatus::kBadPlannerConfig: return "planner configuration rejected";
    case InitStatus::kBadBudget: return "plan_ops_per_step, check_evals_per_step or rx_frames_per_port out of range";
    case InitStatus::kBadHysteresis: return "limits hysteresis negative or not finite";
    case InitStatus::kBadFilter: return "tas_filter_tau_s must be finite and > 0";
    case InitStatus::kBadTiming: return "periods, margins or lift out of range";
    case InitStatus::kBadGoal: return "default goal not finite";
    case InitStatus::kBadOrigin: return "route origin latitude/longitude out of range";
    case InitStatus::kBadRouteTx: return "route transmitter configuration out of range";
    case InitStatus::kBadEngineOut: return "engine-out configuration out of range";
    case InitStatus::kBadClimbTransition: return "climb transition configuration out of range";
    case InitStatus::kBadHold: return "hold configuration out of range";
  }
  return "unknown";
}

const char* to_string(LimitsMode m) noexcept {
  switch (m) {
    case LimitsMode::kLive: return "live";
    case LimitsMode::kFallback: return "fallback";
  }
  return "unknown";
}

InitStatus check_config(const AppConfig& cfg) noexcept {
  if (cfg.telemetry.port_count == 0U) {
    return InitStatus::kNoPorts;
  }
  if (cfg.telemetry.port_count > kMaxPorts) {
    return InitStatus::kTooManyPorts;
  }
  if (cfg.tx_port >= cfg.telemetry.port_count || !cfg.telemetry.ports[cfg.tx_port].native) {
    return InitStatus::kBadTxPort;
  }
  if (engine_monitor::validate(cfg.telemetry) != engine_monitor::ConfigStatus::kOk) {
    return InitStatus::kBadTelemetryConfig;
  }
  if (perf_model::validate_profile(cfg.profile) != perf_model::ProfileStatus::kOk) {
    return InitStatus::kBadProfile;
  }
  if (cfg.world.validate() != planner::WorldStatus::kOk || !box_fits_route_transfer(cfg.world.box())) {
    return InitStatus::kBadWorld;
  }
  if (cfg.plan_ops_per_step == 0U || cfg.check_evals_per_step == 0U || cfg.rx_frames_per_port == 0U || cfg.rx_frames_per_port > kMaxRxFramesPerPort) {
    return InitStatus::kBadBudget;
  }
  if (!valid(cfg.hysteresis) || !valid(cfg.planning_margin)) {
    return InitStatus::kBadHysteresis;
  }
  if (!finite(cfg.tas_filter_tau_s) || !(cfg.tas_filter_tau_s > 0.0)) {
    return InitStatus::kBadFilter;
  }
  if (cfg.route_rebroadcast_ns == 0U || cfg.violation_check_period_ns == 0U || !finite(cfg.min_clearance_margin_m) ||
      cfg.min_clearance_margin_m < 0.0 || !finite(cfg.start_lift_m) || cfg.start_lift_m < 0.0 ||
      !finite(cfg.rejoin_below_m) || !(cfg.rejoin_below_m > 0.0) ||
      !finite(cfg.z_minus_pressure_altitude_m)) {
    return InitStatus::kBadTiming;
  }
  if (cfg.has_default_goal && !(finite(cfg.default_goal_m.x()) && finite(cfg.default_goal_m.y()) &&
                                finite(cfg.default_goal_m.z()))) {
    return InitStatus::kBadGoal;
  }
  if (cfg.coord_frame == hal::native::CoordFrame::kEnuFromOrigin &&
      !(finite(cfg.origin.latitude_deg) && finite(cfg.origin.longitude_deg) && cfg.origin.latitude_deg >= -90.0 &&
        cfg.origin.latitude_deg <= 90.0 && cfg.origin.longitude_deg >= -180.0 && cfg.origin.longitude_deg <= 180.0)) {
    return InitStatus::kBadOrigin;
  }
  if (cfg.route_tx.frames_per_pump == 0U || cfg.route_tx.backoff_initial_ns == 0U ||
      cfg.route_tx.backoff_max_ns < cfg.route_tx.backoff_initial_ns) {
    return InitStatus::kBadRouteTx;
  }
  if (!valid(cfg.engine_out)) {
    return InitStatus::kBadEngineOut;
  }
  if (!valid(cfg.climb_transition)) {
    return InitStatus::kBadClimbTransition;
  }
  if (!valid(cfg.hold)) {
    return InitStatus::kBadHold;
  }
  return InitStatus::kOk;
}

InitStatus App::init(const AppConfig& cfg, std::span<hal::CanPort* const> ports, LogSink* log) noexcept {
  configured_ = false;
  if (ports.empty()) {
    return InitStatus::kNoPorts;
  }
  if (ports.size() > kMaxPorts) {
    return InitStatus::kTooManyPorts;
  }
  for (const hal::CanPort* p : ports) {
    if (p == nullptr) {
      return InitStatus::kNullPort;
    }
  }
  if (ports.size() != cfg.telemetry.port_count) {
    return InitStatus::kPortCountMismatch;
  }
  const InitStatus cs = check_config(cfg);
  if (cs != InitStatus::kOk) {
    return cs;
  }

  cfg_ = cfg;
  if (cfg_.planner.clearance_margin_m < cfg_.min_clearance_margin_m) {
    cfg_.planner.clearance_margin_m = cfg_.min_clearance_margin_m;
  }
  hal::native::Codec codec;
  if (telemetry_.init(cfg_.telemetry) != engine_monitor::ConfigStatus::kOk ||
      codec.set_id_base(cfg_.telemetry.native.base_id) != hal::native::BaseStatus::kOk) {
    return InitStatus::kBadTelemetryConfig;
  }
  const planner::PlanStatus ps = session_.init_planner(cfg_);
  if (ps != planner::PlanStatus::kNotStarted) {
    return ps == planner::PlanStatus::kInvalidWorld ? InitStatus::kBadWorld : InitStatus::kBadPlannerConfig;
  }
  ports_ = PortSet{};
  ports_.count = ports.size();
  ports_.tx = cfg_.tx_port;
  for (std::size_t i = 0; i < ports_.count; ++i) {
    ports_.ports[i] = ports[i];
  }
  log_.configure(log, cfg_.log_min_interval_ns);
  reset_runtime();
  configured_ = true;
  return InitStatus::kOk;
}

void App::reset_runtime() noexcept {
  started_ = false;
  t0_ns_ = 0;
  last_now_ns_ = 0;
  limits_.reset(cfg_, counters_, log_);
  mission_.reset(cfg_, log_);
  decision_.reset(cfg_, counters_, log_);
  sender_.reset(cfg_, ports_, counters_, log_);
  session_.reset(cfg_, sender_, counters_, log_);
  commands_.reset(cfg_, counters_, log_);
  bus_.reset(ports_, counters_, log_);
  publisher_.reset(cfg_, ports_, bus_, counters_, log_);
  engine_out_.reset(cfg_, counters_, log_);
  state_ = hal::native::PlannerState::kInit;
  health_ = hal::native::NodeHealth::kOk;
  counters_ = AppCounters{};
}

std::uint64_t App::advance_clock(std::uint64_t now_ns) noexcept {
  if (!started_) {
    started_ = true;
    t0_ns_ = now_ns;
    last_now_ns_ = now_ns;
    publisher_.start(now_ns);
    limits_.start(now_ns);
    if (log_.begin(LogLevel::kInfo, LogEvent::kStartup, now_ns)) {
      log_.text()
          .str("planner started: native block 0x")
          .hex(cfg_.telemetry.native.base_id, 3)
          .str(", ")
          .u64(ports_.count)
          .str(" port(s), ")
          .u64(cfg_.plan_ops_per_step)
          .str(" planner ops/step");
      log_.commit();
    }
    return now_ns;
  }
  if (now_ns < last_now_ns_) {
    ++counters_.clock_regressions;
    if (log_.begin(LogLevel::kWarning, LogEvent::kClock, last_now_ns_)) {
      log_.text().str("time went backwards by ").u64(last_now_ns_ - now_ns).str(" ns; using the last time");
      log_.commit();
    }
    return last_now_ns_;
  }
  last_now_ns_ = now_ns;
  return now_ns;
}

StepResult App::step(std::uint64_t now_ns) noexcept {
  if (!configured_) {
    return StepResult::kNotConfigured;
  }
  const std::uint64_t now = advance_clock(now_ns);
  ++counters_.steps;
  drain(now);
  telemetry_.update(now);
  if (bus_.update(now) && session_.active().valid) {
    sender_.mark_pending();  // whatever was sent during the outage is lost: send the route again
  }
  limits_.update(telemetry_, now);
  limits_.update_epoch(now);
  if (mission_.update(telemetry_, now)) {
    decision_.latch(replan_reason::kNewGoal);
  }
  engine_out_step(now);
  if (!engine_out_.active()) {
    decide_and_plan(now);
  }
  update_state();
  publish(now);
  return StepResult::kOk;
}

StepResult App::service_rx(std::uint64_t now_ns) noexcept {
  if (!configured_) {
    return StepResult::kNotConfigured;
  }
  drain(advance_clock(now_ns));
  return StepResult::kOk;
}

// ---------------------------------------------------------------- receive

void App::drain(std::uint64_t now_ns) noexcept {
  for (std::size_t p = 0; p < ports_.count; ++p) {
    hal::CanPort& port = ports_.at(p);
    std::uint16_t n = 0;
    for (; n < cfg_.rx_frames_per_port; ++n) {
      hal::CanFrame f;
      const hal::RxStatus r = port.receive(f);
      if (r == hal::RxStatus::kEmpty) {
        break;
      }
      if (r == hal::RxStatus::kError) {
        ++counters_.rx_errors;
        break;
      }
      ++counters_.rx_frames;
      (void)telemetry_.on_frame(static_cast<std::uint8_t>(p), f, now_ns);
      if (p == cfg_.tx_port && !f.is_error() && !f.is_extended() && !f.is_remote()) {
        on_command(commands_.on_frame(f, now_ns), now_ns);
      }
    }
    if (n == cfg_.rx_frames_per_port) {
      ++counters_.rx_budget_hits;
      if (log_.begin(LogLevel::kWarning, LogEvent::kRxBudget, now_ns)) {
        log_.text().str("port ").u64(p).str(": receive budget of ").u64(n).str(" frames used up; rest left queued");
        log_.commit();
      }
    }
  }
}

void App::on_command(const RouteCommand& cmd, std::uint64_t now_ns) noexcept {
  if (cmd.kind == RouteCommand::Kind::kAck) {
    sender_.on_ack(cmd.ack, now_ns);
    return;
  }
  if (cmd.kind != RouteCommand::Kind::kRequest) {
    return;
  }
  ++counters_.route_requests;
  if (cmd.request.request_type == hal::native::RouteRequestType::kReplanNow) {
    ++counters_.route_requests_replan;
    decision_.latch(replan_reason::kOperatorRequest);
    if (log_.begin(LogLevel::kInfo, LogEvent::kRouteRequest, now_ns)) {
      log_.text().str("REPLAN_NOW requested");
      log_.commit();
    }
    return;
  }
  sender_.on_resend_request(cmd.request, now_ns);
}

// ---------------------------------------------------------------- decision and plan

void App::decide_and_plan(std::uint64_t now_ns) noexcept {
  session_.new_step(mission_.position_m());
  DecisionInputs in;
  in.nav_ok = mission_.nav_ok();
  in.has_goal = mission_.has_goal();
  in.limits_usable = limits_.usable();
  in.tx_usable = ports_.tx_usable();
  in.position_m = mission_.position_m();
  in.goal_m = mission_.goal_m();
  in.limits = &limits_.planner_limits();
  in.mode = limits_.mode();
  in.inputs_since_ns = limits_.inputs_since_ns();
  const std::uint16_t reasons = decision_.decide(in, session_, now_ns);
  if (reasons != 0U) {
    PlanInputs p;
    p.limits = limits_.planner_limits();
    p.mode = limits_.mode();
    p.epoch = limits_.epoch();
    p.position_m = mission_.position_m();
    p.heading_ccw_rad = mission_.heading_ccw_rad();
    p.goal_m = mission_.goal_m();
    p.transition = make_climb_transition(cfg_.profile, limits_.flight_limits(), limits_.filtered_tas_mps(),
                                         p.limits.min_segment_m, cfg_.planning_margin.theta_rad,
                                         cfg_.climb_transition);
    const perf_model::FlightLimits& fl = limits_.flight_limits();
    // The turn from the heading to a hold point: at the sustained-turn
    // radius; without a sustained turn, as wide as the loiter itself.
    p.turn_radius_m = fl.sustained_turn && fl.r_min_m < cfg_.hold.loiter_radius_m ? fl.r_min_m
                                                                                   : cfg_.hold.loiter_radius_m;
    session_.begin(reasons, p, now_ns);
  }
  if (session_.planning()) {
    session_.step(now_ns);
  }
}

// ---------------------------------------------------------------- engine out

perf_model::FlightCondition App::glide_condition() const noexcept {
  const engine_monitor::TelemetryState& s = telemetry_.state();
  perf_model::FlightCondition c =
      engine_monitor::make_flight_condition(s, telemetry_.config().full_throttle_fraction);
  c.measured_power_w = engine_monitor::TelemetryState::kNaN;  // the glide needs no engine
  c.tas_mps = engine_monitor::TelemetryState::kNaN;
  if (c.fuel_kg != c.fuel_kg) {
    c.fuel_kg = limits_.held_fuel_kg();
  }
  if (c.static_pressure_pa != c.static_pressure_pa && s.fresh(engine_monitor::Quantity::kPosition)) {
    c.altitude_m = s.position_enu_m[2] - cfg_.z_minus_pressure_altitude_m;  // no air data: ISA at the nav altitude
  }
  return c;
}

void App::engine_out_step(std::uint64_t now_ns) noexcept {
  const engine_monitor::TelemetryState& s = telemetry_.state();
  if (engine_out_.active()) {
    if (engine_out_.detect_restart(s, now_ns)) {
      decision_.latch(replan_reason::kEngineRestored);
      return;
    }
    engine_out_.plan(s, glide_condition(), session_, limits_.epoch(), false, now_ns);
    return;
  }
  if (engine_out_.detect(s, now_ns)) {
    // The glide route in this very step (issue 11: within one cycle).
    engine_out_.plan(s, glide_condition(), session_, limits_.epoch(), true, now_ns);
  }
}

// ---------------------------------------------------------------- state, publication

std::uint64_t App::input_faults() const noexcept {
  const engine_monitor::TelemetryFaultSummary f = telemetry_.fault_summary();
  return f.dlc_errors + f.crc_errors + f.lost + f.duplicates + f.transfer_errors + f.decode_errors +
         f.range_rejected + f.sensor_errors + f.invalid_frames + f.error_frames + counters_.command_invalid +
         counters_.command_duplicates;
}

void App::update_state() noexcept {
  using hal::native::NodeHealth;
  using hal::native::PlannerState;
  const bool have_route = session_.active().valid;
  const hal::BusState worst_now = bus_.worst_now();
  const LimitsMode mode = limits_.mode();
  const bool nav_ok = mission_.nav_ok();
  if (engine_out_.active()) {
    // Gliding: the planner node works; what it can offer is a site or not.
    state_ = PlannerState::kEngineOut;
    health_ = !have_route ? NodeHealth::kCritical : (engine_out_.site_route() ? NodeHealth::kWarning : NodeHealth::kError);
    return;
  }
  const bool cannot_plan = session_.no_solution() || !limits_.usable();
  if (cannot_plan) {
    state_ = PlannerState::kNoSolution;
  } else if (mode == LimitsMode::kFallback || !nav_ok) {
    state_ = PlannerState::kDegraded;
  } else if (session_.planning()) {
    state_ = PlannerState::kReplanning;
  } else if (!have_route) {
    state_ = PlannerState::kInit;
  } else {
    state_ = PlannerState::kNominal;
  }
  if (cannot_plan && !have_route) {
    health_ = NodeHealth::kCritical;  // nothing to fly and nothing can be planned
  } else if (cannot_plan || sender_.given_up() || worst_now == hal::BusState::kBusOff ||
             worst_now == hal::BusState::kLinkDown) {
    health_ = NodeHealth::kError;
  } else if (mode == LimitsMode::kFallback || !nav_ok || worst_now != hal::BusState::kErrorActive ||
             bus_.worst_since_heartbeat() != hal::BusState::kErrorActive ||
             input_faults() != publisher_.fault_base()) {
    health_ = NodeHealth::kWarning;
  } else {
    health_ = NodeHealth::kOk;
  }
}

void App::publish(std::uint64_t now_ns) noexcept {
  HeartbeatInputs hb;
  hb.state = state_;
  hb.health = health_;
  hb.holding_last_route = holding_last_route();
  hb.stale_mask = telemetry_.stale_mask();
  hb.input_faults = input_faults();
  hb.uptime_ns = now_ns - t0_ns_;
  if (engine_out_.active()) {
    hb.planning_airspeed_override_mps = engine_out_.glide_speed_mps();
  }
  publisher_.publish(limits_, hb, now_ns);
  sender_.service(now_ns);
}

}  // namespace firmware
