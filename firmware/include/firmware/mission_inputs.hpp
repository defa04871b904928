#pragma once
// Navigation and goal, one unit of the onboard application: the aircraft's
// position and heading (both fresh, converted to the planner's convention)
// and the mission goal (the scenario's default until the bus sends one; the
// latest bus goal stays in force after its frames go stale).
//
//   inputs.reset(cfg, log);                  // init
//   if (inputs.update(telemetry, now_ns))    // every step; true = a new goal replaced a known one
//     decision.latch(replan_reason::kNewGoal);
// O(1), no heap.
#include <cstdint>

#include "engine_monitor/telemetry_monitor.hpp"
#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "planner/vec3.hpp"

namespace firmware {

class MissionInputs {
 public:
  void reset(const AppConfig& cfg, Logger& log) noexcept;
  // Returns true when the goal changed while one was already known (a
  // NEW_GOAL event); the first goal is not an event.
  [[nodiscard]] bool update(const engine_monitor::TelemetryMonitor& telemetry, std::uint64_t now_ns) noexcept;

  [[nodiscard]] bool nav_ok() const noexcept { return nav_ok_; }
  [[nodiscard]] const planner::Vec3& position_m() const noexcept { return position_m_; }
  [[nodiscard]] double heading_ccw_rad() const noexcept { return heading_ccw_rad_; }  // planner convention
  [[nodiscard]] bool has_goal() const noexcept { return has_goal_; }
  [[nodiscard]] const planner::Vec3& goal_m() const noexcept { return goal_m_; }

 private:
  Logger* log_ = nullptr;
  bool nav_ok_ = false;
  planner::Vec3 position_m_{};
  double heading_ccw_rad_ = 0.0;
  bool has_goal_ = false;
  bool goal_from_bus_ = false;
  planner::Vec3 goal_m_{};
  std::uint32_t goal_id_ = 0;
};

}  // namespace firmware
