// Human-readable names of the planner's enums (for logs and host tools).
#include "planner/route_checker.hpp"
#include "planner/sampler.hpp"
#include "planner/types.hpp"
#include "planner/world.hpp"

namespace planner {

const char* to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kOk: return "ok";
    case PlanStatus::kRunning: return "running";
    case PlanStatus::kNotStarted: return "not_started";
    case PlanStatus::kStartInvalid: return "start_invalid";
    case PlanStatus::kGoalInvalid: return "goal_invalid";
    case PlanStatus::kNoRoute: return "no_route";
    case PlanStatus::kCapacityExhausted: return "capacity_exhausted";
    case PlanStatus::kWorkBudgetExhausted: return "work_budget_exhausted";
    case PlanStatus::kInvalidLimits: return "invalid_limits";
    case PlanStatus::kInvalidWorld: return "invalid_world";
    case PlanStatus::kInvalidConfig: return "invalid_config";
  }
  return "unknown";
}

const char* to_string(SearchOutcome o) noexcept {
  switch (o) {
    case SearchOutcome::kRunning: return "running";
    case SearchOutcome::kFound: return "found";
    case SearchOutcome::kExhausted: return "exhausted";
    case SearchOutcome::kCapacity: return "capacity";
  }
  return "unknown";
}

const char* to_string(WorldStatus s) noexcept {
  switch (s) {
    case WorldStatus::kOk: return "ok";
    case WorldStatus::kCapacityExhausted: return "capacity_exhausted";
    case WorldStatus::kInvalidBox: return "invalid_box";
    case WorldStatus::kInvalidClearance: return "invalid_clearance";
    case WorldStatus::kInvalidPeak: return "invalid_peak";
    case WorldStatus::kInvalidNoFly: return "invalid_no_fly";
    case WorldStatus::kInvalidSite: return "invalid_landing_site";
    case WorldStatus::kSiteBelowTerrain: return "landing_site_below_terrain";
    case WorldStatus::kDuplicateSite: return "duplicate_landing_site";
  }
  return "unknown";
}

const char* to_string(PointFault f) noexcept {
  switch (f) {
    case PointFault::kNone: return "none";
    case PointFault::kNotFinite: return "not_finite";
    case PointFault::kOutsideBox: return "outside_box";
    case PointFault::kBelowClearance: return "below_clearance";
    case PointFault::kInNoFly: return "in_no_fly";
  }
  return "unknown";
}

const char* to_string(SamplerKind k) noexcept {
  switch (k) {
    case SamplerKind::kRandom: return "random";
    case SamplerKind::kHalton: return "halton";
  }
  return "unknown";
}

const char* violation_name(std::uint32_t single_flag) noexcept {
  switch (single_flag) {
    case kViolationNone: return "none";
    case kViolationTooFewPoints: return "too_few_points";
    case kViolationNotFinite: return "not_finite";
    case kViolationOutsideBox: return "outside_box";
    case kViolationClearance: return "clearance";
    case kViolationClearanceUnproven: return "clearance_unproven";
    case kViolationNoFly: return "no_fly";
    case kViolationClimb: return "climb";
    case kViolationTurn: return "turn";
    case kViolationStartTurn: return "start_turn";
    case kViolationSegmentShort: return "segment_short";
    case kViolationRange: return "range";
    case kViolationInvalidLimits: return "invalid_limits";
    case kViolationStartMismatch: return "start_mismatch";
    case kViolationGoalMismatch: return "goal_mismatch";
    case kViolationCapacity: return "capacity";
    default: return "unknown";
  }
}

}  // namespace planner
