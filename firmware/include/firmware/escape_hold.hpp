#pragma once
// The escape hold, one unit of the onboard application: where the aircraft
// can circle while no route to the goal fits the live limits and the route in
// force cannot be flown safely (a climb the aircraft no longer makes, a
// clearance its path no longer keeps), or there is no route at all.
//
// The hold is a route of two points, the aircraft and a hold point, sent
// with ReplanReason HOLD: the autopilot flies to the point and circles it at
// its loiter radius and the point's height, climbing as it can. A circle is
// far smaller than any route the seed's turn-angle constraint allows (l_min
// is 1200 m and more where the power is low), which is why a failed plan can
// still leave a way to stay out of the terrain. The App keeps planning from
// the hold and leaves it with the first route that fits.
//
// The footprint of a candidate hold point P, at distance d from the aircraft:
//  - the disc of radius loiter_radius + margin around P (the circle and the
//    autopilot's capture of it), inside the box;
//  - the capsule of radius 2 r_turn + margin around the segment from the
//    aircraft to P (the turn from the present heading, then the leg);
//    r_turn is the aircraft's turn radius. It may reach past the box edge
//    (the aircraft is inside the box, and the turn is what it flies anyway).
// A candidate is taken when both are clear of the no-fly zones at the
// aircraft's altitude, and the terrain's upper bound over them plus the
// required clearance and the planner's margin is at or below the aircraft.
// The aircraft only climbs or holds its height in the hold, so its present
// altitude is the lowest. The bound is the largest cell bound of a
// planner::TerrainBounds grid (rigorous: each cell's bound is every peak at
// the cell's point nearest it) over the cells the footprint may touch; where
// the capsule reaches past the box, also the capsule's own bound (every peak
// at its distance from a piece of the capsule, pieces no longer than its
// radius).
//
// Cost: at most kHoldCandidates footprints, each at most 2 N^2 cell reads
// (N = kHoldBoundCells), two passes over the no-fly zones and, past the box
// edge, kMaxCapsulePieces det::exp per peak. The grid is built once per
// world (N^2 det::exp per peak). No heap.
#include <cstddef>
#include <cstdint>

#include "firmware/config.hpp"
#include "planner/terrain_bounds.hpp"
#include "planner/vec3.hpp"

namespace firmware {

struct HoldConfig {
  bool enabled = true;
  // The autopilot's loiter radius: after a route's last point it circles
  // that point at this radius (an interface fact of the autopilot).
  double loiter_radius_m = 600.0;
  double lead_m = 150.0;    // the first candidate: this far ahead (the autopilot passes it before it circles)
  double near_m = 600.0;    // then this far from the aircraft, in eight directions,
  double far_m = 1200.0;    // then this far, in eight directions
  double margin_m = 100.0;  // the footprint beyond the circle and the turn
};
[[nodiscard]] bool valid(const HoldConfig& c) noexcept;

// Ahead at lead_m; then at near_m and at far_m: ahead, 45 deg right and
// left, 90, 135, and behind.
inline constexpr std::size_t kHoldCandidates = 17;
// Pieces of a capsule's Gaussian bound (far_m / the narrowest capsule).
inline constexpr std::size_t kMaxCapsulePieces = 12;
// The hold's terrain grid: 32 x 32 cells over the box (about 200 m on the
// campaign's 7 km boxes; 4 KiB).
inline constexpr std::size_t kHoldBoundCells = 64;
using HoldTerrainBounds = planner::TerrainBounds<kHoldBoundCells>;

enum class HoldStatus : std::uint8_t {
  kFound,
  kDisabled,
  kNoClearHold,   // every candidate's footprint meets the terrain, a zone or the box edge
  kInvalidInput,  // a position, heading, height or radius not finite (or the radius <= 0)
};
[[nodiscard]] const char* to_string(HoldStatus s) noexcept;

struct HoldSearch {
  HoldStatus status = HoldStatus::kNoClearHold;
  planner::Vec3 point_m{};         // the hold point (at hold_z_m) when kFound
  double footprint_radius_m = 0.0;  // rho of the candidate taken
  std::size_t candidate = 0;        // its index (0 = ahead at lead_m)
  std::uint32_t cells_read = 0;     // grid cells read
};

// The first candidate hold whose footprint is clear (see above). `heading_ccw_rad`
// is the planner's convention (counter-clockwise from +x); `hold_z_m` the
// height to circle at (clamped to the box top); `extra_clearance_m` the
// planner's clearance margin; `bounds` built from `world`. Cost: see the
// header comment.
[[nodiscard]] HoldSearch find_hold(const AppWorld& world, const HoldTerrainBounds& bounds,
                                   const planner::Vec3& aircraft_m, double heading_ccw_rad,
                                   double hold_z_m, double turn_radius_m, double extra_clearance_m,
                                   const HoldConfig& cfg) noexcept;

}  // namespace firmware
