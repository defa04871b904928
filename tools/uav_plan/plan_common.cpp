#include "plan_common.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>

namespace uavplan {

void apply_tuning(const std::string& text, planner::PlannerConfig& c) {
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t comma = text.find(',', pos);
    const std::string item = text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    pos = comma == std::string::npos ? text.size() + 1 : comma + 1;
    if (item.empty()) {
      continue;
    }
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw uavcli::UsageError("--tune expects KEY=VALUE[,KEY=VALUE...], not '" + item + "'");
    }
    const std::string k = item.substr(0, eq);
    const double v = uavcli::parse_number(item.substr(eq + 1), "--tune " + k);
    auto u8 = [&](double x) {
      if (!(x >= 0.0 && x <= 255.0)) {
        throw uavcli::UsageError("--tune " + k + ": out of range");
      }
      return static_cast<std::uint8_t>(x);
    };
    if (k == "len_short") {
      c.len_short = v;
    } else if (k == "steep_short") {
      c.steep_short = v != 0.0;
    } else if (k == "len_long") {
      c.len_long = v;
    } else if (k == "jitter") {
      c.jitter = v;
    } else if (k == "bin_xy_lmin") {
      c.bin_xy_lmin = v;
    } else if (k == "bin_z_m") {
      c.bin_z_m = v;
    } else if (k == "heading_bins") {
      c.heading_bins = u8(v);
    } else if (k == "turn_steps") {
      c.turn_steps = u8(v);
    } else if (k == "start_fan") {
      c.start_fan = u8(v);
    } else if (k == "dogleg_steps") {
      c.dogleg_steps = u8(v);
    } else if (k == "altitude_set") {
      c.altitude_set = u8(v);
    } else if (k == "escalate_after") {
      c.escalate_after = static_cast<std::uint16_t>(v);
    } else if (k == "escalate_factor") {
      c.escalate_factor = v;
    } else if (k == "max_escalations") {
      c.max_escalations = u8(v);
    } else if (k == "weight") {
      c.weight = v;
    } else if (k == "attempts") {
      c.attempts = u8(v);
    } else if (k == "reverse_search") {
      c.reverse_search = v != 0.0;
    } else if (k == "reverse_search_with_heading") {
      c.reverse_search_with_heading = v != 0.0;
    } else if (k == "improve_rounds") {
      c.improve_rounds = u8(v);
    } else if (k == "improve_budget_ops") {
      c.improve_budget_ops = static_cast<std::uint64_t>(v);
    } else if (k == "refine") {
      c.refine = v != 0.0;
    } else if (k == "refine_min_step_m") {
      c.refine_min_step_m = v;
    } else if (k == "refine_step_factor") {
      c.refine_step_factor = v;
    } else if (k == "refine_insert_rounds") {
      c.refine_insert_rounds = u8(v);
    } else if (k == "refine_split_rounds") {
      c.refine_split_rounds = u8(v);
    } else if (k == "refine_split_step_m") {
      c.refine_split_step_m = v;
    } else if (k == "refine_max_candidates") {
      c.refine_max_candidates = static_cast<std::uint32_t>(v);
    } else if (k == "work_budget_ops") {
      c.work_budget_ops = static_cast<std::uint64_t>(v);
    } else {
      throw uavcli::UsageError("--tune: unknown planner setting '" + k + "'");
    }
  }
}

void apply_planner_options(const uavcli::Args& args, uavcfg::Scenario& s) {
  if (auto n = args.integer("labels")) {
    if (*n < 64 || *n > static_cast<std::int64_t>(planner::DefaultPlanner::kMaxLabels)) {
      throw uavcli::UsageError("--labels must be in 64.." + std::to_string(planner::DefaultPlanner::kMaxLabels));
    }
    s.config.max_labels = static_cast<std::uint16_t>(*n);
  }
  if (auto t = args.value("tune")) {
    apply_tuning(*t, s.config);
  }
  if (auto seed = args.integer("seed")) {
    if (*seed < 0) {
      throw uavcli::UsageError("--seed must be >= 0");
    }
    s.config.seed = static_cast<std::uint64_t>(*seed);
  }
}

TimedPlan timed_plan(planner::DefaultPlanner& p, const uavcfg::Scenario& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& res = p.plan(s.query, s.limits);
  const auto t1 = std::chrono::steady_clock::now();
  return {res, std::chrono::duration<double, std::micro>(t1 - t0).count()};
}

std::optional<std::string> add_json_output(const uavcli::Args& args, uavcli::OutputFiles& files) {
  std::optional<std::string> path = args.value("json");
  files.add_if_set("json", path, uavcli::Keep::kWhenRan, true);
  files.check();
  return path;
}

void write_json(uavcli::OutputFiles& files, const std::string& path, const std::string& json) {
  files.write(path, json + "\n");
}

SeedRun run_seed(planner::DefaultPlanner& p, uavcfg::Scenario& s, std::uint64_t seed) {
  SeedRun r;
  r.seed = seed;
  s.config.seed = seed;
  if (p.reset(s.world, s.config) != planner::PlanStatus::kNotStarted) {
    throw std::runtime_error(s.path + ": planner rejected the scenario configuration");
  }
  const TimedPlan tp = timed_plan(p, s);
  const auto& res = tp.result;
  r.status = res.status;
  r.last_search = res.last_search;
  r.time_us = tp.time_us;
  r.ops = res.work.ops;
  r.expanded = res.work.labels_expanded;
  r.attempts = res.work.attempts;
  if (res.status == planner::PlanStatus::kOk) {
    r.has_route = true;
    r.cost_m = res.route.cost_m;
    planner::RouteCheck<planner::kDefaultMaxWaypoints> chk{};
    r.checker_ok = planner::check_route(s.world, res.route, s.limits, uavcfg::route_check_options(s), chk);
    r.violations = chk.violations;
  }
  return r;
}

void SweepTally::add(const SeedRun& r) {
  ++statuses[planner::to_string(r.status)];
  times_us.push_back(r.time_us);
  if (r.has_route) {
    ++routes;
    checker_failures += r.checker_ok ? 0U : 1U;
  }
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) {
    return std::nan("");
  }
  std::sort(v.begin(), v.end());
  // Nearest rank.
  const double rank = std::ceil(q * static_cast<double>(v.size()));
  const std::size_t idx = rank < 1.0 ? 0 : static_cast<std::size_t>(rank) - 1;
  return v[std::min(idx, v.size() - 1)];
}

void quantiles_json(uavexport::JsonWriter& w, const char* key, const std::vector<double>& v,
                    std::initializer_list<NamedQuantile> at, int decimals) {
  w.key(key).begin_object();
  for (const NamedQuantile& nq : at) {
    w.key(nq.name).number(quantile(v, nq.q), decimals);
  }
  w.end_object();
}

void counts_json(uavexport::JsonWriter& w, const char* key, const std::map<std::string, std::size_t>& counts) {
  w.key(key).begin_object();
  for (const auto& [name, n] : counts) {
    w.key(name).unsigned_integer(n);
  }
  w.end_object();
}

}  // namespace uavplan
