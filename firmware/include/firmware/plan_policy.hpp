#pragma once
// The plan retry policy: what to do when a plan finds no route, in one place
// for the onboard application and for offline use (uav-plan).
//
// A 300-node roadmap misses routes that exist (docs/firmware.md). When a plan
// fails and nothing else saves the flight, the same query is tried again at
// once on other roadmaps: planner seed + 1, + 2, ... (deterministic), up to
// max_reseeds per plan, skipping the roadmap the plan began on. A roadmap
// that finds a route is kept for later plans; when every retry fails, the
// configured roadmap (offset 0) is restored, so later plans start where a
// run without retries would be and the retries only add.
//
//   RoadmapRetryPolicy policy;  policy.configure(2);
//   policy.begin_plan();                         // a plan begins on policy.offset()
//   ... the plan failed:
//   std::uint16_t off;
//   if (policy.next_roadmap(off) && apply_roadmap(planner, world, cfg, off)) {
//     policy.on_retry(off);  planner.begin(query, limits);  ...
//   } else {
//     if (policy.offset() != 0U) { (void)apply_roadmap(planner, world, cfg, 0); policy.on_restored(); }
//     ... no route
//   }
// O(1) per call; apply_roadmap is one planner reset (O(1): the roadmap is
// built by the next plan). No heap.
#include <cstdint>

#include "planner/types.hpp"

namespace firmware {

class RoadmapRetryPolicy {
 public:
  void configure(std::uint8_t max_reseeds) noexcept {
    max_reseeds_ = max_reseeds;
    reset();
  }
  // Back to the configured roadmap (the planner was reset onto it).
  void reset() noexcept {
    offset_ = 0;
    plan_offset_ = 0;
    retries_ = 0;
  }
  // A new plan (not a retry) begins on the current roadmap.
  void begin_plan() noexcept {
    retries_ = 0;
    plan_offset_ = offset_;
  }
  // After a failed attempt: the roadmap offset to try next (0..max_reseeds,
  // in that order, without the one the plan began on); false when this
  // plan's retries are used up.
  [[nodiscard]] bool next_roadmap(std::uint16_t& offset) const noexcept {
    if (retries_ >= max_reseeds_) {
      return false;
    }
    const std::uint16_t n = retries_;
    offset = static_cast<std::uint16_t>(n < plan_offset_ ? n : n + 1U);
    return true;
  }
  // The planner now uses roadmap `offset` for a retry of the current plan.
  void on_retry(std::uint16_t offset) noexcept {
    offset_ = offset;
    ++retries_;
  }
  // The planner was reset onto the configured roadmap after the retries failed.
  void on_restored() noexcept { offset_ = 0; }

  [[nodiscard]] std::uint16_t offset() const noexcept { return offset_; }  // roadmap in use: seed + this
  [[nodiscard]] std::uint8_t retries() const noexcept { return retries_; }  // of the current plan
  [[nodiscard]] std::uint8_t max_reseeds() const noexcept { return max_reseeds_; }

 private:
  std::uint8_t max_reseeds_ = 2;
  std::uint16_t offset_ = 0;       // the planner's roadmap: configured seed + this
  std::uint16_t plan_offset_ = 0;  // ... when the current plan began
  std::uint8_t retries_ = 0;       // other roadmaps tried for the current plan
};

// Resets `planner` onto roadmap `offset` (configured seed + offset); the
// roadmap is built by its next plan. False when the planner refuses the
// world or configuration (cannot happen for ones it accepted before).
template <class PlannerT, class WorldT>
[[nodiscard]] bool apply_roadmap(PlannerT& planner, const WorldT& world, const planner::PlannerConfig& configured,
                                 std::uint16_t offset) noexcept {
  planner::PlannerConfig pc = configured;
  pc.seed = configured.seed + offset;
  return planner.reset(world, pc) == planner::PlanStatus::kNotStarted;  // reset()'s success
}

}  // namespace firmware
