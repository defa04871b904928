#pragma once
// Route following of the simulated autopilot: lateral L1 guidance on the
// active leg with fly-by waypoint switching, vertical path following, and the
// tracking errors the flyability study measures. Allocation-free.
//
// Lateral (L1, Park, Deyst, How 2004, in the track-relative form of common
// autopilots): L1 = max(l1_min, zeta P V / pi), eta = (leg course - heading)
// + asin(clamp(-xt / L1, +-sin 45 deg)), |eta| <= 90 deg,
// a_cmd = 2 V^2 / L1 sin(eta), bank command = atan(a_cmd / g); far from the
// leg this is a 45 deg intercept, near it the classic L1 law.
// Switching: fly-by. The next leg becomes active when the along-track
// distance left on the active leg is below
//   d = r tan(|dpsi|/2) + V roll_lead_s,  r = V^2 / (g tan(bank limit)),
// capped at half the leg (or when the aircraft passes abeam the leg's end);
// then the aircraft turns at its bank limit until its heading is within
// turn_exit_rad (5 deg) of the new course (the arc tangent to both legs), and L1
// takes over. With anticipate_turns = false it flies over each waypoint and
// L1 alone turns it onto the next leg.
// Vertical: z_ref = the leg's height interpolated at the along-track
// position; gamma_cmd = atan(leg slope) + atan((z_ref - z) / (V tau_h));
// climb preview = the steepest climb of the active leg and of the legs that
// start within V * climb_preview_s (the aircraft picks its climb speed early).
// New route: the active leg is the one nearest to the aircraft among the
// legs whose end is still ahead ("the nearest sensible point").
// After the route: once the aircraft passes its last point (having come
// within goal_acceptance_m of it), it loiters, circling the last point
// clockwise at loiter_radius_m at its altitude (L1 on the circle with the
// centripetal feed-forward; 0 disables: fly on along the last leg), as an
// autopilot holds at the end of a mission.
// Errors: cross_track_leg_m = signed distance (right positive) to the
// active leg's line; cross_track_m = horizontal distance to the route near
// the aircraft (the active leg and the one before, as segments), so a fly-by
// turn counts what it cuts or overshoots at the corner; vertical_m = z - z_ref.
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/config.hpp"
#include "sim_bus/aircraft.hpp"

namespace sim_bus {

// The simulated autopilot follows any route the wire format can carry.
inline constexpr std::size_t kMaxRouteWaypoints = hal::config::kMaxWireRouteWaypoints;

struct RoutePoint {
  double e_m = 0.0;
  double n_m = 0.0;
  double u_m = 0.0;
};

struct SimRoute {
  std::array<RoutePoint, kMaxRouteWaypoints> points{};
  std::size_t count = 0;
  std::uint8_t route_id = 0;
};

struct GuidanceConfig {
  double l1_period_s = 20.0;
  double l1_damping = 0.75;
  double l1_min_m = 30.0;
  double altitude_time_constant_s = 6.0;
  double goal_acceptance_m = 100.0;
  double roll_lead_s = 0.5;  // V * roll_lead_s is added to the fly-by distance (roll-in time)
  double turn_exit_rad = 0.0872664626;  // 5 deg: heading error at which L1 takes over after a fly-by turn
  double climb_preview_s = 20.0;  // legs starting within V * this are previewed for their climb angle
  bool anticipate_turns = true;
  double loiter_radius_m = 600.0;  // circle the last point after the route; 0 = fly on
};

struct TrackingErrors {
  double cross_track_leg_m = 0.0;
  double cross_track_m = 0.0;
  double vertical_m = 0.0;
  double z_ref_m = 0.0;
  double remaining_m = 0.0;  // along the route to its last point
  std::size_t leg = 0;       // index of the active leg's first point
};

enum class GuidanceStatus : std::uint8_t { kOk, kInvalidRoute, kInvalidConfig };

class RouteFollower {
 public:
  GuidanceStatus configure(const GuidanceConfig& cfg) noexcept;
  // A route needs 2..kMaxRouteWaypoints finite points and no zero-length leg.
  // The active leg is chosen from the aircraft's position, or is the first
  // one (`from_first_leg`: a glide route, planned from where the aircraft
  // was; its orbits pass the same points again, so the nearest leg may be a
  // later loop).
  GuidanceStatus set_route(const SimRoute& route, const AircraftState& aircraft, bool from_first_leg = false) noexcept;
  void clear() noexcept { has_route_ = false; }

  // Computes the command for this step (switching legs as needed) and the
  // tracking errors. `bank_limit_rad` is the aircraft's current limit (for
  // the turn anticipation); `speed_mps` the cruise speed to command.
  [[nodiscard]] AircraftCommand update(const AircraftState& aircraft, double bank_limit_rad, double speed_mps) noexcept;

  [[nodiscard]] bool has_route() const noexcept { return has_route_; }
  [[nodiscard]] bool goal_reached() const noexcept { return goal_reached_; }
  [[nodiscard]] bool loitering() const noexcept { return loitering_; }
  // Circling `centre` clockwise at `radius_m` (>= l1_min_m) and its height:
  // the loiter after the route, and the autopilot's hold while it has no
  // route (Simulation). Sets errors() relative to that circle.
  [[nodiscard]] AircraftCommand circle(const AircraftState& aircraft, const RoutePoint& centre, double radius_m,
                                       double speed_mps) noexcept;
  [[nodiscard]] const TrackingErrors& errors() const noexcept { return err_; }
  [[nodiscard]] const SimRoute& route() const noexcept { return route_; }
  [[nodiscard]] std::uint64_t leg_switches() const noexcept { return leg_switches_; }

 private:
  void compute_errors(const AircraftState& a) noexcept;

  GuidanceConfig cfg_{};
  SimRoute route_{};
  bool has_route_ = false;
  bool goal_reached_ = false;
  bool loitering_ = false;
  bool turning_ = false;
  double turn_dir_ = 1.0;
  std::size_t leg_ = 0;
  TrackingErrors err_{};
  std::uint64_t leg_switches_ = 0;
};

// Horizontal distance from (e, n) to the segment a-b.
[[nodiscard]] double distance_to_segment_m(double e, double n, const RoutePoint& a, const RoutePoint& b) noexcept;

}  // namespace sim_bus
