#pragma once
// The simulator's side of the bus (host code): truth models, aircraft and
// guidance, the simulated autopilot (route receiver, ACK/REQ), the
// publishers of engine, air-data, airspeed, navigation, fuel and mission-goal
// frames, the consumers of limits and heartbeats, fault injection, and the
// run summary. One object, attached to one hal::CanPort (a VirtualPort in
// lockstep, the SocketCAN port on a real vcan).
//
// Time: step(now_ns) is called with a non-decreasing clock. The first call
// is mission time 0. Physics advances in fixed steps of physics_step_ns
// (default 20 ms) up to now; frames are then received, due periodic frames
// published (each message at its nominal period from the protocol table,
// with its own rolling counter, staggered by publish.stagger_ns per message),
// and fault generators run. Frames carry the latest physics state (zero-order
// hold). next_wakeup_ns() tells an event-driven runner when something is due.
//
// Construction allocates (history buffers, route storage); step() does not.
// The same config, seed and input frames give the same output frames, in the
// same order, bit for bit.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "hal/can_port.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "sim_bus/air_data.hpp"
#include "sim_bus/aircraft.hpp"
#include "sim_bus/atmosphere.hpp"
#include "sim_bus/engine.hpp"
#include "sim_bus/faults.hpp"
#include "sim_bus/guidance.hpp"
#include "sim_bus/rng.hpp"
#include "sim_bus/virtual_bus.hpp"
#include "sim_bus/world.hpp"

namespace sim_bus {

// How the autopilot chooses its airspeed when the planner publishes none.
//   kFixed:          cruise.speed_mps always;
//   kFractionOfVmax: k * v_max(now) with k = speed_mps / v_max(design point),
//                    both evaluated on the simulator's truth models.
enum class CruisePolicy : std::uint8_t { kFixed, kFractionOfVmax };

struct CruiseConfig {
  CruisePolicy policy = CruisePolicy::kFractionOfVmax;
  double speed_mps = 50.865853;
  double design_altitude_m = 1000.0;
  double design_isa_offset_k = 0.0;
  bool use_planning_airspeed = true;  // fly PLN_LIMITS_B.PlanningAirspeed while it is fresh
};

struct StartState {
  double e_m = 0.0;
  double n_m = 0.0;
  double u_m = 500.0;
  double heading_rad = NAN;   // NaN: towards the goal
  double airspeed_mps = 0.0;  // 0: the cruise command at the start
};

struct GoalPoint {
  double e_m = 0.0;
  double n_m = 0.0;
  double u_m = 0.0;
  std::uint8_t goal_id = 1;
};

struct PublishConfig {
  std::uint16_t id_base = hal::native::kDefaultIdBase;
  std::uint64_t stagger_ns = 2'000'000;  // message k starts k * stagger (mod its period) after t0
  hal::native::PowerSource power_source = hal::native::PowerSource::kMeasured;
  hal::native::OatSource oat_source = hal::native::OatSource::kExternalProbe;
  hal::native::FuelSource fuel_source = hal::native::FuelSource::kFlowIntegrated;
  double fuel_low_fraction = 0.15;  // FuelLow below this share of the take-off fuel
};

// A landing site as the simulator knows it (truth; the scenario's sites).
struct SiteTruth {
  std::string name;
  double e_m = 0.0;
  double n_m = 0.0;
  double elevation_m = 0.0;
  bool has_heading = false;  // a runway (either end); a field has none
  double heading_rad = 0.0;
};

// How the end of an emergency (engine-out) route is judged: the gate is the
// route's last waypoint (its height the one required there); the aircraft,
// on the route's last leg (the final), crosses the gate's plane
// (perpendicular to that leg) within
// gate_lateral_tolerance_m of the final course line and between
// gate_low_tolerance_m below and gate_high_tolerance_m above that height;
// and a truth site lies ahead (its touchdown point 300 m to 3 km from the
// gate, within 30 deg of the last leg's course; a runway's on its axis
// within 10 deg): an off-field route has no gate to reach.
struct GateConfig {
  double lateral_tolerance_m = 150.0;
  double low_tolerance_m = 30.0;
  double high_tolerance_m = 150.0;
};

struct AutopilotConfig {
  std::uint64_t route_request_period_ns = 1'000'000'000;  // ROUTE_REQ while no route is active
  // Without a route the autopilot flies wings level at the start altitude;
  // after this long it enters a hold instead: a clockwise circle of
  // guidance.loiter_radius_m entered from where it is (centre to its right),
  // at the start altitude. 0 = never hold (fly on).
  std::uint64_t hold_after_ns = 10'000'000'000;
  bool check_limits = false;          // answer REJECTED_LIMITS to a route that breaks the fresh limits (not emergency routes)
  // Emergency (engine-out) routes are flown gliding: no thrust, the speed
  // (PLN_LIMITS_B.PlanningAirspeed, the best-glide speed) held by pitch, the
  // bank limited to this.
  double glide_bank_limit_deg = 30.0;
  GateConfig gate{};
  double limits_tolerance_deg = 0.05;  // slack of that check (signal quantisation)
  std::size_t max_frames_per_step = 2048;  // receive budget per step() call
};

struct SimConfig {
  std::uint64_t seed = 1;
  std::uint64_t physics_step_ns = 20'000'000;
  AirframeParams airframe{};
  EngineParams engine{};
  ControlConfig control{};
  GuidanceConfig guidance{};
  AtmosphereConfig atmosphere{};
  AirDataConfig air_data{};
  CruiseConfig cruise{};
  StartState start{};
  GoalPoint goal{};
  std::vector<Peak> peaks;
  std::vector<NoFlyZone> zones;
  std::vector<SiteTruth> sites;
  double clearance_m = 100.0;
  // Steady, uniform wind: the air mass's velocity over the ground. The
  // air-data computer reports it exactly (AIR_SPEED.WindEast/North).
  double wind_east_mps = 0.0;
  double wind_north_mps = 0.0;
  PublishConfig publish{};
  AutopilotConfig autopilot{};
  std::size_t history_capacity = 4096;  // records kept per history (limits, heartbeats, routes)
};

// Applies a schedule's truth options (seed, lapse law, inversion, pressure,
// air-data noise) to a config.
void apply_truth_options(SimConfig& cfg, const TruthOptions& truth);

// ---- summary -------------------------------------------------------------------
struct LimitsSample {
  std::uint64_t t_ns = 0;  // mission time
  hal::native::PlnLimitsA a{};
  hal::native::PlnLimitsB b{};
  bool has_b = false;
};

struct HeartbeatSample {
  std::uint64_t t_ns = 0;
  hal::native::PlnHeartbeat hb{};
};

struct RouteRecord {
  std::uint64_t t_ns = 0;
  std::uint8_t route_id = 0;
  std::uint8_t waypoints = 0;
  std::uint16_t crc16 = 0;
  double length_m = 0.0;           // 3-D length of the received polyline
  double declared_length_m = 0.0;  // HDR.RouteLength
  std::uint8_t limits_epoch = 0;
  hal::native::ReplanReason reason = hal::native::ReplanReason::kStartOfFlight;
  hal::native::RouteAckStatus ack = hal::native::RouteAckStatus::kRejectedOther;
  bool activated = false;  // became the active route (false: rejected or a re-broadcast)
};

// How a fault showed on the bus (bits).
enum Evidence : std::uint32_t {
  kEvidenceStale = 1U << 0,          // heartbeat Stale* flag of the message
  kEvidenceDegraded = 1U << 1,       // LIMITS_A Degraded / FALLBACK_TABLE
  kEvidenceCanError = 1U << 2,       // heartbeat CanErrorState not ERROR_ACTIVE
  kEvidenceRxDrop = 1U << 3,         // heartbeat RxDropSeen
  kEvidenceTxOverflow = 1U << 4,     // heartbeat TxOverflowSeen
  kEvidenceLimitsChanged = 1U << 5,  // new LimitsEpoch after the event
  kEvidenceReplan = 1U << 6,         // a route planned for LIMITS_CHANGED after the event
  kEvidenceRouteResent = 1U << 7,    // the planner sent a route again (missing / bad ACK)
};
[[nodiscard]] std::uint32_t expected_evidence(const FaultSpec& f) noexcept;

struct FaultRecord {
  FaultSpec spec{};
  bool started = false;
  bool ended = false;
  std::uint64_t started_ns = 0;  // mission time
  std::uint64_t ended_ns = 0;
  std::uint64_t frames_affected = 0;  // own frames suppressed, frozen, corrupted, NA'd, refused
  std::uint64_t frames_injected = 0;  // error / flood frames sent
  std::uint32_t evidence = 0;
  std::uint64_t first_evidence_ns = 0;
  bool seen = false;  // evidence & expected_evidence(spec) != 0
};

struct TrackingStats {
  double max_cross_track_m = 0.0;
  double mean_cross_track_m = 0.0;  // time average while a route is active, until the goal
  double max_vertical_m = 0.0;      // |z - z_ref|
  double mean_vertical_m = 0.0;
  double tracked_s = 0.0;
};

// The engine-out glide as flown (engine_failure faults and emergency routes).
struct GlideOutcome {
  bool engine_failed = false;
  double failed_at_s = NAN;
  bool emergency_route = false;       // an emergency route was flown
  double first_route_at_s = NAN;
  std::uint64_t routes = 0;           // emergency routes activated (replans included)
  bool gate_crossed = false;          // the aircraft crossed the last route's gate plane
  bool reached_gate = false;          // ... within the GateConfig tolerances
  double gate_crossed_at_s = NAN;
  double gate_lateral_error_m = NAN;  // signed, right of the final course positive
  double gate_height_error_m = NAN;   // above the gate's height positive
  double gate_e_m = NAN;              // the gate of the last emergency route
  double gate_n_m = NAN;
  double gate_u_m = NAN;
  std::string site;                   // the truth site nearest to the gate's course ("" when none within 3 km)
  double min_clearance_m = INFINITY;  // from the failure to the gate (or the ground)
  double min_clearance_at_s = NAN;
  bool ground_contact = false;
  double ground_at_s = NAN;
  double ground_e_m = NAN;
  double ground_n_m = NAN;
  bool ended = false;                 // gate crossed or ground: the glide is over
};

struct Summary {
  double mission_time_s = 0.0;
  std::uint64_t physics_steps = 0;
  bool goal_reached = false;
  double time_to_goal_s = NAN;
  TrackingStats tracking{};
  double min_clearance_m = INFINITY;  // altitude above terrain
  double min_clearance_at_s = 0.0;
  double min_clearance_e_m = 0.0;
  double min_clearance_n_m = 0.0;
  double time_below_clearance_s = 0.0;  // closer to the terrain than the required clearance
  double time_in_no_fly_s = 0.0;
  bool terrain_impact = false;
  double fuel_used_kg = 0.0;
  double final_mass_kg = 0.0;
  double final_airspeed_mps = 0.0;

  std::uint64_t routes_accepted = 0;   // ACCEPTED transfers (incl. re-broadcasts)
  std::uint64_t routes_activated = 0;  // distinct routes flown
  std::uint64_t replans = 0;           // routes activated after the first
  std::uint64_t route_rebroadcasts = 0;
  std::uint64_t routes_rejected = 0;   // any other ACK status
  std::uint64_t acks_sent = 0;
  std::uint64_t route_requests_sent = 0;
  std::uint64_t limits_frames = 0;
  std::uint64_t heartbeat_frames = 0;
  std::uint64_t bad_frames = 0;      // planner frames that failed DLC/CRC/range checks
  std::uint64_t foreign_frames = 0;  // frames not of the native block
  std::uint64_t error_frames = 0;
  std::uint64_t rx_budget_hits = 0;
  std::uint64_t history_dropped = 0;
  std::array<std::uint64_t, hal::native::kMessageCount> frames_sent{};
  std::uint64_t tx_not_sent = 0;  // own frames the port refused (retry later / failed)
  hal::native::PlnHeartbeat last_heartbeat{};
  std::uint32_t heartbeat_flags_seen = 0;  // Evidence bits seen in any heartbeat
  std::uint8_t worst_can_error_state = 0;  // over all heartbeats

  std::vector<RouteRecord> routes;
  std::vector<LimitsSample> limits;          // on every change of content
  std::vector<HeartbeatSample> heartbeats;   // on every change of state or flags
  std::vector<FaultRecord> faults;
  GlideOutcome glide{};
};

// ---- the simulation ---------------------------------------------------------------
class Simulation final : private TxFaultHook {
 public:
  // Throws std::invalid_argument naming the bad part of the config.
  Simulation(const SimConfig& cfg, hal::CanPort& port);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;
  ~Simulation();

  // Faults to inject (times are mission times; call it before the first
  // step()); `planner_port` (lockstep only) is the planner's VirtualPort for
  // controller bus-off and TX refusals; without it bus-off is signalled by
  // error frames. Replaces an earlier schedule. Throws std::invalid_argument
  // for an invalid fault, or tx_busy without a port.
  void set_fault_schedule(const FaultSchedule& schedule, VirtualPort* planner_port = nullptr);

  void step(std::uint64_t now_ns) noexcept;
  [[nodiscard]] std::uint64_t next_wakeup_ns() const noexcept;

  [[nodiscard]] const Summary& summary() const noexcept { return summary_; }
  [[nodiscard]] const SimConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] const AircraftState& aircraft() const noexcept { return aircraft_.state(); }
  [[nodiscard]] const PerformanceNow& performance() const noexcept { return aircraft_.performance(); }
  [[nodiscard]] const PistonEngine& engine() const noexcept { return engine_; }
  [[nodiscard]] const Atmosphere& atmosphere() const noexcept { return atmosphere_; }
  [[nodiscard]] const RouteFollower& follower() const noexcept { return follower_; }
  [[nodiscard]] const World& world() const noexcept { return world_; }
  [[nodiscard]] double commanded_speed_mps() const noexcept { return speed_cmd_mps_; }
  [[nodiscard]] double cruise_fraction_k() const noexcept { return cruise_k_; }
  [[nodiscard]] bool goal_reached() const noexcept { return summary_.goal_reached; }
  // In the no-route hold (circling; see AutopilotConfig::hold_after_ns).
  [[nodiscard]] bool holding() const noexcept { return holding_ && !follower_.has_route(); }
  // Flying an emergency (engine-out) route: gliding.
  [[nodiscard]] bool gliding() const noexcept { return glide_mode_; }
  [[nodiscard]] std::uint64_t mission_time_ns() const noexcept { return started_ ? last_now_ns_ - t0_ns_ : 0; }
  [[nodiscard]] const hal::native::Codec& codec() const noexcept { return codec_; }

 private:
  struct Publisher {
    hal::native::MsgId msg = hal::native::MsgId::kEngFast;
    std::uint64_t period_ns = 0;
    std::uint64_t next_due_ns = 0;
  };
  struct FaultRuntime {
    std::uint64_t next_emit_ns = 0;
    std::uint64_t frame_count = 0;
    bool active = false;
  };

  hal::TxStatus before_send(const hal::CanFrame& frame, std::uint64_t now_ns) noexcept override;

  void physics_step() noexcept;
  void apply_truth_faults(std::uint64_t mission_ns) noexcept;
  void apply_bus_faults(std::uint64_t now_ns) noexcept;
  void run_generators(std::uint64_t now_ns) noexcept;
  void emit_due(std::size_t i, std::uint64_t now_ns) noexcept;
  // A bus-off fault r begins (entering) or ends: the planner's VirtualPort goes
  // bus-off or restarts; on any other port the simulator sends the error frame
  // (counted as injected by r).
  void bus_off_edge(FaultRecord& r, bool entering) noexcept;
  void update_cruise_command() noexcept;
  void receive_all(std::uint64_t now_ns) noexcept;
  void on_route_decision(std::uint64_t now_ns) noexcept;
  void on_limits(const hal::CanFrame& f, hal::native::MsgId id, std::uint64_t now_ns) noexcept;
  void on_heartbeat(const hal::CanFrame& f, std::uint64_t now_ns) noexcept;
  void publish_due(std::uint64_t now_ns) noexcept;
  bool build_frame(hal::native::MsgId m, std::uint8_t counter, hal::CanFrame& f) noexcept;
  // Sends one of our messages (periodic, or the pending ACK / REQ) with the
  // message faults applied.
  void send_own(hal::native::MsgId m, std::uint64_t now_ns) noexcept;
  bool route_breaks_limits(const SimRoute& r) const noexcept;
  void note_evidence(std::uint32_t bits, std::uint64_t mission_ns) noexcept;
  void record_limits(std::uint64_t mission_ns) noexcept;
  void observe_glide(double mission_s, double clearance) noexcept;

  SimConfig cfg_;
  hal::CanPort* port_;
  VirtualPort* planner_port_ = nullptr;
  hal::native::Codec codec_{};
  hal::native::TxCounters tx_counters_{};
  Atmosphere atmosphere_{};
  PistonEngine engine_{};
  Aircraft aircraft_{};
  AirDataSensor air_data_{};
  RouteFollower follower_{};
  World world_{};
  Xoshiro256 fault_rng_{1};
  hal::native::RouteAssembler<hal::native::kMaxWireRouteWaypoints> assembler_;
  SimRoute route_buf_{};

  bool started_ = false;
  std::uint64_t t0_ns_ = 0;
  std::uint64_t phys_ns_ = 0;  // absolute clock time of the physics state
  std::uint64_t last_now_ns_ = 0;
  std::uint64_t steps_since_cruise_ = 0;
  double speed_cmd_mps_ = 0.0;
  double cruise_k_ = 1.0;
  double fuel_at_start_kg_ = 0.0;
  std::uint64_t next_route_request_ns_ = 0;
  bool route_active_ = false;
  bool holding_ = false;
  bool glide_mode_ = false;
  double glide_gate_along_prev_ = NAN;  // along-track position relative to the gate, last step
  RoutePoint hold_centre_{};
  std::uint8_t active_route_id_ = 0;
  std::uint16_t active_route_crc_ = 0;
  bool have_limits_a_ = false;
  bool have_limits_b_ = false;
  std::uint64_t limits_a_at_ns_ = 0;
  std::uint64_t limits_b_at_ns_ = 0;
  hal::native::PlnLimitsA limits_a_{};
  hal::native::PlnLimitsB limits_b_{};
  hal::native::PlnRouteAck pending_ack_{};
  hal::native::PlnRouteReq pending_req_{};
  AirDataSample last_air_sample_{};
  std::array<std::uint8_t, hal::native::kMessageCount> frozen_counter_{};
  std::array<bool, hal::native::kMessageCount> has_sent_{};
  bool have_heartbeat_ = false;
  double sum_xt_ = 0.0;
  double sum_vert_ = 0.0;

  std::array<Publisher, kPublishedMessages.size()> publishers_{};
  std::size_t n_publishers_ = 0;
  std::vector<FaultRuntime> fault_rt_;
  std::size_t tx_busy_fault_ = SIZE_MAX;

  Summary summary_{};
};

}  // namespace sim_bus
