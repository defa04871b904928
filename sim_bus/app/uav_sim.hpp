#pragma once
// uav-sim internals shared by its source files (host code).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim_runner/mission.hpp"
#include "sim_runner/recorder.hpp"
#include "sim_runner/report.hpp"
#include "uavcli/outputs.hpp"

namespace uav_sim {

enum class Mode : std::uint8_t { kLockstep, kCan, kReplay, kFlyability, kEngineOutStudy, kCampaign };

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
  // --campaign
  std::vector<std::string> profiles;  // the aircraft (--profile A,B)
  std::size_t missions = 1000;
  std::size_t jobs = 1;
  std::optional<std::size_t> only_mission;  // --mission K: fly only mission K
  double campaign_duration_s = 900.0;
  double engine_failure_share = 0.15;
  bool climb_transition = true;  // --no-climb-transition clears it
  std::optional<double> climb_margin_deg;  // --climb-margin-deg
  std::optional<double> clearance_margin_m;  // --clearance-margin-m
  std::string command_line;  // as typed, for the report
};

// --can IFACE: the simulator on a real SocketCAN interface (uav-planner runs
// as its own process). Returns the exit status; writes the outputs through
// `files` (declared and checked by main before the run).
int run_can(const Options& o, const sim_runner::Mission& mission, uavcli::OutputFiles& files);

// --campaign: the Monte Carlo campaign (docs/campaign.md). Returns the exit
// status: 0 the campaign ran and the engine-aware policy had no clearance
// violation or ground contact in a mission where it flew a route; 1 it had;
// 2 bad input or an output that could not be written. Outputs go through
// `files` (declare_campaign_files declares and checks them first).
void declare_campaign_files(const Options& o, uavcli::OutputFiles& files);
int run_campaign_mode(const Options& o, uavcli::OutputFiles& files);

// `text` to `path` through `files`; false, with the reason on stderr, when it
// cannot be written (the caller exits 2).
bool write_text_file(uavcli::OutputFiles& files, const std::string& path, const std::string& text);

// Writes --json / --svg / --png and the text summary. Returns 0 when
// written, 2 when a file could not be written (message printed).
int write_outputs(const Options& o, const sim_runner::MissionReport& r, const sim_runner::Mission& m,
                  const sim_runner::FlightRecorder& rec, uavcli::OutputFiles& files);

}  // namespace uav_sim
