#include "reference/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "planner/route_checker.hpp"
#include "planner/types.hpp"
#include "planner/world.hpp"
#include "reference/polish.hpp"

namespace uavref {

const char* to_string(Effort e) {
  switch (e) {
    case Effort::kQuick:
      return "quick";
    case Effort::kNormal:
      return "normal";
    case Effort::kLarge:
      return "large";
  }
  return "?";
}

bool parse_effort(const std::string& text, Effort& out) {
  if (text == "quick") {
    out = Effort::kQuick;
  } else if (text == "normal") {
    out = Effort::kNormal;
  } else if (text == "large") {
    out = Effort::kLarge;
  } else {
    return false;
  }
  return true;
}

EffortPlan effort_plan(Effort e, const Problem& /*pb*/) {
  EffortPlan plan;
  // Coarse bins and few primitives: fast, and with a weight > 1 it gets past
  // the plateaus of climb/descent-limited problems (many partial routes share
  // the admissible f) to a first route; the fine grid with the brief's
  // primitives is the main admissible search.
  SearchParams coarse;
  coarse.xy_bin_factor = 0.35;
  coarse.heading_bin_deg = 7.5;
  coarse.z_bin_m = 40.0;
  coarse.turn_steps = 2;
  coarse.length_factors = {1.0, 1.5, 2.5};
  coarse.climb_fractions = {-1.0, 0.0, 1.0};

  SearchParams fine;
  fine.xy_bin_factor = 0.25;
  fine.heading_bin_deg = 5.0;
  fine.z_bin_m = 25.0;
  fine.turn_steps = 3;
  fine.length_factors = {1.0, 1.25, 1.6, 2.0, 3.0};
  fine.climb_fractions = {-1.0, -0.5, 0.0, 0.5, 1.0};

  auto with = [](SearchParams sp, double weight, std::size_t expansions) {
    sp.heuristic_weight = weight;
    sp.max_expansions = expansions;
    return sp;
  };
  switch (e) {
    case Effort::kQuick:
      plan.searches = {with(coarse, 1.5, 20000), with(coarse, 1.0, 6000)};
      plan.refine_candidates = 2;
      plan.refine.max_moves = 15000;
      plan.refine.perturb_rounds = 0;
      plan.ils_candidates = 0;
      plan.polish_moves = 5000;
      plan.polish_min_step_m = 0.01;
      plan.lower_bound.level_step_m = 100.0;
      plan.lower_bound.max_level_evals = 16;
      plan.lower_bound.max_disks = 80;
      plan.lower_bound.disk_grid_m = 150.0;
      break;
    case Effort::kNormal:
      plan.searches = {with(coarse, 1.5, 100000), with(coarse, 1.0, 20000), with(fine, 1.0, 30000),
                       with(fine, 1.5, 30000)};
      plan.refine_candidates = 5;
      plan.refine.max_moves = 40000;
      plan.refine.perturb_rounds = 1;
      plan.ils_candidates = 2;
      plan.ils_rounds = 3;
      plan.ils_max_trials = 40;
      plan.polish_moves = 30000;
      plan.lower_bound.max_level_evals = 40;
      break;
    case Effort::kLarge: {
      SearchParams shifted = fine;
      shifted.grid_offset = 0.5;
      shifted.turn_steps = 4;
      shifted.length_factors = {1.0, 1.1, 1.35, 1.7, 2.2, 3.0};
      plan.searches = {with(coarse, 1.5, 300000), with(coarse, 3.0, 150000), with(coarse, 1.0, 60000),
                       with(fine, 1.0, 150000),   with(fine, 1.5, 100000),  with(shifted, 1.0, 100000)};
      plan.refine_candidates = 12;
      plan.refine.max_moves = 120000;
      plan.refine.perturb_rounds = 2;
      plan.ils_candidates = 4;
      plan.ils_rounds = 8;
      plan.ils_max_trials = 150;
      plan.polish_moves = 150000;
      plan.lower_bound.max_level_evals = 120;
      plan.lower_bound.max_disks = 240;
      plan.lower_bound.disk_grid_m = 75.0;
      break;
    }
  }
  return plan;
}

ProjectCheck project_check(const Problem& pb, const Polyline& route) {
  using CheckWorld = planner::World<64, 64>;
  constexpr std::size_t kCap = 512;
  ProjectCheck pc;
  if (route.size() > kCap || pb.peaks.size() > 64 || pb.zones.size() > 64) {
    pc.violations = planner::kViolationCapacity;
    return pc;
  }
  auto world = std::make_unique<CheckWorld>();
  bool world_ok = world->set_box(pb.box) == planner::WorldStatus::kOk &&
                  world->set_clearance(pb.clearance_m) == planner::WorldStatus::kOk;
  for (const planner::Peak& p : pb.peaks) {
    world_ok = world_ok && world->add_peak(p) == planner::WorldStatus::kOk;
  }
  for (const planner::NoFlyZone& z : pb.zones) {
    world_ok = world_ok && world->add_no_fly(z) == planner::WorldStatus::kOk;
  }
  if (!world_ok) {
    pc.violations = planner::kViolationInvalidLimits;
    return pc;
  }
  auto r = std::make_unique<planner::Route<kCap>>();
  for (std::size_t i = 0; i < route.size(); ++i) {
    r->points[i] = planner::Vec3(route[i].x(), route[i].y(), route[i].z());
  }
  r->count = route.size();
  planner::CheckOptions co;
  co.has_start_heading = pb.has_start_heading;
  co.start_heading_rad = pb.start_heading_rad;
  co.check_endpoints = true;
  co.start_m = planner::Vec3(pb.start.x(), pb.start.y(), pb.start.z());
  co.goal_m = planner::Vec3(pb.goal.x(), pb.goal.y(), pb.goal.z());
  auto chk = std::make_unique<planner::RouteCheck<kCap>>();
  pc.ok = planner::check_route(*world, *r, pb.limits, co, *chk);
  pc.violations = chk->violations;
  pc.total_m = chk->total_m;
  pc.min_clearance_m = chk->min_clearance_m;
  return pc;
}

namespace {

using Clock = std::chrono::steady_clock;

// Mean distance between two routes sampled at equal fractions of their length.
double route_distance(const Polyline& a, const Polyline& b) {
  auto sample = [](const Polyline& r, double frac) {
    const double total = route_length(r);
    double target = frac * total;
    for (std::size_t i = 1; i < r.size(); ++i) {
      const double seg = (r[i] - r[i - 1]).norm();
      if (target <= seg || i + 1 == r.size()) {
        const double t = seg > 0.0 ? std::clamp(target / seg, 0.0, 1.0) : 0.0;
        return Vec3d(r[i - 1] + t * (r[i] - r[i - 1]));
      }
      target -= seg;
    }
    return r.back();
  };
  constexpr int kSamples = 32;
  double sum = 0.0;
  for (int k = 1; k < kSamples; ++k) {
    const double f = static_cast<double>(k) / kSamples;
    sum += (sample(a, f) - sample(b, f)).norm();
  }
  return sum / (kSamples - 1);
}

double endpoint_slack(const Problem& pb, const Vec3d& p) {
  double s = p.z() - pb.terrain(p.x(), p.y()) - pb.clearance_m;
  for (const planner::NoFlyZone& z : pb.zones) {
    const double d = std::hypot(p.x() - z.x_m, p.y() - z.y_m) - z.radius_m;
    const double above = p.z() - z.top_m;
    s = std::min(s, std::max(d, above));
  }
  return s;
}

// Iterated local search on a polished route: perturb (a waypoint inserted in
// a long segment, a corner split in two, a waypoint removed), refine briefly,
// polish, keep the result when it is shorter. Rounds restart from the new best.
Polyline iterated_search(const Problem& pb, Polyline best, const EffortPlan& plan, const Margins& m_refine,
                         const PolishParams& pp, SolveResult& res, GeoCounters& work) {
  double best_cost = route_length(best);
  const double lmin = pb.limits.min_segment_m;
  std::size_t tried = 0;
  for (int round = 0; round < plan.ils_rounds; ++round) {
    std::vector<Polyline> trials;
    for (std::size_t k = 0; k + 1 < best.size(); ++k) {
      const double len = (best[k + 1] - best[k]).norm();
      for (double f : {0.5, 1.0 / 3.0, 2.0 / 3.0}) {
        if (std::min(f, 1.0 - f) * len >= (lmin + m_refine.length_m) * (1.0 + 1e-6)) {
          Polyline t = best;
          t.insert(t.begin() + static_cast<std::ptrdiff_t>(k + 1), Vec3d(best[k] + f * (best[k + 1] - best[k])));
          trials.push_back(std::move(t));
        }
      }
    }
    for (std::size_t c = 1; c + 1 < best.size(); ++c) {
      Polyline removed = best;
      removed.erase(removed.begin() + static_cast<std::ptrdiff_t>(c));
      trials.push_back(std::move(removed));
      const Vec3d u_in = (best[c] - best[c - 1]).normalized();
      const Vec3d u_out = (best[c + 1] - best[c]).normalized();
      const double a = 0.5 * lmin / std::max(0.2, 0.5 * (u_in + u_out).norm()) * (1.0 + 1e-4);
      if ((best[c] - best[c - 1]).norm() > a + lmin && (best[c + 1] - best[c]).norm() > a + lmin) {
        Polyline t = best;
        t[c] = best[c] - a * u_in;
        t.insert(t.begin() + static_cast<std::ptrdiff_t>(c + 1), Vec3d(best[c] + a * u_out));
        trials.push_back(std::move(t));
      }
    }
    bool improved = false;
    const double round_start = best_cost;
    for (Polyline& t : trials) {
      if (tried >= plan.ils_max_trials) {
        return best;
      }
      if (improved && best_cost < round_start - 0.01) {
        break;  // a real improvement: new perturbations around it
      }
      if (!route_ok(pb, t, pp.accept_margins, work)) {
        continue;
      }
      ++tried;
      RefineParams rp = plan.refine;
      rp.margins = m_refine;
      rp.initial_step_factor = 0.1;
      rp.max_moves = plan.ils_refine_moves;
      rp.perturb_rounds = 0;
      rp.remove = false;
      rp.seed = 4242 + tried;
      RefineStats st;
      Polyline r = refine_route(pb, t, rp, st, work);
      res.refine_moves += st.moves;
      PolishStats ps;
      r = polish_route(pb, r, pp, ps, work);
      res.polish_steps += ps.newton_steps;
      const double c = route_length(r);
      if (c < best_cost - 1e-6) {
        best = std::move(r);
        best_cost = c;
        improved = true;
      }
    }
    if (!(best_cost < round_start - 0.01)) {
      break;
    }
  }
  return best;
}

}  // namespace

SolveResult solve(const Problem& pb, const SolveOptions& opt) {
  const auto t0 = Clock::now();
  auto elapsed = [&]() { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto out_of_time = [&]() { return opt.time_limit_s > 0.0 && elapsed() > opt.time_limit_s; };

  SolveResult res;
  res.status = "none";
  EffortPlan plan = effort_plan(opt.effort, pb);
  res.lower_bound = lower_bound(pb, plan.lower_bound);

  auto finish = [&]() {
    res.time_s = elapsed();
    return res;
  };
  if (!point_free(pb, pb.start, 0.0)) {
    res.reason = "the start is not free (outside the box, below clearance or in a no-fly zone)";
    return finish();
  }
  if (!point_free(pb, pb.goal, 0.0)) {
    res.reason = "the goal is not free (outside the box, below clearance or in a no-fly zone)";
    return finish();
  }
  if (res.lower_bound.infeasible) {
    res.reason = "no route exists, proven: " + res.lower_bound.method.substr(res.lower_bound.method.find(':') + 2);
    return finish();
  }
  // Margins inside the limits, never more than the endpoints themselves have.
  const double slack = std::min(endpoint_slack(pb, pb.start), endpoint_slack(pb, pb.goal));
  // Clearance margins shrink together when an endpoint is closer than 0.5 m to
  // its own limit (the nesting search > refinement > final stays).
  const double shrink = std::clamp(0.8 * slack / 0.5, 0.0, 1.0);
  Margins final_margins = kFinalMargins;
  final_margins.clearance_m *= shrink;
  plan.refine.margins.clearance_m *= shrink;

  GeoCounters work;
  const bool use_polish = plan.polish && shrink > 0.05;
  PolishParams pp;
  pp.margins.clearance_m *= shrink;
  pp.sample_gap_m *= shrink;
  pp.accept_margins = final_margins;
  // Refinement then interior-point polish of one candidate.
  auto refine_one = [&](const Polyline& route, std::uint64_t seed) {
    RefineParams rp = plan.refine;
    rp.seed = seed;
    RefineStats st;
    Polyline r = refine_route(pb, route, rp, st, work);
    res.refine_moves += st.moves;
    if (use_polish) {
      PolishStats ps;
      r = polish_route(pb, r, pp, ps, work);
      res.polish_steps += ps.newton_steps;
    }
    ++res.refined;
    return Candidate{r, route_length(r)};
  };
  // A route at the lower bound is optimal: nothing more to search for. The
  // tolerance covers the safety margins (an angle margin of 2e-7 rad costs up
  // to ~1e-6 of the length at the climb limit).
  const double lb = res.lower_bound.value_m;
  auto at_bound = [&](double c) { return c <= lb * (1.0 + 1e-5); };

  std::vector<Candidate> pool;     // raw search candidates
  std::vector<Candidate> refined;  // refined (and polished) routes
  const Polyline direct{pb.start, pb.goal};
  bool all_exhausted = true;
  if (route_ok(pb, direct, final_margins, work)) {
    refined.push_back({direct, route_length(direct)});  // the straight line: nothing is shorter
    res.proven_optimal = true;
    all_exhausted = false;
  } else {
    bool early_tried = false;
    for (SearchParams sp : plan.searches) {
      if (out_of_time()) {
        res.time_limit_hit = true;
        all_exhausted = false;
        break;
      }
      sp.margins.clearance_m *= shrink;
      for (const Candidate& c : pool) {
        sp.upper_bound_m = std::min(sp.upper_bound_m, c.cost_m);
      }
      for (const Candidate& c : refined) {
        sp.upper_bound_m = std::min(sp.upper_bound_m, c.cost_m);
      }
      const SearchResult sr = hybrid_astar(pb, sp, work);
      res.expansions += sr.expansions;
      res.pushes += sr.pushes;
      res.goal_tests += sr.goal_tests;
      res.candidates += sr.candidates.size();
      all_exhausted = all_exhausted && sr.exhausted;
      pool.insert(pool.end(), sr.candidates.begin(), sr.candidates.end());
      // After the first search with a route: refine its best at once; if that
      // meets the lower bound it is optimal and the other searches are skipped.
      if (!early_tried && !sr.candidates.empty()) {
        early_tried = true;
        refined.push_back(refine_one(sr.candidates.front().route, 1000003ULL));
        if (at_bound(refined.back().cost_m)) {
          res.proven_optimal = true;
          break;
        }
      }
    }
  }
  if (pool.empty() && refined.empty()) {
    res.search_exhausted = all_exhausted;
    res.reason = all_exhausted ? "no route found: every search exhausted its discretised space"
                               : "no route found within the effort's budgets";
    res.terrain_evals = work.terrain_evals;
    return finish();
  }
  auto by_cost = [](const Candidate& a, const Candidate& b) { return a.cost_m < b.cost_m; };
  std::stable_sort(pool.begin(), pool.end(), by_cost);
  res.search_best_m = pool.empty() ? refined.front().cost_m : pool.front().cost_m;

  // Distinct candidates: no two closer than a quarter of l_min on average.
  std::vector<const Candidate*> chosen;
  if (!res.proven_optimal) {
    const double distinct_m = 0.25 * pb.limits.min_segment_m;
    for (const Candidate& c : pool) {
      if (chosen.size() >= plan.refine_candidates) {
        break;
      }
      bool near = false;
      for (const Candidate* o : chosen) {
        near = near || route_distance(c.route, o->route) < distinct_m;
      }
      if (!near) {
        chosen.push_back(&c);
      }
    }
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      if (out_of_time()) {
        res.time_limit_hit = true;
        break;
      }
      refined.push_back(refine_one(chosen[i]->route, 1000003ULL * (i + 2)));
      if (at_bound(refined.back().cost_m)) {
        res.proven_optimal = true;
        break;
      }
    }
  }
  std::stable_sort(refined.begin(), refined.end(), by_cost);
  // Iterated local search on the best few.
  if (use_polish && !res.proven_optimal) {
    Margins m_ils = final_margins;
    m_ils.clearance_m = 0.05 * shrink;  // between the acceptance test and the polish
    const std::size_t n_ils = std::min(plan.ils_candidates, refined.size());
    for (std::size_t i = 0; i < n_ils && !out_of_time(); ++i) {
      Polyline r = iterated_search(pb, refined[i].route, plan, m_ils, pp, res, work);
      refined[i] = Candidate{r, route_length(r)};
    }
    std::stable_sort(refined.begin(), refined.end(), by_cost);
  }
  // Polish the best with finer steps.
  if (!refined.empty() && refined.front().route.size() > 2 && !out_of_time()) {
    RefineParams rp = plan.refine;
    rp.initial_step_factor = 0.05;
    rp.min_step_m = plan.polish_min_step_m;
    rp.max_moves = plan.polish_moves;
    rp.seed = 777;
    RefineStats st;
    rp.margins = final_margins;
    Polyline r = refine_route(pb, refined.front().route, rp, st, work);
    res.refine_moves += st.moves;
    const double c = route_length(r);
    if (c < refined.front().cost_m) {
      refined.insert(refined.begin(), Candidate{r, c});
    }
  }
  // Raw candidates are the fallback if every refined route were refused.
  for (const Candidate* c : chosen) {
    refined.push_back(*c);
  }
  if (!pool.empty()) {
    refined.push_back(pool.front());
  }
  for (const Candidate& c : refined) {
    const ProjectCheck pc = project_check(pb, c.route);
    if (pc.ok) {
      res.status = "route";
      res.route = c.route;
      res.cost_m = pc.total_m;
      res.check_violations = pc.violations;
      res.min_clearance_m = pc.min_clearance_m;
      break;
    }
    ++res.checker_rejections;
  }
  if (res.status != "route") {
    res.reason = "every candidate was refused by the route checker";
  }
  res.terrain_evals = work.terrain_evals;
  return finish();
}

}  // namespace uavref
