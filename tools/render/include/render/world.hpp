#pragma once
// What the pictures show of the world: the scenario box, the terrain (sum of
// Gaussian peaks as in docs/seed-scenario.md, or any height function),
// no-fly zones and the clearance. Peaks and zones are the planner's world
// model types; set_world() copies them from a world, with no conversion.
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "export/local_types.hpp"
#include "planner/world.hpp"

namespace render {

using Point3 = uavexport::LocalPoint;

// The project's one world model's types (planner/world.hpp):
// z = height_m * exp(-((x - x_m)/spread_m)^2 - ((y - y_m)/spread_m)^2), and a
// no-fly zone is a vertical cylinder from the ground up to top_m.
using Peak = planner::Peak;
using NoFlyZone = planner::NoFlyZone;

// The scenario box is the planner's (x_min_m .. z_max_m), as a base so that
// the pictures keep reading view.x_min_m.
struct WorldView : planner::Box {
  std::vector<Peak> peaks;
  std::vector<NoFlyZone> no_fly;
  double clearance_m = 0.0;  // required height above terrain
  // Terrain height at (x, y). Empty: the sum of `peaks`.
  std::function<double(double, double)> terrain_height_m;

  // Box, clearance, peaks and zones of a world (planner::World or the
  // simulator's copy of the same types).
  void set_world(const planner::Box& box, double clearance, std::span<const Peak> world_peaks,
                 std::span<const NoFlyZone> world_zones);
  [[nodiscard]] double terrain_at(double x_m, double y_m) const;
  // Throws std::invalid_argument with a clear message (empty box, NaN, ...).
  void validate() const;
};

[[nodiscard]] double gaussian_terrain_m(const std::vector<Peak>& peaks, double x_m, double y_m);

}  // namespace render
