#pragma once
// Engine out, one unit of the onboard application (issue 11): detection of
// an engine failure from the telemetry, and the glide to a landing site.
//
// Detection. Three indications, each from fresh telemetry only:
//   (a) the engine state is STOPPED or FAULT (ENG_FAST.EngineState);
//   (b) the engine speed is below out_rpm (ENG_FAST.EngineSpeed);
//   (c) the available power is below out_power_fraction of what the model
//       gives the healthy engine here (ENG_AUX.MaxAvailablePower vs P0 x lapse).
// The engine is out when at least two of them hold without a break for
// confirm_ns. One indication alone (a failed sensor, a bad frame) or a
// shorter episode (a spurious reading) is not an engine failure: it is
// counted (evidence_rejected) and nothing changes. A partial power loss
// keeps the engine running with most of its speed and power: none of the
// indications, so the application replans under the reduced limits as
// before. While the engine is out, the engine running again (state RUNNING,
// speed >= out_rpm, power >= restart_power_fraction of the model's) for
// restart_ns is a restart: the mode ends and normal planning resumes (with a
// replan, reason kEngineRestored).
//
// The mode. In the step that confirms the failure the glide performance
// (perf_model::glide_performance: live pressure, temperature and mass)
// and the glide route (glide::plan_glide: from the nav position and track,
// with the wind estimate, zero when there is none) are computed and handed
// to the route session as an emergency route, so the route transfer starts
// in that same step. Every replan_period_ns the glide is planned again from
// where the aircraft is (wind, drift), keeping the chosen approach while it
// still has a margin; within hold_distance_m of the gate the route is held.
// Between replans the unit follows the aircraft along the route in force
// (the leg it flies: the next one from within the fly-by distance of a
// leg's end, as an autopilot switches) and judges the route every
// replan_period_ns: it is replanned only when it would reach its gate more
// than replan_low_m low or replan_high_m high, or the aircraft is more
// than off_route_m off its leg (a route replanned every period would restart
// its orbits and turns before they are flown).
// The heartbeat says ENGINE_OUT; PLN_LIMITS_B's planning airspeed is the
// best-glide speed.
//
// Cost of a step: O(1) for the detection; a glide plan when one is due
// (glide_planner.hpp: bounded, counted). No heap.
#include <cstdint>

#include "perf_model/glide_performance.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "firmware/app_types.hpp"
#include "firmware/logger.hpp"
#include "glide/glide_planner.hpp"

namespace firmware {

class RouteSession;


class EngineOut {
 public:
  void reset(const AppConfig& cfg, AppCounters& counters, Logger& log) noexcept;

  // Detection, every step (after the telemetry update). Returns true in the
  // step the failure is confirmed.
  [[nodiscard]] bool detect(const engine_monitor::TelemetryState& s, std::uint64_t now_ns) noexcept;
  // Detection of a restart while the mode is active; true in the step it is confirmed.
  [[nodiscard]] bool detect_restart(const engine_monitor::TelemetryState& s, std::uint64_t now_ns) noexcept;

  // Plans the glide now (if due, or `force`) and hands the route to the
  // session. `condition` carries the live pressure, temperature and mass.
  void plan(const engine_monitor::TelemetryState& s, const perf_model::FlightCondition& condition,
            RouteSession& session, std::uint8_t epoch, bool force, std::uint64_t now_ns) noexcept;

  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] std::uint64_t detected_ns() const noexcept { return detected_ns_; }
  [[nodiscard]] bool has_plan() const noexcept { return has_plan_; }
  [[nodiscard]] const glide::GlidePlan& last_plan() const noexcept { return plan_; }
  // The first glide plan, made in the step of the detection (footprint, route).
  [[nodiscard]] bool has_detection_plan() const noexcept { return has_detection_plan_; }
  [[nodiscard]] const glide::GlidePlan& detection_plan() const noexcept { return detection_plan_; }
  // What that plan was made from (for an offline check of it).
  [[nodiscard]] const glide::GlideModel& detection_model() const noexcept { return detection_model_; }
  [[nodiscard]] const glide::GlideState& detection_state() const noexcept { return detection_state_; }
  [[nodiscard]] const perf_model::GlidePerformance& performance() const noexcept { return perf_; }
  // The best-glide speed to publish as the planning airspeed (NaN before a plan).
  [[nodiscard]] double glide_speed_mps() const noexcept;
  // The approach of the route in force: a site (false: off-field or none).
  [[nodiscard]] bool site_route() const noexcept {
    return has_plan_ && plan_.status == glide::GlideStatus::kSiteRoute;
  }
  // The leg of the route in force the aircraft flies (its first point's index).
  [[nodiscard]] std::size_t route_leg() const noexcept { return leg_; }

 private:
  // Follows the aircraft along the route in force: leg_ and the distance off it.
  void track(const engine_monitor::TelemetryState& s) noexcept;
  // The glide model a plan made now uses: perf_'s, and the radius of the
  // first turn as flown at the present true airspeed when that is above
  // best glide. O(1).
  [[nodiscard]] glide::GlideModel glide_model(const engine_monitor::TelemetryState& s) const noexcept;
  // How many of the three indications hold, and how many could be judged.
  void indications(const engine_monitor::TelemetryState& s, int& out, int& running) const noexcept;

  const AppConfig* cfg_ = nullptr;
  AppCounters* counters_ = nullptr;
  Logger* log_ = nullptr;
  bool active_ = false;
  bool evidence_ = false;  // two indications now
  std::uint64_t evidence_since_ns_ = 0;
  bool running_ = false;   // running again (while active)
  std::uint64_t running_since_ns_ = 0;
  std::uint64_t detected_ns_ = 0;
  bool has_plan_ = false;
  std::uint64_t last_plan_ns_ = 0;
  bool holding_ = false;
  // The glide has been below the world's clearance (navigation, every
  // step): no site route from then on, since no gate reached after that
  // kept the clearance before it (issue 11: "never below the required
  // clearance before the gate"); the off-field choice is reported.
  bool below_clearance_ = false;
  std::size_t leg_ = 0;       // of plan_.route
  double off_leg_m = 0.0;     // the aircraft's distance from that leg
  perf_model::GlidePerformance perf_{};
  glide::GlidePlan plan_{};
  glide::GlidePlan scratch_{};
  glide::GlideWorkspace ws_{};
  bool has_detection_plan_ = false;
  glide::GlidePlan detection_plan_{};
  glide::GlideModel detection_model_{};
  glide::GlideState detection_state_{};
};

}  // namespace firmware
