#pragma once
// The measured workloads of the flight core, shared by the Cortex-M7 harness
// (instruction counts under QEMU, insn_window plugin) and the host callgrind
// budget probe (tests/timing): both measure exactly these functions.
//
// Each uavw_* entry is extern "C" and never inlined, so callgrind can select
// it by name (--toggle-collect=<entry>) and its cost includes everything it
// calls. State lives in static storage (no heap). uavw_prepare() sets up
// every input outside any measured region; results are read back with the
// accessors below after the call.
//
// The inputs are the seed scenario (docs/seed-scenario.md; scenarios/paper-uav1.toml):
// world, start/goal and the fixed Table 2 limits of UAV1, planner config
// N = 300 samples, seed 1; and the UAV1 profile (profiles/uav1.toml) at its
// design point (1000 m ISA, take-off mass). Built in, because an MCU image
// reads no files; tests/timing/seed_inputs_test checks them against the files.
//
// Extension point: a new workload gets an entry here, a line in the harness
// (harness/harness.cpp), a case in the callgrind probe
// (tests/timing/timing_probe.cpp) and budgets in tests/timing/budgets.txt.
// The application's workloads (firmware::App::step, the telemetry receive
// path) are in app_workload/app_workload.hpp, measured in their own image.
#include <cstdint>

#include "perf_model/performance_model.hpp"
#include "hal/can_frame.hpp"
#include "hal/protocol/native.hpp"
#include "planner/config.hpp"

extern "C" {
// Set up every workload's inputs. Returns 0 when all inputs are valid.
int uavw_prepare(void);
// perf_model::compute_limits for the UAV1 profile at its design point.
void uavw_compute_limits(void);
// Native protocol: encode PLN_LIMITS_A from the computed limits (after
// uavw_compute_limits), and decode one ENG_FAST frame.
void uavw_encode_frame(void);
void uavw_decode_frame(void);
// Planner: one full plan of the seed scenario from a cold start (reset, then
// roadmap build, search, refinement) with the fixed Table 2 limits.
void uavw_plan_full(void);
// Replan after a limits change: after uavw_plan_full, plan again with the
// limits of a degraded engine (replan_limits()); reuses roadmap and cache.
void uavw_replan_limits(void);
// The family's most expensive plan (family_worst_*(): f110, seed 1), from a
// cold start: the worst case the timing budgets bound.
void uavw_plan_family_worst(void);
}

namespace uavw {

// ---- inputs ------------------------------------------------------------------
[[nodiscard]] const perf_model::Profile& uav1_profile() noexcept;
[[nodiscard]] const perf_model::FlightCondition& design_condition() noexcept;
// The ENG_FAST content encoded into the frame that uavw_decode_frame decodes.
[[nodiscard]] const hal::native::EngFast& eng_fast_input() noexcept;
// Seed scenario (docs/seed-scenario.md): box, peaks, clearance, start and goal.
[[nodiscard]] const planner::DefaultWorld& seed_world() noexcept;
[[nodiscard]] const planner::Query& seed_query() noexcept;
[[nodiscard]] const planner::PlannerConfig& seed_config() noexcept;
// Table 2, UAV1: theta_max 26.87 deg, beta_max 47.34 deg, l_min 1200 m, R 285 km.
[[nodiscard]] const planner::Limits& table2_limits() noexcept;
// The changed limits of the replan: compute_limits for UAV1 at 1000 m on an
// ISA + 20 K day with the engine delivering 60 % of its model power (l_min
// and R as in Table 2). Valid after uavw_prepare().
[[nodiscard]] const planner::Limits& replan_limits() noexcept;
[[nodiscard]] const perf_model::FlightLimits& degraded_engine_limits() noexcept;
// The family's most expensive run (scenarios/family/f110.toml, planner seed 1).
[[nodiscard]] const planner::DefaultWorld& family_worst_world() noexcept;
[[nodiscard]] const planner::Query& family_worst_query() noexcept;
[[nodiscard]] const planner::PlannerConfig& family_worst_config() noexcept;
[[nodiscard]] const planner::Limits& family_worst_limits() noexcept;

// ---- results -----------------------------------------------------------------
struct FrameResults {
  hal::native::EncodeStatus encode_status;
  hal::CanFrame limits_frame;         // PLN_LIMITS_A encoded from the limits
  hal::native::PlnLimitsA limits_in;  // what was encoded
  hal::native::DecodeStatus decode_status;
  hal::native::DecodeInfo decode_info;
  hal::CanFrame eng_fast_frame;       // the input of the decode
  hal::native::EngFast eng_fast;      // decoded
};

[[nodiscard]] const perf_model::FlightLimits& limits() noexcept;
[[nodiscard]] const FrameResults& frames() noexcept;
// Copies of the planner's results right after each plan.
[[nodiscard]] const planner::DefaultPlanner::ResultType& plan_result() noexcept;
[[nodiscard]] const planner::DefaultPlanner::ResultType& family_worst_result() noexcept;
[[nodiscard]] const planner::DefaultPlanner::ResultType& replan_result() noexcept;

}  // namespace uavw
