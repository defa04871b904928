// The workloads carry their inputs built in (an MCU image reads no files).
// They must be the project's files, not a drifting copy: the UAV1 profile
// must equal what uavcfg::load_profile makes of profiles/uav1.toml, and the
// seed scenario what uavcfg::load_scenario makes of scenarios/paper-uav1.toml,
// field by field and bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "app_workload.hpp"
#include "firmware_linux/setup.hpp"
#include "uavcfg/profile_loader.hpp"
#include "uavcfg/scenario_loader.hpp"
#include "workload.hpp"

namespace {

std::string source_dir() {
  const char* d = std::getenv("UAV_SOURCE_DIR");
  return d != nullptr ? d : ".";
}

#define EXPECT_SAME_BITS(a, b) \
  EXPECT_EQ(std::bit_cast<std::uint64_t>(static_cast<double>(a)), std::bit_cast<std::uint64_t>(static_cast<double>(b))) << #a

// The built-in world, query and fixed limits against a scenario file, field
// by field, bit for bit (shared by the seed and the family-worst-case checks).
void expect_same_world(const planner::DefaultWorld& w, const uavcfg::Scenario& f) {
  const planner::Box& bb = w.box();
  const planner::Box& fb = f.world.box();
  EXPECT_SAME_BITS(bb.x_min_m, fb.x_min_m);
  EXPECT_SAME_BITS(bb.x_max_m, fb.x_max_m);
  EXPECT_SAME_BITS(bb.y_min_m, fb.y_min_m);
  EXPECT_SAME_BITS(bb.y_max_m, fb.y_max_m);
  EXPECT_SAME_BITS(bb.z_min_m, fb.z_min_m);
  EXPECT_SAME_BITS(bb.z_max_m, fb.z_max_m);
  EXPECT_SAME_BITS(w.clearance_m(), f.world.clearance_m());
  ASSERT_EQ(w.peaks().size(), f.world.peaks().size());
  for (std::size_t i = 0; i < w.peaks().size(); ++i) {
    EXPECT_SAME_BITS(w.peaks()[i].x_m, f.world.peaks()[i].x_m);
    EXPECT_SAME_BITS(w.peaks()[i].y_m, f.world.peaks()[i].y_m);
    EXPECT_SAME_BITS(w.peaks()[i].height_m, f.world.peaks()[i].height_m);
    EXPECT_SAME_BITS(w.peaks()[i].spread_m, f.world.peaks()[i].spread_m);
  }
  EXPECT_EQ(w.no_fly().size(), f.world.no_fly().size());
}

void expect_same_query(const planner::Query& q, const uavcfg::Scenario& f) {
  EXPECT_TRUE(q.start_m == f.query.start_m);
  EXPECT_TRUE(q.goal_m == f.query.goal_m);
  EXPECT_EQ(q.has_start_heading, f.query.has_start_heading);
  if (q.has_start_heading) {
    EXPECT_SAME_BITS(q.start_heading_rad, f.query.start_heading_rad);
  }
}

void expect_same_limits(const planner::Limits& l, const uavcfg::Scenario& f) {
  EXPECT_SAME_BITS(l.theta_max_rad, f.limits.theta_max_rad);
  EXPECT_SAME_BITS(l.beta_max_rad, f.limits.beta_max_rad);
  EXPECT_SAME_BITS(l.min_segment_m, f.limits.min_segment_m);
  EXPECT_SAME_BITS(l.range_m, f.limits.range_m);
  EXPECT_EQ(l.band_count, f.limits.band_count);
}

TEST(SeedInputs, Uav1ProfileEqualsProfileFile) {
  const perf_model::Profile f = uavcfg::load_profile(source_dir() + "/profiles/uav1.toml");
  const perf_model::Profile& b = uavw::uav1_profile();
  EXPECT_SAME_BITS(b.airframe.mass_kg, f.airframe.mass_kg);
  EXPECT_SAME_BITS(b.airframe.wing_area_m2, f.airframe.wing_area_m2);
  EXPECT_SAME_BITS(b.airframe.cd0, f.airframe.cd0);
  EXPECT_SAME_BITS(b.airframe.k_induced, f.airframe.k_induced);
  EXPECT_SAME_BITS(b.airframe.cl_max, f.airframe.cl_max);
  EXPECT_SAME_BITS(b.airframe.n_z_structural, f.airframe.n_z_structural);
  EXPECT_SAME_BITS(b.engine.power_sl_w, f.engine.power_sl_w);
  EXPECT_SAME_BITS(b.engine.mass_kg, f.engine.mass_kg);
  EXPECT_SAME_BITS(b.engine.sfc_kg_per_j, f.engine.sfc_kg_per_j);
  EXPECT_SAME_BITS(b.propeller.efficiency, f.propeller.efficiency);
  EXPECT_SAME_BITS(b.fuel.fraction, f.fuel.fraction);
  EXPECT_SAME_BITS(b.cruise.speed_mps, f.cruise.speed_mps);
  EXPECT_EQ(b.cruise.policy, f.cruise.policy);
  EXPECT_EQ(b.climb.policy, f.climb.policy);
  if (f.climb.policy == perf_model::ClimbSpeedPolicy::kFixed) {
    EXPECT_SAME_BITS(b.climb.speed_mps, f.climb.speed_mps);
  }
  EXPECT_SAME_BITS(b.design.altitude_m, f.design.altitude_m);
  EXPECT_SAME_BITS(b.design.isa_offset_k, f.design.isa_offset_k);
  EXPECT_SAME_BITS(b.limits.min_segment_m, f.limits.min_segment_m);
  EXPECT_SAME_BITS(b.limits.max_turn_rad, f.limits.max_turn_rad);
  EXPECT_SAME_BITS(b.bands.base_m, f.bands.base_m);
  EXPECT_SAME_BITS(b.bands.step_m, f.bands.step_m);
  EXPECT_EQ(b.bands.count, f.bands.count);
  EXPECT_SAME_BITS(b.fallback.max_climb_rad, f.fallback.max_climb_rad);
  EXPECT_SAME_BITS(b.fallback.max_turn_rad, f.fallback.max_turn_rad);
  EXPECT_SAME_BITS(b.fallback.climb_rate_mps, f.fallback.climb_rate_mps);
  EXPECT_SAME_BITS(b.fallback.range_m, f.fallback.range_m);
  EXPECT_SAME_BITS(b.fallback.endurance_s, f.fallback.endurance_s);
  EXPECT_EQ(b.model.lapse, f.model.lapse);
  EXPECT_EQ(b.model.design_lapse, f.model.design_lapse);
}

TEST(SeedInputs, SeedScenarioEqualsScenarioFile) {
  const uavcfg::Scenario f = uavcfg::load_scenario(source_dir() + "/scenarios/paper-uav1.toml");
  expect_same_world(uavw::seed_world(), f);
  expect_same_query(uavw::seed_query(), f);
  expect_same_limits(uavw::table2_limits(), f);

  const planner::PlannerConfig& c = uavw::seed_config();
  EXPECT_EQ(c.seed, f.config.seed);
  EXPECT_EQ(c.max_labels, f.config.max_labels);
  EXPECT_SAME_BITS(c.len_short, f.config.len_short);
  EXPECT_SAME_BITS(c.len_long, f.config.len_long);
  EXPECT_SAME_BITS(c.jitter, f.config.jitter);
  EXPECT_SAME_BITS(c.bin_xy_lmin, f.config.bin_xy_lmin);
  EXPECT_SAME_BITS(c.bin_z_m, f.config.bin_z_m);
  EXPECT_EQ(c.heading_bins, f.config.heading_bins);
  EXPECT_EQ(c.turn_steps, f.config.turn_steps);
  EXPECT_EQ(c.start_fan, f.config.start_fan);
  EXPECT_EQ(c.altitude_set, f.config.altitude_set);
  EXPECT_SAME_BITS(c.weight, f.config.weight);
  EXPECT_EQ(c.escalate_after, f.config.escalate_after);
  EXPECT_SAME_BITS(c.escalate_factor, f.config.escalate_factor);
  EXPECT_EQ(c.max_escalations, f.config.max_escalations);
  EXPECT_EQ(c.attempts, f.config.attempts);
  EXPECT_SAME_BITS(c.clearance_margin_m, f.config.clearance_margin_m);
  EXPECT_EQ(c.refine, f.config.refine);
  EXPECT_SAME_BITS(c.refine_initial_step_m, f.config.refine_initial_step_m);
  EXPECT_SAME_BITS(c.refine_min_step_m, f.config.refine_min_step_m);
  EXPECT_SAME_BITS(c.refine_step_factor, f.config.refine_step_factor);
  EXPECT_EQ(c.refine_directions, f.config.refine_directions);
  EXPECT_EQ(c.refine_max_candidates, f.config.refine_max_candidates);
  EXPECT_EQ(c.refine_insert_rounds, f.config.refine_insert_rounds);
  EXPECT_SAME_BITS(c.refine_insert_step_m, f.config.refine_insert_step_m);
  EXPECT_EQ(c.work_budget_ops, f.config.work_budget_ops);
}

// The family's worst case built into the workloads is scenarios/family/f110.toml
// with planner seed 1 (the sweep sets each run's seed).
TEST(SeedInputs, FamilyWorstCaseEqualsItsScenarioFile) {
  const uavcfg::Scenario f = uavcfg::load_scenario(source_dir() + "/scenarios/family/f110.toml");
  expect_same_world(uavw::family_worst_world(), f);
  expect_same_query(uavw::family_worst_query(), f);
  expect_same_limits(uavw::family_worst_limits(), f);
  // The file's planner table with the run's seed is the workload's config.
  planner::PlannerConfig expect = f.config;
  expect.seed = 1;
  const planner::PlannerConfig& c = uavw::family_worst_config();
  EXPECT_EQ(c.seed, expect.seed);
  EXPECT_EQ(c.max_labels, expect.max_labels);
  EXPECT_EQ(c.attempts, expect.attempts);
  EXPECT_EQ(c.improve_rounds, expect.improve_rounds);
  EXPECT_EQ(c.improve_budget_ops, expect.improve_budget_ops);
  EXPECT_EQ(c.work_budget_ops, expect.work_budget_ops);
  EXPECT_EQ(c.heading_bins, expect.heading_bins);
  EXPECT_EQ(c.turn_steps, expect.turn_steps);
  EXPECT_EQ(c.altitude_set, expect.altitude_set);
}

// The application workloads' configuration is what uav-planner builds from the
// same two files (firmware::setup::load_app_config): the parts it takes from
// the files, and the parts it sets itself.
TEST(SeedInputs, AppConfigEqualsUavPlannersConfig) {
  const firmware::AppConfig f =
      firmware::setup::load_app_config(source_dir() + "/profiles/uav1.toml", source_dir() + "/scenarios/paper-uav1.toml");
  const firmware::AppConfig& b = uavw::app_config();
  // Profile, world and planner settings: the built-in inputs checked above.
  EXPECT_SAME_BITS(b.profile.airframe.mass_kg, f.profile.airframe.mass_kg);
  EXPECT_SAME_BITS(b.profile.engine.power_sl_w, f.profile.engine.power_sl_w);
  EXPECT_EQ(b.world.peaks().size(), f.world.peaks().size());
  EXPECT_SAME_BITS(b.world.clearance_m(), f.world.clearance_m());
  EXPECT_EQ(b.planner.max_labels, f.planner.max_labels);
  EXPECT_EQ(b.planner.seed, f.planner.seed);
  EXPECT_EQ(b.planner.work_budget_ops, f.planner.work_budget_ops);
  // What make_app_config decides.
  EXPECT_EQ(b.tx_port, f.tx_port);
  EXPECT_EQ(b.has_default_goal, f.has_default_goal);
  EXPECT_TRUE(b.default_goal_m == f.default_goal_m);
  EXPECT_EQ(b.coord_frame, f.coord_frame);
  EXPECT_EQ(b.telemetry.port_count, f.telemetry.port_count);
  EXPECT_EQ(b.telemetry.native.base_id, f.telemetry.native.base_id);
  EXPECT_EQ(b.telemetry.ports[0].native, f.telemetry.ports[0].native);
  EXPECT_EQ(b.telemetry.ports[0].dronecan, f.telemetry.ports[0].dronecan);
  EXPECT_EQ(b.telemetry.ports[0].j1939, f.telemetry.ports[0].j1939);
  EXPECT_EQ(b.telemetry.required, f.telemetry.required);
  // uav-planner's defaults (its --plan-ops-per-step default is AppConfig's).
  EXPECT_EQ(b.plan_ops_per_step, f.plan_ops_per_step);
  EXPECT_EQ(b.rx_frames_per_port, f.rx_frames_per_port);
  EXPECT_EQ(firmware::check_config(b), firmware::InitStatus::kOk);
}

// The design point of the profile is the condition compute_limits is timed at.
TEST(SeedInputs, DesignConditionIsTheProfilesDesignPoint) {
  const perf_model::FlightCondition& c = uavw::design_condition();
  EXPECT_EQ(c.altitude_m, uavw::uav1_profile().design.altitude_m);
  EXPECT_EQ(c.isa_offset_k, uavw::uav1_profile().design.isa_offset_k);
  EXPECT_NE(c.static_pressure_pa, c.static_pressure_pa);  // NaN: altitude decides
  EXPECT_NE(c.mass_kg, c.mass_kg);                        // NaN: take-off mass
  EXPECT_NE(c.measured_power_w, c.measured_power_w);      // NaN: no engine health input
}

}  // namespace
