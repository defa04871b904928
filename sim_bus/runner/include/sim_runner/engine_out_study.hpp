#pragma once
// The engine-out study (issue 11; uav-sim --engine-out-study, docs/engine-out.md):
// the seed mission flown with the onboard application in lockstep, the
// engine failing at `times` instants along it, on an ISA and an ISA+20 K day,
// in calm air and in 10 m/s of wind from the north, east, south and west;
// each case flown until its glide ends (the gate crossed or the ground).
// Host code.
//
// Every case records what the onboard application planned at the detection
// (its inputs, the footprint, the route, the margin) and what the simulator
// flew (gate reached, errors, the minimum clearance before the gate), so an
// offline check written independently (tests/glide/offline_check.py) can say
// where a site was reachable with margin and compare its own footprint.
#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "perf_model/profile.hpp"
#include "glide/glide_planner.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace sim_runner {

struct EngineOutStudyOptions {
  std::size_t times = 52;          // failure instants, every (mission time / (times + 1)) s
  double first_s = 4.0;            // the first failure
  double last_s = 0.0;             // the last one (0: 95 % of the mission's duration without a failure)
  std::vector<double> isa_offsets_k{0.0, 20.0};
  double wind_mps = 10.0;
  bool calm = true;                // the calm case
  std::vector<double> wind_from_deg{0.0, 90.0, 180.0, 270.0};  // where the wind comes from
  double max_glide_s = 900.0;
};

struct EngineOutCase {
  std::string aircraft;
  double isa_offset_k = 0.0;
  double wind_from_deg = 0.0;   // NaN: calm
  double wind_east_mps = 0.0;   // the air mass's velocity
  double wind_north_mps = 0.0;
  double fail_at_s = 0.0;
  double detected_at_s = 0.0;
  std::string status;           // the onboard glide status at the detection and at the end
  std::string final_status;
  std::string site;
  double margin_m = 0.0;        // the chosen site's margin at the detection (NaN: none)
  bool reached_gate = false;
  bool gate_crossed = false;
  double gate_lateral_error_m = 0.0;
  double gate_height_error_m = 0.0;
  double min_clearance_m = 0.0;
  bool ground_contact = false;
  double glide_s = 0.0;
  std::uint64_t glide_routes = 0;
  std::uint32_t detection_terrain_evals = 0;
  // The detection plan's inputs and footprint.
  std::array<double, 3> position_m{};
  double track_rad = 0.0;
  double model_horizontal_speed_mps = 0.0;
  double model_sink_rate_mps = 0.0;
  double model_turn_radius_m = 0.0;
  double model_first_turn_radius_m = 0.0;  // the turn from the track (0: turn_radius_m)
  double model_height_per_rad_m = 0.0;
  double plan_wind_east_mps = 0.0;
  double plan_wind_north_mps = 0.0;
  std::array<double, glide::kFootprintDirections> reach_m{};
};

struct EngineOutStudy {
  std::string scenario_path;
  std::string profile_path;
  double mission_s = 0.0;  // the mission's duration without a failure
  glide::GlideConfig glide{};  // the onboard glide planner's configuration (for the offline check)
  double clearance_m = 0.0;    // the world's required clearance
  std::vector<EngineOutCase> cases;
};

// Runs every case of one aircraft. Throws std::invalid_argument for bad options.
[[nodiscard]] EngineOutStudy run_engine_out_study(const perf_model::Profile& profile,
                                                  const uavcfg::Scenario& scenario, const std::string& aircraft,
                                                  const EngineOutStudyOptions& options = {});

void write_engine_out_study_json(const EngineOutStudy& s, std::ostream& os);
void write_engine_out_study_markdown(const EngineOutStudy& s, std::ostream& os);

}  // namespace sim_runner
