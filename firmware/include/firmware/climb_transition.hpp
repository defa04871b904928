#pragma once
// Climb transition: where a new route starts when the aircraft must first
// slow from the speed it flies to its climb speed.
//
// The planner's climb limit theta_max is the steady climb angle at the climb
// speed (seed formula (11)). An aircraft at cruise speed holds much less
// until it has slowed down (docs/campaign.md 6.1: a quarter to three
// quarters of theta_max), and an autopilot slows at a bounded rate. A route
// that climbs at theta_max from where the aircraft is leaves it behind in
// those seconds, and on a route planned at its limit the deficit is never
// made up. The App then plans the route as a flight-management system does:
// a straight lead-in along the present heading, at the climb angle the
// aircraft holds at its present speed, long enough for it to slow to its
// climb speed (and at least l_min, so that the whole route keeps every rule
// of the planner), and the planned route from the lead-in's end.
//
//   t_lead = (V_now - V_climb) / speed_change_rate + speed_settle_s
//   L      = max(V_now * t_lead, l_min)            (horizontal)
//   tan(gamma_lead) = tan(gamma_ss(V_now) - climb margin),  >= 0
//   gamma_ss(V) = asin((eta P_avail / V - D(V)) / W),  D at L = W (formula (10))
//
// gamma_ss at the present speed is a lower bound of what the aircraft holds
// while it slows: the steady climb gradient of a propeller aircraft rises as
// the speed falls towards the best-angle speed, and the kinetic energy it
// gives up adds height. The lead-in is only used where the direct route
// needs it (rise_above_envelope_m), and never instead of a route: if the
// transition's plan or check fails, the App plans the direct route again
// (route_session.cpp).
//
// Flight code: no heap, no exceptions, no libm beyond sqrt (det:: tangent).
#include <cstdint>

#include "perf_model/flight_limits.hpp"
#include "perf_model/profile.hpp"
#include "firmware/config.hpp"

namespace firmware {

struct ClimbTransitionConfig {
  bool enabled = true;
  // The autopilot's airspeed-reference slew when it slows to its climb speed
  // (the simulated autopilot's speed_ref_rate_mps2), and the time the
  // airspeed then takes to follow the reference (~1.6 speed-loop time
  // constants of 5 s).
  double speed_change_rate_mps2 = 1.0;
  double speed_settle_s = 8.0;
  // No transition when the aircraft is less than this above its climb speed.
  double min_speed_excess_mps = 1.0;
  // A direct route that rises more than this above the lead-in's envelope
  // within the lead-in's length needs the transition.
  double tolerance_m = 5.0;
};
[[nodiscard]] bool valid(const ClimbTransitionConfig& c) noexcept;

enum class TransitionStatus : std::uint8_t {
  kOk,              // a lead-in is defined (length_m, tan_lead_climb)
  kDisabled,        // the configuration turns it off
  kNoAirspeed,      // no usable live true airspeed
  kNoModel,         // the limits carry no climb speed or power (fallback limits)
  kAtClimbSpeed,    // the aircraft is at (or below) its climb speed already
};
[[nodiscard]] const char* to_string(TransitionStatus s) noexcept;

struct ClimbTransition {
  TransitionStatus status = TransitionStatus::kDisabled;
  double speed_mps = 0.0;        // the live true airspeed it was made for
  double climb_speed_mps = 0.0;  // the model's climb speed (theta_max's speed)
  double tan_lead_climb = 0.0;   // tan of the lead-in's climb angle, >= 0
  double length_m = 0.0;         // horizontal length of the lead-in
};

// The lead-in for an aircraft at `tas_mps` under `limits` (the live model
// limits: power, density, mass, climb speed). climb_margin_rad is the
// planning margin on climbs. Cost: a few flops, one det::tan.
[[nodiscard]] ClimbTransition make_climb_transition(const perf_model::Profile& profile,
                                                    const perf_model::FlightLimits& limits, double tas_mps,
                                                    double min_segment_m, double climb_margin_rad,
                                                    const ClimbTransitionConfig& cfg) noexcept;

// How far `route` rises above the envelope z0 + d * tan_climb (z0 the first
// point's altitude, d the horizontal distance along the route) within its
// first `length_m`: the largest excess at the waypoints within that length
// and at its end (piecewise linear: the extremes are there). <= 0 when the
// route stays within the envelope. O(waypoints).
[[nodiscard]] double rise_above_envelope_m(const AppRoute& route, double tan_climb, double length_m) noexcept;

}  // namespace firmware
