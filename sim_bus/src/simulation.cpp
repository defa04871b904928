#include "sim_bus/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "hal/bits.hpp"

namespace sim_bus {

namespace hn = hal::native;

namespace {
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr std::uint64_t kMaxPhysicsStepsPerCall = 1'000'000;
constexpr std::size_t kMaxGeneratedPerStep = 20000;
constexpr std::uint64_t kEvidenceGraceNs = 5'000'000'000ULL;         // bus and message faults
constexpr std::uint64_t kTruthEvidenceWindowNs = 60'000'000'000ULL;  // limits / replan after an event
// A cooling loss heats the cylinders with the CHT's time constant (90 s / the
// cooling factor): the overheat and the derate that changes the limits come
// minutes later.
constexpr std::uint64_t kThermalEvidenceWindowNs = 600'000'000'000ULL;
constexpr std::uint64_t kCruiseUpdateSteps = 10;                       // v_max re-evaluated every 10 steps

bool finite(double v) noexcept { return std::isfinite(v); }

void require(bool ok, const std::string& what) {
  if (!ok) {
    throw std::invalid_argument("simulation config: " + what);
  }
}

std::uint32_t stale_bits_of(const hn::PlnHeartbeat& hb, hn::MsgId m) noexcept {
  switch (m) {
    case hn::MsgId::kEngFast: return hb.stale_eng_fast ? 1U : 0U;
    case hn::MsgId::kEngTemp: return hb.stale_eng_temp ? 1U : 0U;
    case hn::MsgId::kEngAux: return hb.stale_eng_aux ? 1U : 0U;
    case hn::MsgId::kFuelState: return hb.stale_fuel ? 1U : 0U;
    case hn::MsgId::kAirData: return hb.stale_air_data ? 1U : 0U;
    case hn::MsgId::kAirSpeed: return hb.stale_air_speed ? 1U : 0U;
    case hn::MsgId::kNavPos:
    case hn::MsgId::kNavAlt:
    case hn::MsgId::kNavVel: return hb.stale_nav ? 1U : 0U;
    case hn::MsgId::kMsnGoalH:
    case hn::MsgId::kMsnGoalV: return hb.stale_goal ? 1U : 0U;
    default: return 0U;
  }
}

bool any_stale(const hn::PlnHeartbeat& hb) noexcept {
  return hb.stale_eng_fast || hb.stale_eng_temp || hb.stale_eng_aux || hb.stale_fuel || hb.stale_air_data ||
         hb.stale_air_speed || hb.stale_nav || hb.stale_goal;
}

bool same_heartbeat(const hn::PlnHeartbeat& a, const hn::PlnHeartbeat& b) noexcept {
  return a.planner_state == b.planner_state && a.health == b.health && a.can_error_state == b.can_error_state &&
         a.tx_overflow_seen == b.tx_overflow_seen && a.rx_drop_seen == b.rx_drop_seen &&
         a.holding_last_route == b.holding_last_route && a.stale_eng_fast == b.stale_eng_fast &&
         a.stale_eng_temp == b.stale_eng_temp && a.stale_eng_aux == b.stale_eng_aux && a.stale_fuel == b.stale_fuel &&
         a.stale_air_data == b.stale_air_data && a.stale_air_speed == b.stale_air_speed && a.stale_nav == b.stale_nav &&
         a.stale_goal == b.stale_goal;
}

bool same_double(double a, double b) noexcept { return a == b || (std::isnan(a) && std::isnan(b)); }

bool same_limits(const hn::PlnLimitsA& a, const hn::PlnLimitsA& b) noexcept {
  return same_double(a.theta_max_deg, b.theta_max_deg) && same_double(a.beta_max_deg, b.beta_max_deg) &&
         same_double(a.l_min_m, b.l_min_m) && a.limits_epoch == b.limits_epoch && a.limits_valid == b.limits_valid &&
         a.degraded == b.degraded && a.limits_source == b.limits_source;
}

bool same_limits(const hn::PlnLimitsB& a, const hn::PlnLimitsB& b) noexcept {
  return same_double(a.range_m, b.range_m) && same_double(a.endurance_s, b.endurance_s) &&
         same_double(a.max_climb_rate_mps, b.max_climb_rate_mps) &&
         same_double(a.planning_airspeed_mps, b.planning_airspeed_mps) && a.limits_epoch == b.limits_epoch;
}

// Angle in [-pi, pi]; NaN for a non-finite input (no unbounded loop).
double wrap_pi(double a) noexcept { return std::remainder(a, 2.0 * std::numbers::pi); }

// Decodes a frame of the planner's into `m`; a frame that does not decode as
// authentic counts as a bad frame.
template <class M>
bool authentic(const hn::Codec& codec, const hal::CanFrame& f, M& m, Summary& summary) noexcept {
  hn::DecodeInfo info;
  if (!hn::is_authentic(codec.decode(f, m, info))) {
    ++summary.bad_frames;
    return false;
  }
  return true;
}
}  // namespace

void apply_truth_options(SimConfig& cfg, const TruthOptions& truth) {
  if (truth.seed) {
    cfg.seed = *truth.seed;
  }
  if (truth.lapse) {
    cfg.engine.lapse = *truth.lapse;
  }
  if (truth.inversion) {
    cfg.atmosphere.inversion = *truth.inversion;
  }
  if (truth.sea_level_pressure_pa) {
    cfg.atmosphere.sea_level_pressure_pa = *truth.sea_level_pressure_pa;
  }
  if (truth.isa_offset_k) {
    cfg.atmosphere.isa_offset_k = *truth.isa_offset_k;
  }
  if (truth.air_data) {
    cfg.air_data = *truth.air_data;
  }
  if (truth.wind_en_mps) {
    cfg.wind_east_mps = (*truth.wind_en_mps)[0];
    cfg.wind_north_mps = (*truth.wind_en_mps)[1];
  }
}

std::uint32_t expected_evidence(const FaultSpec& f) noexcept {
  switch (f.type) {
    case FaultType::kStopMessage:
    case FaultType::kFreezeCounter:
    case FaultType::kCorruptCrc:
    case FaultType::kNotAvailable:
      if (f.message == hn::MsgId::kPlnRouteAck || f.message == hn::MsgId::kPlnRouteReq) {
        return kEvidenceRouteResent;
      }
      return kEvidenceStale | kEvidenceDegraded;
    case FaultType::kErrorFrames:
    case FaultType::kBusOff: return kEvidenceCanError;
    case FaultType::kFlood: return kEvidenceRxDrop;
    case FaultType::kTxBusy: return kEvidenceTxOverflow;
    case FaultType::kEnginePowerLoss:
    case FaultType::kEngineFailure:
    case FaultType::kChtOverheat:
    case FaultType::kOatStep:
    case FaultType::kHotDay: return kEvidenceLimitsChanged | kEvidenceReplan;
  }
  return 0U;
}

static hn::Codec make_codec(std::uint16_t base) {
  hn::Codec c;
  require(c.set_id_base(base) == hn::BaseStatus::kOk, "publish.id_base must be a multiple of 0x40 in 0x000..0x7C0");
  return c;
}

Simulation::Simulation(const SimConfig& cfg, hal::CanPort& port)
    : cfg_(cfg), port_(&port), codec_(make_codec(cfg.publish.id_base)), assembler_(codec_) {
  require(cfg.physics_step_ns >= 1'000'000 && cfg.physics_step_ns <= 100'000'000,
          "physics_step_ns must be 1..100 ms");
  require(cfg.history_capacity >= 1 && cfg.history_capacity <= 1'000'000, "history_capacity must be 1..1e6");
  require(cfg.autopilot.max_frames_per_step >= 1, "autopilot.max_frames_per_step must be >= 1");
  require(cfg.autopilot.route_request_period_ns > 0, "autopilot.route_request_period_ns must be > 0");
  require(atmosphere_.configure(cfg.atmosphere) == AtmosphereStatus::kOk, "atmosphere (offset, inversion, pressure)");
  require(air_data_.configure(cfg.air_data, derive_seed(cfg.seed, 1)) == AirDataStatus::kOk, "air_data noise/bias");
  fault_rng_.reseed(derive_seed(cfg.seed, 2));
  require(follower_.configure(cfg.guidance) == GuidanceStatus::kOk, "guidance");
  require(world_.configure(cfg.peaks, cfg.zones, cfg.clearance_m) == WorldStatus::kOk,
          "world (peaks, no-fly zones, clearance)");
  const StartState& st = cfg.start;
  require(finite(st.e_m) && finite(st.n_m) && finite(st.u_m), "start position");
  require(finite(cfg.goal.e_m) && finite(cfg.goal.n_m) && finite(cfg.goal.u_m), "goal position");
  require(finite(cfg.cruise.speed_mps) && cfg.cruise.speed_mps > 0.0, "cruise.speed_mps");
  require(finite(cfg.publish.fuel_low_fraction) && cfg.publish.fuel_low_fraction >= 0.0 &&
              cfg.publish.fuel_low_fraction < 1.0,
          "publish.fuel_low_fraction");

  // Design point of the cruise policy, on the truth models.
  Aircraft probe;
  AircraftState probe_state;
  require(probe.configure(cfg.airframe, cfg.control, probe_state) == AircraftStatus::kOk, "airframe or control");
  const double m0 = cfg.airframe.mass_empty_kg + cfg.airframe.fuel_mass_kg;
  if (cfg.cruise.policy == CruisePolicy::kFractionOfVmax) {
    Atmosphere design_atmo;
    AtmosphereConfig dc = cfg.atmosphere;
    dc.isa_offset_k = cfg.cruise.design_isa_offset_k;
    dc.inversion = InversionLayer{};
    require(design_atmo.configure(dc) == AtmosphereStatus::kOk, "cruise design point");
    const AirState air = design_atmo.at(cfg.cruise.design_altitude_m);
    const double p_full = cfg.engine.rated_power_w * lapse_ratio(cfg.engine.lapse, air);
    const double v_max = probe.max_level_speed_mps(air.density_kgpm3, m0, p_full);
    require(v_max > 0.0, "cruise design point: no level flight possible");
    cruise_k_ = cfg.cruise.speed_mps / v_max;
  }

  // Initial state: heading towards the goal unless given; speed = cruise command.
  const AirState air0 = atmosphere_.at(st.u_m);
  double v0 = st.airspeed_mps;
  if (!(v0 > 0.0)) {
    v0 = cfg.cruise.speed_mps;
    if (cfg.cruise.policy == CruisePolicy::kFractionOfVmax) {
      const double p_full = cfg.engine.rated_power_w * lapse_ratio(cfg.engine.lapse, air0);
      v0 = cruise_k_ * probe.max_level_speed_mps(air0.density_kgpm3, m0, p_full);
    }
  }
  require(v0 > 0.0 && finite(v0), "start airspeed (no level flight at the start condition?)");
  speed_cmd_mps_ = v0;
  const double p_full0 = cfg.engine.rated_power_w * lapse_ratio(cfg.engine.lapse, air0);
  const double p_req0 = probe.drag_n(air0.density_kgpm3, v0, 1.0, m0) * v0 / cfg.airframe.prop_efficiency;
  const double throttle0 = p_full0 > 0.0 ? std::clamp(p_req0 / p_full0, 0.0, 1.0) : 0.0;
  require(engine_.configure(cfg.engine, air0, v0, throttle0) == EngineStatus::kOk, "engine");
  AircraftState s0;
  s0.e_m = st.e_m;
  s0.n_m = st.n_m;
  s0.u_m = st.u_m;
  s0.heading_rad = finite(st.heading_rad) ? st.heading_rad
                                          : std::atan2(cfg.goal.e_m - st.e_m, cfg.goal.n_m - st.n_m);
  if (s0.heading_rad < 0.0) {
    s0.heading_rad += 2.0 * std::numbers::pi;
  }
  s0.airspeed_mps = v0;
  s0.throttle = throttle0;
  require(aircraft_.configure(cfg.airframe, cfg.control, s0) == AircraftStatus::kOk, "airframe or control");
  require(finite(cfg.wind_east_mps) && finite(cfg.wind_north_mps) && std::fabs(cfg.wind_east_mps) <= 30.0 &&
              std::fabs(cfg.wind_north_mps) <= 30.0,
          "wind (each component within +-30 m/s)");
  aircraft_.set_wind(cfg.wind_east_mps, cfg.wind_north_mps);
  fuel_at_start_kg_ = aircraft_.state().fuel_kg;

  // Publishers in table order, staggered.
  std::size_t k = 0;
  for (hn::MsgId m : kPublishedMessages) {
    if (hn::message_def(m).period_ms == 0U) {
      continue;
    }
    publishers_[n_publishers_].msg = m;
    publishers_[n_publishers_].period_ns = hn::period_ns(m);
    publishers_[n_publishers_].next_due_ns = (k * cfg.publish.stagger_ns) % hn::period_ns(m);  // relative to t0
    ++n_publishers_;
    ++k;
  }

  require(cfg.autopilot.glide_bank_limit_deg > 5.0 && cfg.autopilot.glide_bank_limit_deg < 70.0,
          "autopilot.glide_bank_limit_deg must be in (5, 70)");
  summary_.routes.reserve(cfg.history_capacity);
  summary_.limits.reserve(cfg.history_capacity);
  summary_.heartbeats.reserve(cfg.history_capacity);
  summary_.final_mass_kg = aircraft_.state().mass_kg;
}

Simulation::~Simulation() {
  if (planner_port_ != nullptr && tx_busy_fault_ != SIZE_MAX) {
    planner_port_->set_tx_fault_hook(nullptr);
  }
}

void Simulation::set_fault_schedule(const FaultSchedule& schedule, VirtualPort* planner_port) {
  for (std::size_t i = 0; i < schedule.faults.size(); ++i) {
    const FaultSpec& f = schedule.faults[i];
    const FaultSpecStatus st = validate(f);
    if (st != FaultSpecStatus::kOk) {
      throw std::invalid_argument(schedule.source + ": " + (f.label.empty() ? "fault" : f.label) + ": " +
                                  to_string(st));
    }
    if (f.type == FaultType::kTxBusy && planner_port == nullptr) {
      throw std::invalid_argument(schedule.source + ": " + (f.label.empty() ? "tx_busy" : f.label) +
                                  ": tx_busy needs the planner's port (lockstep only)");
    }
  }
  if (planner_port_ != nullptr && tx_busy_fault_ != SIZE_MAX) {
    planner_port_->set_tx_fault_hook(nullptr);  // a previous schedule's refusals end here
  }
  planner_port_ = planner_port;
  summary_.faults.clear();
  summary_.faults.reserve(schedule.faults.size());
  for (const FaultSpec& f : schedule.faults) {
    FaultRecord r;
    r.spec = f;
    summary_.faults.push_back(r);
  }
  fault_rt_.assign(schedule.faults.size(), FaultRuntime{});
  tx_busy_fault_ = SIZE_MAX;
}

// ---- TX refusals on the planner's port -------------------------------------------
hal::TxStatus Simulation::before_send(const hal::CanFrame& /*frame*/, std::uint64_t /*now_ns*/) noexcept {
  if (tx_busy_fault_ >= summary_.faults.size()) {
    return hal::TxStatus::kOk;
  }
  FaultRecord& r = summary_.faults[tx_busy_fault_];
  if (fault_rng_.uniform() < r.spec.fraction) {
    ++r.frames_affected;
    return hal::TxStatus::kRetryLater;
  }
  return hal::TxStatus::kOk;
}

// ---- main loop -----------------------------------------------------------------------
void Simulation::step(std::uint64_t now_ns) noexcept {
  if (!started_) {
    started_ = true;
    t0_ns_ = now_ns;
    phys_ns_ = now_ns;
    for (std::size_t i = 0; i < n_publishers_; ++i) {
      publishers_[i].next_due_ns += now_ns;
    }
    next_route_request_ns_ = now_ns;
    apply_truth_faults(0);
  }
  if (now_ns < last_now_ns_) {
    now_ns = last_now_ns_;  // the clock must not go back; hold
  }
  last_now_ns_ = now_ns;

  apply_bus_faults(now_ns);
  std::uint64_t budget = kMaxPhysicsStepsPerCall;
  while (phys_ns_ + cfg_.physics_step_ns <= now_ns && budget-- > 0) {
    physics_step();
    phys_ns_ += cfg_.physics_step_ns;
    apply_truth_faults(phys_ns_ - t0_ns_);
  }
  receive_all(now_ns);
  if (assembler_.poll(now_ns) == hn::RouteRxEvent::kDecided) {
    on_route_decision(now_ns);
  }
  if (!route_active_ && now_ns >= next_route_request_ns_) {
    pending_req_ = hn::PlnRouteReq{hn::kRouteIdLatest, hn::RouteRequestType::kResend};
    send_own(hn::MsgId::kPlnRouteReq, now_ns);
    ++summary_.route_requests_sent;
    next_route_request_ns_ = now_ns + cfg_.autopilot.route_request_period_ns;
  }
  publish_due(now_ns);
  run_generators(now_ns);
  summary_.mission_time_s = static_cast<double>(now_ns - t0_ns_) * 1e-9;
}

std::uint64_t Simulation::next_wakeup_ns() const noexcept {
  if (!started_) {
    return 0;
  }
  std::uint64_t t = phys_ns_ + cfg_.physics_step_ns;
  for (std::size_t i = 0; i < n_publishers_; ++i) {
    t = std::min(t, publishers_[i].next_due_ns);
  }
  if (!route_active_) {
    t = std::min(t, next_route_request_ns_);
  }
  for (std::size_t i = 0; i < fault_rt_.size(); ++i) {
    const FaultRecord& r = summary_.faults[i];
    const FaultRuntime& rt = fault_rt_[i];
    if (!r.started) {
      t = std::min(t, t0_ns_ + r.spec.start_ns);
    } else if (!r.ended && r.spec.end_ns != kForeverNs) {
      t = std::min(t, t0_ns_ + r.spec.end_ns);
    }
    if (rt.active && (r.spec.type == FaultType::kFlood || r.spec.type == FaultType::kErrorFrames)) {
      t = std::min(t, rt.next_emit_ns);
    }
  }
  return std::max(t, last_now_ns_);
}

void Simulation::update_cruise_command() noexcept {
  const double tas_now = aircraft_.state().airspeed_mps;
  if (cfg_.cruise.use_planning_airspeed && have_limits_b_ &&
      last_now_ns_ - limits_b_at_ns_ <= hn::stale_timeout_ns(hn::MsgId::kPlnLimitsB) &&
      finite(limits_b_.planning_airspeed_mps) && limits_b_.planning_airspeed_mps > 0.0) {
    speed_cmd_mps_ = limits_b_.planning_airspeed_mps;
    return;
  }
  if (cfg_.cruise.policy == CruisePolicy::kFixed) {
    speed_cmd_mps_ = cfg_.cruise.speed_mps;
    return;
  }
  if (steps_since_cruise_ != 0 && steps_since_cruise_ < kCruiseUpdateSteps) {
    return;
  }
  const AircraftState& s = aircraft_.state();
  const AirState air = atmosphere_.at(s.u_m);
  const double v_max = aircraft_.max_level_speed_mps(air.density_kgpm3, s.mass_kg, engine_.full_throttle_power_w(air));
  // No level flight possible (failure): keep the present speed as the command;
  // speed protection keeps the glide above the stall.
  speed_cmd_mps_ = v_max > 0.0 ? cruise_k_ * v_max : tas_now;
}

void Simulation::physics_step() noexcept {
  const double dt = static_cast<double>(cfg_.physics_step_ns) * 1e-9;
  update_cruise_command();
  steps_since_cruise_ = (steps_since_cruise_ + 1) % kCruiseUpdateSteps;
  const double bank_limit = aircraft_.performance().bank_limit_rad > 0.0 ? aircraft_.performance().bank_limit_rad
                                                                         : cfg_.control.min_bank_limit_deg / kRadToDeg;
  AircraftCommand cmd;
  cmd.speed_mps = speed_cmd_mps_;
  // No route yet: wings level at the start altitude, then a hold.
  cmd.gamma_rad = std::atan((cfg_.start.u_m - aircraft_.state().u_m) /
                            (std::max(aircraft_.state().airspeed_mps, 1.0) * cfg_.guidance.altitude_time_constant_s));
  if (!follower_.has_route() && cfg_.autopilot.hold_after_ns > 0U && cfg_.guidance.loiter_radius_m > 0.0 &&
      phys_ns_ - t0_ns_ >= cfg_.autopilot.hold_after_ns) {
    const AircraftState& s = aircraft_.state();
    if (!holding_) {
      holding_ = true;  // centre to the right: the circle is entered tangentially from here
      const double r = std::max(cfg_.guidance.loiter_radius_m, cfg_.guidance.l1_min_m);
      hold_centre_ = RoutePoint{s.e_m + r * std::cos(s.heading_rad), s.n_m - r * std::sin(s.heading_rad), cfg_.start.u_m};
    }
    cmd = follower_.circle(s, hold_centre_, cfg_.guidance.loiter_radius_m, speed_cmd_mps_);
  }
  if (follower_.has_route()) {
    cmd = follower_.update(aircraft_.state(), bank_limit, speed_cmd_mps_);
    if (glide_mode_) {
      cmd.glide = true;  // no thrust; the speed by pitch; the path's height is what the glide gives
      cmd.glide_bank_limit_rad = cfg_.autopilot.glide_bank_limit_deg / kRadToDeg;
    }
    const TrackingErrors& e = follower_.errors();
    if (!summary_.goal_reached) {
      TrackingStats& t = summary_.tracking;
      t.max_cross_track_m = std::max(t.max_cross_track_m, e.cross_track_m);
      t.max_vertical_m = std::max(t.max_vertical_m, std::fabs(e.vertical_m));
      sum_xt_ += e.cross_track_m * dt;
      sum_vert_ += std::fabs(e.vertical_m) * dt;
      t.tracked_s += dt;
      t.mean_cross_track_m = sum_xt_ / t.tracked_s;
      t.mean_vertical_m = sum_vert_ / t.tracked_s;
    }
  }
  aircraft_.step(dt, cmd, engine_, atmosphere_);
  ++summary_.physics_steps;

  const AircraftState& s = aircraft_.state();
  const double mission_s = static_cast<double>(phys_ns_ + cfg_.physics_step_ns - t0_ns_) * 1e-9;
  const double clearance = s.u_m - world_.terrain_height_m(s.e_m, s.n_m);
  if (clearance < summary_.min_clearance_m) {
    summary_.min_clearance_m = clearance;
    summary_.min_clearance_at_s = mission_s;
    summary_.min_clearance_e_m = s.e_m;
    summary_.min_clearance_n_m = s.n_m;
  }
  if (clearance < world_.required_clearance_m()) {
    summary_.time_below_clearance_s += dt;
  }
  if (clearance < 0.0) {
    summary_.terrain_impact = true;
  }
  if (world_.no_fly_zone_at(s.e_m, s.n_m, s.u_m) >= 0) {
    summary_.time_in_no_fly_s += dt;
  }
  observe_glide(mission_s, clearance);
  if (!summary_.goal_reached && route_active_ && !summary_.glide.engine_failed &&
      std::hypot(s.e_m - cfg_.goal.e_m, s.n_m - cfg_.goal.n_m) <= cfg_.guidance.goal_acceptance_m) {
    summary_.goal_reached = true;
    summary_.time_to_goal_s = mission_s;
  }
  summary_.fuel_used_kg = fuel_at_start_kg_ - s.fuel_kg;
  summary_.final_mass_kg = s.mass_kg;
  summary_.final_airspeed_mps = s.airspeed_mps;
}

// ---- faults ---------------------------------------------------------------------------
void Simulation::apply_truth_faults(std::uint64_t mission_ns) noexcept {
  for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
    FaultRecord& r = summary_.faults[i];
    const FaultSpec& f = r.spec;
    const bool truth = f.type == FaultType::kEnginePowerLoss || f.type == FaultType::kEngineFailure ||
                       f.type == FaultType::kChtOverheat || f.type == FaultType::kOatStep ||
                       f.type == FaultType::kHotDay;
    if (!truth) {
      continue;
    }
    if (!r.started && mission_ns >= f.start_ns) {
      r.started = true;
      r.started_ns = mission_ns;
      switch (f.type) {
        case FaultType::kEnginePowerLoss: (void)engine_.apply_power_loss(f.fraction); break;
        case FaultType::kEngineFailure:
          engine_.fail();
          summary_.glide.engine_failed = true;
          summary_.glide.failed_at_s = static_cast<double>(mission_ns) * 1e-9;
          break;
        case FaultType::kChtOverheat: (void)engine_.set_cooling_loss(f.fraction); break;
        case FaultType::kOatStep: (void)atmosphere_.step_temperature_k(f.value_k); break;
        case FaultType::kHotDay: (void)atmosphere_.set_isa_offset_k(f.value_k); break;
        default: break;
      }
      if (is_event_fault(f.type)) {
        r.ended = true;
        r.ended_ns = mission_ns;
      }
    }
    if (r.started && !r.ended && f.end_ns != kForeverNs && mission_ns >= f.end_ns) {
      r.ended = true;
      r.ended_ns = mission_ns;
      if (f.type == FaultType::kEnginePowerLoss) {
        engine_.restore_power();
      } else if (f.type == FaultType::kChtOverheat) {
        (void)engine_.set_cooling_loss(0.0);
      }
    }
  }
}

void Simulation::apply_bus_faults(std::uint64_t now_ns) noexcept {
  const std::uint64_t mission_ns = now_ns - t0_ns_;
  for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
    FaultRecord& r = summary_.faults[i];
    FaultRuntime& rt = fault_rt_[i];
    const FaultSpec& f = r.spec;
    const bool truth = f.type == FaultType::kEnginePowerLoss || f.type == FaultType::kEngineFailure ||
                       f.type == FaultType::kChtOverheat || f.type == FaultType::kOatStep ||
                       f.type == FaultType::kHotDay;
    if (truth) {
      continue;
    }
    if (!r.started && mission_ns >= f.start_ns) {
      r.started = true;
      r.started_ns = mission_ns;
      rt.active = true;
      rt.next_emit_ns = now_ns;
      if (f.type == FaultType::kBusOff) {
        bus_off_edge(r, true);
      } else if (f.type == FaultType::kTxBusy && planner_port_ != nullptr) {
        tx_busy_fault_ = i;
        planner_port_->set_tx_fault_hook(this);
      }
    }
    if (r.started && !r.ended && f.end_ns != kForeverNs && mission_ns >= f.end_ns) {
      emit_due(i, now_ns);  // the frames still due before the end
      r.ended = true;
      r.ended_ns = mission_ns;
      rt.active = false;
      if (f.type == FaultType::kBusOff) {
        bus_off_edge(r, false);
      } else if (f.type == FaultType::kTxBusy && planner_port_ != nullptr && tx_busy_fault_ == i) {
        planner_port_->set_tx_fault_hook(nullptr);
        tx_busy_fault_ = SIZE_MAX;
      }
    }
  }
}

void Simulation::bus_off_edge(FaultRecord& r, bool entering) noexcept {
  if (planner_port_ != nullptr) {
    if (entering) {
      planner_port_->enter_bus_off();
    } else {
      planner_port_->restart();
    }
    return;
  }
  // Another port: the error frames a controller reports on entering bus-off
  // and on its restart (back to error-active).
  hal::CanFrame e;
  e.id = hal::kCanErrFlag | (entering ? hal::kCanErrBusOff : hal::kCanErrRestarted | hal::kCanErrCrtl);
  e.len = 8;
  e.data[1] = entering ? std::uint8_t{0} : hal::kCanErrCrtlActive;
  if (port_->send(e) == hal::TxStatus::kOk) {
    ++r.frames_injected;
  }
}

void Simulation::run_generators(std::uint64_t now_ns) noexcept {
  for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
    emit_due(i, now_ns);
  }
}

// Emits the error / flood frames of fault i that are due at or before
// now_ns and before the fault's end (the frames of one step leave together,
// stamped with the step's time).
void Simulation::emit_due(std::size_t i, std::uint64_t now_ns) noexcept {
  FaultRecord& r = summary_.faults[i];
  FaultRuntime& rt = fault_rt_[i];
  const FaultSpec& f = r.spec;
  if (!rt.active || (f.type != FaultType::kFlood && f.type != FaultType::kErrorFrames)) {
    return;
  }
  const std::uint64_t end_abs = f.end_ns == kForeverNs ? kForeverNs : t0_ns_ + f.end_ns;
  const std::uint64_t period_ns =
      f.rate_hz > 0.0 ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(1e9 / f.rate_hz))) : 0;
  std::size_t emitted = 0;
  while (rt.next_emit_ns <= now_ns && rt.next_emit_ns < end_abs && emitted < kMaxGeneratedPerStep) {
    hal::CanFrame fr;
    if (f.type == FaultType::kErrorFrames) {
      fr.id = hal::kCanErrFlag | (f.error_class & kCanErrMaskAll);
      fr.len = 8;
      fr.data = f.error_data;
    } else {
      const std::uint32_t native_id = codec_.id_base() + hn::kMessages[fault_rng_.below(hn::kMessageCount)].id_offset;
      if (f.extended) {
        // 29-bit id whose low 11 bits equal a native id (high bits never zero).
        const std::uint32_t high = 1U + static_cast<std::uint32_t>(fault_rng_.below((1U << 18U) - 1U));
        fr.id = hal::kCanEffFlag | (high << 11U) | native_id;
      } else {
        // Foreign 11-bit id outside the native block.
        std::uint32_t id = static_cast<std::uint32_t>(fault_rng_.below(0x800U - hal::proto::kIdBlockSize));
        if (id >= codec_.id_base()) {
          id += hal::proto::kIdBlockSize;
        }
        fr.id = id;
      }
      fr.len = 8;
      hal::store_le64(fr.data, fault_rng_.next_u64());
    }
    if (port_->send(fr) == hal::TxStatus::kOk) {
      ++r.frames_injected;
    } else {
      ++summary_.tx_not_sent;
    }
    ++emitted;
    if (period_ns == 0) {
      rt.active = false;  // a single frame
      return;
    }
    rt.next_emit_ns += period_ns;
  }
  if (rt.next_emit_ns <= now_ns) {
    rt.next_emit_ns = now_ns + period_ns;  // budget hit: do not build up a backlog
  }
}

void Simulation::observe_glide(double mission_s, double clearance) noexcept {
  GlideOutcome& g = summary_.glide;
  if (!g.engine_failed || g.ended) {
    return;
  }
  const AircraftState& s = aircraft_.state();
  if (clearance < g.min_clearance_m) {
    g.min_clearance_m = clearance;
    g.min_clearance_at_s = mission_s;
  }
  if (clearance < 0.0) {
    g.ground_contact = true;
    g.ground_at_s = mission_s;
    g.ground_e_m = s.e_m;
    g.ground_n_m = s.n_m;
    g.ended = true;
    return;
  }
  if (!glide_mode_ || !follower_.has_route()) {
    return;
  }
  // The gate plane: through the last waypoint, perpendicular to the last leg.
  const SimRoute& r = follower_.route();
  const RoutePoint& gate = r.points[r.count - 1U];
  const RoutePoint& before = r.points[r.count - 2U];
  const double le = gate.e_m - before.e_m;
  const double ln = gate.n_m - before.n_m;
  const double ll = std::hypot(le, ln);
  if (!(ll > 0.0)) {
    return;
  }
  const double along = ((s.e_m - gate.e_m) * le + (s.n_m - gate.n_m) * ln) / ll;
  const double prev = glide_gate_along_prev_;
  glide_gate_along_prev_ = along;
  // Crossing from before the plane to beyond it on the route's last leg
  // (the final), not a pass on the way to the pattern.
  const double lateral = ((s.e_m - gate.e_m) * ln - (s.n_m - gate.n_m) * le) / ll;
  if (!(prev < 0.0 && along >= 0.0) || follower_.errors().leg + 2U != r.count) {
    return;
  }
  g.gate_crossed = true;
  g.gate_crossed_at_s = mission_s;
  g.gate_lateral_error_m = lateral;
  g.gate_height_error_m = s.u_m - gate.u_m;
  const GateConfig& gc = cfg_.autopilot.gate;
  g.reached_gate = !g.site.empty() && std::fabs(lateral) <= gc.lateral_tolerance_m &&
                   g.gate_height_error_m >= -gc.low_tolerance_m && g.gate_height_error_m <= gc.high_tolerance_m;
  g.ended = true;
}

void Simulation::note_evidence(std::uint32_t bits, std::uint64_t mission_ns) noexcept {
  for (FaultRecord& r : summary_.faults) {
    if (!r.started || mission_ns < r.started_ns) {
      continue;
    }
    // Stale flags are attributed per message (on_heartbeat).
    const std::uint32_t relevant = bits & expected_evidence(r.spec) & ~static_cast<std::uint32_t>(kEvidenceStale);
    if (relevant == 0U) {
      continue;
    }
    const bool truth = (expected_evidence(r.spec) & kEvidenceLimitsChanged) != 0U;
    const std::uint64_t truth_window =
        r.spec.type == FaultType::kChtOverheat ? kThermalEvidenceWindowNs : kTruthEvidenceWindowNs;
    const std::uint64_t window_end =
        truth ? r.started_ns + truth_window
              : (r.ended ? r.ended_ns : UINT64_MAX - kEvidenceGraceNs) + kEvidenceGraceNs;
    if (mission_ns > window_end) {
      continue;
    }
    if (r.evidence == 0U) {
      r.first_evidence_ns = mission_ns;
    }
    r.evidence |= relevant;
    r.seen = true;
  }
}

// ---- receive side ---------------------------------------------------------------------
void Simulation::receive_all(std::uint64_t now_ns) noexcept {
  hal::CanFrame f;
  std::size_t n = 0;
  for (; n < cfg_.autopilot.max_frames_per_step; ++n) {
    const hal::RxStatus st = port_->receive(f);
    if (st != hal::RxStatus::kFrame) {
      break;
    }
    if (f.is_error()) {
      ++summary_.error_frames;
      continue;
    }
    hn::MsgId id{};
    if (codec_.identify(f, id) != hn::DecodeStatus::kOk) {
      ++summary_.foreign_frames;
      continue;
    }
    switch (id) {
      case hn::MsgId::kPlnRouteHdr:
      case hn::MsgId::kPlnRouteOrigin:
      case hn::MsgId::kPlnRouteWp:
      case hn::MsgId::kPlnRouteEnd: {
        const hn::RouteRxEvent ev = assembler_.on_frame(f, now_ns);
        if (ev == hn::RouteRxEvent::kDecided) {
          on_route_decision(now_ns);
        } else if (ev == hn::RouteRxEvent::kBadFrame) {
          ++summary_.bad_frames;
        }
        break;
      }
      case hn::MsgId::kPlnLimitsA:
      case hn::MsgId::kPlnLimitsB: on_limits(f, id, now_ns); break;
      case hn::MsgId::kPlnHeartbeat: on_heartbeat(f, now_ns); break;
      default: break;  // our own messages (receive_own) or another autopilot's
    }
  }
  if (n == cfg_.autopilot.max_frames_per_step) {
    ++summary_.rx_budget_hits;
  }
}

void Simulation::record_limits(std::uint64_t mission_ns) noexcept {
  if (summary_.limits.size() >= cfg_.history_capacity) {
    ++summary_.history_dropped;
    return;
  }
  LimitsSample s;
  s.t_ns = mission_ns;
  s.a = limits_a_;
  s.b = limits_b_;
  s.has_b = have_limits_b_;
  summary_.limits.push_back(s);
}

void Simulation::on_limits(const hal::CanFrame& f, hn::MsgId id, std::uint64_t now_ns) noexcept {
  const std::uint64_t mission_ns = now_ns - t0_ns_;
  if (id == hn::MsgId::kPlnLimitsA) {
    hn::PlnLimitsA a;
    if (!authentic(codec_, f, a, summary_)) {
      return;
    }
    ++summary_.limits_frames;
    const bool changed = !have_limits_a_ || !same_limits(a, limits_a_);
    const bool epoch_changed = have_limits_a_ && a.limits_epoch != limits_a_.limits_epoch;
    limits_a_ = a;
    have_limits_a_ = true;
    limits_a_at_ns_ = now_ns;
    if (changed) {
      record_limits(mission_ns);
    }
    if (epoch_changed) {
      note_evidence(kEvidenceLimitsChanged, mission_ns);
    }
    if (a.degraded || a.limits_source == hn::LimitsSource::kFallbackTable) {
      note_evidence(kEvidenceDegraded, mission_ns);
    }
  } else {
    hn::PlnLimitsB b;
    if (!authentic(codec_, f, b, summary_)) {
      return;
    }
    ++summary_.limits_frames;
    const bool changed = !have_limits_b_ || !same_limits(b, limits_b_);
    limits_b_ = b;
    have_limits_b_ = true;
    limits_b_at_ns_ = now_ns;
    if (changed) {
      record_limits(mission_ns);
    }
  }
}

void Simulation::on_heartbeat(const hal::CanFrame& f, std::uint64_t now_ns) noexcept {
  const std::uint64_t mission_ns = now_ns - t0_ns_;
  hn::PlnHeartbeat hb;
  if (!authentic(codec_, f, hb, summary_)) {
    return;
  }
  ++summary_.heartbeat_frames;
  if (!have_heartbeat_ || !same_heartbeat(hb, summary_.last_heartbeat)) {
    if (summary_.heartbeats.size() < cfg_.history_capacity) {
      summary_.heartbeats.push_back(HeartbeatSample{mission_ns, hb});
    } else {
      ++summary_.history_dropped;
    }
  }
  have_heartbeat_ = true;
  summary_.last_heartbeat = hb;
  std::uint32_t bits = 0;
  if (any_stale(hb)) {
    bits |= kEvidenceStale;
  }
  if (hb.can_error_state != hn::CanErrorState::kErrorActive) {
    bits |= kEvidenceCanError;
  }
  if (hb.rx_drop_seen) {
    bits |= kEvidenceRxDrop;
  }
  if (hb.tx_overflow_seen) {
    bits |= kEvidenceTxOverflow;
  }
  summary_.heartbeat_flags_seen |= bits;
  summary_.worst_can_error_state =
      std::max(summary_.worst_can_error_state, static_cast<std::uint8_t>(hb.can_error_state));
  note_evidence(bits, mission_ns);
  // Stale flags belong to the message faults of that message.
  for (FaultRecord& r : summary_.faults) {
    if (!is_message_fault(r.spec.type) || !r.started || stale_bits_of(hb, r.spec.message) == 0U) {
      continue;
    }
    const std::uint64_t window_end = (r.ended ? r.ended_ns : UINT64_MAX - kEvidenceGraceNs) + kEvidenceGraceNs;
    const std::uint32_t bit = kEvidenceStale & expected_evidence(r.spec);
    if (bit != 0U && mission_ns >= r.started_ns && mission_ns <= window_end) {
      if (r.evidence == 0U) {
        r.first_evidence_ns = mission_ns;
      }
      r.evidence |= bit;
      r.seen = true;
    }
  }
}

bool Simulation::route_breaks_limits(const SimRoute& r) const noexcept {
  if (!have_limits_a_ || !limits_a_.limits_valid ||
      last_now_ns_ - limits_a_at_ns_ > hn::stale_timeout_ns(hn::MsgId::kPlnLimitsA)) {
    return false;  // nothing fresh to check against
  }
  const double tol = cfg_.autopilot.limits_tolerance_deg;
  double prev_course = 0.0;
  for (std::size_t k = 0; k + 1 < r.count; ++k) {
    const RoutePoint& a = r.points[k];
    const RoutePoint& b = r.points[k + 1];
    const double horiz = std::hypot(b.e_m - a.e_m, b.n_m - a.n_m);
    const double climb_deg = std::atan2(std::fabs(b.u_m - a.u_m), horiz) * kRadToDeg;
    if (finite(limits_a_.theta_max_deg) && climb_deg > limits_a_.theta_max_deg + tol) {
      return true;
    }
    const double course = std::atan2(b.n_m - a.n_m, b.e_m - a.e_m);
    if (k > 0 && finite(limits_a_.beta_max_deg) &&
        std::fabs(wrap_pi(course - prev_course)) * kRadToDeg > limits_a_.beta_max_deg + tol) {
      return true;
    }
    prev_course = course;
  }
  return false;
}

void Simulation::on_route_decision(std::uint64_t now_ns) noexcept {
  const std::uint64_t mission_ns = now_ns - t0_ns_;
  const hn::RouteDecision& d = assembler_.decision();
  pending_ack_ = hn::to_ack(d);
  RouteRecord rec;
  rec.t_ns = mission_ns;
  rec.route_id = d.route_id;
  rec.waypoints = d.waypoints_received;
  rec.crc16 = d.received_crc16;
  if (d.status == hn::RouteAckStatus::kAccepted) {
    const hn::PlnRouteHdr& hdr = assembler_.route_header();
    const auto wps = assembler_.route_waypoints();
    rec.declared_length_m = hdr.route_length_m;
    rec.limits_epoch = hdr.limits_epoch;
    rec.reason = hdr.replan_reason;
    rec.crc16 = assembler_.route_crc16();
    const bool rebroadcast = route_active_ && hdr.route_id == active_route_id_ &&
                             assembler_.route_crc16() == active_route_crc_;
    // Our world is scenario-local: ENU_FROM_ORIGIN routes are not ours to fly.
    if (hdr.coord_frame != hn::CoordFrame::kScenarioLocal) {
      pending_ack_.ack_status = hn::RouteAckStatus::kRejectedOther;
    } else if (!rebroadcast) {
      route_buf_.count = 0;
      route_buf_.route_id = hdr.route_id;
      if (wps.size() == 1U) {  // a single point: fly to it from here
        const AircraftState& s = aircraft_.state();
        route_buf_.points[route_buf_.count++] = RoutePoint{s.e_m, s.n_m, s.u_m};
      }
      for (const hn::RouteWaypoint& w : wps) {
        if (route_buf_.count < kMaxRouteWaypoints) {
          route_buf_.points[route_buf_.count++] = RoutePoint{w.east_m, w.north_m, w.up_m};
        }
      }
      double len = 0.0;
      for (std::size_t k = 0; k + 1 < route_buf_.count; ++k) {
        const RoutePoint& a = route_buf_.points[k];
        const RoutePoint& b = route_buf_.points[k + 1];
        len += std::sqrt((b.e_m - a.e_m) * (b.e_m - a.e_m) + (b.n_m - a.n_m) * (b.n_m - a.n_m) +
                         (b.u_m - a.u_m) * (b.u_m - a.u_m));
      }
      rec.length_m = len;
      // A glide route and an escape hold (circle the last point, climbing as
      // it can) are not routes within the planning limits.
      const bool outside_limits = hdr.emergency || hdr.replan_reason == hn::ReplanReason::kHold;
      if (cfg_.autopilot.check_limits && !outside_limits && route_breaks_limits(route_buf_)) {
        pending_ack_.ack_status = hn::RouteAckStatus::kRejectedLimits;
      } else if (follower_.set_route(route_buf_, aircraft_.state(), hdr.emergency) != GuidanceStatus::kOk) {
        pending_ack_.ack_status = hn::RouteAckStatus::kRejectedFormat;
      } else {
        rec.activated = true;
        if (route_active_) {
          ++summary_.replans;
        }
        if (hdr.emergency && !summary_.glide.ended) {
          GlideOutcome& g = summary_.glide;
          if (!g.emergency_route) {
            g.emergency_route = true;
            g.first_route_at_s = static_cast<double>(mission_ns) * 1e-9;
          }
          ++g.routes;
          glide_mode_ = true;
          const RoutePoint& gate = route_buf_.points[route_buf_.count - 1U];
          g.gate_e_m = gate.e_m;
          g.gate_n_m = gate.n_m;
          g.gate_u_m = gate.u_m;
          glide_gate_along_prev_ = NAN;
          // The site: the one whose touchdown point is nearest to the gate's
          // course line ahead of the gate (within 3 km).
          const RoutePoint& before = route_buf_.points[route_buf_.count - 2U];
          const double le = gate.e_m - before.e_m;
          const double ln = gate.n_m - before.n_m;
          const double ll = std::hypot(le, ln);
          // The site: the nearest one whose touchdown point lies 300 m to
          // 3 km from the gate, ahead of the last leg (within 30 deg of
          // it); a runway's on its axis (either end, within 10 deg). No
          // such site (an off-field route): no gate to reach.
          double best = 3000.0;
          g.site.clear();
          for (const SiteTruth& st : cfg_.sites) {
            const double se = st.e_m - gate.e_m;
            const double sn = st.n_m - gate.n_m;
            const double dist = std::hypot(se, sn);
            if (!(ll > 0.0) || dist < 300.0 || dist > best || (se * le + sn * ln) < std::cos(std::numbers::pi / 6.0) * dist * ll) {
              continue;
            }
            if (st.has_heading) {
              const double off = std::fabs(std::remainder(std::atan2(se, sn) - st.heading_rad, std::numbers::pi));
              if (off > 10.0 * std::numbers::pi / 180.0) {
                continue;
              }
            }
            best = dist;
            g.site = st.name;
          }
        }
        route_active_ = true;
        active_route_id_ = hdr.route_id;
        active_route_crc_ = assembler_.route_crc16();
        ++summary_.routes_activated;
        if (hdr.replan_reason == hn::ReplanReason::kLimitsChanged) {
          note_evidence(kEvidenceReplan, mission_ns);
        }
      }
    } else {
      ++summary_.route_rebroadcasts;
      note_evidence(kEvidenceRouteResent, mission_ns);
    }
    if (pending_ack_.ack_status == hn::RouteAckStatus::kAccepted) {
      ++summary_.routes_accepted;
    } else {
      ++summary_.routes_rejected;
    }
  } else {
    ++summary_.routes_rejected;
  }
  rec.ack = pending_ack_.ack_status;
  if (summary_.routes.size() < cfg_.history_capacity) {
    summary_.routes.push_back(rec);
  } else {
    ++summary_.history_dropped;
  }
  send_own(hn::MsgId::kPlnRouteAck, now_ns);
  ++summary_.acks_sent;
}

// ---- publish side ---------------------------------------------------------------------
void Simulation::publish_due(std::uint64_t now_ns) noexcept {
  for (std::size_t i = 0; i < n_publishers_; ++i) {
    Publisher& p = publishers_[i];
    if (now_ns < p.next_due_ns) {
      continue;
    }
    send_own(p.msg, now_ns);
    p.next_due_ns += p.period_ns;
    if (p.next_due_ns <= now_ns) {
      p.next_due_ns = now_ns + p.period_ns;  // late caller: no burst of stale frames
    }
  }
}

bool Simulation::build_frame(hn::MsgId m, std::uint8_t counter, hal::CanFrame& f) noexcept {
  const AircraftState& s = aircraft_.state();
  const EngineOutputs& eo = engine_.outputs();
  hn::EncodeStatus st = hn::EncodeStatus::kInvalidValue;
  switch (m) {
    case hn::MsgId::kEngFast:
      st = codec_.encode(hn::EngFast{.engine_speed_rpm = eo.rpm,
                                     .shaft_power_w = eo.shaft_power_w,
                                     .throttle_pct = eo.throttle * 100.0,
                                     .engine_state = static_cast<hn::EngineState>(eo.state),
                                     .power_source = cfg_.publish.power_source,
                                     .general_error = eo.general_error,
                                     .overheat = eo.overheat},
                         counter, f);
      break;
    case hn::MsgId::kEngTemp:
      st = codec_.encode(hn::EngTemp{.cht_max_k = eo.cht_k, .egt_max_k = eo.egt_k, .oil_temp_k = eo.oil_k}, counter, f);
      break;
    case hn::MsgId::kEngAux:
      st = codec_.encode(hn::EngAux{.max_available_power_w = eo.max_available_power_w,
                                    .fuel_flow_cm3pm = eo.fuel_flow_cm3pmin,
                                    .coolant_temp_k = NAN},  // air-cooled: not available
                         counter, f);
      break;
    case hn::MsgId::kFuelState:
      st = codec_.encode(hn::FuelState{.fuel_remaining_kg = s.fuel_kg,
                                       .fuel_source = cfg_.publish.fuel_source,
                                       .fuel_low = s.fuel_kg < cfg_.publish.fuel_low_fraction * fuel_at_start_kg_},
                         counter, f);
      break;
    case hn::MsgId::kAirData:
      last_air_sample_ = air_data_.sample(atmosphere_.at(s.u_m), s.airspeed_mps);
      st = codec_.encode(hn::AirData{.static_pressure_pa = last_air_sample_.static_pressure_pa,
                                     .oat_k = last_air_sample_.oat_k,
                                     .oat_source = cfg_.publish.oat_source},
                         counter, f);
      break;
    case hn::MsgId::kAirSpeed: {
      const AirDataSample a = air_data_.sample(atmosphere_.at(s.u_m), s.airspeed_mps);
      st = codec_.encode(hn::AirSpeed{.tas_mps = a.tas_mps,
                                      .ias_mps = a.ias_mps,
                                      .wind_east_mps = cfg_.wind_east_mps,
                                      .wind_north_mps = cfg_.wind_north_mps},
                         counter, f);
      break;
    }
    case hn::MsgId::kNavPos: st = codec_.encode(hn::NavPos{.east_m = s.e_m, .north_m = s.n_m}, counter, f); break;
    case hn::MsgId::kNavAlt: {
      double hdg = (std::isfinite(s.track_rad) ? s.track_rad : s.heading_rad) * kRadToDeg;  // ground track
      hdg = std::fmod(hdg, 360.0);
      if (hdg < 0.0) {
        hdg += 360.0;
      }
      st = codec_.encode(hn::NavAlt{.up_m = s.u_m, .heading_deg = hdg, .nav_status = hn::NavStatus::kValid}, counter,
                         f);
      break;
    }
    case hn::MsgId::kNavVel: {
      const double vh = s.airspeed_mps * std::cos(s.gamma_rad);
      st = codec_.encode(hn::NavVel{.vel_east_mps = vh * std::sin(s.heading_rad) + cfg_.wind_east_mps,
                                    .vel_north_mps = vh * std::cos(s.heading_rad) + cfg_.wind_north_mps,
                                    .vel_up_mps = s.airspeed_mps * std::sin(s.gamma_rad)},
                         counter, f);
      break;
    }
    case hn::MsgId::kMsnGoalH:
      st = codec_.encode(
          hn::MsnGoalH{.east_m = cfg_.goal.e_m, .north_m = cfg_.goal.n_m, .goal_id = cfg_.goal.goal_id}, counter, f);
      break;
    case hn::MsgId::kMsnGoalV:
      st = codec_.encode(hn::MsnGoalV{.up_m = cfg_.goal.u_m, .goal_id = cfg_.goal.goal_id}, counter, f);
      break;
    case hn::MsgId::kPlnRouteAck: st = codec_.encode(pending_ack_, counter, f); break;
    case hn::MsgId::kPlnRouteReq: st = codec_.encode(pending_req_, counter, f); break;
    default: break;
  }
  return st == hn::EncodeStatus::kOk || st == hn::EncodeStatus::kSaturated;
}

void Simulation::send_own(hn::MsgId m, std::uint64_t now_ns) noexcept {
  const std::uint64_t mission_ns = now_ns - t0_ns_;
  const auto mi = static_cast<std::size_t>(m);
  bool stop = false;
  bool freeze = false;
  for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
    const FaultRecord& r = summary_.faults[i];
    if (!fault_rt_[i].active || r.spec.message != m || mission_ns < r.spec.start_ns) {
      continue;
    }
    stop = stop || r.spec.type == FaultType::kStopMessage;
    freeze = freeze || r.spec.type == FaultType::kFreezeCounter;
  }
  if (stop) {
    for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
      FaultRecord& r = summary_.faults[i];
      if (fault_rt_[i].active && r.spec.message == m && r.spec.type == FaultType::kStopMessage) {
        ++r.frames_affected;
      }
    }
    return;
  }
  std::uint8_t counter = 0;
  if (freeze && has_sent_[mi]) {
    counter = frozen_counter_[mi];
  } else {
    counter = tx_counters_.next(m);
  }
  hal::CanFrame f;
  if (!build_frame(m, counter, f)) {
    ++summary_.tx_not_sent;
    return;
  }
  const auto sigs = hn::message_signals(m);
  bool recrc = false;
  for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
    FaultRecord& r = summary_.faults[i];
    if (!fault_rt_[i].active || r.spec.message != m) {
      continue;
    }
    if (r.spec.type == FaultType::kFreezeCounter && has_sent_[mi]) {
      ++r.frames_affected;
    } else if (r.spec.type == FaultType::kNotAvailable) {
      for (std::size_t k = 0; k < sigs.size(); ++k) {
        const bool selected = r.spec.signal_mask == 0U ? hal::proto::has_na(sigs[k]) : ((r.spec.signal_mask >> k) & 1U) != 0U;
        if (selected && hal::proto::has_na(sigs[k])) {
          hal::set_bits(f.data, sigs[k].start_bit, sigs[k].length, hal::proto::na_pattern(sigs[k]));
          recrc = true;
        }
      }
      ++r.frames_affected;
    }
  }
  if (recrc && hn::message_def(m).protected_e2e) {
    f.data[7] = hn::frame_crc8(f.id, f.data);  // NA values in an authentic frame
  }
  for (std::size_t i = 0; i < summary_.faults.size(); ++i) {
    FaultRecord& r = summary_.faults[i];
    FaultRuntime& rt = fault_rt_[i];
    if (!rt.active || r.spec.message != m || r.spec.type != FaultType::kCorruptCrc) {
      continue;
    }
    if (rt.frame_count % r.spec.every_n == 0U) {
      f.data[7] = static_cast<std::uint8_t>(f.data[7] ^ 0xA5U);  // any non-zero xor breaks the CRC
      ++r.frames_affected;
    }
    ++rt.frame_count;
  }
  frozen_counter_[mi] = counter;
  has_sent_[mi] = true;
  const hal::TxStatus ts = hn::send_latest_value(*port_, f);
  if (ts == hal::TxStatus::kOk) {
    ++summary_.frames_sent[mi];
  } else {
    ++summary_.tx_not_sent;
  }
}

}  // namespace sim_bus
