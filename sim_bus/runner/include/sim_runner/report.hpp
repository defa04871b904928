#pragma once
// The report of one mission run (host code): what uav-sim prints, writes as
// JSON and draws. Built from the simulator's Summary, the recorders and (in
// lockstep) the onboard application's counters. Only what the simulator saw
// on the bus is needed, so the same report comes out of a lockstep run and of
// a run against a separate uav-planner process on SocketCAN.
//
// Verdict: passed = goal reached, no terrain impact, and the minimum height
// above the terrain never below the scenario's required clearance (the
// planner's requirement; no tolerance is added for tracking error).
#include <array>
#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/app.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "render/flight_picture.hpp"
#include "sim_bus/simulation.hpp"
#include "sim_runner/mission.hpp"
#include "sim_runner/recorder.hpp"

namespace uavexport {
class JsonWriter;
}  // namespace uavexport

namespace sim_runner {

// One route the autopilot activated (the first one, then every replan).
struct RouteReport {
  double t_s = 0.0;            // mission time the autopilot accepted it
  std::uint8_t route_id = 0;
  std::string reason;          // DBC name of the header's ReplanReason
  std::uint8_t limits_epoch = 0;
  double cost_m = 0.0;         // PLN_ROUTE_HDR.RouteLength: the planner's cost
  double length_3d_m = 0.0;    // of the received polyline
  std::vector<hal::native::RouteWaypoint> points;  // as decoded from the bus
  double max_climb_deg = 0.0;  // steepest segment
  double max_turn_deg = 0.0;   // largest heading change at an interior waypoint
  // The limits the planner published for that epoch (the last LIMITS_A with
  // that epoch at or before the activation; NaN if none).
  double theta_max_deg = 0.0;
  double beta_max_deg = 0.0;
};

// The published limits and the truth's available power at one time: the
// recorder's LimitsPoint and what only the report gives.
struct LimitsSnapshot : LimitsPoint {
  double max_climb_rate_mps = 0.0;
  double range_m = 0.0;
  std::string source;  // LIVE | FALLBACK_TABLE | OVERRIDE
};

// A truth event (power loss, failure, overheat, OAT step, hot day) and the
// limits just before it and after the first new epoch that followed it.
struct EventLimits {
  std::string label;
  double t_s = 0.0;
  bool has_before = false;
  LimitsSnapshot before{};
  bool has_after = false;  // a new epoch followed within 60 s
  LimitsSnapshot after{};
  bool replanned = false;  // a route was activated after it (within 60 s)
  double replan_t_s = 0.0;
};

struct FaultReport {
  std::string label;
  std::string type;
  double start_s = 0.0;
  double end_s = 0.0;  // NaN: until the end / an event
  bool started = false;
  std::uint64_t frames_affected = 0;
  std::uint64_t frames_injected = 0;
  std::vector<std::string> expected;  // evidence names
  std::vector<std::string> evidence;
  double first_evidence_s = 0.0;      // NaN: none
  bool seen = false;
};

// The engine-out glide (an engine_failure fault): what uav-sim --json
// writes as "engine_out" and the summary and picture show.
struct EngineOutReport {
  double failed_at_s = 0.0;
  double detected_at_s = 0.0;     // NaN: never detected
  std::string site;               // the site whose gate the last glide route leads to ("" off-field)
  bool reached_gate = false;
  bool gate_crossed = false;
  double gate_lateral_error_m = 0.0;  // NaN: the gate was not crossed
  double gate_height_error_m = 0.0;
  double min_clearance_m = 0.0;   // from the failure to the gate (or the ground)
  std::string status;             // "site_route" | "no_reachable_site" | "no_glide_route"
  std::uint64_t glide_routes = 0;
  bool ground_contact = false;
  double margin_m = 0.0;          // the chosen site's margin at detection (lockstep; NaN otherwise)
  // For the picture (lockstep): the footprint at detection, the first and
  // the last glide route, the gate.
  std::vector<std::array<double, 2>> footprint;
  std::vector<std::array<double, 3>> first_route;
  std::vector<std::array<double, 3>> last_route;
  std::array<double, 3> gate{};
};

struct FirmwareReport {  // lockstep only
  firmware::AppCounters counters{};  // the application's own, as they stood at the end
  std::uint64_t input_faults = 0;
  std::string final_state;
  std::string final_health;
};

struct MissionReport {
  std::string mode;  // "lockstep" | "can"
  std::string scenario;
  std::string profile;
  std::string faults;  // schedule name (empty: none)
  std::uint64_t seed = 0;
  std::string stop;    // why the run ended
  double mission_time_s = 0.0;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;

  bool goal_reached = false;
  double time_to_goal_s = 0.0;  // NaN when not reached
  sim_bus::TrackingStats tracking{};
  double required_clearance_m = 0.0;
  double min_clearance_m = 0.0;
  double min_clearance_at_s = 0.0;
  double min_clearance_e_m = 0.0;
  double min_clearance_n_m = 0.0;
  double time_below_clearance_s = 0.0;
  double time_in_no_fly_s = 0.0;
  bool terrain_impact = false;
  double fuel_used_kg = 0.0;

  std::vector<RouteReport> routes;  // activated, in order; routes[1..] are the replans
  std::uint64_t replans = 0;
  std::uint64_t route_transfers_accepted = 0;
  std::uint64_t route_rebroadcasts = 0;
  std::uint64_t routes_rejected = 0;
  std::uint64_t route_requests = 0;
  std::uint64_t bad_frames = 0;

  bool has_limits = false;
  LimitsSnapshot limits_first{};  // first live (non-degraded) limits, else the first
  LimitsSnapshot limits_last{};
  std::vector<EventLimits> events;
  std::vector<LimitsSnapshot> limits_epochs;  // the first LIMITS_A of every epoch
  std::vector<LimitsPoint> limits_over_time;  // recorder samples
  std::vector<FaultReport> faults_report;
  std::uint64_t heartbeats = 0;
  std::vector<std::string> heartbeat_flags_seen;
  std::string worst_can_error_state;

  std::optional<FirmwareReport> firmware;
  std::optional<EngineOutReport> engine_out;  // an engine failure was flown

  bool clearance_kept = false;
  bool passed = false;
  std::vector<std::string> failures;  // why it did not pass
};

struct ReportInputs {
  const Mission* mission = nullptr;
  const sim_bus::Summary* summary = nullptr;
  const FlightRecorder* recorder = nullptr;
  const RouteCollector* routes = nullptr;
  const firmware::App* app = nullptr;  // lockstep only
  std::string mode;
  std::string stop;
  double wall_time_s = 0.0;
  double cpu_time_s = 0.0;
};

[[nodiscard]] MissionReport build_report(const ReportInputs& in);

class LockstepRunner;
// The inputs of a lockstep run's report: `mission` flown by `runner`, mode
// "lockstep", the runner's stop reason (the times are the caller's).
[[nodiscard]] ReportInputs lockstep_report_inputs(const LockstepRunner& runner, const Mission& mission);

// The human-readable summary (uav-sim's stdout).
void write_report_text(const MissionReport& r, std::ostream& os);
// The JSON summary (stable key order, units in the key names).
void write_report_json(const MissionReport& r, std::ostream& os);
// A route's waypoints as decoded from the bus, as the JSON reports write
// them: an array of [east_m, north_m, up_m] (0.1 m, 0.1 m, 1 mm).
void waypoints_json(uavexport::JsonWriter& j, const std::vector<hal::native::RouteWaypoint>& points);

// The flight picture: flown track vs every activated route, limits and the
// available power over time with the fault events marked.
[[nodiscard]] render::FlightScene make_flight_scene(const MissionReport& r, const Mission& m,
                                                    const FlightRecorder& recorder);

}  // namespace sim_runner
