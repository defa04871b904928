#pragma once
// The campaign's numbers and report (host code): counts per policy with 95 %
// Wilson score intervals, the JSON, the Markdown page section, the engine-
// aware exceptions list, the choice of example flights and the picture's
// scene (docs/campaign.md).
#include <array>
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "render/campaign_picture.hpp"
#include "sim_runner/campaign.hpp"

namespace sim_runner {

// Wilson score interval of k successes in n trials at normal quantile z
// (1.959964: 95 %): the p with |k/n - p| = z sqrt(p (1 - p) / n). n = 0 gives
// [0, 1].
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};
[[nodiscard]] Interval wilson_interval(std::size_t k, std::size_t n, double z = 1.959963984540054) noexcept;

enum class Outcome : std::uint8_t {
  kGoalReached = 0,
  kClearanceViolation,
  kGroundContact,
  kNoRoute,
  kStall,
  kLandedAtSite,
};
inline constexpr std::size_t kOutcomeCount = 6;
inline constexpr std::array<Outcome, kOutcomeCount> kOutcomes{Outcome::kGoalReached,   Outcome::kClearanceViolation,
                                                              Outcome::kGroundContact, Outcome::kNoRoute,
                                                              Outcome::kStall,         Outcome::kLandedAtSite};
// JSON key: "goal_reached", "clearance_violations", "ground_contacts", "no_route", "stalls", "landed_at_site".
[[nodiscard]] const char* to_string(Outcome o) noexcept;
// Prose: "goal reached", "clearance violation", ...
[[nodiscard]] const char* title(Outcome o) noexcept;
[[nodiscard]] bool has(const PolicyOutcome& p, Outcome o) noexcept;

struct PolicyCounts {
  std::size_t missions = 0;
  std::array<std::size_t, kOutcomeCount> count{};
};
using MissionFilter = std::function<bool(const MissionResult&)>;

// The missions that drew an engine failure, per policy: the flights whose
// engine failed before they ended, those with a site reachable by the
// campaign's oracle, those that landed at a site (the simulator's gate), and
// the ground contacts among the failed flights.
struct EngineFailureCounts {
  std::size_t missions = 0;
  std::size_t goal_before_failure = 0;
  std::size_t failed_in_flight = 0;
  std::size_t reachable = 0;
  std::size_t landed = 0;
  std::size_t landed_reachable = 0;
  std::size_t ground_contacts = 0;
};
[[nodiscard]] EngineFailureCounts count_engine_failures(const std::vector<MissionResult>& results, Policy p);
// The missions without an engine failure (the powered safety claim's).
[[nodiscard]] std::vector<MissionResult> powered_missions(const std::vector<MissionResult>& results);
[[nodiscard]] PolicyCounts count(const std::vector<MissionResult>& results, Policy p,
                                 const MissionFilter& filter = nullptr);

// How the campaign was run (for the report only: none of it is in the JSON,
// which is a function of the options alone).
struct CampaignRunInfo {
  std::string command;
  std::size_t jobs = 1;
  double wall_s = 0.0;
  double cpu_s = 0.0;
  std::string picture;  // the picture's file name as the page links it; empty: none
};

// The drawn mission in a line: "uav1, climb, ISA+12.3 K, start 2150 m, ...".
[[nodiscard]] std::string describe_mission(const CampaignSetup& setup, const CampaignMission& m);
[[nodiscard]] std::string describe_faults(const MissionFaults& f);
[[nodiscard]] std::string describe_outcome(const PolicyOutcome& o);

// Why a flight went below the required clearance, from the moment it first
// did (PolicyOutcome::onset; the lowest point when there is none):
//   kHold          in the autopilot's no-route hold;
//   kLateral       >= 50 m beside the route (a turn or the capture of a new
//                  route over a slope);
//   kClimbStart    >= 30 m below a route activated <= 30 s before: the route
//                  climbs from where the aircraft is, at the planned limit,
//                  while the aircraft is still at cruise speed and has to
//                  slow down to its climb speed first;
//   kClimbDeficit  >= 30 m below an older route: a deficit from the start of
//                  a climb that the aircraft, climbing at its limit, does not
//                  make up on a route planned at about that limit;
//   kTracking      less than that: tracking errors the clearance margin does
//                  not cover.
enum class Cause : std::uint8_t { kNone, kHold, kLateral, kClimbStart, kClimbDeficit, kTracking };
inline constexpr std::size_t kCauseCount = 6;
[[nodiscard]] const char* to_string(Cause c) noexcept;
[[nodiscard]] Cause cause_of(const PolicyOutcome& o) noexcept;

// The offline policy ("design-point", "generic") that flew the mission to
// the goal with the clearance kept and above the stall - proof, on the
// simulator's truth, that a feasible route existed; nullptr when neither did.
[[nodiscard]] const char* feasible_witness(const MissionResult& r) noexcept;

// Missions where the engine-aware policy had a clearance violation, a ground
// contact or a stall (in mission order).
[[nodiscard]] std::vector<std::size_t> engine_aware_exceptions(const std::vector<MissionResult>& results);

// Up to `max` missions where the policies differ in safety (the engine-aware
// flight safe and at the goal, another one with a ground contact or a
// clearance violation), preferring different kinds of difference; then
// engine-aware exceptions, if any.
[[nodiscard]] std::vector<std::size_t> pick_examples(const std::vector<MissionResult>& results, std::size_t max = 4);

void write_campaign_json(const CampaignSetup& setup, const std::vector<MissionResult>& results, std::ostream& os);
void write_campaign_markdown(const CampaignSetup& setup, const std::vector<MissionResult>& results,
                             const CampaignRunInfo& run, const std::vector<std::size_t>& examples, std::ostream& os);

// The picture's scene: the rates and the example missions (flown again with
// traces; deterministic, so they are the campaign's flights).
[[nodiscard]] render::CampaignScene make_campaign_scene(const CampaignSetup& setup,
                                                        const std::vector<MissionResult>& results,
                                                        const std::vector<std::size_t>& examples);

}  // namespace sim_runner
