// The route session: planning in time slices, checking, the outcome of a
// failed plan, swapping routes in.
#include "firmware/route_session.hpp"

#include <cmath>

#include "planner/det_math.hpp"

namespace firmware {

namespace {

// The buffer r (not in force) takes `route` under the id `id`, activated at
// `now_ns`, with the record of a route no plan made (a glide or a hold); a
// planned route then sets what its plan gives. Not yet valid.
void stage(ActiveRoute& r, const AppRoute& route, std::uint8_t id, std::uint64_t now_ns) noexcept {
  r.route = route;
  r.cost_m = route.cost_m;
  r.route_id = id;
  r.planned_limits = planner::Limits{};
  r.planned_mode = LimitsMode::kLive;
  r.limits_epoch = 0;
  r.reasons = 0;
  r.bus_reason = hal::native::ReplanReason::kStartOfFlight;
  r.has_start_heading = false;
  r.start_heading_rad = 0.0;
  r.goal_m = planner::Vec3{};
  r.activated_ns = now_ns;
  r.plan_time_s = 0.0;
  r.plan_status = planner::PlanStatus::kOk;
  r.refined = false;
  r.plan_ops = 0;
  r.emergency = false;
  r.hold = false;
  r.valid = false;
}

// Distance from p to the segment a-b (3-D).
double segment_distance(const planner::Vec3& p, const planner::Vec3& a, const planner::Vec3& b) noexcept {
  const planner::Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  double t = l2 > 0.0 ? (p - a).dot(ab) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (p - (a + ab * t)).norm();
}

// Lowest set bit's index (reason masks are small and non-zero here).
std::size_t first_bit(std::uint16_t mask) noexcept {
  for (std::size_t i = 0; i < 16U; ++i) {
    if ((mask & (1U << i)) != 0U) {
      return i;
    }
  }
  return 16U;
}

}  // namespace

planner::PlanStatus RouteSession::init_planner(const AppConfig& cfg) noexcept {
  return planner_.reset(cfg.world, cfg.planner);
}

void RouteSession::reset(const AppConfig& cfg, RouteSender& sender, AppCounters& counters, Logger& log) noexcept {
  cfg_ = &cfg;
  sender_ = &sender;
  counters_ = &counters;
  log_ = &log;
  planning_ = false;
  no_solution_ = false;
  plan_reasons_ = 0;
  plan_limits_ = planner::Limits{};
  plan_mode_ = LimitsMode::kLive;
  plan_epoch_ = 0;
  plan_query_ = planner::Query{};
  stage_ = PlanStage::kDirect;
  transition_ = ClimbTransition{};
  direct_query_ = planner::Query{};
  transition_route_.count = 0;
  plan_begin_ns_ = 0;
  check_ = CheckKind::kNone;
  check_budget_ = 0;
  position_m_ = planner::Vec3{};
  check_from_segment_ = 0;
  check_flown_ = false;
  leg_ = 0;
  failed_why_ = "";
  turn_radius_m_ = 600.0;
  hold_bounds_.build(cfg.world);
  routes_[0].valid = false;
  routes_[1].valid = false;
  active_ = 0;
  next_route_id_ = 0;
}

void RouteSession::begin(std::uint16_t reasons, const PlanInputs& in, std::uint64_t now_ns) noexcept {
  const AppConfig& cfg = *cfg_;
  check_ = CheckKind::kNone;  // a violation check in progress is moot now
  ++counters_->replans_started;
  for (std::size_t i = 0; i < replan_reason::kCount; ++i) {
    if ((reasons & (1U << i)) != 0U) {
      ++counters_->replan_reasons[i];
    }
  }
  plan_limits_ = with_planning_margin(in.limits, cfg.planning_margin);
  plan_mode_ = in.mode;
  plan_epoch_ = in.epoch;
  plan_reasons_ = reasons;
  plan_begin_ns_ = now_ns;
  turn_radius_m_ = in.turn_radius_m;

  plan_query_ = planner::Query{};
  planner::Vec3 start = in.position_m;
  const double floor_m = clearance_floor_m(start);
  if (start.z() < floor_m) {
    start.z() = floor_m + cfg.start_lift_m;
    ++counters_->start_lifts;
  }
  plan_query_.start_m = start;
  plan_query_.goal_m = in.goal_m;
  plan_query_.has_start_heading = true;
  plan_query_.start_heading_rad = in.heading_ccw_rad;
  direct_query_ = plan_query_;
  stage_ = PlanStage::kDirect;
  transition_ = in.transition;
  (void)planner_.begin(plan_query_, plan_limits_);  // a final status shows up in the first step()
  planning_ = true;
  if (log_->begin(LogLevel::kInfo, LogEvent::kPlan, now_ns)) {
    log_->text()
        .str("replan (")
        .str(replan_reason_name(first_bit(reasons)))
        .str(reasons == (1U << first_bit(reasons)) ? "" : "+")
        .str(") from [")
        .fixed(start.x(), 0)
        .str(", ")
        .fixed(start.y(), 0)
        .str(", ")
        .fixed(start.z(), 0)
        .str("] to [")
        .fixed(in.goal_m.x(), 0)
        .str(", ")
        .fixed(in.goal_m.y(), 0)
        .str(", ")
        .fixed(in.goal_m.z(), 0)
        .str("], epoch ")
        .u64(in.epoch);
    log_->commit();
  }
}

void RouteSession::abort(std::uint64_t now_ns) noexcept {
  planning_ = false;
  ++counters_->replans_aborted;
  if (log_->begin(LogLevel::kInfo, LogEvent::kPlan, now_ns)) {
    log_->text().str("plan aborted: new goal");
    log_->commit();
  }
}

void RouteSession::activate_emergency(const AppRoute& route, std::uint8_t epoch, std::uint64_t now_ns) noexcept {
  planning_ = false;
  check_ = CheckKind::kNone;
  ActiveRoute& r = standby();
  stage(r, route, next_route_id_, now_ns);
  r.limits_epoch = epoch;
  r.bus_reason = hal::native::ReplanReason::kEngineOut;
  r.goal_m = route.count > 0U ? route.points[route.count - 1U] : planner::Vec3{};
  r.emergency = true;
  r.valid = route.count >= 2U;
  if (!swap_in(now_ns)) {
    return;
  }
}

bool RouteSession::swap_in(std::uint64_t now_ns) noexcept {
  const std::size_t prev = active_;
  active_ = 1U - active_;  // the swap: one index flip once the standby copy is complete
  ActiveRoute& r = routes_[active_];
  if (!r.valid || !sender_->load(r)) {
    keep_previous(r, prev);
    return false;
  }
  activated(now_ns);
  return true;
}

void RouteSession::keep_previous(ActiveRoute& r, std::size_t prev) noexcept {
  ++counters_->route_encode_failures;
  r.valid = false;
  active_ = prev;
  (void)sender_->load(routes_[active_]);
}

void RouteSession::activated(std::uint64_t now_ns) noexcept {
  leg_ = 0;
  sender_->on_new_route();
  next_route_id_ = static_cast<std::uint8_t>(next_route_id_ >= 254U ? 0U : next_route_id_ + 1U);
  no_solution_ = false;
  ++counters_->routes_activated;
  sender_->start(now_ns);
}

void RouteSession::new_step(const planner::Vec3& position_m) noexcept {
  position_m_ = position_m;
  check_budget_ = cfg_->check_evals_per_step;
  // The leg being flown: it only advances, when the aircraft has passed the
  // leg's end waypoint (horizontally, along the leg), the way an autopilot
  // sequences its legs. Unlike the nearest segment it cannot jump to another
  // lap of a route that climbs around over itself. O(1) amortised.
  const ActiveRoute& r = routes_[active_];
  if (!r.valid) {
    leg_ = 0;  // activated() starts every new route at its first leg
  }
  while (r.valid && leg_ + 2U < r.route.count) {
    const planner::Vec3& a = r.route.points[leg_];
    const planner::Vec3& b = r.route.points[leg_ + 1U];
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    if ((position_m.x() - a.x()) * dx + (position_m.y() - a.y()) * dy < dx * dx + dy * dy) {
      break;
    }
    ++leg_;
  }
}

void RouteSession::step(std::uint64_t now_ns) noexcept {
  if (planning_) {
    ++counters_->plan_steps;
    if (planner_.step(cfg_->plan_ops_per_step) == planner::StepStatus::kDone) {
      finish(now_ns);
    }
  }
  // A finished plan's route check, then possibly the kept check of a failed
  // one (plan_failed() only begins it): at most these two in one step,
  // within the one budget.
  for (int i = 0; i < 2 && (check_ == CheckKind::kNewRoute || check_ == CheckKind::kKept); ++i) {
    if (!run_check()) {
      return;
    }
    on_check_done(now_ns);
  }
}

double RouteSession::clearance_floor_m(const planner::Vec3& p) const noexcept {
  return cfg_->world.terrain_m(p.x(), p.y()) + cfg_->world.clearance_m() + cfg_->planner.clearance_margin_m;
}

bool RouteSession::below_route() const noexcept {
  const ActiveRoute& r = routes_[active_];
  if (!r.valid || r.emergency || r.hold || leg_ + 1U >= r.route.count) {
    return false;
  }
  const planner::Vec3& a = r.route.points[leg_];
  const planner::Vec3& b = r.route.points[leg_ + 1U];
  const double dx = b.x() - a.x();
  const double dy = b.y() - a.y();
  const double h2 = dx * dx + dy * dy;
  double t = h2 > 0.0 ? ((position_m_.x() - a.x()) * dx + (position_m_.y() - a.y()) * dy) / h2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return a.z() + (b.z() - a.z()) * t - position_m_.z() > cfg_->rejoin_below_m;
}

void RouteSession::make_flown(const planner::Limits& limits) noexcept {
  const AppRoute& route = routes_[active_].route;
  if (!below_route()) {
    return;
  }
  // The first waypoint after the leg's start at least l_min ahead of the
  // aircraft: a nearer one is passed, not flown to (the autopilot joins the
  // next leg).
  std::size_t next = leg_ + 1U;
  for (; next + 1U < route.count; ++next) {
    const double nx = route.points[next].x() - position_m_.x();
    const double ny = route.points[next].y() - position_m_.y();
    if (nx * nx + ny * ny >= limits.min_segment_m * limits.min_segment_m) {
      break;
    }
  }
  // From where a plan made now would start: below the clearance floor, the
  // lifted start (begin()), so that a start the aircraft is climbing to is
  // not a violation again on every check.
  planner::Vec3 from = position_m_;
  const double floor_m = clearance_floor_m(from);
  if (from.z() < floor_m) {
    from.z() = floor_m + cfg_->start_lift_m;
  }
  check_from_segment_ = leg_;
  scratch_route_.cost_m = 0.0;
  scratch_route_.points[0] = from;
  std::size_t out = 1;
  for (std::size_t i = next; i < route.count; ++i) {
    scratch_route_.points[out++] = route.points[i];
  }
  scratch_route_.count = out;
  check_flown_ = true;
  ++counters_->flown_checks;
}

double RouteSession::remaining_route_m(const planner::Vec3& position_m) const noexcept {
  const ActiveRoute& r = routes_[active_];
  if (!r.valid || r.route.count < 2U) {
    return 0.0;
  }
  const AppRoute& route = r.route;
  const std::size_t k = leg_ + 1U < route.count ? leg_ : route.count - 2U;
  const planner::Vec3 ab = route.points[k + 1] - route.points[k];
  const double l2 = ab.squaredNorm();
  double t = l2 > 0.0 ? (position_m - route.points[k]).dot(ab) / l2 : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  double left_m = std::sqrt(l2) * (1.0 - t);
  for (std::size_t i = k + 1; i + 1 < route.count; ++i) {
    left_m += (route.points[i + 1] - route.points[i]).norm();
  }
  return left_m;
}

bool RouteSession::remaining_fits() const noexcept {
  if (!check_flown_) {
    return check_result_.ok;
  }
  constexpr std::uint32_t kNotAtTheAircraft =
      planner::kViolationTurn | planner::kViolationStartTurn | planner::kViolationSegmentShort;
  return (check_result_.violations & ~kNotAtTheAircraft) == 0U;
}

bool RouteSession::run_check() noexcept {
  if (check_budget_ == 0U) {
    return false;
  }
  const std::uint64_t before = checker_.work();
  const bool done = checker_.step(check_budget_);
  const std::uint64_t used = checker_.work() - before;
  ++counters_->check_steps;
  counters_->check_evals += used;
  check_budget_ = used >= check_budget_ ? 0U : check_budget_ - used;
  return done;
}

void RouteSession::finish(std::uint64_t now_ns) noexcept {
  planning_ = false;
  const AppPlanner::ResultType& res = planner_.result();
  counters_->plan_ops += res.work.ops;
  const bool have_route = res.status == planner::PlanStatus::kOk ||
                          (res.status == planner::PlanStatus::kWorkBudgetExhausted && res.route.count >= 2U);
  if (stage_ == PlanStage::kTransition) {
    if (!have_route) {
      plan_direct_again(planner::to_string(res.status), now_ns);
      return;
    }
    if (res.route.count + 1U > AppRoute::kCapacity) {
      plan_direct_again("route capacity", now_ns);
      return;
    }
    // The route flown: the aircraft's own start, the lead-in, the planned route.
    transition_route_.points[0] = direct_query_.start_m;
    for (std::size_t i = 0; i < res.route.count; ++i) {
      transition_route_.points[i + 1U] = res.route.points[i];
    }
    transition_route_.count = res.route.count + 1U;
    transition_route_.cost_m = res.route.cost_m + (res.route.points[0] - direct_query_.start_m).norm();
  } else if (!have_route) {
    plan_failed(planner::to_string(res.status), now_ns);
    return;
  } else if (stage_ == PlanStage::kDirect && begin_transition(res.route, now_ns)) {
    return;
  }
  planner::CheckOptions opt{};
  opt.has_start_heading = direct_query_.has_start_heading;
  opt.start_heading_rad = direct_query_.start_heading_rad;
  opt.check_endpoints = true;
  opt.start_m = direct_query_.start_m;
  opt.goal_m = direct_query_.goal_m;
  // The planner's result stays unchanged until its next begin(), which only
  // follows this check. The transition's route is checked whole, lead-in
  // included, from the aircraft's start.
  check_ = CheckKind::kNewRoute;
  (void)checker_.begin(cfg_->world, stage_ == PlanStage::kTransition ? transition_route_ : res.route, plan_limits_,
                       opt, check_result_);
}

bool RouteSession::begin_transition(const AppRoute& direct, std::uint64_t now_ns) noexcept {
  const AppConfig& cfg = *cfg_;
  const ClimbTransition& t = transition_;
  if (t.status != TransitionStatus::kOk ||
      !(rise_above_envelope_m(direct, t.tan_lead_climb, t.length_m) > cfg.climb_transition.tolerance_m)) {
    return false;
  }
  // The lead-in's end: along the start heading, at the climb the aircraft
  // holds at its present speed.
  const planner::Vec3& p0 = direct_query_.start_m;
  const double h = direct_query_.start_heading_rad;
  const planner::Vec3 p1(p0.x() + t.length_m * planner::det::cos(h), p0.y() + t.length_m * planner::det::sin(h),
                         p0.z() + t.length_m * t.tan_lead_climb);
  const planner::Box& box = cfg.world.box();
  const double floor_m = clearance_floor_m(p1);
  if (!(p1.x() >= box.x_min_m && p1.x() <= box.x_max_m && p1.y() >= box.y_min_m && p1.y() <= box.y_max_m &&
        p1.z() >= box.z_min_m && p1.z() <= box.z_max_m && p1.z() >= floor_m)) {
    return false;  // the lead-in would end outside the box or too low: the direct route
  }
  ++counters_->climb_transitions;
  stage_ = PlanStage::kTransition;
  plan_query_ = direct_query_;
  plan_query_.start_m = p1;
  (void)planner_.begin(plan_query_, plan_limits_);
  planning_ = true;
  if (log_->begin(LogLevel::kInfo, LogEvent::kPlan, now_ns)) {
    log_->text()
        .str("climb transition: ")
        .fixed(t.speed_mps, 1)
        .str(" m/s to ")
        .fixed(t.climb_speed_mps, 1)
        .str(" m/s over a ")
        .fixed(t.length_m, 0)
        .str(" m lead-in; plan from [")
        .fixed(p1.x(), 0)
        .str(", ")
        .fixed(p1.y(), 0)
        .str(", ")
        .fixed(p1.z(), 0)
        .str("]");
    log_->commit();
  }
  return true;
}

void RouteSession::plan_direct_again(const char* why, std::uint64_t now_ns) noexcept {
  ++counters_->transition_fallbacks;
  stage_ = PlanStage::kDirectAgain;
  plan_query_ = direct_query_;
  (void)planner_.begin(plan_query_, plan_limits_);
  planning_ = true;
  if (log_->begin(LogLevel::kWarning, LogEvent::kPlan, now_ns)) {
    log_->text().str("climb transition failed (").str(why).str("): the direct route again");
    log_->commit();
  }
}

void RouteSession::on_check_done(std::uint64_t now_ns) noexcept {
  const CheckKind kind = check_;
  check_ = CheckKind::kNone;
  if (kind == CheckKind::kKept) {
    constexpr std::uint32_t kUnsafe = planner::kViolationClimb | planner::kViolationClearance |
                                      planner::kViolationClearanceUnproven | planner::kViolationNoFly |
                                      planner::kViolationOutsideBox;
    after_kept_check(remaining_fits(), (check_result_.violations & kUnsafe) != 0U, now_ns);
    return;
  }
  if (kind != CheckKind::kNewRoute) {
    return;
  }
  const AppPlanner::ResultType& res = planner_.result();
  if (!check_result_.ok && stage_ == PlanStage::kTransition) {
    plan_direct_again("route check", now_ns);
    return;
  }
  if (!check_result_.ok) {
    ++counters_->route_check_failures;
    if (log_->begin(LogLevel::kError, LogEvent::kRouteCheck, now_ns)) {
      log_->text()
          .str("planner route rejected by the route checker (violations 0x")
          .hex(check_result_.violations)
          .str(")");
      log_->commit();
    }
    plan_failed("route check", now_ns);
    return;
  }
  if (res.status == planner::PlanStatus::kWorkBudgetExhausted) {
    ++counters_->partial_routes;
  }
  activate(stage_ == PlanStage::kTransition ? transition_route_ : res.route, now_ns);
}

void RouteSession::plan_failed(const char* why, std::uint64_t now_ns) noexcept {
  // The route in force may still be good: same goal, and its remaining part
  // fits the limits the plan was for (e.g. a power loss whose climbs it
  // never needed). Then nothing is wrong with the flight: keep it, stay
  // NOMINAL, count it, and replan again on the next change as usual.
  failed_why_ = why;
  if (routes_[active_].valid && routes_[active_].goal_m == plan_query_.goal_m) {
    begin_remaining_check(CheckKind::kKept, plan_limits_);  // step() runs it, this step if the budget allows
    return;
  }
  // No route at all is as unsafe as one that cannot be flown: the autopilot
  // would hold blind. A route for another goal (or a hold) stays in force.
  after_kept_check(false, !routes_[active_].valid, now_ns);
}

void RouteSession::after_kept_check(bool fits, bool unsafe, std::uint64_t now_ns) noexcept {
  const char* why = failed_why_;
  if (fits) {
    ++counters_->routes_kept;
    no_solution_ = false;
    if (log_->begin(LogLevel::kWarning, LogEvent::kNoSolution, now_ns)) {
      log_->text()
          .str("no new route (")
          .str(why)
          .str("); route ")
          .u64(routes_[active_].route_id)
          .str(" from segment ")
          .u64(check_from_segment_)
          .str(" still fits the new limits: kept");
      log_->commit();
    }
    return;
  }
  // The planner's own attempts (finer and greedier lattices, the search in
  // the other direction) are the whole retry policy, the same as uav-plan's:
  // a failed plan is NO_SOLUTION, retried on the next change or by the timer.
  ++counters_->no_solution;
  no_solution_ = true;
  if (log_->begin(LogLevel::kWarning, LogEvent::kNoSolution, now_ns)) {
    log_->text().str("no route (").str(why).str(")");
    if (routes_[active_].valid) {
      log_->text().str(": holding route ").u64(routes_[active_].route_id);
    } else {
      log_->text().str(": no route to hold");
    }
    log_->text().str("; retry on the next change");
    log_->commit();
  }
  if (unsafe && !routes_[active_].hold) {
    enter_hold(now_ns);
  }
}

void RouteSession::enter_hold(std::uint64_t now_ns) noexcept {
  const AppConfig& cfg = *cfg_;
  // Climb to the highest point still needed: the goal, and what the route in
  // force had left to climb (its own height when the goal lies lower).
  double hold_z = position_m_.z() > plan_query_.goal_m.z() ? position_m_.z() : plan_query_.goal_m.z();
  const ActiveRoute& now_in_force = routes_[active_];
  if (now_in_force.valid) {
    for (std::size_t i = leg_ + 1U; i < now_in_force.route.count; ++i) {
      hold_z = now_in_force.route.points[i].z() > hold_z ? now_in_force.route.points[i].z() : hold_z;
    }
  }
  const HoldSearch h = find_hold(cfg.world, hold_bounds_, position_m_, direct_query_.start_heading_rad, hold_z, turn_radius_m_,
                                 cfg.planner.clearance_margin_m, cfg.hold);
  if (h.status != HoldStatus::kFound) {
    if (h.status != HoldStatus::kDisabled) {
      ++counters_->hold_search_failures;
      if (log_->begin(LogLevel::kError, LogEvent::kHold, now_ns)) {
        log_->text().str("no escape hold (").str(to_string(h.status)).str(")");
        log_->commit();
      }
    }
    return;
  }
  AppRoute hold{};
  hold.points[0] = position_m_;
  hold.points[1] = h.point_m;
  hold.count = 2;
  hold.cost_m = (h.point_m - position_m_).norm();
  ActiveRoute& r = standby();
  stage(r, hold, next_route_id_, now_ns);
  set_plan_record(r);
  r.bus_reason = hal::native::ReplanReason::kHold;
  r.goal_m = h.point_m;  // not the mission's goal: a failed plan never keeps the hold as "still fits"
  r.hold = true;
  r.valid = true;
  if (!swap_in(now_ns)) {
    return;  // inside the box that init() checked: cannot happen
  }
  no_solution_ = true;  // still no route to the goal: the retries go on
  ++counters_->holds_entered;
  if (log_->begin(LogLevel::kWarning, LogEvent::kHold, now_ns)) {
    log_->text()
        .str("escape hold: route ")
        .u64(r.route_id)
        .str(" to [")
        .fixed(h.point_m.x(), 0)
        .str(", ")
        .fixed(h.point_m.y(), 0)
        .str(", ")
        .fixed(h.point_m.z(), 0)
        .str("], footprint ")
        .fixed(h.footprint_radius_m, 0)
        .str(" m, candidate ")
        .u64(h.candidate);
    log_->commit();
  }
}

void RouteSession::set_plan_record(ActiveRoute& r) const noexcept {
  r.planned_limits = plan_limits_;
  r.planned_mode = plan_mode_;
  r.limits_epoch = plan_epoch_;
  r.reasons = plan_reasons_;
}

void RouteSession::activate(const AppRoute& route, std::uint64_t now_ns) noexcept {
  ActiveRoute& r = standby();
  stage(r, route, next_route_id_, now_ns);
  set_plan_record(r);
  r.bus_reason = to_bus_reason(plan_reasons_);
  r.has_start_heading = plan_query_.has_start_heading;
  r.start_heading_rad = plan_query_.start_heading_rad;
  r.goal_m = plan_query_.goal_m;
  r.plan_time_s = static_cast<double>(now_ns - plan_begin_ns_) * 1e-9;
  r.plan_status = planner_.result().status;
  r.refined = planner_.result().refined;
  r.plan_ops = planner_.result().work.ops;
  r.valid = true;
  if (!swap_in(now_ns)) {
    // Cannot happen for a route inside a box that init() checked against the
    // transfer's ranges; if it does, the previous route stays in force.
    plan_failed("route encoding", now_ns);
    return;
  }
  if (log_->begin(LogLevel::kInfo, LogEvent::kRoute, now_ns)) {
    log_->text()
        .str("route ")
        .u64(r.route_id)
        .str(": ")
        .u64(r.route.count)
        .str(" wp, ")
        .fixed(r.cost_m, 1)
        .str(" m, ")
        .u64(r.plan_ops)
        .str(" ops, ")
        .str(planner::to_string(r.plan_status))
        .str(", epoch ")
        .u64(r.limits_epoch);
    log_->commit();
  }
}

void RouteSession::begin_remaining_check(CheckKind kind, const planner::Limits& limits) noexcept {
  check_from_segment_ = 0;
  const AppRoute& route = routes_[active_].route;
  // The remaining part: from the segment the aircraft is nearest to.
  std::size_t k = 0;
  if (route.count >= 2U) {
    double best = segment_distance(position_m_, route.points[0], route.points[1]);
    for (std::size_t i = 1; i + 1 < route.count; ++i) {
      const double d = segment_distance(position_m_, route.points[i], route.points[i + 1]);
      if (d < best) {
        best = d;
        k = i;
      }
    }
  }
  check_from_segment_ = k;
  scratch_route_.count = route.count - k;
  scratch_route_.cost_m = 0.0;
  for (std::size_t i = 0; i < scratch_route_.count; ++i) {
    scratch_route_.points[i] = route.points[k + i];
  }
  check_flown_ = false;
  if (!routes_[active_].emergency && route.count >= 2U) {
    make_flown(limits);
  }
  check_ = kind;
  (void)checker_.begin(cfg_->world, scratch_route_, limits, planner::CheckOptions{}, check_result_);
  if (route.count < 2U) {
    // Nothing left to fly: nothing to break (the checker decided "too few
    // points" at begin; run_check() finds it done).
    check_result_.ok = true;
    check_result_.violations = planner::kViolationNone;
  }
}

bool RouteSession::start_violation_check(const planner::Limits& limits, std::uint64_t now_ns) noexcept {
  if (planning() || !routes_[active_].valid) {
    return false;
  }
  ++counters_->violation_checks;
  begin_remaining_check(CheckKind::kRemaining, limits);
  return service_violation_check(now_ns);
}

bool RouteSession::service_violation_check(std::uint64_t now_ns) noexcept {
  if (check_ != CheckKind::kRemaining || !run_check()) {
    return false;
  }
  check_ = CheckKind::kNone;
  if (remaining_fits()) {
    return false;
  }
  ++counters_->violations_found;
  if (log_->begin(LogLevel::kWarning, LogEvent::kRouteCheck, now_ns)) {
    log_->text()
        .str("route ")
        .u64(routes_[active_].route_id)
        .str(" from segment ")
        .u64(check_from_segment_)
        .str(check_flown_ ? " flown from the aircraft" : "")
        .str(" breaks the current limits (")
        .str(planner::violation_name(check_result_.violations & (~check_result_.violations + 1U)))
        .str(")");
    log_->commit();
  }
  return true;
}

}  // namespace firmware
