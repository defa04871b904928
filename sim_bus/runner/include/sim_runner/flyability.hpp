#pragma once
// The flyability study of issue 5 (host code): does planning with the
// engine model's limits give routes the aircraft can actually follow?
//
// For each case (limits x start altitude x day), one route is planned from
// the scenario's start to its goal with the project's planner (the same
// DefaultPlanner, world, planner settings and clearance margin the onboard
// application uses) under
//   (a) "engine":  the engine model's limits at the start condition (start
//       altitude, ISA offset, take-off mass, the profile's altitude bands),
//       i.e. what the firmware computes from live telemetry at take-off, or
//   (b) "generic": theta_max 45 deg, beta_max 90 deg (no bands), with the
//       same minimum segment and range,
// and flown by the simulator (truth models with the Gagg-Ferrar lapse, the
// simulated autopilot at its cruise policy speed) in lockstep. Measured:
// max and mean cross-track error, max vertical error, minimum terrain
// clearance, time to goal. The same cases are also flown closed-loop with the
// onboard application (live limits, replanning) for reference.
//
// The 3000 m start lies at the seed box's ceiling (z_max = 3000 m), where no
// route can climb and the peaks (up to ~3570 m with the clearance) block the
// straight line; those cases use a variant of the scenario with the ceiling
// raised to `high_ceiling_m` (default 4000 m, inside the profiles' band
// table), and say so in the report.
//
// Addendum (docs/flyability.md, "Addendum"): on the seed scenario the
// limits hardly bind, so the same machinery also flies each condition with
// a start heading - the aircraft is already flying a leg that points
// `addendum_heading_off_goal_deg` to the right of the bearing to the goal
// when the plan begins (a re-tasking in flight). The planner must respect
// the turn from that heading onto the first leg (beta_max, as at every
// waypoint), and the aircraft starts on that heading, so it has to fly the
// turn the route asks for at the start, where no fly-by is possible.
#include <cstdint>
#include <limits>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "perf_model/flight_limits.hpp"
#include "perf_model/profile.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "planner/limits.hpp"
#include "sim_bus/simulation.hpp"
#include "sim_runner/recorder.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace sim_runner {

// ---- one fixed route, flown by the simulator ---------------------------------------------
struct FixedRouteOptions {
  double duration_s = 1200.0;  // mission time limit
  double after_goal_s = 2.0;
  std::uint16_t id_base = hal::native::kDefaultIdBase;
  FlightRecorder* recorder = nullptr;  // optional: samples the flight
  // Optional: faults injected as in lockstep (the schedule's truth options
  // must already be applied to the SimConfig, as make_mission does).
  const sim_bus::FaultSchedule* faults = nullptr;
  SimObserver* observer = nullptr;  // optional: called after every simulator step
};

struct FixedRouteFlight {
  bool route_accepted = false;  // the autopilot ACKed it ACCEPTED
  sim_bus::Summary summary{};
};

// Plays the planner for one route: answers the autopilot's PLN_ROUTE_REQ
// with the route's frames, publishes nothing else (the autopilot flies its
// cruise policy speed). Runs until the goal (+ after_goal_s), a terrain
// impact or the time limit. An empty route leaves the requests unanswered:
// the autopilot flies its no-route hold. Throws std::invalid_argument when
// the route does not encode (one point, too many, out of range).
[[nodiscard]] FixedRouteFlight fly_fixed_route(const sim_bus::SimConfig& sim,
                                               std::span<const hal::native::RouteWaypoint> route,
                                               double route_length_m, const FixedRouteOptions& options = {});

// ---- the study ---------------------------------------------------------------------------
enum class LimitsKind : std::uint8_t { kEngine, kGeneric };
[[nodiscard]] const char* to_string(LimitsKind k) noexcept;

// The planner's limits from the engine model at `altitude_m` and `isa_offset_k`
// (`fl`: the model's own); throws std::invalid_argument(`error`) when the model
// cannot evaluate the condition or its limits are unusable for the planner.
[[nodiscard]] planner::Limits model_limits(const perf_model::Profile& profile, double altitude_m, double isa_offset_k,
                                           perf_model::FlightLimits& fl, const char* error);

struct FlyabilityCase {
  LimitsKind limits = LimitsKind::kEngine;
  double start_altitude_m = 500.0;
  double isa_offset_k = 0.0;
};

// The geometry of the route's largest turn as the truth aircraft sees it:
// the bank limit the engine allows there (at that waypoint's altitude, the
// cruise speed and full power; a descent into the turn lends its weight
// component, so steep descents allow 70+ deg), the turn radius at that bank
// r = V^2 / (g tan(bank)), and the offset of a fly-by arc tangent to both
// legs from the route, r (1 - cos(dpsi / 2)). The roll-in (45 deg/s, 0.5 s
// lag) comes on top: with small radii it dominates (docs/flyability.md).
struct TurnGeometry {
  std::size_t waypoint = 0;  // index of the largest turn's waypoint (0: no turn)
  double turn_deg = 0.0;
  double bank_limit_deg = 0.0;
  double radius_m = 0.0;
  double speed_mps = 0.0;
  double arc_offset_m = 0.0;
};
//
// With a finite `start_heading_rad` (math convention, counter-clockwise
// from +x, as planner::Query) the turn at waypoint 0 from that heading onto
// the first leg counts too; it starts at the waypoint (no fly-by), so its
// offset is r (1 - cos(dpsi)): where a circular arc of radius r begun on
// the old heading at the waypoint ends, measured from the new leg.
[[nodiscard]] TurnGeometry largest_turn(const sim_bus::SimConfig& sim,
                                        std::span<const hal::native::RouteWaypoint> route,
                                        double start_heading_rad = std::numeric_limits<double>::quiet_NaN());

// The flight's tracking figures as the simulator measured them, and the rest.
struct FlightMetrics : sim_bus::TrackingStats {
  bool flown = false;        // a route existed and was flown
  bool goal_reached = false;
  double time_to_goal_s = 0.0;  // NaN when not reached
  double min_clearance_m = 0.0;
  double time_below_clearance_s = 0.0;
  bool terrain_impact = false;
  std::uint64_t replans = 0;  // closed loop only
};

struct FlyabilityRow {
  FlyabilityCase c{};
  bool addendum = false;           // flown with the addendum's start heading
  double start_heading_deg = std::numeric_limits<double>::quiet_NaN();  // math convention; NaN: none
  double start_turn_deg = 0.0;     // addendum: heading change from the start heading onto the first leg
  std::string plan_status;  // planner::to_string of the plan
  double theta_max_deg = 0.0;  // the limits planned with (scalar; the bands for "engine")
  double beta_max_deg = 0.0;
  double route_cost_m = 0.0;
  std::size_t waypoints = 0;
  double route_max_climb_deg = 0.0;  // steepest segment of the route
  double route_max_turn_deg = 0.0;   // largest heading change at an interior waypoint (start turn: start_turn_deg)
  double ceiling_m = 0.0;            // box z_max used
  std::vector<hal::native::RouteWaypoint> route;
  TurnGeometry turn{};  // the largest turn of the route (interior waypoints), on the truth aircraft
  TurnGeometry start_turn{};  // addendum: the turn from the start heading onto the first leg
  FlightMetrics flight{};
};

struct FlyabilityOptions {
  std::vector<double> start_altitudes_m{500.0, 3000.0};
  std::vector<double> isa_offsets_k{0.0, 20.0};
  double high_ceiling_m = 4000.0;   // box ceiling for starts at or above the scenario's z_max
  double generic_theta_deg = 45.0;
  double generic_beta_deg = 90.0;
  bool closed_loop = true;          // also fly each condition with the onboard application
  std::uint64_t seed = 1;
  // Addendum: the same conditions with a start heading this far to the
  // right (clockwise) of the bearing from the start to the goal; the
  // aircraft starts on that heading. Off: addendum = false.
  bool addendum = true;
  double addendum_heading_off_goal_deg = 80.0;
};

struct FlyabilityStudy {
  std::string scenario_path;
  std::string profile_path;
  double scenario_ceiling_m = 0.0;
  std::vector<FlyabilityRow> rows;         // per condition: engine then generic
  std::vector<FlyabilityRow> closed_loop;  // per condition: the onboard application in the loop
  std::vector<FlyabilityRow> addendum;     // per condition: engine then generic, with the start heading
  double addendum_heading_off_goal_deg = 0.0;
};

// Runs every case. Throws std::invalid_argument for bad options.
[[nodiscard]] FlyabilityStudy run_flyability(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                                             const FlyabilityOptions& options = {});

// Max cross-track error ratio engine/generic for one condition (NaN when a
// case was not flown or the generic error is 0); `addendum`: of the
// addendum's rows.
[[nodiscard]] double max_cross_track_ratio(const FlyabilityStudy& s, double start_altitude_m, double isa_offset_k,
                                           bool addendum = false);

void write_flyability_markdown(const FlyabilityStudy& s, std::ostream& os);
// A max cross-track error ratio (engine model / generic) as the study prints
// it: three decimals (so 0.503 does not read as the goal's 0.50) and the
// change in percent.
[[nodiscard]] std::string cross_track_ratio_text(double ratio);
void write_flyability_json(const FlyabilityStudy& s, std::ostream& os);

// Largest |heading change| at an interior waypoint and steepest |climb| of a
// polyline, in degrees (horizontal heading; a vertical segment counts 90).
struct RouteShape {
  double max_climb_deg = 0.0;
  double max_turn_deg = 0.0;
};
[[nodiscard]] RouteShape route_shape(std::span<const hal::native::RouteWaypoint> route) noexcept;

}  // namespace sim_runner
