#pragma once
// Measured workloads of the onboard application (firmware::App) and of the
// telemetry receive path, shared like workload/workload.hpp by the
// Cortex-M7 application image (QEMU, insn_window plugin) and the host
// callgrind probe (tests/timing): both measure exactly these functions.
//
// The application runs the seed scenario (workload.hpp: UAV1 profile, seed
// world and planner configuration, goal) on a ScriptedPort against a
// ScriptedPeer (scripted_bus.hpp) in 50 ms cycles of a hal::ManualClock:
//   publish (peer) -> App::step(now) -> receive (peer, ACKs routes) -> now += 50 ms
// Every cycle the peer sends a full set of input frames, one of each of the
// 11 native input messages; the navigation messages start at kNavStartNs,
// so the first plan (start of flight) begins in that cycle. Nothing here
// reads a clock or a file: the run is a function of the code only.
//
// Call order (the uavw_* entries are extern "C", never inlined, and contain
// nothing but the measured call; staging and bookkeeping are outside them):
//   uavw_app_prepare()          init, run up to the plan cycle, stage it
//   uavw_firmware_step_plan()   (measured) the step at kPlanStepNs: drains 11
//                               frames, limits, publication and one planner
//                               slice of plan_ops_per_step operations of the
//                               first plan (neither its first nor its last)
//   uavw_app_stage_steady()     finish that cycle, run on to kSteadyStepNs
//                               (the route is in force and acknowledged), stage it
//   uavw_firmware_step()        (measured) the steady-state step at
//                               kSteadyStepNs: drains 11 frames, telemetry
//                               update, compute_limits, epoch, decision (no
//                               plan), LIMITS_A + LIMITS_B + HEARTBEAT
//   uavw_app_finish()           finish that cycle
//   uavw_telemetry_frame()      (measured, independent of the above)
//                               TelemetryMonitor::on_frame of one ENG_FAST
//                               frame in sequence: identify, decode, DLC, CRC,
//                               counter, ranges, offers to the state
// tests/timing/work_counters_test pins what each measured call did.
#include <cstdint>

#include "engine_monitor/telemetry_monitor.hpp"
#include "firmware/app.hpp"
#include "scripted_bus.hpp"

namespace uavw {

inline constexpr std::uint64_t kCycleNs = 50'000'000ULL;     // 20 Hz, uav-planner's default rate
inline constexpr std::uint64_t kAppStartNs = 10'000'000'000ULL;  // first step
inline constexpr std::uint64_t kNavStartNs = kAppStartNs + 1'950'000'000ULL;
inline constexpr std::uint64_t kPlanStepNs = kAppStartNs + 2'000'000'000ULL;  // 2nd cycle of the first plan
inline constexpr std::uint64_t kSteadyStepNs = kAppStartNs + 5'000'000'000ULL;
inline constexpr std::uint64_t kTelemetryFrameNs = 1'000'000'000ULL;

}  // namespace uavw

#include "glide/glide_planner.hpp"

// The glide plan (issue 11): uavw_glide_prepare() sets up the seed world with
// its landing sites, the UAV1 glide model and an engine failure on the climb;
// uavw_glide_plan() (measured) is one glide::plan_glide. glide_workload.cpp.
extern "C" {
int uavw_glide_prepare(void);
void uavw_glide_plan(void);
}
#include "firmware/escape_hold.hpp"

// The escape-hold search: uavw_hold_prepare() builds the hold's terrain grid
// of the seed world; uavw_hold_search() (measured) is one firmware::find_hold
// that refuses all 17 candidates. hold_workload.cpp.
extern "C" {
int uavw_hold_prepare(void);
void uavw_hold_search(void);
}
namespace uavw {
[[nodiscard]] const firmware::HoldSearch& hold_search_result() noexcept;
}  // namespace uavw

namespace uavw {
[[nodiscard]] const glide::GlidePlan& glide_plan_result() noexcept;
// Adds scenarios/paper-uav1.toml's three landing sites; false when the world refuses one.
[[nodiscard]] bool add_seed_sites(glide::World& w) noexcept;
}  // namespace uavw


extern "C" {
// Sets up the application workloads and the telemetry frame; 0 when every
// input is valid and the run reached the plan cycle as scripted.
int uavw_app_prepare(void);
void uavw_firmware_step_plan(void);
// 0 when the run reached the steady cycle as scripted.
int uavw_app_stage_steady(void);
void uavw_firmware_step(void);
void uavw_app_finish(void);
void uavw_telemetry_frame(void);
}

namespace uavw {

// The application's configuration: the built-in inputs of workload.hpp
// combined as firmware::setup::make_app_config combines profiles/uav1.toml
// and scenarios/paper-uav1.toml (tests/timing/seed_inputs_test checks that).
[[nodiscard]] const firmware::AppConfig& app_config() noexcept;

// What one measured step() did: snapshots taken right before and right after
// it (outside the measured call).
struct StepRecord {
  bool done = false;
  std::uint64_t now_ns = 0;
  firmware::AppCounters before{};
  firmware::AppCounters after{};
  std::uint64_t telemetry_work_before = 0;  // App::telemetry().work_units()
  std::uint64_t telemetry_work_after = 0;
  std::uint64_t telemetry_accepted_before = 0;  // TelemetryFaultSummary::accepted
  std::uint64_t telemetry_accepted_after = 0;
  std::uint64_t frames_drained = 0;  // frames the step read from the port
  std::uint64_t frames_sent = 0;     // frames the step handed to the port
  bool planning_before = false;
  bool planning_after = false;
  bool route_valid_after = false;
  bool route_acked_after = false;
  firmware::StepResult result = firmware::StepResult::kNotConfigured;
};
[[nodiscard]] const StepRecord& plan_step() noexcept;
[[nodiscard]] const StepRecord& steady_step() noexcept;

// The frames the application sent in the steady step (LIMITS_A, LIMITS_B,
// HEARTBEAT), in order.
inline constexpr std::size_t kMaxStepFrames = 8;
struct SentFrames {
  std::size_t count = 0;
  std::array<hal::CanFrame, kMaxStepFrames> frames{};
};
[[nodiscard]] const SentFrames& steady_frames() noexcept;

[[nodiscard]] const firmware::App& app() noexcept;
[[nodiscard]] const ScriptedPeer& peer() noexcept;

// The telemetry frame workload.
struct TelemetryFrameRecord {
  hal::CanFrame frame{};  // ENG_FAST, counter 1 (after one with counter 0)
  engine_monitor::FrameStatus status = engine_monitor::FrameStatus::kNotConfigured;
  std::uint64_t work_before = 0;  // TelemetryMonitor::work_units()
  std::uint64_t work_after = 0;
  std::uint64_t accepted_before = 0;  // ENG_FAST MessageCounters::accepted
  std::uint64_t accepted_after = 0;
};
// Valid after uavw_telemetry_frame() (reads the monitor's counters).
[[nodiscard]] const TelemetryFrameRecord& telemetry_frame() noexcept;
[[nodiscard]] const engine_monitor::TelemetryMonitor& telemetry_monitor() noexcept;

}  // namespace uavw

// ---- adversarial workloads (worst_case.cpp) ---------------------------------
// The crowded world fills the default world's capacity: the seed's box and
// two peaks plus six smaller peaks and eight no-fly zones (every terrain
// evaluation costs 8 exponentials, every segment 8 no-fly chords), the
// seed's start and goal. The same App, port and peer as the seed run,
// initialised again (static memory is not doubled).
//   uavw_crowded_prepare()               init in the crowded world, run to the
//                                        2nd cycle of the first plan, stage it
//   uavw_firmware_step_plan_crowded()    (measured) a step with a full planner slice
//   uavw_crowded_stage_finish()          run on to the step that finishes the plan
//   uavw_firmware_step_finish_crowded()  (measured) that step: the last planner
//                                        slice, the whole check of the route,
//                                        activation, the transfer's first frames
//   uavw_check_step_prepare()            the adversarial route check staged
//   uavw_check_step_worst()              (measured) one RouteCheckSession::step of
//                                        the firmware's default budget on a 64-waypoint
//                                        route of 38 km legs grazing 8 peaks in a
//                                        40 x 40 km box with 8 no-fly zones
// A step of the application costs at most the steady step + one planner
// slice + one check slice (docs/timing.md: firmware_step_plan_crowded +
// check_step_worst bounds it).
extern "C" {
int uavw_crowded_prepare(void);
void uavw_firmware_step_plan_crowded(void);
int uavw_crowded_stage_finish(void);
void uavw_firmware_step_finish_crowded(void);
int uavw_check_step_prepare(void);
// The same, staged at step `step_index` of the check (to find the costliest).
int uavw_check_step_prepare_at(std::uint64_t step_index);
void uavw_check_step_worst(void);
// Records the measured step's work and runs the check to its end.
int uavw_check_step_finish(void);
}

namespace uavw {

[[nodiscard]] const firmware::AppConfig& crowded_config() noexcept;
[[nodiscard]] const StepRecord& crowded_plan_step() noexcept;
[[nodiscard]] const StepRecord& crowded_finish_step() noexcept;

struct CheckStepRecord {
  std::size_t waypoints = 0;
  std::uint64_t step_index = 0;   // the measured step's index in the check (0 = first)
  std::uint64_t budget = 0;       // evaluations allowed (AppConfig::check_evals_per_step default)
  std::uint64_t work_before = 0;  // RouteCheckSession::work() before and after the measured step
  std::uint64_t work_after = 0;
  bool done_after = false;
  bool verdict_ok = false;        // the whole check's verdict (finished after the measurement)
  std::uint32_t violations = 0;
  std::uint64_t total_work = 0;
};
[[nodiscard]] const CheckStepRecord& check_step() noexcept;

}  // namespace uavw

// The step that confirms an engine failure (engine_out_step.cpp): the seed
// application with the seed's landing sites flies its route; the engine
// fails (ENG_FAST FAULT at 0 rpm, no power available); the step in which the
// 500 ms debounce confirms it also plans the glide and activates the
// emergency route: the "glide route ready within one cycle".
//   uavw_engine_out_prepare()        init, run to the route in force, fail the
//                                    engine, run to the confirming step, stage it
//   uavw_firmware_step_engine_out()  (measured) that step
//   uavw_engine_out_finish()         finish that cycle
extern "C" {
int uavw_engine_out_prepare(void);
void uavw_firmware_step_engine_out(void);
void uavw_engine_out_finish(void);
}
namespace uavw {
[[nodiscard]] const firmware::AppConfig& engine_out_config() noexcept;
[[nodiscard]] const StepRecord& engine_out_step() noexcept;
}  // namespace uavw
