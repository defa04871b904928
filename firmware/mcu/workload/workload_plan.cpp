// Workloads: a full plan of the seed scenario, and a replan after a limits
// change. The planner object (~80 KB, planner/config.hpp) lives in static
// storage; it is constructed at uavw_prepare (first use), not by a static
// constructor.
#include "workload.hpp"

namespace {

using Result = planner::DefaultPlanner::ResultType;

planner::DefaultPlanner& the_planner() noexcept {
  static planner::DefaultPlanner p;
  return p;
}

Result g_plan{};
Result g_replan{};
Result g_family_worst{};
planner::Limits g_replan_limits{};
perf_model::FlightLimits g_degraded{};

}  // namespace

namespace uavw {

const Result& plan_result() noexcept { return g_plan; }
const Result& replan_result() noexcept { return g_replan; }
const Result& family_worst_result() noexcept { return g_family_worst; }
const planner::Limits& replan_limits() noexcept { return g_replan_limits; }
const perf_model::FlightLimits& degraded_engine_limits() noexcept { return g_degraded; }

int prepare_plan() noexcept {
  g_plan = Result{};
  g_replan = Result{};
  (void)the_planner();
  g_family_worst = Result{};
  int rc = seed_world().validate() == planner::WorldStatus::kOk ? 0 : 1;
  rc |= family_worst_world().validate() == planner::WorldStatus::kOk ? 0 : 1;

  // The degraded engine of the replan: the model's power at the design
  // altitude on an ISA + 20 K day, of which the engine delivers 60 %
  // (theta_max drops from 26.9 to about 12 deg, beta_max from 47.3 to 44 deg).
  perf_model::FlightCondition hot = design_condition();
  hot.isa_offset_k = 20.0;
  perf_model::FlightLimits model{};
  if (perf_model::compute_limits(uav1_profile(), hot, model) != perf_model::LimitsStatus::kOk) {
    rc = 1;
  }
  hot.measured_power_w = 0.6 * model.model_power_w;
  if (perf_model::compute_limits(uav1_profile(), hot, g_degraded) != perf_model::LimitsStatus::kOk) {
    rc = 1;
  }
  g_replan_limits = table2_limits();
  g_replan_limits.theta_max_rad = g_degraded.theta_max_rad;
  g_replan_limits.beta_max_rad = g_degraded.beta_max_rad;
  return rc;
}

}  // namespace uavw

extern "C" __attribute__((noinline)) void uavw_plan_full(void) {
  planner::DefaultPlanner& p = the_planner();
  if (p.reset(uavw::seed_world(), uavw::seed_config()) != planner::PlanStatus::kNotStarted) {
    g_plan = p.result();
    return;
  }
  g_plan = p.plan(uavw::seed_query(), uavw::table2_limits());
}

extern "C" __attribute__((noinline)) void uavw_replan_limits(void) {
  g_replan = the_planner().plan(uavw::seed_query(), uavw::replan_limits());
}

extern "C" __attribute__((noinline)) void uavw_plan_family_worst(void) {
  planner::DefaultPlanner& p = the_planner();
  if (p.reset(uavw::family_worst_world(), uavw::family_worst_config()) != planner::PlanStatus::kNotStarted) {
    g_family_worst = p.result();
    return;
  }
  g_family_worst = p.plan(uavw::family_worst_query(), uavw::family_worst_limits());
}
