#pragma once
// uav-sim internals shared by its source files (host code).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "sim_runner/mission.hpp"
#include "sim_runner/recorder.hpp"
#include "sim_runner/report.hpp"
#include "uavcli/outputs.hpp"

namespace uav_sim {

enum class Mode : std::uint8_t { kLockstep, kCan, kReplay, kFlyability, kEngineOutStudy };

struct Options {
  bool help = false;
  Mode mode = Mode::kLockstep;
  std::string iface;        // --can
  std::string replay_log;   // --replay
  std::string scenario;
  std::string profile;
  std::string faults;
  std::optional<std::string> log;
  std::optional<std::string> app_log;  // --lockstep: the App's log
  double duration_s = 1200.0;
  std::optional<std::string> json;  // "-" = stdout
  std::optional<std::string> svg;
  std::optional<std::string> png;
  std::optional<std::string> markdown;  // --flyability
  std::optional<std::uint64_t> seed;
  double rate_hz = 20.0;
  double time_scale = 1.0;
  double after_goal_s = 2.0;
  double replay_tolerance_m = 0.0;
  double replay_start_tolerance_m = -1.0;  // < 0: = replay_tolerance_m
  std::optional<int> fifo_prio;  // --can: SCHED_FIFO priority
  bool quiet = false;
  std::size_t study_times = 52;  // --engine-out-study
  std::string study_aircraft;    // its label (default: the profile's file stem)
};

// --can IFACE: the simulator on a real SocketCAN interface (uav-planner runs
// as its own process). Returns the exit status; writes the outputs through
// `files` (declared and checked by main before the run).
int run_can(const Options& o, const sim_runner::Mission& mission, uavcli::OutputFiles& files);

// Writes --json / --svg / --png and the text summary. Returns 0 when
// written, 2 when a file could not be written (message printed).
int write_outputs(const Options& o, const sim_runner::MissionReport& r, const sim_runner::Mission& m,
                  const sim_runner::FlightRecorder& rec, uavcli::OutputFiles& files);

}  // namespace uav_sim
