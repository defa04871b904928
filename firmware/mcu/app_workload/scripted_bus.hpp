#pragma once
// The bus of the application workloads (flight code, no heap): a CanPort with
// a fixed receive queue that a script fills and a transmit log the script
// reads, and the scripted nodes on the other side (engine ECU, air-data
// computer, autopilot). Same code on the host (callgrind) and on the
// Cortex-M7 image (QEMU), so both run the application on identical inputs.
//
// The peer is deliberately simple: the aircraft holds one state (position,
// heading, airspeed, engine), every input message is sent with its own rolling
// counter, and route transfers are assembled with the hal's RouteAssembler and
// acknowledged with its decision, as the autopilot would.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"
#include "hal/can_frame.hpp"
#include "hal/can_port.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"

namespace uavw {

class ScriptedPort final : public hal::CanPort {
 public:
  // Receive queue: a full set of input frames (11) plus commands, with room.
  static constexpr std::size_t kRxCapacity = 32;
  // Transmit log between two peer reads: a route transfer (HDR, up to 64 WP,
  // END) plus the periodic frames of one cycle.
  static constexpr std::size_t kTxCapacity = 80;

  ScriptedPort() noexcept = default;

  hal::TxStatus send(const hal::CanFrame& frame) noexcept override;
  hal::RxStatus receive(hal::CanFrame& out) noexcept override;
  [[nodiscard]] const hal::PortCounters& counters() const noexcept override { return counters_; }
  [[nodiscard]] hal::BusState bus_state() const noexcept override { return hal::BusState::kErrorActive; }
  void note_tx_dropped() noexcept override { ++counters_.tx_dropped; }

  // ---- script side
  // Queues a frame for the application; false (and rx_overflow counted) when full.
  bool push_rx(const hal::CanFrame& f) noexcept;
  [[nodiscard]] std::size_t rx_pending() const noexcept { return rx_count_; }
  [[nodiscard]] std::size_t tx_count() const noexcept { return tx_count_; }
  [[nodiscard]] const hal::CanFrame& tx(std::size_t i) const noexcept { return tx_[i < kTxCapacity ? i : 0U]; }
  void clear_tx() noexcept { tx_count_ = 0; }
  void reset() noexcept;

 private:
  std::array<hal::CanFrame, kRxCapacity> rx_{};
  std::size_t rx_head_ = 0;
  std::size_t rx_count_ = 0;
  std::array<hal::CanFrame, kTxCapacity> tx_{};
  std::size_t tx_count_ = 0;
  hal::PortCounters counters_{};
};

// What the scripted nodes send (scenario frame: x east, y north, z up).
struct PeerTruth {
  double east_m = 2000.0;  // the seed scenario's start
  double north_m = 1000.0;
  double up_m = 500.0;
  double heading_deg = 45.0;  // clockwise from north: towards the goal
  double tas_mps = 50.0;
  double wind_east_mps = 0.0;  // calm (AIR_SPEED.WindEast/North)
  double wind_north_mps = 0.0;
  // Ground velocity along the heading in still air (50 m/s at 45 deg), given
  // as numbers: no libm sin/cos, whose last bit differs between targets.
  double vel_east_mps = 35.35533905932738;
  double vel_north_mps = 35.35533905932738;
  double engine_speed_rpm = 5200.0;
  // ENG_FAST.EngineState (an engine failure: kFault with no speed and no power).
  hal::native::EngineState engine_state = hal::native::EngineState::kRunning;
  double throttle_pct = 70.0;
  double power_sl_w = 22000.0;  // P0 of the profile (profiles/uav1.toml)
  double health = 1.0;  // available power = health * the corrected lapse (8)
  double fuel_kg = 3.3;
  double cht_k = 450.0;
  double egt_k = 980.0;
  double oil_k = 370.0;
  double fuel_flow_cm3pm = 120.0;
  double goal_east_m = 7000.0;  // the seed scenario's goal
  double goal_north_m = 7000.0;
  double goal_up_m = 800.0;
  std::uint8_t goal_id = 1;
};

struct PeerCounters {
  std::uint64_t frames_sent = 0;   // input frames queued for the application
  std::uint64_t encode_errors = 0; // inputs the codec refused or saturated
  std::uint64_t queue_full = 0;    // frames the receive queue could not take
  std::uint64_t limits_a = 0;      // frames read from the application, by kind
  std::uint64_t limits_b = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t route_frames = 0;
  std::uint64_t other_frames = 0;
  std::uint64_t transfers_decided = 0;
  std::uint64_t transfers_accepted = 0;
  std::uint64_t acks_sent = 0;
};

// The autopilot's receiver: route capacity as the application's.
using PeerAssembler = hal::native::RouteAssembler<firmware::kMaxRouteWaypoints>;

class ScriptedPeer {
 public:
  // Number of native input messages (ENG_FAST ... MSN_GOAL_V).
  static constexpr std::size_t kInputMessages = 11;

  explicit ScriptedPeer(ScriptedPort& port) noexcept : port_(port), assembler_(codec_) {}
  ScriptedPeer(const ScriptedPeer&) = delete;
  ScriptedPeer& operator=(const ScriptedPeer&) = delete;

  PeerTruth truth{};
  bool send_nav = true;  // NAV_POS / NAV_ALT / NAV_VEL

  // Back to the state after construction (counters, rolling counters, the
  // assembler); the truth is kept.
  void reset() noexcept;
  // Queues one frame of every input message (without nav: 8), each with its
  // next counter. Cost: 11 encodes.
  void publish() noexcept;
  // Reads what the application sent since the last call: route frames into
  // the assembler, an ACK with its decision queued for the application;
  // limits and heartbeats counted and the last of each kept.
  void receive(std::uint64_t now_ns) noexcept;

  [[nodiscard]] const PeerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const PeerAssembler& assembler() const noexcept { return assembler_; }
  [[nodiscard]] const hal::native::RouteDecision& last_decision() const noexcept { return last_decision_; }

 private:
  void queue(hal::native::EncodeStatus st, const hal::CanFrame& f) noexcept;

  ScriptedPort& port_;
  hal::native::Codec codec_{};
  hal::native::TxCounters tx_counters_{};
  PeerAssembler assembler_;
  hal::native::RouteDecision last_decision_{};
  PeerCounters counters_{};
};

}  // namespace uavw
