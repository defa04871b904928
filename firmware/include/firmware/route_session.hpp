#pragma once
// The route session, one unit of the onboard application: the planner, the
// plan in progress (inputs frozen at begin), the check of a finished plan
// with the independent route checker, the route in force (a double buffer:
// the new route is complete before one index flip makes it active), the
// outcome of a failed plan (keep a route that still fits, retry on other
// roadmaps by the RoadmapRetryPolicy, or NO_SOLUTION), and the route sender
// it hands every new route to.
//
//   session.reset(cfg, sender, counters, log);   // init (after init_planner())
//   session.begin(reasons, plan_inputs, now);     // the decision asked for a plan
//   if (session.planning()) session.step(position, now);   // every step: one planner slice
//   session.remaining_route_breaks(limits, position, now)  // the periodic violation check
// Cost of step(): one planner.step(plan_ops_per_step); when the plan finishes,
// one route check (and on a failure another of the remaining route).
// No heap.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "firmware/plan_policy.hpp"
#include "firmware/route_sender.hpp"
#include "planner/route_checker.hpp"

namespace firmware {

// What a plan starts from (frozen at begin()).
struct PlanInputs {
  planner::Limits limits{};  // this cycle's planner limits (the planning margin is applied here)
  LimitsMode mode = LimitsMode::kLive;
  std::uint8_t epoch = 0;
  planner::Vec3 position_m{};
  double heading_ccw_rad = 0.0;
  planner::Vec3 goal_m{};
};

class RouteSession {
 public:
  // Resets the planner onto the configured roadmap (kNotStarted = success).
  [[nodiscard]] planner::PlanStatus init_planner(const AppConfig& cfg) noexcept;
  void reset(const AppConfig& cfg, RouteSender& sender, AppCounters& counters, Logger& log) noexcept;

  void begin(std::uint16_t reasons, const PlanInputs& in, std::uint64_t now_ns) noexcept;
  // The plan in progress is dropped (its goal no longer holds).
  void abort(std::uint64_t now_ns) noexcept;
  // One planner slice; a finished plan is checked and activated, or fails.
  void step(const planner::Vec3& position_m, std::uint64_t now_ns) noexcept;
  // The periodic check: true when the active route's remaining part (from
  // the segment nearest `position_m`) breaks `limits`. Counted and logged.
  [[nodiscard]] bool remaining_route_breaks(const planner::Limits& limits, const planner::Vec3& position_m,
                                            std::uint64_t now_ns) noexcept;

  [[nodiscard]] bool planning() const noexcept { return planning_; }
  [[nodiscard]] bool no_solution() const noexcept { return no_solution_; }
  [[nodiscard]] const ActiveRoute& active() const noexcept { return routes_[active_]; }
  [[nodiscard]] std::uint16_t roadmap_offset() const noexcept { return policy_.offset(); }
  [[nodiscard]] const AppPlanner& route_planner() const noexcept { return planner_; }

 private:
  void finish(const planner::Vec3& position_m, std::uint64_t now_ns) noexcept;
  void plan_failed(const char* why, bool may_reseed, const planner::Vec3& position_m, std::uint64_t now_ns) noexcept;
  void activate(const AppRoute& route, const planner::Vec3& position_m, std::uint64_t now_ns) noexcept;
  // Checks the active route's remaining part (from the segment nearest
  // `position_m`) against `limits`; `from_segment` is that segment's index.
  // O(waypoints) plus one route check; no allocation.
  [[nodiscard]] bool remaining_route_fits(const planner::Limits& limits, const planner::Vec3& position_m,
                                          std::size_t& from_segment) noexcept;

  const AppConfig* cfg_ = nullptr;
  RouteSender* sender_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  AppPlanner planner_{};
  RoadmapRetryPolicy policy_{};

  // planning in progress (inputs frozen at begin)
  bool planning_ = false;
  bool no_solution_ = false;
  std::uint16_t plan_reasons_ = 0;
  planner::Limits plan_limits_{};
  LimitsMode plan_mode_ = LimitsMode::kLive;
  std::uint8_t plan_epoch_ = 0;
  planner::Query plan_query_{};
  std::uint64_t plan_begin_ns_ = 0;
  planner::RouteCheck<kMaxRouteWaypoints> check_{};
  AppRoute scratch_route_{};

  // routes: double buffer, routes_[active_] is in force
  std::array<ActiveRoute, 2> routes_{};
  std::size_t active_ = 0;
  std::uint8_t next_route_id_ = 0;
};

}  // namespace firmware
