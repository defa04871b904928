#pragma once
// Internals of the application workloads shared by app_workload.cpp and
// worst_case.cpp: the one application run (App, scripted port and peer,
// clock) and the cycle helpers. Not part of the measured interface.
#include <cstddef>
#include <cstdint>

#include "app_workload.hpp"
#include "hal/clock.hpp"

namespace uavw::detail {

// Counts what the application logs (records are built but go nowhere: a
// flight image has no console). Info and above, as uav-planner's default.
class CountingSink final : public firmware::LogSink {
 public:
  [[nodiscard]] bool enabled(firmware::LogLevel level) const noexcept override {
    return static_cast<std::uint8_t>(level) <= static_cast<std::uint8_t>(firmware::LogLevel::kInfo);
  }
  void write(const firmware::LogRecord&) noexcept override { ++records_; }
  [[nodiscard]] std::uint64_t records() const noexcept { return records_; }

 private:
  std::uint64_t records_ = 0;
};

struct AppRun {
  firmware::App app;
  uavw::ScriptedPort port;
  uavw::ScriptedPeer peer{port};
  hal::ManualClock clock{uavw::kAppStartNs};
  CountingSink log;
  bool staged = false;          // the current cycle's frames are queued, its step not yet run
  uavw::StepRecord* recording = nullptr;  // the staged step is a measured one
  std::size_t tx_before = 0;
  std::uint64_t rx_before = 0;
  uavw::StepRecord plan{};
  uavw::StepRecord steady{};
  uavw::SentFrames steady_frames{};
};

// The one application run (function-local static: constructed at first use).
[[nodiscard]] AppRun& run() noexcept;
// Queue the frames of the cycle at clock.now_ns() (nav from kNavStartNs on);
// `record` (may be null) gets the snapshot before the step.
void stage(AppRun& r, uavw::StepRecord* record) noexcept;
// After the staged cycle's step: record, let the peer read, advance the clock.
void finish(AppRun& r) noexcept;
// Unmeasured full cycles until clock == until_ns (a whole number of cycles ahead).
[[nodiscard]] bool run_until(AppRun& r, std::uint64_t until_ns) noexcept;

}  // namespace uavw::detail
