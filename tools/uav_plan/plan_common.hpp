#pragma once
// What `uav-plan plan` and `uav-plan sweep` share: the planner options that
// override a scenario's [planner] table, the checker options for a route of
// the scenario's query, one timed plan() and writing a JSON result.
#include <optional>
#include <string>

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

// Declares --json OUT|- (a report: kept when the command ran, also when its
// result is a failure, which the JSON states) and checks every output path.
// Returns the path if --json was given.
std::optional<std::string> add_json_output(const uavcli::Args& args, uavcli::OutputFiles& files);

// `json` and a newline to stdout when `path` is "-", else to the output
// file (put in place when the command ends); throws std::runtime_error naming
// the file when it cannot be written.
void write_json(uavcli::OutputFiles& files, const std::string& path, const std::string& json);

}  // namespace uavplan
