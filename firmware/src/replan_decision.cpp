// The replan decision.
#include "firmware/replan_decision.hpp"

namespace firmware {

void ReplanDecision::reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept {
  cfg_ = &cfg;
  counters_ = &counters;
  log_ = &log;
  pending_events_ = 0;
  near_goal_ = false;
  attempted_ = false;
  ref_limits_ = planner::Limits{};
  ref_mode_ = LimitsMode::kLive;
  last_attempt_ns_ = 0;
  last_violation_check_ns_ = 0;
  violation_checked_ = false;
  routes_seen_ = 0;
}

std::uint16_t ReplanDecision::decide(const DecisionInputs& in, RouteSession& session, std::uint64_t now_ns) noexcept {
  namespace r = replan_reason;
  const AppConfig& cfg = *cfg_;
  // A violation check that ran over several steps may finish now.
  const bool late_violation = session.service_violation_check(now_ns);
  if (counters_->routes_activated != routes_seen_) {
    routes_seen_ = counters_->routes_activated;
    violation_checked_ = false;  // a new route is checked at the first chance
  }
  if (session.planning()) {
    if ((pending_events_ & r::kNewGoal) == 0U) {
      return 0;  // other triggers are evaluated again once this plan is done
    }
    session.abort(now_ns);  // the plan is for a goal that no longer holds
  }
  if (!in.nav_ok || !in.has_goal || !in.limits_usable || !in.tx_usable) {
    return 0;  // latched events wait for nav, goal, usable limits and a bus to send the route on
  }
  const planner::Limits& limits = *in.limits;
  const bool settled = now_ns - in.inputs_since_ns >= cfg.inputs_settle_ns;
  // Within one minimum segment of the goal no route can start here: the
  // flight is over unless someone asks (new goal, REPLAN_NOW). Near the goal
  // but with more than that still to fly on the route in force (a route that
  // climbs around the goal to its height) is not the end of the flight.
  const bool at_goal = (in.position_m - in.goal_m).norm() < limits.min_segment_m &&
                       (!session.active().valid || session.active().emergency ||
                        session.remaining_route_m(in.position_m) < limits.min_segment_m);
  if (at_goal != near_goal_) {
    near_goal_ = at_goal;
    if (at_goal && log_->begin(LogLevel::kInfo, LogEvent::kGoal, now_ns)) {
      log_->text().str("within l_min of the goal: no further replans unless a new goal or REPLAN_NOW");
      log_->commit();
    }
  }
  std::uint16_t reasons = pending_events_;
  // The empty branches are the point: each names a state in which only the
  // latched events count.
  if (at_goal) {  // NOLINT(bugprone-branch-clone)
    // events only
  } else if (!settled) {
    // Limits from inputs that are still coming and going: events only.
  } else if (!attempted_) {
    reasons |= r::kStartOfFlight;
  } else if (in.mode != ref_mode_) {
    // Live and fallback limits are not comparable: only the mode change
    // itself counts until a plan under the new mode exists.
    reasons |= in.mode == LimitsMode::kFallback ? r::kFallbackEntered : r::kFallbackLeft;
  } else {
    const planner::Box& box = cfg.world.box();
    if (limits_differ(limits, ref_limits_, cfg.hysteresis, box.z_min_m, box.z_max_m)) {
      reasons |= r::kLimitsChanged;
    }
    // After a failed attempt the violation is known: retry on a change only.
    // Below the route the check runs every step (each within the step's
    // check budget): its verdict then falls on the same nav sample in every
    // run of the same inputs, so a replay replans where the flight did.
    const bool below = session.below_route();
    if (!session.no_solution() && session.active().valid && reasons == 0U &&
        (late_violation || route_violates_now(session, *in.limits, below, now_ns))) {
      reasons |= r::kRouteViolates;
    }
  }
  if (!at_goal && attempted_ && session.no_solution() && cfg.no_solution_retry_ns > 0U &&
      now_ns - last_attempt_ns_ >= cfg.no_solution_retry_ns) {
    reasons |= r::kRetry;
  }
  if (reasons != 0U) {
    pending_events_ = 0;
    attempted_ = true;
    last_attempt_ns_ = now_ns;
    // The attempt is the new reference whatever its outcome, so that a failed
    // plan is retried on the next change, not every cycle.
    ref_limits_ = limits;
    ref_mode_ = in.mode;
  }
  return reasons;
}

bool ReplanDecision::route_violates_now(RouteSession& session, const planner::Limits& limits, bool now_check,
                                        std::uint64_t now_ns) noexcept {
  if (session.violation_check_running()) {
    return false;  // its verdict comes from service_violation_check() in a later step
  }
  if (!now_check && violation_checked_ && now_ns - last_violation_check_ns_ < cfg_->violation_check_period_ns) {
    return false;
  }
  violation_checked_ = true;
  last_violation_check_ns_ = now_ns;
  return session.start_violation_check(limits, now_ns);
}

}  // namespace firmware
