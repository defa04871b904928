#pragma once
// The onboard application: one deterministic step(now_ns) per control cycle.
//
//   firmware::App app;   // at namespace scope: large (holds the planner), static storage only
//   app.init(config, ports, &log_sink);       // once; validates everything
//   every cycle: app.step(clock.now_ns());    // never blocks, never allocates
//
// One step, in this order (docs/firmware.md has the details and the rates):
//  1. drain the bus: at most rx_frames_per_port frames per port (what is left
//     stays queued, the hit is counted); every frame goes to the
//     TelemetryMonitor; PLN_ROUTE_REQ / PLN_ROUTE_ACK on the TX port are
//     handled here (resend on request; on a non-ACCEPTED ACK resend up to
//     max_ack_resends times, then report it in the heartbeat);
//  2. telemetry.update(now);
//  3. limits from the live values (compute_limits on the FlightCondition
//     built from fresh telemetry, the TAS low-pass filtered, the mass from
//     the fuel on board, the engine health factor of the last power
//     measurement held, capped at 1, while none arrives), or the profile's
//     fallback when telemetry is degraded; converted to planner limits;
//  4. replan decision (start of flight, new goal, limits beyond the
//     hysteresis relative to the active route's, the remaining route breaks
//     the current limits, fallback entered or left, REPLAN_NOW); limits-based
//     reasons wait until the inputs behind the limits have been stable for
//     inputs_settle_ns; nothing is planned without nav, goal, usable limits
//     or a working TX port, nor (except on events) within l_min of the goal;
//     after a failed plan the last valid route stays in force and the next
//     attempt waits for the next change (or the slow retry timer);
//  5. planning, time-sliced: planner.step(plan_ops_per_step) per step, from
//     the nav position and heading to the goal, roadmap reused; the inputs are
//     frozen at begin(), so the route does not depend on the slicing;
//  6. a finished plan is checked with the independent route checker and
//     swapped in (double buffer: the new route is complete before the active
//     index flips), gets a new route id, and is sent (HDR [ORIGIN] WP.. END)
//     and re-broadcast every route_rebroadcast_ns;
//  7. PLN_LIMITS_A / _B at their table periods and at once on a new limits
//     epoch, PLN_HEARTBEAT at 1 Hz. Periodic frames are latest-value data: a
//     kRetryLater is dropped and counted (note_tx_dropped); route frames go
//     through the RouteTransmitter (retry with backoff).
//
// Cost of one step: O(frames drained) decode work, one update() of the
// monitor, one compute_limits() (a few microseconds on the host), at most
// plan_ops_per_step planner operations, at most one route check (only when
// a plan finishes or every violation_check_period_ns), a few frame encodes.
// Counted (tests/timing/budgets.txt): a steady step ~71 k instructions on
// x86-64 and ~88 k on the Cortex-M7, one with a 10 000-op planner slice
// ~640 k and ~770 k (docs/timing.md).
// No heap, no exceptions, no clock reads: time is the now_ns argument.
#include <cstddef>
#include <cstdint>
#include <span>

#include "perf_model/flight_limits.hpp"
#include "engine_monitor/telemetry_monitor.hpp"
#include "firmware/app_types.hpp"
#include "firmware/bus_monitor.hpp"
#include "firmware/config.hpp"
#include "firmware/engine_out.hpp"
#include "firmware/limits_tracker.hpp"
#include "firmware/log.hpp"
#include "firmware/logger.hpp"
#include "firmware/mission_inputs.hpp"
#include "firmware/port_set.hpp"
#include "firmware/publisher.hpp"
#include "firmware/replan_decision.hpp"
#include "firmware/replan_policy.hpp"
#include "firmware/route_commands.hpp"
#include "firmware/route_sender.hpp"
#include "firmware/route_session.hpp"
#include "hal/can_port.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "planner/route_checker.hpp"

namespace firmware {

// The application is a coordinator of units, each with its own header:
//   LimitsTracker   limits from telemetry, live/fallback, settled inputs, the epoch
//   MissionInputs   nav state and goal
//   ReplanDecision  whether and why to plan (references, events, violation checks)
//   RouteSession    planner, plan in progress, check, retry policy, route in force
//   RouteSender     route transfer, REQ/ACK handling, re-broadcast
//   RouteCommands   PLN_ROUTE_REQ / _ACK decoding and de-duplication
//   BusMonitor      controller states per port
//   Publisher       LIMITS_A/_B and the heartbeat
//   EngineOut       engine failure detection and the glide to a landing site
// App owns them, runs the stages in order and computes state and health.
// While the engine is out (EngineOut::active()) the replan decision is not
// run: the glide routes replace the mission's.
class App {
 public:
  App() noexcept = default;
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  // Validates `cfg` and the ports, resets every state and counter, resets the
  // planner (the roadmap is built by the first plan). `ports[i]` is telemetry
  // port i; they must outlive the App. `log` may be null. The first step()
  // defines uptime 0.
  [[nodiscard]] InitStatus init(const AppConfig& cfg, std::span<hal::CanPort* const> ports,
                                LogSink* log = nullptr) noexcept;

  // One control cycle at monotonic time `now_ns` (a smaller value than the
  // last is counted and replaced by the last).
  StepResult step(std::uint64_t now_ns) noexcept;

  // Only stage 1 of step(): drain the ports (bounded) into the monitor and
  // handle route commands. For an event loop that reads when the CAN fd is
  // readable; step() does the same at its start.
  StepResult service_rx(std::uint64_t now_ns) noexcept;

  // ---- status (tests, logs, the Linux summary) ----------------------------
  [[nodiscard]] bool configured() const noexcept { return configured_; }
  [[nodiscard]] hal::native::PlannerState state() const noexcept { return state_; }
  [[nodiscard]] hal::native::NodeHealth health() const noexcept { return health_; }
  [[nodiscard]] const perf_model::FlightLimits& flight_limits() const noexcept { return limits_.flight_limits(); }
  [[nodiscard]] const planner::Limits& planner_limits() const noexcept { return limits_.planner_limits(); }
  [[nodiscard]] bool limits_usable() const noexcept { return limits_.usable(); }
  [[nodiscard]] LimitsMode limits_mode() const noexcept { return limits_.mode(); }
  [[nodiscard]] std::uint8_t limits_epoch() const noexcept { return limits_.epoch(); }
  [[nodiscard]] double filtered_tas_mps() const noexcept { return limits_.filtered_tas_mps(); }
  [[nodiscard]] const ActiveRoute& active_route() const noexcept { return session_.active(); }
  [[nodiscard]] bool holding_last_route() const noexcept { return session_.no_solution() && session_.active().valid; }
  [[nodiscard]] bool no_solution() const noexcept { return session_.no_solution(); }
  [[nodiscard]] bool planning() const noexcept { return session_.planning(); }
  // True once the inputs behind the limits have been stable for inputs_settle_ns.
  [[nodiscard]] bool inputs_settled() const noexcept {
    return last_now_ns_ - limits_.inputs_since_ns() >= cfg_.inputs_settle_ns;
  }
  [[nodiscard]] bool route_acknowledged() const noexcept { return sender_.acknowledged(); }
  [[nodiscard]] bool route_rejected() const noexcept { return sender_.given_up(); }
  [[nodiscard]] bool has_goal() const noexcept { return mission_.has_goal(); }
  // Within one minimum segment of the goal: only a new goal or REPLAN_NOW plan.
  [[nodiscard]] bool near_goal() const noexcept { return decision_.near_goal(); }
  [[nodiscard]] const planner::Vec3& goal_m() const noexcept { return mission_.goal_m(); }
  [[nodiscard]] const AppCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const engine_monitor::TelemetryMonitor& telemetry() const noexcept { return telemetry_; }
  [[nodiscard]] const hal::native::RouteTxCounters& route_tx_counters() const noexcept { return sender_.tx_counters(); }
  // Rejected or lost input frames so far (telemetry CRC, DLC, counter gaps,
  // duplicates, transfer/decode/range rejections, error frames) plus invalid
  // route commands: a rise since the last heartbeat makes its Health WARNING.
  [[nodiscard]] std::uint64_t input_fault_count() const noexcept { return input_faults(); }
  // Content of the last heartbeat handed to the port (whatever its answer).
  [[nodiscard]] const hal::native::PlnHeartbeat& last_heartbeat() const noexcept { return publisher_.last_heartbeat(); }
  [[nodiscard]] const hal::native::PlnLimitsA& last_limits_a() const noexcept { return publisher_.last_limits_a(); }
  [[nodiscard]] const hal::native::PlnLimitsB& last_limits_b() const noexcept { return publisher_.last_limits_b(); }
  [[nodiscard]] const AppConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] const AppPlanner& route_planner() const noexcept { return session_.route_planner(); }
  [[nodiscard]] std::uint64_t log_suppressed() const noexcept { return log_.total_suppressed(); }
  [[nodiscard]] std::uint64_t uptime_ns() const noexcept { return last_now_ns_ - t0_ns_; }
  // Engine out: detection state, the glide performance and the last glide plan.
  [[nodiscard]] const EngineOut& engine_out() const noexcept { return engine_out_; }

 private:
  void engine_out_step(std::uint64_t now_ns) noexcept;
  [[nodiscard]] perf_model::FlightCondition glide_condition() const noexcept;
  void drain(std::uint64_t now_ns) noexcept;
  void on_command(const RouteCommand& cmd, std::uint64_t now_ns) noexcept;
  void decide_and_plan(std::uint64_t now_ns) noexcept;
  void update_state() noexcept;
  void publish(std::uint64_t now_ns) noexcept;
  void reset_runtime() noexcept;
  [[nodiscard]] std::uint64_t advance_clock(std::uint64_t now_ns) noexcept;
  [[nodiscard]] std::uint64_t input_faults() const noexcept;

  bool configured_ = false;
  AppConfig cfg_{};
  PortSet ports_{};
  Logger log_{};
  engine_monitor::TelemetryMonitor telemetry_{};

  LimitsTracker limits_{};
  MissionInputs mission_{};
  ReplanDecision decision_{};
  RouteSession session_{};
  RouteSender sender_{};
  RouteCommands commands_{};
  BusMonitor bus_{};
  Publisher publisher_{};
  EngineOut engine_out_{};

  // time
  bool started_ = false;
  std::uint64_t t0_ns_ = 0;
  std::uint64_t last_now_ns_ = 0;

  hal::native::PlannerState state_ = hal::native::PlannerState::kInit;
  hal::native::NodeHealth health_ = hal::native::NodeHealth::kOk;
  AppCounters counters_{};
};

}  // namespace firmware
