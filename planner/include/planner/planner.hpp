#pragma once
// Fixed-memory, allocation-free 3-D route planner.
//
//   Planner<MaxLabels, MaxWaypoints, MaxPeaks, MaxNoFly> p;
//   p.reset(world, config);                  // O(1)
//   const auto& r = p.plan(query, limits);   // or begin() + step(budget) ... until kDone
//
// One plan (docs/planner.md section 2):
//   1. search (lattice_search.hpp): A* over a lattice of flyable segments
//      whose labels carry position, arrival heading and altitude, so turn,
//      climb, minimum segment and range are kept by construction and the
//      vertical profile is chosen by the search; clearance is certified
//      lazily per segment;
//   2. attempts: when a lattice holds no route (exhausted) the next attempt
//      uses a finer lattice, when it fills the label capacity a greedier one
//      (a larger A* weight), each with a new seeded offset; at most
//      PlannerConfig::attempts. This is the one retry policy: the onboard
//      application and uav-plan both get it from plan()/step();
//   3. refinement (refine.hpp): shortcutting and a pattern search that
//      accepts a move only when the route gets shorter and every limit and
//      the certified clearance still hold.
// Every limit test goes through RouteRules (rules.hpp), shared by both.
//
// Replanning: begin() with other limits, start or goal plans afresh (the
// lattice has no roadmap to keep); update_world() stores the new world and
// abandons a plan in progress. The result never depends on where step()
// stops (tested with budgets 1, 7, 64, 1000 and 12345).
//
// Cost (host figures in docs/performance.md, instruction budgets in
// tests/timing/budgets.txt): a plan is bounded by attempts x (labels +
// pushes) units plus refine_max_candidates, and in total by
// work_budget_ops operations.
//
// Memory: everything lives inside the object (sizeof in docs/planner.md); no
// heap, no exceptions, every loop bounded by a capacity or the work budget.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planner/det_math.hpp"
#include "planner/lattice_search.hpp"
#include "planner/limits.hpp"
#include "planner/refine.hpp"
#include "planner/rules.hpp"
#include "planner/sampler.hpp"
#include "planner/types.hpp"
#include "planner/world.hpp"

namespace planner {

template <std::size_t MaxLabels, std::size_t MaxWaypoints, std::size_t MaxPeaks, std::size_t MaxNoFly>
class Planner {
  static_assert(MaxWaypoints >= 2 && MaxWaypoints <= 250, "waypoint capacity must be 2..250");

 public:
  using WorldType = World<MaxPeaks, MaxNoFly>;
  using RouteType = Route<MaxWaypoints>;
  using ResultType = PlanResult<MaxWaypoints>;
  static constexpr std::size_t kMaxLabels = MaxLabels;
  static constexpr std::size_t kMaxWaypoints = MaxWaypoints;

 private:
  enum class Phase : std::uint8_t { kIdle, kSearch, kRefine, kDone };
  using Search = LatticeSearch<MaxLabels, WorldType>;

 public:
  // constexpr and all-zero: a planner with static storage needs no static
  // constructor and lives in .bss. It is large (see sizeof): give it static
  // storage, never put it on a task stack.
  constexpr Planner() noexcept = default;

  // Validates and stores world and configuration, and builds the terrain
  // bounds grid (terrain_bounds.hpp: 32 x 32 cells x peaks det::exp, about
  // 8000 exps for 8 peaks).
  PlanStatus reset(const WorldType& world, const PlannerConfig& config) noexcept {
    phase_ = Phase::kIdle;
    result_.clear();
    const WorldStatus ws = world.validate();
    if (ws != WorldStatus::kOk) {
      configured_ = false;
      result_.status = PlanStatus::kInvalidWorld;
      result_.world_status = ws;
      count_fault(result_.status);
      return result_.status;
    }
    if (!config_valid(config)) {
      configured_ = false;
      result_.status = PlanStatus::kInvalidConfig;
      count_fault(result_.status);
      return result_.status;
    }
    if (config.max_labels > MaxLabels) {
      configured_ = false;
      result_.status = PlanStatus::kCapacityExhausted;
      count_fault(result_.status);
      return result_.status;
    }
    world_ = world;
    bounds_.build(world_);
    config_ = config;
    configured_ = true;
    result_.status = PlanStatus::kNotStarted;
    return result_.status;
  }

  // World update (no-fly zones in flight, or new terrain): the next plan uses
  // it; a plan in progress is abandoned. The old world stays in force when
  // the new one is invalid. O(1) plus the copy; changed terrain rebuilds the
  // bounds grid (as reset()).
  PlanStatus update_world(const WorldType& world) noexcept {
    if (!configured_) {
      return PlanStatus::kInvalidConfig;
    }
    const WorldStatus ws = world.validate();
    if (ws != WorldStatus::kOk) {
      result_.clear();
      result_.status = PlanStatus::kInvalidWorld;
      result_.world_status = ws;
      count_fault(result_.status);
      return result_.status;
    }
    phase_ = Phase::kIdle;
    const bool same_terrain = world_.same_terrain(world);
    world_ = world;
    if (!same_terrain) {
      bounds_.build(world_);
    }
    result_.clear();
    result_.status = PlanStatus::kNotStarted;
    return PlanStatus::kOk;
  }

  // Starts a plan. Invalid input is reported at once (the status is final and
  // step() returns kDone). Cost: a few terrain evaluations and the search's
  // table clear (O(label capacity)).
  PlanStatus begin(const Query& query, const Limits& limits) noexcept {
    result_.clear();
    work_ = WorkCounters{};
    phase_ = Phase::kDone;
    if (!configured_) {
      return finish(PlanStatus::kInvalidConfig);
    }
    const LimitsStatus ls = limits_.prepare(limits);
    if (ls != LimitsStatus::kOk) {
      result_.limits_status = static_cast<std::uint8_t>(ls);
      return finish(PlanStatus::kInvalidLimits);
    }
    if (query.has_start_heading && !det::finite(query.start_heading_rad)) {
      result_.start_fault = PointFault::kNotFinite;
      return finish(PlanStatus::kStartInvalid);
    }
    const double m = config_.clearance_margin_m;
    result_.start_fault = world_.classify(query.start_m, m);
    if (result_.start_fault != PointFault::kNone) {
      return finish(PlanStatus::kStartInvalid);
    }
    result_.goal_fault = world_.classify(query.goal_m, m);
    if (result_.goal_fault != PointFault::kNone) {
      return finish(PlanStatus::kGoalInvalid);
    }
    query_ = query;
    rules_.bind(&world_, &limits_, &query_, m, &work_, &bounds_);
    query_rev_ = Query{};
    query_rev_.start_m = query.goal_m;
    query_rev_.goal_m = query.start_m;
    query_rev_.has_start_heading = false;
    rules_rev_.bind(&world_, &limits_, &query_rev_, m, &work_, &bounds_);
    start_slack_ = rules_.slack_at(query.start_m);
    goal_slack_ = rules_.slack_at(query.goal_m);
    attempt_ = 0;
    finer_ = 0;
    greedier_ = 0;
    improve_done_ = 0;
    improving_ = false;
    start_attempt();
    result_.status = PlanStatus::kRunning;
    phase_ = Phase::kSearch;
    return result_.status;
  }

  // Runs the plan for at least `budget_ops` operations (or to completion) and
  // returns kDone when result() is final. Units of work are small and
  // bounded: one label popped and expanded, one refinement move.
  StepStatus step(std::uint64_t budget_ops) noexcept {
    const std::uint64_t stop_at = work_.ops + (budget_ops > 0 ? budget_ops : 1);
    for (std::size_t guard = 0; guard < kMaxUnitsPerStep; ++guard) {
      if (phase_ == Phase::kDone || phase_ == Phase::kIdle) {
        return StepStatus::kDone;
      }
      if (work_.ops >= config_.work_budget_ops) {
        budget_exhausted();
        return StepStatus::kDone;
      }
      if (work_.ops >= stop_at) {
        return StepStatus::kRunning;
      }
      run_unit();
    }
    return phase_ == Phase::kDone ? StepStatus::kDone : StepStatus::kRunning;
  }

  // begin() + step() to completion.
  const ResultType& plan(const Query& query, const Limits& limits) noexcept {
    if (begin(query, limits) == PlanStatus::kRunning) {
      for (std::size_t i = 0; i < kMaxStepsPerPlan && step(~std::uint64_t{0} >> 1U) == StepStatus::kRunning; ++i) {
      }
    }
    return result_;
  }

  [[nodiscard]] const ResultType& result() const noexcept { return result_; }
  // Cumulative fault counters (never reset, not even by reset()).
  [[nodiscard]] const PlannerFaults& faults() const noexcept { return faults_; }
  [[nodiscard]] const WorldType& world() const noexcept { return world_; }
  [[nodiscard]] const PlannerConfig& config() const noexcept { return config_; }
  // The last attempt's explored segments (for pictures): slots 0..capacity.
  [[nodiscard]] std::size_t explored_capacity() const noexcept { return search_.slots_used(); }
  bool explored_segment(std::size_t i, Vec3& from, Vec3& to) const noexcept {
    return search_.explored_segment(i, from, to);
  }

 private:
  static constexpr std::size_t kMaxUnitsPerStep = 100000000;
  static constexpr std::size_t kMaxStepsPerPlan = 1000000;

  // ---------------------------------------------------------------- setup
  static bool in(double v, double lo, double hi) noexcept { return det::finite(v) && v >= lo && v <= hi; }
  static bool config_valid(const PlannerConfig& c) noexcept {
    return in(c.len_short, 1.0, 4.0) && in(c.len_long, c.len_short, 8.0) && in(c.jitter, 0.0, 0.5) &&
           in(c.bin_xy_lmin, 0.05, 4.0) && in(c.bin_z_m, 1.0, 1000.0) && c.heading_bins >= 4 &&
           c.heading_bins <= Search::kMaxHeadingBins && c.turn_steps >= 1 && c.turn_steps <= Search::kMaxTurnSteps &&
           c.start_fan >= 4 && c.start_fan <= Search::kMaxStartFan && c.altitude_set != 0 && c.altitude_set < 32 && c.dogleg_steps >= 1 && c.dogleg_steps <= 12 && in(c.weight, 1.0, 10.0) && in(c.escalate_factor, 1.0, 10.0) && c.max_escalations <= 8 && c.attempts >= 1 &&
           c.attempts <= kMaxAttempts && c.improve_rounds <= kMaxAttempts && in(c.clearance_margin_m, 0.0, 100.0) &&
           in(c.refine_initial_step_m, 1e-3, 1e5) && in(c.refine_min_step_m, 1e-3, c.refine_initial_step_m) &&
           (c.refine_directions == 0 || c.refine_directions == 6 || c.refine_directions == 14 ||
            c.refine_directions == 26) &&
           in(c.refine_step_factor, 0.1, 0.9) && in(c.refine_insert_step_m, 1e-3, 1e5) && c.refine_split_rounds <= 8 &&
           in(c.refine_split_step_m, 1e-3, 1e5) && c.work_budget_ops > 0;
  }

  PlanStatus finish(PlanStatus s) noexcept {
    result_.status = s;
    result_.work = work_;
    result_.work.attempts = attempt_;
    phase_ = Phase::kDone;
    count_fault(s);
    return s;
  }

  void count_fault(PlanStatus s) noexcept {
    switch (s) {
      case PlanStatus::kInvalidWorld: ++faults_.invalid_world; break;
      case PlanStatus::kInvalidConfig: ++faults_.invalid_config; break;
      case PlanStatus::kInvalidLimits: ++faults_.invalid_limits; break;
      case PlanStatus::kStartInvalid: ++faults_.invalid_start; break;
      case PlanStatus::kGoalInvalid: ++faults_.invalid_goal; break;
      case PlanStatus::kNoRoute: ++faults_.no_route; break;
      case PlanStatus::kCapacityExhausted: ++faults_.capacity_exhausted; break;
      case PlanStatus::kWorkBudgetExhausted: ++faults_.work_budget_exhausted; break;
      case PlanStatus::kOk:
      case PlanStatus::kRunning:
      case PlanStatus::kNotStarted: break;
    }
  }

  void budget_exhausted() noexcept {
    if (improving_) {
      finish(PlanStatus::kOk);  // an improvement round is optional: the route found stands
      return;
    }
    if (phase_ == Phase::kRefine) {
      refiner_.publish(result_.route);
      result_.refined = false;
    }
    finish(PlanStatus::kWorkBudgetExhausted);
  }

  // ---------------------------------------------------------------- attempts
  // The lattice of the current attempt: the configured one, made finer
  // (more headings per turn, smaller bins) after each exhausted attempt and
  // greedier (larger weight) after each attempt that filled the capacity;
  // every attempt has its own seeded offsets.
  void start_attempt() noexcept {
    Xoshiro128pp rng(config_.seed * 0x9E3779B97F4A7C15ULL + attempt_ * 0xD1B54A32D192ED03ULL + 1U);
    const double lmin = limits_.min_segment_m() * (1.0 + 1e-9);
    LatticeParams p;
    const double j = config_.jitter;
    const double r_short = rng.uniform();
    const double r_long = rng.uniform();
    // The shortest horizontal length a segment at the steepest climb may
    // have (its 3-D length is then l_min): climb- and descent-limited routes
    // need it to turn tightly while climbing. Gentler segments at that
    // length are shorter than l_min in 3-D and are refused by the rules.
    // (With the lattice's climb slightly inside the limit, Search::kInside.)
    const Vec3 d = query_.goal_m - query_.start_m;
    const double dh = std::sqrt(d.x() * d.x() + d.y() * d.y());
    const bool steep = std::fabs(d.z()) > limits_.max_tan_climb() * dh;
    const double tan_hi = limits_.max_tan_climb() * (1.0 - Search::kInside);
    const double steep_short = lmin / std::sqrt(1.0 + tan_hi * tan_hi) * (1.0 + 1e-8);
    if (finer_ == 0) {
      if (config_.steep_short) {
        p.len_m[0] = steep_short;
        p.len_m[1] = lmin * (config_.len_short + j * 0.5 * r_short);
        p.len_m[2] = lmin * (config_.len_long + j * r_long);
        p.len_count = 3;
      } else {
        p.len_m[0] = lmin * (config_.len_short + j * 0.5 * r_short);
        p.len_m[1] = lmin * (config_.len_long + j * r_long);
        p.len_count = 2;
      }
    } else {
      // Finer: the steep shortest, l_min exactly, and the long one.
      p.len_m[0] = steep_short;
      p.len_m[1] = lmin * config_.len_short;
      p.len_m[2] = lmin * (config_.len_long + j * r_long);
      p.len_count = 3;
    }
    double scale = 1.0;
    for (std::uint32_t k = 0; k < finer_; ++k) {
      scale *= 0.7;
    }
    p.bin_xy_m = config_.bin_xy_lmin * lmin * scale;
    p.bin_z_m = config_.bin_z_m * scale;
    p.offset_x_m = p.bin_xy_m * rng.uniform();
    p.offset_y_m = p.bin_xy_m * rng.uniform();
    p.heading_phase = rng.uniform();
    p.fan_phase_rad = 2.0 * det::kPi * rng.uniform() / static_cast<double>(config_.start_fan);
    p.weight = config_.weight * (1.0 + 0.5 * static_cast<double>(greedier_));
    const std::uint32_t hb = config_.heading_bins + 8U * finer_;
    p.heading_bins = static_cast<std::uint8_t>(hb > Search::kMaxHeadingBins ? Search::kMaxHeadingBins : hb);
    const std::uint32_t ts = config_.turn_steps + 2U * finer_;
    p.turn_steps = static_cast<std::uint8_t>(ts > Search::kMaxTurnSteps ? Search::kMaxTurnSteps : ts);
    const std::uint32_t fan = config_.start_fan + 8U * finer_;
    p.start_fan = static_cast<std::uint8_t>(fan > Search::kMaxStartFan ? Search::kMaxStartFan : fan);
    p.altitude_set = config_.altitude_set;
    p.dogleg_steps = config_.dogleg_steps;
    p.escalate_after = config_.escalate_after;
    p.escalate_factor = config_.escalate_factor;
    p.max_escalations = config_.max_escalations;
    // Direction: a descent-limited mission is searched backward first (from
    // the goal), a climb-limited one forward, and their alternate attempts
    // and improvement rounds take the other direction; other missions are
    // always searched forward. The low end is where the terrain
    // constrains the route most: a search starts with full choice there
    // instead of having to arrive into it exactly (a descent-limited mission
    // is a climb-limited one reversed). A route and its reverse keep the same
    // limits, except the start heading, which a backward search keeps as an
    // arrival constraint.
    // With a start heading every search goes forward: a backward search must
    // then arrive along the heading exactly, which costs far more than it
    // gains (measured on the family).
    const bool two_way = config_.reverse_search && steep && (config_.reverse_search_with_heading || !query_.has_start_heading);
    const bool backward_first = d.z() < 0.0;
    const bool other = (attempt_ + (improving_ ? 1U : 0U)) % 2U != 0U;
    reverse_ = two_way && (other ? !backward_first : backward_first);
    if (reverse_) {
      p.arrival_constrained = query_.has_start_heading;
      p.arrival_x = -rules_.heading_x();
      p.arrival_y = -rules_.heading_y();
      search_.begin(rules_rev_, p, goal_slack_, start_slack_, config_.max_labels == 0 ? MaxLabels : config_.max_labels);
    } else {
      search_.begin(rules_, p, start_slack_, goal_slack_, config_.max_labels == 0 ? MaxLabels : config_.max_labels);
    }
    ++attempt_;
  }

  // ---------------------------------------------------------------- dispatch
  void run_unit() noexcept {
    if (phase_ == Phase::kSearch) {
      const SearchOutcome o = search_.unit(reverse_ ? rules_rev_ : rules_);
      if (o == SearchOutcome::kRunning) {
        return;
      }
      if (improving_) {
        if (o == SearchOutcome::kFound) {
          found_route();
        } else if (!start_improvement()) {
          finish(PlanStatus::kOk);  // the route from the earlier round stands
        }
        return;
      }
      result_.last_search = o;
      if (o == SearchOutcome::kFound) {
        found_route();
        return;
      }
      if (attempt_ >= config_.attempts) {
        // No route in any attempt; last_search says whether the last lattice
        // was explored whole (kExhausted) or only as far as the capacity let
        // it (kCapacity).
        finish(PlanStatus::kNoRoute);
        return;
      }
      if (o == SearchOutcome::kCapacity) {
        ++greedier_;
      } else {
        ++finer_;
      }
      start_attempt();
      return;
    }
    if (phase_ == Phase::kRefine) {
      if (refiner_.unit()) {
        if (!improving_ || refiner_.total_m() < result_.route.cost_m - 1e-6) {
          refiner_.publish(result_.route);
          result_.refined = true;
        }
        if (!start_improvement()) {
          finish(PlanStatus::kOk);
        }
      }
    }
  }

  // Improvement rounds: while the plan has used less than improve_budget_ops,
  // up to improve_rounds more searches on lattices with other seeded offsets,
  // each refined; the shortest route is kept (result_.route holds it, so no
  // memory is needed). Routes from different lattices fall into different
  // local optima of the refinement, so this buys cost where it is cheap and
  // nothing where the first plan was already expensive.
  bool start_improvement() noexcept {
    if (improve_done_ >= config_.improve_rounds || work_.ops >= config_.improve_budget_ops) {
      return false;
    }
    ++improve_done_;
    ++work_.improvements;
    improving_ = true;
    finer_ = 0;
    greedier_ = 0;
    start_attempt();
    phase_ = Phase::kSearch;
    return true;
  }

  void found_route() noexcept {
    const std::size_t n = search_.path(wp_, wslack_, MaxWaypoints);
    if (n < 2) {
      finish(PlanStatus::kCapacityExhausted);  // more waypoints than the route capacity
      return;
    }
    if (reverse_) {
      for (std::size_t a = 0, b = n - 1; a < b; ++a, --b) {
        const Vec3 t = wp_[a];
        wp_[a] = wp_[b];
        wp_[b] = t;
        const double ts = wslack_[a];
        wslack_[a] = wslack_[b];
        wslack_[b] = ts;
      }
      // The endpoints exactly as given (the search stored its own start).
      wp_[0] = query_.start_m;
      wp_[n - 1] = query_.goal_m;
    }
    if (!config_.refine) {
      // (Improvement rounds need refinement: without it only the first
      // attempt's route is kept.)
      if (improving_) {
        finish(PlanStatus::kOk);
        return;
      }
      RouteType& r = result_.route;
      r.count = n;
      double total = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        r.points[i] = wp_[i];
        total += i > 0 ? (wp_[i] - wp_[i - 1]).norm() : 0.0;
      }
      r.cost_m = total;
      result_.refined = false;
      finish(PlanStatus::kOk);
      return;
    }
    refiner_.begin(rules_, config_, wp_, wslack_, n);
    phase_ = Phase::kRefine;
  }

  // ---------------------------------------------------------------- state
  WorldType world_{};
  PlannerConfig config_ = zeroed_config();
  PreparedLimits limits_{};
  Query query_{};
  RouteRules<WorldType> rules_{};
  Query query_rev_{};                 // goal -> start, for backward searches
  RouteRules<WorldType> rules_rev_{};
  bool reverse_ = false;
  PlannerTerrainBounds bounds_{};
  double start_slack_ = 0.0;
  double goal_slack_ = 0.0;
  bool configured_ = false;
  Phase phase_ = Phase::kIdle;
  std::uint32_t attempt_ = 0;
  std::uint32_t finer_ = 0;
  std::uint32_t greedier_ = 0;
  std::uint32_t improve_done_ = 0;
  bool improving_ = false;
  ResultType result_{};
  WorkCounters work_{};
  PlannerFaults faults_{};
  Search search_{};
  Refiner<MaxWaypoints, WorldType> refiner_{};
  std::array<Vec3, MaxWaypoints> wp_{};
  std::array<double, MaxWaypoints> wslack_{};
};

}  // namespace planner
