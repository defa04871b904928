#pragma once
// Fixed-memory, allocation-free 3-D PRM planner.
//
//   Planner<MaxNodes, EdgesPerNode, MaxWaypoints, MaxPeaks, MaxNoFly> p;
//   p.reset(world, config);             // O(1); the roadmap is built by the next plan
//   const auto& r = p.plan(query, limits);   // or begin() + step(budget) ... until kDone
//
// Pipeline of one plan (each stage resumable in small units, so step() can
// spread it over several control-loop cycles; the result is bit-identical
// whatever the slice size):
//   1. sampling (only after reset/world change): `samples` free nodes drawn
//      with the seeded generator or the Halton sequence, bounded attempts;
//   2. grid + connection: each node keeps up to EdgesPerNode outgoing edges to
//      nodes at 3-D distance in the annulus [connect_min, connect_max] (the
//      nearest by a climb-weighted distance), stored unvalidated;
//   3. query connection: start -> nodes and nodes -> goal, only those the
//      current limits and start heading allow;
//   4. A* over directed edges (state = edge u->v), so the turn at v between
//      (u,v) and (v,w) is checked exactly, as are climb per segment (min over
//      the bands it spans), minimum segment length, start heading and range;
//      heuristic: straight-line distance to the goal (admissible and
//      consistent). An edge's clearance is certified lazily when its state is
//      popped, and the verdict is cached for later plans;
//   5. refinement: shortcutting and a pattern search on the waypoints that
//      accepts a move only when the route gets shorter and every limit and the
//      certified clearance still hold.
//
// Replanning: a new begin() with other limits or another start/goal reuses
// the roadmap and the clearance cache; only the start/goal connections are
// rebuilt (when start, heading, goal or limits changed). update_world() with
// a changed set of no-fly zones invalidates the touched nodes and edges only;
// changed terrain rebuilds.
//
// Cost (seed scenario, N = 300): full plan ~2.4 M instructions on x86-64 and
// ~3.0 M on the Cortex-M7, replan after a limits change ~0.9 M and ~1.15 M
// (budgeted in tests/timing/budgets.txt; docs/timing.md, docs/performance.md).
//
// Memory: everything lives inside the object (see sizeof, docs/planner.md);
// no heap, no exceptions, every loop bounded by a capacity or the work budget.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "planner/clearance.hpp"
#include "planner/det_math.hpp"
#include "planner/limits.hpp"
#include "planner/sampler.hpp"
#include "planner/types.hpp"
#include "planner/world.hpp"

namespace planner {

template <std::size_t MaxNodes, std::size_t EdgesPerNode, std::size_t MaxWaypoints, std::size_t MaxPeaks,
          std::size_t MaxNoFly>
class Planner {
  static_assert(MaxNodes >= 2 && MaxNodes <= 4000, "node capacity must be 2..4000");
  static_assert(EdgesPerNode >= 2 && EdgesPerNode <= 64, "edges per node must be 2..64");
  static_assert(MaxWaypoints >= 2 && MaxWaypoints <= 250, "waypoint capacity must be 2..250");

 public:
  using WorldType = World<MaxPeaks, MaxNoFly>;
  using RouteType = Route<MaxWaypoints>;
  using ResultType = PlanResult<MaxWaypoints>;
  static constexpr std::size_t kMaxNodes = MaxNodes;
  static constexpr std::size_t kEdgesPerNode = EdgesPerNode;
  static constexpr std::size_t kQueryEdges = 2 * EdgesPerNode;  // start / goal connection slots

 private:
  using NodeId = std::uint16_t;
  using StateId = std::uint16_t;
  static constexpr std::size_t K = EdgesPerNode;
  static constexpr std::size_t KQ = kQueryEdges;
  static constexpr std::size_t kStartBase = MaxNodes * K;
  static constexpr std::size_t kGoalBase = kStartBase + KQ;
  static constexpr std::size_t kStates = kGoalBase + KQ;
  static_assert(kStates < 0xFFF0U, "state ids are 16-bit: reduce MaxNodes * EdgesPerNode");
  static constexpr NodeId kStartNode = 0xFFFD;
  static constexpr NodeId kGoalNode = 0xFFFE;
  static constexpr StateId kNoState = 0xFFFF;
  static constexpr std::uint16_t kUnseen = 0xFFFF;
  static constexpr std::uint16_t kClosed = 0xFFFE;
  static constexpr std::uint8_t kEdgeUnknown = 0;
  static constexpr std::uint8_t kEdgeClear = 1;
  static constexpr std::uint8_t kEdgeBlocked = 2;
  static constexpr std::uint8_t kNoGoalLink = 0xFF;
  static constexpr std::size_t kGridMaxCells = 512;
  static constexpr std::size_t kGridAxisCells = 8;  // cube root of kGridMaxCells
  static_assert(kGridAxisCells * kGridAxisCells * kGridAxisCells <= kGridMaxCells, "grid axis cells");

  enum class Phase : std::uint8_t {
    kIdle,
    kSample,
    kSortNodes,
    kConnect,
    kConnectStart,
    kConnectGoal,
    kSearchInit,
    kSearch,
    kRefineInit,
    kShortcut,
    kPattern,
    kDone,
  };

 public:
  // constexpr and all-zero: a planner with static storage needs no static
  // constructor and lives in .bss. It is large (see sizeof): give it static
  // storage, never put it on a task stack.
  constexpr Planner() noexcept = default;

  // Validates and stores world and configuration; drops the roadmap (the next
  // plan builds it). Cost O(1) plus the world copy.
  PlanStatus reset(const WorldType& world, const PlannerConfig& config) noexcept {
    phase_ = Phase::kIdle;
    roadmap_ready_ = false;
    build_started_ = false;
    query_valid_ = false;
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
    if (config.samples > MaxNodes) {
      configured_ = false;
      result_.status = PlanStatus::kCapacityExhausted;
      count_fault(result_.status);
      return result_.status;
    }
    world_ = world;
    config_ = config;
    configured_ = true;
    result_.status = PlanStatus::kNotStarted;
    return result_.status;
  }

  // World update. Same terrain (box, clearance, peaks): nodes inside new no-fly
  // zones are disabled (re-enabled when a zone goes away) and only the cached
  // edge verdicts whose segment touches a changed zone are dropped. Different
  // terrain: the roadmap is rebuilt by the next plan. Cost O(nodes * edges *
  // changed zones). A plan in progress is abandoned.
  PlanStatus update_world(const WorldType& world) noexcept {
    if (!configured_) {
      return PlanStatus::kInvalidConfig;
    }
    const WorldStatus ws = world.validate();
    if (ws != WorldStatus::kOk) {
      // The old world and roadmap stay in force.
      result_.clear();
      result_.status = PlanStatus::kInvalidWorld;
      result_.world_status = ws;
      count_fault(result_.status);
      return result_.status;
    }
    phase_ = Phase::kIdle;
    query_valid_ = false;
    if (!world_.same_terrain(world) || !roadmap_ready_) {
      world_ = world;
      roadmap_ready_ = false;
      build_started_ = false;
      result_.status = PlanStatus::kNotStarted;
      return PlanStatus::kOk;
    }
    // Zones in exactly one of the two worlds (compared by value).
    std::array<NoFlyZone, 2 * MaxNoFly> changed{};
    std::size_t n_changed = 0;
    collect_zone_difference(world_, world, changed, n_changed);
    collect_zone_difference(world, world_, changed, n_changed);
    world_ = world;
    if (n_changed > 0) {
      const double m = config_.clearance_margin_m;
      for (std::size_t u = 0; u < node_count_; ++u) {
        disabled_[u] = world_.in_no_fly(node_pos(static_cast<NodeId>(u)), m) ? 1U : 0U;
      }
      for (std::size_t u = 0; u < node_count_; ++u) {
        const Vec3 a = node_pos(static_cast<NodeId>(u));
        for (std::size_t k = 0; k < deg_[u]; ++k) {
          std::uint8_t& c = ecache_[u * K + k];
          if (c != kEdgeUnknown && touches_any(a, node_pos(adj_[u * K + k]), changed, n_changed)) {
            c = kEdgeUnknown;
          }
        }
      }
    }
    result_.status = PlanStatus::kNotStarted;
    return PlanStatus::kOk;
  }

  // Starts a plan. Invalid input is reported at once (the status is final and
  // step() returns kDone). Cost O(1) (start/goal are classified: a few exps).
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
    if (query.has_start_heading && !detail::finite(query.start_heading_rad)) {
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
    const bool same_limits_as_before = query_valid_ && same_limits(limits, query_limits_);
    const bool same_start = query_valid_ && query.start_m == query_.start_m &&
                            query.has_start_heading == query_.has_start_heading &&
                            (!query.has_start_heading || query.start_heading_rad == query_.start_heading_rad);
    const bool same_goal = query_valid_ && query.goal_m == query_.goal_m;
    query_ = query;
    query_limits_ = limits;
    query_min_segment_m_ = limits.min_segment_m;
    start_slack_ = slack_at(query.start_m);
    goal_slack_ = slack_at(query.goal_m);
    if (query.has_start_heading) {
      heading_x_ = det::cos(query.start_heading_rad);
      heading_y_ = det::sin(query.start_heading_rad);
    }
    result_.status = PlanStatus::kRunning;
    if (!roadmap_ready_) {
      if (!build_started_) {
        start_build(limits);
      }
      phase_ = build_phase_;
      reconnect_start_ = true;
      reconnect_goal_ = true;
    } else {
      reconnect_start_ = !(same_start && same_limits_as_before);
      reconnect_goal_ = !(same_goal && same_limits_as_before);
      phase_ = reconnect_start_ ? Phase::kConnectStart : (reconnect_goal_ ? Phase::kConnectGoal : Phase::kSearchInit);
    }
    if (reconnect_start_ || reconnect_goal_) {
      query_valid_ = false;  // set again once the connections are rebuilt
    }
    return result_.status;
  }

  // Runs the plan for at least `budget_ops` operations (or to completion) and
  // returns kDone when result() is final. Units of work are small and
  // bounded: one sampling attempt, one node's connection, one A* expansion,
  // one refinement move.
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
  [[nodiscard]] bool roadmap_ready() const noexcept { return roadmap_ready_; }
  [[nodiscard]] std::size_t node_count() const noexcept { return node_count_; }
  [[nodiscard]] const WorldType& world() const noexcept { return world_; }
  [[nodiscard]] const PlannerConfig& config() const noexcept { return config_; }
  [[nodiscard]] double connect_min_m() const noexcept { return conn_min_m_; }
  [[nodiscard]] double connect_max_m() const noexcept { return conn_max_m_; }
  [[nodiscard]] Vec3 node(std::size_t i) const noexcept { return node_pos(static_cast<NodeId>(i)); }
  [[nodiscard]] std::size_t out_degree(std::size_t i) const noexcept { return deg_[i]; }
  // k-th outgoing edge of node i (k < out_degree(i)): the other node's index.
  [[nodiscard]] std::size_t neighbor(std::size_t i, std::size_t k) const noexcept { return adj_[i * K + k]; }

 private:
  static constexpr std::size_t kMaxUnitsPerStep = 100000000;
  static constexpr std::size_t kMaxStepsPerPlan = 1000000;

  // ---------------------------------------------------------------- setup
  static bool config_valid(const PlannerConfig& c) noexcept {
    return c.samples >= 1 && c.attempts_per_sample >= 1 && detail::finite(c.connect_min_m) && c.connect_min_m >= 0.0 &&
           detail::finite(c.connect_max_m) && c.connect_max_m >= 0.0 &&
           (c.connect_max_m == 0.0 || c.connect_max_m > c.connect_min_m) && detail::finite(c.connect_max_factor) &&
           c.connect_max_factor > 1.0 && c.connect_max_factor <= 10.0 && detail::finite(c.connect_climb_weight) &&
           c.connect_climb_weight >= 1.0 && c.connect_climb_weight <= 10.0 && detail::finite(c.clearance_margin_m) &&
           c.clearance_margin_m >= 0.0 && detail::finite(c.refine_initial_step_m) && c.refine_initial_step_m > 0.0 &&
           detail::finite(c.refine_min_step_m) && c.refine_min_step_m > 0.0 &&
           (c.refine_directions == 0 || c.refine_directions == 6 || c.refine_directions == 14 ||
            c.refine_directions == 26) &&
           detail::finite(c.refine_step_factor) && c.refine_step_factor >= 0.1 && c.refine_step_factor <= 0.9 &&
           c.refine_min_step_m <= c.refine_initial_step_m && c.work_budget_ops > 0;
  }

  PlanStatus finish(PlanStatus s) noexcept {
    result_.status = s;
    result_.work = work_;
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
    const bool have_route =
        phase_ == Phase::kRefineInit || phase_ == Phase::kShortcut || phase_ == Phase::kPattern;
    if (have_route) {
      keep_best_of_perturbation();
      publish_route(false);
    }
    finish(PlanStatus::kWorkBudgetExhausted);
  }

  // During a perturbation round the current route may be longer than the
  // best one kept aside: publish whichever is shorter.
  void keep_best_of_perturbation() noexcept {
    if (perturb_active_) {
      perturb_active_ = false;
      if (!(total_m_ < best_total_m_ - kMinGainM)) {
        restore_best();
      }
    }
  }

  double slack_at(const Vec3& p) const noexcept {
    return p.z() - world_.terrain_m(p.x(), p.y()) - (world_.clearance_m() + config_.clearance_margin_m);
  }

  void start_build(const Limits& limits) noexcept {
    build_started_ = true;
    conn_min_m_ = config_.connect_min_m > 0.0 ? config_.connect_min_m : limits.min_segment_m;
    conn_max_m_ = config_.connect_max_m > 0.0 ? config_.connect_max_m : conn_min_m_ * config_.connect_max_factor;
    if (conn_max_m_ <= conn_min_m_) {
      conn_max_m_ = conn_min_m_ * 1.5;
    }
    sampler_.reset(config_.sampler, config_.seed);
    node_count_ = 0;
    attempts_ = 0;
    connect_next_ = 0;
    build_phase_ = Phase::kSample;
  }

  // ---------------------------------------------------------------- dispatch
  void run_unit() noexcept {
    switch (phase_) {
      case Phase::kSample: unit_sample(); break;
      case Phase::kSortNodes: unit_sort_nodes(); break;
      case Phase::kConnect: unit_connect(); break;
      case Phase::kConnectStart: unit_connect_start(); break;
      case Phase::kConnectGoal: unit_connect_goal(); break;
      case Phase::kSearchInit: unit_search_init(); break;
      case Phase::kSearch: unit_search(); break;
      case Phase::kRefineInit: unit_refine_init(); break;
      case Phase::kShortcut: unit_shortcut(); break;
      case Phase::kPattern: unit_pattern(); break;
      case Phase::kIdle:
      case Phase::kDone: break;
    }
  }

  // ---------------------------------------------------------------- roadmap
  void unit_sample() noexcept {
    const std::size_t max_attempts = static_cast<std::size_t>(config_.samples) * config_.attempts_per_sample;
    if (node_count_ >= config_.samples || attempts_ >= max_attempts) {
      phase_ = build_phase_ = Phase::kSortNodes;
      return;
    }
    ++attempts_;
    ++work_.samples_drawn;
    double u = 0.0;
    double v = 0.0;
    double w = 0.0;
    sampler_.next(u, v, w);
    const Box& b = world_.box();
    // Stored as float (node positions need ~1 mm, float gives < 0.5 mm in an
    // 8 km box); validity is decided on the float-rounded point in double.
    const float fx = static_cast<float>(b.x_min_m + u * (b.x_max_m - b.x_min_m));
    const float fy = static_cast<float>(b.y_min_m + v * (b.y_max_m - b.y_min_m));
    const float fz = static_cast<float>(b.z_min_m + w * (b.z_max_m - b.z_min_m));
    const Vec3 p(static_cast<double>(fx), static_cast<double>(fy), static_cast<double>(fz));
    work_.ops += 1 + world_.peaks().size();
    ++work_.terrain_evals;
    if (world_.classify(p, config_.clearance_margin_m) != PointFault::kNone) {
      return;
    }
    nx_[node_count_] = fx;
    ny_[node_count_] = fy;
    nz_[node_count_] = fz;
    ++node_count_;
    ++work_.nodes_accepted;
  }

  // Sorts nodes by grid cell (counting sort) so that every cell's nodes are a
  // contiguous index range. One unit, O(nodes + cells).
  void unit_sort_nodes() noexcept {
    const Box& b = world_.box();
    // Cells of half the connection radius: the scan then follows the
    // ball closely; coarser when the box would need more than kGridMaxCells.
    double cell = conn_max_m_ / 2.0;
    for (std::size_t guard = 0; guard < 64; ++guard) {
      gx_ = cells_along(b.x_max_m - b.x_min_m, cell);
      gy_ = cells_along(b.y_max_m - b.y_min_m, cell);
      gz_ = cells_along(b.z_max_m - b.z_min_m, cell);
      if (gx_ * gy_ * gz_ <= kGridMaxCells) {
        break;
      }
      cell *= 1.25;
    }
    if (gx_ * gy_ * gz_ > kGridMaxCells) {
      // The bounded coarsening above fails when the box is more than ~1e6
      // connection radii across (a tiny radius from the configuration): size
      // the cells directly from the longest extent, kGridAxisCells - 1 cells
      // of it per axis (plus the partial one), which always fits.
      const double ex = b.x_max_m - b.x_min_m;
      const double ey = b.y_max_m - b.y_min_m;
      const double ez = b.z_max_m - b.z_min_m;
      const double longest = ex > ey ? (ex > ez ? ex : ez) : (ey > ez ? ey : ez);
      cell = longest / static_cast<double>(kGridAxisCells - 1);
      gx_ = cells_along(ex, cell);
      gy_ = cells_along(ey, cell);
      gz_ = cells_along(ez, cell);
    }
    if (!(gx_ * gy_ * gz_ <= kGridMaxCells)) {
      // Unreachable for a validated box; never index past cell_start_.
      gx_ = gy_ = gz_ = 1;
      build_started_ = false;  // the next plan starts the build again
      finish(PlanStatus::kCapacityExhausted);
      return;
    }
    cell_m_ = cell;
    const std::size_t ncells = gx_ * gy_ * gz_;
    for (std::size_t c = 0; c <= ncells; ++c) {
      cell_start_[c] = 0;
    }
    for (std::size_t i = 0; i < node_count_; ++i) {
      scratch_cell_[i] = static_cast<std::uint16_t>(cell_of(nx_[i], ny_[i], nz_[i]));
      ++cell_start_[scratch_cell_[i] + 1U];
    }
    for (std::size_t c = 0; c < ncells; ++c) {
      cell_start_[c + 1] = static_cast<std::uint16_t>(cell_start_[c + 1] + cell_start_[c]);
    }
    // Stable placement into the scratch copy, then copy back.
    std::array<std::uint16_t, kGridMaxCells + 1> fill{};
    for (std::size_t c = 0; c < ncells; ++c) {
      fill[c] = cell_start_[c];
    }
    for (std::size_t i = 0; i < node_count_; ++i) {
      const std::uint16_t dst = fill[scratch_cell_[i]]++;
      sx_[dst] = nx_[i];
      sy_[dst] = ny_[i];
      sz_[dst] = nz_[i];
    }
    for (std::size_t i = 0; i < node_count_; ++i) {
      nx_[i] = sx_[i];
      ny_[i] = sy_[i];
      nz_[i] = sz_[i];
      slack_[i] = slack_at(node_pos(static_cast<NodeId>(i)));
      disabled_[i] = 0;
      deg_[i] = 0;
    }
    work_.ops += node_count_ * (1 + world_.peaks().size()) + ncells;
    work_.terrain_evals += static_cast<std::uint32_t>(node_count_);
    connect_next_ = 0;
    phase_ = build_phase_ = Phase::kConnect;
  }

  // Capped just above the grid's capacity, so that the product of three
  // stays far from overflow on a 32-bit size_t (513^3 < 2^28).
  static std::size_t cells_along(double extent_m, double cell_m) noexcept {
    const double n = extent_m / cell_m;
    if (!(n < static_cast<double>(kGridMaxCells))) {
      return kGridMaxCells + 1;
    }
    const auto c = static_cast<std::size_t>(n) + 1U;
    return c;
  }

  std::size_t axis_cell(double v, double lo, std::size_t n) const noexcept {
    const double rel = (v - lo) / cell_m_;
    if (!(rel > 0.0)) {
      return 0;
    }
    const auto c = static_cast<std::size_t>(rel);
    return c >= n ? n - 1 : c;
  }

  // Distance from coordinate q (relative to the box minimum) to cell c's slab.
  double slab_distance(double q, std::size_t c) const noexcept {
    const double lo = static_cast<double>(c) * cell_m_;
    const double hi = lo + cell_m_;
    return q < lo ? lo - q : (q > hi ? q - hi : 0.0);
  }

  std::size_t cell_of(float x, float y, float z) const noexcept {
    const Box& b = world_.box();
    const std::size_t cx = axis_cell(static_cast<double>(x), b.x_min_m, gx_);
    const std::size_t cy = axis_cell(static_cast<double>(y), b.y_min_m, gy_);
    const std::size_t cz = axis_cell(static_cast<double>(z), b.z_min_m, gz_);
    return (cz * gy_ + cy) * gx_ + cx;
  }

  // Keeps the `cap` nearest candidates (ties by index) in a small sorted list.
  struct Nearest {
    std::array<float, KQ> d2{};
    std::array<NodeId, KQ> id{};
    std::size_t n = 0;
    std::size_t cap = K;
    // Offers must come in increasing node order: then "strictly nearer"
    // also breaks distance ties by the lower index.
    void offer(float dist2, NodeId node) noexcept {
      if (n == cap && !(dist2 < d2[n - 1])) {
        return;
      }
      std::size_t pos = n < cap ? n : cap - 1;
      while (pos > 0 && dist2 < d2[pos - 1]) {
        d2[pos] = d2[pos - 1];
        id[pos] = id[pos - 1];
        --pos;
      }
      d2[pos] = dist2;
      id[pos] = node;
      if (n < cap) {
        ++n;
      }
    }
  };

  // Connection (one unit per node u): the distances to every node in the
  // neighbouring cells go into a scratch list; when more than EdgesPerNode
  // lie in the annulus, the EdgesPerNode nearest are selected (by distance,
  // ties by index: a strict total order, so the chosen set and its sorted order
  // do not depend on the selection algorithm). Slots are stored nearest first.
  struct Candidate {
    float d2;
    NodeId id;
  };
  struct CandLess {
    bool operator()(const Candidate& a, const Candidate& b) const noexcept {
      return a.d2 < b.d2 || (a.d2 == b.d2 && a.id < b.id);
    }
  };

  void unit_connect() noexcept {
    if (connect_next_ >= node_count_) {
      roadmap_ready_ = true;
      build_phase_ = Phase::kIdle;
      phase_ = Phase::kConnectStart;
      return;
    }
    const std::size_t u = connect_next_++;
    const Box& b = world_.box();
    const auto lo2 = static_cast<float>(conn_min_m_ * conn_min_m_);
    const auto hi2 = static_cast<float>(conn_max_m_ * conn_max_m_);
    const auto zw2 = static_cast<float>(config_.connect_climb_weight * config_.connect_climb_weight);
    const float px = nx_[u];
    const float py = ny_[u];
    const float pz = nz_[u];
    std::size_t examined = 0;
    std::size_t n = 0;
    // Rows (y, z) of cells that intersect the ball of radius connect_max, and
    // in each row only the x cells the ball reaches (exact point-to-slab
    // distances), so the scan is close to the ball's volume.
    const double r = conn_max_m_;
    const double qx = static_cast<double>(px) - b.x_min_m;
    const double qy = static_cast<double>(py) - b.y_min_m;
    const double qz = static_cast<double>(pz) - b.z_min_m;
    const std::size_t z0 = axis_cell(static_cast<double>(pz) - r, b.z_min_m, gz_);
    const std::size_t z1 = axis_cell(static_cast<double>(pz) + r, b.z_min_m, gz_);
    const std::size_t y0 = axis_cell(static_cast<double>(py) - r, b.y_min_m, gy_);
    const std::size_t y1 = axis_cell(static_cast<double>(py) + r, b.y_min_m, gy_);
    for (std::size_t z = z0; z <= z1; ++z) {
      const double ddz = slab_distance(qz, z);
      for (std::size_t y = y0; y <= y1; ++y) {
        const double ddy = slab_distance(qy, y);
        const double rem2 = r * r - ddz * ddz - ddy * ddy;
        if (rem2 < 0.0) {
          continue;
        }
        const double rem = std::sqrt(rem2);
        const std::size_t x0 = axis_cell(qx - rem + b.x_min_m, b.x_min_m, gx_);
        const std::size_t x1 = axis_cell(qx + rem + b.x_min_m, b.x_min_m, gx_);
        // Cells x0..x1 of one row are contiguous in the sorted node order.
        const std::size_t row = (z * gy_ + y) * gx_;
        const std::size_t i0 = cell_start_[row + x0];
        const std::size_t i1 = cell_start_[row + x1 + 1];
        examined += i1 - i0;
        // Branch-free append: the annulus test is unpredictable (about a third
        // of the pairs pass), so a branch here would mispredict constantly.
        // u itself has d2 = 0 < lo2 (lo2 > 0), so it never counts.
        for (std::size_t i = i0; i < i1; ++i) {
          const float dx = nx_[i] - px;
          const float dy = ny_[i] - py;
          const float dz = nz_[i] - pz;
          const float h2 = dx * dx + dy * dy;
          const float z2 = dz * dz;
          const float d2 = h2 + z2;
          // Ranked by a distance that weighs height differences more, so a
          // node's edges favour gentle climbs (steep edges are rarely flyable).
          cand_buf_[n] = Candidate{h2 + zw2 * z2, static_cast<NodeId>(i)};
          n += static_cast<std::size_t>((d2 >= lo2) & (d2 <= hi2));
        }
      }
    }
    std::size_t out = 0;
    const float rank_lo = lo2;
    const float rank_hi = hi2 * zw2;
    if (n <= K) {
      for (std::size_t k = 0; k < n; ++k) {
        adj_[u * K + out++] = cand_buf_[k].id;
      }
    } else {
      // Select the K nearest by (distance, index) in O(n): a histogram of the
      // squared distances finds the bin that holds the K-th; everything below
      // it is taken in scan order, and the few needed from that bin are picked
      // exactly (a strict total order, so the result is unique).
      constexpr std::size_t kBins = 32;
      std::array<std::uint16_t, kBins> count{};
      const float scale = static_cast<float>(kBins) / (rank_hi - rank_lo);
      auto bin_of = [&](float d2) {
        const float rel = (d2 - rank_lo) * scale;
        const auto bi = static_cast<std::size_t>(rel > 0.0F ? rel : 0.0F);
        return bi < kBins ? bi : kBins - 1;
      };
      for (std::size_t k = 0; k < n; ++k) {
        ++count[bin_of(cand_buf_[k].d2)];
      }
      std::size_t edge_bin = kBins - 1;
      std::size_t below = 0;
      for (std::size_t bi = 0; bi < kBins; ++bi) {
        if (below + count[bi] >= K) {
          edge_bin = bi;
          break;
        }
        below += count[bi];
      }
      const std::size_t need = K - below;
      Nearest pick;
      pick.cap = need;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t bi = bin_of(cand_buf_[k].d2);
        if (bi < edge_bin) {
          adj_[u * K + out++] = cand_buf_[k].id;
        } else if (bi == edge_bin) {
          pick.offer(cand_buf_[k].d2, cand_buf_[k].id);
        }
      }
      for (std::size_t k = 0; k < pick.n; ++k) {
        adj_[u * K + out++] = pick.id[k];
      }
    }
    n = out;
    deg_[u] = static_cast<std::uint8_t>(n);
    for (std::size_t k = 0; k < n; ++k) {
      ecache_[u * K + k] = kEdgeUnknown;
    }
    work_.edges_stored += static_cast<std::uint32_t>(n);
    work_.pairs_examined += static_cast<std::uint32_t>(examined);
    work_.ops += examined + 1;
  }

  void unit_connect_start() noexcept {
    Nearest best;
    best.cap = KQ;
    const auto sx = static_cast<float>(query_.start_m.x());
    const auto sy = static_cast<float>(query_.start_m.y());
    const auto sz = static_cast<float>(query_.start_m.z());
    query_scan(sx, sy, sz, best, true);
    start_deg_ = 0;
    // The goal itself when it is in reach.
    const double dg = (query_.goal_m - query_.start_m).norm();
    if (dg >= query_min_segment_m_ && dg <= query_max_m() && segment_limits_ok(query_.start_m, query_.goal_m, dg) &&
        start_turn_ok(query_.goal_m)) {
      start_nbr_[start_deg_] = kGoalNode;
      scache_[start_deg_] = kEdgeUnknown;
      ++start_deg_;
    }
    for (std::size_t k = 0; k < best.n && start_deg_ < KQ; ++k) {
      start_nbr_[start_deg_] = best.id[k];
      scache_[start_deg_] = kEdgeUnknown;
      ++start_deg_;
    }
    work_.query_edges += static_cast<std::uint32_t>(start_deg_);
    phase_ = reconnect_goal_ ? Phase::kConnectGoal : Phase::kSearchInit;
    if (!reconnect_goal_) {
      query_valid_ = true;
    }
  }

  void unit_connect_goal() noexcept {
    Nearest best;
    best.cap = KQ;
    const auto gx = static_cast<float>(query_.goal_m.x());
    const auto gy = static_cast<float>(query_.goal_m.y());
    const auto gz = static_cast<float>(query_.goal_m.z());
    query_scan(gx, gy, gz, best, false);
    for (std::size_t u = 0; u < node_count_; ++u) {
      goal_link_[u] = kNoGoalLink;
    }
    goal_deg_ = best.n;
    for (std::size_t k = 0; k < best.n; ++k) {
      goal_nbr_[k] = best.id[k];
      gcache_[k] = kEdgeUnknown;
      goal_link_[best.id[k]] = static_cast<std::uint8_t>(k);
    }
    work_.query_edges += static_cast<std::uint32_t>(goal_deg_);
    work_.ops += node_count_;
    phase_ = Phase::kSearchInit;
    query_valid_ = true;
  }

  // Start/goal use the current minimum segment as the inner radius and a
  // wider outer radius, and keep only connections that the current limits
  // allow (minimum length, climb, and for the start the turn from its
  // heading): they are query-specific anyway and rebuilt whenever the start,
  // goal, heading or limits change, so their slots are not wasted on edges
  // the search would reject (in flight the start always has a heading, which
  // rules out most directions).
  double query_max_m() const noexcept { return conn_max_m_ * 1.25; }

  void query_scan(float px, float py, float pz, Nearest& best, bool is_start) noexcept {
    const auto lo2 = static_cast<float>(query_min_segment_m_ * query_min_segment_m_);
    const double hi = query_max_m();
    const auto hi2 = static_cast<float>(hi * hi);
    const Vec3& q = is_start ? query_.start_m : query_.goal_m;
    for (std::size_t i = 0; i < node_count_; ++i) {
      const float dx = nx_[i] - px;
      const float dy = ny_[i] - py;
      const float dz = nz_[i] - pz;
      const float d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= lo2 && d2 <= hi2 && disabled_[i] == 0U) {
        const Vec3 n = node_pos(static_cast<NodeId>(i));
        const double len = (n - q).norm();
        const bool ok = is_start ? (segment_limits_ok(q, n, len) && start_turn_ok(n)) : segment_limits_ok(n, q, len);
        if (ok) {
          best.offer(d2, static_cast<NodeId>(i));
        }
      }
    }
    work_.pairs_examined += static_cast<std::uint32_t>(node_count_);
    work_.ops += node_count_ + 1;
  }

  // ---------------------------------------------------------------- geometry
  Vec3 node_pos(NodeId n) const noexcept {
    if (n == kStartNode) {
      return query_.start_m;
    }
    if (n == kGoalNode) {
      return query_.goal_m;
    }
    return Vec3(static_cast<double>(nx_[n]), static_cast<double>(ny_[n]), static_cast<double>(nz_[n]));
  }
  double node_slack(NodeId n) const noexcept {
    if (n == kStartNode) {
      return start_slack_;
    }
    if (n == kGoalNode) {
      return goal_slack_;
    }
    return slack_[n];
  }

  // Segment limits that need no terrain: minimum length and climb.
  bool segment_limits_ok(const Vec3& a, const Vec3& b, double len) const noexcept {
    if (!(len >= limits_.min_segment_m())) {
      return false;
    }
    const double dx = b.x() - a.x();
    const double dy = b.y() - a.y();
    const double dz = b.z() - a.z();
    const double h = std::sqrt(dx * dx + dy * dy);
    return std::fabs(dz) <= limits_.tan_climb(a.z(), b.z()) * h;
  }

  // The search accumulates lengths in float (~1e-7 relative); it keeps this
  // much below the range so that the exact length of its route fits too.
  double search_range_m() const noexcept { return limits_.range_m() * (1.0 - 1e-6) - 1.0; }

  // Turn at b between (a,b) and (b,c): the change of horizontal heading.
  bool turn_ok(const Vec3& a, const Vec3& b, const Vec3& c) const noexcept {
    const double ux = b.x() - a.x();
    const double uy = b.y() - a.y();
    const double vx = c.x() - b.x();
    const double vy = c.y() - b.y();
    const double n = std::sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
    if (!(n > 0.0)) {
      return false;
    }
    return ux * vx + uy * vy >= limits_.cos_turn(b.z()) * n;
  }

  // Turn at the start between the given heading and the first segment.
  bool start_turn_ok(const Vec3& first) const noexcept {
    if (!query_.has_start_heading) {
      return true;
    }
    const double vx = first.x() - query_.start_m.x();
    const double vy = first.y() - query_.start_m.y();
    const double n = std::sqrt(vx * vx + vy * vy);
    if (!(n > 0.0)) {
      return false;
    }
    return heading_x_ * vx + heading_y_ * vy >= limits_.cos_turn(query_.start_m.z()) * n;
  }

  SegmentVerdict certify(const Vec3& a, const Vec3& b, double slack_a, double slack_b, double* probe_t = nullptr) noexcept {
    CertifyStats st;
    const double c = world_.clearance_m() + config_.clearance_margin_m;
    const SegmentVerdict v =
        certify_segment(world_, a, b, slack_a, slack_b, c, config_.clearance_margin_m, st, probe_t ? *probe_t : -1.0);
    if (probe_t != nullptr) {
      *probe_t = st.t_worst;
    }
    work_.terrain_evals += st.terrain_evals;
    work_.bound_evals += st.bound_evals;
    const std::size_t np = world_.peaks().size();
    work_.ops += 1 + world_.no_fly().size() + st.intervals + (st.terrain_evals + st.bound_evals) * np;
    return v;
  }

  // ---------------------------------------------------------------- search
  NodeId head_of(StateId s) const noexcept {
    if (s < kStartBase) {
      return adj_[s];
    }
    if (s < kGoalBase) {
      return start_nbr_[s - kStartBase];
    }
    return kGoalNode;
  }
  NodeId tail_of(StateId s) const noexcept {
    if (s < kStartBase) {
      return static_cast<NodeId>(s / K);
    }
    if (s < kGoalBase) {
      return kStartNode;
    }
    return goal_nbr_[s - kGoalBase];
  }
  float key_of(StateId s) const noexcept {
    const NodeId h = head_of(s);
    return g_[s] + (h == kGoalNode ? 0.0F : h_[h]);
  }
  bool heap_less(StateId a, StateId b) const noexcept {
    const float ka = key_of(a);
    const float kb = key_of(b);
    return ka < kb || (ka == kb && a < b);
  }
  void heap_swap(std::size_t i, std::size_t j) noexcept {
    const StateId t = heap_[i];
    heap_[i] = heap_[j];
    heap_[j] = t;
    hpos_[heap_[i]] = static_cast<std::uint16_t>(i);
    hpos_[heap_[j]] = static_cast<std::uint16_t>(j);
  }
  void sift_up(std::size_t i) noexcept {
    for (std::size_t guard = 0; guard < 32 && i > 0; ++guard) {
      const std::size_t p = (i - 1) / 2;
      if (!heap_less(heap_[i], heap_[p])) {
        break;
      }
      heap_swap(i, p);
      i = p;
    }
  }
  void sift_down(std::size_t i) noexcept {
    for (std::size_t guard = 0; guard < 32; ++guard) {
      const std::size_t l = 2 * i + 1;
      if (l >= heap_size_) {
        break;
      }
      std::size_t m = l;
      if (l + 1 < heap_size_ && heap_less(heap_[l + 1], heap_[l])) {
        m = l + 1;
      }
      if (!heap_less(heap_[m], heap_[i])) {
        break;
      }
      heap_swap(i, m);
      i = m;
    }
  }
  void relax(StateId s, float g, StateId parent) noexcept {
    const std::uint16_t pos = hpos_[s];
    if (pos == kClosed) {
      return;
    }
    if (pos == kUnseen) {
      g_[s] = g;
      parent_[s] = parent;
      heap_[heap_size_] = s;
      hpos_[s] = static_cast<std::uint16_t>(heap_size_);
      ++heap_size_;
      sift_up(heap_size_ - 1);
      ++work_.search_pushes;
      ++work_.ops;
      return;
    }
    if (g < g_[s]) {
      g_[s] = g;
      parent_[s] = parent;
      sift_up(pos);
      ++work_.search_pushes;
      ++work_.ops;
    }
  }
  StateId pop() noexcept {
    const StateId top = heap_[0];
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[heap_size_];
      hpos_[heap_[0]] = 0;
      sift_down(0);
    }
    hpos_[top] = kClosed;
    return top;
  }

  void unit_search_init() noexcept {
    const Vec3& goal = query_.goal_m;
    for (std::size_t u = 0; u < node_count_; ++u) {
      const double dx = static_cast<double>(nx_[u]) - goal.x();
      const double dy = static_cast<double>(ny_[u]) - goal.y();
      const double dz = static_cast<double>(nz_[u]) - goal.z();
      // Rounded down so that the float heuristic stays admissible.
      h_[u] = std::nextafter(static_cast<float>(std::sqrt(dx * dx + dy * dy + dz * dz)), 0.0F);
    }
    for (std::size_t s = 0; s < kStates; ++s) {
      hpos_[s] = kUnseen;
    }
    heap_size_ = 0;
    work_.ops += node_count_ + kStates / 64;
    const Vec3& start = query_.start_m;
    for (std::size_t k = 0; k < start_deg_; ++k) {
      if (scache_[k] == kEdgeBlocked) {
        continue;
      }
      const NodeId v = start_nbr_[k];
      if (v != kGoalNode && disabled_[v] != 0U) {
        continue;
      }
      const Vec3 p = node_pos(v);
      const double len = (p - start).norm();
      if (!segment_limits_ok(start, p, len) || !start_turn_ok(p)) {
        continue;
      }
      const double h = v == kGoalNode ? 0.0 : static_cast<double>(h_[v]);
      if (len + h > search_range_m()) {
        continue;
      }
      relax(static_cast<StateId>(kStartBase + k), static_cast<float>(len), kNoState);
    }
    phase_ = Phase::kSearch;
  }

  // Validates the edge of state s (lazy, cached). Returns true when clear.
  bool validate_state_edge(StateId s) noexcept {
    std::uint8_t* cache;
    if (s < kStartBase) {
      cache = &ecache_[s];
    } else if (s < kGoalBase) {
      cache = &scache_[s - kStartBase];
    } else {
      cache = &gcache_[s - kGoalBase];
    }
    if (*cache != kEdgeUnknown) {
      ++work_.cache_hits;
      return *cache == kEdgeClear;
    }
    const NodeId t = tail_of(s);
    const NodeId h = head_of(s);
    const SegmentVerdict v = certify(node_pos(t), node_pos(h), node_slack(t), node_slack(h));
    ++work_.edges_checked;
    const std::uint8_t verdict = v == SegmentVerdict::kClear ? kEdgeClear : kEdgeBlocked;
    if (verdict == kEdgeBlocked) {
      ++work_.edges_blocked;
    }
    *cache = verdict;
    if (s < kStartBase) {
      // The reverse edge shares the verdict.
      for (std::size_t k = 0; k < deg_[h]; ++k) {
        if (adj_[h * K + k] == t) {
          ecache_[h * K + k] = verdict;
          break;
        }
      }
    }
    return verdict == kEdgeClear;
  }

  void unit_search() noexcept {
    if (heap_size_ == 0) {
      finish(PlanStatus::kNoRoute);
      return;
    }
    const StateId s = pop();
    ++work_.ops;
    if (!validate_state_edge(s)) {
      return;
    }
    const NodeId v = head_of(s);
    if (v == kGoalNode) {
      reconstruct(s);
      return;
    }
    ++work_.search_expansions;
    const Vec3 prev = node_pos(tail_of(s));
    const Vec3 cur = node_pos(v);
    const float g = g_[s];
    const double range = search_range_m();
    const std::size_t base = static_cast<std::size_t>(v) * K;
    for (std::size_t k = 0; k < deg_[v]; ++k) {
      const auto ns = static_cast<StateId>(base + k);
      const NodeId w = adj_[base + k];
      if (hpos_[ns] == kClosed || ecache_[ns] == kEdgeBlocked || disabled_[w] != 0U) {
        continue;
      }
      const Vec3 nxt = node_pos(w);
      const double len = (nxt - cur).norm();
      if (!segment_limits_ok(cur, nxt, len) || !turn_ok(prev, cur, nxt)) {
        continue;
      }
      const float ng = g + static_cast<float>(len);
      if (static_cast<double>(ng) + static_cast<double>(h_[w]) > range) {
        continue;
      }
      relax(ns, ng, s);
    }
    work_.ops += deg_[v];
    if (goal_link_[v] != kNoGoalLink) {
      const std::size_t j = goal_link_[v];
      const auto ns = static_cast<StateId>(kGoalBase + j);
      if (gcache_[j] != kEdgeBlocked && hpos_[ns] != kClosed) {
        const Vec3& goal = query_.goal_m;
        const double len = (goal - cur).norm();
        if (segment_limits_ok(cur, goal, len) && turn_ok(prev, cur, goal)) {
          const float ng = g + static_cast<float>(len);
          if (static_cast<double>(ng) <= range) {
            relax(ns, ng, s);
          }
        }
      }
    }
  }

  void reconstruct(StateId terminal) noexcept {
    // Walk back to the start state; bounded by the number of states.
    std::size_t len = 0;
    StateId s = terminal;
    for (std::size_t guard = 0; guard < kStates && s != kNoState; ++guard) {
      ++len;
      s = parent_[s];
    }
    if (s != kNoState) {
      finish(PlanStatus::kNoRoute);  // cannot happen: parents form a tree
      return;
    }
    const std::size_t count = len + 1;
    if (count > MaxWaypoints) {
      finish(PlanStatus::kCapacityExhausted);
      return;
    }
    wp_count_ = count;
    s = terminal;
    for (std::size_t i = count - 1; i >= 1; --i) {
      const NodeId h = head_of(s);
      wp_[i] = node_pos(h);
      wslack_[i] = node_slack(h);
      s = parent_[s];
    }
    wp_[0] = query_.start_m;
    wslack_[0] = start_slack_;
    phase_ = config_.refine ? Phase::kRefineInit : Phase::kDone;
    if (!config_.refine) {
      publish_route(false);  // the roadmap route as found (refinement disabled)
      finish(PlanStatus::kOk);
    }
  }

  // ---------------------------------------------------------------- refinement
  double seg_len(std::size_t i) const noexcept { return (wp_[i + 1] - wp_[i]).norm(); }

  void recompute_lengths() noexcept {
    total_m_ = 0.0;
    for (std::size_t i = 0; i + 1 < wp_count_; ++i) {
      seglen_[i] = seg_len(i);
      total_m_ += seglen_[i];
      probe_[i] = -1.0;
    }
  }

  void unit_refine_init() noexcept {
    recompute_lengths();
    sc_i_ = 0;
    sc_j_ = wp_count_ - 1;
    refine_candidates_ = 0;
    insert_rounds_done_ = 0;
    perturb_active_ = false;
    perturb_saved_ = false;
    start_pattern(config_.refine_initial_step_m);
    phase_ = Phase::kShortcut;
    ++work_.ops;
  }

  // Can waypoints i..j be joined by one segment (dropping those between),
  // making the route strictly shorter?
  bool try_join(std::size_t i, std::size_t j) noexcept {
    const Vec3& a = wp_[i];
    const Vec3& b = wp_[j];
    const double len = (b - a).norm();
    double old_len = 0.0;
    for (std::size_t k = i; k < j; ++k) {
      old_len += seglen_[k];
    }
    if (!(len < old_len - kMinGainM)) {
      return false;
    }
    if (!segment_limits_ok(a, b, len)) {
      return false;
    }
    if (i == 0 ? !start_turn_ok(b) : !turn_ok(wp_[i - 1], a, b)) {
      return false;
    }
    if (j + 1 < wp_count_ && !turn_ok(a, b, wp_[j + 1])) {
      return false;
    }
    ++work_.refine_certified;
    if (certify(a, b, wslack_[i], wslack_[j]) != SegmentVerdict::kClear) {
      return false;
    }
    // Remove i+1 .. j-1.
    const std::size_t gap = j - i - 1;
    for (std::size_t k = j; k < wp_count_; ++k) {
      wp_[k - gap] = wp_[k];
      wslack_[k - gap] = wslack_[k];
      dirty_[k - gap] = dirty_[k];
    }
    wp_count_ -= gap;
    work_.refine_removed += static_cast<std::uint32_t>(gap);
    recompute_lengths();
    return true;
  }

  bool refine_budget_left() const noexcept { return refine_candidates_ < config_.refine_max_candidates; }

  void count_candidate() noexcept {
    ++refine_candidates_;
    ++work_.refine_candidates;
    ++work_.ops;
  }

  // Greedy shortcutting: from each kept waypoint, the farthest later one that
  // can be joined directly. One join attempt per unit.
  void unit_shortcut() noexcept {
    if (sc_i_ + 2 >= wp_count_ || !refine_budget_left()) {
      phase_ = Phase::kPattern;
      return;
    }
    if (sc_j_ < sc_i_ + 2) {
      ++sc_i_;
      sc_j_ = wp_count_ - 1;
      return;
    }
    count_candidate();
    if (try_join(sc_i_, sc_j_)) {
      ++work_.refine_accepted;
      ++sc_i_;
      sc_j_ = wp_count_ - 1;
    } else {
      --sc_j_;
    }
  }

  // Pattern directions: the 6 axes, then the 8 cube corners, then the 12
  // face diagonals (unit length); config.refine_directions uses the first 6,
  // 14 or 26.
  static Vec3 direction(std::size_t d) noexcept {
    constexpr double kC = 0.57735026918962576451;  // 1/sqrt(3)
    constexpr double kF = 0.70710678118654752440;  // 1/sqrt(2)
    if (d < 6) {
      const double sgn = (d & 1U) != 0U ? -1.0 : 1.0;
      return d < 2 ? Vec3(sgn, 0.0, 0.0) : (d < 4 ? Vec3(0.0, sgn, 0.0) : Vec3(0.0, 0.0, sgn));
    }
    if (d < 14) {
      const std::size_t c = d - 6;
      return Vec3((c & 1U) != 0U ? -kC : kC, (c & 2U) != 0U ? -kC : kC, (c & 4U) != 0U ? -kC : kC);
    }
    const std::size_t f = d - 14;  // 0..11: plane (xy, xz, yz) x 4 sign pairs
    const double s1 = (f & 1U) != 0U ? -kF : kF;
    const double s2 = (f & 2U) != 0U ? -kF : kF;
    const std::size_t plane = f / 4;
    return plane == 0 ? Vec3(s1, s2, 0.0) : (plane == 1 ? Vec3(s1, 0.0, s2) : Vec3(0.0, s1, s2));
  }

  // Local frame at a waypoint: e1 = the descent direction of the route length
  // (the sum of the two unit segment directions), e2 = vertical made
  // orthogonal to e1, e3 = e1 x e2. Every direction has a positive e1
  // component (the only ones that can shorten the route, the length being
  // convex), mixed with e2/e3 so that a move can slide along an active
  // clearance or angle limit instead of running into it.
  static constexpr std::size_t kLocalDirections = 13;
  static bool local_direction(const Vec3& descent, std::size_t d, Vec3& out) noexcept {
    const double gn = descent.norm();
    if (!(gn > 1e-12)) {
      return false;  // straight through: nothing to gain at this waypoint
    }
    const Vec3 e1 = descent / gn;
    Vec3 e2 = Vec3(0.0, 0.0, 1.0) - e1 * e1.z();
    double n2 = e2.norm();
    if (!(n2 > 1e-9)) {
      e2 = Vec3(1.0, 0.0, 0.0) - e1 * e1.x();
      n2 = e2.norm();
    }
    e2 = e2 / n2;
    const Vec3 e3(e1.y() * e2.z() - e1.z() * e2.y(), e1.z() * e2.x() - e1.x() * e2.z(),
                  e1.x() * e2.y() - e1.y() * e2.x());
    constexpr double kTable[kLocalDirections][3] = {
        {1.0, 0.0, 0.0},  {1.0, 1.0, 0.0},  {1.0, -1.0, 0.0}, {1.0, 0.0, 1.0},  {1.0, 0.0, -1.0},
        {1.0, 1.0, 1.0},  {1.0, 1.0, -1.0}, {1.0, -1.0, 1.0}, {1.0, -1.0, -1.0}, {0.3, 1.0, 0.0},
        {0.3, -1.0, 0.0}, {0.3, 0.0, 1.0},  {0.3, 0.0, -1.0},
    };
    const Vec3 v = e1 * kTable[d][0] + e2 * kTable[d][1] + e3 * kTable[d][2];
    out = v / v.norm();
    return true;
  }

  // Moves waypoint i to q if the route gets shorter and every limit holds.
  bool try_move(std::size_t i, const Vec3& q) noexcept {
    if (!world_.inside_box(q)) {
      return false;
    }
    const Vec3& a = wp_[i - 1];
    const Vec3& b = wp_[i + 1];
    const double la = (q - a).norm();
    const double lb = (b - q).norm();
    const double old_len = seglen_[i - 1] + seglen_[i];
    if (!(la + lb < old_len - kMinGainM)) {
      return false;
    }
    if (!segment_limits_ok(a, q, la) || !segment_limits_ok(q, b, lb)) {
      return false;
    }
    if (!turn_ok(a, q, b)) {
      return false;
    }
    if (i == 1 ? !start_turn_ok(q) : !turn_ok(wp_[i - 2], a, q)) {
      return false;
    }
    if (i + 2 < wp_count_ && !turn_ok(q, b, wp_[i + 2])) {
      return false;
    }
    ++work_.refine_certified;
    const double sq = slack_at(q);
    ++work_.terrain_evals;
    work_.ops += world_.peaks().size();
    if (!(sq >= 0.0) || world_.in_no_fly(q, config_.clearance_margin_m)) {
      return false;
    }
    if (certify(a, q, wslack_[i - 1], sq, &probe_[i - 1]) != SegmentVerdict::kClear) {
      return false;
    }
    if (certify(q, b, sq, wslack_[i + 1], &probe_[i]) != SegmentVerdict::kClear) {
      return false;
    }
    wp_[i] = q;
    wslack_[i] = sq;
    total_m_ += la + lb - old_len;
    seglen_[i - 1] = la;
    seglen_[i] = lb;
    return true;
  }

  // Moves waypoints i and i+1 by the same displacement t (the segment
  // between them keeps its length and climb). This lets a segment that sits
  // at the minimum length slide along the route, which single-waypoint moves
  // cannot do without breaking that limit.
  bool try_move_pair(std::size_t i, const Vec3& t) noexcept {
    const Vec3 q1 = wp_[i] + t;
    const Vec3 q2 = wp_[i + 1] + t;
    if (!world_.inside_box(q1) || !world_.inside_box(q2)) {
      return false;
    }
    const Vec3& a = wp_[i - 1];
    const Vec3& b = wp_[i + 2];
    const double la = (q1 - a).norm();
    const double lb = (b - q2).norm();
    const double old_len = seglen_[i - 1] + seglen_[i + 1];
    if (!(la + lb < old_len - kMinGainM)) {
      return false;
    }
    if (!segment_limits_ok(a, q1, la) || !segment_limits_ok(q2, b, lb)) {
      return false;
    }
    // The middle segment is only translated; its climb band may change.
    if (!segment_limits_ok(q1, q2, seglen_[i])) {
      return false;
    }
    if (!turn_ok(a, q1, q2) || !turn_ok(q1, q2, b)) {
      return false;
    }
    if (i == 1 ? !start_turn_ok(q1) : !turn_ok(wp_[i - 2], a, q1)) {
      return false;
    }
    if (i + 3 < wp_count_ && !turn_ok(q2, b, wp_[i + 3])) {
      return false;
    }
    ++work_.refine_certified;
    const double s1 = slack_at(q1);
    const double s2 = slack_at(q2);
    work_.terrain_evals += 2;
    work_.ops += 2 * world_.peaks().size();
    if (!(s1 >= 0.0 && s2 >= 0.0) || world_.in_no_fly(q1, config_.clearance_margin_m) ||
        world_.in_no_fly(q2, config_.clearance_margin_m)) {
      return false;
    }
    if (certify(a, q1, wslack_[i - 1], s1, &probe_[i - 1]) != SegmentVerdict::kClear ||
        certify(q2, b, s2, wslack_[i + 2], &probe_[i + 1]) != SegmentVerdict::kClear ||
        certify(q1, q2, s1, s2, &probe_[i]) != SegmentVerdict::kClear) {
      return false;
    }
    wp_[i] = q1;
    wp_[i + 1] = q2;
    wslack_[i] = s1;
    wslack_[i + 1] = s2;
    total_m_ += la + lb - old_len;
    seglen_[i - 1] = la;
    seglen_[i + 1] = lb;
    return true;
  }

  // Corner split: replaces waypoint i by two points a minimum segment apart,
  // on the two adjacent segments (outward = 0: a corner cut, shorter) or
  // moved outward so that the chord between them passes `outward` of the way
  // back to the old corner (1: through it; longer). Every limit is checked as
  // for any move; the length is not (the caller keeps the best route).
  bool try_cut(std::size_t i, double outward) noexcept {
    if (wp_count_ + 1 > MaxWaypoints) {
      return false;
    }
    const Vec3& w = wp_[i];
    const Vec3 ua = (wp_[i - 1] - w) / seglen_[i - 1];
    const Vec3 ub = (wp_[i + 1] - w) / seglen_[i];
    const double spread = (ub - ua).norm();
    if (!(spread > 1e-6)) {
      return false;
    }
    const double d = limits_.min_segment_m() * (1.0 + 1e-3) / spread;
    const double lmin = limits_.min_segment_m();
    if (!(d + lmin * 1.01 < seglen_[i - 1] && d + lmin * 1.01 < seglen_[i])) {
      return false;
    }
    const Vec3 shift = (ua + ub) * (-0.5 * d * outward);
    const Vec3 p1 = w + ua * d + shift;
    const Vec3 p2 = w + ub * d + shift;
    if (!world_.inside_box(p1) || !world_.inside_box(p2)) {
      return false;
    }
    const Vec3& a = wp_[i - 1];
    const Vec3& b = wp_[i + 1];
    const double l1 = (p1 - a).norm();
    const double l2 = (p2 - p1).norm();
    const double l3 = (b - p2).norm();
    if (!segment_limits_ok(a, p1, l1) || !segment_limits_ok(p1, p2, l2) || !segment_limits_ok(p2, b, l3)) {
      return false;
    }
    if (!(total_m_ - seglen_[i - 1] - seglen_[i] + l1 + l2 + l3 <= search_range_m())) {
      return false;  // an outward split lengthens the route
    }
    if (!turn_ok(a, p1, p2) || !turn_ok(p1, p2, b)) {
      return false;
    }
    if (i == 1 ? !start_turn_ok(p1) : !turn_ok(wp_[i - 2], a, p1)) {
      return false;
    }
    if (i + 2 < wp_count_ && !turn_ok(p2, b, wp_[i + 2])) {
      return false;
    }
    ++work_.refine_certified;
    const double s1 = slack_at(p1);
    const double s2 = slack_at(p2);
    work_.terrain_evals += 2;
    work_.ops += 2 * world_.peaks().size();
    if (!(s1 >= 0.0 && s2 >= 0.0) || world_.in_no_fly(p1, config_.clearance_margin_m) ||
        world_.in_no_fly(p2, config_.clearance_margin_m)) {
      return false;
    }
    if (certify(p1, p2, s1, s2) != SegmentVerdict::kClear || certify(a, p1, wslack_[i - 1], s1) != SegmentVerdict::kClear ||
        certify(p2, b, s2, wslack_[i + 1]) != SegmentVerdict::kClear) {
      return false;
    }
    for (std::size_t j = wp_count_; j > i + 1; --j) {
      wp_[j] = wp_[j - 1];
      wslack_[j] = wslack_[j - 1];
    }
    wp_[i] = p1;
    wp_[i + 1] = p2;
    wslack_[i] = s1;
    wslack_[i + 1] = s2;
    ++wp_count_;
    recompute_lengths();
    return true;
  }

  // Pattern search with shrinking steps. At each step size every interior
  // waypoint is "dirty" until it has been examined without success; a
  // successful move (or removal) makes the waypoint and the two on either side
  // dirty again (turn limits couple waypoints two apart). The step shrinks
  // when no waypoint is dirty. A waypoint's examination, one unit per
  // candidate: first its removal, then each direction (a successful
  // direction is repeated, up to kMaxRepeat times).
  void start_pattern(double step_m) noexcept {
    step_m_ = step_m;
    mark_all_dirty();
    pat_i_ = 0;
  }

  void mark_all_dirty() noexcept {
    for (std::size_t k = 0; k < wp_count_; ++k) {
      dirty_[k] = (k > 0 && k + 1 < wp_count_) ? 1U : 0U;
    }
    pat_scan_ = 1;
  }

  void mark_dirty_around(std::size_t i) noexcept {
    const std::size_t lo = i > 2 ? i - 2 : 1;
    for (std::size_t k = lo; k <= i + 2 && k + 1 < wp_count_; ++k) {
      dirty_[k] = 1U;
    }
  }

  void unit_pattern() noexcept {
    if (!refine_budget_left() || wp_count_ <= 2) {
      finish_refinement();
      return;
    }
    if (pat_i_ == 0) {
      // Pick the next dirty waypoint, cyclically from pat_scan_.
      const std::size_t interior = wp_count_ - 2;
      std::size_t found = 0;
      for (std::size_t t = 0; t < interior; ++t) {
        const std::size_t k = 1 + (pat_scan_ - 1 + t) % interior;
        if (dirty_[k] != 0U) {
          found = k;
          break;
        }
      }
      ++work_.ops;
      if (found == 0) {
        end_pattern_level();
        return;
      }
      pat_i_ = found;
      pat_d_ = 0;
      pat_repeat_ = 0;
      pat_removal_tried_ = false;
      pat_success_ = false;
      return;
    }
    const std::size_t i = pat_i_;
    if (i + 1 >= wp_count_) {
      pat_i_ = 0;  // the route got shorter under us
      return;
    }
    if (!pat_removal_tried_) {
      pat_removal_tried_ = true;
      count_candidate();
      if (try_join(i - 1, i + 1)) {
        ++work_.refine_accepted;
        // Waypoint i is now the former i+1: examine it afresh.
        if (i + 1 < wp_count_) {
          mark_dirty_around(i);
        }
        pat_removal_tried_ = false;
        pat_success_ = false;
        pat_d_ = 0;
        pat_repeat_ = 0;
        if (i + 1 >= wp_count_) {
          pat_i_ = 0;
        }
      }
      return;
    }
    const std::size_t ndir = config_.refine_directions == 0 ? kLocalDirections : config_.refine_directions;
    // Pair moves (directions ndir..2*ndir-1) when the segment to the next
    // waypoint sits at the minimum length.
    const bool pair = i + 2 < wp_count_ && seglen_[i] <= limits_.min_segment_m() * kPairTrigger;
    if (pat_d_ >= (pair ? 2 * ndir : ndir)) {
      // Examination of waypoint i finished.
      if (pat_success_) {
        mark_dirty_around(i);
      } else {
        dirty_[i] = 0U;
      }
      pat_scan_ = i + 1 < wp_count_ - 1 ? i + 1 : 1;
      pat_i_ = 0;
      return;
    }
    const bool pair_move = pat_d_ >= ndir;
    const std::size_t d = pair_move ? pat_d_ - ndir : pat_d_;
    const std::size_t last = pair_move ? i + 1 : i;
    const Vec3 u_in = (wp_[i] - wp_[i - 1]) / seglen_[i - 1];
    const Vec3 u_out = (wp_[last + 1] - wp_[last]) / seglen_[last];
    const Vec3 descent = u_out - u_in;
    ++work_.ops;
    Vec3 dir;
    if (config_.refine_directions == 0) {
      if (!local_direction(descent, d, dir)) {
        pat_d_ = pair_move || !pair ? 2 * ndir : ndir;  // straight through: nothing to gain
        return;
      }
    } else {
      dir = direction(d);
      // Skip directions that cannot shorten the route to first order (the
      // length is convex in the waypoint, so they cannot shorten it at all).
      if (!(dir.dot(descent) > 0.0)) {
        ++pat_d_;
        pat_repeat_ = 0;
        return;
      }
    }
    count_candidate();
    if (pair_move ? try_move_pair(i, dir * step_m_) : try_move(i, wp_[i] + step_m_ * dir)) {
      ++work_.refine_accepted;
      pat_success_ = true;
      if (++pat_repeat_ >= kMaxRepeat) {
        ++pat_d_;
        pat_repeat_ = 0;
      }
    } else {
      ++pat_d_;
      pat_repeat_ = 0;
    }
  }
  static constexpr std::uint32_t kMaxRepeat = 8;
  static constexpr double kMinGainM = 1e-6;
  static constexpr double kPairTrigger = 1.02;

  void end_pattern_level() noexcept {
    const double next = step_m_ * config_.refine_step_factor;
    if (next >= config_.refine_min_step_m) {
      start_pattern(next);
      return;
    }
    // Converged at the finest step. Perturbation rounds (iterated local
    // search): keep the best route, split one corner into two points a
    // minimum segment apart (a cut, or pushed outward until feasible), search
    // again from a moderate step and keep the result only if it is shorter.
    // This lets the route bend around the terrain with more, shorter segments
    // than the roadmap gave it.
    if (perturb_active_) {
      perturb_active_ = false;
      if (total_m_ < best_total_m_ - kMinGainM) {
        save_best();
      } else {
        restore_best();
      }
    }
    for (std::size_t guard = 0; guard < MaxWaypoints && insert_rounds_done_ < config_.refine_insert_rounds; ++guard) {
      ++insert_rounds_done_;
      if (!perturb_saved_) {
        save_best();
        perturb_saved_ = true;
      }
      // Corner to split: round-robin over the interior waypoints.
      const std::size_t interior = wp_count_ - 2;
      if (interior == 0) {
        break;
      }
      const std::size_t i = 1 + (insert_rounds_done_ - 1) % interior;
      for (std::size_t l = 0; l < kCutLevels; ++l) {
        count_candidate();
        if (try_cut(i, static_cast<double>(l) / static_cast<double>(kCutLevels - 1))) {
          perturb_active_ = true;
          start_pattern(config_.refine_insert_step_m);
          return;
        }
      }
    }
    finish_refinement();
  }
  static constexpr std::size_t kCutLevels = 5;

  void save_best() noexcept {
    best_count_ = wp_count_;
    best_total_m_ = total_m_;
    for (std::size_t k = 0; k < wp_count_; ++k) {
      best_wp_[k] = wp_[k];
      best_slack_[k] = wslack_[k];
    }
  }
  void restore_best() noexcept {
    wp_count_ = best_count_;
    for (std::size_t k = 0; k < wp_count_; ++k) {
      wp_[k] = best_wp_[k];
      wslack_[k] = best_slack_[k];
    }
    recompute_lengths();
  }

  void finish_refinement() noexcept {
    keep_best_of_perturbation();
    publish_route(true);
    finish(PlanStatus::kOk);
  }

  void publish_route(bool refined) noexcept {
    RouteType& r = result_.route;
    r.count = wp_count_;
    double total = 0.0;
    for (std::size_t i = 0; i < wp_count_; ++i) {
      r.points[i] = wp_[i];
      if (i > 0) {
        total += (wp_[i] - wp_[i - 1]).norm();
      }
    }
    r.cost_m = total;
    result_.refined = refined;
  }

  // ---------------------------------------------------------------- world update helpers
  static bool same_zone(const NoFlyZone& a, const NoFlyZone& b) noexcept {
    return a.x_m == b.x_m && a.y_m == b.y_m && a.radius_m == b.radius_m && a.top_m == b.top_m;
  }
  // Zones of `from` that `other` does not have (by value).
  static void collect_zone_difference(const WorldType& from, const WorldType& other,
                                      std::array<NoFlyZone, 2 * MaxNoFly>& out, std::size_t& n) noexcept {
    for (const NoFlyZone& z : from.no_fly()) {
      bool found = false;
      for (const NoFlyZone& o : other.no_fly()) {
        found = found || same_zone(z, o);
      }
      if (!found && n < out.size()) {
        out[n++] = z;
      }
    }
  }
  bool touches_any(const Vec3& a, const Vec3& b, const std::array<NoFlyZone, 2 * MaxNoFly>& zones,
                   std::size_t n) const noexcept {
    WorldType probe;
    probe.set_box(world_.box());
    for (std::size_t i = 0; i < n; ++i) {
      probe.add_no_fly(zones[i]);
    }
    return segment_hits_no_fly(probe, a, b, config_.clearance_margin_m);
  }

  // ---------------------------------------------------------------- state
  WorldType world_{};
  PlannerConfig config_ = zeroed_config();
  PreparedLimits limits_{};
  Query query_{};
  double query_min_segment_m_ = 0.0;
  Limits query_limits_{};  // limits the start/goal connections were made for
  double start_slack_ = 0.0;
  double goal_slack_ = 0.0;
  double heading_x_ = 0.0;
  double heading_y_ = 0.0;
  bool configured_ = false;
  bool roadmap_ready_ = false;
  bool build_started_ = false;
  bool query_valid_ = false;
  bool reconnect_start_ = false;
  bool reconnect_goal_ = false;
  Phase phase_ = Phase::kIdle;
  Phase build_phase_ = Phase::kIdle;
  ResultType result_{};
  WorkCounters work_{};
  PlannerFaults faults_{};

  // Roadmap build.
  PointSampler sampler_{};
  std::size_t attempts_ = 0;
  std::size_t connect_next_ = 0;
  double conn_min_m_ = 0.0;
  double conn_max_m_ = 0.0;
  double cell_m_ = 0.0;
  std::size_t gx_ = 0;
  std::size_t gy_ = 0;
  std::size_t gz_ = 0;
  std::array<std::uint16_t, kGridMaxCells + 1> cell_start_{};

  // Nodes (structure of arrays, sorted by grid cell).
  std::size_t node_count_ = 0;
  std::array<float, MaxNodes> nx_{};
  std::array<float, MaxNodes> ny_{};
  std::array<float, MaxNodes> nz_{};
  std::array<double, MaxNodes> slack_{};  // z - terrain - clearance - margin
  std::array<float, MaxNodes> h_{};       // heuristic: distance to the goal
  std::array<std::uint8_t, MaxNodes> disabled_{};
  std::array<std::uint8_t, MaxNodes> deg_{};
  std::array<std::uint8_t, MaxNodes> goal_link_{};
  // Scratch for the sort (reused: sx_/sy_/sz_ and the cell index).
  std::array<float, MaxNodes> sx_{};
  std::array<float, MaxNodes> sy_{};
  std::array<float, MaxNodes> sz_{};
  std::array<std::uint16_t, MaxNodes> scratch_cell_{};
  std::array<Candidate, MaxNodes + 1> cand_buf_{};  // +1: the branch-free append writes one past the count

  // Edges: slot u*K+k is the directed edge u -> adj_[u*K+k].
  std::array<NodeId, MaxNodes * K> adj_{};
  std::array<std::uint8_t, MaxNodes * K> ecache_{};
  std::array<NodeId, KQ> start_nbr_{};
  std::array<std::uint8_t, KQ> scache_{};
  std::size_t start_deg_ = 0;
  std::array<NodeId, KQ> goal_nbr_{};
  std::array<std::uint8_t, KQ> gcache_{};
  std::size_t goal_deg_ = 0;

  // Search over directed edges.
  std::array<float, kStates> g_{};
  std::array<StateId, kStates> parent_{};
  std::array<std::uint16_t, kStates> hpos_{};
  std::array<StateId, kStates> heap_{};
  std::size_t heap_size_ = 0;

  // Refinement.
  std::array<Vec3, MaxWaypoints> wp_{};
  std::array<double, MaxWaypoints> wslack_{};
  std::array<double, MaxWaypoints> seglen_{};
  std::array<double, MaxWaypoints> probe_{};  // per segment: where its clearance was tightest / failed last
  std::size_t wp_count_ = 0;
  double total_m_ = 0.0;
  std::size_t sc_i_ = 0;
  std::size_t sc_j_ = 0;
  double step_m_ = 0.0;
  std::size_t pat_i_ = 0;
  std::size_t pat_d_ = 0;
  std::uint32_t pat_repeat_ = 0;
  bool pat_success_ = false;
  bool pat_removal_tried_ = false;
  std::size_t pat_scan_ = 0;
  std::uint32_t insert_rounds_done_ = 0;
  bool perturb_active_ = false;
  bool perturb_saved_ = false;
  std::size_t best_count_ = 0;
  double best_total_m_ = 0.0;
  std::array<Vec3, MaxWaypoints> best_wp_{};
  std::array<double, MaxWaypoints> best_slack_{};
  std::array<std::uint8_t, MaxWaypoints> dirty_{};
  std::uint32_t refine_candidates_ = 0;
};

}  // namespace planner
