#pragma once
// What `uav-plan plan` and `uav-plan sweep` share: the planner options that
// override a scenario's [planner] table, the checker options for a route of
// the scenario's query, one timed plan() and writing a JSON result.
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "export/json_writer.hpp"
#include "planner/config.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "uavcli/args.hpp"
#include "uavcli/outputs.hpp"

namespace uavplan {

// --labels N (64..capacity) and --seed S (>= 0) onto the scenario's planner
// config; an option the command does not accept is
// never set, so each applies only where it is declared. UsageError when bad.
void apply_planner_options(const uavcli::Args& args, uavcfg::Scenario& s);

// --tune KEY=VALUE[,KEY=VALUE...]: planner settings for experiments (the
// sweeps in docs/planner.md); UsageError on an unknown key or bad number.
void apply_tuning(const std::string& text, planner::PlannerConfig& c);

// One plan() of the scenario's query and limits on a reset planner, with its
// wall time in microseconds (a figure for the user, never a decision).
struct TimedPlan {
  const planner::DefaultPlanner::ResultType& result;
  double time_us;
};
[[nodiscard]] TimedPlan timed_plan(planner::DefaultPlanner& p, const uavcfg::Scenario& s);

// One seed of a sweep (uav-plan sweep, --family): the scenario planned with
// the planner's seed set to `seed` on a reset planner, and the route checked.
struct SeedRun {
  std::uint64_t seed = 0;
  planner::PlanStatus status = planner::PlanStatus::kNotStarted;
  planner::SearchOutcome last_search = planner::SearchOutcome::kRunning;
  bool has_route = false;
  bool checker_ok = false;
  std::uint32_t violations = 0;
  double cost_m = 0.0;
  double time_us = 0.0;
  std::uint64_t ops = 0;
  std::uint32_t expanded = 0;
  std::uint32_t attempts = 0;
};
// Sets s.config.seed. Throws std::runtime_error naming the scenario file when
// the planner rejects the configuration.
[[nodiscard]] SeedRun run_seed(planner::DefaultPlanner& p, uavcfg::Scenario& s, std::uint64_t seed);

// What both sweeps (one scenario, --family) count over their runs: runs per
// planner status, the plan times, the routes and those the checker rejected.
struct SweepTally {
  std::map<std::string, std::size_t> statuses;
  std::vector<double> times_us;
  std::size_t routes = 0;
  std::size_t checker_failures = 0;
  void add(const SeedRun& r);
};

// The nearest-rank quantile q (0..1) of `v`; NaN when `v` is empty.
[[nodiscard]] double quantile(std::vector<double> v, double q);

// `key`: {name: quantile, ...} of `v` for each (name, q) in `at`, with
// `decimals` decimals (null where `v` is empty): the sweeps' distributions.
struct NamedQuantile {
  const char* name;
  double q;
};
void quantiles_json(uavexport::JsonWriter& w, const char* key, const std::vector<double>& v,
                    std::initializer_list<NamedQuantile> at, int decimals);

// `key`: {name: count, ...} (a map of planner statuses to runs).
void counts_json(uavexport::JsonWriter& w, const char* key, const std::map<std::string, std::size_t>& counts);

// Declares --json OUT|- (a report: kept when the command ran, also when its
// result is a failure, which the JSON states) and checks every output path.
// Returns the path if --json was given.
std::optional<std::string> add_json_output(const uavcli::Args& args, uavcli::OutputFiles& files);

// `json` and a newline to stdout when `path` is "-", else to the output
// file (put in place when the command ends); throws std::runtime_error naming
// the file when it cannot be written.
void write_json(uavcli::OutputFiles& files, const std::string& path, const std::string& json);

}  // namespace uavplan
