#include "harness.hpp"

#include <cstdint>

#include "detmath/detmath.hpp"
#include "planner/route_checker.hpp"
#include "report.hpp"
#include "workload.hpp"

namespace uavmcu {
namespace {

using detmath::kRadToDeg;

// The route checker's report (~1.6 KB): one static scratch, not on the stack.
planner::RouteCheck<planner::kDefaultMaxWaypoints> g_check;

[[nodiscard]] double abs_diff(double a, double b) noexcept { return a > b ? a - b : b - a; }

using report::Checks;
using report::check;
using report::finish;
using report::kv;
using report::measure;
using report::put_frame;

// ---- perf_model ----------------------------------------------------------
void put_limits(Text& t, const char* label, const perf_model::FlightLimits& l) noexcept {
  t.str(label).str(" status=").str(perf_model::to_string(l.status));
  kv(t, "theta_max_rad", l.theta_max_rad);
  kv(t, "beta_max_rad", l.beta_max_rad);
  kv(t, "r_min_m", l.r_min_m);
  kv(t, "min_segment_m", l.min_segment_m).nl();
  t.str(label);
  kv(t, "range_m", l.range_m);
  kv(t, "endurance_s", l.endurance_s);
  kv(t, "climb_rate_max_mps", l.climb_rate_max_mps);
  kv(t, "n_z_max", l.n_z_max);
  kv(t, "available_power_w", l.available_power_w);
  kv(t, "v_max_mps", l.v_max_mps).nl();
  for (std::size_t b = 0; b < l.band_count && b < l.bands.size(); ++b) {
    const perf_model::BandLimits& bl = l.bands[b];
    t.str(label).str(" band ").u64(b);
    kv(t, "alt_m", bl.altitude_m);
    kv(t, "theta_rad", bl.theta_max_rad);
    kv(t, "beta_rad", bl.beta_max_rad);
    kv(t, "r_min_m", bl.r_min_m);
    kv(t, "climb_mps", bl.climb_rate_max_mps).nl();
  }
  t.str(label);
  kv(t, "bands", static_cast<std::uint64_t>(l.band_count));
  kv(t, "point_evaluations", static_cast<std::uint64_t>(l.work.point_evaluations));
  kv(t, "root_iterations", static_cast<std::uint64_t>(l.work.root_iterations)).nl();
}

void section_limits(Text& t, Checks& c) noexcept {
  measure(t, "compute_limits", [] { uavw_compute_limits(); });
  const perf_model::FlightLimits& l = uavw::limits();
  put_limits(t, "limits:", l);
  check(t, c, l.status == perf_model::LimitsStatus::kOk, "compute_limits status kOk at the design point");
  // The seed's Table 2 for UAV1, to its printed precision.
  check(t, c, abs_diff(l.theta_max_rad * kRadToDeg, 26.87) <= 0.005, "theta_max = 26.87 deg (Table 2)");
  check(t, c, abs_diff(l.beta_max_rad * kRadToDeg, 47.34) <= 0.005, "beta_max = 47.34 deg (Table 2)");
  check(t, c, abs_diff(l.range_m, 285000.0) <= 500.0, "range = 285 km (Table 2)");
  check(t, c, l.min_segment_m == 1200.0, "l_min = 1200 m (Table 2)");
}

// ---- native protocol -----------------------------------------------------
void section_frames(Text& t, Checks& c) noexcept {
  measure(t, "encode_frame", [] { uavw_encode_frame(); });
  const uavw::FrameResults& f = uavw::frames();
  put_frame(t, "frame: PLN_LIMITS_A", f.limits_frame);
  check(t, c, f.encode_status == hal::native::EncodeStatus::kOk, "PLN_LIMITS_A encodes without saturation");
  // Round trip of the encoded limits (not measured): within half a step.
  const hal::native::Codec codec;
  hal::native::PlnLimitsA back{};
  hal::native::DecodeInfo info{};
  const hal::native::DecodeStatus ds = codec.decode(f.limits_frame, back, info);
  t.str("frame: PLN_LIMITS_A decoded status=").str(hal::native::to_string(ds));
  kv(t, "theta_max_deg", back.theta_max_deg);
  kv(t, "beta_max_deg", back.beta_max_deg);
  kv(t, "l_min_m", back.l_min_m);
  kv(t, "counter", static_cast<std::uint64_t>(info.counter)).nl();
  check(t, c, ds == hal::native::DecodeStatus::kOk && info.counter == 3U, "PLN_LIMITS_A decodes, counter 3");
  check(t, c, abs_diff(back.theta_max_deg, f.limits_in.theta_max_deg) <= 0.005 &&
                  abs_diff(back.beta_max_deg, f.limits_in.beta_max_deg) <= 0.005 &&
                  back.l_min_m == f.limits_in.l_min_m && back.limits_valid && back.limits_epoch == 1U,
        "PLN_LIMITS_A round trip within half a quantisation step");

  measure(t, "decode_frame", [] { uavw_decode_frame(); });
  put_frame(t, "frame: ENG_FAST", f.eng_fast_frame);
  const hal::native::EngFast& in = uavw::eng_fast_input();
  const hal::native::EngFast& e = f.eng_fast;
  t.str("frame: ENG_FAST decoded status=").str(hal::native::to_string(f.decode_status));
  kv(t, "rpm", e.engine_speed_rpm);
  kv(t, "power_w", e.shaft_power_w);
  kv(t, "throttle_pct", e.throttle_pct);
  kv(t, "state", static_cast<std::uint64_t>(e.engine_state));
  kv(t, "overheat", static_cast<std::uint64_t>(e.overheat ? 1U : 0U));
  kv(t, "counter", static_cast<std::uint64_t>(f.decode_info.counter)).nl();
  check(t, c, f.decode_status == hal::native::DecodeStatus::kOk && f.decode_info.counter == 5U,
        "ENG_FAST decodes, counter 5");
  // The inputs lie on the quantisation grid: exact round trip.
  check(t, c, e.engine_speed_rpm == in.engine_speed_rpm && e.shaft_power_w == in.shaft_power_w &&
                  abs_diff(e.throttle_pct, in.throttle_pct) <= 0.2 && e.engine_state == in.engine_state &&
                  e.power_source == in.power_source && e.overheat == in.overheat && !e.misfire,
        "ENG_FAST round trip");
}

// ---- planner ---------------------------------------------------------------
void put_work(Text& t, const char* label, const planner::WorkCounters& w) noexcept {
  t.str(label).str(" work");
  kv(t, "attempts", w.attempts);
  kv(t, "improvements", w.improvements);
  kv(t, "labels_pushed", w.labels_pushed);
  kv(t, "labels_improved", w.labels_improved);
  kv(t, "labels_expanded", w.labels_expanded);
  kv(t, "labels_blocked", w.labels_blocked);
  kv(t, "labels_evicted", w.labels_evicted);
  kv(t, "labels_pruned", w.labels_pruned);
  kv(t, "labels_collected", w.labels_collected);
  kv(t, "goal_links_tried", w.goal_links_tried);
  kv(t, "goal_links_found", w.goal_links_found).nl();
  t.str(label).str(" work");
  kv(t, "segments_certified", w.segments_certified);
  kv(t, "segments_bounded", w.segments_bounded);
  kv(t, "terrain_evals", w.terrain_evals);
  kv(t, "bound_evals", w.bound_evals);
  kv(t, "refine_candidates", w.refine_candidates);
  kv(t, "refine_certified", w.refine_certified);
  kv(t, "refine_accepted", w.refine_accepted);
  kv(t, "refine_removed", w.refine_removed);
  kv(t, "ops", w.ops).nl();
}

void put_route(Text& t, Checks& c, const char* label, const planner::DefaultPlanner::ResultType& r,
               const planner::Limits& limits, const planner::DefaultWorld& world = uavw::seed_world(),
               const planner::Query& q = uavw::seed_query()) noexcept {
  t.str(label).str(" status=").str(planner::to_string(r.status));
  kv(t, "waypoints", static_cast<std::uint64_t>(r.route.count));
  kv(t, "refined", static_cast<std::uint64_t>(r.refined ? 1U : 0U));
  kv(t, "cost_m", r.route.cost_m).nl();
  for (std::size_t i = 0; i < r.route.count && i < r.route.points.size(); ++i) {
    const planner::Vec3& p = r.route.points[i];
    t.str(label).str(" wp ").u64(i);
    kv(t, "x_m", p.x());
    kv(t, "y_m", p.y());
    kv(t, "z_m", p.z()).nl();
  }
  put_work(t, label, r.work);

  // The planner's independent checker (libm geometry, sampled clearance):
  // only its verdict is printed, its libm-based angles may differ in the
  // last bit between glibc and newlib.
  planner::CheckOptions opt;
  opt.check_endpoints = true;
  opt.start_m = q.start_m;
  opt.goal_m = q.goal_m;
  const bool ok =
      r.status == planner::PlanStatus::kOk && planner::check_route(world, r.route, limits, opt, g_check);
  t.str(label).str(" check");
  kv(t, "ok", static_cast<std::uint64_t>(ok ? 1U : 0U));
  kv(t, "violations", static_cast<std::uint64_t>(g_check.violations)).nl();
  check(t, c, r.status == planner::PlanStatus::kOk, "plan status kOk");
  check(t, c, ok, "route passes the independent route checker (every limit, clearance, endpoints)");
  const double straight = (q.goal_m - q.start_m).norm();
  check(t, c, r.route.count >= 2 && r.route.points[0] == q.start_m && r.route.points[r.route.count - 1] == q.goal_m,
        "route runs from the start to the goal exactly");
  check(t, c, r.route.cost_m >= straight && r.route.cost_m <= limits.range_m,
        "cost between the straight-line distance and the range");
}

void section_plan(Text& t, Checks& c) noexcept {
  measure(t, "plan_full", [] { uavw_plan_full(); });
  const planner::DefaultPlanner::ResultType& r = uavw::plan_result();
  put_route(t, c, "plan:", r, uavw::table2_limits());
  check(t, c,
        r.last_search == planner::SearchOutcome::kFound && r.work.attempts == 1U + r.work.improvements &&
            r.work.labels_expanded > 0U && r.work.goal_links_found > 0U,
        "the first search reached the goal (then the improvement rounds)");

  const planner::Limits& l2 = uavw::replan_limits();
  put_limits(t, "degraded:", uavw::degraded_engine_limits());
  t.str("replan: limits");
  kv(t, "theta_max_rad", l2.theta_max_rad);
  kv(t, "beta_max_rad", l2.beta_max_rad).nl();
  check(t, c, l2.theta_max_rad < uavw::table2_limits().theta_max_rad &&
                  l2.beta_max_rad < uavw::table2_limits().beta_max_rad,
        "the degraded engine gives tighter climb and turn limits");
  // Whether the route planned for Table 2 still holds under the new limits
  // (independent checker). Reported, not required: it depends on the route
  // the planner found, and the replan runs the search either way.
  {
    planner::CheckOptions opt;
    const bool old_ok = planner::check_route(uavw::seed_world(), r.route, l2, opt, g_check);
    t.str("replan: old route under the new limits");
    kv(t, "ok", static_cast<std::uint64_t>(old_ok ? 1U : 0U));
    kv(t, "violations", static_cast<std::uint64_t>(g_check.violations)).nl();
  }
  measure(t, "replan_limits", [] { uavw_replan_limits(); });
  const planner::DefaultPlanner::ResultType& rr = uavw::replan_result();
  put_route(t, c, "replan:", rr, l2);
  check(t, c, rr.work.attempts >= 1U && rr.work.labels_expanded > 0U, "the replan searched afresh under the new limits");

  // The family's most expensive plan (the worst case budgeted); the seed
  // scenario's planner is reset onto its world first, inside the measurement.
  measure(t, "plan_family_worst", [] { uavw_plan_family_worst(); });
  const planner::DefaultPlanner::ResultType& fw = uavw::family_worst_result();
  put_route(t, c, "family_worst:", fw, uavw::family_worst_limits(), uavw::family_worst_world(),
            uavw::family_worst_query());
  check(t, c, fw.status == planner::PlanStatus::kOk, "the family's worst case plans a route");
}

}  // namespace

int run_harness(Sink& sink) noexcept {
  Text t(sink);
  Checks c;
  check(t, c, uavw_prepare() == 0, "workload inputs valid");
  section_limits(t, c);
  section_frames(t, c);
  section_plan(t, c);
  return finish(t, c);
}

}  // namespace uavmcu
