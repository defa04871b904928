#pragma once
// The onboard application's configuration, statuses, route record and
// counters: the types every unit of the application shares (app.hpp has the
// App that ties the units together). Flight code, plain aggregates.
#include <array>
#include <cstddef>
#include <cstdint>

#include "perf_model/profile.hpp"
#include "engine_monitor/telemetry_config.hpp"
#include "firmware/climb_transition.hpp"
#include "firmware/config.hpp"
#include "firmware/escape_hold.hpp"
#include "firmware/replan_policy.hpp"
#include "glide/glide_planner.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "planner/limits.hpp"

namespace firmware {

inline constexpr std::uint64_t kMs = 1'000'000ULL;
inline constexpr std::uint64_t kS = 1'000'000'000ULL;

// Engine out (engine_out.hpp has the rules).
struct EngineOutConfig {
  bool enabled = true;
  std::uint64_t confirm_ns = 500 * kMs;  // two indications without a break this long
  std::uint64_t restart_ns = 3 * kS;     // running again this long: the mode ends
  double out_rpm = 1500.0;               // below idle: the engine is not turning under power
  double out_power_fraction = 0.05;      // available power below this share of the model's
  double restart_power_fraction = 0.30;
  double bank_limit_rad = 0.5235987755982988;  // 30 deg: the autopilot's glide bank limit
  std::uint64_t replan_period_ns = 3 * kS;  // the route in force is judged this often (not in its first turn)
  double replan_low_m = 10.0;            // ... and replanned when it would reach its gate this much low,
  double replan_high_m = 60.0;           // ... or this much high,
  double off_route_m = 250.0;            // ... or the aircraft is this far off the leg it flies
  double hold_distance_m = 1500.0;       // on the final and this close to the gate the route is held
  double keep_site_tolerance_m = 30.0;   // a site route in force is kept while it reaches its gate this low
  glide::GlideConfig glide{};
};
[[nodiscard]] bool valid(const EngineOutConfig& c) noexcept;

struct AppConfig {
  perf_model::Profile profile{};
  engine_monitor::TelemetryConfig telemetry{};  // ports and decoders; native.base_id is the bus block
  AppWorld world{};
  planner::PlannerConfig planner{};
  std::uint8_t tx_port = 0;  // the port limits, routes and heartbeats go out on (needs the native decoder)

  // Goal used until the bus has sent one (MSN_GOAL_H/V); the bus goal wins from then on.
  bool has_default_goal = false;
  planner::Vec3 default_goal_m{};

  // Planner z minus pressure altitude (shifts the model's band table); 0 when
  // the flight box is referenced to pressure altitude, as in the scenarios.
  double z_minus_pressure_altitude_m = 0.0;
  // Lower bound on the planner's clearance margin. It must cover what lies
  // between the certified polyline and the flown path: waypoint quantisation
  // (0.1 m horizontally, 0.125 m vertically: ~0.2 m on a 2:1 slope) and the
  // autopilot's tracking error: on the seed terrain's 2:1 shoulders a few
  // metres of cross-track error cost 4-6 m of height, and a climb flown near
  // top speed falls behind the route (docs/simulator.md, findings 1 and 3).
  // Simulated, the flown path came to 4.7 m (UAV1) and 14.7 m (UAV2) below
  // the certified margin with a 10 m margin; with 20 m every shipped fault
  // mission of both aircraft stays 111 m or more above the terrain (engine
  // failure aside). Over the campaign's random terrain the autopilot's
  // cross-track error in turns over slopes reached 30-50 m and cost up to
  // 43 m of height (docs/campaign.md, section 6.3): 30 m.
  double min_clearance_margin_m = 30.0;
  // A start below terrain + clearance + margin (tracking error) is lifted to
  // that height plus this much; the autopilot climbs to it.
  double start_lift_m = 1.0;
  // Below the route: when the aircraft is more than rejoin_below_m below the
  // route in force (at its projection on the nearest segment), the periodic
  // check checks the remaining route as it must now be flown: from the
  // aircraft to the next waypoint at least l_min ahead, then on
  // (route_session.cpp). A climb the aircraft can no longer make from where it
  // is, or a clearance that path does not keep, is a violation and starts a
  // replan from the aircraft. Without it a deficit kept on a climb planned
  // near the limit (a power loss during the climb, a slow transition to the
  // climb speed) was never given back (docs/campaign.md, section 6.3). Only
  // below: beside the route the straight line to the next waypoint is not
  // what the autopilot flies (it captures the leg), so it proves nothing.
  double rejoin_below_m = 15.0;

  std::uint64_t plan_ops_per_step = 10000;  // planner work per step() (WorkCounters::ops)
  // Route-check work per step() (RouteCheckSession evaluations, shared by
  // every check a step runs: a finished plan's route, the route kept after a
  // failed plan, the periodic check of the remaining route). A check needs
  // about one evaluation per 10 m of route (the seed route: ~900), so the
  // default finishes it in the step it starts; a longer or grazing route
  // takes more steps, never more work per step (docs/timing.md).
  std::uint64_t check_evals_per_step = 2048;
  std::uint16_t rx_frames_per_port = 512;   // 1..kMaxRxFramesPerPort (a saturated 1 Mbit/s bus: ~450 per 50 ms)
  double tas_filter_tau_s = 3.0;            // low-pass of the turn airspeed (see docs/firmware.md)
  LimitsHysteresis hysteresis{};            // replan and limits-epoch threshold
  PlanningMargin planning_margin{};         // plans are made this far inside the live limits
  std::uint64_t violation_check_period_ns = 500 * kMs;  // route check of the remaining route
  // The set of inputs behind the limits (live/fallback, and which of static
  // pressure, OAT, fuel, measured power are fresh) must be unchanged for this
  // long before limits start a plan (start of flight, fallback entered/left,
  // limits changed, route violation; a new goal or REPLAN_NOW do not wait).
  // Telemetry that comes back message by message after a bus-off or a burst
  // of lost frames gives a few cycles of limits from partial inputs; they
  // must not replace the route.
  std::uint64_t inputs_settle_ns = 1 * kS;
  std::uint64_t no_solution_retry_ns = 10 * kS;         // 0 = retry only on a change
  std::uint64_t route_rebroadcast_ns = 5 * kS;
  std::uint8_t max_ack_resends = 3;  // resends per route after a non-ACCEPTED ACK
  hal::native::RouteTxConfig route_tx{};
  hal::native::CoordFrame coord_frame = hal::native::CoordFrame::kScenarioLocal;
  hal::native::PlnRouteOrigin origin{};  // sent iff coord_frame == kEnuFromOrigin
  std::uint64_t log_min_interval_ns = 1 * kS;  // per log event kind
  EngineOutConfig engine_out{};
  // A climbing route begins with a lead-in while the aircraft slows to its
  // climb speed (climb_transition.hpp).
  ClimbTransitionConfig climb_transition{};
  // The escape hold after a failed plan when the route in force cannot be
  // flown safely (escape_hold.hpp).
  HoldConfig hold{};
};

enum class InitStatus : std::uint8_t {
  kOk,
  kNoPorts,
  kTooManyPorts,
  kNullPort,
  kPortCountMismatch,  // ports.size() != telemetry.port_count
  kBadTxPort,          // out of range, or no native decoder on it
  kBadProfile,         // perf_model::validate_profile failed
  kBadTelemetryConfig, // TelemetryMonitor::init refused it
  kBadWorld,
  kBadPlannerConfig,
  kBadBudget,          // plan_ops_per_step or check_evals_per_step 0, rx_frames_per_port 0 or > kMaxRxFramesPerPort
  kBadHysteresis,
  kBadFilter,          // tau not finite or <= 0
  kBadTiming,          // rebroadcast 0, margins / lift negative or not finite
  kBadGoal,            // default goal not finite
  kBadOrigin,
  kBadRouteTx,         // frames_per_pump 0 or backoff 0
  kBadEngineOut,       // engine_out configuration out of range
  kBadClimbTransition, // climb_transition configuration out of range
  kBadHold,            // hold configuration out of range
};
[[nodiscard]] const char* to_string(InitStatus s) noexcept;

// Everything init() checks except the ports (for loaders: fail before any
// port is opened). Cost: validate_profile + world validation; no heap.
[[nodiscard]] InitStatus check_config(const AppConfig& cfg) noexcept;
// True when every point of the box fits the PLN_ROUTE_WP signal ranges.
[[nodiscard]] bool box_fits_route_transfer(const planner::Box& box) noexcept;

enum class StepResult : std::uint8_t { kOk, kNotConfigured };

enum class LimitsMode : std::uint8_t { kLive, kFallback };
[[nodiscard]] const char* to_string(LimitsMode m) noexcept;

// The route in force, with what it was planned under.
struct ActiveRoute {
  bool valid = false;
  std::uint8_t route_id = 0;  // 0..254
  AppRoute route{};
  double cost_m = 0.0;
  planner::Limits planned_limits{};
  LimitsMode planned_mode = LimitsMode::kLive;
  std::uint8_t limits_epoch = 0;
  std::uint16_t reasons = 0;  // replan_reason bits of the plan that made it
  hal::native::ReplanReason bus_reason = hal::native::ReplanReason::kStartOfFlight;
  bool has_start_heading = false;
  double start_heading_rad = 0.0;  // planner convention: counter-clockwise from +x (east)
  planner::Vec3 goal_m{};
  std::uint64_t activated_ns = 0;
  double plan_time_s = 0.0;  // flight-clock time from begin() to completion
  planner::PlanStatus plan_status = planner::PlanStatus::kNotStarted;  // kOk or kWorkBudgetExhausted
  bool refined = false;
  std::uint64_t plan_ops = 0;
  bool emergency = false;  // an engine-out glide route (PLN_ROUTE_HDR.EmergencyRoute)
  bool hold = false;       // an escape hold (ReplanReason HOLD, escape_hold.hpp)
};

struct AppCounters {
  std::uint64_t steps = 0;
  std::uint64_t clock_regressions = 0;
  // receive
  std::uint64_t rx_frames = 0;
  std::uint64_t rx_budget_hits = 0;  // a port still had frames after rx_frames_per_port reads
  std::uint64_t rx_errors = 0;       // receive() answered kError
  // route commands
  std::uint64_t route_requests = 0;
  std::uint64_t route_requests_replan = 0;
  std::uint64_t route_requests_unknown_id = 0;  // asked for a route other than the active one: the active one is sent
  std::uint64_t route_requests_no_route = 0;
  std::uint64_t acks = 0;
  std::uint64_t acks_accepted = 0;
  std::uint64_t acks_rejected = 0;  // any status but ACCEPTED, for the active route
  std::uint64_t acks_stale = 0;     // for another route id
  std::uint64_t command_duplicates = 0;  // REQ/ACK with a repeated counter: ignored
  std::uint64_t command_invalid = 0;     // REQ/ACK that failed DLC, CRC or range checks
  std::uint64_t resends_on_request = 0;
  std::uint64_t resends_on_bad_ack = 0;
  std::uint64_t routes_given_up = 0;  // bad ACKs beyond max_ack_resends
  // route transmission
  std::uint64_t route_transfers = 0;  // transfers started: new routes, resends, re-broadcasts, recoveries
  std::uint64_t route_rebroadcasts = 0;
  std::uint64_t route_encode_failures = 0;
  // planning
  std::uint64_t replans_started = 0;
  std::uint64_t replans_aborted = 0;  // a new goal arrived while planning
  std::uint64_t routes_activated = 0;
  std::array<std::uint64_t, replan_reason::kCount> replan_reasons{};  // per reason bit, per started plan
  std::uint64_t no_solution = 0;           // plans that ended without a usable route
  std::uint64_t route_check_failures = 0;  // planner routes the checker rejected (not swapped in)
  std::uint64_t routes_kept = 0;  // failed replans whose active route still fits the limits (not NO_SOLUTION)
  std::uint64_t partial_routes = 0;        // budget-exhausted plans whose (valid) route was used
  std::uint64_t plan_steps = 0;
  std::uint64_t plan_ops = 0;
  std::uint64_t start_lifts = 0;           // start raised to the clearance
  std::uint64_t climb_transitions = 0;     // plans from a climb transition's lead-in (climb_transition.hpp)
  std::uint64_t transition_fallbacks = 0;  // ... whose plan or check failed: the direct route planned again
  std::uint64_t violation_checks = 0;
  std::uint64_t check_steps = 0;       // steps that ran a slice of a route check
  std::uint64_t check_evals = 0;       // route-check evaluations (RouteCheckSession::work)
  std::uint64_t violations_found = 0;
  std::uint64_t flown_checks = 0;  // remaining-route checks made from the aircraft (below the route)
  std::uint64_t holds_entered = 0;         // escape holds sent (escape_hold.hpp)
  std::uint64_t hold_search_failures = 0;  // a hold was wanted and no candidate was clear
  // engine out
  std::uint64_t engine_out_detections = 0;
  std::uint64_t engine_out_restarts = 0;
  std::uint64_t engine_out_evidence_rejected = 0;  // indications that did not last confirm_ns
  std::uint64_t glide_plans = 0;
  std::uint64_t glide_no_site_plans = 0;  // of those, no reachable site: off-field
  std::uint64_t glide_plan_failures = 0;  // no glide performance or no nav: the last route held
  std::uint64_t glide_site_routes_kept = 0;  // replans without a site while the site route in force still fits
  std::uint64_t glide_routes_judged_fit = 0;  // periodic judgements that kept the route in force (no replan)
  std::uint64_t glide_terrain_evals = 0;
  // limits
  std::uint64_t limits_computations = 0;
  std::uint64_t fallback_cycles = 0;
  std::uint64_t health_held_cycles = 0;  // limits used the held health factor (no power measurement)
  std::uint64_t fallback_entries = 0;
  std::uint64_t unusable_limits_cycles = 0;  // the planner cannot use this cycle's limits
  std::uint64_t limits_epochs = 0;           // epoch changes
  // periodic transmission
  std::uint64_t limits_a_sent = 0;
  std::uint64_t limits_b_sent = 0;
  std::uint64_t heartbeats_sent = 0;
  std::uint64_t tx_dropped = 0;  // periodic frames dropped after kRetryLater
  std::uint64_t tx_failed = 0;   // periodic frames answered kFailed
  std::uint64_t tx_encode_errors = 0;
  // bus state
  std::uint64_t bus_off_entries = 0;
  std::uint64_t link_down_entries = 0;
  std::uint64_t bus_recoveries = 0;
};

}  // namespace firmware
