#pragma once
// The replan decision, one unit of the onboard application: whether this
// step starts a plan, and why (replan_reason bits). The references are the
// limits and the mode of the last plan attempt (so a failed plan is retried
// on the next change, not every cycle); events (a new goal, REPLAN_NOW) are
// latched until a plan can start; limits-based reasons wait for settled
// inputs; the remaining route is checked against the current limits every
// violation_check_period_ns; a plan in progress is aborted by a new goal.
//
//   decision.reset(cfg, counters, log);
//   decision.latch(replan_reason::kOperatorRequest);   // events, any time
//   const std::uint16_t reasons = decision.decide(inputs, session, now_ns);
//   if (reasons != 0U) session.begin(reasons, ...);
// Cost: O(bands) for the hysteresis, plus (at most every 500 ms) the start
// of a route check through the session, which runs it in bounded slices
// (its verdict may come some steps later). No heap.
#include <cstdint>

#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "firmware/route_session.hpp"
#include "planner/limits.hpp"
#include "planner/vec3.hpp"

namespace firmware {

struct DecisionInputs {
  bool nav_ok = false;
  bool has_goal = false;
  bool limits_usable = false;
  bool tx_usable = false;
  planner::Vec3 position_m{};
  planner::Vec3 goal_m{};
  const planner::Limits* limits = nullptr;  // this cycle's planner limits (non-null)
  LimitsMode mode = LimitsMode::kLive;
  std::uint64_t inputs_since_ns = 0;  // LimitsTracker::inputs_since_ns()
};

class ReplanDecision {
 public:
  void reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept;
  void latch(std::uint16_t event_reasons) noexcept { pending_events_ |= event_reasons; }
  // The reasons to begin a plan now (0: none). A non-zero answer makes this
  // step's limits and mode the new references.
  [[nodiscard]] std::uint16_t decide(const DecisionInputs& in, RouteSession& session, std::uint64_t now_ns) noexcept;

  [[nodiscard]] bool near_goal() const noexcept { return near_goal_; }

 private:
  // `now_check`: start a check now, whatever the period (the aircraft is
  // below the route: RouteSession::below_route()).
  [[nodiscard]] bool route_violates_now(RouteSession& session, const planner::Limits& limits, bool now_check,
                                        std::uint64_t now_ns) noexcept;

  const AppConfig* cfg_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  std::uint16_t pending_events_ = 0;  // latched replan reasons (operator request, new goal)
  bool near_goal_ = false;            // within l_min of the goal
  bool attempted_ = false;
  planner::Limits ref_limits_{};
  LimitsMode ref_mode_ = LimitsMode::kLive;
  std::uint64_t last_attempt_ns_ = 0;
  std::uint64_t last_violation_check_ns_ = 0;
  bool violation_checked_ = false;
  std::uint64_t routes_seen_ = 0;  // AppCounters::routes_activated when last looked at
};

}  // namespace firmware
