#pragma once
// Scripted peer for the application tests (host code): the other nodes of
// the flight bus on one sim_bus::VirtualPort.
//  - engine ECU, air-data computer and autopilot as *senders*: every native
//    input message at its table period, encoded with the hal codec from a
//    Truth the test edits, each with its own rolling counter;
//  - fault injection per message (bad CRC, wrong DLC, counter gap, duplicate,
//    frozen counter, raw not-available values, message stopped), raw frames,
//    error frames and bus-off on the planner's own port (via the VirtualPort);
//  - the autopilot as *receiver*: route transfers through a hal RouteAssembler
//    (ACK with the decision, or a scripted rejection), REQ on demand, and a
//    record of the limits and heartbeats the planner published;
//  - optional kinematics: fly the accepted route at the planning airspeed.
//
// Its own atmosphere and engine lapse (ISA troposphere, corrected lapse (8))
// are written out here, not taken from engine_monitor, so that the truth the
// planner sees is produced independently of the model that interprets it.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/can_frame.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "sim_bus/virtual_bus.hpp"

namespace fwtest {

inline constexpr std::uint64_t kMs = 1'000'000ULL;
inline constexpr std::uint64_t kS = 1'000'000'000ULL;
inline constexpr double kPi = 3.14159265358979323846;

// ISA troposphere (docs/performance-model.md assumption A1), written independently of engine_monitor.
double isa_temperature_k(double altitude_m);
double isa_pressure_pa(double altitude_m);
// Full-throttle power of the corrected lapse (8): P0 (1.11 (p/p0) sqrt(T0/T) - 0.11).
double lapse_power_w(double power_sl_w, double pressure_pa, double temperature_k);

struct Truth {
  // engine
  double power_sl_w = 22000.0;  // P0 of the profile
  double health = 1.0;          // available = health * lapse power
  double engine_speed_rpm = 5200.0;
  double throttle_pct = 70.0;
  hal::native::EngineState engine_state = hal::native::EngineState::kRunning;
  hal::native::PowerSource power_source = hal::native::PowerSource::kMeasured;
  double cht_k = 450.0;
  double egt_k = 980.0;
  double oil_k = 370.0;
  double fuel_flow_cm3pm = 120.0;
  double fuel_kg = 4.4;
  hal::native::FuelSource fuel_source = hal::native::FuelSource::kGauged;
  // air (OAT = ISA + isa_offset_k at the current altitude)
  double isa_offset_k = 0.0;
  double tas_mps = 50.0;
  double wind_east_mps = 0.0;  // calm (AIR_SPEED.WindEast/North)
  double wind_north_mps = 0.0;
  // navigation (scenario frame: x east, y north, z up)
  double east_m = 2000.0;
  double north_m = 1000.0;
  double up_m = 500.0;
  double heading_deg = 45.0;  // clockwise from north
  hal::native::NavStatus nav_status = hal::native::NavStatus::kValid;
  // mission goal
  bool send_goal = true;
  double goal_east_m = 7000.0;
  double goal_north_m = 7000.0;
  double goal_up_m = 800.0;
  std::uint8_t goal_id = 1;
};

enum class Fault : std::uint8_t {
  kBadCrc,         // CRC byte flipped
  kWrongDlc,       // one byte short
  kCounterGap,     // counter jumps by 4 (3 frames "lost")
  kDuplicate,      // the frame is sent twice
  kFreezeCounter,  // the sender repeats its last frame (stuck task)
  kNotAvailable,   // every scaled value signal sent as its NA pattern
};

struct RouteSeen {
  hal::native::PlnRouteHdr header{};
  std::vector<hal::native::RouteWaypoint> waypoints;
  std::uint16_t crc16 = 0;
  std::uint64_t at_ns = 0;
};

class Peer {
 public:
  Peer(sim_bus::VirtualPort& port, std::uint16_t id_base = hal::native::kDefaultIdBase);

  Truth truth{};

  // ---- sender side
  void enable(hal::native::MsgId m, bool on);
  void enable_all(bool on);
  // Applies `f` to the next `frames` transmissions of `m`.
  void inject(hal::native::MsgId m, Fault f, int frames);
  // Sends every input message that is due at now_ns (and advances the kinematics).
  void publish(std::uint64_t now_ns);
  void send_raw(const hal::CanFrame& f);
  void send_route_request(hal::native::RouteRequestType type, std::uint8_t route_id = 0xFF);
  // Frames put on the bus by publish() for `m` (faulty ones included).
  [[nodiscard]] std::uint64_t sent(hal::native::MsgId m) const { return sent_[static_cast<std::size_t>(m)]; }
  [[nodiscard]] std::uint64_t last_sent_ns(hal::native::MsgId m) const {
    return last_sent_ns_[static_cast<std::size_t>(m)];
  }

  // ---- autopilot side
  // Drains the peer's port: route frames into the assembler (ACK on every
  // decision), limits and heartbeats decoded and recorded.
  void receive(std::uint64_t now_ns);
  int reject_next_transfers = 0;  // answer REJECTED_OTHER to this many decided transfers
  bool send_acks = true;
  bool follow_route = false;      // fly the accepted route at speed_mps (or the planning airspeed)
  bool fly_planning_airspeed = true;

  [[nodiscard]] std::uint64_t transfers_decided() const { return decided_; }
  [[nodiscard]] std::uint64_t transfers_accepted() const { return accepted_; }
  [[nodiscard]] const std::vector<RouteSeen>& routes() const { return routes_; }  // every ACCEPTED transfer
  [[nodiscard]] const std::vector<hal::native::PlnHeartbeat>& heartbeats() const { return heartbeats_; }
  [[nodiscard]] const std::vector<std::uint64_t>& heartbeat_times() const { return heartbeat_ns_; }
  [[nodiscard]] const std::vector<hal::native::PlnLimitsA>& limits_a() const { return limits_a_; }
  [[nodiscard]] const std::vector<std::uint64_t>& limits_a_times() const { return limits_a_ns_; }
  [[nodiscard]] const std::vector<hal::native::PlnLimitsB>& limits_b() const { return limits_b_; }
  [[nodiscard]] std::uint64_t planner_frames_bad() const { return bad_frames_; }
  [[nodiscard]] std::uint64_t limits_a_lost() const { return limits_a_lost_; }
  [[nodiscard]] const hal::native::RouteAssembler<>& assembler() const { return assembler_; }
  [[nodiscard]] double planning_airspeed_mps() const { return planning_airspeed_mps_; }
  // Reserve the record vectors so receive() does not allocate for a long run.
  void reserve(std::size_t n);

 private:
  hal::CanFrame encode(hal::native::MsgId m, std::uint8_t counter) const;
  void advance_kinematics(std::uint64_t now_ns);
  void on_route_accepted(std::uint64_t now_ns);

  sim_bus::VirtualPort& port_;
  hal::native::Codec codec_{};
  hal::native::TxCounters counters_{};
  std::array<bool, hal::native::kMessageCount> enabled_{};
  std::array<std::uint64_t, hal::native::kMessageCount> next_ns_{};
  std::array<bool, hal::native::kMessageCount> started_{};
  std::array<std::uint64_t, hal::native::kMessageCount> sent_{};
  std::array<std::uint64_t, hal::native::kMessageCount> last_sent_ns_{};
  std::array<hal::CanFrame, hal::native::kMessageCount> last_frame_{};
  struct Pending {
    bool active = false;
    Fault fault = Fault::kBadCrc;
    int frames = 0;
  };
  std::array<Pending, hal::native::kMessageCount> faults_{};
  hal::native::TxCounters cmd_counters_{};

  hal::native::RouteAssembler<> assembler_;
  std::uint64_t decided_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t bad_frames_ = 0;
  std::vector<RouteSeen> routes_;
  std::vector<hal::native::PlnHeartbeat> heartbeats_;
  std::vector<std::uint64_t> heartbeat_ns_;
  std::vector<hal::native::PlnLimitsA> limits_a_;
  std::vector<std::uint64_t> limits_a_ns_;
  std::vector<hal::native::PlnLimitsB> limits_b_;
  bool have_a_counter_ = false;
  std::uint8_t last_a_counter_ = 0;
  std::uint64_t limits_a_lost_ = 0;
  double planning_airspeed_mps_ = 0.0;

  // kinematics: a polyline from where the aircraft was when a route arrived
  std::vector<hal::native::RouteWaypoint> path_;
  std::size_t path_next_ = 1;
  bool have_path_ = false;
  std::uint64_t last_kin_ns_ = 0;
  bool kin_started_ = false;
};

}  // namespace fwtest
