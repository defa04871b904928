// uav-plan sweep: plan a scenario for a range of seeds and report the
// success rate, cost statistics, checker failures and planning time.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "export/json_writer.hpp"
#include "export/progress.hpp"
#include "plan_common.hpp"
#include "sweep_family.hpp"
#include "planner/config.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcli/args.hpp"

namespace {

constexpr const char* kHelp =
    "usage: uav-plan sweep SCENARIO --seeds A..B [--labels N] [--best-known M] [--json OUT|-]\n"
    "       uav-plan sweep --family DIR --seeds A..B [--reference FILE] [--labels N] [--json OUT|-]\n"
    "\n"
    "Plans the scenario once per seed (fresh roadmap each time), checks every route with\n"
    "the independent route checker and reports success rate, cost statistics\n"
    "(min/median/mean/p95/max), the number of routes within 1 % of the best known cost,\n"
    "checker failures and planning time. Shows a progress line on a terminal.\n"
    "\n"
    "  SCENARIO           scenario file (TOML)\n"
    "  --seeds A..B       inclusive seed range, e.g. 1..100 (or a single seed)\n"
    "  --labels N         search labels (64..capacity; default: the capacity)\n"
    "  --tune K=V,...     planner settings for experiments (weight, turn_steps, len_short,\n"
    "                     len_long, bin_xy_lmin, bin_z_m, heading_bins, start_fan, attempts,\n"
    "                     jitter, refine, refine_min_step_m, refine_step_factor,\n"
    "                     refine_insert_rounds, refine_max_candidates, work_budget_ops)\n"
    "  --best-known M     reference cost [m] for the 1 % count (default: the sweep's best);\n"
    "                     the seed scenario's best known route is 8369.46 m\n"
    "  --json OUT         write per-seed results and the summary as JSON ('-' = stdout)\n"
    "  --family DIR       every DIR/*.toml with every seed; with the reference table\n"
    "                     (default DIR/reference.csv, from uav-ref table): success rate where\n"
    "                     the reference found a route, cost / reference (median, p95, max),\n"
    "                     cost / lower bound, plan time (median, p95, p99, max)\n"
    "  --reference FILE   the reference table (CSV with scenario, status, cost_m)\n"
    "\n"
    "Exit status: 0 every returned route passed the checker and at least one route was\n"
    "found, 1 otherwise, 2 bad usage or bad scenario file.\n";

using uavplan::quantile;
using SeedResult = uavplan::SeedRun;

void parse_seeds(const std::string& text, std::uint64_t& a, std::uint64_t& b) {
  const std::size_t dots = text.find("..");
  try {
    std::size_t used = 0;
    if (dots == std::string::npos) {
      a = b = std::stoull(text, &used);
      if (used != text.size()) {
        throw std::invalid_argument(text);
      }
    } else {
      const std::string lo = text.substr(0, dots);
      const std::string hi = text.substr(dots + 2);
      a = std::stoull(lo, &used);
      if (used != lo.size()) {
        throw std::invalid_argument(text);
      }
      b = std::stoull(hi, &used);
      if (used != hi.size()) {
        throw std::invalid_argument(text);
      }
    }
  } catch (const std::exception&) {
    throw uavcli::UsageError("--seeds expects A..B or a single seed, not '" + text + "'");
  }
  if (text.find('-') != std::string::npos) {
    throw uavcli::UsageError("--seeds expects non-negative seeds, not '" + text + "'");
  }
  if (b < a) {
    throw uavcli::UsageError("--seeds " + text + ": the range is empty (B < A)");
  }
  if (b - a >= 1000000) {
    throw uavcli::UsageError("--seeds " + text + ": at most 1000000 seeds");
  }
}

}  // namespace

int cmd_sweep(int argc, char** argv, uavcli::OutputFiles& files) {
  const uavcli::Args args(argc, argv, {"seeds", "labels", "best-known", "json", "family", "reference", "tune"}, {});
  if (args.help_requested()) {
    std::cout << kHelp;
    return 0;
  }
  const std::optional<std::string> family = args.value("family");
  args.expect_positional(family ? 0 : 1, family ? 0 : 1, family ? "no SCENARIO with --family" : "one SCENARIO file");
  const std::optional<std::string> seeds_text = args.value("seeds");
  if (!seeds_text) {
    throw uavcli::UsageError("--seeds A..B is required");
  }
  std::uint64_t seed_lo = 0;
  std::uint64_t seed_hi = 0;
  parse_seeds(*seeds_text, seed_lo, seed_hi);
  if (family) {
    if (args.value("reference")) {
      files.add_input(*args.value("reference"));
    }
    const std::optional<std::string> fam_json = uavplan::add_json_output(args, files);
    return uavplan::sweep_family(*family, seed_lo, seed_hi, args.value("reference"), fam_json, args, files);
  }
  if (args.value("reference")) {
    throw uavcli::UsageError("--reference needs --family");
  }
  files.add_input(args.positional()[0]);
  const std::optional<std::string> json_path = uavplan::add_json_output(args, files);
  uavcfg::Scenario s = uavcfg::load_scenario(args.positional()[0]);
  files.add_input(s.profile_path);
  files.check();
  uavplan::apply_planner_options(args, s);  // --labels, --tune (the seed comes from --seeds)
  const std::optional<double> best_known = args.number("best-known");
  if (best_known && !(*best_known > 0.0)) {
    throw uavcli::UsageError("--best-known must be > 0");
  }

  auto planner_ptr = std::make_unique<planner::DefaultPlanner>();
  planner::DefaultPlanner& p = *planner_ptr;
  std::vector<SeedResult> results;
  const std::uint64_t total = seed_hi - seed_lo + 1;
  uavexport::ProgressLine progress("sweep", total);
  for (std::uint64_t seed = seed_lo;; ++seed) {
    const SeedResult r = uavplan::run_seed(p, s, seed);
    results.push_back(r);
    progress.update(results.size(), "seed " + std::to_string(seed));
    if (seed == seed_hi) {
      break;
    }
  }
  progress.finish();

  std::vector<double> costs;
  uavplan::SweepTally tally;
  for (const SeedResult& r : results) {
    tally.add(r);
    if (r.has_route) {
      costs.push_back(r.cost_m);
    }
  }
  const std::vector<double>& times = tally.times_us;
  const double best = costs.empty() ? std::nan("") : *std::min_element(costs.begin(), costs.end());
  const double reference = best_known ? *best_known : best;
  const double threshold = reference * 1.01;
  std::size_t within = 0;
  double sum = 0.0;
  for (double c : costs) {
    within += c <= threshold ? 1U : 0U;
    sum += c;
  }
  const double mean = costs.empty() ? std::nan("") : sum / static_cast<double>(costs.size());
  const bool ok = !costs.empty() && tally.checker_failures == 0;

  const bool json_stdout = json_path && *json_path == "-";
  if (json_path) {
    uavexport::JsonWriter w;
    w.begin_object();
    w.key("scenario").string(s.path);
    w.key("labels").unsigned_integer(s.config.max_labels == 0 ? planner::DefaultPlanner::kMaxLabels : s.config.max_labels);
    w.key("seeds").begin_array(true).unsigned_integer(seed_lo).unsigned_integer(seed_hi).end_array();
    w.key("runs").unsigned_integer(results.size());
    w.key("routes").unsigned_integer(costs.size());
    w.key("success_rate").number(static_cast<double>(costs.size()) / static_cast<double>(results.size()), 4);
    w.key("checker_failures").unsigned_integer(tally.checker_failures);
    uavplan::counts_json(w, "statuses", tally.statuses);
    w.key("reference_cost_m").number(reference, 3);
    w.key("reference_is_best_known").boolean(best_known.has_value());
    w.key("within_1pct").unsigned_integer(within);
    w.key("cost_m").begin_object();
    w.key("min").number(quantile(costs, 0.0), 3);
    w.key("median").number(quantile(costs, 0.5), 3);
    w.key("mean").number(mean, 3);
    w.key("p95").number(quantile(costs, 0.95), 3);
    w.key("max").number(quantile(costs, 1.0), 3);
    w.end_object();
    uavplan::quantiles_json(w, "plan_time_us", times, {{"min", 0.0}, {"median", 0.5}, {"p95", 0.95}, {"max", 1.0}}, 1);
    w.key("per_seed").begin_array();
    for (const SeedResult& r : results) {
      w.begin_object(true);
      w.key("seed").unsigned_integer(r.seed);
      w.key("status").string(planner::to_string(r.status));
      if (r.has_route) {
        w.key("cost_m").number(r.cost_m, 3);
      } else {
        w.key("cost_m").null();
      }
      w.key("checker_ok").boolean(r.checker_ok);
      w.key("plan_time_us").number(r.time_us, 1);
      w.key("ops").unsigned_integer(r.ops);
      w.end_object();
    }
    w.end_array();
    w.end_object();
    uavplan::write_json(files, *json_path, w.str());
  }
  if (!json_stdout) {
    std::ostream& os = std::cout;
    os << std::fixed << std::setprecision(1);
    os << "scenario         " << s.path << "\n";
    os << "seeds            " << seed_lo << ".." << seed_hi << " (" << results.size() << " runs)\n";
    os << "success          " << costs.size() << "/" << results.size();
    for (const auto& [k, n] : tally.statuses) {
      os << "  " << k << " " << n;
    }
    os << "\n";
    os << "checker failures " << tally.checker_failures << "\n";
    if (!costs.empty()) {
      os << "cost [m]         min " << quantile(costs, 0.0) << "  median " << quantile(costs, 0.5) << "  mean " << mean
         << "  p95 " << quantile(costs, 0.95) << "  max " << quantile(costs, 1.0) << "\n";
      os << "within 1 %       " << within << "/" << costs.size() << " routes <= " << threshold << " m ("
         << (best_known ? "best known " : "sweep best ") << std::setprecision(2) << reference << " m)\n";
    }
    os << std::setprecision(0) << "plan time [us]   min " << quantile(times, 0.0) << "  median "
       << quantile(times, 0.5) << "  p95 " << quantile(times, 0.95) << "  max " << quantile(times, 1.0) << "\n";
  }
  return ok ? 0 : 1;
}
