#pragma once
// The route session, one unit of the onboard application: the planner, the
// plan in progress (inputs frozen at begin), the check of a finished plan
// with the independent route checker, the route in force (a double buffer:
// the new route is complete before one index flip makes it active), the
// outcome of a failed plan (keep a route that still fits, or NO_SOLUTION),
// the escape hold when no route fits and the route in force cannot be flown
// safely (escape_hold.hpp), and the route sender it hands every new route to.
//
//   session.reset(cfg, sender, counters, log);   // init (after init_planner())
//   session.new_step(position);                   // every step, first: the step's check budget
//   session.begin(reasons, plan_inputs, now);     // the decision asked for a plan
//   if (session.planning()) session.step(now);    // a planner slice and/or route-check slices
//   session.start_violation_check(limits, now)    // the periodic check of the remaining route
//
// Every route check runs in slices (planner::RouteCheckSession): one step does
// at most check_evals_per_step (+ 5) evaluation units of checking in all, whatever
// it checks (a finished plan's route, the route in force after a failed plan,
// the remaining route), so a step costs at most one planner slice
// (plan_ops_per_step operations) plus one check slice, on any route and world
// (docs/timing.md has the counted worst case). "Planning" lasts until the new
// route is checked and active (or the plan has failed). No heap.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/app_types.hpp"
#include "firmware/escape_hold.hpp"
#include "firmware/logger.hpp"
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
  // The lead-in a climbing route starts with while the aircraft slows to its
  // climb speed (climb_transition.hpp); status kOk when one is defined.
  ClimbTransition transition{};
  // The aircraft's turn radius, for an escape hold's footprint (escape_hold.hpp).
  double turn_radius_m = 600.0;
};

class RouteSession {
 public:
  // Resets the planner onto the configured roadmap (kNotStarted = success).
  [[nodiscard]] planner::PlanStatus init_planner(const AppConfig& cfg) noexcept;
  // Builds the escape hold's terrain grid from cfg.world: kHoldBoundCells^2
  // det::exp per peak, once.
  void reset(const AppConfig& cfg, RouteSender& sender, AppCounters& counters, Logger& log) noexcept;

  // A new control step: the check budget is check_evals_per_step again; the
  // aircraft is at `position_m` (the remaining route starts nearest to it).
  void new_step(const planner::Vec3& position_m) noexcept;
  // Begins a plan (a violation check in progress is dropped).
  void begin(std::uint16_t reasons, const PlanInputs& in, std::uint64_t now_ns) noexcept;
  // The plan in progress is dropped (its goal no longer holds).
  void abort(std::uint64_t now_ns) noexcept;
  // An engine-out glide route (engine_out.hpp) replaces the route in force:
  // any plan or check in progress is dropped, the route gets the next id and
  // is sent as an emergency route (ReplanReason ENGINE_OUT). Not checked by
  // the route checker: its climb and turn limits are those of powered flight;
  // the glide planner checked the terrain. O(waypoints) to encode.
  void activate_emergency(const AppRoute& route, std::uint8_t epoch, std::uint64_t now_ns) noexcept;
  // One planner slice, then route-check slices within this step's budget; a
  // checked route is activated, a failed plan kept, retried or NO_SOLUTION.
  void step(std::uint64_t now_ns) noexcept;

  // The periodic check of the active route's remaining part (from the
  // segment nearest the aircraft) against `limits`, in slices. Only while no
  // plan is in progress. Returns true when it finished in this call and the
  // route breaks the limits; otherwise its verdict comes later from
  // service_violation_check(). Counted and logged.
  [[nodiscard]] bool start_violation_check(const planner::Limits& limits, std::uint64_t now_ns) noexcept;
  // Continues a violation check in progress (call once per step, before the
  // decision); true when it finished now and the route breaks the limits.
  [[nodiscard]] bool service_violation_check(std::uint64_t now_ns) noexcept;
  [[nodiscard]] bool violation_check_running() const noexcept { return check_ == CheckKind::kRemaining; }
  // The aircraft (this step's position) is more than AppConfig::rejoin_below_m
  // below the leg it flies of a powered route in force. O(1).
  [[nodiscard]] bool below_route() const noexcept;

  // Length of the route in force still to fly from `position_m` (from its
  // projection on the leg being flown, new_step(), to the last waypoint); 0
  // without a valid route. O(waypoints).
  [[nodiscard]] double remaining_route_m(const planner::Vec3& position_m) const noexcept;
  [[nodiscard]] bool planning() const noexcept { return planning_ || check_ == CheckKind::kNewRoute || check_ == CheckKind::kKept; }
  [[nodiscard]] bool no_solution() const noexcept { return no_solution_; }
  [[nodiscard]] const ActiveRoute& active() const noexcept { return routes_[active_]; }
  [[nodiscard]] const AppPlanner& route_planner() const noexcept { return planner_; }

 private:
  enum class CheckKind : std::uint8_t { kNone, kNewRoute, kKept, kRemaining };
  using Checker = planner::RouteCheckSession<AppWorld, kMaxRouteWaypoints>;

  // Plan stages: the direct route from the aircraft; the route from the end
  // of a climb transition's lead-in when the direct one climbs more than the
  // aircraft holds before it has slowed to its climb speed; the direct route
  // again when the transition's plan or check fails.
  enum class PlanStage : std::uint8_t { kDirect, kTransition, kDirectAgain };

  void finish(std::uint64_t now_ns) noexcept;
  // Starts the transition's plan when `direct` needs one and the lead-in's
  // end is a usable start; false otherwise (the direct route goes on).
  [[nodiscard]] bool begin_transition(const AppRoute& direct, std::uint64_t now_ns) noexcept;
  // The transition failed: plan the direct route again.
  void plan_direct_again(const char* why, std::uint64_t now_ns) noexcept;
  // A plan produced no usable route: check whether the route in force still
  // fits (kept), else NO_SOLUTION.
  void plan_failed(const char* why, std::uint64_t now_ns) noexcept;
  // `unsafe`: the route in force cannot be flown safely (the kept check found
  // a climb, clearance, zone or box violation), or there is none; with
  // NO_SOLUTION that starts an escape hold (enter_hold()).
  void after_kept_check(bool fits, bool unsafe, std::uint64_t now_ns) noexcept;
  // No route fits and the route in force cannot be flown: the first clear
  // hold (find_hold) replaces it, sent with ReplanReason HOLD; the session
  // stays NO_SOLUTION and the decision's retries plan from the hold. A hold
  // in force is kept. Cost: find_hold() plus one route encode (2 points).
  void enter_hold(std::uint64_t now_ns) noexcept;
  // The slot the next route is built in (not in force).
  [[nodiscard]] ActiveRoute& standby() noexcept { return routes_[1U - active_]; }
  // The standby route becomes the route in force (one index flip) and is
  // loaded and sent (activated()); when it is not valid or cannot be
  // loaded, the previous route stays in force (keep_previous()) and false.
  [[nodiscard]] bool swap_in(std::uint64_t now_ns) noexcept;
  // The new route r (at routes_[active_]) could not be loaded into the sender:
  // count it, mark it invalid and keep the route prev in force.
  void keep_previous(ActiveRoute& r, std::size_t prev) noexcept;
  // The route at routes_[active_] is loaded: a new id, counted, sending starts.
  void activated(std::uint64_t now_ns) noexcept;
  void activate(const AppRoute& route, std::uint64_t now_ns) noexcept;
  // What the plan in progress was made under (limits, mode, epoch, reasons),
  // into the record of the route it produced (or of the hold it led to).
  void set_plan_record(ActiveRoute& r) const noexcept;
  // Starts a check of the active route's remaining part (from the segment
  // nearest the aircraft) against `limits`; O(waypoints).
  void begin_remaining_check(CheckKind kind, const planner::Limits& limits) noexcept;
  // The aircraft is below the leg it flies (AppConfig::rejoin_below_m):
  // scratch_route_ becomes the remaining route as it must now be flown, from
  // the aircraft. O(waypoints) plus one terrain evaluation (O(peaks)).
  void make_flown(const planner::Limits& limits) noexcept;
  // Terrain + required clearance + the planner's margin under `p`: the lowest
  // start a plan is made from (begin(), the lead-in's end, make_flown()).
  // One terrain evaluation (O(peaks)).
  [[nodiscard]] double clearance_floor_m(const planner::Vec3& p) const noexcept;
  // The verdict of the finished remaining-route check: from the aircraft, the
  // turn and segment-length rules at its own first point do not count (it is
  // not a waypoint the route turns at).
  [[nodiscard]] bool remaining_fits() const noexcept;
  // Runs the check in progress within the step's budget; true when it finished.
  [[nodiscard]] bool run_check() noexcept;
  void on_check_done(std::uint64_t now_ns) noexcept;

  const AppConfig* cfg_ = nullptr;
  RouteSender* sender_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  AppPlanner planner_{};

  // planning in progress (inputs frozen at begin)
  bool planning_ = false;  // the planner is running (the check of its route follows)
  bool no_solution_ = false;
  std::uint16_t plan_reasons_ = 0;
  planner::Limits plan_limits_{};
  LimitsMode plan_mode_ = LimitsMode::kLive;
  std::uint8_t plan_epoch_ = 0;
  planner::Query plan_query_{};
  PlanStage stage_ = PlanStage::kDirect;
  ClimbTransition transition_{};
  planner::Query direct_query_{};  // the query from the aircraft itself
  AppRoute transition_route_{};    // lead-in start + the transition's planned route
  std::uint64_t plan_begin_ns_ = 0;
  planner::RouteCheck<kMaxRouteWaypoints> check_result_{};
  AppRoute scratch_route_{};  // the remaining route being checked
  Checker checker_{};
  CheckKind check_ = CheckKind::kNone;
  std::uint64_t check_budget_ = 0;  // evaluations left in this step
  planner::Vec3 position_m_{};      // the aircraft, this step
  std::size_t check_from_segment_ = 0;
  bool check_flown_ = false;          // the remaining route is checked from the aircraft
  std::size_t leg_ = 0;               // the leg of the route in force being flown (new_step)
  const char* failed_why_ = "";      // the failed plan waiting for the kept check
  double turn_radius_m_ = 600.0;      // PlanInputs::turn_radius_m of the plan in progress
  HoldTerrainBounds hold_bounds_{};    // the escape hold's terrain grid, built at reset()

  // routes: double buffer, routes_[active_] is in force
  std::array<ActiveRoute, 2> routes_{};
  std::size_t active_ = 0;
  std::uint8_t next_route_id_ = 0;
};

}  // namespace firmware
