#pragma once
// Route quantities in the seed's definitions (docs/seed-scenario.md):
// segment climb angle atan(dz / horizontal length), turn angle = change of
// horizontal heading atan2(dy, dx) wrapped to [-pi, pi] (positive = left,
// counter-clockwise seen from above), cost = total 3-D length.
#include "export/local_types.hpp"

namespace uavexport {

[[nodiscard]] double horizontal_length_m(const LocalPoint& a, const LocalPoint& b) noexcept;
[[nodiscard]] double length_3d_m(const LocalPoint& a, const LocalPoint& b) noexcept;
// Signed: positive climbing. 0 for a vertical-free zero-length segment.
[[nodiscard]] double climb_angle_rad(const LocalPoint& a, const LocalPoint& b) noexcept;
// Heading change at b between a->b and b->c, in [-pi, pi]; 0 if a leg has no
// horizontal extent.
[[nodiscard]] double turn_angle_rad(const LocalPoint& a, const LocalPoint& b, const LocalPoint& c) noexcept;
[[nodiscard]] double route_length_3d_m(const LocalRoute& route) noexcept;

}  // namespace uavexport
