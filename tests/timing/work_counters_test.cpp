// Exact work counters of the seed scenario (issue 6): the planner's and the
// performance model's counters are pinned, so any change in the work they do
// shows up in review as a change of these numbers. The same counters are
// printed by the Cortex-M7 image and must match there too
// (mcu_host_qemu_identical). Besides the pins, every counter is checked
// against bounds that follow from the configuration alone, and the work is
// shown to be allocation-free and repeatable.
//
// Updating a pin: run this test, take the reported value, and say in the
// review why the work changed (docs/timing.md).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "alloc_probe.hpp"
#include "app_workload.hpp"
#include "hal/protocol/native_table.hpp"
#include "workload.hpp"

namespace {

struct PlanPins {
  std::uint32_t attempts, improvements, labels_pushed, labels_improved, labels_expanded, labels_blocked,
      labels_evicted, labels_pruned, labels_collected, goal_links_tried, goal_links_found, segments_certified,
      segments_bounded, terrain_evals, bound_evals, refine_candidates, refine_certified, refine_accepted,
      refine_removed;
  std::uint64_t ops;
};

// Seed scenario, seed 1, Table 2 limits (uavw_plan_full).
constexpr PlanPins kSeedPlan{2, 1, 4116, 745, 400, 206, 0, 0, 0, 352, 2, 1958, 34, 9137, 4707, 1007, 615, 27, 6, 60471};
// Replan with the degraded engine's limits (uavw_replan_limits).
constexpr PlanPins kReplan{3, 2, 2764, 415, 329, 145, 0, 0, 0, 251, 3, 2480, 22, 9022, 5267, 1708, 1053, 58, 6, 60528};
// compute_limits at the design point: 17 bands; every point solves v_max
// (UAV1 cruises at a fraction of v_max), theta_best needs no bisection there.
constexpr std::uint32_t kLimitsPointEvaluations = 20;
constexpr std::uint32_t kLimitsRootIterations = 160;

// The application workloads (app_workload.hpp). Elementary telemetry steps
// (TelemetryMonitor::work_units) of one full set of 11 native input frames
// and of one ENG_FAST frame; the first plan of the application (start of
// flight from the scripted nav state, 2000/1000/500 m heading 45 deg).
// 58 since the wind (AIR_SPEED.WindEast/North): one more offer and one more resolved quantity.
constexpr std::uint64_t kStepTelemetryWork = 58;
constexpr std::uint64_t kFrameTelemetryWork = 6;
constexpr std::uint64_t kAppFirstPlanOps = 69106;
constexpr std::uint64_t kAppFirstPlanSteps = 7;
constexpr std::size_t kAppRouteWaypoints = 5;

// The counters in PlanPins order, to paste into a pin after an intended change.
std::string as_pins(const planner::WorkCounters& w) {
  std::ostringstream o;
  o << "{" << w.attempts << ", " << w.improvements << ", " << w.labels_pushed << ", " << w.labels_improved << ", "
    << w.labels_expanded << ", " << w.labels_blocked << ", " << w.labels_evicted << ", " << w.labels_pruned << ", "
    << w.labels_collected << ", " << w.goal_links_tried << ", " << w.goal_links_found << ", "
    << w.segments_certified << ", " << w.segments_bounded << ", " << w.terrain_evals << ", " << w.bound_evals
    << ", " << w.refine_candidates << ", " << w.refine_certified << ", " << w.refine_accepted << ", "
    << w.refine_removed << ", " << w.ops << "}";
  return o.str();
}

void expect_pins(const planner::WorkCounters& w, const PlanPins& p) {
  SCOPED_TRACE("counters now: " + as_pins(w));
  EXPECT_EQ(w.attempts, p.attempts);
  EXPECT_EQ(w.improvements, p.improvements);
  EXPECT_EQ(w.labels_pushed, p.labels_pushed);
  EXPECT_EQ(w.labels_improved, p.labels_improved);
  EXPECT_EQ(w.labels_expanded, p.labels_expanded);
  EXPECT_EQ(w.labels_blocked, p.labels_blocked);
  EXPECT_EQ(w.labels_evicted, p.labels_evicted);
  EXPECT_EQ(w.labels_pruned, p.labels_pruned);
  EXPECT_EQ(w.labels_collected, p.labels_collected);
  EXPECT_EQ(w.goal_links_tried, p.goal_links_tried);
  EXPECT_EQ(w.goal_links_found, p.goal_links_found);
  EXPECT_EQ(w.segments_certified, p.segments_certified);
  EXPECT_EQ(w.segments_bounded, p.segments_bounded);
  EXPECT_EQ(w.terrain_evals, p.terrain_evals);
  EXPECT_EQ(w.bound_evals, p.bound_evals);
  EXPECT_EQ(w.refine_candidates, p.refine_candidates);
  EXPECT_EQ(w.refine_certified, p.refine_certified);
  EXPECT_EQ(w.refine_accepted, p.refine_accepted);
  EXPECT_EQ(w.refine_removed, p.refine_removed);
  EXPECT_EQ(w.ops, p.ops);
}

// Bounds that hold for any correct run, from the configuration alone.
void expect_consistent(const planner::WorkCounters& w, const planner::PlannerConfig& c) {
  EXPECT_GE(w.attempts, 1U);
  EXPECT_LE(w.attempts, static_cast<std::uint32_t>(c.attempts) + c.improve_rounds);
  EXPECT_LE(w.improvements, c.improve_rounds);
  EXPECT_LE(w.segments_bounded, w.segments_certified);
  // Every expanded or blocked label was pushed first (the start label is not a push).
  EXPECT_LE(w.labels_expanded + w.labels_blocked, w.labels_pushed + w.attempts);
  EXPECT_LE(w.labels_evicted, w.labels_pushed);
  EXPECT_LE(w.goal_links_found, w.goal_links_tried);
  EXPECT_LE(w.refine_certified, w.refine_candidates);
  EXPECT_LE(w.refine_accepted, w.refine_candidates);
  EXPECT_LE(w.refine_candidates, c.refine_max_candidates);
  EXPECT_LE(w.ops, c.work_budget_ops);
  EXPECT_GT(w.ops, 0U);
}

class WorkCounters : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(uavw_prepare(), 0); }
};

TEST_F(WorkCounters, SeedPlanIsPinned) {
  uavw_plan_full();
  const auto& r = uavw::plan_result();
  ASSERT_EQ(r.status, planner::PlanStatus::kOk);
  EXPECT_EQ(r.last_search, planner::SearchOutcome::kFound);
  EXPECT_EQ(r.work.attempts, 1U + r.work.improvements);  // the first lattice holds a route
  expect_consistent(r.work, uavw::seed_config());
  expect_pins(r.work, kSeedPlan);
}

TEST_F(WorkCounters, ReplanAfterLimitsChangeIsPinned) {
  uavw_plan_full();
  uavw_replan_limits();
  const auto& r = uavw::replan_result();
  ASSERT_EQ(r.status, planner::PlanStatus::kOk);
  expect_consistent(r.work, uavw::seed_config());
  expect_pins(r.work, kReplan);
}

TEST_F(WorkCounters, ComputeLimitsIsPinned) {
  uavw_compute_limits();
  const perf_model::FlightLimits& l = uavw::limits();
  ASSERT_EQ(l.status, perf_model::LimitsStatus::kOk);
  EXPECT_LE(l.work.point_evaluations, perf_model::kMaxPointEvaluations);
  EXPECT_LE(l.work.root_iterations, perf_model::kMaxRootIterations);
  // Whole solves only: one fixed Newton run for v_max per point evaluation
  // (the kFractionOfVmax policy), plus at most one theta_best bisection.
  ASSERT_GE(l.work.root_iterations, l.work.point_evaluations * perf_model::kVmaxNewtonIterations);
  const std::uint32_t rest = l.work.root_iterations - l.work.point_evaluations * perf_model::kVmaxNewtonIterations;
  EXPECT_TRUE(rest == 0U || rest == perf_model::kRootBisectionIterations) << rest;
  EXPECT_GE(l.work.point_evaluations, 2U + l.band_count);  // design point, condition, one per band
  EXPECT_EQ(l.work.point_evaluations, kLimitsPointEvaluations);
  EXPECT_EQ(l.work.root_iterations, kLimitsRootIterations);
}

// Same inputs, same work, same route to the last bit: the counters are a
// function of the inputs only.
TEST_F(WorkCounters, RepeatedPlanIsBitIdentical) {
  uavw_plan_full();
  const auto first = uavw::plan_result();
  uavw_plan_full();
  const auto& second = uavw::plan_result();
  ASSERT_EQ(first.route.count, second.route.count);
  for (std::size_t i = 0; i < first.route.count; ++i) {
    const planner::Vec3& a = first.route.points[i];
    const planner::Vec3& b = second.route.points[i];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.x()), std::bit_cast<std::uint64_t>(b.x()));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.y()), std::bit_cast<std::uint64_t>(b.y()));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.z()), std::bit_cast<std::uint64_t>(b.z()));
  }
  EXPECT_EQ(std::bit_cast<std::uint64_t>(first.route.cost_m), std::bit_cast<std::uint64_t>(second.route.cost_m));
  EXPECT_EQ(first.work.ops, second.work.ops);
  EXPECT_EQ(first.work.terrain_evals, second.work.terrain_evals);
}

// The measured workloads allocate nothing (the MCU link proves it for the
// target; this is the host's view), with the probe's negative control.
TEST_F(WorkCounters, WorkloadsAllocateNothing) {
  alloc_probe::Scope scope;
  uavw_compute_limits();
  uavw_encode_frame();
  uavw_decode_frame();
  uavw_plan_full();
  uavw_replan_limits();
  // The application from init() on: ~100 cycles, the first plan, a route
  // transfer and its ACK, the two measured steps, the telemetry frame.
  ASSERT_EQ(uavw_app_prepare(), 0);
  uavw_firmware_step_plan();
  ASSERT_EQ(uavw_app_stage_steady(), 0);
  uavw_firmware_step();
  uavw_app_finish();
  uavw_telemetry_frame();
  EXPECT_EQ(scope.counts().total(), 0U);
}

// ---- the application workloads ---------------------------------------------------

// The input messages of the native table: what the planner receives periodically.
std::size_t periodic_input_messages() {
  std::size_t n = 0;
  for (const hal::proto::MessageDef& m : hal::native::kMessages) {
    n += (m.direction == hal::proto::Direction::kToPlanner && m.period_ms > 0U) ? 1U : 0U;
  }
  return n;
}

// Whether a planner output with this table period is due at time t of the
// application's clock (its schedule starts at the first step, kAppStartNs).
std::uint64_t due_at(hal::native::MsgId m, std::uint64_t t_ns) {
  const std::uint64_t period_ns = std::uint64_t{hal::native::message_def(m).period_ms} * 1'000'000ULL;
  return ((t_ns - uavw::kAppStartNs) % period_ns) == 0U ? 1U : 0U;
}

void run_app_workloads() {
  ASSERT_EQ(uavw_app_prepare(), 0);
  uavw_firmware_step_plan();
  ASSERT_EQ(uavw_app_stage_steady(), 0);
  uavw_firmware_step();
  uavw_app_finish();
}

// What both measured steps have in common: every input frame drained and
// accepted, limits computed once, the periodic outputs due at that time sent.
void expect_full_cycle(const uavw::StepRecord& s) {
  using hal::native::MsgId;
  const firmware::AppCounters& b = s.before;
  const firmware::AppCounters& a = s.after;
  ASSERT_TRUE(s.done);
  EXPECT_EQ(s.result, firmware::StepResult::kOk);
  EXPECT_EQ(s.frames_drained, periodic_input_messages());
  EXPECT_EQ(s.frames_drained, uavw::ScriptedPeer::kInputMessages);
  EXPECT_EQ(a.rx_frames - b.rx_frames, s.frames_drained);
  EXPECT_EQ(s.telemetry_accepted_after - s.telemetry_accepted_before, s.frames_drained);  // nothing rejected
  EXPECT_EQ(s.telemetry_work_after - s.telemetry_work_before, kStepTelemetryWork);
  EXPECT_EQ(a.rx_budget_hits, b.rx_budget_hits);
  EXPECT_EQ(a.steps - b.steps, 1U);
  EXPECT_EQ(a.limits_computations - b.limits_computations, 1U);
  EXPECT_EQ(a.fallback_cycles, b.fallback_cycles);  // live limits
  const std::uint64_t want_a = due_at(MsgId::kPlnLimitsA, s.now_ns);
  const std::uint64_t want_b = due_at(MsgId::kPlnLimitsB, s.now_ns);
  const std::uint64_t want_hb = due_at(MsgId::kPlnHeartbeat, s.now_ns);
  EXPECT_EQ(want_a + want_b + want_hb, 3U) << "the measured cycles are chosen where every periodic output is due";
  EXPECT_EQ(a.limits_a_sent - b.limits_a_sent, want_a);
  EXPECT_EQ(a.limits_b_sent - b.limits_b_sent, want_b);
  EXPECT_EQ(a.heartbeats_sent - b.heartbeats_sent, want_hb);
  EXPECT_EQ(s.frames_sent, want_a + want_b + want_hb);
  EXPECT_EQ(a.tx_dropped, b.tx_dropped);
}

TEST_F(WorkCounters, FirmwareStepWithPlannerSliceIsPinned) {
  run_app_workloads();
  const uavw::StepRecord& s = uavw::plan_step();
  expect_full_cycle(s);
  EXPECT_EQ(s.now_ns, uavw::kPlanStepNs);
  // One planner slice in the middle of the first plan: it was running before
  // and is still running after (neither begin() nor the finish, route check
  // and transfer are in this step), and no route exists yet.
  EXPECT_TRUE(s.planning_before);
  EXPECT_TRUE(s.planning_after);
  EXPECT_EQ(s.after.plan_steps - s.before.plan_steps, 1U);
  EXPECT_EQ(s.after.replans_started, s.before.replans_started);
  EXPECT_EQ(s.after.routes_activated, 0U);
  EXPECT_EQ(s.after.violation_checks, s.before.violation_checks);
  EXPECT_FALSE(s.route_valid_after);
  // The whole first plan: its slices and operations (each slice runs at least
  // plan_ops_per_step operations, the last one the rest).
  const firmware::App& app = uavw::app();
  const std::uint64_t per_step = uavw::app_config().plan_ops_per_step;
  const firmware::ActiveRoute& r = app.active_route();
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(app.counters().replans_started, 1U);
  EXPECT_EQ(r.reasons, firmware::replan_reason::kStartOfFlight);
  EXPECT_EQ(r.plan_status, planner::PlanStatus::kOk);
  EXPECT_EQ(app.counters().plan_steps, (r.plan_ops + per_step - 1U) / per_step);
  EXPECT_EQ(app.counters().plan_steps, kAppFirstPlanSteps);
  EXPECT_EQ(r.plan_ops, kAppFirstPlanOps);
  EXPECT_EQ(r.route.count, kAppRouteWaypoints);
}

TEST_F(WorkCounters, SteadyFirmwareStepIsPinned) {
  run_app_workloads();
  const uavw::StepRecord& s = uavw::steady_step();
  expect_full_cycle(s);
  EXPECT_EQ(s.now_ns, uavw::kSteadyStepNs);
  // Steady state: the route is in force and acknowledged, nothing planned,
  // no route check (the 500 ms violation check falls in another cycle), no
  // route frames.
  EXPECT_FALSE(s.planning_before);
  EXPECT_FALSE(s.planning_after);
  EXPECT_TRUE(s.route_valid_after);
  EXPECT_TRUE(s.route_acked_after);
  EXPECT_EQ(s.after.plan_steps, s.before.plan_steps);
  EXPECT_EQ(s.after.replans_started, s.before.replans_started);
  EXPECT_EQ(s.after.violation_checks, s.before.violation_checks);
  EXPECT_EQ(s.after.route_transfers, s.before.route_transfers);
  EXPECT_EQ(s.after.acks_accepted, 1U);
  EXPECT_EQ(uavw::peer().counters().transfers_accepted, 1U);
  // The three frames went out in the table's order and decode.
  const uavw::SentFrames& f = uavw::steady_frames();
  ASSERT_EQ(f.count, 3U);
  const hal::native::Codec codec;
  hal::native::MsgId ids[3]{};
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(codec.identify(f.frames[i], ids[i]), hal::native::DecodeStatus::kOk);
  }
  EXPECT_EQ(ids[0], hal::native::MsgId::kPlnLimitsA);
  EXPECT_EQ(ids[1], hal::native::MsgId::kPlnLimitsB);
  EXPECT_EQ(ids[2], hal::native::MsgId::kPlnHeartbeat);
  hal::native::PlnLimitsA la;
  hal::native::DecodeInfo info;
  ASSERT_EQ(codec.decode(f.frames[0], la, info), hal::native::DecodeStatus::kOk);
  EXPECT_TRUE(la.limits_valid);
  EXPECT_FALSE(la.degraded);
  EXPECT_EQ(la.limits_source, hal::native::LimitsSource::kLive);
}

TEST_F(WorkCounters, TelemetryFrameIsPinned) {
  ASSERT_EQ(uavw_app_prepare(), 0);
  uavw_telemetry_frame();
  const uavw::TelemetryFrameRecord& t = uavw::telemetry_frame();
  EXPECT_EQ(t.status, engine_monitor::FrameStatus::kAccepted);
  EXPECT_EQ(t.accepted_after - t.accepted_before, 1U);
  EXPECT_EQ(t.work_after - t.work_before, kFrameTelemetryWork);
  EXPECT_EQ(uavw::telemetry_monitor().counters(engine_monitor::TelemetryMessage::kNativeEngFast).lost, 0U);
}

// The application run is a function of the code: twice, the same counters
// and the same bytes on the bus.
TEST_F(WorkCounters, ApplicationRunIsRepeatable) {
  run_app_workloads();
  const uavw::StepRecord first_plan = uavw::plan_step();
  const uavw::StepRecord first_steady = uavw::steady_step();
  const uavw::SentFrames first_frames = uavw::steady_frames();
  const firmware::ActiveRoute first_route = uavw::app().active_route();
  run_app_workloads();
  EXPECT_EQ(uavw::plan_step().telemetry_work_after, first_plan.telemetry_work_after);
  EXPECT_EQ(uavw::steady_step().after.rx_frames, first_steady.after.rx_frames);
  EXPECT_EQ(uavw::steady_step().after.plan_ops, first_steady.after.plan_ops);
  const uavw::SentFrames& f = uavw::steady_frames();
  ASSERT_EQ(f.count, first_frames.count);
  for (std::size_t i = 0; i < f.count; ++i) {
    EXPECT_EQ(f.frames[i].id, first_frames.frames[i].id);
    EXPECT_EQ(f.frames[i].len, first_frames.frames[i].len);
    for (std::size_t k = 0; k < f.frames[i].len; ++k) {
      EXPECT_EQ(f.frames[i].data[k], first_frames.frames[i].data[k]) << "frame " << i << " byte " << k;
    }
  }
  const firmware::ActiveRoute& r = uavw::app().active_route();
  ASSERT_EQ(r.route.count, first_route.route.count);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(r.cost_m), std::bit_cast<std::uint64_t>(first_route.cost_m));
}

// The adversarial workloads (worst_case.cpp): what each measured call did,
// from the configuration and the independent route checker.
TEST_F(WorkCounters, AdversarialStepsAreWhatTheyClaim) {
  const firmware::AppConfig& cfg = uavw::crowded_config();
  ASSERT_EQ(cfg.world.peaks().size(), planner::DefaultWorld::kMaxPeaks);
  ASSERT_EQ(cfg.world.no_fly().size(), planner::DefaultWorld::kMaxNoFly);
  ASSERT_EQ(uavw_crowded_prepare(), 0);
  uavw_firmware_step_plan_crowded();
  ASSERT_EQ(uavw_crowded_stage_finish(), 0);
  const uavw::StepRecord& p = uavw::crowded_plan_step();
  EXPECT_TRUE(p.planning_before && p.planning_after);
  EXPECT_EQ(p.after.plan_steps - p.before.plan_steps, 1U);
  EXPECT_EQ(p.after.check_evals, p.before.check_evals);  // no check yet
  uavw_firmware_step_finish_crowded();
  uavw_app_finish();
  const uavw::StepRecord& f = uavw::crowded_finish_step();
  EXPECT_TRUE(f.planning_before);
  EXPECT_FALSE(f.planning_after);
  EXPECT_EQ(f.after.plan_steps - f.before.plan_steps, 1U);
  EXPECT_EQ(f.after.routes_activated - f.before.routes_activated, 1U);
  EXPECT_EQ(f.after.check_steps - f.before.check_steps, 1U);  // the whole check in this step
  const std::uint64_t evals = f.after.check_evals - f.before.check_evals;
  EXPECT_LE(evals, cfg.check_evals_per_step + 5U);
  // About one evaluation per 10 m of route plus 5 per segment.
  const firmware::ActiveRoute& r = uavw::app().active_route();
  ASSERT_TRUE(r.valid);
  EXPECT_GE(evals, static_cast<std::uint64_t>(r.cost_m / planner::kCheckStepM));
  planner::RouteCheck<firmware::kMaxRouteWaypoints> out;
  planner::CheckOptions opt;
  opt.has_start_heading = r.has_start_heading;
  opt.start_heading_rad = r.start_heading_rad;
  EXPECT_TRUE(planner::check_route(cfg.world, r.route, r.planned_limits, opt, out)) << std::hex << out.violations;

  ASSERT_EQ(uavw_check_step_prepare(), 0);
  uavw_check_step_worst();
  ASSERT_EQ(uavw_check_step_finish(), 0);
  const uavw::CheckStepRecord& k = uavw::check_step();
  EXPECT_EQ(k.waypoints, firmware::kMaxRouteWaypoints);
  EXPECT_EQ(k.budget, firmware::AppConfig{}.check_evals_per_step);
  EXPECT_FALSE(k.done_after);
  EXPECT_GE(k.work_after - k.work_before, k.budget);
  EXPECT_LE(k.work_after - k.work_before, k.budget + 5U);
  // 63 legs of 38 km: ~3800 samples each, so the check takes > 100 steps.
  EXPECT_GT(k.total_work, 100U * k.budget);
  EXPECT_NE(k.violations & planner::kViolationNoFly, 0U);  // the legs cross the zones below their tops
  EXPECT_EQ(k.violations & (planner::kViolationClearance | planner::kViolationClearanceUnproven), 0U);
}

TEST_F(WorkCounters, AllocationProbeSeesAVector) {
  alloc_probe::Scope scope;
  {
    std::vector<int> v(16, 1);
    EXPECT_EQ(v.size(), 16U);
  }
  EXPECT_GE(scope.counts().news, 1U);
}

}  // namespace
