// The step that confirms an engine failure and plans the glide
// (app_workload.hpp). The same App, port and peer as the seed run,
// initialised again (static memory is not doubled); no heap.
#include <array>
#include <cstdint>

#include "app_run.hpp"
#include "app_workload.hpp"
#include "workload.hpp"

namespace {

using uavw::detail::AppRun;

// The engine fails in the steady cycle (the mission route in force).
constexpr std::uint64_t kFailNs = uavw::kSteadyStepNs;
// The debounce (500 ms) in 50 ms cycles, with room: the dry run stops at the detection.
constexpr std::uint64_t kMaxCyclesToDetect = 40;

struct EngineOutRun {
  uavw::StepRecord step{};
  std::uint64_t detect_step_ns = 0;
};

EngineOutRun& eo_run() noexcept {
  static EngineOutRun e;
  return e;
}

int init_run(AppRun& r) noexcept {
  r.port.reset();
  r.peer.reset();
  r.peer.truth = uavw::PeerTruth{};
  r.clock.set_ns(uavw::kAppStartNs);
  r.staged = false;
  r.recording = nullptr;
  std::array<hal::CanPort*, 1> ports{&r.port};
  return r.app.init(uavw::engine_out_config(), ports, &r.log) == firmware::InitStatus::kOk ? 0 : 1;
}

// The engine as the ECU reports it after the failure: FAULT, stopped, no power.
void fail_engine(AppRun& r) noexcept {
  r.peer.truth.engine_state = hal::native::EngineState::kFault;
  r.peer.truth.engine_speed_rpm = 0.0;
  r.peer.truth.throttle_pct = 0.0;
  r.peer.truth.health = 0.0;
}

}  // namespace

namespace uavw {

const firmware::AppConfig& engine_out_config() noexcept {
  static const firmware::AppConfig cfg = [] {
    firmware::AppConfig c = app_config();
    (void)add_seed_sites(c.world);  // checked in uavw_engine_out_prepare
    return c;
  }();
  return cfg;
}

const StepRecord& engine_out_step() noexcept { return eo_run().step; }

}  // namespace uavw

extern "C" int uavw_engine_out_prepare(void) {
  AppRun& r = uavw::detail::run();
  EngineOutRun& e = eo_run();
  e = EngineOutRun{};
  if (uavw::engine_out_config().world.sites().size() != 3U) {
    return 1;
  }
  // A dry run finds the step that confirms the failure; the run is a
  // function of the code, so the measured run repeats it exactly.
  if (init_run(r) != 0 || !uavw::detail::run_until(r, kFailNs) || !r.app.active_route().valid) {
    return 1;
  }
  fail_engine(r);
  for (std::uint64_t i = 0; i < kMaxCyclesToDetect && e.detect_step_ns == 0U; ++i) {
    const std::uint64_t now = r.clock.now_ns();
    uavw::detail::stage(r, nullptr);
    (void)r.app.step(now);
    uavw::detail::finish(r);
    if (r.app.counters().engine_out_detections > 0U) {
      e.detect_step_ns = now;
    }
  }
  if (e.detect_step_ns == 0U) {
    return 1;
  }
  if (init_run(r) != 0 || !uavw::detail::run_until(r, kFailNs)) {
    return 1;
  }
  fail_engine(r);
  if (!uavw::detail::run_until(r, e.detect_step_ns)) {
    return 1;
  }
  uavw::detail::stage(r, &e.step);
  return r.app.counters().engine_out_detections == 0U ? 0 : 1;
}

extern "C" __attribute__((noinline)) void uavw_firmware_step_engine_out(void) {
  AppRun& r = uavw::detail::run();
  eo_run().step.result = r.app.step(r.clock.now_ns());
}

extern "C" void uavw_engine_out_finish(void) {
  AppRun& r = uavw::detail::run();
  if (r.staged) {
    uavw::detail::finish(r);
  }
}
