// uav-plan plan: plan one route for a scenario file, check it with the
// independent route checker, print a summary and optionally JSON, pictures
// and route exports.
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "detmath/detmath.hpp"
#include "export/json_writer.hpp"
#include "plan_common.hpp"
#include "planner/config.hpp"
#include "render/plan_outputs.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace {

using detmath::kRadToDeg;

constexpr const char* kHelpHead =
    "usage: uav-plan plan SCENARIO [--seed S] [--labels N] [--json OUT|-]\n"
    "                     [picture and export options]\n"
    "\n"
    "Plans a 3-D route for the scenario with the onboard planner (fixed memory: lattice\n"
    "A* with heading and altitude, its retry attempts, refinement; the same policy the\n"
    "aircraft runs) and checks it with the independent route checker.\n"
    "\n"
    "  SCENARIO           scenario file (TOML), e.g. scenarios/paper-uav1.toml\n"
    "  --seed S           lattice seed (overrides [planner] seed)\n"
    "  --labels N         search labels to use (64..capacity; default: the capacity)\n"
    "  --tune K=V,...     planner settings for experiments (see uav-plan sweep --help)\n"
    "  --json OUT         write the result as JSON to OUT ('-' = stdout, then no text summary)\n";

constexpr const char* kHelpTail =
    "\n"
    "Exit status: 0 route found and accepted by the checker, 1 no route (or the checker\n"
    "rejected it), 2 bad usage or bad scenario file.\n";

using Planner = planner::DefaultPlanner;
using Route = planner::DefaultRoute;
using Check = planner::RouteCheck<planner::kDefaultMaxWaypoints>;

std::string violations_text(std::uint32_t v) {
  std::string out;
  for (std::uint32_t bit = 1; bit != 0 && bit <= planner::kViolationCapacity; bit <<= 1U) {
    if ((v & bit) != 0U) {
      out += (out.empty() ? "" : ",");
      out += planner::violation_name(bit);
    }
  }
  return out.empty() ? "none" : out;
}

void work_json(uavexport::JsonWriter& w, const planner::WorkCounters& c) {
  w.key("work").begin_object();
  w.key("attempts").unsigned_integer(c.attempts);
  w.key("labels_pushed").unsigned_integer(c.labels_pushed);
  w.key("labels_improved").unsigned_integer(c.labels_improved);
  w.key("labels_expanded").unsigned_integer(c.labels_expanded);
  w.key("labels_blocked").unsigned_integer(c.labels_blocked);
  w.key("labels_evicted").unsigned_integer(c.labels_evicted);
  w.key("labels_pruned").unsigned_integer(c.labels_pruned);
  w.key("labels_collected").unsigned_integer(c.labels_collected);
  w.key("goal_links_tried").unsigned_integer(c.goal_links_tried);
  w.key("goal_links_found").unsigned_integer(c.goal_links_found);
  w.key("segments_certified").unsigned_integer(c.segments_certified);
  w.key("segments_bounded").unsigned_integer(c.segments_bounded);
  w.key("improvements").unsigned_integer(c.improvements);
  w.key("terrain_evals").unsigned_integer(c.terrain_evals);
  w.key("bound_evals").unsigned_integer(c.bound_evals);
  w.key("refine_candidates").unsigned_integer(c.refine_candidates);
  w.key("refine_certified").unsigned_integer(c.refine_certified);
  w.key("refine_accepted").unsigned_integer(c.refine_accepted);
  w.key("refine_removed").unsigned_integer(c.refine_removed);
  w.key("ops").unsigned_integer(c.ops);
  w.end_object();
}

render::PlanScene make_scene(const uavcfg::Scenario& s, const Planner& p, const Route& r, bool with_roadmap) {
  render::PlanScene scene;
  scene.world.set_world(s.world.box(), s.world.clearance_m(), s.world.peaks(), s.world.no_fly());
  scene.start = {s.query.start_m.x(), s.query.start_m.y(), s.query.start_m.z()};
  scene.goal = {s.query.goal_m.x(), s.query.goal_m.y(), s.query.goal_m.z()};
  for (std::size_t i = 0; i < r.count; ++i) {
    scene.route.push_back({r.points[i].x(), r.points[i].y(), r.points[i].z()});
  }
  // Turn radius for the fly-by arcs: r = l_min / (2 beta) (seed (23)-(24)),
  // or the engine model's r_min when the limits come from a profile.
  if (s.engine_limits && s.engine_limits->sustained_turn) {
    scene.turn_radius_m = s.engine_limits->r_min_m;
  } else if (s.limits.beta_max_rad > 0.0) {
    scene.turn_radius_m = s.limits.min_segment_m / (2.0 * s.limits.beta_max_rad);
  }
  std::ostringstream title;
  title << "uav-plan: " << s.path;
  scene.title = title.str();
  std::ostringstream sub;
  sub << std::fixed << std::setprecision(2) << "theta_max " << s.limits.theta_max_rad * kRadToDeg << " deg, beta_max "
      << s.limits.beta_max_rad * kRadToDeg << " deg, l_min " << std::setprecision(0) << s.limits.min_segment_m
      << " m";
  if (!r.empty()) {
    sub << ", cost " << std::setprecision(1) << r.cost_m << " m";
  }
  scene.subtitle = sub.str();
  if (with_roadmap) {
    // The search's explored segments (closed labels and their parents).
    planner::Vec3 a;
    planner::Vec3 b2;
    for (std::size_t i = 0; i < p.explored_capacity(); ++i) {
      if (p.explored_segment(i, a, b2)) {
        const auto k = static_cast<std::uint32_t>(scene.roadmap.nodes.size());
        scene.roadmap.nodes.push_back({a.x(), a.y(), a.z()});
        scene.roadmap.nodes.push_back({b2.x(), b2.y(), b2.z()});
        scene.roadmap.edges.emplace_back(k, k + 1U);
      }
    }
  }
  return scene;
}

}  // namespace

int cmd_plan(int argc, char** argv, uavcli::OutputFiles& files) {
  std::set<std::string> values = {"seed", "labels", "json", "tune"};
  std::set<std::string> flags;
  render::add_plan_output_options(values, flags);
  const uavcli::Args args(argc, argv, values, flags);
  if (args.help_requested()) {
    std::cout << kHelpHead << render::plan_output_help() << kHelpTail;
    return 0;
  }
  args.expect_positional(1, 1, "one SCENARIO file");
  const render::PlanOutputOptions out_opts = render::plan_output_options_from_args(args);
  // Every output path is checked before any work (issue 12).
  files.add_input(args.positional()[0]);
  render::add_plan_output_files(files, out_opts);
  const std::optional<std::string> json_path = uavplan::add_json_output(args, files);
  uavcfg::Scenario s = uavcfg::load_scenario(args.positional()[0]);
  files.add_input(s.profile_path);
  files.check();
  render::check_plan_output_inputs(out_opts, s.origin.has_value());
  uavplan::apply_planner_options(args, s);

  auto planner_ptr = std::make_unique<Planner>();  // ~120 KB: not on the stack
  Planner& p = *planner_ptr;
  const planner::PlanStatus rs = p.reset(s.world, s.config);
  if (rs != planner::PlanStatus::kNotStarted) {
    throw std::runtime_error(std::string("planner rejected the scenario: ") + planner::to_string(rs));
  }
  const uavplan::TimedPlan tp = uavplan::timed_plan(p, s);
  const auto& res = tp.result;
  const double plan_us = tp.time_us;

  Check chk{};
  bool checked_ok = false;
  if (!res.route.empty()) {
    checked_ok = planner::check_route(s.world, res.route, s.limits, uavcfg::route_check_options(s), chk);
  }
  const bool ok = res.status == planner::PlanStatus::kOk && checked_ok;

  render::PlanOutputsResult written;
  std::size_t explored_drawn = 0;
  if (out_opts.any()) {
    render::PlanOutputs po;
    po.scene = make_scene(s, p, res.route, out_opts.show_roadmap);
    explored_drawn = po.scene.roadmap.edges.size();
    po.origin = s.origin;
    // A route the plan or the checker did not accept is never exported (a
    // script could upload it); the pictures still show what happened.
    render::PlanOutputOptions opts = out_opts;
    if (!ok && !res.route.empty()) {
      for (const auto& [kind, path] : {std::pair{"qgc", &opts.qgc_path}, std::pair{"geojson", &opts.geojson_path}}) {
        if (*path) {
          written.skipped_no_route.push_back({kind, **path});
          path->reset();
        }
      }
    }
    const render::PlanOutputsResult w = render::write_plan_outputs(po, opts, files);
    written.written = w.written;
    written.skipped_no_route.insert(written.skipped_no_route.end(), w.skipped_no_route.begin(),
                                    w.skipped_no_route.end());
  }

  const bool json_stdout = json_path && *json_path == "-";
  if (json_path) {
    uavexport::JsonWriter w;
    w.begin_object();
    w.key("scenario").string(s.path);
    w.key("status").string(planner::to_string(res.status));
    if (s.limits_unusable) {
      w.key("limits_unusable").string(*s.limits_unusable);
    }
    if (res.status == planner::PlanStatus::kStartInvalid) {
      w.key("start_fault").string(planner::to_string(res.start_fault));
    }
    if (res.status == planner::PlanStatus::kGoalInvalid) {
      w.key("goal_fault").string(planner::to_string(res.goal_fault));
    }
    w.key("seed").unsigned_integer(s.config.seed);
    w.key("labels").unsigned_integer(s.config.max_labels == 0 ? Planner::kMaxLabels : s.config.max_labels);
    w.key("last_search").string(planner::to_string(res.last_search));
    w.key("plan_time_us").number(plan_us, 1);
    w.key("refined").boolean(res.refined);
    if (res.route.empty()) {
      w.key("cost_m").null();
    } else {
      w.key("cost_m").number(res.route.cost_m, 3);
    }
    w.key("waypoints").begin_array();
    for (std::size_t i = 0; i < res.route.count; ++i) {
      w.begin_array(true);
      w.number(res.route.points[i].x(), 3).number(res.route.points[i].y(), 3).number(res.route.points[i].z(), 3);
      w.end_array();
    }
    w.end_array();
    w.key("length_m").begin_array(true);
    for (std::size_t k = 0; k < chk.segments; ++k) {
      w.number(chk.length_m[k], 3);
    }
    w.end_array();
    w.key("climb_deg").begin_array(true);
    for (std::size_t k = 0; k < chk.segments; ++k) {
      w.number(chk.climb_deg[k], 4);
    }
    w.end_array();
    w.key("turn_deg").begin_array(true);
    for (std::size_t k = 0; k < res.route.count; ++k) {
      w.number(chk.turn_deg[k], 4);
    }
    w.end_array();
    if (res.route.empty()) {
      w.key("min_clearance_m").null();
    } else {
      w.key("min_clearance_m").number(chk.min_clearance_m, 3);
    }
    w.key("checker").begin_object();
    w.key("ok").boolean(checked_ok);
    w.key("violations").string(violations_text(chk.violations));
    w.end_object();
    w.key("limits").begin_object();
    w.key("source").string(s.profile_path.empty() ? "fixed" : s.profile_path);
    w.key("max_climb_deg").number(s.limits.theta_max_rad * kRadToDeg, 4);
    w.key("max_turn_deg").number(s.limits.beta_max_rad * kRadToDeg, 4);
    w.key("min_segment_m").number(s.limits.min_segment_m, 3);
    w.key("range_m").number(s.limits.range_m, 1);
    w.key("bands").unsigned_integer(s.limits.band_count);
    w.end_object();
    work_json(w, res.work);
    if (out_opts.any()) {
      render::write_outputs_json(w, written);
    }
    w.end_object();
    uavplan::write_json(files, *json_path, w.str());
  }

  if (!json_stdout) {
    std::ostream& os = std::cout;
    os << std::fixed;
    os << "scenario   " << s.path << "\n";
    os << "status     " << planner::to_string(res.status);
    if (res.status == planner::PlanStatus::kStartInvalid) {
      os << " (" << planner::to_string(res.start_fault) << ")";
    }
    if (res.status == planner::PlanStatus::kGoalInvalid) {
      os << " (" << planner::to_string(res.goal_fault) << ")";
    }
    if (s.limits_unusable) {
      os << " (" << *s.limits_unusable << ")";
    }
    os << "\n";
    os << "planner    seed " << s.config.seed << ", labels "
       << (s.config.max_labels == 0 ? Planner::kMaxLabels : s.config.max_labels) << ", " << std::setprecision(0)
       << plan_us << " us\n";
    if (!res.route.empty()) {
      os << "cost       " << std::setprecision(2) << res.route.cost_m << " m, " << res.route.count
         << " waypoints, min clearance " << chk.min_clearance_m << " m\n";
      os << "  #          x          y          z   seg_len  climb_deg  turn_deg\n";
      for (std::size_t i = 0; i < res.route.count; ++i) {
        const planner::Vec3& q = res.route.points[i];
        os << std::setw(3) << i << std::setprecision(1) << std::setw(11) << q.x() << std::setw(11) << q.y()
           << std::setw(11) << q.z();
        if (i + 1 < res.route.count) {
          os << std::setw(10) << chk.length_m[i] << std::setprecision(2) << std::setw(11) << chk.climb_deg[i];
        } else {
          os << std::setw(21) << "";
        }
        os << std::setprecision(2) << std::setw(10) << chk.turn_deg[i] << "\n";
      }
      os << "checker    " << (checked_ok ? "ok" : "REJECTED: " + violations_text(chk.violations)) << "\n";
    }
    const planner::WorkCounters& c = res.work;
    os << "work       attempts " << c.attempts << " (last search " << planner::to_string(res.last_search)
       << "), labels " << c.labels_pushed << " pushed, " << c.labels_expanded << " expanded, " << c.labels_blocked
       << " blocked, " << c.labels_evicted << " evicted; goal links " << c.goal_links_found << "/"
       << c.goal_links_tried << "; refinement " << c.refine_accepted << "/" << c.refine_candidates << "; ops "
       << c.ops << "\n";
    if (out_opts.show_roadmap) {
      os << "explored   " << explored_drawn << " segments drawn (the last search's expanded labels)\n";
    }
    for (const std::string& k : s.ignored_keys) {
      os << "note       " << k << " is ignored (the lattice planner samples no roadmap)\n";
    }
    for (const auto& f : written.written) {
      os << "wrote      " << f.kind << " " << f.path << "\n";
    }
    for (const auto& f : written.skipped_no_route) {
      os << "skipped    " << f.kind << " " << f.path << (res.route.empty() ? " (no route)" : " (route rejected)")
         << "\n";
    }
  }
  return ok ? 0 : 1;
}
