#pragma once
// The Monte Carlo campaign (issue 14, docs/campaign.md; host code): the same
// N simulated missions flown under three policies, to measure what engine
// awareness buys when power and air change in flight.
//
// Policies:
//   kEngineAware  the product: the onboard application (firmware::App) in
//                 lockstep with the simulator, live limits from telemetry,
//                 replanning on every limits change (LockstepRunner);
//   kDesignPoint  the seed's offline approach: before take-off a ground
//                 station plans one route under the engine model's limits at
//                 the profile's design point (design altitude and ISA offset,
//                 take-off mass, healthy engine; scalar theta/beta, no
//                 altitude bands) and uploads it; nothing replans in flight;
//   kGeneric      the same with fixed limits: 45 deg climb, 90 deg turn, the
//                 profile's l_min.
// All three use the same planner, planner settings, clearance margin (the
// App's floor), start lift rule and one plan (the planner's own attempts),
// from the same start state; only the limits and the replanning differ. The offline routes are
// flown by the same simulator with the same faults (fly_fixed_route); a
// policy without a route flies the autopilot's no-route hold.
//
// Missions. Mission i of campaign seed S is a pure function of (S, i) (its
// own sub-streams of derive_seed), so results do not depend on the order or
// the process a mission runs in, and --jobs does not change them:
//   - a world, start, goal and start heading from the planner's scenario
//     family (uavcfg::make_family_scenario(S', i)); the family's fixed limits
//     are not used (the limits come from the engine model of the aircraft);
//   - the aircraft: one of the campaign's profiles, uniformly;
//   - the day: ISA-10 .. ISA+30 K, uniform;
//   - the start altitude: uniform in [max(300 m, terrain + clearance + 150 m),
//     min(3000 m, box top - 150 m)], and the start must be a safe airborne
//     state (safe_airborne_start): up to 3 altitudes are drawn per family
//     scenario; a scenario where that interval is empty or no draw is safe is
//     replaced by the next family seed (S' = S + k 2^32);
//   - the start heading: the family's (turned in 15 deg steps until 2 l_min
//     of straight flight fit 200 m inside the box with the profile's l_min,
//     else dropped), else towards the goal;
//   - faults, each drawn independently: a power loss of 10-60 % at a random
//     time, a CHT-overheat derate (cooling loss 50-90 %), 1-3 telemetry
//     dropouts (engine or air-data messages, 0.5-20 s), an air-data sensor
//     bias (static pressure, OAT, TAS), and an engine failure at a random
//     time (engine_failure_share, 0.15 by default) with 1-3 landing sites on
//     low flat ground (draw_mission); the engine-aware policy glides to one
//     (issue 11), the offline policies fly on without a glide route.
//
// Cost: one mission is three flights of up to duration_s; on this project's
// 2-core machine ~0.1-0.3 s of CPU per mission (docs/campaign.md).
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "perf_model/profile.hpp"
#include "hal/protocol/native.hpp"
#include "sim_runner/mission.hpp"
#include "sim_runner/recorder.hpp"
#include "uavcfg/scenario_family.hpp"
#include "uavcfg/scenario_loader.hpp"

namespace sim_runner {

enum class Policy : std::uint8_t { kEngineAware = 0, kDesignPoint = 1, kGeneric = 2 };
inline constexpr std::size_t kPolicyCount = 3;
inline constexpr std::array<Policy, kPolicyCount> kPolicies{Policy::kEngineAware, Policy::kDesignPoint,
                                                            Policy::kGeneric};
// JSON key: "engine_aware", "design_point", "generic".
[[nodiscard]] const char* to_string(Policy p) noexcept;
// Prose name: "engine-aware", "design-point", "generic".
[[nodiscard]] const char* title(Policy p) noexcept;

struct CampaignAircraft {
  std::string name;  // e.g. "uav1" (the profile file's stem)
  perf_model::Profile profile{};
};

struct CampaignOptions {
  std::uint64_t seed = 1;
  std::size_t missions = 1000;
  double duration_s = 900.0;  // mission time limit of every flight
  double generic_theta_deg = 45.0;
  double generic_beta_deg = 90.0;
  // Shares of missions that get each fault (independent draws).
  double power_loss_share = 0.5;
  double cht_overheat_share = 0.25;
  double dropout_share = 0.35;
  double sensor_bias_share = 0.3;
  // Engine failure needs engine-out (issue 11: detection, glide planner,
  // ENGINE_OUT mode, the simulator flying the glide). Without it every
  // policy glides into the terrain and the campaign would only count that,
  // so the default is 0; see docs/campaign.md.
  // Share of missions with an engine failure at a random time (engine out,
  // issue 11: the engine-aware policy glides to a landing site; 1-3 sites
  // per such mission, drawn on low flat ground, draw_mission). 0.15: about
  // 150 of 1000 missions, enough to bound the landing rate to a few per cent,
  // while 850 powered missions still bound a rate of 0 to 0.45 %.
  double engine_failure_share = 0.15;
  // The engine-aware policy's climb transition (firmware::AppConfig::
  // climb_transition.enabled; the product's: on). Off: the before/after
  // comparison of docs/campaign.md, section 6.1.
  bool engine_aware_climb_transition = true;
  // The engine-aware policy's climb planning margin (firmware::AppConfig::
  // planning_margin.theta_rad), degrees; NaN: the product's own (0.5 deg).
  // A sensitivity knob for docs/campaign.md, section 6; the offline policies
  // plan at their limits as given.
  double engine_aware_climb_margin_deg = std::numeric_limits<double>::quiet_NaN();
  // The planners' clearance margin (firmware::AppConfig::min_clearance_margin_m,
  // which the offline policies' ground plan uses too), metres; NaN: the
  // product's own. A sensitivity knob for docs/campaign.md, section 6.
  double clearance_margin_m = std::numeric_limits<double>::quiet_NaN();
  double isa_offset_min_k = -10.0;
  double isa_offset_max_k = 30.0;
  double start_altitude_min_m = 300.0;
  double start_altitude_max_m = 3000.0;
};

// Throws std::invalid_argument naming the bad option.
void validate(const CampaignOptions& o);

struct CampaignSetup {
  CampaignOptions options{};
  std::vector<CampaignAircraft> aircraft;  // at least one
};

// ---- missions ---------------------------------------------------------------------------
inline constexpr std::size_t kMaxDropouts = 3;

struct Dropout {
  hal::native::MsgId message = hal::native::MsgId::kEngFast;
  double at_s = 0.0;
  double duration_s = 0.0;
};

// The faults one mission drew (times are mission times).
struct MissionFaults {
  bool power_loss = false;
  double power_loss_fraction = 0.0;  // 0.10 .. 0.60
  double power_loss_at_s = 0.0;
  bool cht_overheat = false;
  double cooling_loss = 0.0;  // 0.5 .. 0.9
  double cht_overheat_at_s = 0.0;
  std::uint8_t dropouts = 0;
  std::array<Dropout, kMaxDropouts> dropout{};
  bool sensor_bias = false;
  double pressure_bias_pa = 0.0;  // -300 .. 300
  double oat_bias_k = 0.0;        // -3 .. 3
  double tas_bias_mps = 0.0;      // -2 .. 2
  bool engine_failure = false;
  double engine_failure_at_s = 0.0;
};

// A landing site of an engine-failure mission (drawn in draw_mission: on low
// flat ground inside the box, from the mission's own stream).
inline constexpr std::size_t kMaxCampaignSites = 3;
struct CampaignSite {
  double x_m = 0.0;
  double y_m = 0.0;
  double elevation_m = 0.0;
  double heading_deg = 0.0;  // runway direction (either end)
  double length_m = 0.0;
};

// What mission `index` is (a plain value: trivially copyable, so worker
// processes can hand it over as bytes).
struct CampaignMission {
  std::uint32_t index = 0;
  std::uint64_t seed = 0;  // the mission's own seed (simulator noise); = derive_seed(campaign seed, index)
  std::uint8_t aircraft = 0;  // index into CampaignSetup::aircraft
  std::uint64_t family_seed = 0;
  std::uint32_t family_index = 0;
  std::uint8_t family_attempts = 0;  // family seeds tried (1: the first one)
  std::uint8_t start_draws = 0;      // start altitudes drawn in all (1: the first one was safe)
  uavcfg::FamilyClass family_class = uavcfg::FamilyClass::kFree;
  double isa_offset_k = 0.0;
  std::array<double, 3> start_m{};
  std::array<double, 3> goal_m{};
  double start_heading_deg = 0.0;  // planner convention (counter-clockwise from +x); always set
  bool family_heading = false;     // from the family scenario (else: towards the goal)
  double box_top_m = 0.0;
  double start_terrain_m = 0.0;    // terrain height under the start
  double straight_m = 0.0;         // 3-D distance start-goal
  MissionFaults faults{};
  std::uint8_t site_count = 0;  // landing sites (engine-failure missions only)
  std::array<CampaignSite, kMaxCampaignSites> sites{};
};

struct DrawnMission {
  CampaignMission mission{};
  uavcfg::Scenario scenario{};  // the family scenario with the campaign's start and day
  std::string scenario_text;    // the family generator's file (before the campaign's changes)
};

// True when the aircraft, airborne at the scenario's start on that heading
// (planner convention, degrees) and doing what it does without a route
// (wings level at the start altitude for 10 s, then the hold circle), keeps
// the required clearance for 120 s on the simulator's truth, with no faults.
// A start that fails this decides the flight before any policy acts (all
// three fly into the terrain while still waiting for, or capturing, their
// first route); docs/campaign.md has the numbers. Cost: ~120 s of simulated
// flight (~15 ms).
[[nodiscard]] bool safe_airborne_start(const perf_model::Profile& profile, const uavcfg::Scenario& scenario,
                                       double start_heading_deg);

// Mission `index` of the campaign. Throws std::runtime_error if no family
// scenario gives a valid start after 64 family seeds (never seen).
[[nodiscard]] DrawnMission draw_mission(const CampaignSetup& setup, std::size_t index);

// The fault schedule of a drawn mission (also used by the offline flights).
[[nodiscard]] sim_bus::FaultSchedule make_fault_schedule(const CampaignMission& m);

// The simulator's and the application's configuration of a drawn mission.
[[nodiscard]] Mission make_campaign_mission(const CampaignSetup& setup, const DrawnMission& d);

// ---- outcomes ---------------------------------------------------------------------------
// The flight at one moment, for the diagnostics.
struct FlightMoment {
  double t_s = std::numeric_limits<double>::quiet_NaN();
  double clearance_m = 0.0;      // height above the terrain
  double cross_track_m = 0.0;    // NaN without a route (or in the hold)
  double vertical_m = 0.0;       // z - z_ref (negative: below the route); NaN without a route
  double route_age_s = 0.0;      // time since the route in force was activated; NaN without
  double climb_limit_deg = 0.0;  // the truth's climb limit (this speed, bank and power)
  double gamma_deg = 0.0;        // flight-path angle
  double airspeed_mps = 0.0;
  double bank_deg = 0.0;
  double bank_limit_deg = 0.0;
  bool holding = false;          // in the no-route hold
};

// One policy's flight of one mission. Clearance, contact and goal are the
// simulator's truth (sim_bus::Summary at physics resolution); the stall
// test and the diagnostics are sampled after every simulator step.
struct PolicyOutcome {
  bool route = false;         // a route was flown (false: no route, the aircraft held)
  bool goal_reached = false;
  double time_to_goal_s = 0.0;  // NaN when not reached
  double mission_time_s = 0.0;
  double min_clearance_m = 0.0;  // height above the terrain
  double min_clearance_at_s = 0.0;
  double time_below_clearance_s = 0.0;  // below the scenario's required clearance
  bool clearance_violation = false;     // time_below_clearance_s > 0
  bool ground_contact = false;
  double ground_contact_at_s = 0.0;     // NaN without contact
  bool stall = false;                   // airspeed below the 1-g stall speed at some time
  double min_speed_over_stall = 0.0;    // min of TAS / v_stall(1 g, live density and mass)
  double time_below_stall_s = 0.0;
  bool landed_at_site = false;          // engine out: reached a landing site's gate (the simulator's reached_gate)
  bool engine_failed = false;           // the engine failed in this flight (the simulator's engine-out record)
  double engine_failed_at_s = 0.0;      // NaN without
  // The campaign's reachability oracle at the failure (reach_margin_m): a
  // site was reachable when the best site's margin is >= 0.
  bool site_reachable = false;
  double reach_margin_m = 0.0;          // NaN without a failure or a site
  bool site_route = false;              // engine-aware: the last glide route ends at a site's gate
  bool gate_crossed = false;            // engine out: the glide route's gate plane crossed (in or out of tolerance)
  double gate_height_error_m = 0.0;     // ... above the gate's height (NaN: not crossed)
  std::uint32_t routes_flown = 0;       // distinct routes activated by the autopilot
  std::uint32_t replans = 0;            // routes flown after the first
  std::uint32_t plans_without_route = 0;  // engine-aware: NO_SOLUTION outcomes of the App
  std::uint32_t routes_kept = 0;          // engine-aware: failed replans whose route in force still fit
  std::uint32_t holds = 0;                // escape holds the autopilot flew (ReplanReason HOLD)
  std::uint32_t fallback_entries = 0;     // engine-aware: entries into the fallback table
  double first_route_m = 0.0;           // length of the first route (0: none)
  double planned_theta_deg = 0.0;       // climb limit of the first route (engine-aware: at the start)
  double planned_beta_deg = 0.0;
  double hold_s = 0.0;                  // time in the no-route hold
  double max_vertical_m = 0.0;          // tracking, while a route was active
  double max_cross_track_m = 0.0;
  // Diagnostics for the exceptions list: the flight at its lowest point
  // above the terrain, and when it first went below the required clearance
  // (t_s NaN: never).
  FlightMoment lowest{};
  FlightMoment onset{};
};

struct MissionResult {
  CampaignMission mission{};
  std::array<PolicyOutcome, kPolicyCount> outcome{};
};

// What the pictures need of a flight (kept only when asked for).
struct PolicyTrace {
  std::vector<TrackSample> track;
  std::vector<std::vector<hal::native::RouteWaypoint>> routes;  // in the order flown
  std::vector<double> route_times_s;
};
struct MissionTraces {
  std::array<PolicyTrace, kPolicyCount> policy{};
};

// Flies mission `index` under the three policies. `traces` (optional)
// receives the tracks (1 s samples) and routes. Throws std::invalid_argument
// / uavcfg::ConfigError when the mission cannot be set up (a bug in the
// generator: the mission is built from validated parts).
[[nodiscard]] MissionResult run_campaign_mission(const CampaignSetup& setup, std::size_t index,
                                                 MissionTraces* traces = nullptr);

// The limits the offline policies plan with.
[[nodiscard]] planner::Limits design_point_limits(const perf_model::Profile& profile);
[[nodiscard]] planner::Limits generic_limits(const perf_model::Profile& profile, const CampaignOptions& o);

// Runs missions [0, setup.options.missions) on `jobs` worker processes
// (fork; jobs = 1 runs them in this process). Mission i goes to worker
// i mod jobs; results come back as bytes over a pipe and are returned in
// mission order, so they do not depend on `jobs`. `progress` (optional) is
// called in the parent after each result with the number done. Throws
// std::runtime_error when a worker fails (its message is on stderr).
using CampaignProgress = void (*)(std::size_t done, std::size_t total);
[[nodiscard]] std::vector<MissionResult> run_campaign(const CampaignSetup& setup, std::size_t jobs,
                                                      CampaignProgress progress = nullptr);

}  // namespace sim_runner
