// uav-plan sweep --family DIR: the onboard planner over a scenario family,
// every scenario with every seed, against the reference solver's table.
#include "sweep_family.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "export/json_writer.hpp"
#include "export/progress.hpp"
#include "plan_common.hpp"
#include "planner/config.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace uavplan {

namespace {

struct Reference {
  bool found = false;
  double cost_m = 0.0;
  double lower_bound_m = 0.0;
};

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

// The reference table (uav-ref table): a CSV whose header names at least the
// columns file (or scenario), status and cost_m; status "route" marks a found
// route.
std::map<std::string, Reference> read_reference(const std::string& path) {
  std::ifstream f(path);
  if (!f) {
    throw std::runtime_error("cannot read the reference table '" + path + "'");
  }
  std::string line;
  if (!std::getline(f, line)) {
    throw std::runtime_error("reference table '" + path + "' is empty");
  }
  const std::vector<std::string> head = split_csv(line);
  auto col = [&](const std::string& name) -> std::ptrdiff_t {
    const auto it = std::find(head.begin(), head.end(), name);
    return it == head.end() ? -1 : it - head.begin();
  };
  const std::ptrdiff_t c_file = col("scenario") >= 0 ? col("scenario") : col("file");
  const std::ptrdiff_t c_status = col("status");
  const std::ptrdiff_t c_cost = col("cost_m");
  const std::ptrdiff_t c_lb = col("lower_bound_m");
  if (c_file < 0 || c_status < 0 || c_cost < 0) {
    throw std::runtime_error("reference table '" + path + "': needs the columns file (or scenario), status, cost_m");
  }
  std::map<std::string, Reference> out;
  std::size_t lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) {
      continue;
    }
    const std::vector<std::string> v = split_csv(line);
    const auto need = static_cast<std::size_t>(std::max({c_file, c_status, c_cost, c_lb}));
    if (v.size() <= need) {
      throw std::runtime_error("reference table '" + path + "' line " + std::to_string(lineno) + ": too few columns");
    }
    Reference r;
    r.found = v[static_cast<std::size_t>(c_status)] == "route";
    if (r.found) {
      r.cost_m = std::stod(v[static_cast<std::size_t>(c_cost)]);
    }
    if (c_lb >= 0 && !v[static_cast<std::size_t>(c_lb)].empty()) {
      r.lower_bound_m = std::stod(v[static_cast<std::size_t>(c_lb)]);
    }
    out[std::filesystem::path(v[static_cast<std::size_t>(c_file)]).filename().string()] = r;
  }
  return out;
}

// max(|d|, |dz| sqrt(1 + 1/tan^2 theta_hi)): no route that keeps the climb
// limit is shorter (docs/planner.md).
double climb_lower_bound(const uavcfg::Scenario& s) {
  const planner::Vec3 d = s.query.goal_m - s.query.start_m;
  double theta = s.limits.theta_max_rad;
  for (std::size_t i = 0; i < s.limits.band_count; ++i) {
    theta = std::max(theta, s.limits.bands[i].theta_max_rad);
  }
  const double e = d.norm();
  if (!(theta > 0.0)) {
    return e;
  }
  const double t = std::tan(theta);
  return std::max(e, std::fabs(d.z()) * std::sqrt(1.0 + 1.0 / (t * t)));
}

// One seed of one scenario of the family.
struct Run : SeedRun {
  std::string scenario;
};

}  // namespace

int sweep_family(const std::string& dir, std::uint64_t seed_lo, std::uint64_t seed_hi,
                 const std::optional<std::string>& reference_path, const std::optional<std::string>& json_path,
                 const uavcli::Args& args, uavcli::OutputFiles& outputs) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) {
    throw uavcli::UsageError("--family expects a directory of scenario files, not '" + dir + "'");
  }
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".toml") {
      files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw uavcli::UsageError("--family " + dir + ": no .toml scenario files");
  }
  std::map<std::string, Reference> ref;
  const std::string ref_file = reference_path ? *reference_path : (fs::path(dir) / "reference.csv").string();
  const bool have_ref = reference_path.has_value() || fs::exists(ref_file);
  if (have_ref) {
    ref = read_reference(ref_file);
  }

  auto planner_ptr = std::make_unique<planner::DefaultPlanner>();
  planner::DefaultPlanner& p = *planner_ptr;
  std::vector<Run> runs;
  std::map<std::string, double> lower_bounds;
  const std::uint64_t nseeds = seed_hi - seed_lo + 1;
  uavexport::ProgressLine progress("sweep", files.size() * nseeds);
  for (const std::string& file : files) {
    uavcfg::Scenario s = uavcfg::load_scenario(file);
    apply_planner_options(args, s);
    const std::string name = fs::path(file).filename().string();
    lower_bounds[name] = climb_lower_bound(s);
    for (std::uint64_t seed = seed_lo; seed <= seed_hi; ++seed) {
      runs.push_back(Run{run_seed(p, s, seed), name});
      progress.update(runs.size(), name);
    }
  }
  progress.finish();

  // Summary.
  SweepTally tally;
  std::size_t ref_found_runs = 0;
  std::size_t ref_found_ok = 0;
  std::size_t ref_none_runs = 0;
  std::size_t ref_none_ok = 0;  // routes where the reference found none (the reference missed one)
  std::vector<double> ratios;
  std::vector<double> lb_ratios;
  std::map<std::string, std::size_t> fails;  // scenario -> failed seeds (reference found a route)
  for (const Run& r : runs) {
    tally.add(r);
    const bool ok = r.has_route && r.checker_ok;
    if (ok) {
      lb_ratios.push_back(r.cost_m / lower_bounds[r.scenario]);
    }
    const auto it = ref.find(r.scenario);
    if (it == ref.end()) {
      continue;
    }
    if (it->second.found) {
      ++ref_found_runs;
      if (ok) {
        ++ref_found_ok;
        ratios.push_back(r.cost_m / it->second.cost_m);
      } else {
        ++fails[r.scenario];
      }
    } else {
      ++ref_none_runs;
      ref_none_ok += ok ? 1U : 0U;
    }
  }
  const std::vector<double>& times = tally.times_us;
  const double success = ref_found_runs > 0 ? static_cast<double>(ref_found_ok) / static_cast<double>(ref_found_runs)
                                            : std::nan("");
  const bool json_stdout = json_path && *json_path == "-";
  if (json_path) {
    uavexport::JsonWriter w;
    w.begin_object();
    w.key("family").string(dir);
    w.key("scenarios").unsigned_integer(files.size());
    w.key("seeds").begin_array(true).unsigned_integer(seed_lo).unsigned_integer(seed_hi).end_array();
    w.key("runs").unsigned_integer(runs.size());
    w.key("routes").unsigned_integer(tally.routes);
    w.key("checker_failures").unsigned_integer(tally.checker_failures);
    w.key("reference").string(have_ref ? ref_file : "");
    w.key("reference_found_runs").unsigned_integer(ref_found_runs);
    w.key("success_where_reference_found").unsigned_integer(ref_found_ok);
    w.key("success_rate").number(success, 5);
    w.key("reference_none_runs").unsigned_integer(ref_none_runs);
    w.key("routes_where_reference_found_none").unsigned_integer(ref_none_ok);
    quantiles_json(w, "cost_ratio", ratios, {{"median", 0.5}, {"p95", 0.95}, {"max", 1.0}}, 5);
    quantiles_json(w, "cost_over_lower_bound", lb_ratios, {{"median", 0.5}, {"p95", 0.95}}, 5);
    quantiles_json(w, "plan_time_us", times, {{"median", 0.5}, {"p95", 0.95}, {"p99", 0.99}, {"max", 1.0}}, 1);
    counts_json(w, "statuses", tally.statuses);
    w.key("per_run").begin_array();
    for (const Run& r : runs) {
      w.begin_object(true);
      w.key("scenario").string(r.scenario);
      w.key("seed").unsigned_integer(r.seed);
      w.key("status").string(planner::to_string(r.status));
      w.key("last_search").string(planner::to_string(r.last_search));
      if (r.has_route) {
        w.key("cost_m").number(r.cost_m, 3);
      } else {
        w.key("cost_m").null();
      }
      const auto it = ref.find(r.scenario);
      if (it != ref.end() && it->second.found) {
        w.key("reference_cost_m").number(it->second.cost_m, 3);
      } else {
        w.key("reference_cost_m").null();
      }
      w.key("lower_bound_m").number(lower_bounds[r.scenario], 3);
      w.key("checker_ok").boolean(r.checker_ok);
      w.key("plan_time_us").number(r.time_us, 1);
      w.key("ops").unsigned_integer(r.ops);
      w.key("labels_expanded").unsigned_integer(r.expanded);
      w.key("attempts").unsigned_integer(r.attempts);
      w.end_object();
    }
    w.end_array();
    w.end_object();
    write_json(outputs, *json_path, w.str());
  }
  if (!json_stdout) {
    std::ostream& os = std::cout;
    os << std::fixed << std::setprecision(1);
    os << "family           " << dir << " (" << files.size() << " scenarios), seeds " << seed_lo << ".." << seed_hi
       << " (" << runs.size() << " runs)\n";
    os << "routes           " << tally.routes << "/" << runs.size();
    for (const auto& [k, n] : tally.statuses) {
      os << "  " << k << " " << n;
    }
    os << "\nchecker failures " << tally.checker_failures << "\n";
    if (have_ref) {
      os << "reference        " << ref_file << "\n";
      os << "success          " << ref_found_ok << "/" << ref_found_runs << " runs where the reference found a route ("
         << std::setprecision(2) << 100.0 * success << " %)\n";
      os << "reference none   " << ref_none_runs << " runs; the planner found a route in " << ref_none_ok << "\n";
      os << std::setprecision(4) << "cost / reference median " << quantile(ratios, 0.5) << "  p95 "
         << quantile(ratios, 0.95) << "  max " << quantile(ratios, 1.0) << "\n";
      if (!fails.empty()) {
        os << "failed           ";
        for (const auto& [k, n] : fails) {
          os << k << " (" << n << ") ";
        }
        os << "\n";
      }
    }
    os << std::setprecision(4) << "cost / lower bound median " << quantile(lb_ratios, 0.5) << "  p95 "
       << quantile(lb_ratios, 0.95) << "\n";
    os << std::setprecision(0) << "plan time [us]   median " << quantile(times, 0.5) << "  p95 "
       << quantile(times, 0.95) << "  p99 " << quantile(times, 0.99) << "  max " << quantile(times, 1.0) << "\n";
  }
  const bool ok = tally.checker_failures == 0 && tally.routes > 0;
  return ok ? 0 : 1;
}

}  // namespace uavplan
