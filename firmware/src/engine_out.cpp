// Engine out: detection, restart, the glide plan.
#include "firmware/engine_out.hpp"

#include <cmath>

#include "detmath/detmath.hpp"
#include "firmware/route_session.hpp"
#include "perf_model/performance_model.hpp"
#include "planner/det_math.hpp"

namespace firmware {

namespace {

using detmath::finite;
using detmath::kRadToDeg;

}  // namespace

bool valid(const EngineOutConfig& c) noexcept {
  return c.confirm_ns > 0U && c.restart_ns > 0U && c.replan_period_ns > 0U && finite(c.out_rpm) && c.out_rpm > 0.0 &&
         finite(c.out_power_fraction) && c.out_power_fraction > 0.0 && c.out_power_fraction < 1.0 &&
         finite(c.restart_power_fraction) && c.restart_power_fraction > c.out_power_fraction &&
         c.restart_power_fraction <= 1.0 && finite(c.bank_limit_rad) && c.bank_limit_rad > 0.0 &&
         c.bank_limit_rad <= 1.3 && finite(c.hold_distance_m) && c.hold_distance_m >= 0.0 &&
         finite(c.keep_site_tolerance_m) && c.keep_site_tolerance_m >= 0.0 && glide::valid(c.glide);
}

void EngineOut::reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept {
  cfg_ = &cfg;
  counters_ = &counters;
  log_ = &log;
  active_ = false;
  evidence_ = false;
  evidence_since_ns_ = 0;
  running_ = false;
  running_since_ns_ = 0;
  detected_ns_ = 0;
  has_plan_ = false;
  last_plan_ns_ = 0;
  holding_ = false;
  below_clearance_ = false;
  has_detection_plan_ = false;
  perf_ = perf_model::GlidePerformance{};
  plan_ = glide::GlidePlan{};
}

double EngineOut::glide_speed_mps() const noexcept {
  return perf_.status == perf_model::GlideStatus::kOk ? perf_.best_glide_speed_mps
                                                          : engine_monitor::TelemetryState::kNaN;
}

void EngineOut::indications(const engine_monitor::TelemetryState& s, int& out, int& running) const noexcept {
  using engine_monitor::EngineState;
  using engine_monitor::Quantity;
  const EngineOutConfig& c = cfg_->engine_out;
  out = 0;
  running = 0;
  if (s.fresh(Quantity::kEngineState)) {
    out += s.engine_state == EngineState::kStopped || s.engine_state == EngineState::kFault ? 1 : 0;
    running += s.engine_state == EngineState::kRunning ? 1 : 0;
  }
  if (s.fresh(Quantity::kEngineSpeed)) {
    out += s.engine_speed_rpm < c.out_rpm ? 1 : 0;
    running += s.engine_speed_rpm >= c.out_rpm ? 1 : 0;
  }
  if (s.fresh(Quantity::kAvailablePower) && s.fresh(Quantity::kStaticPressure) && s.fresh(Quantity::kOat)) {
    const double model = cfg_->profile.engine.power_sl_w *
                         perf_model::power_lapse_ratio(cfg_->profile.model.lapse, s.static_pressure_pa, s.oat_k);
    if (model > 0.0) {
      out += s.available_power_w < c.out_power_fraction * model ? 1 : 0;
      running += s.available_power_w >= c.restart_power_fraction * model ? 1 : 0;
    }
  }
}

bool EngineOut::detect(const engine_monitor::TelemetryState& s, std::uint64_t now_ns) noexcept {
  const EngineOutConfig& c = cfg_->engine_out;
  if (!c.enabled || active_) {
    return false;
  }
  int out = 0;
  int running = 0;
  indications(s, out, running);
  const bool now_evidence = out >= 2;
  if (now_evidence && !evidence_) {
    evidence_ = true;
    evidence_since_ns_ = now_ns;
  } else if (!now_evidence && evidence_) {
    evidence_ = false;
    ++counters_->engine_out_evidence_rejected;  // did not last: a spurious reading
    if (log_->begin(LogLevel::kWarning, LogEvent::kEngineOut, now_ns)) {
      log_->text()
          .str("engine-out indications for ")
          .u64((now_ns - evidence_since_ns_) / kMs)
          .str(" ms only: not confirmed");
      log_->commit();
    }
  }
  if (!evidence_ || now_ns - evidence_since_ns_ < c.confirm_ns) {
    return false;
  }
  active_ = true;
  evidence_ = false;
  running_ = false;
  detected_ns_ = now_ns;
  has_plan_ = false;
  has_detection_plan_ = false;
  holding_ = false;
  below_clearance_ = false;
  ++counters_->engine_out_detections;
  if (log_->begin(LogLevel::kError, LogEvent::kEngineOut, now_ns)) {
    log_->text()
        .str("ENGINE OUT (state ")
        .str(engine_monitor::to_string(s.engine_state))
        .str(", ")
        .fixed(s.engine_speed_rpm, 0)
        .str(" rpm, ")
        .fixed(s.available_power_w, 0)
        .str(" W available): gliding");
    log_->commit();
  }
  return true;
}

bool EngineOut::detect_restart(const engine_monitor::TelemetryState& s, std::uint64_t now_ns) noexcept {
  if (!active_) {
    return false;
  }
  int out = 0;
  int running = 0;
  indications(s, out, running);
  const bool now_running = running >= 3;  // state, speed and power all say so
  if (now_running && !running_) {
    running_ = true;
    running_since_ns_ = now_ns;
  } else if (!now_running) {
    running_ = false;
  }
  if (!running_ || now_ns - running_since_ns_ < cfg_->engine_out.restart_ns) {
    return false;
  }
  active_ = false;
  running_ = false;
  has_plan_ = false;
  holding_ = false;
  ++counters_->engine_out_restarts;
  if (log_->begin(LogLevel::kWarning, LogEvent::kEngineOut, now_ns)) {
    log_->text().str("engine running again: engine-out mode ends, normal planning resumes");
    log_->commit();
  }
  return true;
}

void EngineOut::track(const engine_monitor::TelemetryState& s) noexcept {
  using engine_monitor::Quantity;
  const glide::GlideRoute& r = plan_.route;
  if (!s.fresh(Quantity::kPosition)) {
    return;
  }
  const double px = s.position_enu_m[0];
  const double py = s.position_enu_m[1];
  // One terrain evaluation per step.
  if (s.position_enu_m[2] - cfg_->world.terrain_m(px, py) < cfg_->world.clearance_m()) {
    below_clearance_ = true;
  }
  if (!has_plan_ || r.count < 2U) {
    return;
  }
  const double v = perf_.best_glide_speed_mps > 0.0 ? perf_.best_glide_speed_mps : 20.0;
  const double rt = perf_.turn_radius_m > 0.0 ? perf_.turn_radius_m : 100.0;
  // At most one pass over the legs per step.
  for (std::size_t i = 0; i < r.count && leg_ + 2U < r.count; ++i) {
    const planner::Vec3& a = r.points[leg_];
    const planner::Vec3& b = r.points[leg_ + 1U];
    const planner::Vec3& c = r.points[leg_ + 2U];
    const double ex = b.x() - a.x();
    const double ey = b.y() - a.y();
    const double len = std::sqrt(ex * ex + ey * ey);
    const double fx = c.x() - b.x();
    const double fy = c.y() - b.y();
    const double lf = std::sqrt(fx * fx + fy * fy);
    if (!(len > 0.0 && lf > 0.0)) {
      ++leg_;
      continue;
    }
    const double along = ((px - a.x()) * ex + (py - a.y()) * ey) / len;
    const double cr = ex * fy - ey * fx;
    const double turn = glide::det_atan2(cr < 0.0 ? -cr : cr, ex * fx + ey * fy);  // 0..pi
    const double half = 0.5 * (turn < 3.1 ? turn : 3.1);
    double d = rt * planner::det::tan(half) + 0.5 * v;
    d = d < 0.5 * len ? d : 0.5 * len;
    if (len - along > d) {
      break;
    }
    ++leg_;
  }
  const planner::Vec3& a = r.points[leg_];
  const planner::Vec3& b = r.points[leg_ + 1U < r.count ? leg_ + 1U : leg_];
  const double ex = b.x() - a.x();
  const double ey = b.y() - a.y();
  const double l2 = ex * ex + ey * ey;
  double t = l2 > 0.0 ? ((px - a.x()) * ex + (py - a.y()) * ey) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  const double dx = px - (a.x() + t * ex);
  const double dy = py - (a.y() + t * ey);
  off_leg_m = std::sqrt(dx * dx + dy * dy);
}

glide::GlideModel EngineOut::glide_model(const engine_monitor::TelemetryState& s) const noexcept {
  glide::GlideModel m;
  m.horizontal_speed_mps = perf_.horizontal_speed_mps;
  m.sink_rate_mps = perf_.sink_rate_mps;
  m.turn_radius_m = perf_.turn_radius_m;
  m.height_per_rad_m = perf_.height_per_rad_m;
  // An engine that fails at cruise speed, or on a climb's lead-in, leaves
  // the aircraft well above its best-glide speed. The autopilot bleeds the
  // excess by pitch (flying level meanwhile), and until it has, a turn at
  // the glide bank limit is wider by (V / v_bg)^2 than the best-glide turn
  // the route is planned with. Campaign mission 704 (53 m/s against 26) flew
  // its first turn 500 m outside the planned one, into rising ground. So the
  // glide planner also checks the first turn on the circle of the present
  // true airspeed, and does not take a turn whose wider arc meets the
  // terrain.
  using engine_monitor::Quantity;
  const double v_bg = perf_.best_glide_speed_mps;
  if (s.fresh(Quantity::kTas) && v_bg > 0.0 && s.tas_mps > v_bg && detmath::finite(s.tas_mps)) {
    // At most 2.5 v_bg: a reading beyond that (a glitch inside the
    // telemetry's range check) must not turn every site out of reach.
    constexpr double kMaxSpeedRatio = 2.5;
    const double r = s.tas_mps / v_bg < kMaxSpeedRatio ? s.tas_mps / v_bg : kMaxSpeedRatio;
    m.first_turn_radius_m = m.turn_radius_m * r * r;
  }
  return m;
}

void EngineOut::plan(const engine_monitor::TelemetryState& s, const perf_model::FlightCondition& condition,
                     RouteSession& session, std::uint8_t epoch, bool force, std::uint64_t now_ns) noexcept {
  using engine_monitor::Quantity;
  const EngineOutConfig& c = cfg_->engine_out;
  if (!active_) {
    return;
  }
  track(s);
  if (!force && (holding_ || now_ns - last_plan_ns_ < c.replan_period_ns)) {
    return;
  }
  if (!force && has_plan_ && leg_ < plan_.turn_exit_index && off_leg_m < c.off_route_m) {
    return;  // let the turn from the track finish: a new route from mid-turn restarts it
  }
  last_plan_ns_ = now_ns;
  const bool nav = s.fresh(Quantity::kPosition) && s.fresh(Quantity::kHeading);
  if (!nav || perf_model::glide_performance(cfg_->profile, condition, c.bank_limit_rad, perf_) !=
                  perf_model::GlideStatus::kOk) {
    ++counters_->glide_plan_failures;
    if (log_->begin(LogLevel::kError, LogEvent::kEngineOut, now_ns)) {
      log_->text()
          .str("no glide plan: ")
          .str(!nav ? "no navigation" : perf_model::to_string(perf_.status))
          .str(has_plan_ ? "; the last glide route stays" : "; no glide route");
      log_->commit();
    }
    return;
  }
  const glide::GlideModel model = glide_model(s);
  glide::GlideState st;
  st.position_m = planner::Vec3(s.position_enu_m[0], s.position_enu_m[1], s.position_enu_m[2]);
  st.track_rad = s.heading_rad;
  if (s.fresh(Quantity::kWind)) {
    st.wind_east_mps = s.wind_en_mps[0];
    st.wind_north_mps = s.wind_en_mps[1];
  }
  // The site route in force: where it would reach its gate from here.
  // After a pass below the clearance no site route is flown on (below_clearance_).
  const bool in_force =
      !force && site_route() && session.active().valid && session.active().emergency && !below_clearance_;
  const double excess =
      in_force ? glide::remaining_gate_height(model, st, c.glide, plan_.route, leg_) - plan_.gate_height_m : 0.0;
  if (in_force && excess >= -c.replan_low_m && excess <= c.replan_high_m && off_leg_m <= c.off_route_m) {
    ++counters_->glide_routes_judged_fit;
    return;  // it still fits: fly it on
  }
  const glide::Target* prefer = site_route() ? &plan_.target : nullptr;
  glide::GlideConfig gc = c.glide;
  gc.site_routes = gc.site_routes && !below_clearance_;
  const glide::GlideStatus gs = glide::plan_glide(cfg_->world, model, st, gc, prefer, ws_, scratch_);
  counters_->glide_terrain_evals += scratch_.terrain_evals;
  if (gs != glide::GlideStatus::kSiteRoute && gs != glide::GlideStatus::kNoReachableSite) {
    ++counters_->glide_plan_failures;
    if (log_->begin(LogLevel::kError, LogEvent::kEngineOut, now_ns)) {
      log_->text().str("glide planner: ").str(glide::to_string(gs));
      log_->commit();
    }
    return;
  }
  if (gs == glide::GlideStatus::kSiteRoute && in_force && excess > c.replan_high_m &&
      scratch_.target.site == plan_.target.site && scratch_.excess_m > c.replan_high_m &&
      scratch_.excess_m > excess - c.replan_low_m && off_leg_m <= c.off_route_m) {
    // Judged high, but the new route burns no more (the box or the terrain
    // leave no room for more): a new route would only restart its first turn.
    ++counters_->glide_routes_judged_fit;
    return;
  }
  if (gs == glide::GlideStatus::kNoReachableSite && in_force && excess >= -c.keep_site_tolerance_m) {
    // A route from scratch finds no site, but the one flown still reaches its
    // gate (late in the approach the pattern from here no longer fits): keep it.
    ++counters_->glide_site_routes_kept;
    if (log_->begin(LogLevel::kInfo, LogEvent::kEngineOut, now_ns)) {
      log_->text().str("no new site route; the route in force still reaches its gate: kept");
      log_->commit();
    }
    return;
  }
  plan_ = scratch_;
  has_plan_ = true;
  leg_ = 0;
  off_leg_m = 0.0;
  if (!has_detection_plan_) {
    has_detection_plan_ = true;
    detection_plan_ = plan_;
    detection_model_ = model;
    detection_state_ = st;
  }
  ++counters_->glide_plans;
  if (gs == glide::GlideStatus::kNoReachableSite) {
    ++counters_->glide_no_site_plans;
  } else {
    // On the final and close to the gate: no more replans (a new route from
    // the final could only turn away from it).
    const double dx = plan_.gate_m.x() - st.position_m.x();
    const double dy = plan_.gate_m.y() - st.position_m.y();
    // Not while it is still high (its loops did not fit): the judge replans it.
    holding_ = plan_.on_final && dx * dx + dy * dy < c.hold_distance_m * c.hold_distance_m &&
               plan_.excess_m <= c.replan_high_m;
  }
  session.activate_emergency(plan_.route, epoch, now_ns);
  if (log_->begin(gs == glide::GlideStatus::kSiteRoute ? LogLevel::kInfo : LogLevel::kError, LogEvent::kEngineOut,
                  now_ns)) {
    if (gs == glide::GlideStatus::kSiteRoute) {
      const planner::LandingSite& site = cfg_->world.sites()[plan_.target.site];
      log_->text()
          .str("glide to ")
          .str(site.name.data())
          .str(", course ")
          .fixed(plan_.final_course_rad * kRadToDeg, 0)
          .str(" deg, margin ")
          .fixed(plan_.margin_m, 0)
          .str(" m, ")
          .u64(plan_.orbit_vertices)
          .str(" orbit vertices, gate at ")
          .fixed(plan_.gate_height_m, 0)
          .str(" m");
    } else {
      log_->text()
          .str("no reachable site: off-field to [")
          .fixed(plan_.offfield_m.x(), 0)
          .str(", ")
          .fixed(plan_.offfield_m.y(), 0)
          .str("]");
    }
    log_->commit();
  }
}

}  // namespace firmware
