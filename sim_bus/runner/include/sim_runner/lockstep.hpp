#pragma once
// The lockstep runner (host code): the onboard application (firmware::App,
// exactly what uav-planner runs) and the simulator (sim_bus::Simulation) on
// one in-process VirtualBus, driven by one ManualClock, event to event, as
// fast as the CPU allows. Deterministic: the same mission and seed give the
// same frames in the same order, bit for bit (and so byte-identical logs).
//
// Wiring, as on the real bus:
//  - port "sim" (the simulator: engine ECU, air data, autopilot) and port
//    "planner" (the App's only port), both 1024-frame queues (a ~16 KiB
//    socket buffer);
//  - the planner's port gets the native block filter of the SocketCAN port
//    ({base, EFF|RTR|0x7C0}: 29-bit look-alikes and remote frames stay out)
//    and the same error-class mask;
//  - the fault schedule is given the planner's port, so bus_off drives its
//    controller into bus-off (and back) and tx_busy refuses its frames;
//  - taps: the route collector and (optionally) the candump -L writer.
//
// Time: mission time 0 = the first step. The App steps every 1/rate_hz
// (default 20 Hz, uav-planner's default); the Simulation whenever something
// is due (Simulation::next_wakeup_ns: physics every 20 ms, each frame at its
// slot). At equal times the simulator steps first, so a frame sent at t is
// read by an App step at t (as a socket read right after the frame arrived).
//
// Memory: the App (~170 KiB) is allocated once at construction; nothing in
// the loop allocates except the recorders (host side, outside the App).
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/app.hpp"
#include "firmware_linux/stderr_log.hpp"
#include "hal/clock.hpp"
#include "sim_bus/candump_log.hpp"
#include "sim_bus/simulation.hpp"
#include "sim_bus/virtual_bus.hpp"
#include "sim_runner/mission.hpp"
#include "sim_runner/recorder.hpp"

namespace sim_runner {

struct LockstepOptions {
  double rate_hz = 20.0;          // App control loop, 1..1000
  double duration_s = 1200.0;     // mission time limit
  bool stop_at_goal = true;       // end the run after_goal_s after the goal is reached
  double after_goal_s = 2.0;
  bool stop_at_impact = true;     // end the run at a terrain impact
  bool stop_at_glide_end = true;  // end the run when an engine-out glide ends (at the gate or on the ground)
  std::string log_path;           // candump -L log of the whole bus; empty: none
  std::string* log_capture = nullptr;  // or: the log text into this string (tests)
  // The onboard application's own log (what uav-planner prints to stderr),
  // one line per record: "[s.mmm] level event: text". Empty: none.
  std::string app_log_path;
  firmware::LogLevel app_log_level = firmware::LogLevel::kInfo;
  double sample_period_s = 1.0;   // track and limits samples
  std::uint64_t plan_ops_per_step = 0;  // 0: the scenario's/App default
};

// The native block filter the SocketCAN port installs (hal_linux:
// native_block_filter): 11-bit data frames base .. base + 0x3F only.
[[nodiscard]] sim_bus::RxFilter native_block_rx_filter(std::uint16_t base) noexcept;

enum class StopReason : std::uint8_t { kRunning, kGoalReached, kDuration, kTerrainImpact, kGlideEnded };
[[nodiscard]] const char* to_string(StopReason r) noexcept;

// The App's log records in a file, in uav-planner's line format without its
// "uav-planner: " prefix (firmware_linux's FdLogSink on the file).
class AppLogFile final : public firmware::LogSink {
 public:
  // Throws std::invalid_argument when the file cannot be opened.
  AppLogFile(const std::string& path, firmware::LogLevel level);
  ~AppLogFile();
  AppLogFile(const AppLogFile&) = delete;
  AppLogFile& operator=(const AppLogFile&) = delete;
  [[nodiscard]] bool enabled(firmware::LogLevel level) const noexcept override {
    return fd_ >= 0 && sink_.enabled(level);
  }
  void write(const firmware::LogRecord& record) noexcept override {
    if (fd_ >= 0) {
      sink_.write(record);
    }
  }
  [[nodiscard]] std::uint64_t lines() const noexcept { return sink_.lines(); }
  // Closes the file; false when a write or the close failed.
  bool close() noexcept;

 private:
  int fd_ = -1;
  firmware::linux_process::FdLogSink sink_;
};

class LockstepRunner {
 public:
  // Throws std::invalid_argument (bad options, a mission the App refuses:
  // the InitStatus is named) or sim_bus::LogError (log file).
  LockstepRunner(const Mission& mission, const LockstepOptions& options = {});
  ~LockstepRunner();
  LockstepRunner(const LockstepRunner&) = delete;
  LockstepRunner& operator=(const LockstepRunner&) = delete;

  // Runs until a stop condition; returns why it stopped.
  StopReason run();
  // Runs until mission time t_s (or a stop condition); false once stopped.
  bool run_until(double t_s);
  // One event: the simulator and/or the App at the next due time. False once stopped.
  bool step();

  [[nodiscard]] StopReason stop_reason() const noexcept { return stop_; }
  [[nodiscard]] double mission_time_s() const noexcept;
  [[nodiscard]] std::uint64_t now_ns() const noexcept { return clock_.now_ns(); }

  [[nodiscard]] const Mission& mission() const noexcept { return mission_; }
  [[nodiscard]] const sim_bus::Simulation& sim() const noexcept { return *sim_; }
  [[nodiscard]] const firmware::App& app() const noexcept { return *app_; }
  [[nodiscard]] const RouteCollector& routes() const noexcept { return collector_; }
  [[nodiscard]] const FlightRecorder& recorder() const noexcept { return recorder_; }
  [[nodiscard]] sim_bus::VirtualBus& bus() noexcept { return bus_; }
  [[nodiscard]] sim_bus::VirtualPort& planner_port() noexcept { return *planner_port_; }
  [[nodiscard]] sim_bus::VirtualPort& sim_port() noexcept { return *sim_port_; }
  [[nodiscard]] std::uint64_t app_steps() const noexcept { return app_steps_; }
  [[nodiscard]] std::uint64_t sim_steps() const noexcept { return sim_steps_; }
  [[nodiscard]] std::uint64_t log_lines() const noexcept { return log_.lines(); }
  // Flushes and closes the log (also done by the destructor).
  void close_log() noexcept { log_.close(); }
  // Closes the application log (no-op without one); false when writing it failed.
  [[nodiscard]] bool close_app_log() noexcept { return app_log_ == nullptr || app_log_->close(); }

 private:
  void check_stop() noexcept;

  Mission mission_;
  LockstepOptions opt_;
  hal::ManualClock clock_{0};
  sim_bus::VirtualBus bus_;
  sim_bus::VirtualPort* sim_port_ = nullptr;
  sim_bus::VirtualPort* planner_port_ = nullptr;
  sim_bus::CandumpLogWriter log_;
  RouteCollector collector_;
  FlightRecorder recorder_;
  std::unique_ptr<sim_bus::Simulation> sim_;
  std::unique_ptr<AppLogFile> app_log_;  // before app_: the App writes to it until destroyed
  std::unique_ptr<firmware::App> app_;
  std::uint64_t period_ns_ = 50'000'000;
  std::uint64_t next_app_ns_ = 0;
  std::uint64_t end_ns_ = 0;
  std::uint64_t goal_stop_ns_ = UINT64_MAX;
  std::uint64_t app_steps_ = 0;
  std::uint64_t sim_steps_ = 0;
  StopReason stop_ = StopReason::kRunning;
};

}  // namespace sim_runner
