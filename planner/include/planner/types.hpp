#pragma once
// Plain value types of the planner's public API: statuses, configuration,
// query, route, result and work counters.
#include <array>
#include <cstddef>
#include <cstdint>

#include "planner/world.hpp"

namespace planner {

enum class PlanStatus : std::uint8_t {
  kNotStarted = 0,       // no begin() since reset() (0 so that a fresh planner is all-zero, see Planner)
  kOk,
  kRunning,              // begin() called, step() not finished yet
  kStartInvalid,         // start outside the box, below clearance, in a no-fly zone, or not finite
  kGoalInvalid,          // same for the goal
  kNoRoute,              // no attempt found a route that keeps every limit (PlanResult::last_search
                         // says whether the last lattice was explored whole)
  kCapacityExhausted,    // max_labels above the capacity, or the route needs more waypoints than the capacity
  kWorkBudgetExhausted,  // the plan's work budget (operations) ran out; see PlanResult::route
  kInvalidLimits,        // limits failed validation (see PlanResult::limits_status)
  kInvalidWorld,         // world failed validation (see PlanResult::world_status)
  kInvalidConfig,        // planner configuration out of range
};

[[nodiscard]] const char* to_string(PlanStatus s) noexcept;

enum class StepStatus : std::uint8_t { kRunning = 0, kDone };

// How the last search attempt of a plan ended (lattice_search.hpp).
enum class SearchOutcome : std::uint8_t {
  kRunning = 0,
  kFound,      // the goal label was popped: path() is the route
  kExhausted,  // no open label left: the lattice holds no route
  kCapacity,   // every label slot holds a closed label
};

[[nodiscard]] const char* to_string(SearchOutcome o) noexcept;

// Deterministic work counters of one plan() (or begin()+step()s).
struct WorkCounters {
  std::uint32_t attempts = 0;            // searches this plan ran (policy attempts and improvement rounds)
  std::uint32_t improvements = 0;        // of those, improvement rounds (planner.hpp)
  std::uint32_t labels_pushed = 0;       // labels created (lattice_search.hpp)
  std::uint32_t labels_improved = 0;     // open labels replaced by a cheaper one in their bin
  std::uint32_t labels_expanded = 0;     // labels popped, certified and expanded
  std::uint32_t labels_blocked = 0;      // labels popped whose segment failed its clearance
  std::uint32_t labels_evicted = 0;      // open labels dropped to make room (capacity)
  std::uint32_t labels_pruned = 0;       // pushes refused at or above the last eviction's f
  std::uint32_t labels_collected = 0;    // closed labels freed as dead branches (label_store.hpp)
  std::uint32_t goal_links_tried = 0;    // direct segments to the goal certified
  std::uint32_t goal_links_found = 0;    // of those, clear and cheaper than the best so far
  std::uint32_t segments_certified = 0;  // clearance certifications (search and refinement)
  std::uint32_t segments_bounded = 0;    // of those, proven by the terrain bounds grid alone
  std::uint32_t terrain_evals = 0;       // exact terrain evaluations (one exp per peak each)
  std::uint32_t bound_evals = 0;         // clearance bound evaluations
  std::uint32_t refine_candidates = 0;   // refinement moves evaluated
  std::uint32_t refine_certified = 0;    // of those, that needed a clearance certification
  std::uint32_t refine_accepted = 0;     // moves accepted (route got shorter, every limit kept)
  std::uint32_t refine_removed = 0;      // waypoints removed by shortcutting
  std::uint64_t ops = 0;                 // total work in operations (the budget's unit)
};

// Cumulative fault counters of one planner object (only ever increase; the
// firmware reports them as telemetry). One count per rejected call or
// failed plan, by cause.
struct PlannerFaults {
  std::uint32_t invalid_world = 0;
  std::uint32_t invalid_config = 0;
  std::uint32_t invalid_limits = 0;
  std::uint32_t invalid_start = 0;
  std::uint32_t invalid_goal = 0;
  std::uint32_t no_route = 0;
  std::uint32_t capacity_exhausted = 0;
  std::uint32_t work_budget_exhausted = 0;
};

struct PlannerConfig {
  // Seeds the lattice's offsets (bin grid, heading bins, start fan, segment
  // lengths): another seed gives another, equally valid lattice.
  std::uint64_t seed = 1;
  // Labels the search may hold (<= the planner's capacity; 0 = the capacity).
  std::uint16_t max_labels = 0;
  // Lattice of the first attempt (lattice_search.hpp). Horizontal segment
  // lengths are len_short / len_long times l_min (jittered by the seed up to
  // `jitter` of that); bins are bin_xy_lmin * l_min wide, heading_bins per
  // turn and bin_z_m high; turn_steps headings per side of the turn cone; a
  // start without a heading fans out in start_fan directions.
  double len_short = 1.0;
  // Also a segment of l_min cos(theta_max) horizontally (3-D length l_min at
  // the steepest climb) in the first attempt (later attempts always have it).
  bool steep_short = true;
  double len_long = 1.7;
  double jitter = 0.1;
  double bin_xy_lmin = 0.5;
  double bin_z_m = 50.0;
  std::uint8_t heading_bins = 24;
  std::uint8_t turn_steps = 2;
  std::uint8_t start_fan = 24;
  // Altitudes tried at each segment's end (kAlt* bits of lattice_search.hpp:
  // 1 steepest climb, 2 steepest dive, 4 level, 8 the line to the goal's
  // altitude, 16 steepest toward the goal's altitude).
  std::uint8_t altitude_set = 0x09;
  // Directions per side of the turn cone that the climb-limited endgame (the
  // dogleg to the goal) tries; 1..12.
  std::uint8_t dogleg_steps = 6;
  double weight = 1.0;  // A*: f = g + weight * h (1 = cheapest route of the lattice)
  // After every escalate_after expansions without the goal (0: never), the
  // weight is multiplied by escalate_factor, at most max_escalations times:
  // a search that cannot prove its optimum cheaply settles for a route the
  // refinement then shortens.
  std::uint16_t escalate_after = 200;
  double escalate_factor = 1.3;
  std::uint8_t max_escalations = 4;
  // Attempts per plan (planner.hpp, "Attempts"): when a lattice holds no
  // route, or fills the label capacity, the next attempt uses a finer or a
  // greedier lattice with a new seed offset. 1..kMaxAttempts.
  std::uint8_t attempts = 4;
  // Search from the lower end of the mission first (backward when the goal
  // is lower), the other way in alternate attempts (planner.hpp).
  bool reverse_search = true;
  bool reverse_search_with_heading = false;  // also when the start has a heading (measured: worse)
  // Improvement rounds (planner.hpp): after a refined route, while the plan
  // has used less than improve_budget_ops, up to improve_rounds more
  // searches on other seeded lattices; the shortest refined route is kept.
  std::uint8_t improve_rounds = 4;
  std::uint64_t improve_budget_ops = 60000;
  // Added to the world's clearance and no-fly zones for everything the planner
  // certifies, so that an independent checker can certify the route too.
  double clearance_margin_m = 0.1;
  // Refinement (refine.hpp).
  bool refine = true;
  double refine_initial_step_m = 256.0;
  double refine_min_step_m = 5.0;
  double refine_step_factor = 0.35;     // step *= factor when a level has converged
  // 0: 13 directions in a local frame (descent, vertical, lateral); 6, 14, 26:
  // fixed axes (+ cube corners, + face diagonals).
  std::uint8_t refine_directions = 26;
  std::uint32_t refine_max_candidates = 6000;
  // Perturbation rounds after convergence (iterated local search): split one
  // corner into two points a minimum segment apart, search again from
  // refine_insert_step_m, keep the result only if shorter.
  std::uint8_t refine_insert_rounds = 0;
  double refine_insert_step_m = 64.0;
  // Split rounds after convergence: the midpoint of every segment of at
  // least 2 l_min becomes a waypoint and the pattern search runs again from
  // refine_split_step_m (refine.hpp).
  std::uint8_t refine_split_rounds = 1;
  double refine_split_step_m = 64.0;
  // Total work budget of one plan, in operations (see WorkCounters::ops).
  std::uint64_t work_budget_ops = 2000000;
};

inline constexpr std::uint8_t kMaxAttempts = 8;

struct Query {
  Vec3 start_m = Vec3::Zero();
  Vec3 goal_m = Vec3::Zero();
  bool has_start_heading = false;
  // Direction of horizontal travel at the start, counter-clockwise from +x
  // (the atan2(dy, dx) convention of the turn definition).
  double start_heading_rad = 0.0;
};

template <std::size_t MaxWaypoints>
struct Route {
  static_assert(MaxWaypoints >= 2, "a route needs at least start and goal");
  static constexpr std::size_t kCapacity = MaxWaypoints;
  std::array<Vec3, MaxWaypoints> points{};
  std::size_t count = 0;  // waypoints including start and goal; 0 = no route
  double cost_m = 0.0;    // total 3-D length
  [[nodiscard]] bool empty() const noexcept { return count == 0; }
};

template <std::size_t MaxWaypoints>
struct PlanResult {
  PlanStatus status = PlanStatus::kNotStarted;
  // Route: filled for kOk; for kWorkBudgetExhausted it holds the best route
  // found so far (valid for every limit, not fully refined) or is empty.
  Route<MaxWaypoints> route{};
  bool refined = false;  // refinement ran to completion
  WorkCounters work{};
  PointFault start_fault = PointFault::kNone;
  PointFault goal_fault = PointFault::kNone;
  WorldStatus world_status = WorldStatus::kOk;
  std::uint8_t limits_status = 0;  // LimitsStatus value when status == kInvalidLimits
  SearchOutcome last_search = SearchOutcome::kRunning;  // how the last attempt's search ended

  // Resets everything but the route's point storage (cheap; no copy of it).
  constexpr void clear() noexcept {
    status = PlanStatus::kNotStarted;
    route.count = 0;
    route.cost_m = 0.0;
    refined = false;
    work = WorkCounters{};
    start_fault = PointFault::kNone;
    goal_fault = PointFault::kNone;
    world_status = WorldStatus::kOk;
    limits_status = 0;
    last_search = SearchOutcome::kRunning;
  }
};

// PlannerConfig with every field zero: the planner's initial state, so that a
// planner object with static storage is all-zero and lands in .bss (no
// 100 KB initialised-data image on the MCU). Not a usable configuration.
[[nodiscard]] constexpr PlannerConfig zeroed_config() noexcept {
  PlannerConfig c;
  c.seed = 0;
  c.max_labels = 0;
  c.len_short = 0.0;
  c.steep_short = false;
  c.len_long = 0.0;
  c.jitter = 0.0;
  c.bin_xy_lmin = 0.0;
  c.bin_z_m = 0.0;
  c.heading_bins = 0;
  c.turn_steps = 0;
  c.start_fan = 0;
  c.altitude_set = 0;
  c.dogleg_steps = 0;
  c.weight = 0.0;
  c.escalate_after = 0;
  c.escalate_factor = 0.0;
  c.max_escalations = 0;
  c.attempts = 0;
  c.reverse_search = false;
  c.reverse_search_with_heading = false;
  c.improve_rounds = 0;
  c.improve_budget_ops = 0;
  c.clearance_margin_m = 0.0;
  c.refine = false;
  c.refine_initial_step_m = 0.0;
  c.refine_min_step_m = 0.0;
  c.refine_step_factor = 0.0;
  c.refine_directions = 0;
  c.refine_max_candidates = 0;
  c.refine_insert_rounds = 0;
  c.refine_insert_step_m = 0.0;
  c.refine_split_rounds = 0;
  c.refine_split_step_m = 0.0;
  c.work_budget_ops = 0;
  return c;
}

}  // namespace planner
