#pragma once
// The offline reference solver: a lower bound, a strong global search (several
// hybrid A* variants) and a continuous refinement of the best distinct
// candidates. Every route it reports has passed planner::check_route (the
// project's independent checker) with the problem's endpoints and start
// heading; a route the checker rejects is never reported.
//
// Deterministic: budgets are counts (expansions, refinement moves); the wall
// clock only measures, except for an optional safety limit (time_limit_s)
// whose use is reported (time_limit_hit) because it makes a result depend on
// the machine.
#include <cstdint>
#include <string>
#include <vector>

#include "reference/lower_bound.hpp"
#include "reference/problem.hpp"
#include "reference/refine.hpp"
#include "reference/search.hpp"

namespace uavref {

enum class Effort : std::uint8_t { kQuick, kNormal, kLarge };

[[nodiscard]] const char* to_string(Effort e);
// "quick" | "normal" | "large"; false when `text` is none of them.
[[nodiscard]] bool parse_effort(const std::string& text, Effort& out);

struct EffortPlan {
  std::vector<SearchParams> searches;  // run in order; candidates pooled
  std::size_t refine_candidates = 4;   // distinct candidates refined
  RefineParams refine{};
  double polish_min_step_m = 0.005;    // final descent of the best route
  std::size_t polish_moves = 50000;
  bool polish = true;                  // interior-point polish (polish.hpp) after each refinement
  std::size_t ils_candidates = 2;      // best polished routes that get iterated local search
  int ils_rounds = 3;                  // improvement rounds each
  std::size_t ils_max_trials = 40;     // perturbations refined and polished, per route
  std::size_t ils_refine_moves = 6000;
  LowerBoundParams lower_bound{};
};

[[nodiscard]] EffortPlan effort_plan(Effort e, const Problem& pb);

struct SolveOptions {
  Effort effort = Effort::kNormal;
  double time_limit_s = 0.0;  // 0 = none (safety net only; see time_limit_hit)
};

struct SolveResult {
  std::string status;  // "route" or "none"
  std::string reason;  // why none (or "" for a route)
  Polyline route;
  double cost_m = 0.0;
  LowerBound lower_bound{};
  // Effort spent.
  std::uint64_t expansions = 0;
  std::uint64_t pushes = 0;
  std::uint64_t goal_tests = 0;
  std::uint64_t candidates = 0;  // goal connections kept by the searches
  std::uint64_t refined = 0;     // distinct candidates refined
  std::uint64_t refine_moves = 0;
  std::uint64_t polish_steps = 0;  // Newton steps of the interior-point polish
  std::uint64_t terrain_evals = 0;
  bool proven_optimal = false;    // cost within 1e-5 of the lower bound (the safety margins), or the straight line
  bool search_exhausted = false;  // every search ran out of open states (the discretised space is exhausted)
  bool time_limit_hit = false;
  double time_s = 0.0;
  // The project checker's verdict on the reported route.
  std::uint32_t check_violations = 0;
  double min_clearance_m = 0.0;
  std::uint64_t checker_rejections = 0;  // refined routes the checker refused (never reported)
  // Cost of the best raw search candidate (before refinement).
  double search_best_m = 0.0;
};

[[nodiscard]] SolveResult solve(const Problem& pb, const SolveOptions& opt);

// planner::check_route with the problem's endpoints and start heading.
struct ProjectCheck {
  bool ok = false;
  std::uint32_t violations = 0;
  double total_m = 0.0;
  double min_clearance_m = 0.0;
};
[[nodiscard]] ProjectCheck project_check(const Problem& pb, const Polyline& route);

}  // namespace uavref
