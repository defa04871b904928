#pragma once
// What a mission run records besides the simulator's own Summary (host
// code): every route that went over the bus, with its waypoints (a
// RouteCollector: an independent RouteAssembler on a tap), the flown track
// and the limits over time (a FlightRecorder, sampled from the Simulation),
// and a TapPort that shows a real port's traffic to taps (the candump writer
// and the collector in `uav-sim --can`). The same recorders serve the
// lockstep runner, the SocketCAN mode and the replay, so their outputs are
// comparable.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "hal/can_port.hpp"
#include "hal/clock.hpp"
#include "hal/protocol/native.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "sim_bus/simulation.hpp"
#include "sim_bus/virtual_bus.hpp"

namespace sim_runner {

// One route as it crossed the bus: a complete transfer whose CRC-16 matched.
struct BusRoute {
  std::uint64_t first_seen_ns = 0;  // bus time of its first complete transfer
  hal::native::PlnRouteHdr header{};
  std::uint16_t crc16 = 0;
  std::vector<hal::native::RouteWaypoint> waypoints;
  std::uint32_t transfers = 0;  // complete transfers (first, re-broadcasts, resends)
};

// Same route id, CRC, header content and waypoints (bit for bit, as decoded).
[[nodiscard]] bool same_route(const BusRoute& a, const BusRoute& b) noexcept;

// Assembles every route transfer it is shown (BusTap: a VirtualBus tap, a
// TapPort, or a replay port's TX tap). Keeps each distinct route once, in the
// order of its first complete transfer. Allocates when a new route arrives
// (host code; the firmware's step() never calls it in a heap-checked test).
class RouteCollector final : public sim_bus::BusTap {
 public:
  explicit RouteCollector(std::uint16_t id_base = hal::native::kDefaultIdBase);
  RouteCollector(const RouteCollector&) = delete;
  RouteCollector& operator=(const RouteCollector&) = delete;

  void on_frame(const hal::CanFrame& frame) noexcept override;
  // Closes a transfer left open for 1 s (counted as a failed transfer).
  void poll(std::uint64_t now_ns) noexcept;

  [[nodiscard]] const std::vector<BusRoute>& routes() const noexcept { return routes_; }
  [[nodiscard]] std::uint64_t complete_transfers() const noexcept { return complete_; }
  [[nodiscard]] std::uint64_t failed_transfers() const noexcept { return failed_; }
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_; }  // out of memory

 private:
  void on_decided() noexcept;

  hal::native::Codec codec_{};
  hal::native::RouteAssembler<hal::native::kMaxWireRouteWaypoints> assembler_;
  std::vector<BusRoute> routes_;
  std::uint64_t complete_ = 0;
  std::uint64_t failed_ = 0;
  std::uint64_t dropped_ = 0;
};

// Forwards to another port and shows every frame the inner port accepted
// for sending (stamped with `clock`) and every frame received (with the
// inner port's timestamp) to up to 4 taps, in call order.
class TapPort final : public hal::CanPort {
 public:
  TapPort(hal::CanPort& inner, const hal::Clock& clock) noexcept : inner_(&inner), clock_(&clock) {}
  // False when 4 taps are installed already.
  bool add_tap(sim_bus::BusTap& tap) noexcept;

  hal::TxStatus send(const hal::CanFrame& frame) noexcept override;
  hal::RxStatus receive(hal::CanFrame& out) noexcept override;
  [[nodiscard]] int readiness_fd() const noexcept override { return inner_->readiness_fd(); }
  [[nodiscard]] const hal::PortCounters& counters() const noexcept override { return inner_->counters(); }
  [[nodiscard]] hal::BusState bus_state() const noexcept override { return inner_->bus_state(); }
  void note_tx_dropped() noexcept override { inner_->note_tx_dropped(); }

 private:
  void show(const hal::CanFrame& f) noexcept;

  hal::CanPort* inner_;
  const hal::Clock* clock_;
  std::array<sim_bus::BusTap*, 4> taps_{};
  std::size_t n_taps_ = 0;
};

// Something that looks at the simulation after every Simulation::step()
// (outcome monitors of the campaign). Host code.
class SimObserver {
 public:
  virtual void observe(const sim_bus::Simulation& sim) noexcept = 0;

 protected:
  SimObserver() = default;
  SimObserver(const SimObserver&) = default;
  SimObserver& operator=(const SimObserver&) = default;
  ~SimObserver() = default;
};

struct TrackSample {
  double t_s = 0.0;  // mission time
  double e_m = 0.0;
  double n_m = 0.0;
  double u_m = 0.0;
  double airspeed_mps = 0.0;
  double clearance_m = 0.0;     // height above the terrain
  double cross_track_m = 0.0;   // NaN while no route is active
  double vertical_m = 0.0;      // z - z_ref; NaN while no route is active
  double bank_limit_deg = 0.0;  // what the engine allows now (truth)
  double climb_limit_deg = 0.0;  // the steepest climb the truth allows now (at this speed and bank)
  double gamma_deg = 0.0;        // flight-path angle
  double power_available_w = 0.0;  // full-throttle power now (truth = ENG_AUX)
};

// The limits the planner published (last PLN_LIMITS_A/B the simulator
// received) and the truth's available power, at one time.
struct LimitsPoint {
  double t_s = 0.0;
  double theta_max_deg = 0.0;  // NaN before the first LIMITS_A
  double beta_max_deg = 0.0;
  double l_min_m = 0.0;
  double planning_airspeed_mps = 0.0;  // NaN before the first LIMITS_B
  double power_available_w = 0.0;
  std::uint8_t epoch = 0;
  bool valid = false;
  bool degraded = false;
};
// One LIMITS_A sample (with its LIMITS_B, if any) as a LimitsPoint at t_s,
// with the truth's available power then.
[[nodiscard]] LimitsPoint limits_point(const sim_bus::LimitsSample& l, double t_s, double power_available_w);

// Samples a Simulation at a fixed period of mission time (and once more at
// the end). Call observe() after every Simulation::step().
class FlightRecorder {
 public:
  explicit FlightRecorder(double period_s = 1.0);
  void observe(const sim_bus::Simulation& sim);
  void finish(const sim_bus::Simulation& sim);  // a last sample at the final time
  [[nodiscard]] const std::vector<TrackSample>& track() const noexcept { return track_; }
  [[nodiscard]] const std::vector<LimitsPoint>& limits() const noexcept { return limits_; }
  [[nodiscard]] double period_s() const noexcept { return period_s_; }

 private:
  void take(const sim_bus::Simulation& sim);

  double period_s_;
  std::uint64_t period_ns_;
  std::uint64_t next_ns_ = 0;
  std::uint64_t last_sample_ns_ = 0;
  bool any_ = false;
  std::vector<TrackSample> track_;
  std::vector<LimitsPoint> limits_;
};

}  // namespace sim_runner
