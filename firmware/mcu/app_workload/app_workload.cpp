// Application workloads (app_workload.hpp): firmware::App on the scripted
// bus, and TelemetryMonitor::on_frame. All state in function-local statics,
// constructed at uavw_app_prepare (first use), not by static constructors.
#include "app_workload.hpp"

#include <array>

#include "app_run.hpp"
#include "hal/clock.hpp"
#include "workload.hpp"

namespace uavw::detail {

AppRun& run() noexcept {
  static AppRun r;
  return r;
}

namespace {
void snapshot(const AppRun& r, uavw::StepRecord& s, bool after) noexcept {
  const engine_monitor::TelemetryFaultSummary f = r.app.telemetry().fault_summary();
  if (!after) {
    s.now_ns = r.clock.now_ns();
    s.before = r.app.counters();
    s.telemetry_work_before = r.app.telemetry().work_units();
    s.telemetry_accepted_before = f.accepted;
    s.planning_before = r.app.planning();
    return;
  }
  s.after = r.app.counters();
  s.telemetry_work_after = r.app.telemetry().work_units();
  s.telemetry_accepted_after = f.accepted;
  s.planning_after = r.app.planning();
  s.route_valid_after = r.app.active_route().valid;
  s.route_acked_after = r.app.route_acknowledged();
  s.done = true;
}
}  // namespace

// Queue the frames of the cycle at clock.now_ns() (nav from kNavStartNs on).
void stage(AppRun& r, uavw::StepRecord* record) noexcept {
  r.peer.send_nav = r.clock.now_ns() >= uavw::kNavStartNs;
  r.peer.publish();
  r.staged = true;
  r.recording = record;
  r.tx_before = r.port.tx_count();
  r.rx_before = r.port.counters().rx_frames;
  if (record != nullptr) {
    snapshot(r, *record, false);
  }
}

// After the staged cycle's step: record, let the peer read, advance the clock.
void finish(AppRun& r) noexcept {
  if (r.recording != nullptr) {
    uavw::StepRecord& s = *r.recording;
    snapshot(r, s, true);
    s.frames_drained = r.port.counters().rx_frames - r.rx_before;
    s.frames_sent = r.port.tx_count() - r.tx_before;
    if (r.recording == &r.steady) {
      r.steady_frames.count = 0;
      for (std::size_t i = r.tx_before; i < r.port.tx_count() && r.steady_frames.count < uavw::kMaxStepFrames; ++i) {
        r.steady_frames.frames[r.steady_frames.count++] = r.port.tx(i);
      }
    }
  }
  r.peer.receive(r.clock.now_ns());
  r.clock.advance_ns(uavw::kCycleNs);
  r.staged = false;
  r.recording = nullptr;
}

// Unmeasured full cycles until clock == until_ns (a whole number of cycles ahead).
bool run_until(AppRun& r, std::uint64_t until_ns) noexcept {
  if (r.clock.now_ns() > until_ns || (until_ns - r.clock.now_ns()) % uavw::kCycleNs != 0U) {
    return false;
  }
  // Bounded: at most the cycles between now and until_ns.
  const std::uint64_t cycles = (until_ns - r.clock.now_ns()) / uavw::kCycleNs;
  for (std::uint64_t i = 0; i < cycles; ++i) {
    stage(r, nullptr);
    (void)r.app.step(r.clock.now_ns());
    finish(r);
  }
  return true;
}

}  // namespace uavw::detail

namespace {

using uavw::detail::AppRun;
using uavw::detail::run;
using uavw::detail::stage;
using uavw::detail::finish;
using uavw::detail::run_until;

struct TelemetryRun {
  engine_monitor::TelemetryMonitor monitor;
  uavw::TelemetryFrameRecord record{};
};

TelemetryRun& telemetry_run() noexcept {
  static TelemetryRun t;
  return t;
}

int prepare_telemetry() noexcept {
  TelemetryRun& t = telemetry_run();
  t.record = uavw::TelemetryFrameRecord{};
  if (t.monitor.init(uavw::app_config().telemetry) != engine_monitor::ConfigStatus::kOk) {
    return 1;
  }
  const hal::native::Codec codec{};
  hal::CanFrame first;
  int rc = 0;
  // One frame before the measured one, so the measured frame takes the
  // steady path (counter in sequence), not the first-frame path.
  if (codec.encode(uavw::eng_fast_input(), 0U, first) != hal::native::EncodeStatus::kOk ||
      codec.encode(uavw::eng_fast_input(), 1U, t.record.frame) != hal::native::EncodeStatus::kOk) {
    rc = 1;
  }
  if (t.monitor.on_frame(0U, first, uavw::kTelemetryFrameNs - 50'000'000ULL) != engine_monitor::FrameStatus::kAccepted) {
    rc = 1;
  }
  t.record.work_before = t.monitor.work_units();
  t.record.accepted_before = t.monitor.counters(engine_monitor::TelemetryMessage::kNativeEngFast).accepted;
  return rc;
}

}  // namespace

namespace uavw {

const firmware::AppConfig& app_config() noexcept {
  static const firmware::AppConfig cfg = [] {
    firmware::AppConfig c;
    c.profile = uav1_profile();
    c.telemetry = engine_monitor::TelemetryConfig{};  // one port, native decoder, block 0x300
    c.world = seed_world();
    c.planner = seed_config();
    c.tx_port = 0;
    c.has_default_goal = true;
    c.default_goal_m = seed_query().goal_m;
    return c;
  }();
  return cfg;
}

const StepRecord& plan_step() noexcept { return run().plan; }
const StepRecord& steady_step() noexcept { return run().steady; }
const SentFrames& steady_frames() noexcept { return run().steady_frames; }
const firmware::App& app() noexcept { return run().app; }
const ScriptedPeer& peer() noexcept { return run().peer; }

const TelemetryFrameRecord& telemetry_frame() noexcept {
  TelemetryRun& t = telemetry_run();
  t.record.work_after = t.monitor.work_units();
  t.record.accepted_after = t.monitor.counters(engine_monitor::TelemetryMessage::kNativeEngFast).accepted;
  return t.record;
}
const engine_monitor::TelemetryMonitor& telemetry_monitor() noexcept { return telemetry_run().monitor; }

}  // namespace uavw

extern "C" int uavw_app_prepare(void) {
  AppRun& r = run();
  r.port.reset();
  r.peer.reset();
  r.clock.set_ns(uavw::kAppStartNs);
  r.plan = uavw::StepRecord{};
  r.steady = uavw::StepRecord{};
  r.steady_frames = uavw::SentFrames{};
  r.staged = false;
  r.recording = nullptr;
  int rc = prepare_telemetry();
  std::array<hal::CanPort*, 1> ports{&r.port};
  if (r.app.init(uavw::app_config(), ports, &r.log) != firmware::InitStatus::kOk) {
    return 1;
  }
  if (!run_until(r, uavw::kPlanStepNs)) {
    return 1;
  }
  stage(r, &r.plan);
  // As scripted: the first plan is in progress (started at kNavStartNs).
  if (!r.app.planning()) {
    rc = 1;
  }
  return rc;
}

extern "C" __attribute__((noinline)) void uavw_firmware_step_plan(void) {
  AppRun& r = run();
  r.plan.result = r.app.step(r.clock.now_ns());
}

extern "C" int uavw_app_stage_steady(void) {
  AppRun& r = run();
  if (r.staged) {
    finish(r);
  }
  if (!run_until(r, uavw::kSteadyStepNs)) {
    return 1;
  }
  stage(r, &r.steady);
  return r.app.planning() || !r.app.active_route().valid ? 1 : 0;
}

extern "C" __attribute__((noinline)) void uavw_firmware_step(void) {
  AppRun& r = run();
  r.steady.result = r.app.step(r.clock.now_ns());
}

extern "C" void uavw_app_finish(void) {
  AppRun& r = run();
  if (r.staged) {
    finish(r);
  }
}

extern "C" __attribute__((noinline)) void uavw_telemetry_frame(void) {
  TelemetryRun& t = telemetry_run();
  t.record.status = t.monitor.on_frame(0U, t.record.frame, uavw::kTelemetryFrameNs);
}
