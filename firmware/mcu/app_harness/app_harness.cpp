#include "app_harness.hpp"

#include <cstdint>

#include "app_workload.hpp"
#include "planner/route_checker.hpp"
#include "report.hpp"

namespace uavmcu {
namespace {

// The route checker's report: one static scratch, not on the stack.
planner::RouteCheck<firmware::kMaxRouteWaypoints> g_check;

using report::Checks;
using report::check;
using report::finish;
using report::kb;
using report::kv;
using report::measure;
using report::put_frame;

// What the step did, as differences of the application's counters.
void put_step(Text& t, const char* label, const uavw::StepRecord& s) noexcept {
  const firmware::AppCounters& b = s.before;
  const firmware::AppCounters& a = s.after;
  t.str(label);
  kv(t, "now_ns", s.now_ns);
  kv(t, "frames_drained", s.frames_drained);
  kv(t, "frames_sent", s.frames_sent);
  kv(t, "telemetry_work", s.telemetry_work_after - s.telemetry_work_before);
  kv(t, "telemetry_accepted", s.telemetry_accepted_after - s.telemetry_accepted_before);
  kv(t, "limits_computations", a.limits_computations - b.limits_computations).nl();
  t.str(label);
  kv(t, "limits_a", a.limits_a_sent - b.limits_a_sent);
  kv(t, "limits_b", a.limits_b_sent - b.limits_b_sent);
  kv(t, "heartbeats", a.heartbeats_sent - b.heartbeats_sent);
  kv(t, "plan_steps", a.plan_steps - b.plan_steps);
  kv(t, "violation_checks", a.violation_checks - b.violation_checks);
  kb(t, "planning_before", s.planning_before);
  kb(t, "planning_after", s.planning_after);
  kb(t, "route_valid", s.route_valid_after);
  kb(t, "route_acked", s.route_acked_after).nl();
}

void put_app_limits(Text& t, const firmware::App& app) noexcept {
  const perf_model::FlightLimits& l = app.flight_limits();
  t.str("app: limits mode=").str(firmware::to_string(app.limits_mode()));
  kv(t, "epoch", static_cast<std::uint64_t>(app.limits_epoch()));
  kv(t, "theta_max_rad", l.theta_max_rad);
  kv(t, "beta_max_rad", l.beta_max_rad);
  kv(t, "v_max_mps", l.v_max_mps);
  kv(t, "health", l.health_factor).nl();
  t.str("app: limits");
  kv(t, "range_m", l.range_m);
  kv(t, "climb_rate_max_mps", l.climb_rate_max_mps);
  kv(t, "cruise_speed_mps", l.cruise_speed_mps);
  kv(t, "tas_filtered_mps", app.filtered_tas_mps());
  kv(t, "bands", static_cast<std::uint64_t>(l.band_count));
  kv(t, "root_iterations", static_cast<std::uint64_t>(l.work.root_iterations)).nl();
}

void put_route(Text& t, Checks& c, const firmware::App& app) noexcept {
  const firmware::ActiveRoute& r = app.active_route();
  t.str("app: route");
  kb(t, "valid", r.valid);
  kv(t, "id", static_cast<std::uint64_t>(r.route_id));
  kv(t, "waypoints", static_cast<std::uint64_t>(r.route.count));
  kv(t, "reasons", static_cast<std::uint64_t>(r.reasons));
  kv(t, "plan_ops", r.plan_ops);
  kv(t, "cost_m", r.cost_m).nl();
  for (std::size_t i = 0; i < r.route.count && i < r.route.points.size(); ++i) {
    const planner::Vec3& p = r.route.points[i];
    t.str("app: route wp ").u64(i);
    kv(t, "x_m", p.x());
    kv(t, "y_m", p.y());
    kv(t, "z_m", p.z()).nl();
  }
  // The planner's independent checker under the limits the route was planned
  // with (verdict only: its libm angles may differ in the last bit).
  planner::CheckOptions opt;
  opt.has_start_heading = r.has_start_heading;
  opt.start_heading_rad = r.start_heading_rad;
  opt.check_endpoints = r.route.count >= 2U;
  if (opt.check_endpoints) {
    opt.start_m = r.route.points[0];
    opt.goal_m = r.goal_m;
  }
  const bool ok = r.valid && planner::check_route(app.config().world, r.route, r.planned_limits, opt, g_check);
  t.str("app: route check");
  kb(t, "ok", ok);
  kv(t, "violations", static_cast<std::uint64_t>(g_check.violations)).nl();
  check(t, c, r.valid && r.plan_status == planner::PlanStatus::kOk, "the first plan produced a route");
  check(t, c, ok, "the application's route passes the independent route checker");
  check(t, c, r.reasons == firmware::replan_reason::kStartOfFlight, "the route was planned for the start of flight");
  check(t, c, r.route.count >= 2U && r.route.points[r.route.count - 1U] == uavw::app_config().default_goal_m,
        "the route ends at the mission goal");
}

// Both measured steps drain a full set of inputs, compute limits once and
// send every periodic output (the cycles are chosen where all are due).
void check_full_cycle(Text& t, Checks& c, const uavw::StepRecord& s) noexcept {
  const firmware::AppCounters& b = s.before;
  const firmware::AppCounters& a = s.after;
  check(t, c, s.done && s.result == firmware::StepResult::kOk, "step ran");
  check(t, c, s.frames_drained == uavw::ScriptedPeer::kInputMessages &&
                  s.telemetry_accepted_after - s.telemetry_accepted_before == s.frames_drained,
        "every input frame drained and accepted");
  check(t, c, a.limits_computations - b.limits_computations == 1U && a.fallback_cycles == b.fallback_cycles,
        "live limits computed once");
  check(t, c, a.limits_a_sent - b.limits_a_sent == 1U && a.limits_b_sent - b.limits_b_sent == 1U &&
                  a.heartbeats_sent - b.heartbeats_sent == 1U && s.frames_sent == 3U,
        "LIMITS_A, LIMITS_B and HEARTBEAT sent");
}

void section_steps(Text& t, Checks& c) noexcept {
  check(t, c, uavw_app_prepare() == 0, "application reached the plan cycle as scripted");
  measure(t, "firmware_step_plan", [] { uavw_firmware_step_plan(); });
  check(t, c, uavw_app_stage_steady() == 0, "application reached the steady cycle as scripted");
  const uavw::StepRecord& p = uavw::plan_step();
  put_step(t, "plan_step:", p);
  check_full_cycle(t, c, p);
  check(t, c, p.planning_before && p.planning_after && p.after.plan_steps - p.before.plan_steps == 1U,
        "one planner slice, neither the first nor the last of the plan");

  measure(t, "firmware_step", [] { uavw_firmware_step(); });
  uavw_app_finish();
  const uavw::StepRecord& s = uavw::steady_step();
  put_step(t, "steady_step:", s);
  check_full_cycle(t, c, s);
  check(t, c, !s.planning_before && !s.planning_after && s.after.plan_steps == s.before.plan_steps &&
                  s.after.violation_checks == s.before.violation_checks,
        "steady step: no planning, no route check");
  check(t, c, s.route_valid_after && s.route_acked_after, "route in force and acknowledged");

  const firmware::App& app = uavw::app();
  put_app_limits(t, app);
  put_route(t, c, app);

  const uavw::SentFrames& f = uavw::steady_frames();
  const hal::native::Codec codec;
  for (std::size_t i = 0; i < f.count; ++i) {
    put_frame(t, "steady_step: frame", f.frames[i]);
  }
  hal::native::PlnLimitsA la{};
  hal::native::PlnLimitsB lb{};
  hal::native::PlnHeartbeat hb{};
  hal::native::DecodeInfo info{};
  const bool decoded = f.count == 3U && codec.decode(f.frames[0], la, info) == hal::native::DecodeStatus::kOk &&
                       codec.decode(f.frames[1], lb, info) == hal::native::DecodeStatus::kOk &&
                       codec.decode(f.frames[2], hb, info) == hal::native::DecodeStatus::kOk;
  check(t, c, decoded, "the steady step sent LIMITS_A, LIMITS_B, HEARTBEAT in that order");
  t.str("steady_step: decoded");
  kv(t, "theta_max_deg", la.theta_max_deg);
  kv(t, "beta_max_deg", la.beta_max_deg);
  kv(t, "l_min_m", la.l_min_m);
  kv(t, "range_m", lb.range_m);
  kv(t, "planning_airspeed_mps", lb.planning_airspeed_mps);
  kv(t, "uptime_s", hb.uptime_s);
  kv(t, "state", static_cast<std::uint64_t>(hb.planner_state));
  kv(t, "health", static_cast<std::uint64_t>(hb.health)).nl();
  check(t, c, la.limits_valid && !la.degraded && la.limits_source == hal::native::LimitsSource::kLive,
        "LIMITS_A: valid live limits");
  check(t, c, hb.planner_state == hal::native::PlannerState::kNominal && hb.health == hal::native::NodeHealth::kOk,
        "HEARTBEAT: NOMINAL, health OK");

  const uavw::PeerCounters& pc = uavw::peer().counters();
  t.str("peer:");
  kv(t, "frames_sent", pc.frames_sent);
  kv(t, "encode_errors", pc.encode_errors);
  kv(t, "queue_full", pc.queue_full);
  kv(t, "limits_a", pc.limits_a);
  kv(t, "limits_b", pc.limits_b);
  kv(t, "heartbeats", pc.heartbeats);
  kv(t, "route_frames", pc.route_frames);
  kv(t, "transfers_accepted", pc.transfers_accepted).nl();
  check(t, c, pc.encode_errors == 0U && pc.queue_full == 0U && pc.transfers_accepted == 1U &&
                  pc.transfers_decided == 1U,
        "the peer's inputs encoded cleanly and it accepted one route transfer");
}

void section_telemetry(Text& t, Checks& c) noexcept {
  measure(t, "telemetry_frame", [] { uavw_telemetry_frame(); });
  const uavw::TelemetryFrameRecord& r = uavw::telemetry_frame();
  put_frame(t, "telemetry_frame: frame", r.frame);
  t.str("telemetry_frame: status=").str(engine_monitor::to_string(r.status));
  kv(t, "work", r.work_after - r.work_before);
  kv(t, "accepted", r.accepted_after - r.accepted_before).nl();
  check(t, c, r.status == engine_monitor::FrameStatus::kAccepted && r.accepted_after - r.accepted_before == 1U,
        "ENG_FAST accepted in sequence");
  check(t, c, uavw::telemetry_monitor().counters(engine_monitor::TelemetryMessage::kNativeEngFast).lost == 0U,
        "no counter gap");
}

// The adversarial workloads (app_workload.hpp): the application in the
// crowded world, one route-check step on the costliest route.
void section_worst(Text& t, Checks& c) noexcept {
  check(t, c, uavw_crowded_prepare() == 0, "crowded world: the application reached its 2nd planner slice");
  measure(t, "firmware_step_plan_crowded", [] { uavw_firmware_step_plan_crowded(); });
  check(t, c, uavw_crowded_stage_finish() == 0, "crowded world: staged at the step that finishes the plan");
  const uavw::StepRecord& p = uavw::crowded_plan_step();
  put_step(t, "crowded_plan_step:", p);
  check(t, c, p.planning_before && p.planning_after && p.after.plan_steps - p.before.plan_steps == 1U,
        "crowded world: one full planner slice");
  measure(t, "firmware_step_finish_crowded", [] { uavw_firmware_step_finish_crowded(); });
  uavw_app_finish();
  const uavw::StepRecord& f = uavw::crowded_finish_step();
  put_step(t, "crowded_finish_step:", f);
  t.str("crowded_finish_step:");
  kv(t, "check_evals", f.after.check_evals - f.before.check_evals);
  kv(t, "routes_activated", f.after.routes_activated - f.before.routes_activated);
  kv(t, "route_transfers", f.after.route_transfers - f.before.route_transfers).nl();
  check(t, c, f.planning_before && !f.planning_after && f.route_valid_after &&
                  f.after.routes_activated - f.before.routes_activated == 1U,
        "crowded world: the plan finished, was checked and activated in one step");
  check(t, c, f.after.check_evals - f.before.check_evals <= uavw::crowded_config().check_evals_per_step + 5U,
        "crowded world: the route check stayed within one step's budget");

  check(t, c, uavw_check_step_prepare() == 0, "adversarial route check staged");
  measure(t, "check_step_worst", [] { uavw_check_step_worst(); });
  (void)uavw_check_step_finish();
  const uavw::CheckStepRecord& k = uavw::check_step();
  t.str("check_step:");
  kv(t, "waypoints", static_cast<std::uint64_t>(k.waypoints));
  kv(t, "step", k.step_index);
  kv(t, "work", k.work_after - k.work_before);
  kv(t, "budget", k.budget);
  kv(t, "total_work", k.total_work);
  kb(t, "ok", k.verdict_ok);
  kv(t, "violations", static_cast<std::uint64_t>(k.violations)).nl();
  check(t, c, !k.done_after && k.work_after - k.work_before >= k.budget &&
                  k.work_after - k.work_before <= k.budget + 5U,
        "adversarial check: one full step of the default budget");
}

// Engine out (issue 11): one glide plan alone, then the application step
// that confirms the failure, plans the glide and activates the emergency route.
void section_engine_out(Text& t, Checks& c) noexcept {
  check(t, c, uavw_glide_prepare() == 0, "glide plan staged (seed world, its landing sites, the UAV1 glide model)");
  measure(t, "glide_plan", [] { uavw_glide_plan(); });
  const glide::GlidePlan& g = uavw::glide_plan_result();
  t.str("glide_plan: status=").str(glide::to_string(g.status));
  kv(t, "terrain_evals", static_cast<std::uint64_t>(g.terrain_evals));
  kv(t, "candidates", static_cast<std::uint64_t>(g.candidates));
  kv(t, "checked", static_cast<std::uint64_t>(g.candidates_checked));
  kv(t, "waypoints", static_cast<std::uint64_t>(g.route.count)).nl();
  check(t, c, g.status == glide::GlideStatus::kSiteRoute && g.terrain_evals <= glide::kMaxTerrainEvalsPerPlan,
        "glide plan: a site route within the terrain-evaluation bound");

  check(t, c, uavw_hold_prepare() == 0, "escape hold: the seed world's hold grid built");
  measure(t, "hold_search", [] { uavw_hold_search(); });
  const firmware::HoldSearch& h = uavw::hold_search_result();
  t.str("hold_search: status=").str(firmware::to_string(h.status));
  kv(t, "cells_read", static_cast<std::uint64_t>(h.cells_read)).nl();
  check(t, c, h.status == firmware::HoldStatus::kNoClearHold && h.cells_read > 0U,
        "hold search: every candidate read and refused");

  check(t, c, uavw_engine_out_prepare() == 0, "engine out: the failure staged at the step that confirms it");
  measure(t, "firmware_step_engine_out", [] { uavw_firmware_step_engine_out(); });
  uavw_engine_out_finish();
  const uavw::StepRecord& s = uavw::engine_out_step();
  put_step(t, "engine_out_step:", s);
  const firmware::AppCounters& b = s.before;
  const firmware::AppCounters& a = s.after;
  const firmware::App& app = uavw::app();
  t.str("engine_out_step: status=").str(glide::to_string(app.engine_out().last_plan().status));
  kv(t, "detections", a.engine_out_detections - b.engine_out_detections);
  kv(t, "glide_plans", a.glide_plans - b.glide_plans);
  kv(t, "terrain_evals", a.glide_terrain_evals - b.glide_terrain_evals);
  kv(t, "waypoints", static_cast<std::uint64_t>(app.active_route().route.count));
  kb(t, "emergency", app.active_route().emergency).nl();
  check(t, c, s.done && s.result == firmware::StepResult::kOk, "engine out: step ran");
  check(t, c, a.engine_out_detections - b.engine_out_detections == 1U && a.glide_plans - b.glide_plans == 1U,
        "engine out: confirmed and the glide planned in the same step");
  check(t, c, app.active_route().valid && app.active_route().emergency,
        "engine out: the glide route is the route in force, marked emergency");
}

}  // namespace

int run_app_harness(Sink& sink) noexcept {
  Text t(sink);
  Checks c;
  section_steps(t, c);
  section_telemetry(t, c);
  section_worst(t, c);
  section_engine_out(t, c);
  return finish(t, c);
}

}  // namespace uavmcu
