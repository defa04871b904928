// Navigation state and mission goal from the telemetry.
#include "firmware/mission_inputs.hpp"

#include "detmath/detmath.hpp"

namespace firmware {

namespace {
using detmath::kPi;
}  // namespace

void MissionInputs::reset(const AppConfig& cfg, Logger& log) noexcept {
  log_ = &log;
  nav_ok_ = false;
  position_m_ = planner::Vec3{};
  heading_ccw_rad_ = 0.0;
  has_goal_ = cfg.has_default_goal;
  goal_from_bus_ = false;
  goal_m_ = cfg.default_goal_m;
  goal_id_ = 0;
}

bool MissionInputs::update(const engine_monitor::TelemetryMonitor& telemetry, std::uint64_t now_ns) noexcept {
  using engine_monitor::Quantity;
  const engine_monitor::TelemetryState& s = telemetry.state();
  nav_ok_ = s.fresh(Quantity::kPosition) && s.fresh(Quantity::kHeading);
  if (nav_ok_) {
    position_m_ = planner::Vec3(s.position_enu_m[0], s.position_enu_m[1], s.position_enu_m[2]);
    // Bus: ground track clockwise from north. Planner: counter-clockwise from +x (east).
    double h = 0.5 * kPi - s.heading_rad;
    h = h > kPi ? h - 2.0 * kPi : (h <= -kPi ? h + 2.0 * kPi : h);
    heading_ccw_rad_ = h;
  }
  if (!s.fresh(Quantity::kGoal)) {
    return false;  // the last goal (bus or default) stays in force
  }
  const planner::Vec3 g(s.goal_enu_m[0], s.goal_enu_m[1], s.goal_enu_m[2]);
  const bool changed = !has_goal_ || !(g == goal_m_) || (goal_from_bus_ && s.goal_id != goal_id_);
  const bool had_goal = has_goal_;
  goal_from_bus_ = true;
  goal_id_ = s.goal_id;
  if (!changed) {
    return false;
  }
  goal_m_ = g;
  has_goal_ = true;
  if (log_->begin(LogLevel::kInfo, LogEvent::kGoal, now_ns)) {
    log_->text()
        .str("goal ")
        .u64(goal_id_)
        .str(": [")
        .fixed(g.x(), 1)
        .str(", ")
        .fixed(g.y(), 1)
        .str(", ")
        .fixed(g.z(), 1)
        .str("] m");
    log_->commit();
  }
  return had_goal;
}

}  // namespace firmware
