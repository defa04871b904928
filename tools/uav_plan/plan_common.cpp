#include "plan_common.hpp"

#include <chrono>
#include <iostream>
#include <stdexcept>

namespace uavplan {

void apply_planner_options(const uavcli::Args& args, uavcfg::Scenario& s) {
  if (auto n = args.integer("samples")) {
    if (*n < 1 || *n > static_cast<std::int64_t>(planner::kDefaultSamples)) {
      throw uavcli::UsageError("--samples must be in 1.." + std::to_string(planner::kDefaultSamples));
    }
    s.config.samples = static_cast<std::uint16_t>(*n);
  }
  if (auto seed = args.integer("seed")) {
    if (*seed < 0) {
      throw uavcli::UsageError("--seed must be >= 0");
    }
    s.config.seed = static_cast<std::uint64_t>(*seed);
  }
  if (auto k = args.value("sampler")) {
    if (*k == "random") {
      s.config.sampler = planner::SamplerKind::kRandom;
    } else if (*k == "halton") {
      s.config.sampler = planner::SamplerKind::kHalton;
    } else {
      throw uavcli::UsageError("--sampler must be random or halton, not '" + *k + "'");
    }
  }
}

planner::CheckOptions route_check_options(const uavcfg::Scenario& s) {
  planner::CheckOptions co;
  co.has_start_heading = s.query.has_start_heading;
  co.start_heading_rad = s.query.start_heading_rad;
  co.check_endpoints = true;
  co.start_m = s.query.start_m;
  co.goal_m = s.query.goal_m;
  return co;
}

TimedPlan timed_plan(planner::DefaultPlanner& p, const uavcfg::Scenario& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& res = p.plan(s.query, s.limits);
  const auto t1 = std::chrono::steady_clock::now();
  return {res, std::chrono::duration<double, std::micro>(t1 - t0).count()};
}

std::optional<std::string> add_json_output(const uavcli::Args& args, uavcli::OutputFiles& files) {
  std::optional<std::string> path = args.value("json");
  if (path) {
    files.add("json", *path, uavcli::Keep::kWhenRan, true);
  }
  files.check();
  return path;
}

void write_json(uavcli::OutputFiles& files, const std::string& path, const std::string& json) {
  files.write(path, json + "\n");
}

}  // namespace uavplan
