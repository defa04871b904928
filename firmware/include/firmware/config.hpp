#pragma once
// firmware capacities and fixed bounds, checked with static_assert. Every
// loop of the onboard application is bounded by one of these (or by the
// planner's work budget per step).
#include <cstddef>
#include <cstdint>

#include "engine_monitor/telemetry_config.hpp"
#include "hal/protocol/route_transfer.hpp"
#include "planner/config.hpp"

namespace firmware {

// The planner the application owns (roadmap capacity, waypoints, world).
using AppPlanner = planner::DefaultPlanner;
using AppWorld = planner::DefaultWorld;
using AppRoute = planner::DefaultRoute;
// Onboard route capacity: the waypoints of one route the application plans,
// checks, stores and sends (its planner's route). The transfer format could
// carry more (hal::native::kMaxWireRouteWaypoints, 255).
inline constexpr std::size_t kMaxRouteWaypoints = planner::kDefaultMaxWaypoints;

// CAN ports the application reads (one TelemetryMonitor port each); frames
// are transmitted on exactly one of them (AppConfig::tx_port).
inline constexpr std::size_t kMaxPorts = engine_monitor::kTelemetryMaxPorts;

// Upper bound of AppConfig::rx_frames_per_port: frames read from one port in
// one step() (or one service_rx()). What is left stays queued in the port for
// the next call and the hit is counted (AppCounters::rx_budget_hits).
inline constexpr std::uint16_t kMaxRxFramesPerPort = 4096;

// Log records: fixed text buffer per record, one rate limiter slot per event.
inline constexpr std::size_t kLogTextCapacity = 120;

// A route transfer never exceeds what the wire format can carry.
static_assert(kMaxRouteWaypoints <= hal::native::kMaxWireRouteWaypoints, "onboard route capacity above the wire format's maximum");
static_assert(kMaxPorts >= 1 && kMaxPorts <= 8, "ports are indexed by uint8_t and bit masks");
static_assert(kLogTextCapacity >= 64 && kLogTextCapacity <= 255, "log length is a uint8_t");

}  // namespace firmware
