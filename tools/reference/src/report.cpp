#include "reference/report.hpp"

#include <cmath>
#include <sstream>

#include "export/format.hpp"

namespace uavref {

using uavexport::fixed;

double relative_gap(const SolveResult& r) {
  if (r.status != "route" || !(r.lower_bound.value_m > 0.0) || !std::isfinite(r.lower_bound.value_m)) {
    return std::nan("");
  }
  return (r.cost_m - r.lower_bound.value_m) / r.lower_bound.value_m;
}

void write_result(uavexport::JsonWriter& w, const Problem& pb, const SolveResult& r, Effort effort) {
  w.begin_object();
  w.key("scenario").string(pb.name);
  w.key("status").string(r.status);
  if (!r.reason.empty()) {
    w.key("reason").string(r.reason);
  }
  if (r.status == "route") {
    w.key("cost_m").number(r.cost_m, 3);
  } else {
    w.key("cost_m").null();
  }
  w.key("lower_bound_m").number(r.lower_bound.value_m, 3);
  w.key("lower_bound_method").string(r.lower_bound.method);
  w.key("lower_bound_climb_m").number(r.lower_bound.climb_m, 3);
  w.key("lower_bound_relaxed_m").number(r.lower_bound.relaxed_m, 3);
  w.key("lower_bound_turn_m").number(r.lower_bound.turn_m, 3);
  w.key("infeasible_proven").boolean(r.lower_bound.infeasible);
  w.key("gap").number(relative_gap(r), 6);
  w.key("proven_optimal").boolean(r.status == "route" && r.proven_optimal);
  w.key("waypoints").begin_array();
  for (const Vec3d& p : r.route) {
    w.begin_array(true).number(p.x()).number(p.y()).number(p.z()).end_array();
  }
  w.end_array();
  w.key("checker").begin_object();
  w.key("ok").boolean(r.status == "route");
  w.key("violations").unsigned_integer(r.check_violations);
  w.key("min_clearance_m").number(r.status == "route" ? r.min_clearance_m : std::nan(""), 3);
  w.key("rejected_candidates").unsigned_integer(r.checker_rejections);
  w.end_object();
  w.key("effort").begin_object();
  w.key("level").string(to_string(effort));
  w.key("expansions").unsigned_integer(r.expansions);
  w.key("pushes").unsigned_integer(r.pushes);
  w.key("goal_tests").unsigned_integer(r.goal_tests);
  w.key("candidates").unsigned_integer(r.candidates);
  w.key("refined").unsigned_integer(r.refined);
  w.key("refine_moves").unsigned_integer(r.refine_moves);
  w.key("terrain_evals").unsigned_integer(r.terrain_evals);
  w.key("search_best_m").number(r.search_best_m, 3);
  w.key("search_exhausted").boolean(r.search_exhausted);
  w.key("time_limit_hit").boolean(r.time_limit_hit);
  w.key("time_s").number(r.time_s, 3);
  w.end_object();
  w.end_object();
}

std::string result_text(const Problem& pb, const SolveResult& r, Effort effort) {
  std::ostringstream os;
  os << "scenario:     " << pb.name << "\n";
  os << "status:       " << r.status;
  if (!r.reason.empty()) {
    os << " (" << r.reason << ")";
  }
  os << "\n";
  if (r.status == "route") {
    os << "cost:         " << fixed(r.cost_m, 2) << " m\n";
  }
  os << "lower bound:  " << fixed(r.lower_bound.value_m, 2) << " m (" << r.lower_bound.method
     << "; climb bound " << fixed(r.lower_bound.climb_m, 2) << " m)\n";
  const double gap = relative_gap(r);
  if (std::isfinite(gap)) {
    os << "gap:          " << fixed(100.0 * gap, 2) << " % above the lower bound"
       << (r.proven_optimal ? " (optimal: the route meets the bound)" : "") << "\n";
  }
  if (r.status == "route") {
    os << "waypoints:    " << r.route.size() << " (checker: ok, min clearance " << fixed(r.min_clearance_m, 2)
       << " m above the terrain)\n";
    for (const Vec3d& p : r.route) {
      os << "  [" << fixed(p.x(), 1) << ", " << fixed(p.y(), 1) << ", " << fixed(p.z(), 1) << "]\n";
    }
  }
  os << "effort:       " << to_string(effort) << ": " << r.expansions << " expansions, " << r.candidates
     << " candidates (best raw " << fixed(r.search_best_m, 1) << " m), " << r.refined << " refined, "
     << r.refine_moves << " refinement moves, " << fixed(r.time_s, 2) << " s";
  if (r.search_exhausted) {
    os << "; search space exhausted";
  }
  if (r.time_limit_hit) {
    os << "; time limit hit";
  }
  os << "\n";
  return os.str();
}

std::string csv_header() {
  return "file,status,cost_m,lower_bound_m,gap_pct,lower_bound_method,waypoints,expansions,candidates,"
         "refine_moves,search_exhausted,infeasible_proven,time_s";
}

std::string csv_row(const Problem& pb, const SolveResult& r) {
  std::ostringstream os;
  const bool route = r.status == "route";
  const double gap = relative_gap(r);
  os << pb.name << "," << r.status << "," << (route ? fixed(r.cost_m, 3) : "") << ","
     << (std::isfinite(r.lower_bound.value_m) ? fixed(r.lower_bound.value_m, 3) : "inf") << ","
     << (std::isfinite(gap) ? fixed(100.0 * gap, 3) : "") << "," << r.lower_bound.method << ","
     << r.route.size() << "," << r.expansions << "," << r.candidates << "," << r.refine_moves << ","
     << (r.search_exhausted ? 1 : 0) << "," << (r.lower_bound.infeasible ? 1 : 0) << "," << fixed(r.time_s, 2);
  return os.str();
}

}  // namespace uavref
